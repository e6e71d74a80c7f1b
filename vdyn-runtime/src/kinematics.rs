//! Forward pass of the semi-recursive formulation (DESIGN §3, seed eqs. 3–6), root to leaves:
//! body poses, `b`, `e`, body coordinates `Z`, and `D_c = D_p + d`.

use nalgebra::{DMatrix, Matrix3, Vector3, Vector6};

use crate::data::{BodyState, Data, JointState};
use crate::error::SolverError;
use crate::joint::{joint_map, JointMap, MAX_JOINT_DOFS};
use crate::model::{BodyId, JointKind, Model};
use crate::signal::InputSample;

/// Pose of a body frame: origin and rotation (global).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPose {
    pub position: Vector3<f64>,
    pub rotation: Matrix3<f64>,
}

impl Default for BodyPose {
    fn default() -> Self {
        BodyPose {
            position: Vector3::zeros(),
            rotation: Matrix3::identity(),
        }
    }
}

/// The signal a joint is driven by, if any.
fn joint_signal<'a>(kind: &JointKind, signals: &'a [InputSample]) -> Option<&'a InputSample> {
    match kind {
        JointKind::Macro(m) => m.rheonomic.and_then(|s| signals.get(s)),
        _ => None,
    }
}

/// Positions only: the pose of every body at coordinates `q` and signal values `signals`
/// (`r_c = r_p + A_p p̄`, `A_c = A_p Ā`). Returns the number of clamped table evaluations.
/// This is the forward kinematics the brute-force checks differentiate.
pub fn forward_positions(
    model: &Model,
    q: &[f64],
    signals: &[f64],
    poses: &mut [BodyPose],
) -> Result<u64, SolverError> {
    if q.len() != model.nq() {
        return Err(SolverError::Dimension {
            what: "q",
            expected: model.nq(),
            found: q.len(),
        });
    }
    if signals.len() != model.signals.len() {
        return Err(SolverError::Dimension {
            what: "signals",
            expected: model.signals.len(),
            found: signals.len(),
        });
    }
    if poses.len() != model.bodies.len() {
        return Err(SolverError::Dimension {
            what: "poses",
            expected: model.bodies.len(),
            found: poses.len(),
        });
    }
    let zero = [0.0; MAX_JOINT_DOFS];
    let mut clamps = 0;
    let mut map = JointMap::default();
    for &j in &model.order {
        let joint = &model.joints[j];
        let range = joint.coordinates();
        let n = range.len();
        let sample = match &joint.kind {
            JointKind::Macro(m) => m.rheonomic.map(|s| InputSample::constant(signals[s])),
            _ => None,
        };
        clamps += u64::from(joint_map(
            &joint.kind,
            &q[range],
            &zero[..n],
            sample.as_ref(),
            &mut map,
        ));
        let parent = joint.parent.map(|p| poses[p]).unwrap_or_default();
        poses[joint.child] = BodyPose {
            position: parent.position + parent.rotation * map.position,
            rotation: parent.rotation * map.rotation,
        };
    }
    Ok(clamps)
}

