//! ISO 4138 steady-state circular driving, constant-speed method with a slow steering ramp:
//! understeer gradient in the linear range and the maximum lateral acceleration.
//!
//! The road-wheel steer angle `δ = SWA / steering_ratio` of a vehicle in quasi-steady
//! cornering satisfies `δ = L ρ + K_us a_y` (ρ the path curvature, L the wheelbase), so
//! `K_us = dδ/da_y − L dρ/da_y`. The curvature is `ρ = r / v` when the yaw rate is given and
//! `ρ = a_y / v²` (steady state) otherwise, where `dρ/da_y = 1/v²`.
//!
//! **Linear range**: the samples before the lateral-acceleration maximum with
//! `|a_y| ≤ min(linear_limit, linear_fraction · max |a_y|)`, by default
//! `min(4 m/s², 0.5 · max |a_y|)`; `δ` (and `ρ`) are fitted against `a_y` by least squares with
//! an intercept (absorbing sensor offsets).
//!
//! **Maximum lateral acceleration**: the largest `|a_y|` after a centred moving average over
//! `2 h + 1` samples, `h = max(1, n / 200)` by default (0.5 % of the record on each side),
//! which keeps a single noisy sample from being taken as the limit. Left (negative) ramps give
//! the same gradients and the same (positive) maximum.

use serde::Serialize;

use super::signal::{fit_line, require_finite, require_positive, require_signal};
use super::MetricsError;

const METRIC: &str = "ramp steer";
/// Standard gravity, m/s² (for the deg/g form of the understeer gradient).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Tunable parts of the evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampSteerOptions {
    /// Upper bound of `|a_y|` in the linear range, m/s².
    pub linear_limit: f64,
    /// Upper bound of `|a_y|` in the linear range as a fraction of the maximum.
    pub linear_fraction: f64,
    /// Half-width of the moving average for the maximum, samples; `None`: `max(1, n/200)`.
    pub smoothing_half_width: Option<usize>,
}

impl Default for RampSteerOptions {
    fn default() -> Self {
        RampSteerOptions {
            linear_limit: 4.0,
            linear_fraction: 0.5,
            smoothing_half_width: None,
        }
    }
}

/// ISO 4138 ramp-steer metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RampSteerMetrics {
    /// The `|a_y|` bound of the linear range actually used, m/s².
    pub linear_limit: f64,
    /// Samples in the linear-range fit.
    pub linear_samples: usize,
    /// Steering-wheel angle gradient `dSWA/da_y`, rad/(m/s²).
    pub swa_gradient: f64,
    /// Road-wheel steer-angle gradient `dδ/da_y`, rad/(m/s²).
    pub steer_gradient: f64,
    /// Kinematic (Ackermann) part `L dρ/da_y`, rad/(m/s²).
    pub ackermann_gradient: f64,
    /// Understeer gradient `K_us`, rad/(m/s²); positive understeers.
    pub understeer_gradient: f64,
    /// Understeer gradient in deg/g.
    pub understeer_gradient_deg_per_g: f64,
    /// Steering-wheel angle of the linear fit at zero lateral acceleration (sensor or
    /// alignment offset), rad.
    pub swa_offset: f64,
    /// RMS residual of the `δ(a_y)` fit, rad.
    pub steer_fit_rms: f64,
    /// Maximum `|a_y|` of the smoothed signal, m/s².
    pub max_lateral_acceleration: f64,
    /// Steering-wheel angle at that maximum, rad.
    pub swa_at_max_lateral_acceleration: f64,
}

/// [`ramp_steer_with`] with the default options.
pub fn ramp_steer(
    swa: &[f64],
    ay: &[f64],
    yaw_rate: Option<&[f64]>,
    speed: f64,
    steering_ratio: f64,
    wheelbase: f64,
) -> Result<RampSteerMetrics, MetricsError> {
    let options = RampSteerOptions::default();
    ramp_steer_with(
        swa,
        ay,
        yaw_rate,
        speed,
        steering_ratio,
        wheelbase,
        &options,
    )
}

