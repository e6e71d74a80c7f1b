//! Inputs and signals: the caller samples every input as value, rate and acceleration; a signal
//! `δ = map(u)` carries them through its map (chain rule), so rheonomic joints get `δ, δ̇, δ̈`.

use crate::context::{Context, TableOutputs};
pub use crate::context::{InputSample, Sample};
use crate::model::{Model, SignalMap};
use crate::scalar::Scalar;
use crate::table::TableValue;

/// `δ = map(u)` with its first and second derivative `map'(u)`, `map''(u)`: a gain `g` gives
/// `(g u, g, 0)`, a table its value and analytic derivatives. `gain`, `table` and `u` are read
/// only as the map needs them.
pub fn signal_map<S: Scalar, T: TableOutputs<S>>(
    map: &SignalMap,
    gain: impl FnOnce() -> S,
    table: impl FnOnce(S) -> T,
    u: impl Fn() -> S,
) -> (S, S, S) {
    match map {
        SignalMap::Gain(_) => {
            let g = gain();
            (g * u(), g, S::zero())
        }
        SignalMap::Table(_) => {
            let t = table(u());
            (t.value(0), t.d(0, 0), t.dd(0, 0, 0))
        }
    }
}

/// The chain rule through a signal map: `δ̇ = map'(u) u̇`, `δ̈ = map''(u) u̇² + map'(u) ü`, with
/// `input(order)` the input's value, rate, acceleration (order 0, 1, 2).
pub fn chain_rule<S: Scalar>(
    (value, slope, curvature): (S, S, S),
    input: impl Fn(u8) -> S,
) -> Sample<S> {
    Sample {
        value,
        rate: slope * input(1),
        accel: curvature * input(1) * input(1) + slope * input(2),
    }
}

/// Signal `k` of `model` from its input as the context gives it.
pub fn signal<S: Scalar, C: Context<S>>(ctx: &C, model: &Model, k: usize) -> Sample<S> {
    let s = &model.signals[k];
    let input = |order| ctx.input(s.input, order);
    chain_rule(
        signal_map(
            &s.map,
            || ctx.signal_gain(k),
            |u| ctx.signal_table(k, u),
            || input(0),
        ),
        input,
    )
}

/// `δ = map(u)`, `δ̇ = map'(u) u̇`, `δ̈ = map''(u) u̇² + map'(u) ü` of one map in `f64`. Returns the
/// sample and whether a table map was evaluated outside its range.
pub fn signal_sample(map: &SignalMap, input: &InputSample) -> (InputSample, bool) {
    let mut clamped = false;
    let mapped = signal_map(
        map,
        || match map {
            SignalMap::Gain(g) => *g,
            SignalMap::Table(_) => 0.0,
        },
        |u| {
            let mut out = [TableValue::default(); 6];
            if let SignalMap::Table(table) = map {
                clamped = table.eval(&[u], &mut out[..1]);
            }
            out
        },
        || input.value,
    );
    let sample = chain_rule(mapped, |order| match order {
        0 => input.value,
        1 => input.rate,
        _ => input.accel,
    });
    (sample, clamped)
}
