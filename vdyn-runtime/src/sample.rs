//! The inputs of a step: one sample per input, value and time derivatives, generic over the
//! scalar (the formulation reads them as `Sample<S>`, the generic solver and generated modules
//! take `InputSample`s).

use crate::scalar::Scalar;

/// One input (or signal) at one instant: value, first and second time derivative.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample<S> {
    pub value: S,
    pub rate: S,
    pub accel: S,
}

/// An input sample of the generic solver.
pub type InputSample = Sample<f64>;

impl<S: Scalar> Sample<S> {
    pub fn zero() -> Sample<S> {
        Sample {
            value: S::zero(),
            rate: S::zero(),
            accel: S::zero(),
        }
    }
}

impl Sample<f64> {
    /// A constant input.
    pub fn constant(value: f64) -> InputSample {
        InputSample {
            value,
            rate: 0.0,
            accel: 0.0,
        }
    }
}