/// The forward pass at `q, q̇` with `data.signals` already set: fills the pose, `Z` and `D` of
/// every body and `b, e, ḃ, ė, d` of every joint.
pub(crate) fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    let ground = BodyState {
        position: Vector3::zeros(),
        rotation: Matrix3::identity(),
        com: Vector3::zeros(),
        velocity: Vector6::zeros(),
        bias_acceleration: Vector6::zeros(),
        inertia: Matrix3::zeros(),
        mass_matrix: Default::default(),
        force: Vector6::zeros(),
        composite_mass: Default::default(),
        composite_force: Vector6::zeros(),
    };
    for &j in &model.order {
        let joint = &model.joints[j];
        let range = joint.coordinates();
        let n = range.len();
        let signal = joint_signal(&joint.kind, &data.signals).copied();
        let js: &mut JointState = &mut data.joints[j];
        data.table_clamps += u64::from(joint_map(
            &joint.kind,
            &q[range.clone()],
            &qd[range.clone()],
            signal.as_ref(),
            &mut js.map,
        ));
        let parent = match joint.parent {
            Some(p) => &data.bodies[p],
            None => &ground,
        };
        let (r_p, a_p) = (parent.position, parent.rotation);
        let omega_p = parent.angular_velocity();
        let z_p = parent.velocity;
        let d_p = parent.bias_acceleration;
        let map = &js.map;

        let r_c = r_p + a_p * map.position;
        let a_c = a_p * map.rotation;
        let sig = signal.unwrap_or_default();

        // Z_c = Z_p + b q̇ + e δ̇ (seed eq. 3), b = [u + r_c × w; w], u = A_p P̄, w = A_p Ω̄.
        let mut z_c = z_p;
        for k in 0..n {
            let u = a_p * map.position_partials.column(k);
            let w = a_p * map.angular_partials.column(k);
            let col = Vector6::from_iterator((u + r_c.cross(&w)).iter().chain(w.iter()).copied());
            js.b.set_column(k, &col);
            z_c += col * qd[range.start + k];
        }
        let u_delta = a_p * map.position_signal_partial;
        let w_delta = a_p * map.angular_signal_partial;
        js.e = Vector6::from_iterator(
            (u_delta + r_c.cross(&w_delta))
                .iter()
                .chain(w_delta.iter())
                .copied(),
        );
        z_c += js.e * sig.rate;

        // ṙ_c from the body coordinates: ṙ = ṡ − r × ω.
        let omega_c = z_c.fixed_rows::<3>(3).into_owned();
        let r_c_dot = z_c.fixed_rows::<3>(0) + omega_c.cross(&r_c);

        // ḃ = [u̇ + ṙ_c × w + r_c × ẇ; ẇ], u̇ = ω_p × u + A_p dP̄/dt, ẇ = ω_p × w + A_p dΩ̄/dt;
        // d = ḃ q̇ + ė δ̇ + e δ̈ (DESIGN §3).
        let motion_rate =
            |u: Vector3<f64>, w: Vector3<f64>, p_rate: Vector3<f64>, w_rate: Vector3<f64>| {
                let u_dot = omega_p.cross(&u) + a_p * p_rate;
                let w_dot = omega_p.cross(&w) + a_p * w_rate;
                let top = u_dot + r_c_dot.cross(&w) + r_c.cross(&w_dot);
                Vector6::from_iterator(top.iter().chain(w_dot.iter()).copied())
            };
        let mut d = Vector6::zeros();
        for k in 0..n {
            let u = a_p * map.position_partials.column(k);
            let w = a_p * map.angular_partials.column(k);
            let col = motion_rate(
                u,
                w,
                map.position_partials_rate.column(k).into_owned(),
                map.angular_partials_rate.column(k).into_owned(),
            );
            js.b_rate.set_column(k, &col);
            d += col * qd[range.start + k];
        }
        js.e_rate = motion_rate(
            u_delta,
            w_delta,
            map.position_signal_partial_rate,
            map.angular_signal_partial_rate,
        );
        d += js.e_rate * sig.rate + js.e * sig.accel;
        js.d = d;

        let body = &model.bodies[joint.child];
        let child = &mut data.bodies[joint.child];
        child.position = r_c;
        child.rotation = a_c;
        child.com = r_c + a_c * body.com;
        child.inertia = a_c * body.inertia * a_c.transpose();
        child.velocity = z_c;
        child.bias_acceleration = d_p + d; // D_c = D_p + d
    }
}

/// The velocity Jacobian of a point fixed in `body` (at global position `r`): column `k` is the
/// point's velocity for `q̇_k = 1`, all other rates and signal rates zero (seed eq. 20). Only the
/// coordinates on the body's path are non-zero. `out` is 3 × nq. Needs a forward pass.
pub fn point_velocity_jacobian(
    model: &Model,
    data: &Data,
    body: Option<BodyId>,
    r: &Vector3<f64>,
    out: &mut DMatrix<f64>,
) {
    point_jacobian(model, &data.joints, body, r, out)
}

pub(crate) fn point_jacobian(
    model: &Model,
    joints: &[JointState],
    body: Option<BodyId>,
    r: &Vector3<f64>,
    out: &mut DMatrix<f64>,
) {
    out.fill(0.0);
    let mut current = body;
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        let bj = &joints[j].b;
        for (k, c) in joint.coordinates().enumerate() {
            // v = ṡ + ω × r for the unit-rate body coordinates b_k.
            let s = bj.fixed_view::<3, 1>(0, k);
            let w = bj.fixed_view::<3, 1>(3, k);
            let v = s + w.cross(r);
            out.fixed_view_mut::<3, 1>(0, c).copy_from(&v);
        }
        current = joint.parent;
    }
}

/// Body-coordinate accelerations `Ż = [s̈; ω̇] = Σ_path b q̈ + D` of `body` for accelerations `qdd`.
pub fn body_acceleration(model: &Model, data: &Data, body: BodyId, qdd: &[f64]) -> Vector6<f64> {
    let mut acc = data.bodies[body].bias_acceleration;
    let mut current = Some(body);
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        for (k, c) in joint.coordinates().enumerate() {
            acc += data.joints[j].b.column(k) * qdd[c];
        }
        current = joint.parent;
    }
    acc
}

/// Acceleration of a point given in the frame of `body`:
/// `a_P = s̈ + ω̇ × r_P + ω × v_P` (DESIGN §3).
pub fn point_acceleration(
    model: &Model,
    data: &Data,
    body: BodyId,
    local: &Vector3<f64>,
    qdd: &[f64],
) -> Vector3<f64> {
    let state = &data.bodies[body];
    let r = state.point_position(local);
    let acc = body_acceleration(model, data, body, qdd);
    let omega = state.angular_velocity();
    acc.fixed_rows::<3>(0) + acc.fixed_rows::<3>(3).cross(&r) + omega.cross(&state.velocity_at(&r))
}
