//! Hoisting of parameter-only work (DESIGN §5: "constant blocks not recomputed"): every value
//! of the evaluate kernel that depends on the parameter struct and constants only (`m·com`,
//! inertia sums, joint-origin products, the mass-matrix blocks of bodies whose coordinates
//! are absent or cyclic, ...) is computed once by a `precompute` kernel, when the simulation
//! is built or its parameters change, into a fixed array the evaluate kernel loads
//! ([`Load::Precomputed`]). The arithmetic is moved, not changed: the same operations on the
//! same operands in the same order, so results are bit-identical to the unhoisted kernel.
//! Table and tyre calls stay in the evaluate kernel (they count clamps and read the state).

use super::lower::{compact_staged, operands};
use super::plan::{Kernel, KernelKind, Load, Op, Store};
use super::tracer::Sym;

/// What a value of the evaluate kernel depends on (ordered: the class of an operation is the
/// largest of its operands').
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Dependence {
    /// Constants only (already folded by the tracer, except as operands).
    Constant,
    /// Parameters and constants: computable before the first step.
    Parameter,
    /// The state, the inputs, a table or a tyre call.
    Varying,
}

/// Splits `evaluate` into a `precompute` kernel (parameters → `precomputed[k]`, one store per
/// hoisted value in instruction order) and the evaluate kernel that loads them. A hoisted value
/// is a parameter-only operation (not a bare parameter load) used by a varying operation or
/// stored. Returns `(precompute, evaluate)`; the precompute kernel has no stores when there is
/// nothing to hoist.
pub fn hoist_parameter_work(evaluate: &Kernel) -> (Kernel, Kernel) {
    let ops = &evaluate.instructions;
    let mut class = Vec::with_capacity(ops.len());
    for op in ops {
        let c = match op {
            Op::Constant(_) => Dependence::Constant,
            Op::Load(Load::Parameter { .. }) => Dependence::Parameter,
            Op::Load(_)
            | Op::TableCall { .. }
            | Op::TableOutput { .. }
            | Op::TyreCall { .. }
            | Op::TyreOutput { .. } => Dependence::Varying,
            other => operands(other)
                .iter()
                .map(|&o| class[o as usize])
                .max()
                .unwrap_or(Dependence::Constant),
        };
        class.push(c);
    }
    let computed_parameter =
        |i: usize| class[i] == Dependence::Parameter && !matches!(ops[i], Op::Load(_));
    let mut hoisted = vec![false; ops.len()];
    for (i, op) in ops.iter().enumerate() {
        if class[i] == Dependence::Varying {
            for o in operands(op) {
                hoisted[o as usize] |= computed_parameter(o as usize);
            }
        }
    }
    for &(_, v) in &evaluate.stores {
        hoisted[v as usize] |= computed_parameter(v as usize);
    }
    let mut slot = vec![usize::MAX; ops.len()];
    let mut precompute_stores = Vec::new();
    for i in 0..ops.len() {
        if hoisted[i] {
            slot[i] = precompute_stores.len();
            precompute_stores.push((Store::Precomputed(slot[i]), Sym(i as u32)));
        }
    }
    // The precompute kernel: the parameter-only instructions (varying ones become dead
    // placeholders dropped by `compact`, which keeps the indices valid meanwhile).
    let precompute_ops: Vec<Op> = ops
        .iter()
        .enumerate()
        .map(|(i, op)| {
            if class[i] == Dependence::Varying {
                Op::Constant(0.0)
            } else {
                *op
            }
        })
        .collect();
    // both kernels keep `evaluate`'s instruction indices until `compact`: its stage marks
    let stages: Vec<(String, usize)> = evaluate
        .stages
        .iter()
        .map(|(n, s)| (n.clone(), *s as usize))
        .collect();
    let precompute = compact_staged(
        "precompute",
        KernelKind::Precompute,
        "The parameter-only values of `evaluate`, computed once per parameter set \
         (`Simulation::new`, `Simulation::set_parameters`).",
        precompute_ops,
        &stages,
        precompute_stores,
    );
    let evaluate_ops: Vec<Op> = ops
        .iter()
        .enumerate()
        .map(|(i, op)| {
            if hoisted[i] {
                Op::Load(Load::Precomputed(slot[i]))
            } else {
                *op
            }
        })
        .collect();
    let evaluate_stores = evaluate.stores.iter().map(|&(s, v)| (s, Sym(v))).collect();
    let evaluate = compact_staged(
        &evaluate.name,
        evaluate.kind,
        &evaluate.doc,
        evaluate_ops,
        &stages,
        evaluate_stores,
    );
    (precompute, evaluate)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codegen::plan::{Store, TableParts};

    /// `Q0 = (m·g)·q0 + m·g`, `M00 = m·m`: `m·g` and `m·m` are hoisted, the product with
    /// `q0` stays; the kernels' flops add up to the original's.
    #[test]
    fn parameter_products_are_hoisted_and_state_work_stays() {
        let m = Load::Parameter { field: 0, flat: 0 };
        let g = Load::Parameter { field: 1, flat: 0 };
        let kernel = Kernel {
            name: "evaluate".into(),
            kind: KernelKind::Evaluate,
            doc: String::new(),
            instructions: vec![
                Op::Load(m),                   // 0
                Op::Load(g),                   // 1
                Op::Mul(0, 1),                 // 2 m g
                Op::Load(Load::Coordinate(0)), // 3
                Op::Mul(2, 3),                 // 4
                Op::Add(4, 2),                 // 5
                Op::Mul(0, 0),                 // 6 m m
                Op::Constant(2.0),             // 7
                Op::Mul(7, 1),                 // 8 2 g, only used by 9
                Op::Add(8, 8),                 // 9 4 g: stored
            ],
            stores: vec![
                (Store::Force(0), 5),
                (Store::Mass(0, 0), 6),
                (Store::Force(1), 9),
            ],
            stages: vec![("gravity | m".into(), 0), ("mass | m".into(), 6)],
        };
        let (pre, eval) = hoist_parameter_work(&kernel);
        // the stage marks follow the instructions into both kernels
        assert_eq!(
            eval.stages,
            vec![("gravity | m".to_string(), 0), ("mass | m".to_string(), 4)]
        );
        assert_eq!(
            pre.stages,
            vec![("gravity | m".to_string(), 0), ("mass | m".to_string(), 3)]
        );
        assert_eq!(
            pre.stores.iter().map(|s| s.0).collect::<Vec<_>>(),
            vec![
                Store::Precomputed(0),
                Store::Precomputed(1),
                Store::Precomputed(2)
            ]
        );
        assert_eq!(pre.flops(), 4, "m g, m m, 2 g, 4 g");
        assert_eq!(eval.flops(), 2, "(m g) q0 + m g");
        assert_eq!(
            eval.instructions,
            vec![
                Op::Load(Load::Precomputed(0)),
                Op::Load(Load::Coordinate(0)),
                Op::Mul(0, 1),
                Op::Add(2, 0),
                Op::Load(Load::Precomputed(1)),
                Op::Load(Load::Precomputed(2)),
            ]
        );
        assert_eq!(
            eval.stores,
            vec![
                (Store::Force(0), 3),
                (Store::Mass(0, 0), 4),
                (Store::Force(1), 5)
            ]
        );
    }

    /// A table call on parameter-only arguments stays in `evaluate` (it counts clamps).
    #[test]
    fn table_calls_are_not_hoisted() {
        let kernel = Kernel {
            name: "evaluate".into(),
            kind: KernelKind::Evaluate,
            doc: String::new(),
            instructions: vec![
                Op::Load(Load::Parameter { field: 0, flat: 0 }),
                Op::TableCall {
                    table: 0,
                    arguments: [0, 0],
                    parts: TableParts::ALL,
                },
                Op::TableOutput {
                    call: 1,
                    output: 0,
                    part: 0,
                },
            ],
            stores: vec![(Store::Force(0), 2)],
            stages: Vec::new(),
        };
        let (pre, eval) = hoist_parameter_work(&kernel);
        assert!(pre.stores.is_empty() && pre.instructions.is_empty());
        assert_eq!(eval, kernel);
    }
}
