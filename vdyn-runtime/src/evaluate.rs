//! One evaluation of the equations of motion `M q̈ = Q` with their tangents `K`, `C` at a
//! given `t, q, q̇` and inputs: signals, forward pass, backward pass, force elements.

use crate::context::ModelValues;
use crate::data::Data;
use crate::error::SolverError;
use crate::forces::add_force_element;
use crate::kinematics::forward_kinematics_f64;
use crate::mass_matrix::backward_pass_f64;
use crate::model::Model;
use crate::signal::{signal, InputSample};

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
    let non_finite = |what: String| SolverError::NonFinite {
        what,
        t,
        iteration: None,
    };
    if !t.is_finite() {
        return Err(non_finite("time".into()));
    }
    for (k, c) in model.coordinates.iter().enumerate() {
        if !q[k].is_finite() {
            return Err(non_finite(format!(
                "coordinate `{}` (q[{k}] = {})",
                c.name, q[k]
            )));
        }
        if !qd[k].is_finite() {
            return Err(non_finite(format!(
                "rate of coordinate `{}` (qd[{k}] = {})",
                c.name, qd[k]
            )));
        }
    }
    for (i, input) in model.inputs.iter().enumerate() {
        let s = &inputs[i];
        if !(s.value.is_finite() && s.rate.is_finite() && s.accel.is_finite()) {
            return Err(non_finite(format!("input `{}` ({s:?})", input.name)));
        }
    }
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
    let name = |k: usize| &model.coordinates[k].name;
    let nq = model.nq();
    for r in 0..nq {
        if !data.forces[r].is_finite() {
            return Err(SolverError::NonFinite {
                what: format!("generalised force Q of `{}`", name(r)),
                t,
                iteration: None,
            });
        }
        for c in 0..nq {
            for (matrix, label) in [
                (&data.mass, "M"),
                (&data.stiffness, "K"),
                (&data.damping, "C"),
            ] {
                if !matrix[(r, c)].is_finite() {
                    return Err(SolverError::NonFinite {
                        what: format!("{label}[`{}`, `{}`]", name(r), name(c)),
                        t,
                        iteration: None,
                    });
                }
            }
        }
    }
    Ok(())
}
