//! The outputs kernel: the ISO 8855 vehicle channels of a maneuver CSV
//! (`vdyn_formulation::maneuver::outputs`), traced over [`Sym`] from the same formulas and in the
//! same order, for models with a vehicle (a free chassis and tyres; roles from
//! `vdyn_formulation::maneuver::vehicle::Vehicle::from_model`). It reads `q`, `q̇`, `q̈` (the caller
//! decides which accelerations: the step's trapezoidal ones in the maneuver drivers) and the
//! inputs, and makes its own tyre calls at that state.
//!
//! The CoG point, fixed in the chassis (an IMU at the CoG), is the parameter field `cog`; its
//! default is the whole vehicle's centre of mass at the design pose (`q = 0`), computed here
//! with the generic kinematics. The maneuver drivers take it from the settled state: set the
//! field to `InitialState::cog_in_chassis` to reproduce their columns.

use nalgebra::Vector3;
use vdyn_formulation::data::Data;
use vdyn_formulation::model::{ForceKind, Model};
use vdyn_formulation::signal::InputSample;
use vdyn_formulation::vehicle::Vehicle;

use super::lower::{compact, forward_pass, rot_z, wheel_tyre_call, BodyState, Registered};
use super::lower::{M3, V3};
use super::parameters::Parameters;
use super::plan::{Kernel, KernelKind, Load, OutputChannel, Store};
use super::tracer::{trace, Sym};
use super::CodegenError;
use vdyn_formulation::spatial::Vec3;

/// The vehicle of `model` when it has one the outputs describe: a free chassis and tyres.
pub fn vehicle(model: &Model) -> Option<Vehicle> {
    Vehicle::from_model(model)
        .ok()
        .filter(|v| !v.tyres.is_empty())
}

/// The channels of the outputs kernel, in store order: those of
/// `vdyn_formulation::maneuver::outputs::channels` (the maneuver CSV) without `t` and
/// `newton_iterations`, which belong to the step, not to the state. Taken from the runtime's
/// list so the two cannot drift apart; [`outputs_kernel`] stores the values in that order
/// (generated/tests/outputs.rs checks them channel by channel against the runtime's).
pub fn channels(model: &Model, vehicle: &Vehicle) -> Vec<OutputChannel> {
    vdyn_formulation::outputs::channels(model, vehicle)
        .into_iter()
        .filter(|c| c.name != "t" && c.name != "newton_iterations")
        .map(|c| OutputChannel {
            name: c.name,
            unit: c.unit,
        })
        .collect()
}

/// The whole vehicle's centre of mass at the design pose (`q = q̇ = 0`, inputs zero) in the
/// chassis frame, by the generic kinematics (as `settle_at_speed` computes it when settled).
pub fn design_cog(model: &Model, vehicle: &Vehicle) -> Result<Vector3<f64>, CodegenError> {
    let fail = |e: vdyn_formulation::SolverError| {
        CodegenError::Unsupported(format!("outputs: the design pose does not evaluate: {e}"))
    };
    let mut data = Data::new(model).map_err(fail)?;
    let nq = model.nq();
    let inputs = vec![InputSample::default(); model.inputs.len()];
    vdyn_formulation::evaluate(
        model,
        &mut data,
        0.0,
        &vec![0.0; nq],
        &vec![0.0; nq],
        &inputs,
    )
    .map_err(fail)?;
    let total: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let cog = data
        .bodies
        .iter()
        .zip(&model.bodies)
        .fold(Vector3::zeros(), |acc, (s, b)| acc + s.com * b.mass)
        / total;
    let chassis = &data.bodies[vehicle.chassis];
    Ok(chassis.rotation.transpose() * (cog - chassis.position))
}

/// ISO 8855 roll, pitch, yaw of a rotation `A = Rz(ψ) Ry(θ) Rx(φ)` (runtime
/// `math::iso8855_angles`); `θ = atan2(−A₂₀, √(A₂₁² + A₂₂²))`, equal to its `asin(−A₂₀)` for
/// `|θ| < π/2` without a clamp.
fn iso8855_angles(a: &M3) -> V3 {
    let a = a.0;
    let pitch = (-a[2][0]).atan2((a[2][1] * a[2][1] + a[2][2] * a[2][2]).sqrt());
    let roll = a[2][1].atan2(a[2][2]);
    let yaw = a[1][0].atan2(a[0][0]);
    Vec3([roll, pitch, yaw])
}

/// Runtime `data::body_acceleration`: `Ż = Σ_path b q̈ + D`, top `s̈`, bottom `ω̇`.
fn body_acceleration(
    model: &Model,
    bodies: &[BodyState],
    joints: &[super::lower::JointState],
    body: usize,
    qdd: &[Sym],
) -> super::lower::V6 {
    let mut acc = bodies[body].bias_acceleration;
    let mut current = Some(body);
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        for (k, c) in joint.coordinates().enumerate() {
            acc = acc.add(&joints[j].b[k].scale(qdd[c]));
        }
        current = joint.parent;
    }
    acc
}

