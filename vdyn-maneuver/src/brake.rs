//! Straight-line braking, or braking in a turn (ISO 7975): from straight running at `speed`
//! (held until `t_start`), the steering wheel held straight, or for braking in a turn turned
//! to `swa` by the step steer's program and held ([`Brake::in_turn`]: braking starts
//! [`IN_TURN_HOLD`] after the wheel reaches the angle, in steady cornering), no drive torque, and a deceleration demand `decel` ramped in
//! like a pedal (smoothstep over `ramp`) and held until the forward speed falls below
//! `stop_speed` (1 km/h, before the tyres' low-speed range; the CoG's speed, so a vehicle
//! sliding sideways has not stopped). The demand becomes hub torques on
//! the model's brake inputs ([`vdyn_formulation::vehicle`]: `wheel_torque` elements on inputs
//! named `brake...`): the braking force `m_eff · decel` is shared over the wheels by a fixed
//! front/rear split, by default the static axle loads (`front_share = (x_cog − x_r)/(x_f −
//! x_r)` from the wheel centres ahead of and behind the CoG), evenly within an axle, and each
//! wheel's torque is `share · m_eff · decel · R` through its rolling radius `R`.
//!
//! A friction brake opposes the wheel's rotation and cannot turn it backwards: the hub torque
//! is `−T · clamp(ω/ω_lock, −1, 1)` for spin rate `ω` (a regularised Coulomb friction that
//! opposes rolling either way), so a wheel that locks (µ-split, an over-braked axle) stays
//! near `ω = 0` instead of being spun backwards by an open-loop torque. The torque is set from the last accepted state (one step behind, like the speed
//! controller), so `ω_lock = 2 dt T / J` (J the wheel's spin inertia) keeps that explicit
//! feedback monotone: `ω` loses at most half of itself per step near lock. This is the
//! open-loop torque maneuver; a pedal with a brake model and ABS belong to the powertrain
//! issue.
//!
//! Metrics: stopping distance and time from the start of braking, the mean fully developed
//! deceleration (MFDD, UN ECE R13 Annex 4: `(v_b² − v_e²)/(2 (s_e − s_b))` between
//! `v_b = 0.8 v_0` and `v_e = 0.1 v_0`), and the yaw and lateral deviation at the stop.

use serde::Serialize;

use super::profile::smoothstep;
use super::{check_positive, step_steer, ManeuverError, ManeuverRun, StepSteer};
use vdyn_formulation::signal::InputSample;

/// Straight running before braking, s.
pub const DEFAULT_T_START: f64 = 1.0;
/// The demand's rise, s (a quick pedal application).
pub const DEFAULT_RAMP: f64 = 0.3;
/// The run ends below this forward speed, m/s (1 km/h).
pub const DEFAULT_STOP_SPEED: f64 = 1.0 / 3.6;
/// Longest run, s.
pub const DEFAULT_MAX_DURATION: f64 = 120.0;
/// Braking in a turn: steady cornering this long after the wheel reaches its angle, s.
pub const IN_TURN_HOLD: f64 = 2.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brake {
    /// Initial speed, m/s.
    pub speed: f64,
    /// Deceleration demand, m/s² (positive).
    pub decel: f64,
    /// The front axle's share of the braking force (`None`: the static axle load's).
    pub front_share: Option<f64>,
    pub t_start: f64,
    pub ramp: f64,
    pub stop_speed: f64,
    pub max_duration: f64,
    /// Braking in a turn: the steering program (`None`: the wheel held straight).
    pub steer: Option<StepSteer>,
}

impl Brake {
    pub fn new(speed: f64, decel: f64, front_share: Option<f64>) -> Result<Brake, ManeuverError> {
        check_positive("speed", speed)?;
        check_positive("decel", decel)?;
        if speed <= DEFAULT_STOP_SPEED {
            return Err(ManeuverError::Parameter {
                name: "speed",
                value: speed,
                requirement: "must be above the 1 km/h end of the braking run",
            });
        }
        if let Some(f) = front_share {
            if !(0.0..=1.0).contains(&f) {
                return Err(ManeuverError::Parameter {
                    name: "front share",
                    value: f,
                    requirement: "must be a fraction of the braking force in [0, 1]",
                });
            }
        }
        Ok(Brake {
            speed,
            decel,
            front_share,
            t_start: DEFAULT_T_START,
            ramp: DEFAULT_RAMP,
            stop_speed: DEFAULT_STOP_SPEED,
            max_duration: DEFAULT_MAX_DURATION,
            steer: None,
        })
    }

