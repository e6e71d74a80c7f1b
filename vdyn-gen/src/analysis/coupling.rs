//! Which coordinates each force element depends on (DESIGN §4), and the resulting patterns
//! of the mass matrix (ancestor relation) and of the stiffness and damping tangents (union
//! of `set × set` over the elements).

use vdyn_formulation::forces::Points;
use vdyn_formulation::model::{CoordinateId, ForceKind, Model};

use super::pattern::Pattern;
use super::tree::KinematicTree;

/// The coordinates a force element can change, and which tangents it contributes to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ElementSparsity {
    /// Ascending.
    pub coordinates: Vec<CoordinateId>,
    /// Contributes to `K = -∂Q/∂q` on `coordinates × coordinates`.
    pub stiffness: bool,
    /// Contributes to `C = -∂Q/∂q̇` on `coordinates × coordinates`.
    pub damping: bool,
}

/// The coordinate set of one element, from what it reads (its formulation file's
/// `dependencies`):
/// - the coordinates it reads directly (coordinate spring or damper, anti-roll bar, the spin
///   coordinate of a wheel torque);
/// - a point on a body (tyre, aero): `path(body)`;
/// - two points on bodies a and b: the coordinates on the tree path from their lowest common
///   ancestor down to a and down to b (moving the common ancestor moves both points together
///   and cannot change the distance).
///
/// The tangent flags are structural: a point spring-damper contributes to `C` even with zero
/// damping, because the damping is a parameter that a sweep may change without regenerating
/// the code. A wheel torque is an input, independent of `q` and `q̇`: no tangent. Aero drag
/// depends on the velocity and, through the body's pose, on the position: both tangents.
pub fn element_sparsity(model: &Model, tree: &KinematicTree, kind: &ForceKind) -> ElementSparsity {
    let reads = kind.dependencies(model);
    let mut coordinates = reads.coordinates;
    match reads.points {
        Points::None => {}
        Points::On { body, .. } => coordinates.extend(tree.path(Some(body))),
        Points::Between(a, b) => {
            let lca = tree.lowest_common_ancestor(a, b);
            let above: Vec<CoordinateId> = tree.path(lca);
            coordinates.extend(
                tree.path(a)
                    .into_iter()
                    .chain(tree.path(b))
                    .filter(|c| !above.contains(c)),
            );
        }
    }
    coordinates.sort_unstable();
    coordinates.dedup();
    ElementSparsity {
        coordinates,
        stiffness: reads.stiffness,
        damping: reads.damping,
    }
}

/// `M_jk ≠ 0` iff the joint of `j` is an ancestor of, or equal to, the joint of `k`, or vice
/// versa (DESIGN §3, projection of the composite inertias).
pub fn mass_pattern(model: &Model, tree: &KinematicTree) -> Pattern {
    let nq = model.nq();
    let mut pattern = Pattern::empty(nq);
    for j in 0..nq {
        for k in 0..nq {
            let (jj, jk) = (model.coordinates[j].joint, model.coordinates[k].joint);
            if tree.is_ancestor_or_equal(jj, jk) || tree.is_ancestor_or_equal(jk, jj) {
                pattern.set(j, k);
            }
        }
    }
    pattern
}

/// The unions of `set × set` over the elements that contribute to `K` and to `C`.
pub fn tangent_patterns(nq: usize, elements: &[ElementSparsity]) -> (Pattern, Pattern) {
    let mut stiffness = Pattern::empty(nq);
    let mut damping = Pattern::empty(nq);
    for element in elements {
        if element.stiffness {
            stiffness.add_block(&element.coordinates);
        }
        if element.damping {
            damping.add_block(&element.coordinates);
        }
    }
    (stiffness, damping)
}
