//! ISO 7401 step steer at constant speed: straight running, then the steering wheel turned to
//! `swa` at the rate `rate` and held.
//!
//! The rate rises from 0 to `rate` and falls back with smoothstep corners of duration
//! `τ_c = CORNER_FRACTION · swa / rate` each, with a plateau in between, so the angle reaches
//! `swa` exactly at `t_start + (1 + CORNER_FRACTION) swa / rate` and the angle, rate and a
//! finite acceleration are exact (no finite differences).

use serde::Serialize;

use super::profile::{smoothstep, smoothstep_integral};
use super::{check_positive, ManeuverError, ManeuverRun};
use crate::metrics::{step_steer, StepSteerMetrics};
use vdyn_formulation::signal::InputSample;

/// Each corner of the rate profile lasts this fraction of the nominal ramp time `swa / rate`.
pub const CORNER_FRACTION: f64 = 0.2;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSteer {
    /// Target speed, m/s.
    pub speed: f64,
    /// Final steering-wheel angle, rad (positive: left).
    pub swa: f64,
    /// Largest steering-wheel rate, rad/s (positive).
    pub rate: f64,
    /// Start of the step, s.
    pub t_start: f64,
    /// Length of the run, s.
    pub duration: f64,
}

/// ISO 7401 recommends 200–500 deg/s; 400 deg/s is the CLI default.
pub const DEFAULT_RATE_DEG_S: f64 = 400.0;
/// Straight running before the step, s.
pub const DEFAULT_T_START: f64 = 1.0;
/// Held steer after the step, s (the metrics' steady-state window is the last 1 s).
pub const DEFAULT_HOLD: f64 = 4.0;

impl StepSteer {
    pub fn new(speed: f64, swa: f64, rate: f64) -> Result<StepSteer, ManeuverError> {
        check_positive("speed", speed)?;
        check_positive("rate", rate)?;
        if !swa.is_finite() || swa == 0.0 {
            return Err(ManeuverError::Parameter {
                name: "swa",
                value: swa,
                requirement: "must be a finite, non-zero steering-wheel angle",
            });
        }
        let ramp = (1.0 + CORNER_FRACTION) * swa.abs() / rate;
        Ok(StepSteer {
            speed,
            swa,
            rate,
            t_start: DEFAULT_T_START,
            duration: DEFAULT_T_START + ramp + DEFAULT_HOLD,
        })
    }

    /// Time at which the angle reaches `swa`.
    pub fn t_end(&self) -> f64 {
        self.t_start + (1.0 + CORNER_FRACTION) * self.swa.abs() / self.rate
    }

    /// Steering-wheel angle, rate and acceleration at `t`.
    pub fn steering(&self, t: f64) -> InputSample {
        let sign = self.swa.signum();
        let r = self.rate;
        let corner = CORNER_FRACTION * self.swa.abs() / r;
        let plateau = self.swa.abs() / r - corner;
        let tau = t - self.t_start;
        if tau >= corner + plateau + corner {
            // held (and exact: no cancellation of the two integrals' ramps)
            return InputSample::constant(self.swa);
        }
        // Rate profile r·(s(τ/τc) − s((τ − τc − T_p)/τc)): the rise and the mirrored fall.
        let u_up = tau / corner;
        let u_down = (tau - corner - plateau) / corner;
        let (s_up, ds_up, _) = smoothstep(u_up);
        let (s_down, ds_down, _) = smoothstep(u_down);
        let value = r * corner * (smoothstep_integral(u_up) - smoothstep_integral(u_down));
        let rate = r * (s_up - s_down);
        let accel = r * (ds_up - ds_down) / corner;
        InputSample {
            value: sign * value,
            rate: sign * rate,
            accel: sign * accel,
        }
    }
}

/// Step-steer metrics (ISO 7401) of a run, with the speed it was run at.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepSteerReport {
    pub speed: f64,
    #[serde(flatten)]
    pub metrics: StepSteerMetrics,
}

pub fn metrics(run: &ManeuverRun, speed: f64) -> Result<StepSteerReport, ManeuverError> {
    let metrics = step_steer(
        run.column("t")?,
        run.column("steering_wheel_angle")?,
        run.column("yaw_rate")?,
        run.column("ay")?,
    )?;
    Ok(StepSteerReport { speed, metrics })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_reaches_the_target_at_the_given_rate_with_exact_derivatives() {
        let deg = std::f64::consts::PI / 180.0;
        for swa in [22.0 * deg, -22.0 * deg, 90.0 * deg] {
            let s = StepSteer::new(80.0 / 3.6, swa, 400.0 * deg).unwrap();
            assert_eq!(s.steering(0.0), InputSample::default());
            assert_eq!(s.steering(s.t_start), InputSample::default());
            let end = s.steering(s.t_end());
            assert!(
                (end.value - swa).abs() < 1e-15 * swa.abs().max(1.0),
                "{end:?}"
            );
            assert_eq!((end.rate, end.accel), (0.0, 0.0));
            assert!((s.steering(s.duration).value - swa).abs() < 1e-14 * swa.abs());
            // the peak rate is `rate`, held on the plateau
            let mid = s.steering(0.5 * (s.t_start + s.t_end()));
            assert!((mid.rate - swa.signum() * 400.0 * deg).abs() < 1e-12);
            let h = 1e-7;
            let mut peak: f64 = 0.0;
            for k in 1..2000 {
                let t = s.t_start + (s.t_end() - s.t_start) * k as f64 / 2000.0;
                let (a, b, c) = (s.steering(t - h), s.steering(t), s.steering(t + h));
                assert!(
                    (b.rate - (c.value - a.value) / (2.0 * h)).abs() < 1e-6,
                    "t = {t}"
                );
                assert!(
                    (b.accel - (c.rate - a.rate) / (2.0 * h)).abs() < 1e-3 * b.accel.abs().max(1.0),
                    "t = {t}"
                );
                peak = peak.max(b.rate.abs());
            }
            assert!(peak <= 400.0 * deg * (1.0 + 1e-12));
        }
    }

    #[test]
    fn rejects_zero_or_non_finite_parameters() {
        assert!(StepSteer::new(20.0, 0.0, 1.0).is_err());
        assert!(StepSteer::new(20.0, 0.1, 0.0).is_err());
        assert!(StepSteer::new(-1.0, 0.1, 1.0).is_err());
        assert!(StepSteer::new(20.0, f64::NAN, 1.0).is_err());
    }
}
