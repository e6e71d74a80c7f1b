//! `vdyn-gen MODEL --report`: the coordinates, the sparsity patterns as spy plots, the
//! non-zero counts and the elimination order (DESIGN §4).

use std::fmt::Write;

use vdyn_formulation::model::Model;

use crate::analysis::{Analysis, Pattern};

/// A spy plot: `■` a structural non-zero, `·` a structural zero; rows and columns labelled
/// by `labels` (coordinate indices).
pub fn spy(pattern: &Pattern, labels: &[usize]) -> String {
    let widest = labels
        .iter()
        .map(|l| l.to_string().len())
        .max()
        .unwrap_or(1);
    let cell = widest + 1;
    let mut out = String::new();
    let _ = write!(out, "{:>w$} ", "", w = widest);
    for l in labels {
        let _ = write!(out, "{:>cell$}", l);
    }
    out.push('\n');
    for (i, li) in labels.iter().enumerate() {
        let _ = write!(out, "{:>w$} ", li, w = widest);
        for j in 0..labels.len() {
            let mark = if pattern.get(i, j) { '■' } else { '·' };
            let _ = write!(out, "{:>cell$}", mark);
        }
        out.push('\n');
    }
    out
}

fn section(out: &mut String, title: &str, pattern: &Pattern, labels: &[usize], note: &str) {
    let _ = writeln!(out, "\n{title}: nnz {}{note}", pattern.nnz());
    out.push_str(&spy(pattern, labels));
}

pub fn report(model: &Model, analysis: &Analysis) -> String {
    let mut out = String::new();
    let nq = analysis.nq;
    let _ = writeln!(
        out,
        "model `{}`: {} bodies, {} joints, {} coordinates, {} force elements",
        model.name,
        model.bodies.len(),
        model.joints.len(),
        nq,
        model.forces.len()
    );
    let _ = writeln!(out, "\ncoordinates:");
    let _ = writeln!(out, "{:>5}  {:<16} {:<16} depth", "index", "name", "joint");
    for (i, c) in model.coordinates.iter().enumerate() {
        let _ = writeln!(
            out,
            "{:>5}  {:<16} {:<16} {}",
            i, c.name, model.joints[c.joint].name, analysis.tree.joint_depth[c.joint]
        );
    }
    let _ = writeln!(out, "\nforce elements (coordinate sets):");
    for (force, element) in model.forces.iter().zip(&analysis.elements) {
        let tangents = match (element.stiffness, element.damping) {
            (true, true) => "K, C",
            (true, false) => "K",
            (false, true) => "C",
            (false, false) => "-",
        };
        let _ = writeln!(
            out,
            "  {:<20} {:?}  tangents: {tangents}",
            force.name, element.coordinates
        );
    }
    let natural: Vec<usize> = (0..nq).collect();
    section(&mut out, "M (mass matrix)", &analysis.mass, &natural, "");
    section(
        &mut out,
        "K (stiffness, -dQ/dq)",
        &analysis.stiffness,
        &natural,
        "",
    );
    section(
        &mut out,
        "C (damping, -dQ/dqd)",
        &analysis.damping,
        &natural,
        "",
    );
    section(
        &mut out,
        "T = M + dt/2 C + dt^2/4 K",
        &analysis.tangent,
        &natural,
        &format!(
            " ({} on and below the diagonal)",
            analysis.tangent.nnz_lower()
        ),
    );
    let _ = writeln!(
        out,
        "\nelimination order (leaves first): {:?}",
        analysis.elimination_order
    );
    let _ = writeln!(
        out,
        "\nL (LDL^T factor of T, rows/columns in elimination order, diagonal included): nnz {}, \
         fill-in {}",
        analysis.factor_nnz(),
        analysis.fill_in
    );
    out.push_str(&spy(&analysis.factor, &analysis.elimination_order));
    let _ = writeln!(
        out,
        "\ncyclic coordinates (axisymmetric spins, only their rates matter): {:?}",
        analysis.cyclic
    );
    let _ = writeln!(
        out,
        "\nnnz: M {}, K {}, C {}, T {}, L {} (fill-in {})",
        analysis.mass.nnz(),
        analysis.stiffness.nnz(),
        analysis.damping.nnz(),
        analysis.tangent.nnz(),
        analysis.factor_nnz(),
        analysis.fill_in
    );
    out
}

/// Scalar floating-point throughput the step-time bound assumes: one core, one operation
/// per cycle at 4 GHz (no SIMD, no FMA): a lower bound only in that sense.
pub const ASSUMED_FLOPS_PER_SECOND: f64 = 4.0e9;

