//! The vehicle's output channels at one state (ISO 8855 axes: x forward, y left, z up), written
//! once over the scalar: the generic solver's outputs stage (`outputs::OutputStage`) runs
//! [`vehicle_channels`] with `f64` on its forward pass, the compiler traces it into the plan's
//! outputs kernel. The channels and their definitions are `outputs::channels` and the table in
//! `outputs`' module comment; this module computes their values from the forward pass
//! (`kinematics`), `q`, `q̇`, `q̈`, the inputs and the tyre results, and knows nothing of the
//! solver's workspace.

use crate::context::Context;
use crate::forces::TyreResult;
use crate::joint::rot_z;
use crate::kinematics::{point_acceleration, BodyKinematics, JointKinematics};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Mat3, Vec3};
use crate::vehicle::Vehicle;

/// ISO 8855 roll φ, pitch θ, yaw ψ (returned in that order) of a body rotation
/// `A = Rz(ψ) Ry(θ) Rx(φ)` (DESIGN §3: outputs report these from `A_chassis`), `|θ| < π/2`.
/// `A₂₀ = −sθ`, `A₂₁ = cθ sφ`, `A₂₂ = cθ cφ`, `A₁₀ = cθ sψ`, `A₀₀ = cθ cψ`; the pitch as
/// `atan2(−A₂₀, √(A₂₁² + A₂₂²))`, equal to `asin(−A₂₀)` for `|θ| < π/2` and needing no clamp
/// of a rounded `|A₂₀| > 1`.
pub fn iso8855_angles<S: Scalar>(a: &Mat3<S>) -> Vec3<S> {
    let a = a.0;
    let pitch = (-a[2][0]).atan2((a[2][1] * a[2][1] + a[2][2] * a[2][2]).sqrt());
    let roll = a[2][1].atan2(a[2][2]);
    let yaw = a[1][0].atan2(a[0][0]);
    Vec3([roll, pitch, yaw])
}

/// The motion of the CoG point (fixed in the chassis, an IMU at the CoG) in vehicle axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CogMotion<S> {
    /// Global position.
    pub position: Vec3<S>,
    /// ISO 8855 roll, pitch, yaw of the chassis ([`iso8855_angles`]).
    pub angles: Vec3<S>,
    /// Velocity and kinematic acceleration in the intermediate axes (x along the chassis
    /// heading, y left, z vertical).
    pub velocity: Vec3<S>,
    pub acceleration: Vec3<S>,
    /// Specific force `Aᵀ (a − g)` in chassis axes: what an accelerometer fixed there reads.
    pub specific_force: Vec3<S>,
    /// Vertical (global z) component of the chassis angular velocity.
    pub yaw_rate: S,
}

/// The state the channels are computed at: the forward pass at `q, q̇` and the accelerations.
#[derive(Debug, Clone, Copy)]
pub struct VehicleState<'a, S> {
    pub bodies: &'a [BodyKinematics<S>],
    pub joints: &'a [JointKinematics<S>],
    pub q: &'a [S],
    pub qd: &'a [S],
    pub qdd: &'a [S],
}

/// The motion of the CoG point `cog` (chassis frame): position, velocity `ṡ + ω × r` and
/// acceleration ([`point_acceleration`]) of the point, the velocity and acceleration turned
/// into the intermediate axes by `Rz(ψ)ᵀ`, and the specific force `Aᵀ (a − g)`.
pub fn cog_motion<S: Scalar, C: Context<S>>(
    model: &Model,
    ctx: &C,
    vehicle: &Vehicle,
    state: &VehicleState<S>,
    cog: &Vec3<S>,
) -> CogMotion<S> {
    let chassis = &state.bodies[vehicle.chassis];
    let angles = iso8855_angles(&chassis.rotation);
    let to_vehicle = rot_z(angles.0[2]).transpose();
    let position = chassis.point_position(cog);
    let velocity = to_vehicle.mul_vec(&chassis.velocity_at(&position));
    let acceleration = point_acceleration(
        model,
        state.bodies,
        state.joints,
        vehicle.chassis,
        &position,
        state.qdd,
    );
    let gravity = Vec3([0, 1, 2].map(|k| ctx.gravity(k)));
    CogMotion {
        position,
        angles,
        velocity,
        acceleration: to_vehicle.mul_vec(&acceleration),
        specific_force: chassis
            .rotation
            .transpose()
            .mul_vec(&acceleration.sub(&gravity)),
        yaw_rate: chassis.angular_velocity().0[2],
    }
}

/// The tyre force on the wheel in its contact frame (ISO-W): `F·x`, `F·y`, `F·n` and the
/// aligning moment `M·n`, from the tyre's global force and moment and its contact axes.
pub fn tyre_contact_forces<S: Scalar>(tyre: &TyreResult<S>) -> [S; 4] {
    [
        tyre.force.dot(&tyre.x),
        tyre.force.dot(&tyre.y),
        tyre.force.dot(&tyre.normal),
        tyre.moment.dot(&tyre.normal),
    ]
}

/// Appends the state's channels to `values`: those of `outputs::channels` without `t` and
/// `newton_iterations` (which belong to the step), in that order. `cog` is the CoG point in
/// the chassis frame; `tyre(f)` the result of tyre element `f` (`None`: not in contact, its
/// channels zero).
pub fn vehicle_channels<S: Scalar, C: Context<S>>(
    model: &Model,
    ctx: &C,
    vehicle: &Vehicle,
    state: &VehicleState<S>,
    cog: &Vec3<S>,
    mut tyre: impl FnMut(usize) -> Option<TyreResult<S>>,
    values: &mut Vec<S>,
) {
    let m = cog_motion(model, ctx, vehicle, state, cog);
    let (position, velocity, acceleration) = (m.position.0, m.velocity.0, m.acceleration.0);
    values.extend([
        position[0],
        position[1],
        m.angles.0[2],
        velocity[0],
        velocity[1],
        acceleration[0],
        acceleration[1],
        m.yaw_rate,
        m.angles.0[0],
        m.angles.0[1],
        // sideslip at the CoG point
        velocity[1].atan2(velocity[0]),
        vehicle
            .steering_input
            .map_or_else(S::zero, |i| ctx.input(i, 0)),
        m.specific_force.0[0],
        m.specific_force.0[1],
    ]);
    // road-wheel steer: yaw of each steered knuckle relative to the chassis (bump steer
    // included)
    let chassis_rotation = state.bodies[vehicle.chassis].rotation.transpose();
    for k in &vehicle.steered {
        let relative = chassis_rotation.mul(&state.bodies[k.body].rotation);
        values.push(iso8855_angles(&relative).0[2]);
    }
    for w in &vehicle.wheels {
        values.push(state.qd[w.spin_coordinate]);
    }
    for &f in &vehicle.tyres {
        let forces = tyre(f).map_or([S::zero(); 4], |t| tyre_contact_forces(&t));
        values.extend(forces);
    }
    for &k in &vehicle.suspension {
        values.push(state.q[k]);
    }
    for i in vehicle.recorded_inputs(model) {
        values.push(ctx.input(i, 0));
    }
    for i in vehicle.rate_recorded_inputs(model) {
        values.push(ctx.input(i, 1));
        values.push(ctx.input(i, 2));
    }
}