    /// Braking in a turn (ISO 7975): the wheel turned to `swa` (rad, positive: left) at the
    /// step steer's default rate from its start, braking [`IN_TURN_HOLD`] after it gets
    /// there.
    pub fn in_turn(mut self, swa: f64) -> Result<Brake, ManeuverError> {
        let deg = std::f64::consts::PI / 180.0;
        let steer = StepSteer::new(self.speed, swa, step_steer::DEFAULT_RATE_DEG_S * deg)?;
        self.t_start = steer.t_end() + IN_TURN_HOLD;
        self.steer = Some(steer);
        Ok(self)
    }

    /// The steering-wheel program (`None`: held straight at the inputs' default 0).
    pub fn steering(&self, t: f64) -> Option<InputSample> {
        self.steer.map(|s| s.steering(t))
    }

    /// The deceleration demand at `t`, m/s² (0 before `t_start`, smoothstep over `ramp`).
    pub fn demand(&self, t: f64) -> f64 {
        self.decel * smoothstep((t - self.t_start) / self.ramp).0
    }
}

/// One brake input's part of the demand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WheelBrake {
    pub input: usize,
    pub spin_coordinate: usize,
    /// Torque at the full demand, N m (positive; applied against the rotation).
    pub torque: f64,
    /// Spin rate below which the torque fades to 0, rad/s.
    pub omega_lock: f64,
}

impl WheelBrake {
    /// The signed hub torque at `fraction` of the full demand and spin rate `omega`.
    pub fn hub_torque(&self, fraction: f64, omega: f64) -> f64 {
        -fraction * self.torque * (omega / self.omega_lock).clamp(-1.0, 1.0)
    }
}

