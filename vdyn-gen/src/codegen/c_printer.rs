//! The C99 printer: a [`Plan`] to `<model>.h`, `<model>.c` and, for a model with tables,
//! `<model>_data.c` (their coefficients as `const double` arrays, out of the kernels' file)
//! (DESIGN §5). Kernels index the state by the header's `<MODEL>_Q_*` and `<MODEL>_INPUT_*`
//! macros and carry the lowering's stage names as comments. A printer only: every decision was
//! made in the plan. It prints kernels, data and a model descriptor (`vdyn_model_desc`); the
//! step, settle and initial state are written once in C in `vdyn-runtime/c` (`vdyn_step.c`,
//! `vdyn_settle.c`, `vdyn_init.c`: the algorithms of `vdyn_formulation::step_driver` and
//! `initial_state::settle_at_speed`), called by thin named wrappers (`truck_step` calls
//! `vdyn_step(&model_desc, ...)`). Reentrant (all
//! state in caller structs), no malloc, no mutable globals (const data only), no VLAs;
//! clean under `cc -std=c99 -Wall -Wextra -Werror -pedantic`. Deterministic: the same plan
//! gives the same bytes. Numbers are printed in Rust's shortest round-trip form, which C's
//! correctly rounded decimal conversion reads back to the same `double`.

use std::fmt::Write;

use super::lower::operands;
use super::parameters::identifier;
use super::plan::{
    Kernel, KernelKind, Load, MatrixName, Op, ParameterField, Plan, PlanEvents, PlanVehicle, Store,
    ValueId, TYRE_ARGUMENTS,
};
use super::table_parts;
use super::CodegenError;

/// Number of results of a tyre call (`vdyn_formulation::tyre_force::TYRE_CALL_OUTPUTS`).
const TYRE_OUTPUTS: usize = vdyn_formulation::tyre_force::TYRE_CALL_OUTPUTS;

/// The files of one model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CSources {
    /// `<model>.h`.
    pub header: String,
    /// `<model>.c`.
    pub source: String,
    /// `<model>_data.c` ([`data_file`]): the tables' fitted spline coefficients as
    /// `const double` arrays the kernels' file declares `extern` (`None`: no tables).
    pub data: Option<String>,
}

/// The name of a model's C data file: `truck_data.c`.
pub fn data_file(prefix: &str) -> String {
    format!("{prefix}_data.c")
}

/// The external name of a table's coefficient array (`truck_susp_fl_table_coefficients`).
fn coefficients_symbol(prefix: &str, table: &str) -> String {
    format!("{prefix}_{table}_coefficients")
}

/// A finite or non-finite `double` literal that reads back to `v` exactly.
fn float(v: f64) -> String {
    if v.is_nan() {
        "NAN".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "HUGE_VAL".into()
        } else {
            "(-HUGE_VAL)".into()
        }
    } else {
        // Rust's `Debug` of an f64 is the shortest decimal that round-trips ("0.001", "1e-9").
        format!("{v:?}")
    }
}

/// A literal usable as an operand (negative numbers parenthesised: `a - (-0.5)`).
fn float_operand(v: f64) -> String {
    let s = float(v);
    if s.starts_with('-') {
        format!("({s})")
    } else {
        s
    }
}

/// The names a model's C code is spelled with.
struct Names {
    /// Lower-case prefix of every external symbol (`truck`).
    prefix: String,
    /// Upper-case prefix of every macro (`TRUCK`).
    upper: String,
}

impl Names {
    fn new(plan: &Plan) -> Names {
        let prefix = identifier(&plan.model);
        let upper = prefix.to_ascii_uppercase();
        Names { prefix, upper }
    }

    fn ty(&self, what: &str) -> String {
        format!("{}_{what}", self.prefix)
    }

    fn macro_(&self, what: &str) -> String {
        format!("{}_{what}", self.upper)
    }
}

fn parameter_access(field: &ParameterField, flat: usize) -> String {
    let mut s = format!("p->{}", field.name);
    let mut rest = flat;
    for d in 0..field.shape.len() {
        let stride: usize = field.shape[d + 1..].iter().product();
        let _ = write!(s, "[{}]", rest / stride);
        rest %= stride;
    }
    s
}

/// `TRUCK_Q_ALPHA`: the header's index macro of coordinate `i` (its model name).
fn coordinate(plan: &Plan, i: usize) -> String {
    format!(
        "{}_Q_{}",
        identifier(&plan.model).to_ascii_uppercase(),
        plan.coordinates[i].name.to_ascii_uppercase()
    )
}

fn load(plan: &Plan, l: Load) -> String {
    match l {
        Load::Coordinate(i) => format!("q[{}]", coordinate(plan, i)),
        Load::Rate(i) => format!("qd[{}]", coordinate(plan, i)),
        Load::Acceleration(i) => format!("qdd[{}]", coordinate(plan, i)),
        Load::Input { input, order } => {
            let member = match order {
                0 => "value",
                1 => "rate",
                _ => "accel",
            };
            format!(
                "inputs->{member}[{}_INPUT_{}]",
                identifier(&plan.model).to_ascii_uppercase(),
                plan.inputs[input].name.to_ascii_uppercase()
            )
        }
        Load::Parameter { field, flat } => parameter_access(&plan.parameters[field], flat),
        Load::Matrix {
            matrix,
            row,
            column,
        } => format!("m->{}[{row}][{column}]", matrix_member(matrix)),
        Load::RightHandSide(i) => format!("rhs[{i}]"),
        Load::TimeStep => "dt".into(),
        Load::Precomputed(i) => format!("p->precomputed[{i}]"),
    }
}

fn matrix_member(matrix: MatrixName) -> &'static str {
    match matrix {
        MatrixName::Mass => "mass",
        MatrixName::Stiffness => "stiffness",
        MatrixName::Damping => "damping",
    }
}

/// The expression of an operand: constants, loads and call results inline, computed values
/// by name.
fn operand(plan: &Plan, kernel: &Kernel, v: ValueId) -> String {
    match kernel.instructions[v as usize] {
        Op::Constant(c) => float_operand(c),
        Op::Load(l) => load(plan, l),
        Op::TableOutput { call, output, part } => match part {
            0 => format!("t{call}[{output}].value"),
            1 | 2 => format!("t{call}[{output}].d[{}]", part - 1),
            _ => format!(
                "t{call}[{output}].dd[{}][{}]",
                (part - 3) / 2,
                (part - 3) % 2
            ),
        },
        Op::TyreOutput { call, output } => format!("t{call}[{output}]"),
        _ => format!("t{v}"),
    }
}

/// Values a kernel's statements and stores read, per instruction (to silence the unused).
fn use_counts(kernel: &Kernel) -> Vec<usize> {
    let mut uses = vec![0; kernel.instructions.len()];
    let mut count = |v: ValueId| uses[v as usize] += 1;
    for op in &kernel.instructions {
        operands(op).into_iter().for_each(&mut count);
    }
    for (_, v) in &kernel.stores {
        count(*v);
    }
    uses
}

/// The C parameter list of a kernel kind (its signature in every printer).
fn kernel_signature(names: &Names, kernel: &Kernel) -> (String, &'static [&'static str]) {
    let nq = names.macro_("NQ");
    match kernel.kind {
        KernelKind::Precompute => (
            format!(
                "void {}_{}({} *p)",
                names.prefix,
                kernel.name,
                names.ty("params")
            ),
            &["p"],
        ),
        // `<m>_mass_matrix` etc.: a subset of `<m>_evaluate`'s entries, same signature
        KernelKind::Evaluate | KernelKind::Stage(_) => (
            format!(
                "void {}_{}(const {} *p, const double q[{nq}], const double qd[{nq}], \
                 const {} *inputs, {} *out, unsigned long *table_exits)",
                names.prefix,
                kernel.name,
                names.ty("params"),
                names.ty("inputs"),
                names.ty("matrices"),
            ),
            &["p", "q", "qd", "inputs", "out", "table_exits"],
        ),
        KernelKind::TangentSolve => (
            format!(
                "void {}_{}(const {} *m, double dt, const double rhs[{nq}], double x[{nq}])",
                names.prefix,
                kernel.name,
                names.ty("matrices"),
            ),
            &["m", "dt", "rhs", "x"],
        ),
        // `<m>_compute_outputs`: `<m>_outputs` is the outputs struct.
        KernelKind::Outputs => (
            format!(
                "void {}_compute_{}(const {} *p, const double q[{nq}], const double qd[{nq}], \
                 const double qdd[{nq}], const {} *inputs, double y[{}], \
                 unsigned long *table_exits)",
                names.prefix,
                kernel.name,
                names.ty("params"),
                names.ty("inputs"),
                names.macro_("NO"),
            ),
            &["p", "q", "qd", "qdd", "inputs", "y", "table_exits"],
        ),
    }
}

