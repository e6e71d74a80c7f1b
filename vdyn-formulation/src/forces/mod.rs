//! Force elements and their tangent contributions (DESIGN §3, seed eqs. 17–23): each element
//! adds to `Q`, `K = −∂Q/∂q` and `C = −∂Q/∂q̇`. Needs a forward pass first.
//!
//! Written once over the scalar: [`force_element`] runs with `f64` in the generic solver
//! (`evaluate::add_force_element`, into `Data`'s dense matrices) and with the compiler's traced scalar (into the plan's
//! sparse entries) through an [`Accumulator`]. Which element acts on which coordinates is
//! structure; symmetric contributions are formed on one triangle (`r ≤ c`) and mirrored.

mod aero;
mod point_spring_damper;
mod tyre;

use crate::context::{Context, ForceConstant, TableOutputs};
use crate::error::SolverError;
use crate::kinematics::{BodyKinematics, JointKinematics};
use crate::model::{ForceKind, Law, Model};
use crate::scalar::Scalar;
use crate::spatial::Vec3;

pub use aero::aero;
pub use point_spring_damper::point_spring_damper;
pub use tyre::{project_tyre, TyreResult};

/// Where force elements add to `Q`, `K`, `C`.
pub trait Accumulator<S> {
    /// `Q_i`.
    fn force(&mut self, i: usize) -> &mut S;
    /// `K_rc`.
    fn stiffness(&mut self, r: usize, c: usize) -> &mut S;
    /// `C_rc`.
    fn damping(&mut self, r: usize, c: usize) -> &mut S;
}

/// Which tangent matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tangent {
    Stiffness,
    Damping,
}

/// `M[r][c] += v`.
pub fn add<S: Scalar, A: Accumulator<S>>(acc: &mut A, m: Tangent, r: usize, c: usize, v: S) {
    let e = match m {
        Tangent::Stiffness => acc.stiffness(r, c),
        Tangent::Damping => acc.damping(r, c),
    };
    *e += v;
}

/// Adds `v`, the `(r, c)` entry (`r ≤ c`) of a symmetric contribution, to `(r, c)` and to its
/// mirror `(c, r)`: the other triangle is not computed again (and stays exactly symmetric).
pub fn add_symmetric<S: Scalar, A: Accumulator<S>>(
    acc: &mut A,
    m: Tangent,
    r: usize,
    c: usize,
    v: S,
) {
    add(acc, m, r, c, v);
    if r != c {
        add(acc, m, c, r, v);
    }
}

/// Scratch of the force elements (point Jacobians, a length's partials), one per scalar.
#[derive(Debug, Clone)]
pub struct ForceWork<S> {
    /// Point velocity Jacobians, one column per coordinate (zero off the point's path).
    pub jacobian_a: Vec<Vec3<S>>,
    pub jacobian_b: Vec<Vec3<S>>,
    /// A length's partials `s_q` (nq).
    pub length_partials: Vec<S>,
}

impl<S: Scalar> ForceWork<S> {
    pub fn new(nq: usize) -> ForceWork<S> {
        ForceWork {
            jacobian_a: vec![Vec3::zeros(); nq],
            jacobian_b: vec![Vec3::zeros(); nq],
            length_partials: vec![S::zero(); nq],
        }
    }
}

/// Global position and velocity of a body (or ground) point.
pub fn point_state<S: Scalar>(
    bodies: &[BodyKinematics<S>],
    body: Option<usize>,
    local: &Vec3<S>,
) -> (Vec3<S>, Vec3<S>) {
    match body {
        Some(b) => {
            let s = &bodies[b];
            let r = s.point_position(local);
            (r, s.velocity_at(&r))
        }
        None => (*local, Vec3::zeros()),
    }
}

/// `F(x)` and `F'(x)` of force element `index`'s scalar law (linear or a table).
pub fn law_value<S: Scalar, C: Context<S>>(ctx: &C, law: &Law, index: usize, x: S) -> (S, S) {
    match law {
        Law::Table(_) => {
            let t = ctx.force_table(index, x);
            (t.value(0), t.d(0, 0))
        }
        Law::Linear { .. } => {
            let slope = ctx.force_constant(index, ForceConstant::Slope);
            let offset = ctx.force_constant(index, ForceConstant::Offset);
            (offset + slope * x, slope)
        }
    }
}

/// Adds force element `index` (not a tyre: `tyre_force` adds those) at `q, q̇` after a forward
/// pass (`bodies`, `joints`) to `acc`.
#[allow(clippy::too_many_arguments)]
pub fn force_element<S: Scalar, C: Context<S>, A: Accumulator<S>>(
    model: &Model,
    ctx: &C,
    index: usize,
    bodies: &[BodyKinematics<S>],
    joints: &[JointKinematics<S>],
    q: &[S],
    qd: &[S],
    work: &mut ForceWork<S>,
    acc: &mut A,
) -> Result<(), SolverError> {
    let force = &model.forces[index];
    match &force.kind {
        ForceKind::CoordinateSpring {
            coordinate, law, ..
        } => {
            // F = law(mr q): Q_q −= mr F, K_qq += mr² F'.
            let c = *coordinate;
            let mr = ctx.force_constant(index, ForceConstant::MotionRatio);
            let (f, df) = law_value(ctx, law, index, mr * q[c]);
            let e = acc.force(c);
            *e -= mr * f;
            add(acc, Tangent::Stiffness, c, c, mr * mr * df);
        }
        ForceKind::CoordinateDamper {
            coordinate, law, ..
        } => {
            // F = law(mr q̇): Q_q −= mr F, C_qq += mr² F'.
            let c = *coordinate;
            let mr = ctx.force_constant(index, ForceConstant::MotionRatio);
            let (f, df) = law_value(ctx, law, index, mr * qd[c]);
            let e = acc.force(c);
            *e -= mr * f;
            add(acc, Tangent::Damping, c, c, mr * mr * df);
        }
        ForceKind::PointSpringDamper { a, b, .. } => {
            point_spring_damper(model, ctx, index, a, b, bodies, joints, work, acc)?
        }
        ForceKind::WheelTorque { joint, input } => {
            // A pure torque about the spin axis between the wheel and its parent: its virtual
            // power is τ (ω_wheel − ω_parent)·ā = τ φ̇, so only the spin coordinate receives it.
            let c = model.joints[*joint].first_coordinate;
            let e = acc.force(c);
            *e += ctx.input(*input, 0);
        }
        ForceKind::Aero { body, .. } => aero(model, ctx, index, *body, bodies, joints, work, acc),
        ForceKind::Tyre(_) => {}
    }
    Ok(())
}