/// Front share by static axle loads from the wheels' x (chassis frame) and the CoG's: the
/// wheels ahead of the CoG are the front axle.
pub(crate) fn static_front_share(wheel_x: &[f64], cog_x: f64) -> Result<f64, ManeuverError> {
    let mean = |front: bool| {
        let xs: Vec<f64> = wheel_x
            .iter()
            .copied()
            .filter(|&x| (x > cog_x) == front)
            .collect();
        (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
    };
    match (mean(true), mean(false)) {
        (Some(xf), Some(xr)) => Ok((cog_x - xr) / (xf - xr)),
        _ => Err(ManeuverError::Vehicle(
            "brake: the static axle-load split needs wheels ahead of and behind the CoG (give the front share instead)".into(),
        )),
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BrakeReport {
    /// The CoG's speed over ground at the start of braking, m/s (MFDD uses the same).
    pub speed: f64,
    /// Deceleration demand, m/s².
    pub decel_demand: f64,
    /// Distance travelled from the start of braking to the end of the run, m.
    pub stopping_distance: f64,
    /// Time from the start of braking to the end of the run, s.
    pub stopping_time: f64,
    /// Mean fully developed deceleration (ECE R13), m/s².
    pub mfdd: f64,
    /// Yaw angle change from the start of braking at the end, unwrapped, rad (positive:
    /// left).
    pub yaw_deviation: f64,
    /// Largest |yaw change| during braking, rad.
    pub max_yaw_deviation: f64,
    /// Lateral deviation of the CoG from the initial heading at the end, m (positive: left).
    pub lateral_deviation: f64,
    /// The CoG's speed over ground at the end, m/s.
    pub final_speed: f64,
}

pub fn metrics(run: &ManeuverRun, b: &Brake) -> Result<BrakeReport, ManeuverError> {
    let t = run.column("t")?;
    let (x, y, yaw) = (run.column("x")?, run.column("y")?, run.column("yaw")?);
    // The CoG's speed over ground (a vehicle braked into a spin slides sideways).
    let speed: Vec<f64> = run
        .column("vx")?
        .iter()
        .zip(run.column("vy")?)
        .map(|(u, v)| u.hypot(*v))
        .collect();
    let k0 = t.partition_point(|&s| s < b.t_start);
    if k0 + 1 >= t.len() {
        return Err(ManeuverError::Parameter {
            name: "start of braking",
            value: b.t_start,
            requirement: "is after the end of the run",
        });
    }
    // Path length from the start of braking.
    let mut s = vec![0.0; t.len() - k0];
    for k in 1..s.len() {
        let (dx, dy) = (x[k0 + k] - x[k0 + k - 1], y[k0 + k] - y[k0 + k - 1]);
        s[k] = s[k - 1] + dx.hypot(dy);
    }
    let v = &speed[k0..];
    let v0 = v[0];
    // Distance where the speed first falls to `target`, interpolated.
    let s_at = |target: f64| -> Option<f64> {
        let k = v.iter().position(|&u| u <= target)?;
        if k == 0 {
            return Some(0.0);
        }
        let w = (v[k - 1] - target) / (v[k - 1] - v[k]);
        Some(s[k - 1] + w * (s[k] - s[k - 1]))
    };
    let (vb, ve) = (0.8 * v0, 0.1 * v0);
    let mfdd = match (s_at(vb), s_at(ve)) {
        (Some(sb), Some(se)) if se > sb => (vb * vb - ve * ve) / (2.0 * (se - sb)),
        _ => 0.0,
    };
    // The yaw channel is an angle in (−π, π]: unwrapped, a spin's turns add up.
    let mut yaw_change = vec![0.0; t.len() - k0];
    for k in 1..yaw_change.len() {
        let step = yaw[k0 + k] - yaw[k0 + k - 1];
        let pi = std::f64::consts::PI;
        yaw_change[k] = yaw_change[k - 1] + (step + pi).rem_euclid(2.0 * pi) - pi;
    }
    let (yaw0, x0, y0) = (yaw[k0], x[k0], y[k0]);
    let last = t.len() - 1;
    Ok(BrakeReport {
        speed: v0,
        decel_demand: b.decel,
        stopping_distance: s[s.len() - 1],
        stopping_time: t[last] - t[k0],
        mfdd,
        yaw_deviation: yaw_change[yaw_change.len() - 1],
        max_yaw_deviation: yaw_change.iter().map(|a| a.abs()).fold(0.0, f64::max),
        lateral_deviation: -(x[last] - x0) * yaw0.sin() + (y[last] - y0) * yaw0.cos(),
        final_speed: speed[last],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_demand_ramps_in_like_a_pedal() {
        let b = Brake::new(80.0 / 3.6, 6.0, None).unwrap();
        assert_eq!(b.demand(0.5), 0.0);
        assert_eq!(b.demand(b.t_start + b.ramp), 6.0);
        assert!((b.demand(b.t_start + 0.5 * b.ramp) - 3.0).abs() < 1e-12);
        assert!(Brake::new(80.0 / 3.6, -1.0, None).is_err());
        assert!(Brake::new(80.0 / 3.6, 6.0, Some(1.5)).is_err());
        assert!(Brake::new(0.1, 6.0, None).is_err());
    }

    #[test]
    fn braking_in_a_turn_starts_in_steady_cornering() {
        let b = Brake::new(80.0 / 3.6, 3.0, Some(0.0))
            .unwrap()
            .in_turn(0.5)
            .unwrap();
        let steer = b.steer.unwrap();
        assert!((b.t_start - steer.t_end() - IN_TURN_HOLD).abs() < 1e-12);
        assert_eq!(b.steering(b.t_start).unwrap().value, 0.5);
        assert_eq!(b.demand(b.t_start), 0.0);
        assert!(Brake::new(20.0, 3.0, None).unwrap().steering(2.0).is_none());
    }

    #[test]
    fn a_brake_never_turns_its_wheel_backwards() {
        let w = WheelBrake {
            input: 0,
            spin_coordinate: 0,
            torque: 1000.0,
            omega_lock: 2.0,
        };
        assert_eq!(w.hub_torque(1.0, 50.0), -1000.0);
        assert_eq!(w.hub_torque(0.5, 1.0), -250.0);
        assert_eq!(w.hub_torque(1.0, 0.0), 0.0);
        // a wheel rolling backwards (a spinning vehicle) is braked the other way
        assert_eq!(w.hub_torque(1.0, -1.0), 500.0);
        assert_eq!(w.hub_torque(1.0, -9.0), 1000.0);
    }

    #[test]
    fn static_split_from_the_axle_positions() {
        // Truck-like: front at 0, rear at -3.725, CoG at -1.162: 68.8 % on the front.
        let share = static_front_share(&[0.0, 0.0, -3.725, -3.725], -1.162).unwrap();
        assert!((share - (3.725 - 1.162) / 3.725).abs() < 1e-12);
        assert!(static_front_share(&[0.0, 0.0], -1.0).is_err());
    }
}
