//! Force elements and their tangent contributions (DESIGN §3, seed eqs. 17–23): each element
//! adds to `Q`, `K = −∂Q/∂q` and `C = −∂Q/∂q̇`. Needs a forward pass first.
//!
//! Written once over the scalar: [`force_element`] runs with `f64` in the generic solver
//! (`evaluate::add_force_element`, into `Data`'s dense matrices) and with the compiler's traced scalar (into the plan's
//! sparse entries) through an [`Accumulator`]. Which element acts on which coordinates is
//! structure; symmetric contributions are formed on one triangle (`r ≤ c`) and mirrored.
//!
//! Everything the rest of the workspace knows about an element kind comes from here, through
//! the methods on [`ForceKind`]: its force law ([`force_element`]), its scalar constants
//! ([`ForceKind::constants`]: the one list the f64 context reads values from and the compiler
//! registers as plan parameters and FMU tunables) and what of the state it reads
//! ([`ForceKind::dependencies`]: the K/C sparsity and the cyclic-coordinate analysis). Each
//! kind's facts live in its formulation file next to its force law, so adding a kind is the
//! loader entry, one file here (and its arms below), and tests.

mod aero;
pub mod anti_roll_bar;
mod point_spring_damper;
mod tyre;

use nalgebra::Vector3;

use crate::context::{Context, ForceConstant, TableOutputs};
use crate::error::SolverError;
use crate::kinematics::{BodyKinematics, JointKinematics};
use crate::model::{BodyId, CoordinateId, ForceKind, Law, Model};
use crate::scalar::Scalar;
use crate::spatial::Vec3;
use crate::table::{Extrapolation, Table};

pub use aero::aero;
pub use anti_roll_bar::{anti_roll_bar, point_anti_roll_bar, potential as anti_roll_bar_potential};
pub use point_spring_damper::{point_spring_damper, potential as point_spring_potential};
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

/// One scalar constant of a force element: the key the formulation reads it by, its value in
/// the model, the doc string of its generated parameter, and whether (and how) the FMU
/// exposes it as a tunable parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementConstant {
    pub constant: ForceConstant,
    pub value: f64,
    /// Doc of the generated parameter field (with its unit).
    pub doc: &'static str,
    pub tunable: Option<Tunable>,
}

/// How the FMU describes a tunable constant: "`{what}` `{element}`{note}.", with `unit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tunable {
    pub what: &'static str,
    pub note: &'static str,
    /// Empty: no unit declared (the element's rate may be linear or angular).
    pub unit: &'static str,
}

impl ElementConstant {
    /// A constant that is not tunable in the FMU.
    pub const fn fixed(constant: ForceConstant, value: f64, doc: &'static str) -> ElementConstant {
        ElementConstant {
            constant,
            value,
            doc,
            tunable: None,
        }
    }

    pub const fn tunable(self, what: &'static str, note: &'static str, unit: &'static str) -> Self {
        ElementConstant {
            tunable: Some(Tunable { what, note, unit }),
            ..self
        }
    }
}

/// What of the state a force element reads (DESIGN §4): the coordinates its `Q` depends on
/// drive the structural patterns of `K` and `C`; whether it reads a wheel's pose decides
/// whether the wheel's spin angle is cyclic.
#[derive(Debug, Clone, PartialEq)]
pub struct Dependencies {
    /// Coordinates the element reads and acts on directly (a coordinate law, a bar, a torque).
    pub coordinates: Vec<CoordinateId>,
    /// Whether its `Q` depends on the values of `coordinates` (a spring, a bar), not only on
    /// their rates (a damper) or on neither (a torque).
    pub coordinate_values: bool,
    /// Body points it reads through the kinematics.
    pub points: Points,
    /// Contributes to `K = -∂Q/∂q` (structurally: a zero rate that a sweep may change counts).
    pub stiffness: bool,
    /// Contributes to `C = -∂Q/∂q̇`.
    pub damping: bool,
}

/// The body points a force element reads.
#[derive(Debug, Clone, PartialEq)]
pub enum Points {
    None,
    /// Position and velocity of `point` (body frame) of `body` and the body's axes through it
    /// (aero, a tyre centre): every coordinate on the body's path; a spin about an axis through
    /// the point leaves what it reads unchanged.
    On {
        body: BodyId,
        point: Vector3<f64>,
    },
    /// Two points on two bodies (either may be the ground), read through their distance: only
    /// the coordinates below the bodies' lowest common ancestor change it.
    Between(Option<BodyId>, Option<BodyId>),
}

