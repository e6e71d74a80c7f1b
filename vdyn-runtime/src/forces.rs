//! Force elements and their tangent contributions (DESIGN §3, seed eqs. 17–23): each element
//! adds to `Q`, `K = −∂Q/∂q` and `C = −∂Q/∂q̇` of `data`. Needs a forward pass first.

use nalgebra::{Matrix3, Vector3};

use crate::data::Data;
use crate::error::SolverError;
use crate::kinematics::point_jacobian;
use crate::model::{BodyPoint, ForceKind, Law, Model, TyreElement};
use crate::signal::InputSample;
use crate::table::TableValue;
use crate::tyre_force::{evaluate_tyre, spin_axis, TyreContactOutput, TyreSetup, WheelKinematics};

/// `F(x)` and `F'(x)` of a scalar law, and whether a table clamped `x`.
pub fn law_value(law: &Law, x: f64) -> (f64, f64, bool) {
    match law {
        Law::Linear { slope, offset } => (offset + slope * x, *slope, false),
        Law::Table(table) => {
            let mut out = [TableValue::default()];
            let clamped = table.eval(&[x], &mut out);
            (out[0].value, out[0].d[0], clamped)
        }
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
    match &force.kind {
        ForceKind::CoordinateSpring {
            coordinate,
            motion_ratio,
            law,
        } => {
            // F = law(mr q): Q_q −= mr F, K_qq += mr² F'.
            let c = *coordinate;
            let (f, df, clamped) = law_value(law, motion_ratio * q[c]);
            data.table_clamps += u64::from(clamped);
            data.forces[c] -= motion_ratio * f;
            data.stiffness[(c, c)] += motion_ratio * motion_ratio * df;
        }
        ForceKind::CoordinateDamper {
            coordinate,
            motion_ratio,
            law,
        } => {
            // F = law(mr q̇): Q_q −= mr F, C_qq += mr² F'.
            let c = *coordinate;
            let (f, df, clamped) = law_value(law, motion_ratio * qd[c]);
            data.table_clamps += u64::from(clamped);
            data.forces[c] -= motion_ratio * f;
            data.damping[(c, c)] += motion_ratio * motion_ratio * df;
        }
        ForceKind::PointSpringDamper {
            a,
            b,
            stiffness,
            damping,
            free_length,
        } => point_spring_damper(
            model,
            data,
            &force.name,
            a,
            b,
            *stiffness,
            *damping,
            *free_length,
        )?,
        ForceKind::WheelTorque { joint, input } => {
            // A pure torque about the spin axis between the wheel and its parent: its virtual
            // power is τ (ω_wheel − ω_parent)·ā = τ φ̇, so only the spin coordinate receives it.
            let c = model.joints[*joint].first_coordinate;
            data.forces[c] += inputs[*input].value;
        }
        ForceKind::Aero {
            body,
            point,
            cd,
            area,
            air_density,
        } => aero(model, data, *body, point, 0.5 * air_density * cd * area),
        ForceKind::Tyre(t) => add_tyre_element(model, data, index, t, qd)?,
    }
    Ok(())
}

/// Global position and velocity of a body (or ground) point.
fn point_state(data: &Data, p: &BodyPoint) -> (Vector3<f64>, Vector3<f64>) {
    match p.body {
        Some(b) => {
            let s = &data.bodies[b];
            let r = s.point_position(&p.point);
            (r, s.velocity_at(&r))
        }
        None => (p.point, Vector3::zeros()),
    }
}

/// Linear spring-damper between points A and B: tension `F = k (s − s0) + c ṡ` along
/// `u_AB`; `s_q = u_ABᵀ (J_B − J_A)` from unit velocities (seed eqs. 20–21),
/// `Q −= s_qᵀ F`, `K += s_qᵀ k s_q` (second derivatives of `s` neglected, seed eq. 19),
/// `C += s_qᵀ c s_q` (exact).
#[allow(clippy::too_many_arguments)]
fn point_spring_damper(
    model: &Model,
    data: &mut Data,
    name: &str,
    a: &BodyPoint,
    b: &BodyPoint,
    k: f64,
    c: f64,
    s0: f64,
) -> Result<(), SolverError> {
    let (r_a, v_a) = point_state(data, a);
    let (r_b, v_b) = point_state(data, b);
    let d = r_b - r_a;
    let s = d.norm();
    if s.is_nan() || s <= 1e-12 {
        return Err(SolverError::Degenerate {
            element: name.to_string(),
            reason: format!(
                "its two points coincide (length {s:e}): the line of action is undefined"
            ),
        });
    }
    let u = d / s;
    let s_dot = u.dot(&(v_b - v_a));
    let tension = k * (s - s0) + c * s_dot;
    point_jacobian(
        model,
        &data.joints,
        a.body,
        &r_a,
        &mut data.point_jacobian_a,
    );
    point_jacobian(
        model,
        &data.joints,
        b.body,
        &r_b,
        &mut data.point_jacobian_b,
    );
    let nq = data.nq();
    for i in 0..nq {
        let mut sq = 0.0;
        for r in 0..3 {
            sq += u[r] * (data.point_jacobian_b[(r, i)] - data.point_jacobian_a[(r, i)]);
        }
        data.length_partials[i] = sq;
    }
    for i in 0..nq {
        let si = data.length_partials[i];
        if si == 0.0 {
            continue;
        }
        data.forces[i] -= si * tension;
        for j in 0..nq {
            let sj = data.length_partials[j];
            data.stiffness[(i, j)] += si * k * sj;
            data.damping[(i, j)] += si * c * sj;
        }
    }
    Ok(())
}

/// Aerodynamic drag `F = −½ ρ cd A |v| v` at a body point (still air); `Q += J_Pᵀ F`,
/// `C = −∂Q/∂q̇ = J_Pᵀ ½ρ cd A (|v| I + v vᵀ/|v|) J_P` (exact); K is neglected.
fn aero(model: &Model, data: &mut Data, body: usize, point: &Vector3<f64>, half_rho_cd_a: f64) {
    let state = &data.bodies[body];
    let r = state.point_position(point);
    let v = state.velocity_at(&r);
    let speed = v.norm();
    let f = -v * (half_rho_cd_a * speed);
    let dfdv = if speed > 0.0 {
        (Matrix3::identity() * speed + v * v.transpose() / speed) * half_rho_cd_a
    } else {
        Matrix3::zeros()
    };
    point_jacobian(
        model,
        &data.joints,
        Some(body),
        &r,
        &mut data.point_jacobian_a,
    );
    let nq = data.nq();
    let jac = &data.point_jacobian_a;
    for i in 0..nq {
        let ji = jac.fixed_view::<3, 1>(0, i);
        if ji.iter().all(|x| *x == 0.0) {
            continue;
        }
        data.forces[i] += ji.dot(&f);
        let row = ji.transpose() * dfdv;
        for j in 0..nq {
            data.damping[(i, j)] += (row * jac.fixed_view::<3, 1>(0, j))[(0, 0)];
        }
    }
}

/// Adds tyre element `slot` (force `index`) to `data.forces`, `data.stiffness`,
/// `data.damping` (`Q`, `K`, `C` as in the module comment of [`crate::tyre_force`], which
/// evaluates the contact and knows no workspace); needs a forward pass at `q̇`.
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
    let evaluation = evaluate_tyre(
        &slot_data.tyre,
        &setup,
        data.road.road(),
        &kinematics,
        slot_data.relaxation.as_mut().map(|r| (r, step_dt)),
    );
    let Some(e) = evaluation else {
        data.tyres[slot].output = TyreContactOutput::default();
        return Ok(());
    };
    let out = e.output;
    if ![out.fx, out.fy, out.fz, out.mx, out.my, out.mz]
        .iter()
        .all(|x| x.is_finite())
    {
        return Err(SolverError::NonFinite {
            what: format!("force of tyre `{}`", model.forces[index].name),
            t: data.t,
            iteration: None,
        });
    }
    data.tyres[slot].output = out;
    let (force, moment, tangents) = (e.force, e.moment, e.tangents);
    // Q, and the contact point's Jacobian projected on the contact axes, over the wheel's path.
    let work = &mut data.tyre_work;
    work.coordinates.clear();
    let mut current = Some(element.wheel);
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        let columns = &data.joints[j].b;
        for (k, c) in joint.coordinates().enumerate() {
            let s = columns.fixed_view::<3, 1>(0, k);
            let w = columns.fixed_view::<3, 1>(3, k).into_owned();
            let v = s + w.cross(&e.point);
            data.forces[c] += v.dot(&force) + w.dot(&moment);
            work.coordinates.push(c);
            work.normal[c] = v.dot(&e.normal);
            work.longitudinal[c] = v.dot(&e.x);
            work.lateral[c] = v.dot(&e.y);
        }
        current = joint.parent;
    }
    for &i in &work.coordinates {
        for &j in &work.coordinates {
            let nn = work.normal[i] * work.normal[j];
            data.stiffness[(i, j)] += tangents.kz * nn;
            data.damping[(i, j)] += tangents.cz * nn
                + tangents.cx * work.longitudinal[i] * work.longitudinal[j]
                + tangents.cy * work.lateral[i] * work.lateral[j];
        }
    }
    Ok(())
}
