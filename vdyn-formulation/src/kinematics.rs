//! Forward pass of the semi-recursive formulation (DESIGN §3, seed eqs. 3–6), root to leaves:
//! body poses, `b`, `e`, body coordinates `Z`, and `D_c = D_p + d`. Written once over the
//! scalar ([`forward_kinematics`]): the generic solver runs it with `f64`, the compiler traces
//! it into the plan.

use nalgebra::{Matrix3, Vector3};

use crate::context::{Context, ModelValues};
use crate::error::SolverError;
use crate::joint::{joint_map, JointMap, MAX_JOINT_DOFS};
use crate::model::{JointKind, Model};
use crate::scalar::Scalar;
use crate::signal::{InputSample, Sample};
use crate::spatial::{Mat3, Vec3, Vec6};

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

/// The state of one body after the forward pass (all global), over the scalar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyKinematics<S> {
    /// Frame origin `r`.
    pub position: Vec3<S>,
    /// Frame rotation `A` (body to global).
    pub rotation: Mat3<S>,
    /// Centre of mass `g`.
    pub com: Vec3<S>,
    /// Body coordinates `Z = [ṡ; ω]` (seed eq. 2).
    pub velocity: Vec6<S>,
    /// `D`: the part of `Ż` not proportional to `q̈` (`Ż = Σ_path b q̈ + D`).
    pub bias_acceleration: Vec6<S>,
    /// Inertia about the COM, global axes, `J = A J_local Aᵀ`.
    pub inertia: Mat3<S>,
}

impl<S: Scalar> BodyKinematics<S> {
    /// Ground: the global frame at rest.
    pub fn ground() -> BodyKinematics<S> {
        BodyKinematics {
            position: Vec3::zeros(),
            rotation: Mat3::identity(),
            com: Vec3::zeros(),
            velocity: Vec6::zeros(),
            bias_acceleration: Vec6::zeros(),
            inertia: Mat3::zeros(),
        }
    }

    /// Angular velocity `ω`.
    pub fn angular_velocity(&self) -> Vec3<S> {
        self.velocity.bottom()
    }

    /// Global position of a point given in the body frame.
    pub fn point_position(&self, local: &Vec3<S>) -> Vec3<S> {
        self.position.add(&self.rotation.mul_vec(local))
    }

    /// Velocity of the body point currently at global position `r` (`v = ṡ + ω × r`).
    pub fn velocity_at(&self, r: &Vec3<S>) -> Vec3<S> {
        self.velocity.top().add(&self.angular_velocity().cross(r))
    }
}

/// The kinematic quantities of one joint after the forward pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointKinematics<S> {
    /// The joint's kinematic map (parent frame).
    pub map: JointMap<S>,
    /// `b = [u + r_c × w; w]` (global, seed eq. 3); the joint's first `n` columns.
    pub b: [Vec6<S>; MAX_JOINT_DOFS],
    /// `e`: body-coordinate velocity per unit rheonomic rate `δ̇`.
    pub e: Vec6<S>,
    /// `d = ḃ q̇ + ė δ̇ + e δ̈` (seed eq. 4).
    pub d: Vec6<S>,
}

impl<S: Scalar> Default for JointKinematics<S> {
    fn default() -> Self {
        JointKinematics::new()
    }
}

impl<S: Scalar> JointKinematics<S> {
    pub fn new() -> JointKinematics<S> {
        JointKinematics {
            map: JointMap::new(),
            b: [Vec6::zeros(); MAX_JOINT_DOFS],
            e: Vec6::zeros(),
            d: Vec6::zeros(),
        }
    }
}