/// Ramp-steer metrics of a record of steering-wheel angle `swa` (rad), lateral acceleration
/// `ay` (m/s²) and optionally yaw rate (rad/s), at constant `speed` (m/s), for a vehicle of
/// overall `steering_ratio` (SWA / road-wheel angle) and `wheelbase` (m).
pub fn ramp_steer_with(
    swa: &[f64],
    ay: &[f64],
    yaw_rate: Option<&[f64]>,
    speed: f64,
    steering_ratio: f64,
    wheelbase: f64,
    options: &RampSteerOptions,
) -> Result<RampSteerMetrics, MetricsError> {
    require_finite("swa", swa, 4)?;
    require_signal("ay", ay, "swa", swa.len())?;
    if let Some(r) = yaw_rate {
        require_signal("yaw_rate", r, "swa", swa.len())?;
    }
    require_positive("speed", speed)?;
    require_positive("steering_ratio", steering_ratio)?;
    require_positive("wheelbase", wheelbase)?;
    require_positive("linear_limit", options.linear_limit)?;
    require_positive("linear_fraction", options.linear_fraction)?;
    let n = swa.len();

    let h = options.smoothing_half_width.unwrap_or((n / 200).max(1));
    let smoothed = moving_average(ay, h);
    let peak = (0..n)
        .max_by(|&a, &b| smoothed[a].abs().total_cmp(&smoothed[b].abs()))
        .unwrap_or(0);
    let max_lateral_acceleration = smoothed[peak].abs();
    if max_lateral_acceleration <= 0.0 {
        return Err(MetricsError::NotMeasurable {
            metric: METRIC,
            reason: "the lateral acceleration is zero throughout".into(),
        });
    }

    let linear_limit = options
        .linear_limit
        .min(options.linear_fraction * max_lateral_acceleration);
    let linear: Vec<usize> = (0..peak).filter(|&k| ay[k].abs() <= linear_limit).collect();
    let delta: Vec<f64> = swa.iter().map(|s| s / steering_ratio).collect();
    let not_linear = || MetricsError::NotMeasurable {
        metric: METRIC,
        reason: format!(
            "{} samples with |ay| <= {linear_limit} m/s² before the maximum: too few or all at \
             one lateral acceleration for the linear-range fit",
            linear.len()
        ),
    };
    if linear.len() < 3 {
        return Err(not_linear());
    }
    let steer = fit_line(ay, &delta, &linear).ok_or_else(not_linear)?;
    let ackermann_gradient = match yaw_rate {
        Some(r) => {
            let curvature: Vec<f64> = r.iter().map(|r| r / speed).collect();
            wheelbase
                * fit_line(ay, &curvature, &linear)
                    .ok_or_else(not_linear)?
                    .slope
        }
        None => wheelbase / (speed * speed),
    };
    let understeer_gradient = steer.slope - ackermann_gradient;
    Ok(RampSteerMetrics {
        linear_limit,
        linear_samples: linear.len(),
        swa_gradient: steer.slope * steering_ratio,
        steer_gradient: steer.slope,
        ackermann_gradient,
        understeer_gradient,
        understeer_gradient_deg_per_g: understeer_gradient.to_degrees() * STANDARD_GRAVITY,
        swa_offset: steer.intercept * steering_ratio,
        steer_fit_rms: steer.rms_residual,
        max_lateral_acceleration,
        swa_at_max_lateral_acceleration: swa[peak],
    })
}

