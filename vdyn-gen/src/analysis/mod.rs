//! Sparsity analysis (DESIGN §4): the kinematic tree, each body's path, each force element's
//! coordinate set, the patterns of `M`, `K`, `C` and the tangent `T = M + dt/2 C + dt²/4 K`,
//! a leaves-first elimination order and the symbolic `LDLᵀ` fill of `T`. Plain data,
//! deterministic: the emitters read it to touch only structural non-zeros.

pub mod coupling;
pub mod cyclic;
pub mod elimination;
pub mod pattern;
pub mod tree;

use vdyn_formulation::model::{CoordinateId, Model};

pub use coupling::ElementSparsity;
pub use pattern::Pattern;
pub use tree::{KinematicTree, TreeNode};

#[derive(Debug, Clone)]
pub struct Analysis {
    pub nq: usize,
    pub tree: KinematicTree,
    /// `body_paths[b]`: `path(b)`, the coordinates between the ground and body `b`, ascending.
    pub body_paths: Vec<Vec<CoordinateId>>,
    /// `elements[f]`: the coordinate set of force `f` (in `model.forces` order).
    pub elements: Vec<ElementSparsity>,
    /// Pattern of `M` (coordinate indices).
    pub mass: Pattern,
    /// Pattern of `K = -∂Q/∂q`.
    pub stiffness: Pattern,
    /// Pattern of `C = -∂Q/∂q̇`.
    pub damping: Pattern,
    /// Pattern of `T = M ∪ C ∪ K`.
    pub tangent: Pattern,
    /// Coordinates in elimination order (leaves first).
    pub elimination_order: Vec<CoordinateId>,
    /// `elimination_position[c]`: where coordinate `c` is in `elimination_order`.
    pub elimination_position: Vec<usize>,
    /// Pattern of the unit lower-triangular factor `L` of `P T Pᵀ = L D Lᵀ`, diagonal
    /// included, indexed by elimination position (row `p` is `elimination_order[p]`).
    pub factor: Pattern,
    /// Entries of `L` below the diagonal where `P T Pᵀ` is structurally zero.
    pub fill_in: usize,
    /// Coordinates whose value appears in no expression, only their rates (spin angles of
    /// axisymmetric wheels), ascending.
    pub cyclic: Vec<CoordinateId>,
}

impl Analysis {
    pub fn new(model: &Model) -> Analysis {
        let nq = model.nq();
        let tree = KinematicTree::new(model);
        let body_paths = (0..model.bodies.len())
            .map(|b| tree.path(Some(b)))
            .collect();
        let elements: Vec<ElementSparsity> = model
            .forces
            .iter()
            .map(|f| coupling::element_sparsity(model, &tree, &f.kind))
            .collect();
        let mass = coupling::mass_pattern(model, &tree);
        let (stiffness, damping) = coupling::tangent_patterns(nq, &elements);
        let tangent = mass.union(&damping).union(&stiffness);
        let elimination_order = elimination::elimination_order(&tree);
        let mut elimination_position = vec![0; nq];
        for (p, &c) in elimination_order.iter().enumerate() {
            elimination_position[c] = p;
        }
        let factor = elimination::symbolic_ldlt(&tangent, &elimination_order);
        let fill_in = elimination::fill_in(&tangent, &elimination_order, &factor);
        Analysis {
            nq,
            tree,
            body_paths,
            elements,
            mass,
            stiffness,
            damping,
            tangent,
            elimination_order,
            elimination_position,
            factor,
            fill_in,
            cyclic: cyclic::cyclic_coordinates(model),
        }
    }

    /// Structural non-zeros of `L` (on and below the diagonal).
    pub fn factor_nnz(&self) -> usize {
        self.factor.nnz_lower()
    }
}
