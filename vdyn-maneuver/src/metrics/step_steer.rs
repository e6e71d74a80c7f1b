//! ISO 7401 step steer: steady-state gains and transient response times of the yaw rate and
//! the lateral acceleration after a steering-wheel angle step.
//!
//! Definitions (ISO 7401:2011 §9, time origin at 50 % of the steering-wheel angle change):
//! - initial values: mean of each signal over the samples before the step starts, where the
//!   line through the 10 % and 90 % points of the steering-wheel angle change reaches 0 %
//!   (exactly the start of a ramp input);
//! - steady state: mean of each signal over the last [`StepSteerOptions::steady_window`]
//!   seconds of the record (1 s by default), which must start after the input reached 90 %;
//! - response time: from 50 % of the input change to the first time the response reaches 90 %
//!   of its change, linearly interpolated between samples;
//! - peak response time: from 50 % of the input change to the response maximum (a parabola
//!   through the largest sample and its neighbours), if that maximum exceeds the steady state
//!   before the steady-state window; overshoot `(peak − steady)/(steady − initial)`.
//!
//! Every quantity is taken relative to the change of the input, so a left and a right step give
//! the same times, gains and overshoots, and steady values of opposite sign.

use serde::Serialize;

use super::signal::{first_rise_through, mean, require_finite, require_signal, require_time};
use super::MetricsError;

const METRIC: &str = "step steer";

/// Tunable parts of the evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSteerOptions {
    /// Length of the steady-state window at the end of the record, s.
    pub steady_window: f64,
}

impl Default for StepSteerOptions {
    fn default() -> Self {
        StepSteerOptions { steady_window: 1.0 }
    }
}

/// The transient and steady-state response of one output to the step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepResponse {
    /// Mean before the step, output units.
    pub initial: f64,
    /// Mean over the steady-state window, output units.
    pub steady_state: f64,
    /// Steady-state gain `(steady − initial) / SWA change`, output units per rad of
    /// steering-wheel angle (1/s for the yaw rate, m/s²/rad for the lateral acceleration).
    pub gain: f64,
    /// From 50 % of the input change to 90 % of the response change, s.
    pub response_time: f64,
    /// From 50 % of the input change to the response peak, s; `None` without overshoot.
    pub peak_response_time: Option<f64>,
    /// The peak value, output units; `None` without overshoot.
    pub peak: Option<f64>,
    /// `(peak − steady)/(steady − initial)`, 0 without overshoot.
    pub overshoot: f64,
}

/// ISO 7401 step-steer metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepSteerMetrics {
    /// Steering-wheel angle before the step, rad.
    pub swa_initial: f64,
    /// Steering-wheel angle over the steady-state window, rad.
    pub swa_final: f64,
    /// Time at which the steering-wheel angle passes 50 % of its change: the ISO 7401 time
    /// origin, s (on the record's clock).
    pub t_swa_50: f64,
    /// Steering-wheel angle rise time, 10 % to 90 % of the change, s.
    pub swa_rise_time: f64,
    /// The steady-state window `[start, end]`, s.
    pub steady_window: [f64; 2],
    /// Yaw rate, rad/s; its `gain` is the steady-state yaw-rate gain, 1/s.
    pub yaw_rate: StepResponse,
    /// Lateral acceleration, m/s².
    pub lateral_acceleration: StepResponse,
}

/// [`step_steer_with`] with the default options (1 s steady-state window).
pub fn step_steer(
    t: &[f64],
    swa: &[f64],
    yaw_rate: &[f64],
    ay: &[f64],
) -> Result<StepSteerMetrics, MetricsError> {
    step_steer_with(t, swa, yaw_rate, ay, &StepSteerOptions::default())
}