/// The operation count of every emitted kernel and the step-time bound it implies.
pub fn kernel_report(plan: &crate::codegen::plan::Plan) -> String {
    use crate::codegen::plan::Op;
    let mut out = String::from("\nkernels (floating-point operations; sin/cos/sqrt count one):\n");
    for k in &plan.kernels {
        let count = |f: fn(&Op) -> bool| k.instructions.iter().filter(|op| f(op)).count();
        let _ = writeln!(
            out,
            "  {:<12} {:>7} flops ({} add/sub, {} mul, {} div, {} neg, {} sin/cos, {} sqrt{}), {} stores, \
             >= {:.1} ns at {:.0} Gflop/s",
            k.name,
            k.flops(),
            count(|o| matches!(o, Op::Add(..) | Op::Sub(..))),
            count(|o| matches!(o, Op::Mul(..))),
            count(|o| matches!(o, Op::Div(..))),
            count(|o| matches!(o, Op::Neg(..))),
            count(|o| matches!(o, Op::Sin(..) | Op::Cos(..))),
            count(|o| matches!(o, Op::Sqrt(..))),
            // the functions the Magic Formula adds, named only where a kernel has them (the
            // kernels of today's models keep their line)
            match count(|o| {
                matches!(
                    o,
                    Op::Tan(..) | Op::Atan(..) | Op::Exp(..) | Op::Ln(..) | Op::Abs(..) | Op::Powf(..)
                )
            }) {
                0 => String::new(),
                n => format!(", {n} tan/atan/exp/ln/abs/pow"),
            },
            k.stores.len(),
            k.flops() as f64 / ASSUMED_FLOPS_PER_SECOND * 1e9,
            ASSUMED_FLOPS_PER_SECOND / 1e9,
        );
    }
    let step = step_flops(plan);
    let _ = writeln!(
        out,
        "  step (max_iterations {}): {} flops, >= {:.2} us at {:.0} Gflop/s{}",
        plan.max_iterations,
        step,
        step as f64 / ASSUMED_FLOPS_PER_SECOND * 1e6,
        ASSUMED_FLOPS_PER_SECOND / 1e9,
        {
            // the step's kernels (the outputs and stage kernels are called by the user, not by
            // the step)
            let step_kernels = || {
                plan.kernels.iter().filter(|k| {
                    !matches!(
                        k.kind,
                        crate::codegen::plan::KernelKind::Outputs
                            | crate::codegen::plan::KernelKind::Stage(_)
                    )
                })
            };
            let tables: usize = step_kernels().map(|k| k.table_calls()).sum();
            let tyres: usize = step_kernels().map(|k| k.tyre_calls()).sum();
            match (tables, tyres) {
                (0, 0) => String::new(),
                (n, 0) => format!(" (plus {n} table evaluation(s) per evaluate)"),
                (n, t) => {
                    format!(" (plus {n} table evaluation(s) and {t} tyre call(s) per evaluate)")
                }
            }
        }
    );
    out
}

/// What of the model's numbers the generated code takes at run time and what it folded
/// (DESIGN §5, structure versus numbers): the run-time parameter set's size
/// (`Plan::parameter_layout`), the structure fingerprint, and the folded numbers (exact zeros
/// of the model file no kernel reads: structure, changing one needs a regeneration).
pub fn structure_report(plan: &crate::codegen::plan::Plan) -> String {
    let layout = plan.parameter_layout();
    let folded: Vec<&str> = layout
        .iter()
        .filter(|v| v.folded)
        .map(|v| v.name.as_str())
        .collect();
    let mut out = format!(
        "\nstructure fingerprint 0x{:016x}: {} run-time parameter values ({} parameter \
         entries, {} table numbers, {} tyre numbers); the road and the integrator settings \
         are run-time data of their own\n",
        plan.structure_fingerprint(),
        layout.len(),
        plan.parameters
            .iter()
            .map(|f| f.values.len())
            .sum::<usize>(),
        plan.tables
            .iter()
            .map(|t| 2 * t.axes.len() + t.coefficients.len())
            .sum::<usize>(),
        layout.len()
            - plan
                .parameters
                .iter()
                .map(|f| f.values.len())
                .sum::<usize>()
            - plan
                .tables
                .iter()
                .map(|t| 2 * t.axes.len() + t.coefficients.len())
                .sum::<usize>(),
    );
    let _ = writeln!(
        out,
        "\nfolded numbers (structure: exactly zero in the model file, folded into the code; \
         changing one needs a regeneration): {}",
        folded.len()
    );
    for name in folded {
        let _ = writeln!(out, "  {name}");
    }
    out
}

/// Operations of the generated Newton step at `max_iterations` iterations, counted as the
/// driver is written (the printers share it): predictor 19 per coordinate; per iteration the
/// trapezoidal rates (7 per coordinate), `evaluate`, the residual (3 per entry of `M`, 2 per
/// coordinate, 2), the right-hand side and the update (2 per coordinate) and `tangent_solve`;
/// then the rates at the accepted `q` (no evaluation there: COMMON decided interface 1).
pub fn step_flops(plan: &crate::codegen::plan::Plan) -> usize {
    let kernel = |name: &str| {
        plan.kernels
            .iter()
            .find(|k| k.name == name)
            .map_or(0, |k| k.flops())
    };
    let nq = plan.nq;
    let residual = 3 * plan.mass_pattern.len() + 2 * nq + 2;
    let rates = 7 * nq;
    let iteration = rates + kernel("evaluate") + residual + 2 * nq + kernel("tangent_solve");
    19 * nq + plan.max_iterations * iteration + rates
}

