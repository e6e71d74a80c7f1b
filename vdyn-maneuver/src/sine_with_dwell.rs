//! Sine with dwell, the ESC test of FMVSS 126 (S7.9) and UN R140 / ECE R13-H Annex 9: from
//! straight running at `speed` (80 km/h), the throttle released at the beginning of steer
//! (BOS), one period of a `frequency` (0.7 Hz) sine of `amplitude` with a `dwell` (500 ms)
//! held at the second peak, then the wheel held straight. The steering program is exact
//! (angle, rate, acceleration): `A sin ωτ` up to `τ = 3/(4f)`, `−A` for the dwell, `A sin
//! ω(τ − dwell)` up to the completion of steer (COS, `τ = 1/f + dwell`). The rate jumps from
//! 0 to `Aω` at BOS, as with the standard's steering machine.
//!
//! Metrics (FMVSS 126 S5.2, S5.3): the yaw rate 1.0 s and 1.75 s after COS as ratios of the
//! peak yaw rate after the steering reversal (at most 35 % and 20 % for a stable vehicle),
//! and the lateral displacement of the CoG 1.07 s after BOS (at least 1.83 m for a gross
//! vehicle mass up to 3500 kg); with the peak sideslip, which says whether the vehicle spun.

use serde::Serialize;

use super::{check_positive, ManeuverError, ManeuverRun};
use vdyn_formulation::signal::InputSample;

/// FMVSS 126 S7.9.1: 0.7 Hz.
pub const DEFAULT_FREQUENCY: f64 = 0.7;
/// FMVSS 126 S7.9.1: 500 ms at the second peak.
pub const DEFAULT_DWELL: f64 = 0.5;
/// Straight running before BOS, s.
pub const DEFAULT_T_START: f64 = 1.0;
/// Held straight after COS, s (the last metric is at COS + 1.75 s).
pub const DEFAULT_HOLD: f64 = 3.0;
/// Yaw-rate ratio times after COS, s (S5.2.1, S5.2.2).
pub const RATIO_TIMES: [f64; 2] = [1.0, 1.75];
/// Lateral displacement time after BOS, s (S5.3).
pub const DISPLACEMENT_TIME: f64 = 1.07;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineWithDwell {
    /// Entry speed, m/s (held until BOS).
    pub speed: f64,
    /// Steering-wheel amplitude, rad (positive: left first).
    pub amplitude: f64,
    pub frequency: f64,
    pub dwell: f64,
    /// BOS, s.
    pub t_start: f64,
    /// Length of the run, s.
    pub duration: f64,
}

impl SineWithDwell {
    pub fn new(
        speed: f64,
        amplitude: f64,
        frequency: f64,
        dwell: f64,
    ) -> Result<SineWithDwell, ManeuverError> {
        check_positive("speed", speed)?;
        check_positive("frequency", frequency)?;
        if !(dwell.is_finite() && dwell >= 0.0) {
            return Err(ManeuverError::Parameter {
                name: "dwell",
                value: dwell,
                requirement: "must be a finite time ≥ 0",
            });
        }
        if !amplitude.is_finite() || amplitude == 0.0 {
            return Err(ManeuverError::Parameter {
                name: "amplitude",
                value: amplitude,
                requirement: "must be a finite, non-zero steering-wheel angle",
            });
        }
        let mut m = SineWithDwell {
            speed,
            amplitude,
            frequency,
            dwell,
            t_start: DEFAULT_T_START,
            duration: 0.0,
        };
        m.duration = m.t_completion() + DEFAULT_HOLD;
        Ok(m)
    }

    /// Completion of steer (COS), s.
    pub fn t_completion(&self) -> f64 {
        self.t_start + 1.0 / self.frequency + self.dwell
    }

