//! Coast-down: from straight running at `speed`, no drive torque (transmission in neutral:
//! the model's drive inputs are 0, and it has no driveline inertia), no steering, until the
//! forward speed falls below `stop_speed`; road-load coefficients A, B, C fitted to the run.

use serde::Serialize;

use super::{check_positive, ManeuverError, ManeuverRun};
use crate::metrics::{coast_down, CoastDown as RoadLoad};

/// The run ends below this speed, m/s (5 km/h).
pub const DEFAULT_STOP_SPEED: f64 = 5.0 / 3.6;
/// Longest run, s.
pub const DEFAULT_MAX_DURATION: f64 = 600.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoastDown {
    pub speed: f64,
    pub stop_speed: f64,
    pub max_duration: f64,
}

impl CoastDown {
    pub fn new(speed: f64) -> Result<CoastDown, ManeuverError> {
        check_positive("speed", speed)?;
        if speed <= DEFAULT_STOP_SPEED {
            return Err(ManeuverError::Parameter {
                name: "speed",
                value: speed,
                requirement: "must be above the 5 km/h end of the coast-down",
            });
        }
        Ok(CoastDown {
            speed,
            stop_speed: DEFAULT_STOP_SPEED,
            max_duration: DEFAULT_MAX_DURATION,
        })
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoastDownReport {
    pub speed: f64,
    /// Vehicle mass plus the wheels' spin inertias over their rolling radii squared, kg.
    pub mass_eff: f64,
    #[serde(flatten)]
    pub road_load: RoadLoad,
}

pub fn metrics(run: &ManeuverRun, speed: f64) -> Result<CoastDownReport, ManeuverError> {
    let road_load = coast_down(run.column("t")?, run.column("vx")?, run.mass_eff)?;
    Ok(CoastDownReport {
        speed,
        mass_eff: run.mass_eff,
        road_load,
    })
}