/// The forward pass (seed eqs. 3–6), root to leaves, at `q, q̇` and the signal samples: every
/// body's pose, `Z` and `D`, every joint's `b`, `e`, `d`. `bodies`, `joints` are indexed like
/// the model's.
pub fn forward_kinematics<S: Scalar, C: Context<S>>(
    model: &Model,
    ctx: &C,
    q: &[S],
    qd: &[S],
    signals: &[Sample<S>],
    bodies: &mut [BodyKinematics<S>],
    joints: &mut [JointKinematics<S>],
) {
    let ground = BodyKinematics::ground();
    for &j in &model.order {
        let joint = &model.joints[j];
        ctx.stage("kinematics: joint map", &joint.name);
        let range = joint.coordinates();
        let n = range.len();
        let signal = match &joint.kind {
            JointKind::Macro(m) => m.rheonomic.map(|s| signals[s]),
            _ => None,
        };
        let map = joint_map(
            ctx,
            &joint.kind,
            j,
            &q[range.clone()],
            &qd[range.clone()],
            signal,
        );
        let sig = signal.unwrap_or_else(Sample::zero);
        let parent = match joint.parent {
            Some(b) => bodies[b],
            None => ground,
        };
        let (r_p, a_p) = (parent.position, parent.rotation);
        let omega_p = parent.angular_velocity();
        let z_p = parent.velocity;
        let d_p = parent.bias_acceleration;

        ctx.stage("kinematics: frame r, A", &joint.name);
        let r_c = r_p.add(&a_p.mul_vec(&map.position));
        let a_c = a_p.mul(&map.rotation);
        ctx.stage("kinematics: b columns, velocity", &joint.name);

        // Z_c = Z_p + b q̇ + e δ̇ (seed eq. 3), b = [u + r_c × w; w], u = A_p P̄, w = A_p Ω̄.
        let mut z_c = z_p;
        let mut b = [Vec6::zeros(); MAX_JOINT_DOFS];
        let mut u = [Vec3::zeros(); MAX_JOINT_DOFS];
        let mut w = [Vec3::zeros(); MAX_JOINT_DOFS];
        for k in 0..n {
            u[k] = a_p.mul_vec(&map.position_partials[k]);
            w[k] = a_p.mul_vec(&map.angular_partials[k]);
            b[k] = Vec6::from_parts(&u[k].add(&r_c.cross(&w[k])), &w[k]);
            z_c = z_c.add(&b[k].scale(qd[range.start + k]));
        }
        let u_delta = a_p.mul_vec(&map.position_signal_partial);
        let w_delta = a_p.mul_vec(&map.angular_signal_partial);
        let e = Vec6::from_parts(&u_delta.add(&r_c.cross(&w_delta)), &w_delta);
        z_c = z_c.add(&e.scale(sig.rate));

        // ṙ_c from the body coordinates: ṙ = ṡ − r × ω.
        let omega_c = z_c.bottom();
        let r_c_dot = z_c.top().add(&omega_c.cross(&r_c));

        // ḃ = [u̇ + ṙ_c × w + r_c × ẇ; ẇ], u̇ = ω_p × u + A_p dP̄/dt, ẇ = ω_p × w + A_p dΩ̄/dt;
        // d = ḃ q̇ + ė δ̇ + e δ̈ (seed eq. 4, DESIGN §3).
        let motion_rate = |u: Vec3<S>, w: Vec3<S>, p_rate: Vec3<S>, w_rate: Vec3<S>| {
            let u_dot = omega_p.cross(&u).add(&a_p.mul_vec(&p_rate));
            let w_dot = omega_p.cross(&w).add(&a_p.mul_vec(&w_rate));
            let top = u_dot.add(&r_c_dot.cross(&w)).add(&r_c.cross(&w_dot));
            Vec6::from_parts(&top, &w_dot)
        };
        ctx.stage("kinematics: bias acceleration d", &joint.name);
        // `motion_rate` is linear in its arguments, so Σ_k ḃ_k q̇_k + ė δ̇ is `motion_rate` of
        // the rate-weighted sums: one set of cross products per joint instead of one per
        // column.
        let mut weighted = [Vec3::zeros(); 4];
        let columns = (0..n)
            .map(|k| {
                (
                    qd[range.start + k],
                    u[k],
                    w[k],
                    map.position_partials_rate[k],
                    map.angular_partials_rate[k],
                )
            })
            .chain(std::iter::once((
                sig.rate,
                u_delta,
                w_delta,
                map.position_signal_partial_rate,
                map.angular_signal_partial_rate,
            )));
        for (rate, u, w, p_rate, w_rate) in columns {
            for (sum, v) in weighted.iter_mut().zip([u, w, p_rate, w_rate]) {
                *sum = sum.add(&v.scale(rate));
            }
        }
        let [u_sum, w_sum, p_rate_sum, w_rate_sum] = weighted;
        let d = motion_rate(u_sum, w_sum, p_rate_sum, w_rate_sum).add(&e.scale(sig.accel));

        let body = joint.child;
        ctx.stage("kinematics: com, inertia", &joint.name);
        let com_local = ctx.com_vector(body);
        let j_local = ctx.inertia_matrix(body);
        bodies[body] = BodyKinematics {
            position: r_c,
            rotation: a_c,
            com: r_c.add(&a_c.mul_vec(&com_local)),
            // symmetric: one triangle, and the composite inertias stay symmetric
            inertia: Mat3::congruence_symmetric(&a_c, &j_local),
            velocity: z_c,
            bias_acceleration: d_p.add(&d), // D_c = D_p + d (seed eq. 4)
        };
        joints[j] = JointKinematics { map, b, e, d };
    }
}

