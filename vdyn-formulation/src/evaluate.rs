//! One evaluation of the equations of motion `M q̈ = Q` with their tangents `K`, `C` at a
//! given `t, q, q̇` and inputs: signals, forward pass, backward pass, force elements.
//!
//! This is where the generic solver runs the formulation (written once over the scalar in
//! `joint`, `kinematics`, `mass_matrix`, `forces`) with `f64` into its workspace [`Data`]: the
//! forward pass into `Data`'s bodies and joints, each force element into `data.forces`,
//! `data.stiffness`, `data.damping`, the tyre element through the runtime tyre evaluation
//! (`tyre_force`) and its projection (`forces::project_tyre`). The physics modules themselves
//! know nothing of `Data`.

use crate::context::ModelValues;
use crate::data::{spin_axis, Data};
use crate::error::{Name, NonFiniteQuantity, SolverError};
use crate::forces::{force_element, project_tyre, Accumulator, TyreResult};
use crate::kinematics::forward_kinematics;
use crate::mass_matrix::backward_pass_f64;
use crate::model::{ForceKind, Model, TyreElement};
use crate::physical::first_non_finite_input;
use crate::signal::{signal, InputSample};
use crate::spatial::Vec3;
use crate::tyre_force::{
    evaluate_tyre_contact, ContactLoss, TyreContactOutput, TyreSetup, WheelKinematics,
};

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), SolverError> {
    if expected != found {
        return Err(SolverError::Dimension {
            what,
            expected,
            found,
        });
    }
    Ok(())
}

/// The kinematics stage of [`evaluate`]: checks the arguments, samples the signals and runs
/// the forward pass (body poses and velocities into `data.bodies`). Public so that the
/// per-kernel benchmarks can time it alone; [`evaluate`] calls exactly this.
pub fn prepare(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
) -> Result<(), SolverError> {
    let nq = model.nq();
    check_len("q", nq, q.len())?;
    check_len("qd", nq, qd.len())?;
    check_len("inputs", model.inputs.len(), inputs.len())?;
    check_len("data (built for another model)", nq, data.nq())?;
    check_len(
        "data bodies (built for another model)",
        model.bodies.len(),
        data.bodies.len(),
    )?;
    check_len(
        "data joints (built for another model)",
        model.joints.len(),
        data.joints.len(),
    )?;
    check_len(
        "data signals (built for another model)",
        model.signals.len(),
        data.signals.len(),
    )?;
    let non_finite = |quantity, coordinate: Option<usize>| SolverError::NonFinite {
        quantity,
        coordinate: coordinate.map(|k| Name::Owned(model.coordinates[k].name.clone())),
        element: None,
        t,
        iteration: None,
    };
    if !t.is_finite() {
        return Err(non_finite(NonFiniteQuantity::Time, None));
    }
    for k in 0..nq {
        if !q[k].is_finite() {
            return Err(non_finite(NonFiniteQuantity::Position, Some(k)));
        }
        if !qd[k].is_finite() {
            return Err(non_finite(NonFiniteQuantity::Rate, Some(k)));
        }
    }
    input_error(model, inputs, t)?;
    data.t = t;
    let ctx = ModelValues::new(model, inputs);
    for k in 0..model.signals.len() {
        data.signals[k] = signal(&ctx, model, k);
    }
    data.table_clamps += ctx.clamps.get();
    forward_kinematics_f64(model, data, q, qd);
    Ok(())
}

/// Evaluates `M` (`data.mass`), `Q` (`data.forces`: gravity, force elements, velocity terms, so
/// that `M q̈ = Q`), `K` (`data.stiffness`) and `C` (`data.damping`) at `t, q, q̇` and the
/// inputs (one sample per `Model::inputs`). Body poses and velocities are left in
/// `data.bodies`. A non-finite argument or result is an error naming it.
pub fn evaluate(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
) -> Result<(), SolverError> {
    prepare(model, data, t, q, qd, inputs)?;
    mass_matrix_and_inertial_forces(model, data);
    force_elements(model, data, q, qd, inputs)?;
    check_finite(model, data, t)
}

/// The backward pass of [`evaluate`] (after [`prepare`]): `M` into `data.mass` and the
/// inertial part of `Q` (gravity, velocity terms: seed eqs. 5–8) into `data.forces`,
/// overwriting both.
pub fn mass_matrix_and_inertial_forces(model: &Model, data: &mut Data) {
    backward_pass_f64(model, data);
}