/// Where a kernel kind keeps the arguments and results of its tyre calls: an evaluation
/// leaves them in the matrices struct (the initialiser reads the contact there); a stage
/// kernel leaves every member it does not own untouched.
fn keeps_tyre_calls(kind: KernelKind) -> bool {
    match kind {
        KernelKind::Evaluate => true,
        KernelKind::Precompute
        | KernelKind::TangentSolve
        | KernelKind::Outputs
        | KernelKind::Stage(_) => false,
    }
}

fn kernel_body(plan: &Plan, kernel: &Kernel) -> String {
    let mut s = String::new();
    let uses = use_counts(kernel);
    let o = |v: ValueId| operand(plan, kernel, v);
    let mut stages = super::rust_printer::StageCursor::default();
    for (i, op) in kernel.instructions.iter().enumerate() {
        if let Some(name) = stages.first_statement(kernel, i, op) {
            // the stage's name as `vdyn-gen --report` lists it
            let _ = writeln!(s, "    /* {} */", comment(&name.replace(['\n', '\r'], " ")));
        }
        let expr = match *op {
            Op::Constant(_) | Op::Load(_) | Op::TableOutput { .. } | Op::TyreOutput { .. } => {
                continue
            }
            Op::TableCall {
                table,
                arguments,
                parts,
            } => {
                let t = &plan.tables[table];
                let args: Vec<String> = arguments[..t.axes.len()].iter().map(|a| o(*a)).collect();
                let _ = writeln!(
                    s,
                    "    const double x{i}[{}] = {{{}}};",
                    args.len(),
                    args.join(", ")
                );
                let _ = writeln!(s, "    vdyn_table_value t{i}[{}];", t.outputs.len());
                // The caller's state counts each table's evaluations outside its range
                // (DESIGN §3; index = plan order, `<m>_table_name`). Only the parts the
                // kernel reads (bit-identical to the full evaluation's).
                if table_parts::reads_everything(parts, t.outputs.len(), t.axes.len()) {
                    let _ = writeln!(
                        s,
                        "    table_exits[{table}] += (unsigned long)vdyn_table_eval(&p->{}, x{i}, t{i});",
                        t.name
                    );
                } else {
                    let masks: Vec<String> = (0..t.outputs.len())
                        .map(|k| format!("{:#04x}", parts.output(k)))
                        .collect();
                    let _ = writeln!(
                        s,
                        "    static const unsigned char parts{i}[{}] = {{{}}};",
                        masks.len(),
                        masks.join(", ")
                    );
                    let _ = writeln!(
                        s,
                        "    table_exits[{table}] += (unsigned long)vdyn_table_eval_parts(&p->{}, \
                         x{i}, parts{i}, t{i});",
                        t.name
                    );
                }
                continue;
            }
            Op::TyreCall { tyre, arguments } => {
                let t = &plan.tyres[tyre];
                let args: Vec<String> = arguments.iter().map(|a| o(*a)).collect();
                let _ = writeln!(
                    s,
                    "    const double w{i}[{TYRE_ARGUMENTS}] = {{{}}};",
                    args.join(", ")
                );
                let _ = writeln!(s, "    double t{i}[{TYRE_OUTPUTS}];");
                // Off the road the call returns zeros (DESIGN §6).
                let _ = writeln!(
                    s,
                    "    vdyn_tyre_call(&p->{0}, &p->{0}_setup, &p->road, w{i}, t{i});",
                    t.name
                );
                if keeps_tyre_calls(kernel.kind) {
                    let _ = writeln!(
                        s,
                        "    memcpy(out->tyre_wheel[{tyre}], w{i}, sizeof w{i});\n    \
                         memcpy(out->tyre_out[{tyre}], t{i}, sizeof t{i});"
                    );
                }
                continue;
            }
            Op::Add(a, b) => format!("{} + {}", o(a), o(b)),
            Op::Sub(a, b) => format!("{} - {}", o(a), o(b)),
            Op::Mul(a, b) => format!("{} * {}", o(a), o(b)),
            Op::Div(a, b) => format!("{} / {}", o(a), o(b)),
            Op::Neg(a) => format!("-{}", o(a)),
            Op::Sin(a) => format!("sin({})", o(a)),
            Op::Cos(a) => format!("cos({})", o(a)),
            Op::Sqrt(a) => format!("sqrt({})", o(a)),
            Op::Atan2(y, x) => format!("atan2({}, {})", o(y), o(x)),
            Op::Tan(a) => format!("tan({})", o(a)),
            Op::Atan(a) => format!("atan({})", o(a)),
            Op::Exp(a) => format!("exp({})", o(a)),
            Op::Ln(a) => format!("log({})", o(a)),
            Op::Abs(a) => format!("fabs({})", o(a)),
            Op::Powf(a, e) => format!("pow({}, {})", o(a), o(e)),
            Op::SelectPositive(c, a, b) => format!("{} > 0.0 ? {} : {}", o(c), o(a), o(b)),
        };
        let _ = writeln!(s, "    const double t{i} = {expr};");
        if uses[i] == 0 {
            let _ = writeln!(s, "    (void)t{i};");
        }
    }
    for (store, v) in &kernel.stores {
        let target = match *store {
            Store::Mass(r, c) => format!("out->mass[{r}][{c}]"),
            Store::Stiffness(r, c) => format!("out->stiffness[{r}][{c}]"),
            Store::Damping(r, c) => format!("out->damping[{r}][{c}]"),
            Store::Force(r) => format!("out->forces[{r}]"),
            Store::Solution(r) => format!("x[{r}]"),
            Store::Output(r) => format!("y[{r}]"),
            Store::Precomputed(i) => format!("p->precomputed[{i}]"),
        };
        let _ = writeln!(s, "    {target} = {};", o(*v));
    }
    s
}

/// A C comment line (no `*/` inside).
fn comment(text: &str) -> String {
    text.replace("*/", "* /")
}

fn dims(shape: &[usize]) -> String {
    shape.iter().map(|n| format!("[{n}]")).collect()
}

/// A brace initialiser of a row-major array of `shape`.
fn initialiser(shape: &[usize], values: &[f64]) -> String {
    match shape.split_first() {
        None => float(values[0]),
        Some((&n, rest)) => {
            let stride: usize = rest.iter().product();
            let items: Vec<String> = (0..n)
                .map(|i| initialiser(rest, &values[i * stride..(i + 1) * stride]))
                .collect();
            format!("{{{}}}", items.join(", "))
        }
    }
}

