//! Inputs and signals: the caller samples every input as value, rate and acceleration; a signal
//! `δ = map(u)` carries them through its map (chain rule), so rheonomic joints get `δ, δ̇, δ̈`.

use crate::model::SignalMap;
use crate::table::TableValue;

/// One input (or signal) at one instant: value, first and second time derivative.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct InputSample {
    pub value: f64,
    pub rate: f64,
    pub accel: f64,
}

impl InputSample {
    /// A constant input.
    pub fn constant(value: f64) -> InputSample {
        InputSample {
            value,
            rate: 0.0,
            accel: 0.0,
        }
    }
}

/// `δ = map(u)`, `δ̇ = map'(u) u̇`, `δ̈ = map''(u) u̇² + map'(u) ü`. Returns the sample and whether
/// a table map clamped its argument.
pub fn signal_sample(map: &SignalMap, input: &InputSample) -> (InputSample, bool) {
    let (value, slope, curvature, clamped) = match map {
        SignalMap::Gain(g) => (g * input.value, *g, 0.0, false),
        SignalMap::Table(table) => {
            let mut out = [TableValue::default()];
            let clamped = table.eval(&[input.value], &mut out);
            (out[0].value, out[0].d[0], out[0].dd[0][0], clamped)
        }
    };
    (
        InputSample {
            value,
            rate: slope * input.rate,
            accel: curvature * input.rate * input.rate + slope * input.accel,
        },
        clamped,
    )
}
