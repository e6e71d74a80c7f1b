//! Run-time checks of numbers that come from the user while a model runs (DESIGN §5, "Bad
//! numbers at run time"): the step's inputs and the bodies' masses and inertias set through an
//! API (`Simulation::set_parameters`, `GenericSimulation::set_body`, the C parameter struct,
//! the FMU's tunable parameters). The model reader checks the model file's numbers with
//! file:line:column; these are the same rules for numbers that arrive later. No allocation:
//! they return an index or a `Copy` defect, the message is formatted when it is rendered.
//! The C twin is `c/vdyn_check.c`.

use crate::sample::InputSample;

/// Why a body's mass properties are not those of a rigid body.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum BodyDefect {
    #[error("its mass or an inertia entry is not finite")]
    NonFinite,
    #[error("its mass {mass} kg is not positive")]
    MassNotPositive { mass: f64 },
    #[error("its inertia tensor is not symmetric")]
    InertiaNotSymmetric,
    #[error("its inertia tensor is not positive definite")]
    InertiaNotPositiveDefinite,
    #[error(
        "its inertia tensor breaks the triangle inequality (a principal moment exceeds the sum \
         of the other two); no rigid body has such an inertia"
    )]
    TriangleInequality,
}

impl BodyDefect {
    /// The defect's number in the C runtime (`VDYN_BODY_*` of `c/vdyn_model.h`).
    pub fn code(self) -> i32 {
        match self {
            BodyDefect::NonFinite => 1,
            BodyDefect::MassNotPositive { .. } => 2,
            BodyDefect::InertiaNotSymmetric => 3,
            BodyDefect::InertiaNotPositiveDefinite => 4,
            BodyDefect::TriangleInequality => 5,
        }
    }
}

/// The first input whose value, rate or second derivative is NaN or infinite.
pub fn first_non_finite_input(inputs: &[InputSample]) -> Option<usize> {
    inputs
        .iter()
        .position(|s| !(s.value.is_finite() && s.rate.is_finite() && s.accel.is_finite()))
}

/// What is wrong with a body of mass `mass` (kg) and inertia `inertia` about its COM
/// (row-major 3×3, kg m²), if anything.
///
/// Positive definite: the leading principal minors of `I` are positive (Sylvester). The
/// triangle inequality of the principal moments, `I₁ ≤ I₂ + I₃`, is that the second moment
/// `S = ∫ r rᵀ dm = tr(I)/2 𝟙 − I` is positive semidefinite (`I = tr(S) 𝟙 − S`, so the
/// eigenvalues of `S` are `(I_j + I_k − I_i)/2`): every principal minor of `S` is ≥ 0. The
/// model reader allows `1e-9 tr(I)` of rounding in the moments (`vdyn-model`'s
/// `check_inertia`); `S` is shifted by as much.
pub fn body_defect(mass: f64, inertia: &[f64; 9]) -> Option<BodyDefect> {
    definiteness_defect(mass, inertia).or_else(|| triangle_defect(inertia))
}

/// The part of [`body_defect`] without which the equations of motion mean nothing: finite
/// numbers, a positive mass, a symmetric positive definite inertia (`M` positive definite).
/// What the generic solver's step checks of a model whose public `bodies` may have been
/// changed by hand (the triangle inequality is a setter's check: a hand-built test model
/// may break it and still step).
pub fn definiteness_defect(mass: f64, inertia: &[f64; 9]) -> Option<BodyDefect> {
    if !(mass.is_finite() && inertia.iter().all(|x| x.is_finite())) {
        return Some(BodyDefect::NonFinite);
    }
    if mass <= 0.0 {
        return Some(BodyDefect::MassNotPositive { mass });
    }
    let i = |r: usize, c: usize| inertia[3 * r + c];
    let scale = (i(0, 0) + i(1, 1) + i(2, 2)).abs() + 1.0e-300;
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        if (i(a, b) - i(b, a)).abs() > 1.0e-12 * scale {
            return Some(BodyDefect::InertiaNotSymmetric);
        }
    }
    if !(i(0, 0) > 0.0 && minor2(&i, 0, 1) > 0.0 && det(&i) > 0.0) {
        return Some(BodyDefect::InertiaNotPositiveDefinite);
    }
    None
}

/// The principal minor of rows and columns `a`, `b` of `m`.
fn minor2(m: &dyn Fn(usize, usize) -> f64, a: usize, b: usize) -> f64 {
    m(a, a) * m(b, b) - m(a, b) * m(b, a)
}