fn header(plan: &Plan, names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    let mut h = String::new();
    let _ = writeln!(
        h,
        "/* @generated by vdyn-gen from {} — do not edit */",
        plan.source
    );
    let nt = plan.tyres.len();
    let _ = write!(
        h,
        r#"/*
 * The `{model}` model compiled to C99 by vdyn-gen (DESIGN §5): straight-line kernels over
 * fixed-size arrays. Reentrant: all state lives in the caller's structs; no malloc, no
 * mutable globals. Link with vdyn-runtime/c: the step, settle and initial state are its
 * vdyn_step.c, vdyn_settle.c and vdyn_init.c over this model's descriptor.
 *
 * Use:
 *   {p}_params params;   {p}_state state;   {p}_inputs inputs = {{{{0}}}};
 *   {p}_default_params(&params);                 the numbers of the model file
 *   {p}_init(&state, &params, &inputs, speed);   t = 0, q, qd, qdd (returns 0 on success)
 *   every dt = params.dt: set inputs (value, rate, accel at t + dt), then
 *   {p}_status s = {p}_step(&state, &params, &inputs, &outputs_or_NULL);
 *   s.code: {up}_CONVERGED 0, {up}_NOT_CONVERGED 1 (max iterations; the state advanced),
 *   {up}_NON_FINITE 2, {up}_DIVERGED 3 (on 2 and 3 the state is unchanged), {up}_RECOVERED 5,
 *   {up}_BAD_INPUT 6 (a non-finite input, s.index), {up}_BAD_PARAMETER 7 (a body's mass or
 *   inertia not physical, s.index; see invalid_body): on 6 and 7 the step did not start;
 *   {up}_TABLE_RANGE 8 (the state is unchanged; s.index is the table that stopped the step:
 *   {p}_table_name(s.index)).
 *   state.table_exits[k] counts the evaluations of table k outside its range ({up}_N_TABLES
 *   tables, {p}_table_name(k) its element), state.table_clamps their sum.
 *   After changing any member of params call {p}_precompute(&params): it also checks the
 *   bodies' masses and inertias (params.invalid_body, params.body_defect).
{events_use} *
 * Units SI, angles in radians, ISO 8855 axes (x forward, y left, z up).
 */
#ifndef VDYN_GENERATED_{up}_H
#define VDYN_GENERATED_{up}_H

"#,
        model = plan.model,
        events_use = if events_wrapper(plan).is_some() {
            format!(
                " *   Vehicle events (DESIGN §5; vdyn_events.c): {p}_events ev; {p}_events_init(&ev);\n \
                 *   after each step unsigned flags = {p}_events_update(&ev, &state, &outputs);\n \
                 *   flags: VDYN_EVENT_* bits (wheel lift, rollover, spin-out, Cardan singularity:\n \
                 *   stop there); ev.detector.lifted: bit k, tyre k of {p}_params lifted.\n"
            )
        } else {
            String::new()
        },
    );
    // the fixed algorithms (step, settle, initial state) are the runtime's, over a descriptor
    let _ = writeln!(h, "#include \"vdyn_model.h\"");
    // vdyn_table (`<m>_table`), the tyres' structs
    let _ = writeln!(h, "#include \"vdyn_runtime.h\"");
    let _ = writeln!(h);
    let _ = write!(
        h,
        "#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         /* Number of generalised coordinates, inputs, outputs and tyre elements. */\n\
         #define {up}_NQ {}\n#define {up}_NI {}\n#define {up}_NO {}\n#define {up}_NT {nt}\n\n\
         /* Number of tables (macro-joints, force laws, signal maps: state.table_exits). */\n\
         #define {up}_N_TABLES {ntables}\n\n\
         /* The plan fingerprint (Plan::fingerprint: vdyn-gen's version and everything these\n \
         * files are made of), as the generated Rust module's FINGERPRINT. */\n\
         #define {up}_FINGERPRINT 0x{:016x}ULL\n\n\
         /* The structure fingerprint (Plan::structure_fingerprint: what the code is specialised\n \
         * on, not the numbers), as the Rust module's STRUCTURE_FINGERPRINT: a model file of this\n \
         * structure runs on this code through {p}_params_from_values. */\n\
         #define {up}_STRUCTURE_FINGERPRINT 0x{:016x}ULL\n\n\
         /* Number of run-time parameter values ({p}_params_from_values). */\n\
         #define {up}_N_VALUES {}\n\n\
         /* Integrator settings of the model file (the defaults of {p}_params). */\n\
         #define {up}_DT {}\n#define {up}_MAX_ITERATIONS {}\n#define {up}_TOLERANCE {}\n\
         #define {up}_MAX_HALVINGS {}\n\n",
        plan.nq,
        plan.ni,
        plan.outputs.len(),
        plan.fingerprint(),
        plan.structure_fingerprint(),
        plan.parameter_layout().len(),
        float(plan.dt),
        plan.max_iterations,
        float(plan.tolerance),
        plan.max_halvings,
        ntables = plan.tables.len(),
    );
    let _ = writeln!(
        h,
        "/* Indices of the generalised coordinates in q, qd, qdd. */"
    );
    for c in &plan.coordinates {
        let _ = writeln!(
            h,
            "#define {up}_Q_{} {}",
            c.name.to_ascii_uppercase(),
            c.value
        );
    }
    let _ = writeln!(h, "\n/* Indices of the inputs. */");
    for c in &plan.inputs {
        let _ = writeln!(
            h,
            "#define {up}_INPUT_{} {}",
            c.name.to_ascii_uppercase(),
            c.value
        );
    }
    if !plan.outputs.is_empty() {
        let _ = writeln!(
            h,
            "\n/* Indices of the output channels in {p}_outputs.y (ISO 8855 signals of the \
             maneuver CSV, SI units). */"
        );
        for (k, c) in plan.outputs.iter().enumerate() {
            let _ = writeln!(
                h,
                "#define {up}_OUTPUT_{} {k} /* {} */",
                super::parameters::identifier(&c.name).to_ascii_uppercase(),
                comment(&c.unit)
            );
        }
    }
    let _ = write!(
        h,
        "\n/* Step status codes. */\n#define {up}_CONVERGED 0\n#define {up}_NOT_CONVERGED 1\n\
         #define {up}_NON_FINITE 2\n#define {up}_DIVERGED 3\n\
         /* {p}_init: the static settle of a vehicle did not converge. */\n\
         #define {up}_SETTLE_FAILED 4\n\
         /* The full step failed and was recovered by substeps (status.substeps); the state\n \
         * advanced (step recovery, DESIGN §5). */\n\
         #define {up}_RECOVERED 5\n\
         /* A non-finite input (status.index: which); the step did not start. */\n\
         #define {up}_BAD_INPUT 6\n\
         /* A body's mass or inertia is not a rigid body's (status.index: which body; the\n \
         * params' invalid_body, body_defect); the step did not start. */\n\
         #define {up}_BAD_PARAMETER 7\n\
         /* A table whose model option is `extrapolate: error` was evaluated outside its range\n \
         * (status.index names it); the state is unchanged (DESIGN §3). */\n\
         #define {up}_TABLE_RANGE 8\n\n"
    );
    if !plan.tables.is_empty() {
        let _ = writeln!(
            h,
            "/* Indices of the tables in state.table_exits and status.index, by element. */"
        );
        for (k, t) in plan.tables.iter().enumerate() {
            let _ = writeln!(
                h,
                "#define {up}_TABLE_{} {k}",
                super::parameters::identifier(&t.element).to_ascii_uppercase()
            );
        }
        let _ = writeln!(h);
    }
    let _ = writeln!(
        h,
        "/* The model's numbers; {p}_default_params fills them from the model file. Entries that\n \
         * are exactly zero in the model file are structural (folded in the kernels). */\ntypedef struct {{"
    );
    let _ = writeln!(
        h,
        "    double dt; /* time step (s) */\n    int max_iterations; /* Newton iteration bound */\n    \
         double tolerance; /* Newton tolerance on the max norm of the correction */\n    \
         int max_halvings; /* step recovery: halvings of a failed step (0: none) */"
    );
    for f in &plan.parameters {
        let _ = writeln!(
            h,
            "    double {}{}; /* {} */",
            f.name,
            dims(&f.shape),
            comment(&f.doc)
        );
    }
    for t in &plan.tables {
        let _ = writeln!(h, "    vdyn_table {}; /* {} */", t.name, comment(&t.doc));
    }
    for t in &plan.tyres {
        let _ = writeln!(h, "    vdyn_mf {}; /* {} */", t.name, comment(&t.doc));
        let _ = writeln!(
            h,
            "    vdyn_tyre_setup {}_setup; /* side, use mode, contact, geometry */",
            t.name
        );
    }
    if plan.road.is_some() {
        let _ = writeln!(
            h,
            "    vdyn_flat_road road; /* the road the tyres run on (flat) */"
        );
    }
    let _ = writeln!(
        h,
        "    /* Parameter-only values of the kernels ({p}_precompute writes them: call it after\n     \
         * changing any member above; {p}_default_params does). */\n    double precomputed[{}];\n    \
         /* {p}_precompute: -1, or the first body whose mass or inertia is not a rigid body's\n     \
         * (vdyn_first_body_defect): {p}_step and {p}_init refuse to run with BAD_PARAMETER. */\n    \
         int invalid_body;\n    int body_defect; /* its VDYN_BODY_* (vdyn_model.h) */",
        plan.precomputed.max(1)
    );
    let _ = writeln!(h, "}} {p}_params;\n");
    let nq = format!("{up}_NQ");
    let _ = write!(
        h,
        "/* The integrator state at time t; table_exits[k] counts the evaluations of table k\n \
         * outside its range (every solve's, as Rust's Table::range_exits; one unused entry\n \
         * without tables), table_clamps their sum, recovered_steps the steps recovered by\n \
         * substeps. */\n\
         typedef struct {{\n    double t;\n    double q[{nq}];\n    double qd[{nq}];\n    \
         double qdd[{nq}];\n    unsigned long table_clamps;\n    \
         unsigned long recovered_steps;\n    unsigned long table_exits[{ntab}];\n}} {p}_state;\n\n\
         /* Input values and their first and second time derivatives (a model without inputs\n \
         * keeps one unused entry: C has no empty arrays). */\n\
         typedef struct {{\n    double value[{ni}];\n    double rate[{ni}];\n    \
         double accel[{ni}];\n}} {p}_inputs;\n\n\
         /* Output channels ({up}_NO of them; one unused entry while there are none). */\n\
         typedef struct {{\n    double y[{no}];\n}} {p}_outputs;\n\n\
         /* What a step did: code (above), Newton iterations used, last correction max norm. */\n\
         typedef vdyn_status {p}_status;\n\n",
        ni = plan.ni.max(1),
        no = plan.outputs.len().max(1),
        ntab = plan.tables.len().max(1),
    );
    let _ = write!(
        h,
        "/* M, Q, K, C of one evaluation (entries outside the structural pattern are never\n \
         * written: zero them before the first evaluation)"
    );
    if nt > 0 {
        let _ = write!(
            h,
            ", and the arguments and results of the\n * tyre calls (vdyn_tyre_call order; all zero out of contact)"
        );
    }
    let _ = write!(
        h,
        ". */\ntypedef struct {{\n    double mass[{nq}][{nq}];\n    double forces[{nq}];\n    \
         double stiffness[{nq}][{nq}];\n    double damping[{nq}][{nq}];\n"
    );
    if nt > 0 {
        let _ = write!(
            h,
            "    double tyre_wheel[{up}_NT][{TYRE_ARGUMENTS}];\n    double tyre_out[{up}_NT][{TYRE_OUTPUTS}];\n"
        );
    }
    let _ = writeln!(h, "}} {p}_matrices;\n");
    let init_doc = if plan.vehicle.is_some() {
        "a vehicle settled at `speed` (m/s): chassis moving forward, every wheel\n \
         * free rolling, chassis z, roll, pitch and suspension in static equilibrium (the inputs\n \
         * held), qdd from M qdd = Q (as vdyn's maneuvers start). Returns 0, or\n \
         * NON_FINITE / SETTLE_FAILED."
    } else {
        "the model at rest at q = 0 (speed is ignored), qdd from M qdd = Q.\n \
         * Returns 0, or NON_FINITE."
    };
    let _ = write!(
        h,
        "/* Fills *p with the numbers of the model file (and its precomputed values). */\n\
         void {p}_default_params({p}_params *p);\n\n\
         /* Fills *p with the numbers of a model file of this structure (its\n \
         * {up}_STRUCTURE_FINGERPRINT): `values` holds {up}_N_VALUES numbers in the layout of\n \
         * vdyn-gen's Plan::parameter_layout (the Rust module's Parameters::from_values takes the\n \
         * same): every parameter member row-major, per table its axes' start and step and its\n \
         * coefficients, per tyre its vdyn_mf members after fittyp, its offset and spin axis.\n \
         * The settings (dt, ...) and the road are the model file's defaults: set them after.\n \
         * The tables' coefficient pointers point into `values`: it must outlive *p. Calls\n \
         * {p}_precompute. Returns 0; 1 (and *p untouched) when n is not {up}_N_VALUES or values\n \
         * is NULL; 2 (untouched) when an entry this code folded (a structural zero) is not zero. */\n\
         int {p}_params_from_values({p}_params *p, const double *values, size_t n);\n\n\
         /* The initial state at t = 0: {init_doc} */\n\
         int {p}_init({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, double speed);\n\n\
         /* One trapezoidal step of p->dt with the inputs at t + dt (seed eqs. 9-16: Newton on the\n \
         * residual with the static-pattern LDL^T tangent; stop when the correction's max norm is\n \
         * below p->tolerance); a step that fails is solved again in 2, 4, ... 2^p->max_halvings\n \
         * substeps ({up}_RECOVERED). outputs may be NULL. */\n\
         {p}_status {p}_step({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, \
         {p}_outputs *outputs);\n\n"
    );
    if let Some(events) = events_wrapper(plan) {
        h.push_str(&events_declarations(plan, events, names));
    }
    let _ = write!(
        h,
        "/* The model file's name of coordinate k / input k / body k / the element of table k\n \
         * (NULL out of range). */\n\
         const char *{p}_coordinate_name(int k);\nconst char *{p}_input_name(int k);\n\
         const char *{p}_body_name(int k);\nconst char *{p}_table_name(int k);\n\n\
         /* Table k of the parameters (NULL out of range), e.g. to change its `extrapolate` mode\n \
         * at run time: the step reads it there. */\n\
         vdyn_table *{p}_table({p}_params *p, int k);\n\n\
         /* The model for a loader without this header: sizes, offsets and functions\n \
         * (vdyn_model_api, vdyn_model.h). */\n\
         const vdyn_model_api *{p}_model_api(void);\n\n"
    );
    let _ = writeln!(
        h,
        "/* The kernels. {p}_default_params calls {p}_precompute; {p}_step calls\n \
         * {p}_evaluate and {p}_tangent_solve. {p}_mass_matrix, {p}_generalized_forces and\n \
         * {p}_tangent_matrices each compute a part of {p}_evaluate's entries (bit-identical),\n \
         * for benchmarks. */\n"
    );
    for k in &plan.kernels {
        let (signature, _) = kernel_signature(names, k);
        let _ = writeln!(
            h,
            "/* {} ({} floating-point operations) */\n{signature};\n",
            comment(&k.doc),
            k.flops()
        );
    }
    let _ = write!(
        h,
        "#ifdef __cplusplus\n}}\n#endif\n\n#endif /* VDYN_GENERATED_{up}_H */\n"
    );
    h
}