/// The force-element stage of [`evaluate`] (after [`prepare`] at the same `q, q̇`): zeroes `K`
/// and `C`, then adds every force element (springs, dampers, tables, tyres) to `Q`, `K`, `C`.
pub fn force_elements(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
) -> Result<(), SolverError> {
    data.stiffness.fill(0.0);
    data.damping.fill(0.0);
    for index in 0..model.forces.len() {
        add_force_element(model, data, index, q, qd, inputs)?;
    }
    Ok(())
}

/// Like [`evaluate`] but `data.forces`, `data.stiffness`, `data.damping` hold only force element
/// `index`'s contribution (for checking each element's tangents; `data.mass` is not computed).
pub fn evaluate_force_element(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
    index: usize,
) -> Result<(), SolverError> {
    prepare(model, data, t, q, qd, inputs)?;
    data.forces.fill(0.0);
    data.stiffness.fill(0.0);
    data.damping.fill(0.0);
    add_force_element(model, data, index, q, qd, inputs)?;
    check_finite(model, data, t)
}

fn check_finite(model: &Model, data: &Data, t: f64) -> Result<(), SolverError> {
    let non_finite = |quantity, r: usize| SolverError::NonFinite {
        quantity,
        coordinate: Some(Name::Owned(model.coordinates[r].name.clone())),
        element: None,
        t,
        iteration: None,
    };
    let nq = model.nq();
    for r in 0..nq {
        if !data.forces[r].is_finite() {
            return Err(non_finite(NonFiniteQuantity::GeneralisedForce, r));
        }
        for c in 0..nq {
            for (matrix, quantity) in [
                (&data.mass, NonFiniteQuantity::MassMatrix),
                (&data.stiffness, NonFiniteQuantity::Stiffness),
                (&data.damping, NonFiniteQuantity::Damping),
            ] {
                if !matrix[(r, c)].is_finite() {
                    return Err(non_finite(quantity, r));
                }
            }
        }
    }
    Ok(())
}

/// The forward pass of the generic solver at `q, q̇` with `data.signals` already set:
/// [`forward_kinematics`] in `f64`, its results kept in `data` (the generic state for the
/// backward pass, the poses, velocities, `b`, `e`, `d` for the force elements and outputs).
pub(crate) fn forward_kinematics_f64(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    let ctx = ModelValues::new(model, &[]);
    forward_kinematics(
        model,
        &ctx,
        q,
        qd,
        &data.signals,
        &mut data.body_kinematics,
        &mut data.joint_kinematics,
    );
    data.table_clamps += ctx.clamps.get();
    for (state, k) in data.bodies.iter_mut().zip(&data.body_kinematics) {
        state.position = k.position.to_nalgebra();
        state.rotation = k.rotation.to_nalgebra();
        state.com = k.com.to_nalgebra();
        state.velocity = k.velocity.to_nalgebra();
        state.bias_acceleration = k.bias_acceleration.to_nalgebra();
        state.inertia = k.inertia.to_nalgebra();
    }
    for (js, k) in data.joints.iter_mut().zip(&data.joint_kinematics) {
        js.map = k.map;
        for (c, col) in k.b.iter().enumerate() {
            js.b.set_column(c, &col.to_nalgebra());
        }
        js.e = k.e.to_nalgebra();
        js.d = k.d.to_nalgebra();
    }
}

/// The generic solver's matrices as an [`Accumulator`].
struct DataMatrices<'a> {
    pub forces: &'a mut nalgebra::DVector<f64>,
    pub stiffness: &'a mut nalgebra::DMatrix<f64>,
    pub damping: &'a mut nalgebra::DMatrix<f64>,
}

impl Accumulator<f64> for DataMatrices<'_> {
    fn force(&mut self, i: usize) -> &mut f64 {
        &mut self.forces[i]
    }

    fn stiffness(&mut self, r: usize, c: usize) -> &mut f64 {
        &mut self.stiffness[(r, c)]
    }

    fn damping(&mut self, r: usize, c: usize) -> &mut f64 {
        &mut self.damping[(r, c)]
    }
}

/// Adds force element `index` of the model to `data.forces`, `data.stiffness`, `data.damping`
/// (after a forward pass at `q, q̇`; `inputs` as checked by `evaluate`).
pub fn add_force_element(
    model: &Model,
    data: &mut Data,
    index: usize,
    q: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
) -> Result<(), SolverError> {
    let Some(force) = model.forces.get(index) else {
        return Err(SolverError::InvalidModel(format!(
            "force element {index} requested, the model has {}",
            model.forces.len()
        )));
    };
    if let ForceKind::Tyre(t) = &force.kind {
        return add_tyre_element(model, data, index, t, qd);
    }
    let ctx = ModelValues::new(model, inputs);
    let mut acc = DataMatrices {
        forces: &mut data.forces,
        stiffness: &mut data.stiffness,
        damping: &mut data.damping,
    };
    let result = force_element(
        model,
        &ctx,
        index,
        &data.body_kinematics,
        &data.joint_kinematics,
        q,
        qd,
        &mut data.force_work,
        &mut acc,
    );
    data.table_clamps += ctx.clamps.get();
    result
}

