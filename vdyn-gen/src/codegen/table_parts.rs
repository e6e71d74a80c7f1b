//! Which numbers of each table call a kernel reads: after dead-code elimination the surviving
//! [`Op::TableOutput`]s of a call name exactly the (output, part) pairs its kernel needs, and
//! the call is marked with them ([`Op::TableCall`]'s `parts`), so that the printed code asks
//! the runtime for those only (`Table::eval_parts`, `vdyn_table_eval_parts`): e.g. a force law's
//! table gives its value and slope, no curvature; the outputs kernel reads no second
//! derivatives of the macro-joint tables. The numbers computed are bit-identical to the full
//! evaluation's, so this changes no result.

use super::plan::{Kernel, Op, TableParts};

/// Sets the `parts` of every table call of `kernel` to the parts its [`Op::TableOutput`]s
/// read. Run on the final kernels (after `compact` and the precompute split).
pub fn mark_used_parts(kernel: &mut Kernel) {
    let mut used = vec![TableParts::NONE; kernel.instructions.len()];
    for op in &kernel.instructions {
        if let Op::TableOutput { call, output, part } = *op {
            used[call as usize].insert(output, part);
        }
    }
    for (op, used) in kernel.instructions.iter_mut().zip(used) {
        if let Op::TableCall { parts, .. } = op {
            *parts = used;
        }
    }
}

/// Whether a call reading `parts` of a table with `n_outputs` outputs over `n_vars` variables
/// needs every number the full evaluation computes (then printers call the full evaluation).
pub fn reads_everything(parts: TableParts, n_outputs: usize, n_vars: usize) -> bool {
    let varying = vdyn_formulation::table::varying_parts(n_vars);
    (0..n_outputs).all(|k| parts.output(k) & varying == varying)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codegen::plan::{KernelKind, Load};

    fn kernel(instructions: Vec<Op>) -> Kernel {
        Kernel {
            name: "evaluate".into(),
            kind: KernelKind::Evaluate,
            doc: String::new(),
            instructions,
            stores: vec![],
            stages: Vec::new(),
        }
    }

    #[test]
    fn a_call_is_marked_with_the_outputs_and_parts_its_kernel_reads() {
        let call = |table| Op::TableCall {
            table,
            arguments: [0, 0],
            parts: TableParts::ALL,
        };
        let read = |call, output, part| Op::TableOutput { call, output, part };
        let mut k = kernel(vec![
            Op::Load(Load::Coordinate(0)),
            call(0),
            read(1, 0, 0),
            read(1, 0, 1),
            read(1, 2, 6),
            call(1),
            read(5, 5, 4),
            call(2),
        ]);
        mark_used_parts(&mut k);
        let parts = |i: usize| match k.instructions[i] {
            Op::TableCall { parts, .. } => parts,
            _ => unreachable!("instruction {i} is a table call"),
        };
        assert_eq!(parts(1).output(0), 0b11);
        assert_eq!(parts(1).output(1), 0);
        assert_eq!(parts(1).output(2), 0b100_0000);
        assert_eq!(parts(1).0, 0b11 | 1 << (14 + 6));
        assert_eq!(parts(5).output(5), 0b1_0000);
        assert_eq!(parts(5).0, 1 << (35 + 4));
        assert_eq!(parts(7), TableParts::NONE);
        // Outputs a mask cannot tell apart are evaluated in full.
        assert_eq!(parts(7).output(TableParts::OUTPUTS), 0x7f);
    }

    #[test]
    fn the_full_evaluation_is_kept_when_every_varying_part_is_read() {
        let mut parts = TableParts::NONE;
        for part in [0, 1, 3] {
            parts.insert(0, part);
        }
        assert!(reads_everything(parts, 1, 1));
        assert!(!reads_everything(parts, 1, 2));
        assert!(!reads_everything(parts, 2, 1));
        assert!(reads_everything(TableParts::ALL, 6, 2));
        let mut value_and_slope = TableParts::NONE;
        value_and_slope.insert(0, 0);
        value_and_slope.insert(0, 1);
        assert!(!reads_everything(value_and_slope, 1, 1));
    }
}