/// Positions only: the pose of every body at coordinates `q` and signal values `signals`
/// (`r_c = r_p + A_p p̄`, `A_c = A_p Ā`). Returns the number of table evaluations outside their range.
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
    let ctx = ModelValues::new(model, &[]);
    for &j in &model.order {
        let joint = &model.joints[j];
        let range = joint.coordinates();
        let n = range.len();
        let sample = match &joint.kind {
            JointKind::Macro(m) => m.rheonomic.map(|s| InputSample::constant(signals[s])),
            _ => None,
        };
        let map = joint_map(&ctx, &joint.kind, j, &q[range], &zero[..n], sample);
        let parent = joint.parent.map(|p| poses[p]).unwrap_or_default();
        poses[joint.child] = BodyPose {
            position: parent.position + parent.rotation * map.position.to_nalgebra(),
            rotation: parent.rotation * map.rotation.to_nalgebra(),
        };
    }
    Ok(ctx.clamps.get())
}

/// The velocity Jacobian of a point fixed in `body` at global position `r` (seed eq. 20):
/// column `k` is the point's velocity for `q̇_k = 1`, `v = ṡ + ω × r` of the unit-rate body
/// coordinates `b_k`; zero for the coordinates off the body's path. `out` has nq columns.
pub fn point_jacobian<S: Scalar>(
    model: &Model,
    joints: &[JointKinematics<S>],
    body: Option<usize>,
    r: &Vec3<S>,
    out: &mut [Vec3<S>],
) {
    out.fill(Vec3::zeros());
    let mut current = body;
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        for (k, c) in joint.coordinates().enumerate() {
            let col = joints[j].b[k];
            out[c] = col.top().add(&col.bottom().cross(r));
        }
        current = joint.parent;
    }
}

/// Body-coordinate accelerations `Ż = [s̈; ω̇] = Σ_path b q̈ + D` of `body` for accelerations
/// `qdd` (seed eqs. 3–4: `D` the forward pass's bias acceleration).
pub fn body_acceleration<S: Scalar>(
    model: &Model,
    bodies: &[BodyKinematics<S>],
    joints: &[JointKinematics<S>],
    body: usize,
    qdd: &[S],
) -> Vec6<S> {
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

/// Acceleration of the point of `body` at global position `r` for accelerations `qdd`:
/// `a_P = s̈ + ω̇ × r + ω × v_P` (DESIGN §3, [`body_acceleration`] for `s̈`, `ω̇`).
pub fn point_acceleration<S: Scalar>(
    model: &Model,
    bodies: &[BodyKinematics<S>],
    joints: &[JointKinematics<S>],
    body: usize,
    r: &Vec3<S>,
    qdd: &[S],
) -> Vec3<S> {
    let state = &bodies[body];
    let acc = body_acceleration(model, bodies, joints, body, qdd);
    acc.top()
        .add(&acc.bottom().cross(r))
        .add(&state.angular_velocity().cross(&state.velocity_at(r)))
}