/// Step-steer metrics of a record `t` (s), steering-wheel angle `swa` (rad), yaw rate (rad/s)
/// and lateral acceleration `ay` (m/s²), all sampled at `t`.
pub fn step_steer_with(
    t: &[f64],
    swa: &[f64],
    yaw_rate: &[f64],
    ay: &[f64],
    options: &StepSteerOptions,
) -> Result<StepSteerMetrics, MetricsError> {
    require_time("t", t, 4)?;
    require_signal("swa", swa, "t", t.len())?;
    require_signal("yaw_rate", yaw_rate, "t", t.len())?;
    require_signal("ay", ay, "t", t.len())?;
    require_finite("steady_window", &[options.steady_window], 1)?;
    let n = t.len();
    let window_start = t[n - 1] - options.steady_window;
    if !(options.steady_window > 0.0 && window_start > t[0]) {
        return Err(MetricsError::InvalidParameter {
            parameter: "steady_window",
            value: options.steady_window,
            requirement: "must be positive and shorter than the record",
        });
    }
    let window = t.partition_point(|&tk| tk < window_start);
    let swa_final = mean(&swa[window..]);

    // Two passes: the first takes swa[0] as the initial value to locate the step, the second
    // averages the samples before the step start (less sensitive to sensor noise).
    let first = locate_step(t, swa, swa[0], swa_final)?;
    let swa_initial = mean(&swa[..first.start]);
    let StepTimes {
        t_10,
        t_50,
        t_90,
        start,
    } = locate_step(t, swa, swa_initial, swa_final)?;
    let swa_change = swa_final - swa_initial;
    if t_90 >= window_start {
        return Err(MetricsError::NotMeasurable {
            metric: METRIC,
            reason: format!(
                "the steady-state window starts at {window_start} s, before the steering-wheel \
                 angle reaches 90 % of its change ({t_90} s): record longer after the step"
            ),
        });
    }
    let response = |name: &'static str, x: &[f64]| {
        step_response(t, x, start, window, t_50, swa_change).map_err(|reason| {
            MetricsError::NotMeasurable {
                metric: METRIC,
                reason: format!("{name}: {reason}"),
            }
        })
    };
    Ok(StepSteerMetrics {
        swa_initial,
        swa_final,
        t_swa_50: t_50,
        swa_rise_time: t_90 - t_10,
        steady_window: [t[window], t[n - 1]],
        yaw_rate: response("yaw rate", yaw_rate)?,
        lateral_acceleration: response("lateral acceleration", ay)?,
    })
}

/// Where the steering-wheel angle passes 10, 50 and 90 % of its change, s, and the first
/// sample at or after the step start (at least 1).
struct StepTimes {
    t_10: f64,
    t_50: f64,
    t_90: f64,
    start: usize,
}

fn locate_step(
    t: &[f64],
    swa: &[f64],
    swa_initial: f64,
    swa_final: f64,
) -> Result<StepTimes, MetricsError> {
    let change = swa_final - swa_initial;
    let scale = swa.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if change.abs() <= 1e-9 * scale {
        return Err(MetricsError::NotMeasurable {
            metric: METRIC,
            reason: "the steering-wheel angle has no step (final value equals initial)".into(),
        });
    }
    let input: Vec<f64> = swa.iter().map(|v| (v - swa_initial) / change).collect();
    let crossing = |level: f64| {
        first_rise_through(t, &input, level, 0).ok_or_else(|| MetricsError::NotMeasurable {
            metric: METRIC,
            reason: format!(
                "the steering-wheel angle never reaches {:.0} % of its change",
                level * 100.0
            ),
        })
    };
    let (t_10, t_50, t_90) = (crossing(0.1)?, crossing(0.5)?, crossing(0.9)?);
    // The step starts where the 10 %–90 % line extrapolates to 0 %.
    let t_start = t_10 - (t_90 - t_10) / 8.0;
    Ok(StepTimes {
        t_10,
        t_50,
        t_90,
        start: t.partition_point(|&tk| tk < t_start).max(1),
    })
}

/// The response of `x` to an input change `input_change` that passes 50 % at `t_50`; samples
/// `..start` are before the step, `window..` the steady state.
fn step_response(
    t: &[f64],
    x: &[f64],
    start: usize,
    window: usize,
    t_50: f64,
    input_change: f64,
) -> Result<StepResponse, String> {
    let initial = mean(&x[..start]);
    let steady_state = mean(&x[window..]);
    let change = steady_state - initial;
    let scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if change.abs() <= 1e-9 * scale {
        return Err("no steady-state change after the step".into());
    }
    let normalised: Vec<f64> = x.iter().map(|v| (v - initial) / change).collect();
    let from = t.partition_point(|&tk| tk < t_50);
    let t_90 = first_rise_through(t, &normalised, 0.9, from)
        .ok_or("never reaches 90 % of its steady-state change")?;

    // The largest sample between the 50 % input time and the steady-state window; a peak only
    // when it is a strict interior maximum above the steady state.
    let mut peak_response_time = None;
    let mut peak = None;
    let mut overshoot = 0.0;
    if window > from + 2 {
        let k = (from..window)
            .max_by(|&a, &b| normalised[a].total_cmp(&normalised[b]))
            .unwrap_or(from);
        if k > from && k + 1 < window && normalised[k] > 1.0 {
            let (t_peak, r_peak) = parabola_vertex(
                [t[k - 1], t[k], t[k + 1]],
                [normalised[k - 1], normalised[k], normalised[k + 1]],
            );
            peak_response_time = Some(t_peak - t_50);
            peak = Some(initial + r_peak * change);
            overshoot = r_peak - 1.0;
        }
    }
    Ok(StepResponse {
        initial,
        steady_state,
        gain: change / input_change,
        response_time: t_90 - t_50,
        peak_response_time,
        peak,
        overshoot,
    })
}

