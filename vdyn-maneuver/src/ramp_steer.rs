//! ISO 4138 steady-state circular driving, constant-speed method: the steering-wheel angle
//! ramps slowly at `rate` (a smoothstep corner of [`START_CORNER`] at the start keeps the
//! acceleration finite) while the speed controller holds the speed, until the adhesion limit
//! (see [`AdhesionLimit`]).

use serde::Serialize;

use super::profile::{smoothstep, smoothstep_integral};
use super::{check_positive, ManeuverError, ManeuverRun};
use crate::metrics::{ramp_steer, RampSteerMetrics};
use vdyn_formulation::signal::InputSample;

/// Duration of the smoothstep corner at the start of the ramp, s.
pub const START_CORNER: f64 = 0.5;
/// Straight running before the ramp, s.
pub const DEFAULT_T_START: f64 = 1.0;
/// ISO 4138 slow ramp: the CLI default is 4 deg/s of steering-wheel angle.
pub const DEFAULT_RATE_DEG_S: f64 = 4.0;
/// The ramp ends at the latest at this steering-wheel angle (two turns), rad.
pub const MAX_SWA: f64 = 4.0 * std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampSteer {
    /// Target speed, m/s.
    pub speed: f64,
    /// Steering-wheel rate, rad/s (positive: steer left; negative: right).
    pub rate: f64,
    pub t_start: f64,
    /// The run ends at the latest here, s (when the ramp reaches [`MAX_SWA`]).
    pub max_duration: f64,
}

/// When the ramp has reached the adhesion limit: the lateral acceleration has dropped below
/// `drop_fraction` of its largest magnitude so far (after that exceeded `min_peak`), or the
/// sideslip or roll angle exceeds `max_angle`, or the speed fell below `min_speed_fraction` of
/// the target (the controller can no longer hold it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdhesionLimit {
    pub drop_fraction: f64,
    pub min_peak: f64,
    pub max_angle: f64,
    pub min_speed_fraction: f64,
}

impl Default for AdhesionLimit {
    fn default() -> Self {
        AdhesionLimit {
            drop_fraction: 0.9,
            min_peak: 1.0,
            max_angle: 15f64.to_radians(),
            min_speed_fraction: 0.8,
        }
    }
}

impl RampSteer {
    pub fn new(speed: f64, rate: f64) -> Result<RampSteer, ManeuverError> {
        check_positive("speed", speed)?;
        if !rate.is_finite() || rate == 0.0 {
            return Err(ManeuverError::Parameter {
                name: "rate",
                value: rate,
                requirement: "must be a finite, non-zero steering-wheel rate",
            });
        }
        Ok(RampSteer {
            speed,
            rate,
            t_start: DEFAULT_T_START,
            max_duration: DEFAULT_T_START + START_CORNER / 2.0 + MAX_SWA / rate.abs(),
        })
    }

    /// Steering-wheel angle, rate and acceleration at `t`.
    pub fn steering(&self, t: f64) -> InputSample {
        let u = (t - self.t_start) / START_CORNER;
        let (s, ds, _) = smoothstep(u);
        InputSample {
            value: self.rate * START_CORNER * smoothstep_integral(u),
            rate: self.rate * s,
            accel: self.rate * ds / START_CORNER,
        }
    }
}

/// Ramp-steer metrics (ISO 4138) with the speed and vehicle constants they used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RampSteerReport {
    pub speed: f64,
    pub steering_ratio: f64,
    pub wheelbase: f64,
    #[serde(flatten)]
    pub metrics: RampSteerMetrics,
}

/// Metrics over the ramp itself (from `t_start`).
pub fn metrics(
    run: &ManeuverRun,
    ramp: &RampSteer,
    steering_ratio: f64,
    wheelbase: f64,
) -> Result<RampSteerReport, ManeuverError> {
    let t = run.column("t")?;
    let first = t.partition_point(|&x| x < ramp.t_start);
    let metrics = ramp_steer(
        &run.column("steering_wheel_angle")?[first..],
        &run.column("ay")?[first..],
        Some(&run.column("yaw_rate")?[first..]),
        ramp.speed,
        steering_ratio,
        wheelbase,
    )?;
    Ok(RampSteerReport {
        speed: ramp.speed,
        steering_ratio,
        wheelbase,
        metrics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_has_the_given_rate_after_a_smooth_start() {
        let rate = 4f64.to_radians();
        let r = RampSteer::new(50.0 / 3.6, rate).unwrap();
        assert_eq!(r.steering(0.5), InputSample::default());
        let t = r.t_start + 10.0;
        let s = r.steering(t);
        assert!((s.rate - rate).abs() < 1e-15);
        assert_eq!(s.accel, 0.0);
        // after the corner the angle is the ramp delayed by half the corner
        assert!((s.value - rate * (10.0 - START_CORNER / 2.0)).abs() < 1e-14);
        let h = 1e-7;
        for k in 1..100 {
            let t = r.t_start + START_CORNER * k as f64 / 100.0;
            let (a, b, c) = (r.steering(t - h), r.steering(t), r.steering(t + h));
            assert!((b.rate - (c.value - a.value) / (2.0 * h)).abs() < 1e-8);
            assert!((b.accel - (c.rate - a.rate) / (2.0 * h)).abs() < 1e-6);
        }
        let end = r.steering(r.max_duration);
        assert!((end.value - MAX_SWA).abs() < 1e-12);
        let left = RampSteer::new(50.0 / 3.6, -rate).unwrap();
        assert_eq!(left.steering(t).value, -s.value);
    }
}