fn default_params(plan: &Plan, names: &Names) -> Result<String, CodegenError> {
    let p = &names.prefix;
    let mut s = String::new();
    if !plan.tables.is_empty() {
        let _ = writeln!(
            s,
            "/* Fitted spline coefficients of the tables (Table::coefficients layout), in {}. */",
            data_file(p)
        );
    }
    for t in &plan.tables {
        let _ = writeln!(
            s,
            "extern const double {}[{}];",
            coefficients_symbol(p, &t.name),
            t.coefficients.len()
        );
    }
    if !plan.tables.is_empty() {
        s.push('\n');
    }
    let _ = writeln!(s, "static const {p}_params default_parameters = {{");
    let _ = writeln!(
        s,
        "    .dt = {},\n    .max_iterations = {},\n    .tolerance = {},\n    .max_halvings = {},",
        float(plan.dt),
        plan.max_iterations,
        float(plan.tolerance),
        plan.max_halvings
    );
    for f in &plan.parameters {
        let _ = writeln!(s, "    .{} = {},", f.name, initialiser(&f.shape, &f.values));
    }
    for t in &plan.tables {
        let axis = |d: usize| {
            t.axes
                .get(d)
                .map(|(_, start, step, len)| (float(*start), float(*step), *len))
                .unwrap_or_else(|| ("0.0".into(), "1.0".into(), 1))
        };
        let (a, b) = (axis(0), axis(1));
        let _ = writeln!(
            s,
            "    .{} = {{.nvars = {}, .noutputs = {}, .start = {{{}, {}}}, .step = {{{}, {}}}, \
             .len = {{{}, {}}}, .coefficients = {}{}}},",
            t.name,
            t.axes.len(),
            t.outputs.len(),
            a.0,
            b.0,
            a.1,
            b.1,
            a.2,
            b.2,
            coefficients_symbol(p, &t.name),
            // the model option `extrapolate` (DESIGN §3); 0, linear, when not written
            match t.extrapolation {
                vdyn_runtime::table::Extrapolation::Linear => "",
                vdyn_runtime::table::Extrapolation::Clamp => ", .extrapolate = VDYN_TABLE_CLAMP",
                // the step stops on its range exits (vdyn_step: VDYN_TABLE_RANGE)
                vdyn_runtime::table::Extrapolation::Error => ", .extrapolate = VDYN_TABLE_ERROR",
            }
        );
    }
    for t in &plan.tyres {
        let _ = writeln!(
            s,
            "    .{} = {},",
            t.name,
            tyre_initialiser(&plan.tyre_files[t.file].text, &plan.tyre_files[t.file].name)?
        );
        let v = |a: [f64; 3]| format!("{{{}, {}, {}}}", float(a[0]), float(a[1]), float(a[2]));
        let _ = writeln!(
            s,
            "    .{}_setup = {{.mirror = {}, .use_mode = {}, .contact = 0, .offset = {}, \
             .spin_axis = {}}},",
            t.name,
            i32::from(t.mirror),
            t.use_mode,
            v(t.offset),
            v(t.spin_axis)
        );
    }
    // `print` refused every other road (`c_runtime_supports`)
    if let Some(vdyn_formulation::road::RoadConfig::Flat {
        height0,
        slope,
        bank,
        mu,
        ..
    }) = plan.road.as_ref().map(|r| &r.config)
    {
        let _ = writeln!(
            s,
            "    .road = {{.height0 = {}, .slope = {}, .bank = {}, .mu = {}}},",
            float(*height0),
            float(*slope),
            float(*bank),
            float(*mu)
        );
    }
    let _ = writeln!(
        s,
        "}};\n\nvoid {p}_default_params({p}_params *p)\n{{\n    *p = default_parameters;\n    {p}_precompute(p);\n}}\n"
    );
    Ok(s)
}