    /// Steering-wheel angle, rate and acceleration at `t`.
    pub fn steering(&self, t: f64) -> InputSample {
        let tau = t - self.t_start;
        let quarter = 0.25 / self.frequency;
        let period = 1.0 / self.frequency;
        let a = self.amplitude;
        let omega = 2.0 * std::f64::consts::PI * self.frequency;
        let sine = |tau: f64| {
            let (s, c) = (omega * tau).sin_cos();
            InputSample {
                value: a * s,
                rate: a * omega * c,
                accel: -a * omega * omega * s,
            }
        };
        if tau <= 0.0 || tau >= period + self.dwell {
            InputSample::default()
        } else if tau < 3.0 * quarter {
            sine(tau)
        } else if tau < 3.0 * quarter + self.dwell {
            InputSample::constant(-a)
        } else {
            sine(tau - self.dwell)
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SineWithDwellReport {
    /// Entry speed, m/s.
    pub speed: f64,
    pub amplitude: f64,
    /// Peak yaw rate after the steering reversal (the sign of the second steer), rad/s.
    pub peak_yaw_rate: f64,
    /// Yaw rate 1.0 s after COS over the peak (FMVSS 126: ≤ 0.35).
    pub yaw_rate_ratio_1_0: f64,
    /// Yaw rate 1.75 s after COS over the peak (FMVSS 126: ≤ 0.20).
    pub yaw_rate_ratio_1_75: f64,
    /// Lateral displacement of the CoG 1.07 s after BOS toward the first steer, m.
    pub lateral_displacement: f64,
    /// Peak |sideslip| after BOS, rad (beyond π/2 the vehicle spun).
    pub peak_sideslip: f64,
}

/// `column` at time `at` by linear interpolation (`None` outside the run).
fn at_time(t: &[f64], column: &[f64], at: f64) -> Option<f64> {
    let k = t.partition_point(|&x| x < at);
    if k == 0 {
        return (t.first() == Some(&at)).then(|| column[0]);
    }
    if k >= t.len() {
        return None;
    }
    let w = (at - t[k - 1]) / (t[k] - t[k - 1]);
    Some(column[k - 1] + w * (column[k] - column[k - 1]))
}

pub fn metrics(run: &ManeuverRun, m: &SineWithDwell) -> Result<SineWithDwellReport, ManeuverError> {
    let t = run.column("t")?;
    let yaw_rate = run.column("yaw_rate")?;
    let short = |what: &'static str, at: f64| ManeuverError::Parameter {
        name: what,
        value: at,
        requirement: "is after the end of the run",
    };
    let cos = m.t_completion();
    // The steering reversal: the sine changes sign half a period after BOS; the peak yaw
    // rate of the second steer's sign is taken from there to 1 s after COS.
    let reversal = m.t_start + 0.5 / m.frequency;
    let second = -m.amplitude.signum();
    let peak_yaw_rate = t
        .iter()
        .zip(yaw_rate)
        .filter(|(t, _)| **t >= reversal && **t <= cos + RATIO_TIMES[0])
        .map(|(_, r)| second * r)
        .fold(0.0, f64::max);
    let ratio = |after: f64, name: &'static str| -> Result<f64, ManeuverError> {
        let r = at_time(t, yaw_rate, cos + after).ok_or_else(|| short(name, cos + after))?;
        Ok(if peak_yaw_rate > 0.0 {
            second * r / peak_yaw_rate
        } else {
            f64::INFINITY
        })
    };
    let (x, y, yaw) = (run.column("x")?, run.column("y")?, run.column("yaw")?);
    let bos = |c: &[f64]| at_time(t, c, m.t_start).ok_or_else(|| short("BOS", m.t_start));
    let (x0, y0, yaw0) = (bos(x)?, bos(y)?, bos(yaw)?);
    let at = m.t_start + DISPLACEMENT_TIME;
    let (xd, yd) = (
        at_time(t, x, at).ok_or_else(|| short("BOS + 1.07 s", at))?,
        at_time(t, y, at).ok_or_else(|| short("BOS + 1.07 s", at))?,
    );
    // Across the initial heading, positive toward the first steer.
    let lateral = -(xd - x0) * yaw0.sin() + (yd - y0) * yaw0.cos();
    Ok(SineWithDwellReport {
        speed: m.speed,
        amplitude: m.amplitude,
        peak_yaw_rate,
        yaw_rate_ratio_1_0: ratio(RATIO_TIMES[0], "COS + 1.0 s")?,
        yaw_rate_ratio_1_75: ratio(RATIO_TIMES[1], "COS + 1.75 s")?,
        lateral_displacement: m.amplitude.signum() * lateral,
        peak_sideslip: crate::j_turn::peak_after(t, run.column("sideslip")?, m.t_start),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_period_with_the_dwell_at_the_second_peak_exact_derivatives() {
        let deg = std::f64::consts::PI / 180.0;
        let m = SineWithDwell::new(80.0 / 3.6, 90.0 * deg, 0.7, 0.5).unwrap();
        let q = 0.25 / 0.7;
        assert!((m.t_completion() - (1.0 + 1.0 / 0.7 + 0.5)).abs() < 1e-12);
        assert!((m.steering(1.0 + q).value - 90.0 * deg).abs() < 1e-12);
        for tau in [3.0 * q, 3.0 * q + 0.25, 3.0 * q + 0.5 - 1e-9] {
            assert!(
                (m.steering(1.0 + tau).value + 90.0 * deg).abs() < 1e-9,
                "{tau}"
            );
        }
        assert_eq!(m.steering(m.t_completion() + 0.1), InputSample::default());
        assert_eq!(m.steering(0.9), InputSample::default());
        // continuous angle everywhere, derivatives by central differences off the joints
        let h = 1e-7;
        for k in 1..4000 {
            let t = 1.0 + (m.t_completion() - 1.0) * k as f64 / 4000.0;
            let (a, b, c) = (m.steering(t - h), m.steering(t), m.steering(t + h));
            assert!((c.value - a.value).abs() < 1e-5, "t = {t}");
            let near_joint = [3.0 * q, 3.0 * q + 0.5]
                .iter()
                .any(|j| (t - 1.0 - j).abs() < 1e-6);
            if !near_joint {
                assert!(
                    (b.rate - (c.value - a.value) / (2.0 * h)).abs() < 1e-5,
                    "t = {t}"
                );
                assert!(
                    (b.accel - (c.rate - a.rate) / (2.0 * h)).abs() < 1e-3,
                    "t = {t}"
                );
            }
        }
        assert!(SineWithDwell::new(20.0, 0.0, 0.7, 0.5).is_err());
        assert!(SineWithDwell::new(20.0, 1.0, 0.7, -0.1).is_err());
    }

    #[test]
    fn values_between_samples_are_interpolated() {
        let t = [0.0, 1.0, 2.0];
        let c = [0.0, 10.0, 30.0];
        assert_eq!(at_time(&t, &c, 1.5), Some(20.0));
        assert_eq!(at_time(&t, &c, 0.0), Some(0.0));
        assert_eq!(at_time(&t, &c, 2.5), None);
    }
}