/// Vertex `(t, y)` of the parabola through three points with `y[1]` the largest: refines a
/// sampled maximum to O(h³) instead of the O(h) of the largest sample.
fn parabola_vertex(t: [f64; 3], y: [f64; 3]) -> (f64, f64) {
    let (d0, d2) = (t[1] - t[0], t[1] - t[2]);
    let (e0, e2) = (y[1] - y[0], y[1] - y[2]);
    let denominator = d0 * e2 - d2 * e0;
    if denominator == 0.0 {
        return (t[1], y[1]);
    }
    let t_vertex = t[1] - 0.5 * (d0 * d0 * e2 - d2 * d2 * e0) / denominator;
    // Lagrange interpolation of the three points at the vertex.
    let basis = |i: usize, j: usize, k: usize| {
        (t_vertex - t[j]) * (t_vertex - t[k]) / ((t[i] - t[j]) * (t[i] - t[k]))
    };
    let y_vertex = y[0] * basis(0, 1, 2) + y[1] * basis(1, 0, 2) + y[2] * basis(2, 0, 1);
    (t_vertex, y_vertex)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second-order yaw-rate response `K ωn²/(s² + 2ζωn s + ωn²)` and a first-order
    /// lateral-acceleration response `G/(1 + sτ)` to a steering ramp of amplitude `A` from
    /// `T0` over `TR` seconds, both in closed form (superposition of two ramp responses).
    const T0: f64 = 1.0;
    const TR: f64 = 0.12;
    const K_YAW: f64 = 0.35;
    const ZETA: f64 = 0.45;
    const OMEGA_N: f64 = 2.0 * std::f64::consts::PI * 1.1;
    const G_AY: f64 = 7.0;
    const TAU: f64 = 0.15;

    fn ramp_step(t: f64) -> f64 {
        ((t - T0) / TR).clamp(0.0, 1.0)
    }
    /// Unit-ramp response of the second-order system (checked against the step response by
    /// differentiation when written).
    fn second_order_ramp(t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let omega_d = OMEGA_N * (1.0 - ZETA * ZETA).sqrt();
        t - 2.0 * ZETA / OMEGA_N
            + (-ZETA * OMEGA_N * t).exp()
                * (2.0 * ZETA / OMEGA_N * (omega_d * t).cos()
                    + (2.0 * ZETA * ZETA - 1.0) / omega_d * (omega_d * t).sin())
    }
    fn first_order_ramp(t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        t - TAU * (1.0 - (-t / TAU).exp())
    }
    fn yaw(t: f64) -> f64 {
        K_YAW * (second_order_ramp(t - T0) - second_order_ramp(t - T0 - TR)) / TR
    }
    fn lateral(t: f64) -> f64 {
        G_AY * (first_order_ramp(t - T0) - first_order_ramp(t - T0 - TR)) / TR
    }
    /// Root of `f` in `[a, b]` (sign change) by bisection to round-off.
    fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
        let fa = f(a);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if (f(m) > 0.0) == (fa > 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    }

    fn record(amplitude: f64, dt: f64) -> [Vec<f64>; 4] {
        let t: Vec<f64> = (0..=(8.0 / dt).round() as usize)
            .map(|k| k as f64 * dt)
            .collect();
        let swa = t.iter().map(|&t| amplitude * ramp_step(t)).collect();
        let r = t.iter().map(|&t| amplitude * yaw(t)).collect();
        let ay = t.iter().map(|&t| amplitude * lateral(t)).collect();
        [t, swa, r, ay]
    }

    #[test]
    fn second_and_first_order_responses_match_the_closed_form() {
        let [t, swa, r, ay] = record(0.4, 1e-3);
        let m = step_steer(&t, &swa, &r, &ay).expect("metrics");
        // Analytic references: the yaw rate reaches K (settled to e^{-ζωn 6 s} ~ 1e-6 at the
        // window), 90 % and its first maximum where the ramp response derivative vanishes.
        let t50 = T0 + 0.5 * TR;
        let t90_yaw = bisect(|t| yaw(t) - 0.9 * K_YAW, T0, T0 + 0.5);
        let t_peak = bisect(
            |t| {
                let h = 1e-6;
                yaw(t + h) - yaw(t - h)
            },
            t90_yaw,
            T0 + 1.0,
        );
        let t90_ay = bisect(|t| lateral(t) - 0.9 * G_AY, T0, T0 + 1.0);
        println!(
            "errors: t50 {:.1e}, yaw gain {:.1e}, yaw t90 {:.1e}, yaw peak time {:.1e}, \
             overshoot {:.1e}, ay gain {:.1e}, ay t90 {:.1e}",
            m.t_swa_50 - t50,
            m.yaw_rate.gain / K_YAW - 1.0,
            m.yaw_rate.response_time - (t90_yaw - t50),
            m.yaw_rate.peak_response_time.unwrap_or(f64::NAN) - (t_peak - t50),
            m.yaw_rate.overshoot - (yaw(t_peak) / K_YAW - 1.0),
            m.lateral_acceleration.gain / G_AY - 1.0,
            m.lateral_acceleration.response_time - (t90_ay - t50),
        );
        // Tolerances: times to 1e-6 s (linear interpolation at dt = 1 ms; measured 5.7e-7 s for
        // the yaw rate), 2e-6 s for the parabola-refined peak (measured 8.5e-7 s), gains to 1e-6
        // relative (the settling tail inside the window; measured 1.3e-9).
        assert!((m.t_swa_50 - t50).abs() < 1e-9);
        assert!((m.swa_rise_time - 0.8 * TR).abs() < 1e-9);
        assert!(m.swa_initial.abs() < 1e-15 && (m.swa_final - 0.4).abs() < 1e-14);
        assert!((m.yaw_rate.gain - K_YAW).abs() < 1e-6 * K_YAW);
        assert!((m.yaw_rate.response_time - (t90_yaw - t50)).abs() < 1e-6);
        let peak_time = m.yaw_rate.peak_response_time.expect("overshoot");
        assert!((peak_time - (t_peak - t50)).abs() < 2e-6);
        let overshoot = yaw(t_peak) / K_YAW - 1.0;
        assert!((m.yaw_rate.overshoot - overshoot).abs() < 1e-6);
        assert!((m.yaw_rate.peak.expect("peak") - 0.4 * yaw(t_peak)).abs() < 1e-6);
        assert!((m.lateral_acceleration.gain - G_AY).abs() < 1e-6 * G_AY);
        assert!((m.lateral_acceleration.steady_state - 0.4 * G_AY).abs() < 1e-5);
        assert!((m.lateral_acceleration.response_time - (t90_ay - t50)).abs() < 1e-6);
        assert_eq!(m.lateral_acceleration.peak_response_time, None);
        assert_eq!(m.lateral_acceleration.overshoot, 0.0);
    }

    #[test]
    fn sensor_noise_moves_the_results_by_its_own_size() {
        // Uniform noise (fixed linear congruential sequence) of ±0.1 deg on the steering-wheel
        // angle, ±1.4 % of the steady yaw rate and ±0.3 % of the steady lateral acceleration,
        // at 1 kHz: a measured record before the low-pass filtering ISO 7401 asks for.
        let [t, swa, r, ay] = record(0.4, 1e-3);
        let mut state: u64 = 2024;
        let mut noise = |amplitude: f64| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            amplitude * (2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0)
        };
        let noisy = |x: &[f64], amplitude: f64, noise: &mut dyn FnMut(f64) -> f64| {
            x.iter().map(|v| v + noise(amplitude)).collect::<Vec<f64>>()
        };
        let swa_n = noisy(&swa, 0.1f64.to_radians(), &mut noise);
        let r_n = noisy(&r, 0.002, &mut noise);
        let ay_n = noisy(&ay, 0.01, &mut noise);
        let clean = step_steer(&t, &swa, &r, &ay).expect("clean");
        let m = step_steer(&t, &swa_n, &r_n, &ay_n).expect("noisy");
        let peak = |m: &StepSteerMetrics| m.yaw_rate.peak_response_time.unwrap_or(f64::NAN);
        println!(
            "noise: yaw gain {:.1e} rel, yaw t90 {:.1e} s, peak time {:.1e} s, overshoot {:.1e}, \
             ay t90 {:.1e} s",
            m.yaw_rate.gain / clean.yaw_rate.gain - 1.0,
            m.yaw_rate.response_time - clean.yaw_rate.response_time,
            peak(&m) - peak(&clean),
            m.yaw_rate.overshoot - clean.yaw_rate.overshoot,
            m.lateral_acceleration.response_time - clean.lateral_acceleration.response_time,
        );
        assert!((m.yaw_rate.gain / clean.yaw_rate.gain - 1.0).abs() < 1e-3);
        assert!((m.lateral_acceleration.gain / clean.lateral_acceleration.gain - 1.0).abs() < 1e-3);
        assert!((m.t_swa_50 - clean.t_swa_50).abs() < 2e-3);
        assert!((m.yaw_rate.response_time - clean.yaw_rate.response_time).abs() < 5e-3);
        assert!(
            (m.lateral_acceleration.response_time - clean.lateral_acceleration.response_time).abs()
                < 5e-3
        );
        // Measured: gain 2.2e-4 relative, yaw t90 0.3 ms, ay t90 1.1 ms. The maximum of a
        // noisy flat peak is biased up by up to the noise amplitude (overshoot +0.012) and its
        // time scatters over the flat top (18 ms): filter measured data first.
        assert!((m.yaw_rate.overshoot - clean.yaw_rate.overshoot).abs() < 0.02);
        assert!((peak(&m) - peak(&clean)).abs() < 0.06);
    }

    #[test]
    fn left_and_right_steps_are_symmetric() {
        let [t, swa, r, ay] = record(0.4, 2e-3);
        let left = step_steer(&t, &swa, &r, &ay).expect("left");
        let neg = |x: &[f64]| x.iter().map(|v| -v).collect::<Vec<f64>>();
        let right = step_steer(&t, &neg(&swa), &neg(&r), &neg(&ay)).expect("right");
        assert_eq!(left.t_swa_50, right.t_swa_50);
        assert_eq!(left.yaw_rate.gain, right.yaw_rate.gain);
        assert_eq!(left.yaw_rate.response_time, right.yaw_rate.response_time);
        assert_eq!(
            left.yaw_rate.peak_response_time,
            right.yaw_rate.peak_response_time
        );
        assert_eq!(left.yaw_rate.overshoot, right.yaw_rate.overshoot);
        assert_eq!(left.yaw_rate.steady_state, -right.yaw_rate.steady_state);
        assert_eq!(
            left.lateral_acceleration.response_time,
            right.lateral_acceleration.response_time
        );
    }

    #[test]
    fn offsets_before_the_step_are_removed() {
        let [t, swa, r, ay] = record(0.2, 2e-3);
        let shift = |x: &[f64], c: f64| x.iter().map(|v| v + c).collect::<Vec<f64>>();
        let base = step_steer(&t, &swa, &r, &ay).expect("base");
        let m = step_steer(
            &t,
            &shift(&swa, 0.01),
            &shift(&r, -0.002),
            &shift(&ay, 0.05),
        )
        .expect("offset");
        assert!((m.swa_initial - 0.01).abs() < 1e-15);
        assert!((m.yaw_rate.gain - base.yaw_rate.gain).abs() < 1e-12);
        assert!((m.yaw_rate.response_time - base.yaw_rate.response_time).abs() < 1e-12);
        assert!((m.lateral_acceleration.initial - 0.05).abs() < 1e-15);
    }

    #[test]
    fn bad_records_are_errors() {
        let [t, swa, r, ay] = record(0.2, 1e-2);
        let zeros = vec![0.0; t.len()];
        assert!(matches!(
            step_steer(&t, &zeros, &r, &ay),
            Err(MetricsError::NotMeasurable { .. })
        ));
        assert!(matches!(
            step_steer(&t, &swa, &zeros, &ay),
            Err(MetricsError::NotMeasurable { .. })
        ));
        assert!(matches!(
            step_steer(&t[..10], &swa, &r, &ay),
            Err(MetricsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            step_steer(&t[..2], &swa[..2], &r[..2], &ay[..2]),
            Err(MetricsError::TooShort { .. })
        ));
        let mut nan = r.clone();
        nan[5] = f64::NAN;
        assert!(matches!(
            step_steer(&t, &swa, &nan, &ay),
            Err(MetricsError::NonFinite {
                signal: "yaw_rate",
                index: 5,
                ..
            })
        ));
        // A window reaching back before the input settles.
        let long = StepSteerOptions { steady_window: 7.5 };
        assert!(matches!(
            step_steer_with(&t, &swa, &r, &ay, &long),
            Err(MetricsError::NotMeasurable { .. })
        ));
        let negative = StepSteerOptions {
            steady_window: -1.0,
        };
        assert!(matches!(
            step_steer_with(&t, &swa, &r, &ay, &negative),
            Err(MetricsError::InvalidParameter { .. })
        ));
    }
}