fn det(m: &dyn Fn(usize, usize) -> f64) -> f64 {
    m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
        - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
        + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
}

/// The triangle inequality of [`body_defect`] (for a symmetric positive definite inertia).
fn triangle_defect(inertia: &[f64; 9]) -> Option<BodyDefect> {
    let i = |r: usize, c: usize| inertia[3 * r + c];
    let trace = i(0, 0) + i(1, 1) + i(2, 2);
    let scale = trace.abs() + 1.0e-300;
    let shift = 0.5 * trace + 1.0e-9 * trace;
    let s = |r: usize, c: usize| if r == c { shift - i(r, c) } else { -i(r, c) };
    // every principal minor of S ≥ 0, each against its rounding (order trace^k)
    let minors = [
        (s(0, 0), scale),
        (s(1, 1), scale),
        (s(2, 2), scale),
        (minor2(&s, 0, 1), scale * scale),
        (minor2(&s, 0, 2), scale * scale),
        (minor2(&s, 1, 2), scale * scale),
        (det(&s), scale * scale * scale),
    ];
    minors
        .iter()
        .any(|&(m, order)| m < -1.0e-12 * order)
        .then_some(BodyDefect::TriangleInequality)
}

/// The first body (index and defect) of `masses` and `inertias` that is not a rigid body's.
pub fn first_body_defect(masses: &[f64], inertias: &[[f64; 9]]) -> Option<(usize, BodyDefect)> {
    masses
        .iter()
        .zip(inertias)
        .enumerate()
        .find_map(|(b, (&m, i))| body_defect(m, i).map(|d| (b, d)))
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOX: [f64; 9] = [6.5, 0.0, 0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 2.5];

    #[test]
    fn a_solid_box_is_a_rigid_body() {
        assert_eq!(body_defect(6.0, &BOX), None);
        // a thin disc, I_z = I_x + I_y: on the boundary of the triangle inequality
        assert_eq!(
            body_defect(1.0, &[0.25, 0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.5]),
            None
        );
        // products of inertia: a rotated box stays physical
        let (c, s) = (0.6_f64, 0.8_f64);
        let (a, b) = (6.5, 5.0);
        let rotated = [
            c * c * a + s * s * b,
            c * s * (b - a),
            0.0,
            c * s * (b - a),
            s * s * a + c * c * b,
            0.0,
            0.0,
            0.0,
            2.5,
        ];
        assert_eq!(body_defect(6.0, &rotated), None);
    }

    #[test]
    fn unphysical_masses_and_inertias_are_named() {
        assert_eq!(
            body_defect(-1.0, &BOX),
            Some(BodyDefect::MassNotPositive { mass: -1.0 })
        );
        assert_eq!(
            body_defect(0.0, &BOX),
            Some(BodyDefect::MassNotPositive { mass: 0.0 })
        );
        assert_eq!(body_defect(f64::NAN, &BOX), Some(BodyDefect::NonFinite));
        let mut i = BOX;
        i[4] = -5.0;
        assert_eq!(
            body_defect(6.0, &i),
            Some(BodyDefect::InertiaNotPositiveDefinite)
        );
        i[4] = 0.0;
        assert_eq!(
            body_defect(6.0, &i),
            Some(BodyDefect::InertiaNotPositiveDefinite)
        );
        // 10 > 5 + 2.5
        i[4] = 5.0;
        i[0] = 10.0;
        assert_eq!(body_defect(6.0, &i), Some(BodyDefect::TriangleInequality));
        i = BOX;
        i[1] = 0.5;
        assert_eq!(body_defect(6.0, &i), Some(BodyDefect::InertiaNotSymmetric));
        // a product of inertia too large for the moments: not positive definite
        i[3] = 0.5;
        i[1] = 7.0;
        i[3] = 7.0;
        assert_eq!(
            body_defect(6.0, &i),
            Some(BodyDefect::InertiaNotPositiveDefinite)
        );
        assert_eq!(
            first_body_defect(&[1.0, 2.0, -3.0], &[BOX, BOX, BOX]),
            Some((2, BodyDefect::MassNotPositive { mass: -3.0 }))
        );
    }

    #[test]
    fn the_first_non_finite_input_is_found() {
        let ok = InputSample::constant(1.0);
        let mut bad = ok;
        bad.rate = f64::INFINITY;
        assert_eq!(first_non_finite_input(&[ok, ok]), None);
        assert_eq!(first_non_finite_input(&[ok, bad, ok]), Some(1));
        assert_eq!(
            first_non_finite_input(&[InputSample::constant(f64::NAN)]),
            Some(0)
        );
    }
}
