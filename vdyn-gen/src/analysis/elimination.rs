//! Static elimination order and symbolic `LDLᵀ` factorisation of the tangent pattern
//! (DESIGN §4). Eliminating the leaves of the tree first keeps the mass matrix's ancestor
//! pattern free of fill: the later neighbours of a leaf coordinate are its ancestors, which
//! are already coupled to each other. Fill comes only from force elements that couple
//! branches.

use vdyn_formulation::model::CoordinateId;

use super::pattern::Pattern;
use super::tree::KinematicTree;

/// Leaves first: joints by decreasing depth (children before parents), ties in file order;
/// within a joint its coordinates in order.
pub fn elimination_order(tree: &KinematicTree) -> Vec<CoordinateId> {
    let mut joints: Vec<usize> = (0..tree.joint_depth.len()).collect();
    joints.sort_by_key(|&j| (std::cmp::Reverse(tree.joint_depth[j]), j));
    joints
        .into_iter()
        .flat_map(|j| tree.joint_coordinates[j].iter().copied())
        .collect()
}

/// The symbolic factor of a symmetric pattern eliminated in `order`: the pattern of the unit
/// lower-triangular `L` of `P T Pᵀ = L D Lᵀ`, indexed by elimination position (row `p` is
/// coordinate `order[p]`), diagonal included. Graph elimination: eliminating a node joins all
/// of its not yet eliminated neighbours into a clique.
pub fn symbolic_ldlt(pattern: &Pattern, order: &[CoordinateId]) -> Pattern {
    let n = pattern.size();
    let mut graph = pattern.permuted(order);
    let mut factor = Pattern::empty(n);
    for p in 0..n {
        factor.set(p, p);
        let later: Vec<usize> = ((p + 1)..n)
            .filter(|&q| graph.get(q, p) || graph.get(p, q))
            .collect();
        for &q in &later {
            factor.set(q, p);
            for &r in &later {
                graph.set(q, r);
            }
        }
    }
    factor
}

/// Entries of the factor (strictly below the diagonal) that the permuted pattern does not
/// have.
pub fn fill_in(pattern: &Pattern, order: &[CoordinateId], factor: &Pattern) -> usize {
    let permuted = pattern.permuted(order);
    let n = pattern.size();
    (0..n)
        .map(|q| {
            (0..q)
                .filter(|&p| factor.get(q, p) && !permuted.get(q, p))
                .count()
        })
        .sum()
}
