//! NHTSA J-turn (the rollover resistance test of 49 CFR 575.105, "NCAP dynamic rollover"):
//! from straight running at `speed`, the throttle released as the steering wheel turns at
//! `rate` (1000 deg/s) to `swa` and is held; no speed control after the start of steer, so
//! the vehicle slows down in the turn as a driver's coasting vehicle does. The steering
//! program is the step steer's ([`StepSteer::steering`]: smoothstep corners, exact rate and
//! acceleration); only the driver differs.

use serde::Serialize;

use super::{ManeuverError, ManeuverRun, StepSteer};

/// NHTSA's handwheel rate, deg/s.
pub const DEFAULT_RATE_DEG_S: f64 = 1000.0;
/// Held steer after the wheel reaches `swa`, s (NHTSA holds 4 s before unwinding).
pub const DEFAULT_HOLD: f64 = 4.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JTurn {
    /// The steering program (its `speed` is the entry speed, held until `t_start`).
    pub steer: StepSteer,
}

impl JTurn {
    /// Entry speed (m/s), steering-wheel angle (rad, positive: left), rate (rad/s).
    pub fn new(speed: f64, swa: f64, rate: f64) -> Result<JTurn, ManeuverError> {
        let mut steer = StepSteer::new(speed, swa, rate)?;
        steer.duration = steer.t_end() + DEFAULT_HOLD;
        Ok(JTurn { steer })
    }

    /// Start of steer, when the throttle is released, s.
    pub fn t_start(&self) -> f64 {
        self.steer.t_start
    }
}

/// What a J-turn is judged by: the peaks after the start of steer (absolute values; ISO 8855
/// signs are in the CSV).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JTurnReport {
    /// Entry speed, m/s.
    pub speed: f64,
    pub swa: f64,
    /// Peak |ay| of the CoG, m/s².
    pub peak_ay: f64,
    /// Peak |roll|, rad.
    pub peak_roll: f64,
    /// Peak |yaw rate|, rad/s.
    pub peak_yaw_rate: f64,
    /// Peak |sideslip| of the CoG, rad.
    pub peak_sideslip: f64,
    /// Forward speed at the end of the run, m/s.
    pub final_speed: f64,
}

/// The largest |x| of `column` at `t ≥ t_from`.
pub(crate) fn peak_after(t: &[f64], column: &[f64], t_from: f64) -> f64 {
    t.iter()
        .zip(column)
        .filter(|(t, _)| **t >= t_from)
        .map(|(_, x)| x.abs())
        .fold(0.0, f64::max)
}

pub fn metrics(run: &ManeuverRun, j: &JTurn) -> Result<JTurnReport, ManeuverError> {
    let t = run.column("t")?;
    let t0 = j.t_start();
    Ok(JTurnReport {
        speed: j.steer.speed,
        swa: j.steer.swa,
        peak_ay: peak_after(t, run.column("ay")?, t0),
        peak_roll: peak_after(t, run.column("roll")?, t0),
        peak_yaw_rate: peak_after(t, run.column("yaw_rate")?, t0),
        peak_sideslip: peak_after(t, run.column("sideslip")?, t0),
        final_speed: run.column("vx")?.last().copied().unwrap_or(0.0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wheel_reaches_the_angle_at_the_rate_and_is_held() {
        let deg = std::f64::consts::PI / 180.0;
        let j = JTurn::new(100.0 / 3.6, 250.0 * deg, DEFAULT_RATE_DEG_S * deg).unwrap();
        let end = j.steer.t_end();
        assert!((end - j.t_start() - 1.2 * 0.25).abs() < 1e-12, "{end}");
        assert!((j.steer.duration - end - DEFAULT_HOLD).abs() < 1e-12);
        assert_eq!(j.steer.steering(j.steer.duration).value, 250.0 * deg);
        assert_eq!(j.steer.steering(0.5 * j.t_start()).value, 0.0);
        assert!(JTurn::new(100.0 / 3.6, 0.0, 1.0).is_err());
    }

    #[test]
    fn peaks_are_taken_after_the_start_of_steer() {
        let t = [0.0, 0.5, 1.0, 1.5];
        assert_eq!(peak_after(&t, &[9.0, -1.0, -3.0, 2.0], 1.0), 3.0);
    }
}
