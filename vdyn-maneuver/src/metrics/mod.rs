//! Maneuver metrics from sampled time histories (DESIGN §7, §8): ISO 7401 step steer, ISO 4138
//! ramp steer, frequency response of a steering sweep, coast-down road-load fit, and the
//! RMSE / NRMSE comparison of a simulated signal with a measured one (seed Tables 2–7).
//!
//! Everything here is a pure function of slices (SI units, radians, ISO 8855 signs) returning
//! a serialisable result or a [`MetricsError`] naming the faulty signal; nothing panics on
//! user data.
//!
//! | maneuver | function | result |
//! |---|---|---|
//! | step steer (ISO 7401) | [`step_steer`] `(t, swa, yaw_rate, ay)` | [`StepSteerMetrics`] |
//! | ramp steer (ISO 4138) | [`ramp_steer`] `(swa, ay, yaw_rate?, speed, ratio, L)` | [`RampSteerMetrics`] |
//! | sine sweep | [`frequency_response`] `(t, input, output, f0, f1, bins)` | [`FrequencyResponse`] |
//! | coast-down | [`coast_down`] `(t, v, mass_eff)` | [`CoastDown`] |
//! | replay `--compare` | [`compare`] `(t_sim, sim, t_meas, meas)` | [`Comparison`] |
//! | steady turning | [`SingleTrack`] (linear single-track model, understeer terms) | [`UndersteerTerms`] |
//!
//! Each file's header states its definitions (windows, thresholds, fits) and the tests' measured
//! accuracy.

mod coast_down;
mod compare;
mod error;
mod frequency_response;
mod ramp_steer;
mod signal;
mod single_track;
mod step_steer;

pub use coast_down::{coast_down, CoastDown, MAX_STEP, MIN_SPEED};
pub use compare::{compare, Comparison};
pub use error::MetricsError;
pub use frequency_response::{
    frequency_response, frequency_response_with, FrequencyResponse, WelchOptions,
    SAMPLING_TOLERANCE,
};
pub use ramp_steer::{
    ramp_steer, ramp_steer_with, RampSteerMetrics, RampSteerOptions, STANDARD_GRAVITY,
};
pub use single_track::{
    gillespie_aligning_torque, gillespie_camber, gillespie_roll_steer, AxleEffects, SingleTrack,
    TurnEffects, UndersteerTerms,
};
pub use step_steer::{
    step_steer, step_steer_with, StepResponse, StepSteerMetrics, StepSteerOptions,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_serialise_to_json_with_null_for_absent_values() {
        let c = Comparison {
            rmse: 0.5,
            nrmse: None,
            samples: 3,
            span: [0.0, 2.0],
        };
        let json = serde_json::to_string(&c).expect("json");
        assert_eq!(
            json,
            r#"{"rmse":0.5,"nrmse":null,"samples":3,"span":[0.0,2.0]}"#
        );
        let response = StepResponse {
            initial: 0.0,
            steady_state: 0.2,
            gain: 0.3,
            response_time: 0.25,
            peak_response_time: None,
            peak: None,
            overshoot: 0.0,
        };
        let value = serde_json::to_value(response).expect("json");
        assert_eq!(value["peak_response_time"], serde_json::Value::Null);
        assert_eq!(value["response_time"], 0.25);
    }
}