/// `<m>_params_from_values`: the parameter struct from a model file's numbers in the layout
/// of [`Plan::parameter_layout`] (the Rust module's `Parameters::from_values` reads the same).
fn params_from_values(plan: &Plan, names: &Names) -> Result<String, CodegenError> {
    let p = &names.prefix;
    let up = &names.upper;
    let folded = plan.folded_values();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/* Indices of the values this code folded (structural zeros; one unused entry when\n \
         * none is). */\nstatic const size_t folded_values[{}] = {{{}}};\n",
        folded.len().max(1),
        if folded.is_empty() {
            "0".to_string()
        } else {
            folded
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    if let Some(t) = plan.tyres.first() {
        let mf = t
            .magic_formula(&plan.tyre_files)
            .map_err(CodegenError::Tyre)?;
        let members: Vec<String> = mf
            .c_fields()
            .into_iter()
            .skip(1)
            .map(|(m, _)| format!("offsetof(vdyn_mf, {m})"))
            .collect();
        let _ = writeln!(
            s,
            "/* The vdyn_mf members of the values, in order (MagicFormula::c_values). */\n\
             static const size_t mf_members[{}] = {{\n    {}\n}};\n",
            members.len(),
            members.join(",\n    ")
        );
    }
    let _ = writeln!(
        s,
        "int {p}_params_from_values({p}_params *p, const double *values, size_t n)\n{{\n    \
         size_t k;\n    (void)k;\n    \
         if (p == NULL || values == NULL || n != {up}_N_VALUES) {{\n        return 1;\n    }}\n{check}    \
         /* the structure: settings, table grids, tyre set-up kinds, the road */\n    \
         *p = default_parameters;",
        check = if folded.is_empty() {
            "    (void)folded_values;\n".to_string()
        } else {
            format!(
                "    for (k = 0; k < {}; ++k) {{\n        if (values[folded_values[k]] != 0.0) {{\n            \
                 return 2;\n        }}\n    }}\n",
                folded.len()
            )
        }
    );
    let mut at = 0usize;
    for f in &plan.parameters {
        let n = f.values.len();
        let first = format!("&p->{}{}", f.name, "[0]".repeat(f.shape.len()));
        let _ = writeln!(
            s,
            "    memcpy({first}, values + {at}, {n} * sizeof(double));"
        );
        at += n;
    }
    for t in &plan.tables {
        for d in 0..t.axes.len() {
            let _ = writeln!(
                s,
                "    p->{0}.start[{d}] = values[{1}];\n    p->{0}.step[{d}] = values[{2}];",
                t.name,
                at,
                at + 1
            );
            at += 2;
        }
        let _ = writeln!(s, "    p->{}.coefficients = values + {at};", t.name);
        at += t.coefficients.len();
    }
    for t in &plan.tyres {
        let mf = t
            .magic_formula(&plan.tyre_files)
            .map_err(CodegenError::Tyre)?;
        let n = mf.c_value_count();
        let _ = writeln!(
            s,
            "    for (k = 0; k < {n}; ++k) {{\n        \
             *(double *)((char *)&p->{0} + mf_members[k]) = values[{at} + k];\n    }}\n    \
             memcpy(p->{0}_setup.offset, values + {1}, 3 * sizeof(double));\n    \
             memcpy(p->{0}_setup.spin_axis, values + {2}, 3 * sizeof(double));",
            t.name,
            at + n,
            at + n + 3
        );
        at += n + 6;
    }
    debug_assert_eq!(at, plan.parameter_layout().len());
    let _ = writeln!(s, "    {p}_precompute(p);\n    return 0;\n}}\n");
    Ok(s)
}

/// The `vdyn_mf` initialiser of an embedded property file: the numbers
/// `MagicFormula::c_fields` lists (the text was parsed when the plan was made).
fn tyre_initialiser(text: &str, name: &str) -> Result<String, CodegenError> {
    let params = vdyn_formulation::tyre::TyreParams::from_str(text, std::path::Path::new(name))
        .map_err(|e| CodegenError::Tyre(format!("{name}: {e}")))?;
    let fields: Vec<String> = vdyn_formulation::tyre::MagicFormula::new(params)
        .c_fields()
        .into_iter()
        .map(|(member, value)| format!(".{member} = {}", float(value)))
        .collect();
    Ok(format!(
        "{{\n        {}\n    }}",
        fields.join(",\n        ")
    ))
}

/// The model descriptor the fixed algorithms of the C runtime run over (`vdyn_model.h`:
/// `vdyn_step.c`, `vdyn_settle.c`, `vdyn_init.c`), the adapters from its model-independent
/// kernel types to this model's kernels, and the named step wrapper.
fn model_descriptor(plan: &Plan, names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    let pattern: Vec<String> = plan
        .mass_pattern
        .iter()
        .map(|(r, c)| format!("{{{r}, {c}}}"))
        .collect();
    let has_outputs = !plan.outputs.is_empty();
    let tyre_offsets = if plan.tyres.is_empty() {
        "0".to_string()
    } else {
        format!("offsetof({p}_matrices, tyre_wheel)")
    };
    let tyre_out_offset = if plan.tyres.is_empty() {
        "0".to_string()
    } else {
        format!("offsetof({p}_matrices, tyre_out)")
    };
    // where the step reads each table's `extrapolate` mode (the parameters it runs with)
    let table_offsets = if plan.tables.is_empty() {
        String::new()
    } else {
        let offsets: Vec<String> = plan
            .tables
            .iter()
            .map(|t| format!("offsetof({p}_params, {})", t.name))
            .collect();
        format!(
            "\n/* The tables' places in {p}_params (plan order, as {p}_table_name). */\n\
             static const size_t table_offsets[{}] = {{{}}};\n",
            offsets.len(),
            offsets.join(", ")
        )
    };
    let outputs_adapter = if has_outputs {
        format!(
            r#"
static void outputs_kernel(const void *p, const double *q, const double *qd, const double *qdd,
                           const void *inputs, double *y, unsigned long *table_exits)
{{
    {p}_compute_outputs((const {p}_params *)p, q, qd, qdd, (const {p}_inputs *)inputs, y, table_exits);
}}
"#
        )
    } else {
        String::new()
    };
    format!(
        r#"/* ---- The fixed algorithms (vdyn-runtime/c vdyn_model.h) over this model ---- */

/* Structural non-zeros of M (row, column), both triangles. */
static const int mass_pattern[{npattern}][2] = {{{pattern}}};

static void evaluate_kernel(const void *p, const double *q, const double *qd, const void *inputs,
                            void *m, unsigned long *table_exits)
{{
    {p}_evaluate((const {p}_params *)p, q, qd, (const {p}_inputs *)inputs, ({p}_matrices *)m, table_exits);
}}

static void tangent_solve_kernel(const void *m, double dt, const double *rhs, double *x)
{{
    {p}_tangent_solve((const {p}_matrices *)m, dt, rhs, x);
}}
{outputs_adapter}{table_offsets}
static const vdyn_model_desc model_desc = {{
    .nq = {up}_NQ,
    .npattern = {npattern},
    .mass_pattern = mass_pattern,
    .matrices_size = sizeof({p}_matrices),
    .mass_offset = offsetof({p}_matrices, mass),
    .forces_offset = offsetof({p}_matrices, forces),
    .stiffness_offset = offsetof({p}_matrices, stiffness),
    .tyre_wheel_offset = {tyre_offsets},
    .tyre_out_offset = {tyre_out_offset},
    .evaluate = evaluate_kernel,
    .tangent_solve = tangent_solve_kernel,
    .outputs = {outputs},
    .ntables = {ntables},
    .table_offsets = {table_offsets_name},
}};

static vdyn_state_ref state_ref({p}_state *s)
{{
    vdyn_state_ref r;
    r.t = &s->t;
    r.q = s->q;
    r.qd = s->qd;
    r.qdd = s->qdd;
    r.table_clamps = &s->table_clamps;
    r.recovered_steps = &s->recovered_steps;
    r.table_exits = s->table_exits;
    return r;
}}

/* {p}_step into the caller's matrices (the loader's step, {p}_model_api). */
static {p}_status step_into({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, {p}_matrices *m, double *y)
{{
    const vdyn_step_settings settings = {{p->dt, p->max_iterations, p->tolerance, p->max_halvings}};
    double work[VDYN_STEP_WORK({up}_NQ)];
    {p}_status refused;
    /* bad numbers at run time (DESIGN §5): refused before anything is evaluated */
    if (vdyn_refuse_step(p->invalid_body, {up}_NI, inputs->value, inputs->rate, inputs->accel,
                         &refused)) {{
        return refused;
    }}
    return vdyn_step(&model_desc, &settings, state_ref(state), p, inputs, m, work, y);
}}

{p}_status {p}_step({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, {p}_outputs *outputs)
{{
    {p}_matrices m;
    return step_into(state, p, inputs, &m, outputs != NULL ? outputs->y : NULL);
}}

"#,
        npattern = plan.mass_pattern.len(),
        pattern = pattern.join(", "),
        outputs = if has_outputs {
            "outputs_kernel"
        } else {
            "NULL"
        },
        ntables = plan.tables.len(),
        table_offsets_name = if plan.tables.is_empty() {
            "NULL"
        } else {
            "table_offsets"
        },
    )
}

/// `<m>_init` of a model that is not a vehicle: at rest at `q = 0` (`vdyn_init_at_rest`).
fn init_at_rest(names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    format!(
        r#"int {p}_init({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, double speed)
{{
    {p}_matrices m;
    {p}_status refused;
    (void)speed;
    if (vdyn_refuse_step(p->invalid_body, {up}_NI, inputs->value, inputs->rate, inputs->accel,
                         &refused)) {{
        return refused.code;
    }}
    return vdyn_init_at_rest(&model_desc, state_ref(state), p, inputs, &m);
}}
"#
    )
}

/// `<m>_init` of a vehicle: the vehicle's roles for `vdyn_init_vehicle`
/// (`maneuver::settle_at_speed`: free-rolling spin rates by the fixed point
/// `ω ← ω V_x / (V_x − V_sx)` between static settles of chassis z, roll, pitch and the
/// suspension; the settle is `vdyn_formulation::settle`).
fn init_vehicle(plan: &Plan, vehicle: &PlanVehicle, names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    let list = |v: &[usize]| {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let nw = vehicle.wheels.len();
    let spins: Vec<usize> = vehicle.wheels.iter().map(|w| w.spin_coordinate).collect();
    let mut first = vec![0];
    let mut tyres = Vec::new();
    for w in &vehicle.wheels {
        tyres.extend(w.tyres.iter().copied());
        first.push(tyres.len());
    }
    let heights: Vec<String> = vehicle
        .wheels
        .iter()
        .map(|w| float(w.design_height))
        .collect();
    let offsets: Vec<String> = plan
        .tyres
        .iter()
        .map(|t| format!("p->{}_setup.offset", t.name))
        .collect();
    let low_speeds: Vec<String> = plan
        .tyres
        .iter()
        .map(|t| format!("p->{}.vxlow", t.name))
        .collect();
    format!(
        r#"/* The vehicle's roles, found at generation time (maneuver::Vehicle::from_model). */
#define {up}_NF {nf}
#define {up}_NW {nw}
static const int settled_coordinates[{up}_NF] = {{{settled}}};
static const int wheel_spin[{up}_NW] = {{{spins}}};
static const int wheel_first_tyre[{up}_NW + 1] = {{{first}}};
static const int wheel_tyres[{ntyres}] = {{{tyres}}};
/* Frame origin heights of the wheels at q = 0: first guesses of the rolling radii (m). */
static const double wheel_design_height[{up}_NW] = {{{heights}}};

static const vdyn_vehicle_desc vehicle_desc = {{
    .forward = {forward},
    /* settle tolerance: 1e-10 of the model's weight (N), as vdyn_formulation::SettleOptions */
    .settle = {{.nf = {up}_NF, .settled = settled_coordinates, .tolerance = 1.0e-10 * {weight},
                .max_iterations = 100}},
    .nw = {up}_NW,
    .wheel_spin = wheel_spin,
    .wheel_first_tyre = wheel_first_tyre,
    .wheel_tyres = wheel_tyres,
    .wheel_design_height = wheel_design_height,
    /* maneuver::initial_state::ROLLING_PASSES */
    .rolling_passes = {passes},
}};

int {p}_init({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, double speed)
{{
    const double *const offsets[{up}_NT] = {{{offsets}}};
    const double low_speeds[{up}_NT] = {{{low_speeds}}};
    vdyn_tyre_view tyres;
    {p}_matrices m;
    double work[VDYN_INIT_WORK({up}_NQ, {up}_NF, {up}_NW)];
    int iwork[VDYN_INIT_IWORK({up}_NF)];
    {p}_status refused;
    if (vdyn_refuse_step(p->invalid_body, {up}_NI, inputs->value, inputs->rate, inputs->accel,
                         &refused)) {{
        return refused.code;
    }}
    tyres.offset = offsets;
    tyres.low_speed = low_speeds;
    return vdyn_init_vehicle(&model_desc, &vehicle_desc, tyres, state_ref(state), p, inputs,
                             speed, &m, work, iwork);
}}
"#,
        nf = vehicle.settled.len(),
        forward = vehicle.forward,
        settled = list(&vehicle.settled),
        spins = list(&spins),
        first = list(&first),
        ntyres = tyres.len().max(1),
        tyres = if tyres.is_empty() {
            "0".to_string()
        } else {
            list(&tyres)
        },
        heights = heights.join(", "),
        weight = float(vehicle.weight.max(1.0)),
        passes = vdyn_formulation::initial_state::ROLLING_PASSES,
        offsets = offsets.join(", "),
        low_speeds = low_speeds.join(", "),
    )
}

/// The event wiring of a vehicle whose tyres fit the C detector's masks (`None`: no
/// `<m>_events` wrapper; a vehicle of more than `VDYN_EVENTS_MAX_TYRES` tyres calls
/// `vdyn_events_update` itself).
fn events_wrapper(plan: &Plan) -> Option<&PlanEvents> {
    plan.vehicle
        .as_ref()
        .map(|v| &v.events)
        .filter(|e| e.tyres.len() <= vdyn_formulation::events::MAX_TYRES)
}

/// `<m>_events` and its two functions in the header.
fn events_declarations(plan: &Plan, events: &PlanEvents, names: &Names) -> String {
    let p = &names.prefix;
    let order: Vec<String> = plan
        .tyres
        .iter()
        .take(events.tyres.len())
        .enumerate()
        .map(|(k, t)| format!("{k} {}", t.name))
        .collect();
    // the tyre list wrapped at about 90 columns
    let mut lines = vec![String::new()];
    for item in order {
        let line = lines.last_mut().expect("one line at least");
        if !line.is_empty() && line.len() + item.len() > 86 {
            lines.push(item);
        } else {
            if !line.is_empty() {
                line.push_str(", ");
            }
            line.push_str(&item);
        }
    }
    format!(
        "/* Vehicle events (DESIGN §5, Rust `vdyn_runtime::events`): the thresholds of the model\n \
         * file's `events:` and the detector's state. Bit k of detector.lifted is tyre k:\n \
         * {order}. */\n\
         typedef struct {{\n    vdyn_event_limits limits;\n    vdyn_events detector;\n}} {p}_events;\n\n\
         /* Sets the model file's thresholds and clears the detector (before the first update). */\n\
         void {p}_events_init({p}_events *e);\n\n\
         /* vdyn_events_update on the state and outputs of the step just taken (both as {p}_step\n \
         * left them): the outputs' roll, sideslip, ground speed hypot(vx, vy) and every tyre's Fz,\n \
         * the chassis' Cardan beta (state q), the tyres' sides. Returns the flags that hold now\n \
         * (VDYN_EVENT_*). VDYN_EVENT_OFF_ROAD is never set: the C tyre call returns zeros off the\n \
         * road as in the air, so a tyre off the road counts as unloaded (a wheel lift after\n \
         * limits.wheel_lift_time), where the Rust detector reports it off the road. */\n\
         unsigned {p}_events_update({p}_events *e, const {p}_state *s, const {p}_outputs *y);\n\n",
        order = comment(&lines.join(",\n * ")),
    )
}

/// `<m>_events_init`, `<m>_events_update`: the model's thresholds, the output indices and the
/// tyres' sides as constants around `vdyn_events_update` (as `vdyn_maneuver`'s `EventMonitor`
/// feeds the Rust detector).
fn events_definitions(plan: &Plan, events: &PlanEvents, names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    let output = |k: usize| {
        format!(
            "y->y[{up}_OUTPUT_{}]",
            identifier(&plan.outputs[k].name).to_ascii_uppercase()
        )
    };
    let left: Vec<&str> = events
        .tyres
        .iter()
        .map(|&(_, left)| if left { "1" } else { "0" })
        .collect();
    let mut loads = String::new();
    for (k, &(fz, _)) in events.tyres.iter().enumerate() {
        let _ = writeln!(loads, "    fz[{k}] = {};", output(fz));
    }
    let l = &events.limits;
    format!(
        r#"
void {p}_events_init({p}_events *e)
{{
    /* the model file's `events:` (rad, rad, m/s, s, rad) */
    e->limits.rollover_angle = {rollover};
    e->limits.spin_out_angle = {spin_out};
    e->limits.spin_out_min_speed = {min_speed};
    e->limits.wheel_lift_time = {lift_time};
    e->limits.cardan_limit = {cardan};
    vdyn_events_init(&e->detector);
}}

unsigned {p}_events_update({p}_events *e, const {p}_state *s, const {p}_outputs *y)
{{
    /* 1: a left tyre (the tyre elements' `side`) */
    static const int left[{up}_NT] = {{{left}}};
    const double roll = {roll};
    const double sideslip = {sideslip};
    const double vx = {vx}, vy = {vy};
    double fz[{up}_NT];
{loads}    /* no off-road flags: the C tyre call does not tell off the road from in the air */
    return vdyn_events_update(&e->detector, &e->limits, {up}_NT, left, s->t, roll, sideslip,
                              hypot(vx, vy), s->q[{up}_Q_{beta}], fz, NULL);
}}
"#,
        rollover = float(l.rollover_angle),
        spin_out = float(l.spin_out_angle),
        min_speed = float(l.spin_out_min_speed),
        lift_time = float(l.wheel_lift_time),
        cardan = float(l.cardan_limit),
        left = left.join(", "),
        vx = output(events.vx),
        vy = output(events.vy),
        roll = output(events.roll),
        sideslip = output(events.sideslip),
        beta = plan.coordinates[events.beta].name.to_ascii_uppercase(),
    )
}

/// `<m>_coordinate_name`, `<m>_input_name`, `<m>_table_name` (the element of table k, plan
/// order): fixed-width character arrays (read-only data, no
/// pointer table).
fn name_tables(plan: &Plan, names: &Names) -> String {
    let p = &names.prefix;
    let mut s = String::new();
    let tables: Vec<&str> = plan.tables.iter().map(|t| t.element.as_str()).collect();
    let coordinates: Vec<&str> = plan.coordinates.iter().map(|c| c.name.as_str()).collect();
    let inputs: Vec<&str> = plan.inputs.iter().map(|c| c.name.as_str()).collect();
    for (what, list) in [
        ("coordinate", &coordinates),
        ("input", &inputs),
        ("table", &tables),
    ] {
        let width = list.iter().map(|c| c.len() + 1).max().unwrap_or(1);
        let entries: Vec<String> = list.iter().map(|c| format!("\"{c}\"")).collect();
        let _ = write!(
            s,
            "const char *{p}_{what}_name(int k)\n{{\n    static const char names[{}][{width}] = {{{}}};\n    \
             return k >= 0 && k < {} ? names[k] : NULL;\n}}\n\n",
            list.len().max(1),
            if entries.is_empty() { "\"\"".to_string() } else { entries.join(", ") },
            list.len(),
        );
    }
    let width = plan.bodies.iter().map(|b| b.len() + 1).max().unwrap_or(1);
    let entries: Vec<String> = plan.bodies.iter().map(|b| format!("{b:?}")).collect();
    let _ = write!(
        s,
        "const char *{p}_body_name(int k)\n{{\n    static const char names[{}][{width}] = {{{}}};\n    \
         return k >= 0 && k < {} ? names[k] : NULL;\n}}\n\n",
        plan.bodies.len().max(1),
        if entries.is_empty() { "\"\"".to_string() } else { entries.join(", ") },
        plan.bodies.len(),
    );
    s
}

/// `<m>_table`: table k of the parameters, through the descriptor's offsets.
fn table_accessor(plan: &Plan, names: &Names) -> String {
    let p = &names.prefix;
    if plan.tables.is_empty() {
        format!("vdyn_table *{p}_table({p}_params *p, int k)\n{{\n    (void)p;\n    (void)k;\n    return NULL;\n}}\n\n")
    } else {
        format!(
            "vdyn_table *{p}_table({p}_params *p, int k)\n{{\n    return k >= 0 && k < {n}\n               \
             ? (vdyn_table *)(void *)((char *)p + table_offsets[k])\n               : NULL;\n}}\n\n",
            n = plan.tables.len()
        )
    }
}

fn source(plan: &Plan, names: &Names) -> Result<String, CodegenError> {
    let p = &names.prefix;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/* @generated by vdyn-gen from {} — do not edit */",
        plan.source
    );
    let _ = writeln!(
        s,
        "#include \"{p}.h\"\n\n#include <math.h>\n#include <stddef.h>\n#include <string.h>\n"
    );
    s.push_str(&default_params(plan, names)?);
    s.push_str(&params_from_values(plan, names)?);
    s.push_str(&name_tables(plan, names));
    for k in &plan.kernels {
        let (signature, arguments) = kernel_signature(names, k);
        let _ = writeln!(s, "{signature}\n{{");
        for a in arguments {
            let _ = writeln!(s, "    (void){a};");
        }
        s.push_str(&kernel_body(plan, k));
        if k.kind == KernelKind::Precompute {
            // the run-time check of the bodies set through the struct (DESIGN §5)
            let _ = writeln!(
                s,
                "    /* bodies set through the struct: a rigid body's mass and inertia? */"
            );
            if plan.bodies.is_empty() {
                let _ = writeln!(s, "    p->invalid_body = -1;\n    p->body_defect = 0;");
            } else {
                let _ = writeln!(
                    s,
                    "    p->invalid_body = vdyn_first_body_defect({}, p->mass, &p->inertia[0][0], \
                     &p->body_defect);",
                    plan.bodies.len()
                );
            }
        }
        let _ = writeln!(s, "}}\n");
    }
    s.push_str(&model_descriptor(plan, names));
    s.push_str(&table_accessor(plan, names));
    match &plan.vehicle {
        Some(v) => s.push_str(&init_vehicle(plan, v, names)),
        None => s.push_str(&init_at_rest(names)),
    }
    if let Some(events) = events_wrapper(plan) {
        s.push_str(&events_definitions(plan, events, names));
    }
    s.push_str(&model_api(plan, names));
    Ok(s)
}

/// `<m>_model_api`: the model for a loader that has not its header (`vdyn_model_api`,
/// vdyn_model.h): sizes, member offsets and adapters to model-independent pointer types.
fn model_api(plan: &Plan, names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    let nb = plan.bodies.len();
    let road = if plan.road.is_some() {
        format!("offsetof({p}_params, road)")
    } else {
        "(size_t)-1".to_string()
    };
    format!(
        r#"
/* ---- The model for a loader without this header (vdyn_model_api, vdyn_model.h) ---- */

static void api_default_params(void *p)
{{
    {p}_default_params(({p}_params *)p);
}}

static int api_params_from_values(void *p, const double *values, size_t n)
{{
    return {p}_params_from_values(({p}_params *)p, values, n);
}}

static void api_precompute(void *p)
{{
    {p}_precompute(({p}_params *)p);
}}

static int api_initial_acceleration(void *s, const void *p, const void *inputs, void *m)
{{
    memset(m, 0, sizeof({p}_matrices));
    return vdyn_initial_acceleration(&model_desc, state_ref(({p}_state *)s), p, inputs, m);
}}

static vdyn_status api_step(void *s, const void *p, const void *inputs, void *m, double *y)
{{
    return step_into(({p}_state *)s, (const {p}_params *)p, (const {p}_inputs *)inputs,
                     ({p}_matrices *)m, y);
}}

static const vdyn_model_api model_api = {{
    .version = VDYN_MODEL_API_VERSION,
    .name = "{p}",
    .fingerprint = {up}_FINGERPRINT,
    .structure_fingerprint = {up}_STRUCTURE_FINGERPRINT,
    .n_values = {up}_N_VALUES,
    .nq = {up}_NQ,
    .ni = {up}_NI,
    .no = {up}_NO,
    .ntables = {up}_N_TABLES,
    .nb = {nb},
    .params_size = sizeof({p}_params),
    .state_size = sizeof({p}_state),
    .inputs_size = sizeof({p}_inputs),
    .matrices_size = sizeof({p}_matrices),
    .state_t = offsetof({p}_state, t),
    .state_q = offsetof({p}_state, q),
    .state_qd = offsetof({p}_state, qd),
    .state_qdd = offsetof({p}_state, qdd),
    .state_table_clamps = offsetof({p}_state, table_clamps),
    .state_recovered_steps = offsetof({p}_state, recovered_steps),
    .state_table_exits = offsetof({p}_state, table_exits),
    .inputs_value = offsetof({p}_inputs, value),
    .inputs_rate = offsetof({p}_inputs, rate),
    .inputs_accel = offsetof({p}_inputs, accel),
    .mass_offset = offsetof({p}_matrices, mass),
    .forces_offset = offsetof({p}_matrices, forces),
    .stiffness_offset = offsetof({p}_matrices, stiffness),
    .damping_offset = offsetof({p}_matrices, damping),
    .params_invalid_body = offsetof({p}_params, invalid_body),
    .params_body_defect = offsetof({p}_params, body_defect),
    .params_dt = offsetof({p}_params, dt),
    .params_max_iterations = offsetof({p}_params, max_iterations),
    .params_tolerance = offsetof({p}_params, tolerance),
    .params_max_halvings = offsetof({p}_params, max_halvings),
    .params_road = {road},
    .params_from_values = api_params_from_values,
    .default_params = api_default_params,
    .precompute = api_precompute,
    .initial_acceleration = api_initial_acceleration,
    .step = api_step,
    .evaluate = evaluate_kernel,
    .coordinate_name = {p}_coordinate_name,
    .input_name = {p}_input_name,
    .body_name = {p}_body_name,
    .table_name = {p}_table_name,
}};

const vdyn_model_api *{p}_model_api(void)
{{
    return &model_api;
}}
"#
    )
}

/// What the C runtime (vdyn-runtime/c) lacks of the plan's tyres and road, refused by name
/// rather than emitted wrong: it has single-point contact without slip relaxation, and the
/// printer emits the flat road (`vdyn_flat_road`) only.
pub fn c_runtime_supports(plan: &Plan) -> Result<(), CodegenError> {
    let lacks = |what: String| {
        Err(CodegenError::Unsupported(format!(
            "{what}: the C runtime has single-point tyre contact without slip relaxation on \
             a flat road without friction regions (use the generated Rust)"
        )))
    };
    for t in &plan.tyres {
        if t.relaxation.is_some() {
            return lacks(format!("tyre `{}` has slip relaxation", t.name));
        }
        if t.contact != vdyn_formulation::model::ContactMethod::SinglePoint {
            return lacks(format!("tyre `{}` has enveloping contact", t.name));
        }
    }
    use vdyn_formulation::road::RoadConfig;
    match plan.road.as_ref().map(|r| &r.config) {
        None => Ok(()),
        Some(RoadConfig::Flat { regions, .. }) if regions.is_empty() => Ok(()),
        Some(RoadConfig::Flat { .. }) => lacks("the flat road has friction regions".into()),
        Some(other) => {
            let kind = match other {
                RoadConfig::Ramp { .. } => "ramp",
                RoadConfig::Bump { .. } => "bump",
                RoadConfig::Cleat { .. } => "cleat",
                RoadConfig::Sine { .. } => "sine",
                RoadConfig::HeightGrid { .. } => "height grid",
                RoadConfig::Mesh { .. } => "mesh",
                _ => "OpenCRG",
            };
            lacks(format!("the road ({kind}) is not flat"))
        }
    }
}

/// The header and source text of one plan.
pub fn print(plan: &Plan) -> Result<CSources, CodegenError> {
    c_runtime_supports(plan)?;
    if plan.vehicle.is_some() && plan.tyres.is_empty() {
        return Err(CodegenError::Print(
            "a vehicle plan without tyres (the initialiser needs them)".into(),
        ));
    }
    let names = Names::new(plan);
    Ok(CSources {
        header: header(plan, &names),
        source: source(plan, &names)?,
        data: data(plan, &names),
    })
}

/// `<model>_data.c`: every table's coefficients as one `const double` array (read-only data,
/// external so the kernels' file can point its `vdyn_table`s at them), eight shortest
/// round-trip numbers a line.
fn data(plan: &Plan, names: &Names) -> Option<String> {
    if plan.tables.is_empty() {
        return None;
    }
    let p = &names.prefix;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/* @generated by vdyn-gen from {} — do not edit */\n\
         /* The fitted spline coefficients of the tables of {p}.c (Table::coefficients layout),\n \
         * out of the kernels' file; {p}_default_params points the tables at them. */",
        plan.source
    );
    for t in &plan.tables {
        let symbol = coefficients_symbol(p, &t.name);
        let n = t.coefficients.len();
        let _ = writeln!(
            s,
            "\n/* `{}` */\nextern const double {symbol}[{n}];\nconst double {symbol}[{n}] = {{",
            comment(&t.name)
        );
        for chunk in t.coefficients.chunks(8) {
            let line: Vec<String> = chunk.iter().map(|c| float(*c)).collect();
            let _ = writeln!(s, "{},", line.join(", "));
        }
        let _ = writeln!(s, "}};");
    }
    Some(s)
}
