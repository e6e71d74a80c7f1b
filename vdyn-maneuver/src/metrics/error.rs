//! Errors of the maneuver metrics: every one names the signal or parameter at fault.

/// Why a metric could not be computed from the given time histories.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MetricsError {
    #[error("{signal}: {len} samples, at least {min} needed")]
    TooShort {
        signal: &'static str,
        len: usize,
        min: usize,
    },
    #[error("{signal} has {len} samples but {reference} has {expected}")]
    LengthMismatch {
        signal: &'static str,
        len: usize,
        reference: &'static str,
        expected: usize,
    },
    #[error("{signal}[{index}] = {value} is not finite")]
    NonFinite {
        signal: &'static str,
        index: usize,
        value: f64,
    },
    #[error("{signal} must increase strictly: [{index}] = {value} follows {previous}")]
    NotIncreasing {
        signal: &'static str,
        index: usize,
        value: f64,
        previous: f64,
    },
    #[error("{signal} is not uniformly sampled: step {index} is {step} s, the mean step is {mean_step} s (resample first)")]
    NonUniformSampling {
        signal: &'static str,
        index: usize,
        step: f64,
        mean_step: f64,
    },
    #[error("{parameter} = {value}: {requirement}")]
    InvalidParameter {
        parameter: &'static str,
        value: f64,
        requirement: &'static str,
    },
    /// The data are valid but do not contain what the metric measures (no step in the input,
    /// a response that never reaches 90 %, a singular fit, ...).
    #[error("{metric}: {reason}")]
    NotMeasurable {
        metric: &'static str,
        reason: String,
    },
}