/// Adds tyre element `slot` (force `index`) to `data.forces`, `data.stiffness`,
/// `data.damping`; needs a forward pass at `q̇`.
fn add_tyre_element(
    model: &Model,
    data: &mut Data,
    index: usize,
    element: &TyreElement,
    qd: &[f64],
) -> Result<(), SolverError> {
    let Some(slot) = data.tyre_of_force.get(index).copied().flatten() else {
        return Err(SolverError::InvalidModel(format!(
            "force element {index}: no tyre workspace (Data built for another model)"
        )));
    };
    let spin_axis = spin_axis(model, element).ok_or_else(|| {
        SolverError::InvalidModel(format!(
            "tyre `{}`: its spin joint is not revolute",
            model.forces[index].name
        ))
    })?;
    let wheel = &data.bodies[element.wheel];
    let kinematics = WheelKinematics {
        position: wheel.position,
        rotation: wheel.rotation,
        velocity: wheel.velocity.fixed_rows::<3>(0).into_owned(),
        angular_velocity: wheel.angular_velocity(),
        spin_rate: qd[model.joints[element.spin_joint].first_coordinate],
    };
    let step_dt = data.step_dt;
    let slot_data = &mut data.tyres[slot];
    let setup = TyreSetup {
        mirror: slot_data.mirror,
        use_mode: element.use_mode,
        contact: element.contact,
        offset: element.offset,
        spin_axis,
    };
    let evaluation = evaluate_tyre_contact(
        &slot_data.tyre,
        &setup,
        data.road.road(),
        &kinematics,
        slot_data.relaxation.as_mut().map(|r| (r, step_dt)),
    );
    let e = match evaluation {
        Ok(e) => e,
        Err(loss) => {
            // Zero forces either way; off the road is kept so the events can tell it from a
            // lifted wheel (vdyn_runtime::events).
            data.tyres[slot].output = TyreContactOutput {
                off_road: loss == ContactLoss::OffRoad,
                ..TyreContactOutput::default()
            };
            data.tyre_results[slot] = None;
            return Ok(());
        }
    };
    let out = e.output;
    if ![out.fx, out.fy, out.fz, out.mx, out.my, out.mz]
        .iter()
        .all(|x| x.is_finite())
    {
        return Err(SolverError::NonFinite {
            quantity: NonFiniteQuantity::TyreForce,
            coordinate: None,
            element: Some(Name::Owned(model.forces[index].name.clone())),
            t: data.t,
            iteration: None,
        });
    }
    data.tyres[slot].output = out;
    let t = e.tangents;
    let result = TyreResult {
        force: Vec3::from_f64(&e.force),
        moment: Vec3::from_f64(&e.moment),
        point: Vec3::from_f64(&e.point),
        normal: Vec3::from_f64(&e.normal),
        x: Vec3::from_f64(&e.x),
        y: Vec3::from_f64(&e.y),
        kz: t.kz,
        cz: t.cz,
        cx: t.cx,
        cy: t.cy,
    };
    data.tyre_results[slot] = Some(result);
    let ctx = ModelValues::new(model, &[]);
    let mut acc = DataMatrices {
        forces: &mut data.forces,
        stiffness: &mut data.stiffness,
        damping: &mut data.damping,
    };
    project_tyre(
        model,
        &ctx,
        &model.forces[index].name,
        element.wheel,
        &data.joint_kinematics,
        &result,
        &mut data.tyre_work.path,
        &mut acc,
    );
    Ok(())
}

/// A step's inputs, checked before anything is evaluated: the first non-finite one, by name.
pub fn input_error(model: &Model, inputs: &[InputSample], t: f64) -> Result<(), SolverError> {
    match first_non_finite_input(inputs) {
        None => Ok(()),
        Some(index) => {
            let s = inputs[index];
            Err(SolverError::NonFiniteInput {
                index,
                name: Name::Owned(
                    model
                        .inputs
                        .get(index)
                        .map_or_else(|| "?".to_string(), |i| i.name.clone()),
                ),
                value: s.value,
                rate: s.rate,
                accel: s.accel,
                t,
            })
        }
    }
}