/// Traces the outputs kernel of `model` (the channels of [`channels`]). Registers the `cog`
/// parameter field.
pub fn outputs_kernel(
    model: &Model,
    vehicle: &Vehicle,
    cyclic: &[usize],
    parameters: &mut Parameters,
    registered: &Registered,
) -> Result<Kernel, CodegenError> {
    let cog0 = design_cog(model, vehicle)?;
    let cog_field = parameters.add(
        "cog",
        "The CoG point of the outputs, fixed in the chassis frame (m): default the whole \
         vehicle's centre of mass at the design pose; the maneuver drivers use the settled one.",
        &[3],
        vec![cog0.x, cog0.y, cog0.z],
    );
    let p = &*parameters;
    let nq = model.nq();
    let (instructions, stores) = trace(|| {
        let pass = forward_pass(model, cyclic, p, registered);
        let qdd: Vec<Sym> = (0..nq).map(|i| Sym::load(Load::Acceleration(i))).collect();
        let cog = Vec3([0, 1, 2].map(|k| p.load(cog_field, k)));
        let chassis = &pass.bodies[vehicle.chassis];
        // outputs::cog_motion
        let angles = iso8855_angles(&chassis.rotation);
        let to_vehicle = rot_z(angles.0[2]).transpose();
        let position = chassis.point_position(&cog);
        let velocity = to_vehicle.mul_vec(&chassis.velocity_at(&position));
        // data::point_acceleration: s̈ + ω̇ × r + ω × v(r)
        let acc = body_acceleration(model, &pass.bodies, &pass.joints, vehicle.chassis, &qdd);
        let omega = chassis.angular_velocity();
        let a_global = acc
            .top()
            .add(&acc.bottom().cross(&position))
            .add(&omega.cross(&chassis.velocity_at(&position)));
        let acceleration = to_vehicle.mul_vec(&a_global);
        let mut values = vec![
            position.0[0],
            position.0[1],
            angles.0[2],
            velocity.0[0],
            velocity.0[1],
            acceleration.0[0],
            acceleration.0[1],
            omega.0[2],
            angles.0[0],
            angles.0[1],
            velocity.0[1].atan2(velocity.0[0]),
            vehicle
                .steering_input
                .map_or_else(Sym::zero, |i| Sym::load(Load::Input { input: i, order: 0 })),
        ];
        // outputs::Motion::specific_force: what an accelerometer fixed to the chassis at the
        // CoG point reads, Rᵀ (a − g), chassis axes
        let gravity = Vec3([0, 1, 2].map(|k| p.get(registered.gravity(), k)));
        let specific_force = chassis
            .rotation
            .transpose()
            .mul_vec(&a_global.sub(&gravity));
        values.extend([specific_force.0[0], specific_force.0[1]]);
        for k in &vehicle.steered {
            let relative = chassis
                .rotation
                .transpose()
                .mul(&pass.bodies[k.body].rotation);
            values.push(iso8855_angles(&relative).0[2]);
        }
        for w in &vehicle.wheels {
            values.push(pass.qd[w.spin_coordinate]);
        }
        for &f in &vehicle.tyres {
            let ForceKind::Tyre(element) = &model.forces[f].kind else {
                continue;
            };
            let Some(tyre) = registered.tyre_of_force(f) else {
                continue;
            };
            // Force and moment in the contact frame (ISO-W): the runtime call returns them
            // global with the frame's axes (zeros off the road).
            let call = wheel_tyre_call(model, element, tyre, &pass.bodies, &pass.qd);
            let v3 = |first: u8| {
                Vec3([
                    call.output(first),
                    call.output(first + 1),
                    call.output(first + 2),
                ])
            };
            let (force, moment) = (v3(0), v3(3));
            let (normal, x, y) = (v3(9), v3(12), v3(15));
            values.extend([
                force.dot(&x),
                force.dot(&y),
                force.dot(&normal),
                moment.dot(&normal),
            ]);
        }
        for &k in &vehicle.suspension {
            values.push(pass.q[k]);
        }
        values
            .into_iter()
            .enumerate()
            .map(|(i, v)| (Store::Output(i), v))
            .collect::<Vec<_>>()
    });
    Ok(compact(
        "outputs",
        KernelKind::Outputs,
        "The vehicle channels of `Plan::outputs` (the maneuver CSV's ISO 8855 signals, \
         `vdyn_runtime::maneuver::outputs`) at `q, q̇, q̈` and the inputs: the CoG point `p.cog` \
         in vehicle axes, chassis angles, steer angles, wheel speeds, tyre forces in the contact \
         frame, suspension travel.",
        instructions,
        stores,
    ))
}