/// Where the evaluate kernel's operations come from: every live instruction (one a store
/// needs) attributed to the stage of the lowering that created it (`tracer::stage`), summed
/// per category (kinematics parts, mass matrix, velocity terms of `Q`, force elements, tyre
/// arguments and projections) with the items of each category. Counted before parameter
/// work moves to `precompute` (so the total is `evaluate` + `precompute`).
pub fn stage_report(
    model: &Model,
    analysis: &Analysis,
) -> Result<String, crate::codegen::CodegenError> {
    use crate::codegen::lower::{operands, register, trace_evaluate};
    use crate::codegen::parameters::Parameters;
    use crate::codegen::plan::Op;
    let mut parameters = Parameters::default();
    let registered = register(model, &mut parameters)?;
    let traced = trace_evaluate(model, &analysis.cyclic, &parameters, &registered)?;
    let ops = &traced.instructions;
    let mut live = vec![false; ops.len()];
    for (_, v) in &traced.stores {
        live[v.0 as usize] = true;
    }
    for i in (0..ops.len()).rev() {
        if live[i] {
            for o in operands(&ops[i]) {
                live[o as usize] = true;
            }
        }
    }
    // [flops, add/sub, mul, neg, other] per category and per (category, item)
    type Counts = [usize; 5];
    type Category = (String, Counts, Vec<(String, Counts)>);
    let mut categories: Vec<Category> = Vec::new();
    let mut unmarked: Counts = [0; 5];
    let ends = traced
        .stages
        .iter()
        .skip(1)
        .map(|s| s.1)
        .chain(std::iter::once(ops.len()));
    let count = |range: std::ops::Range<usize>, into: &mut Counts| {
        for i in range.filter(|&i| live[i]) {
            let op = &ops[i];
            into[0] += op.flops();
            let slot = match op {
                Op::Add(..) | Op::Sub(..) => 1,
                Op::Mul(..) => 2,
                Op::Neg(..) => 3,
                _ if op.flops() > 0 => 4,
                _ => continue,
            };
            into[slot] += 1;
        }
    };
    count(
        0..traced.stages.first().map_or(ops.len(), |s| s.1),
        &mut unmarked,
    );
    for ((name, start), end) in traced.stages.iter().zip(ends) {
        let (category, item) = name.split_once(" | ").unwrap_or((name.as_str(), ""));
        let mut c: Counts = [0; 5];
        count(*start..end, &mut c);
        let at = match categories.iter().position(|e| e.0 == category) {
            Some(at) => at,
            None => {
                categories.push((category.to_string(), [0; 5], Vec::new()));
                categories.len() - 1
            }
        };
        let entry = &mut categories[at];
        for (sum, x) in entry.1.iter_mut().zip(c) {
            *sum += x;
        }
        match entry.2.iter_mut().find(|e| e.0 == item) {
            Some(e) => (0..5).for_each(|k| e.1[k] += c[k]),
            None => entry.2.push((item.to_string(), c)),
        }
    }
    let total: usize = categories.iter().map(|c| c.1[0]).sum::<usize>() + unmarked[0];
    let mut out = String::from(
        "\nevaluate operations by stage of the lowering (live instructions, before precompute; \
         flops = add/sub + mul + neg + other):\n",
    );
    let _ = writeln!(
        out,
        "  {:<38} {:>6} {:>6} {:>7} {:>6} {:>5} {:>6}",
        "stage", "flops", "share", "add/sub", "mul", "neg", "other"
    );
    let line = |out: &mut String, name: &str, c: &Counts| {
        let _ = writeln!(
            out,
            "  {:<38} {:>6} {:>5.1}% {:>7} {:>6} {:>5} {:>6}",
            name,
            c[0],
            100.0 * c[0] as f64 / total.max(1) as f64,
            c[1],
            c[2],
            c[3],
            c[4]
        );
    };
    let mut order: Vec<usize> = (0..categories.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(categories[i].1[0]));
    for i in order {
        let (name, counts, items) = &categories[i];
        if counts[0] == 0 {
            continue;
        }
        line(&mut out, name, counts);
        let mut items: Vec<&(String, Counts)> = items.iter().filter(|e| e.1[0] > 0).collect();
        items.sort_by_key(|e| std::cmp::Reverse(e.1[0]));
        if items.len() > 1 || items.first().is_some_and(|e| e.0 != "all") {
            let list: Vec<String> = items
                .iter()
                .map(|e| format!("{} {}", e.0, e.1[0]))
                .collect();
            let _ = writeln!(out, "      {}", list.join(", "));
        }
    }
    if unmarked[0] > 0 {
        line(&mut out, "(before the first stage)", &unmarked);
    }
    let _ = writeln!(out, "  {:<38} {:>6}", "total", total);
    Ok(out)
}
