//! The outputs kernel: the ISO 8855 vehicle channels of a maneuver CSV
//! (`vdyn_formulation::outputs`), for models with a vehicle (a free chassis and tyres; roles from
//! `vdyn_formulation::vehicle::Vehicle::from_model`). A driver: it traces the formulation's
//! `vdyn_formulation::vehicle_outputs::vehicle_channels` (the function the generic outputs stage
//! runs with `f64`) over [`Sym`] on the traced forward pass and stores the values. The kernel
//! reads `q`, `q̇`, `q̈` (the caller decides which accelerations: the step's trapezoidal ones
//! in the maneuver drivers) and the inputs, and makes its own tyre calls at that state.
//!
//! The CoG point, fixed in the chassis (an IMU at the CoG), is the parameter field `cog`; its
//! default is the whole vehicle's centre of mass at the design pose (`q = 0`), computed here
//! with the generic kinematics. The maneuver drivers take it from the settled state: set the
//! field to `InitialState::cog_in_chassis` to reproduce their columns.

use nalgebra::Vector3;
use vdyn_formulation::data::Data;
use vdyn_formulation::initial_state::cog_in_chassis;
use vdyn_formulation::model::{ForceKind, Model};
use vdyn_formulation::signal::InputSample;
use vdyn_formulation::vehicle::Vehicle;

use super::lower::{compact, forward_pass, tyre_result, wheel_tyre_call, Registered};
use super::parameters::Parameters;
use super::plan::{Kernel, KernelKind, Load, OutputChannel, Store};
use super::tracer::{trace, Sym};
use super::CodegenError;
use vdyn_formulation::spatial::Vec3;
use vdyn_formulation::vehicle_outputs::{vehicle_channels, VehicleState};

/// The vehicle of `model` when it has one the outputs describe: a free chassis and tyres.
pub fn vehicle(model: &Model) -> Option<Vehicle> {
    Vehicle::from_model(model)
        .ok()
        .filter(|v| !v.tyres.is_empty())
}

/// The channels of the outputs kernel, in store order: those of
/// `vdyn_formulation::outputs::channels` (the maneuver CSV) without `t` and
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
/// chassis frame (`initial_state::cog_in_chassis`, as `settle_at_speed` reports it when settled).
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
    Ok(cog_in_chassis(model, &data, vehicle))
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
        let ctx = registered.context(p);
        let qdd: Vec<Sym> = (0..nq).map(|i| Sym::load(Load::Acceleration(i))).collect();
        let state = VehicleState {
            bodies: &pass.bodies,
            joints: &pass.joints,
            q: &pass.q,
            qd: &pass.qd,
            qdd: &qdd,
        };
        let cog = Vec3([0, 1, 2].map(|k| p.load(cog_field, k)));
        // The tyre results as the evaluate kernel's tyre element reads them: the runtime
        // call's global force, moment, contact point and axes (zeros off the road).
        let tyre = |f: usize| {
            let ForceKind::Tyre(element) = &model.forces[f].kind else {
                return None;
            };
            let tyre = registered.tyre_of_force(f)?;
            let call = wheel_tyre_call(model, element, tyre, &pass.bodies, &pass.qd);
            Some(tyre_result(&call))
        };
        let mut values = Vec::new();
        vehicle_channels(model, &ctx, vehicle, &state, &cog, tyre, &mut values);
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
         `vdyn_formulation::vehicle_outputs::vehicle_channels`) at `q, q̇, q̈` and the inputs: \
         the CoG point `p.cog` in vehicle axes, chassis angles, steer angles, wheel speeds, \
         tyre forces in the contact frame, suspension travel.",
        instructions,
        stores,
    ))
}
