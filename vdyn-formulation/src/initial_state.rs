//! The initial state of a maneuver: straight running at `speed` in static equilibrium.
//!
//! The chassis moves forward at `speed` (its frame origin's x rate, zero yaw), every wheel
//! spins at free rolling `ω = V_x / R` where `R` makes the longitudinal slip velocity of its
//! tyres zero, and the vertical coordinates (chassis z, roll α, pitch β and every macro-joint
//! coordinate) are settled with [`crate::settle`], which holds velocities, so x, y, yaw and the
//! spins are held. `R` is found by a fixed point: settle, then `ω ← ω V_x / (V_x − V_sx)`
//! (`V_x − V_sx = ω R` for a rigid contact point), settle again.

use nalgebra::{DVector, Vector3};

use crate::data::Data;
use crate::error::SolverError;
use crate::model::Model;
use crate::settle::{settle, SettleOptions};
use crate::signal::InputSample;
use crate::vehicle::Vehicle;

/// Fixed-point passes of the free-rolling spin rates (each a settle); the change of `ω` after
/// the second is below 1e-12 relative for the truck (the loaded radius barely moves).
pub const ROLLING_PASSES: usize = 3;

#[derive(Debug, Clone, PartialEq)]
pub struct InitialState {
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    /// Free-rolling radius `V_x / ω` of each wheel of `Vehicle::wheels` (m; for a wheel without
    /// tyres, its centre height at the design position).
    pub rolling_radius: Vec<f64>,
    /// The whole vehicle's centre of mass at the settled state, in the chassis frame: the
    /// point whose motion the outputs report (an IMU at the CoG, fixed in the chassis).
    pub cog_in_chassis: Vector3<f64>,
    pub settle_iterations: usize,
}

/// Settles `model` at `speed` (m/s) with the inputs `inputs` held (zero drive torque).
pub fn settle_at_speed(
    model: &Model,
    data: &mut Data,
    vehicle: &Vehicle,
    speed: f64,
    inputs: &[InputSample],
) -> Result<InitialState, SolverError> {
    let nq = model.nq();
    let q = DVector::zeros(nq);
    let mut qd = DVector::zeros(nq);
    let [cx, _, cz, ca, cb, _] = vehicle.chassis_coordinates;
    qd[cx] = speed;
    // First guess of each radius: the wheel centre's height at the design position.
    crate::evaluate(model, data, 0.0, q.as_slice(), qd.as_slice(), inputs)?;
    let mut rolling_radius: Vec<f64> = vehicle
        .wheels
        .iter()
        .map(|w| {
            let h = data.bodies[w.body].position.z;
            if h > 0.0 {
                h
            } else {
                1.0
            }
        })
        .collect();
    let mut free = vec![false; nq];
    for k in [cz, ca, cb]
        .into_iter()
        .chain(vehicle.suspension.iter().copied())
    {
        free[k] = true;
    }
    let mut q = q;
    let mut settle_iterations = 0;
    let passes = if speed == 0.0 { 1 } else { ROLLING_PASSES };
    for _ in 0..passes {
        for (w, r) in vehicle.wheels.iter().zip(&rolling_radius) {
            qd[w.spin_coordinate] = speed / r;
        }
        let settled = settle(
            model,
            data,
            q.as_slice(),
            qd.as_slice(),
            inputs,
            &free,
            &SettleOptions::default(),
        )?;
        settle_iterations += settled.iterations;
        q = settled.q;
        if speed == 0.0 {
            break;
        }
        for (w, r) in vehicle.wheels.iter().zip(rolling_radius.iter_mut()) {
            let slots: Vec<_> = data
                .tyres
                .iter()
                .filter(|s| w.tyres.contains(&s.force) && s.output.in_contact)
                .collect();
            if slots.is_empty() {
                continue;
            }
            let n = slots.len() as f64;
            let vx = slots.iter().map(|s| s.output.vx).sum::<f64>() / n;
            let rolling = slots
                .iter()
                .map(|s| s.output.vx - s.output.vsx)
                .sum::<f64>()
                / n;
            let omega = qd[w.spin_coordinate];
            if rolling.abs() > 0.0 && omega != 0.0 {
                // ω_new = V_x / R with R = (V_x − V_sx) / ω; reported as the radius speed/ω_new.
                *r = speed / (omega * vx / rolling);
            }
        }
    }
    crate::evaluate(model, data, 0.0, q.as_slice(), qd.as_slice(), inputs)?;
    Ok(InitialState {
        q,
        qd,
        rolling_radius,
        cog_in_chassis: cog_in_chassis(model, data, vehicle),
        settle_iterations,
    })
}

/// The whole vehicle's centre of mass at the last evaluated state of `data`, in the chassis
/// frame: `Aᵀ (Σ m_b g_b / Σ m_b − r)` (`A`, `r` the chassis pose, `g_b` the body COMs).
pub fn cog_in_chassis(model: &Model, data: &Data, vehicle: &Vehicle) -> Vector3<f64> {
    let chassis = &data.bodies[vehicle.chassis];
    let total: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let cog = data
        .bodies
        .iter()
        .zip(&model.bodies)
        .fold(Vector3::zeros(), |acc, (s, b)| acc + s.com * b.mass)
        / total;
    chassis.rotation.transpose() * (cog - chassis.position)
}
