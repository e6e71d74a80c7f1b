//! Maneuver metrics from sampled time histories (DESIGN §7, §8): ISO 7401 step steer, ISO 4138
//! ramp steer, frequency response of a steering sweep, coast-down road-load fit, and the
//! RMSE / NRMSE comparison of a simulated signal with a measured one (seed Tables 2–7).
//!
//! Everything here is a pure function of slices (SI units, radians, ISO 8855 signs) returning
//! a serialisable result or a [`MetricsError`] naming the faulty signal; nothing panics on
//! user data.

mod coast_down;
mod error;
mod frequency_response;
mod ramp_steer;
mod signal;
mod step_steer;

pub use coast_down::{coast_down, CoastDown, MAX_STEP, MIN_SPEED};
pub use error::MetricsError;
pub use frequency_response::{
    frequency_response, frequency_response_with, FrequencyResponse, WelchOptions,
    SAMPLING_TOLERANCE,
};
pub use ramp_steer::{
    ramp_steer, ramp_steer_with, RampSteerMetrics, RampSteerOptions, STANDARD_GRAVITY,
};
pub use step_steer::{
    step_steer, step_steer_with, StepResponse, StepSteerMetrics, StepSteerOptions,
};