impl ForceKind {
    /// Visits the element's scalar constants in order (the order of the generated parameters).
    /// Does not allocate (the f64 context looks constants up on the step path).
    pub fn constants(&self, visit: &mut dyn FnMut(ElementConstant)) {
        match self {
            ForceKind::CoordinateSpring {
                motion_ratio, law, ..
            } => coordinate_law_constants(*motion_ratio, law, SPRING_RATE, visit),
            ForceKind::CoordinateDamper {
                motion_ratio, law, ..
            } => coordinate_law_constants(*motion_ratio, law, DAMPER_RATE, visit),
            ForceKind::PointSpringDamper {
                a,
                b,
                stiffness,
                damping,
                free_length,
            } => point_spring_damper::constants(a, b, *stiffness, *damping, *free_length, visit),
            ForceKind::Aero {
                point,
                cd,
                area,
                air_density,
                ..
            } => aero::constants(point, *cd, *area, *air_density, visit),
            ForceKind::AntiRollBar(bar) => anti_roll_bar::constants(bar, visit),
            ForceKind::PointAntiRollBar(bar) => anti_roll_bar::point_constants(bar, visit),
            ForceKind::WheelTorque { .. } | ForceKind::Tyre(_) => {}
        }
    }

    /// The value of constant `constant`, if the element has it.
    pub fn constant(&self, constant: ForceConstant) -> Option<f64> {
        let mut found = None;
        self.constants(&mut |c| {
            if c.constant == constant {
                found = Some(c.value);
            }
        });
        found
    }

    /// The table of a table law (one variable, one output), if the element has one.
    pub fn law_table(&self) -> Option<&Table> {
        match self {
            ForceKind::CoordinateSpring {
                law: Law::Table(t), ..
            }
            | ForceKind::CoordinateDamper {
                law: Law::Table(t), ..
            } => Some(t),
            _ => None,
        }
    }

    /// What of the state the element reads (its module's `dependencies`).
    pub fn dependencies(&self, model: &Model) -> Dependencies {
        let direct =
            |coordinates: Vec<CoordinateId>, values: bool, k: bool, c: bool| Dependencies {
                coordinates,
                coordinate_values: values,
                points: Points::None,
                stiffness: k,
                damping: c,
            };
        match self {
            ForceKind::CoordinateSpring { coordinate, .. } => {
                direct(vec![*coordinate], true, true, false)
            }
            // reads the rate only: the coordinate itself may stay cyclic
            ForceKind::CoordinateDamper { coordinate, .. } => {
                direct(vec![*coordinate], false, false, true)
            }
            // a pure torque about the spin axis: acts on the spin coordinate, reads nothing
            ForceKind::WheelTorque { joint, .. } => direct(
                model.joints[*joint].coordinates().collect(),
                false,
                false,
                false,
            ),
            ForceKind::PointSpringDamper { a, b, .. } => point_spring_damper::dependencies(a, b),
            ForceKind::Aero { body, point, .. } => aero::dependencies(*body, point),
            ForceKind::Tyre(t) => tyre::dependencies(t),
            ForceKind::AntiRollBar(bar) => anti_roll_bar::dependencies(bar),
            ForceKind::PointAntiRollBar(bar) => anti_roll_bar::point_dependencies(bar),
        }
    }
}

/// The constants of a coordinate spring or damper: motion ratio, and slope and offset of a
/// linear law (the FMU tunes the slope, described as `rate`).
fn coordinate_law_constants(
    motion_ratio: f64,
    law: &Law,
    rate: (&'static str, &'static str),
    visit: &mut dyn FnMut(ElementConstant),
) {
    visit(ElementConstant::fixed(
        MOTION_RATIO,
        motion_ratio,
        "Motion ratio of the element.",
    ));
    if let Law::Linear { slope, offset } = law {
        visit(
            ElementConstant::fixed(SLOPE, *slope, "Slope of the linear law (N/m, N s/m).")
                .tunable(rate.0, rate.1, ""),
        );
        visit(ElementConstant::fixed(
            OFFSET,
            *offset,
            "Offset of the linear law (N).",
        ));
    }
}

const SPRING_RATE: (&str, &str) = ("Rate of the linear spring", " (N/m or N m/rad)");
const DAMPER_RATE: (&str, &str) = ("Rate of the linear damper", " (N s/m or N m s/rad)");

/// Bar-end (or spring) travel per unit coordinate of a coordinate spring or damper.
pub const MOTION_RATIO: ForceConstant = ForceConstant("motion_ratio");
/// Slope of a linear law.
pub const SLOPE: ForceConstant = ForceConstant("slope");
/// Offset of a linear law.
pub const OFFSET: ForceConstant = ForceConstant("offset");
/// The spring rate of the elements that have a spring and a damper (point spring-damper,
/// anti-roll bar): their force is linear in it, so the element evaluated with it zero is
/// its dissipative part (the energy ledger's split, `energy`).
pub const STIFFNESS: ForceConstant = ForceConstant("stiffness");

