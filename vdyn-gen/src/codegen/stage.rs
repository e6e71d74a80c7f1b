//! Stage kernels (issue 4: criterion benches per kernel): the evaluate kernel restricted to the
//! stores of one [`Stage`] — `M` only, `Q` only, `K` and `C` only — by dead-code elimination
//! ([`compact`]) of the traced, hoisted `evaluate`. Nothing is re-traced: each stage keeps a
//! subsequence of `evaluate`'s instructions in the same order with the same operands, so its
//! entries are bit-identical to `evaluate`'s, and the kinematics a stage needs (all of it for
//! `Q`, the positions and rotations for `M`) stays in it. They read the same precomputed array
//! and write into the same matrices; entries a stage does not own are left untouched.

use super::lower::compact_staged;
use super::plan::{Kernel, KernelKind, Stage};
use super::tracer::Sym;

/// `evaluate` (after [`super::precompute::hoist_parameter_work`]) restricted to `stage`'s
/// stores, in their order.
pub fn stage_kernel(evaluate: &Kernel, stage: Stage) -> Kernel {
    let stores = evaluate
        .stores
        .iter()
        .filter(|(store, _)| stage.owns(*store))
        .map(|&(store, v)| (store, Sym(v)))
        .collect();
    let what = match stage {
        Stage::MassMatrix => "`M` only",
        Stage::GeneralizedForces => "`Q` only",
        Stage::TangentMatrices => "`K` and `C` only",
    };
    let doc = format!(
        "{what}: `{}` restricted to these entries by dead-code elimination (the same \
         operations in the same order: bit-identical to its results); every other entry of \
         `out` is left untouched. Not called by the step (per-kernel benchmarks).",
        evaluate.name
    );
    let stages: Vec<(String, usize)> = evaluate
        .stages
        .iter()
        .map(|(n, s)| (n.clone(), *s as usize))
        .collect();
    compact_staged(
        stage.name(),
        KernelKind::Stage(stage),
        &doc,
        evaluate.instructions.clone(),
        &stages,
        stores,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codegen::plan::{Load, Op, Store};

    /// `M00 = sin q0 · m`, `Q0 = cos q0 · g`, `K00 = −Q0`, `C00 = q̇0`: each stage keeps exactly
    /// what its stores need, in `evaluate`'s order (shared work, `cos q0 · g`, in both `Q` and
    /// `K`).
    #[test]
    fn each_stage_keeps_the_instructions_its_stores_need() {
        let evaluate = Kernel {
            name: "evaluate".into(),
            kind: KernelKind::Evaluate,
            doc: String::new(),
            instructions: vec![
                Op::Load(Load::Coordinate(0)),                   // 0
                Op::Load(Load::Parameter { field: 0, flat: 0 }), // 1 m
                Op::Sin(0),                                      // 2
                Op::Mul(2, 1),                                   // 3 M00
                Op::Cos(0),                                      // 4
                Op::Load(Load::Parameter { field: 1, flat: 0 }), // 5 g
                Op::Mul(4, 5),                                   // 6 Q0
                Op::Neg(6),                                      // 7 K00
                Op::Load(Load::Rate(0)),                         // 8 C00
            ],
            stores: vec![
                (Store::Mass(0, 0), 3),
                (Store::Force(0), 6),
                (Store::Stiffness(0, 0), 7),
                (Store::Damping(0, 0), 8),
            ],
            stages: vec![
                ("kinematics | q0".into(), 0),
                ("mass | body".into(), 3),
                ("forces | g".into(), 4),
            ],
        };
        let mass = stage_kernel(&evaluate, Stage::MassMatrix);
        assert_eq!(mass.name, "mass_matrix");
        assert_eq!(mass.kind, KernelKind::Stage(Stage::MassMatrix));
        assert_eq!(
            mass.instructions,
            vec![
                Op::Load(Load::Coordinate(0)),
                Op::Load(Load::Parameter { field: 0, flat: 0 }),
                Op::Sin(0),
                Op::Mul(2, 1),
            ]
        );
        assert_eq!(mass.stores, vec![(Store::Mass(0, 0), 3)]);
        // the force stage owns nothing of `M`: its mark is dropped
        assert_eq!(
            mass.stages,
            vec![
                ("kinematics | q0".to_string(), 0),
                ("mass | body".to_string(), 3)
            ]
        );
        let forces = stage_kernel(&evaluate, Stage::GeneralizedForces);
        assert_eq!(forces.flops(), 2, "cos, mul");
        assert_eq!(forces.stores, vec![(Store::Force(0), 3)]);
        let tangent = stage_kernel(&evaluate, Stage::TangentMatrices);
        assert_eq!(tangent.flops(), 3, "cos, mul, neg");
        assert_eq!(
            tangent.stores,
            vec![(Store::Stiffness(0, 0), 4), (Store::Damping(0, 0), 5)]
        );
        assert_eq!(
            tangent.instructions[5],
            Op::Load(Load::Rate(0)),
            "loads are kept where evaluate has them"
        );
    }
}