/// Centred moving average over `2 h + 1` samples, shrunk symmetrically near the ends.
fn moving_average(x: &[f64], h: usize) -> Vec<f64> {
    let n = x.len();
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for v in x {
        prefix.push(prefix[prefix.len() - 1] + v);
    }
    (0..n)
        .map(|k| {
            let w = h.min(k).min(n - 1 - k);
            (prefix[k + w + 1] - prefix[k - w]) / (2 * w + 1) as f64
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEED: f64 = 80.0 / 3.6;
    const RATIO: f64 = 16.0;
    const WHEELBASE: f64 = 3.2;
    const K_US: f64 = 0.0035; // rad/(m/s²) ≈ 1.97 deg/g
    const A_KNEE: f64 = 5.0;
    const A_MAX: f64 = 7.5;

    /// A slow steering ramp and a vehicle whose lateral acceleration is exactly linear in the
    /// steer angle, `δ = (L/v² + K_us) a_y`, up to `A_KNEE`, then a parabola with the same
    /// slope there reaching `A_MAX` and falling after (the limit).
    fn ramp(sign: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let gradient = WHEELBASE / (SPEED * SPEED) + K_US;
        let delta_knee = gradient * A_KNEE;
        // a = A_KNEE + s (δ − δk) − c (δ − δk)², s = 1/gradient, peak A_MAX at δk + s/(2c).
        let s = 1.0 / gradient;
        let c = s * s / (4.0 * (A_MAX - A_KNEE));
        let n = 6001;
        let swa: Vec<f64> = (0..n)
            .map(|k| sign * RATIO * 3.0 * delta_knee * k as f64 / (n - 1) as f64)
            .collect();
        let ay: Vec<f64> = swa
            .iter()
            .map(|&w| {
                let d = w.abs() / RATIO;
                let a = if d <= delta_knee {
                    s * d
                } else {
                    A_KNEE + s * (d - delta_knee) - c * (d - delta_knee).powi(2)
                };
                sign * a
            })
            .collect();
        let r = ay.iter().map(|a| a / SPEED).collect();
        (swa, ay, r)
    }

    #[test]
    fn recovers_the_understeer_gradient_and_the_limit() {
        for sign in [1.0, -1.0] {
            let (swa, ay, r) = ramp(sign);
            for yaw_rate in [None, Some(r.as_slice())] {
                let m = ramp_steer(&swa, &ay, yaw_rate, SPEED, RATIO, WHEELBASE).expect("ramp");
                let gradient = WHEELBASE / (SPEED * SPEED) + K_US;
                let swa_peak = RATIO * (gradient * A_KNEE + 2.0 * gradient * (A_MAX - A_KNEE));
                // Linear range: min(4, 0.5 · ~7.5) = 3.75 m/s², exactly linear data.
                assert!((m.linear_limit - 0.5 * m.max_lateral_acceleration).abs() < 1e-15);
                assert!((m.understeer_gradient - K_US).abs() < 1e-12 * K_US.max(1.0));
                let deg_per_g = K_US.to_degrees() * STANDARD_GRAVITY;
                assert!((m.understeer_gradient_deg_per_g - deg_per_g).abs() < 1e-9);
                assert!(m.steer_fit_rms < 1e-15 && m.swa_offset.abs() < 1e-15);
                // Averaging the parabola a = A_MAX − c (δ − δp)² over ±h samples of spacing Δδ
                // centred on its vertex (a sample here) lowers it by c Δδ² h (h + 1) / 3.
                let h = (swa.len() / 200) as f64;
                let step = 3.0 * gradient * A_KNEE / (swa.len() - 1) as f64;
                let c = 1.0 / (gradient * gradient * 4.0 * (A_MAX - A_KNEE));
                let smoothed_max = A_MAX - c * step * step * h * (h + 1.0) / 3.0;
                println!(
                    "K_us error {:.1e}, max ay error {:.1e} m/s² ({:.1e} from A_MAX), SWA at \
                     max error {:.1e} rad",
                    m.understeer_gradient - K_US,
                    m.max_lateral_acceleration - smoothed_max,
                    m.max_lateral_acceleration - A_MAX,
                    m.swa_at_max_lateral_acceleration - sign * swa_peak
                );
                assert!((m.max_lateral_acceleration - smoothed_max).abs() < 1e-9);
                assert!((m.max_lateral_acceleration - A_MAX).abs() < 3e-4);
                // The vertex is the sample k = 4000 of the ramp.
                assert!((m.swa_at_max_lateral_acceleration - sign * swa_peak).abs() < 1e-12);
                assert!((m.swa_gradient - RATIO * gradient).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn an_oversteering_yaw_rate_changes_the_kinematic_part() {
        // A yaw rate 2 % above the steady value a_y / v (a vehicle not yet in steady state):
        // L dρ/da_y = 1.02 L / v², K_us lower by 0.02 L / v².
        let (swa, ay, r) = ramp(1.0);
        let r: Vec<f64> = r.iter().map(|r| 1.02 * r).collect();
        let m = ramp_steer(&swa, &ay, Some(&r), SPEED, RATIO, WHEELBASE).expect("ramp");
        let expected = K_US - 0.02 * WHEELBASE / (SPEED * SPEED);
        assert!((m.understeer_gradient - expected).abs() < 1e-12);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let (swa, ay, r) = ramp(1.0);
        assert!(matches!(
            ramp_steer(&swa, &ay, Some(&r[1..]), SPEED, RATIO, WHEELBASE),
            Err(MetricsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            ramp_steer(&swa, &ay, None, 0.0, RATIO, WHEELBASE),
            Err(MetricsError::InvalidParameter { .. })
        ));
        assert!(matches!(
            ramp_steer(&swa, &ay, None, SPEED, f64::INFINITY, WHEELBASE),
            Err(MetricsError::InvalidParameter { .. })
        ));
        let zeros = vec![0.0; swa.len()];
        assert!(matches!(
            ramp_steer(&swa, &zeros, None, SPEED, RATIO, WHEELBASE),
            Err(MetricsError::NotMeasurable { .. })
        ));
        // The maximum in the first samples leaves no linear range.
        let falling: Vec<f64> = ay.iter().rev().copied().collect();
        assert!(matches!(
            ramp_steer(&swa, &falling, None, SPEED, RATIO, WHEELBASE),
            Err(MetricsError::NotMeasurable { .. })
        ));
        assert!(matches!(
            ramp_steer(&swa[..3], &ay[..3], None, SPEED, RATIO, WHEELBASE),
            Err(MetricsError::TooShort { .. })
        ));
    }

    #[test]
    fn moving_average_keeps_a_line_and_shrinks_at_the_ends() {
        let x: Vec<f64> = (0..10).map(|k| 2.0 * k as f64 + 1.0).collect();
        let y = moving_average(&x, 3);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-14);
        }
    }
}