/// `V(x) = ∫₀ˣ F(ξ) dξ`, the potential of a coordinate spring's law `F` at deflection `x`
/// (so that the spring's `Q_q = −mr F(mr q) = −∂V(mr q)/∂q`): `offset x + ½ slope x²` for a
/// linear law, the exact integral of the table's piecewise cubic for a table
/// ([`table_integral`]).
pub fn law_potential(law: &Law, x: f64) -> f64 {
    match law {
        Law::Linear { slope, offset } => offset * x + 0.5 * slope * x * x,
        Law::Table(t) => table_integral(t, 0, 0.0, x),
    }
}

/// `∫ₐᵇ f(x) dx` of output `output` of a one-variable table, exact (no quadrature): each cell
/// holds `f = Σ c_p u^p` in its local `u = (x − x_cell)/h` (`table` module), so a whole cell
/// contributes `h Σ c_p/(p+1)` and a part up to `u` `h Σ c_p u^(p+1)/(p+1)`. Beyond the range
/// the law continues as the table evaluates it (DESIGN §3): linearly from the edge value `f_e`
/// and slope `f'_e` (`linear`, `error`), so the integral continues quadratically,
/// `f_e d + ½ f'_e d²` at distance `d` past the edge; constant for `clamp` (`f'_e = 0`). NaN for
/// a table of two variables or a non-finite bound. Does not allocate.
pub fn table_integral(table: &Table, output: usize, a: f64, b: f64) -> f64 {
    antiderivative(table, output, b) - antiderivative(table, output, a)
}

/// `G(x) = ∫_{x₀}^x f`, `x₀` the table's first grid point ([`table_integral`]).
fn antiderivative(table: &Table, output: usize, x: f64) -> f64 {
    let [axis] = table.axes() else {
        return f64::NAN;
    };
    let n_outputs = table.outputs().len();
    if output >= n_outputs || !x.is_finite() {
        return f64::NAN;
    }
    let h = axis.step;
    let cells = axis.len - 1;
    let cell = |k: usize| -> &[f64] { &table.coefficients()[(k * n_outputs + output) * 4..][..4] };
    // h ∫₀ᵘ Σ c_p v^p dv
    let part =
        |c: &[f64], u: f64| h * u * (c[0] + u * (c[1] / 2.0 + u * (c[2] / 3.0 + u * c[3] / 4.0)));
    let slope_beyond = |slope: f64| {
        if table.extrapolation() == Extrapolation::Clamp {
            0.0
        } else {
            slope
        }
    };
    let s = (x - axis.start) / h;
    if s < 0.0 {
        // the edge value c₀ and slope c₁/h of the first cell at u = 0
        let c = cell(0);
        let d = x - axis.start;
        return c[0] * d + 0.5 * slope_beyond(c[1] / h) * d * d;
    }
    let whole = |n: usize| (0..n).map(|k| part(cell(k), 1.0)).sum::<f64>();
    if s > cells as f64 {
        // the last cell's value Σ c_p and slope Σ p c_p / h at u = 1
        let c = cell(cells - 1);
        let d = x - axis.end();
        let value = c[0] + c[1] + c[2] + c[3];
        let slope = (c[1] + 2.0 * c[2] + 3.0 * c[3]) / h;
        return whole(cells) + value * d + 0.5 * slope_beyond(slope) * d * d;
    }
    let k = (s.floor() as usize).min(cells - 1);
    whole(k) + part(cell(k), s - k as f64)
}

/// `F(x)` and `F'(x)` of force element `index`'s scalar law (linear or a table).
pub fn law_value<S: Scalar, C: Context<S>>(ctx: &C, law: &Law, index: usize, x: S) -> (S, S) {
    match law {
        Law::Table(_) => {
            let t = ctx.force_table(index, x);
            (t.value(0), t.d(0, 0))
        }
        Law::Linear { .. } => {
            let slope = ctx.force_constant(index, SLOPE);
            let offset = ctx.force_constant(index, OFFSET);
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
            let mr = ctx.force_constant(index, MOTION_RATIO);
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
            let mr = ctx.force_constant(index, MOTION_RATIO);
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
        ForceKind::AntiRollBar(bar) => anti_roll_bar(ctx, index, bar.coordinates, q, qd, acc),
        ForceKind::PointAntiRollBar(bar) => {
            point_anti_roll_bar(model, ctx, index, bar, bodies, joints, work, acc)
        }
        ForceKind::Tyre(_) => {}
    }
    Ok(())
}
