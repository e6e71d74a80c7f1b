//! The C99 printer: a [`Plan`] to `<model>.h` and `<model>.c` (DESIGN §5). A printer only:
//! every decision was made in the plan, and the step and initialiser are fixed templates (the
//! algorithms of the Rust printer's step and of `maneuver::settle_at_speed`). Reentrant (all
//! state in caller structs), no malloc, no mutable globals (static const data only), no VLAs;
//! clean under `cc -std=c99 -Wall -Wextra -Werror -pedantic`. Deterministic: the same plan
//! gives the same bytes. Numbers are printed in Rust's shortest round-trip form, which C's
//! correctly rounded decimal conversion reads back to the same `double`.

use std::fmt::Write;

use super::parameters::identifier;
use super::plan::{
    Kernel, KernelKind, Load, MatrixName, Op, ParameterField, Plan, PlanVehicle, Store, ValueId,
    TYRE_ARGUMENTS,
};
use super::table_parts;
use super::CodegenError;

/// Number of results of a tyre call (`vdyn_runtime::tyre_force::TYRE_CALL_OUTPUTS`).
const TYRE_OUTPUTS: usize = vdyn_runtime::tyre_force::TYRE_CALL_OUTPUTS;

/// The two files of one model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CSources {
    /// `<model>.h`.
    pub header: String,
    /// `<model>.c`.
    pub source: String,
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

fn load(plan: &Plan, l: Load) -> String {
    match l {
        Load::Coordinate(i) => format!("q[{i}]"),
        Load::Rate(i) => format!("qd[{i}]"),
        Load::Acceleration(i) => format!("qdd[{i}]"),
        Load::Input { input, order } => {
            let member = match order {
                0 => "value",
                1 => "rate",
                _ => "accel",
            };
            format!("inputs->{member}[{input}]")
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
        match *op {
            Op::Constant(_) | Op::Load(_) => {}
            Op::Add(a, b)
            | Op::Sub(a, b)
            | Op::Mul(a, b)
            | Op::Div(a, b)
            | Op::Atan2(a, b)
            | Op::Powf(a, b) => {
                count(a);
                count(b);
            }
            Op::Neg(a)
            | Op::Sin(a)
            | Op::Cos(a)
            | Op::Sqrt(a)
            | Op::Tan(a)
            | Op::Atan(a)
            | Op::Exp(a)
            | Op::Ln(a)
            | Op::Abs(a) => count(a),
            Op::SelectPositive(c, a, b) => {
                count(c);
                count(a);
                count(b);
            }
            Op::TableCall { arguments, .. } => arguments.iter().for_each(|a| count(*a)),
            Op::TableOutput { call, .. } | Op::TyreOutput { call, .. } => count(call),
            Op::TyreCall { arguments, .. } => arguments.iter().for_each(|a| count(*a)),
        }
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
                 const {} *inputs, {} *out, unsigned long *table_clamps)",
                names.prefix,
                kernel.name,
                names.ty("params"),
                names.ty("inputs"),
                names.ty("matrices"),
            ),
            &["p", "q", "qd", "inputs", "out", "table_clamps"],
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
                 unsigned long *table_clamps)",
                names.prefix,
                kernel.name,
                names.ty("params"),
                names.ty("inputs"),
                names.macro_("NO"),
            ),
            &["p", "q", "qd", "qdd", "inputs", "y", "table_clamps"],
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
    for (i, op) in kernel.instructions.iter().enumerate() {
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
                // The caller's state counts the clamped evaluations (DESIGN §3). Only the
                // parts the kernel reads (bit-identical to the full evaluation's).
                if table_parts::reads_everything(parts, t.outputs.len(), t.axes.len()) {
                    let _ = writeln!(
                        s,
                        "    *table_clamps += (unsigned long)vdyn_table_eval(&p->{}, x{i}, t{i});",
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
                        "    *table_clamps += (unsigned long)vdyn_table_eval_parts(&p->{}, x{i}, \
                         parts{i}, t{i});",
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
 * mutable globals. Link with vdyn-runtime/c when the model has tables or tyres.
 *
 * Use:
 *   {p}_params params;   {p}_state state;   {p}_inputs inputs = {{{{0}}}};
 *   {p}_default_params(&params);                 the numbers of the model file
 *   {p}_init(&state, &params, &inputs, speed);   t = 0, q, qd, qdd (returns 0 on success)
 *   every dt = params.dt: set inputs (value, rate, accel at t + dt), then
 *   {p}_status s = {p}_step(&state, &params, &inputs, &outputs_or_NULL);
 *   s.code: {up}_CONVERGED 0, {up}_NOT_CONVERGED 1 (max iterations; the state advanced),
 *   {up}_NON_FINITE 2, {up}_DIVERGED 3 (on 2 and 3 the state is unchanged).
 *
 * Units SI, angles in radians, ISO 8855 axes (x forward, y left, z up).
 */
#ifndef VDYN_GENERATED_{up}_H
#define VDYN_GENERATED_{up}_H

"#,
        model = plan.model,
    );
    if !plan.tables.is_empty() || !plan.tyres.is_empty() {
        let _ = writeln!(h, "#include \"vdyn_runtime.h\"\n");
    }
    let _ = write!(
        h,
        "#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         /* Number of generalised coordinates, inputs, outputs and tyre elements. */\n\
         #define {up}_NQ {}\n#define {up}_NI {}\n#define {up}_NO {}\n#define {up}_NT {nt}\n\n\
         /* Integrator settings of the model file (the defaults of {p}_params). */\n\
         #define {up}_DT {}\n#define {up}_MAX_ITERATIONS {}\n#define {up}_TOLERANCE {}\n\n",
        plan.nq,
        plan.ni,
        plan.outputs.len(),
        float(plan.dt),
        plan.max_iterations,
        float(plan.tolerance),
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
         #define {up}_SETTLE_FAILED 4\n\n"
    );
    let _ = writeln!(
        h,
        "/* The model's numbers; {p}_default_params fills them from the model file. Entries that\n \
         * are exactly zero in the model file are structural (folded in the kernels). */\ntypedef struct {{"
    );
    let _ = writeln!(
        h,
        "    double dt; /* time step (s) */\n    int max_iterations; /* Newton iteration bound */\n    \
         double tolerance; /* Newton tolerance on the max norm of the correction */"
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
         * changing any member above; {p}_default_params does). */\n    double precomputed[{}];",
        plan.precomputed.max(1)
    );
    let _ = writeln!(h, "}} {p}_params;\n");
    let nq = format!("{up}_NQ");
    let _ = write!(
        h,
        "/* The integrator state at time t; table_clamps counts clamped table evaluations. */\n\
         typedef struct {{\n    double t;\n    double q[{nq}];\n    double qd[{nq}];\n    \
         double qdd[{nq}];\n    unsigned long table_clamps;\n}} {p}_state;\n\n\
         /* Input values and their first and second time derivatives (a model without inputs\n \
         * keeps one unused entry: C has no empty arrays). */\n\
         typedef struct {{\n    double value[{ni}];\n    double rate[{ni}];\n    \
         double accel[{ni}];\n}} {p}_inputs;\n\n\
         /* Output channels ({up}_NO of them; one unused entry while there are none). */\n\
         typedef struct {{\n    double y[{no}];\n}} {p}_outputs;\n\n\
         /* What a step did: code (above), Newton iterations used, last correction max norm. */\n\
         typedef struct {{\n    int code;\n    int iterations;\n    double delta_norm;\n}} {p}_status;\n\n",
        ni = plan.ni.max(1),
        no = plan.outputs.len().max(1),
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
         /* The initial state at t = 0: {init_doc} */\n\
         int {p}_init({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, double speed);\n\n\
         /* One trapezoidal step of p->dt with the inputs at t + dt (seed eqs. 9-16: Newton on the\n \
         * residual with the static-pattern LDL^T tangent; stop when the correction's max norm is\n \
         * below p->tolerance). outputs may be NULL. */\n\
         {p}_status {p}_step({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, \
         {p}_outputs *outputs);\n\n"
    );
    let _ = write!(
        h,
        "/* The model file's name of coordinate k / input k (NULL out of range). */\n\
         const char *{p}_coordinate_name(int k);\nconst char *{p}_input_name(int k);\n\n"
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
    for t in &plan.tables {
        let _ = writeln!(
            s,
            "/* Fitted spline coefficients of `{}` (Table::coefficients layout). */\n\
             static const double {}_coefficients[{}] = {{",
            t.name,
            t.name,
            t.coefficients.len()
        );
        for chunk in t.coefficients.chunks(4) {
            let line: Vec<String> = chunk.iter().map(|c| float(*c)).collect();
            let _ = writeln!(s, "    {},", line.join(", "));
        }
        let _ = writeln!(s, "}};\n");
    }
    let _ = writeln!(s, "static const {p}_params default_parameters = {{");
    let _ = writeln!(
        s,
        "    .dt = {},\n    .max_iterations = {},\n    .tolerance = {},",
        float(plan.dt),
        plan.max_iterations,
        float(plan.tolerance)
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
             .len = {{{}, {}}}, .coefficients = {}_coefficients}},",
            t.name,
            t.axes.len(),
            t.outputs.len(),
            a.0,
            b.0,
            a.1,
            b.1,
            a.2,
            b.2,
            t.name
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
    if let Some(vdyn_runtime::road::RoadConfig::Flat {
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

/// The `vdyn_mf` initialiser of an embedded property file: the numbers
/// `MagicFormula::c_fields` lists (the text was parsed when the plan was made).
fn tyre_initialiser(text: &str, name: &str) -> Result<String, CodegenError> {
    let params = vdyn_runtime::tyre::TyreParams::from_str(text, std::path::Path::new(name))
        .map_err(|e| CodegenError::Tyre(format!("{name}: {e}")))?;
    let fields: Vec<String> = vdyn_runtime::tyre::MagicFormula::new(params)
        .c_fields()
        .into_iter()
        .map(|(member, value)| format!(".{member} = {}", float(value)))
        .collect();
    Ok(format!(
        "{{\n        {}\n    }}",
        fields.join(",\n        ")
    ))
}

/// The Newton step (interface 1 of the helpers' contract: no evaluation at the accepted
/// state) and its helpers: the algorithm of the Rust printer's `step_driver`.
fn step_driver(plan: &Plan, names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    let pattern: Vec<String> = plan
        .mass_pattern
        .iter()
        .map(|(r, c)| format!("{{{r}, {c}}}"))
        .collect();
    let mut s = String::new();
    let _ = write!(
        s,
        r#"/* Structural non-zeros of M (row, column), both triangles. */
static const int mass_pattern[{npattern}][2] = {{{pattern}}};

/* Divergence rules of the generic driver (vdyn_runtime::integrator). */
static const double divergence_absolute = 1.0e3;
static const double divergence_growth = 10.0;
static const double divergence_huge = 1.0e8;

static double inf_norm(const double v[{up}_NQ])
{{
    double m = 0.0;
    int i;
    for (i = 0; i < {up}_NQ; ++i) {{
        m = fabs(v[i]) > m ? fabs(v[i]) : m;
    }}
    return m;
}}

static int all_finite(const double *v, int n)
{{
    int i;
    for (i = 0; i < n; ++i) {{
        if (!isfinite(v[i])) {{
            return 0;
        }}
    }}
    return 1;
}}

/* qdd from M qdd = Q at the state's q, qd (DESIGN §3); 0, or NON_FINITE. */
static int initial_acceleration({p}_state *s, const {p}_params *p, const {p}_inputs *inputs,
                                {p}_matrices *m)
{{
    {p}_evaluate(p, s->q, s->qd, inputs, m, &s->table_clamps);
    {p}_tangent_solve(m, 0.0, m->forces, s->qdd);
    return all_finite(s->qdd, {up}_NQ) ? {up}_CONVERGED : {up}_NON_FINITE;
}}

/* f = dt^2/4 (M qdd - Q) (seed eq. 15), over the mass pattern. */
static void residual(const {p}_matrices *m, double dt, const double qdd[{up}_NQ],
                     double f[{up}_NQ])
{{
    const double h = dt * dt / 4.0;
    int k, r;
    for (r = 0; r < {up}_NQ; ++r) {{
        f[r] = 0.0;
    }}
    for (k = 0; k < {npattern}; ++k) {{
        const int row = mass_pattern[k][0];
        const int column = mass_pattern[k][1];
        f[row] += h * qdd[column] * m->mass[row][column];
    }}
    for (r = 0; r < {up}_NQ; ++r) {{
        f[r] += -h * m->forces[r];
    }}
}}

{p}_status {p}_step({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, {p}_outputs *outputs)
{{
    const double dt = p->dt;
    const double t1 = state->t + dt;
    double qd_star[{up}_NQ], qdd_star[{up}_NQ], q[{up}_NQ], qd[{up}_NQ], qdd[{up}_NQ];
    double f[{up}_NQ], rhs[{up}_NQ], delta[{up}_NQ];
    double previous_delta = HUGE_VAL;
    unsigned long clamps = state->table_clamps;
    {p}_matrices m;
    {p}_status status;
    int i, converged = 0;
    (void)outputs;
    memset(&m, 0, sizeof m);
    status.code = {up}_CONVERGED;
    status.iterations = 0;
    status.delta_norm = HUGE_VAL;
    for (i = 0; i < {up}_NQ; ++i) {{
        /* qd* = -(2/dt q_n + qd_n), qdd* = -(4/dt^2 q_n + 4/dt qd_n + qdd_n) (seed eqs. 10, 12) */
        qd_star[i] = -(2.0 / dt * state->q[i] + state->qd[i]);
        qdd_star[i] = -(4.0 / (dt * dt) * state->q[i] + 4.0 / dt * state->qd[i] + state->qdd[i]);
        q[i] = state->q[i] + dt * state->qd[i] + 0.5 * dt * dt * state->qdd[i];
    }}
    while (status.iterations < p->max_iterations) {{
        for (i = 0; i < {up}_NQ; ++i) {{
            qd[i] = 2.0 / dt * q[i] + qd_star[i];
            qdd[i] = 4.0 / (dt * dt) * q[i] + qdd_star[i];
        }}
        if (!all_finite(q, {up}_NQ)) {{
            status.code = {up}_NON_FINITE;
            return status;
        }}
        {p}_evaluate(p, q, qd, inputs, &m, &clamps);
        if (!all_finite(m.forces, {up}_NQ)) {{
            status.code = {up}_NON_FINITE;
            return status;
        }}
        residual(&m, dt, qdd, f);
        for (i = 0; i < {up}_NQ; ++i) {{
            rhs[i] = -f[i];
        }}
        {p}_tangent_solve(&m, dt, rhs, delta);
        status.iterations += 1;
        if (!all_finite(delta, {up}_NQ)) {{
            status.code = {up}_NON_FINITE;
            return status;
        }}
        status.delta_norm = inf_norm(delta);
        {{
            const int grew = status.iterations > 1 && status.delta_norm > divergence_growth * previous_delta;
            if ((status.delta_norm > divergence_absolute && grew) || status.delta_norm > divergence_huge) {{
                status.code = {up}_DIVERGED;
                return status;
            }}
        }}
        for (i = 0; i < {up}_NQ; ++i) {{
            q[i] += delta[i];
        }}
        previous_delta = status.delta_norm;
        if (status.delta_norm < p->tolerance) {{
            converged = 1;
            break;
        }}
    }}
    for (i = 0; i < {up}_NQ; ++i) {{
        qd[i] = 2.0 / dt * q[i] + qd_star[i];
        qdd[i] = 4.0 / (dt * dt) * q[i] + qdd_star[i];
    }}
    if (!(all_finite(q, {up}_NQ) && all_finite(qd, {up}_NQ) && all_finite(qdd, {up}_NQ))) {{
        status.code = {up}_NON_FINITE;
        return status;
    }}
    state->t = t1;
    memcpy(state->q, q, sizeof q);
    memcpy(state->qd, qd, sizeof qd);
    memcpy(state->qdd, qdd, sizeof qdd);
    state->table_clamps = clamps;
{fill_outputs}    status.code = converged ? {up}_CONVERGED : {up}_NOT_CONVERGED;
    return status;
}}

"#,
        npattern = plan.mass_pattern.len(),
        pattern = pattern.join(", "),
        fill_outputs = if plan.outputs.is_empty() {
            String::new()
        } else {
            // The channels at the accepted state with q̈ from M q̈ = Q there, as the
            // maneuver outputs (`vdyn_runtime::maneuver::outputs::OutputStage`); the
            // outputs' table lookups are not counted as the step's clamps.
            format!(
                "    if (outputs != NULL) {{\n        \
                 /* the channels at the accepted state, q̈ from M q̈ = Q there (as the maneuver \
                 outputs) */\n        \
                 double qdd_exact[{up}_NQ];\n        \
                 unsigned long output_clamps = 0;\n        \
                 {p}_evaluate(p, state->q, state->qd, inputs, &m, &output_clamps);\n        \
                 {p}_tangent_solve(&m, 0.0, m.forces, qdd_exact);\n        \
                 {p}_compute_outputs(p, state->q, state->qd, qdd_exact, inputs, outputs->y, \
                 &output_clamps);\n    }}\n"
            )
        },
    );
    s
}

/// `<m>_init` of a model that is not a vehicle: at rest at `q = 0`.
fn init_at_rest(names: &Names) -> String {
    let p = &names.prefix;
    let up = &names.upper;
    format!(
        r#"int {p}_init({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, double speed)
{{
    {p}_matrices m;
    int i;
    (void)speed;
    memset(&m, 0, sizeof m);
    state->t = 0.0;
    state->table_clamps = 0;
    for (i = 0; i < {up}_NQ; ++i) {{
        state->q[i] = 0.0;
        state->qd[i] = 0.0;
    }}
    return initial_acceleration(state, p, inputs, &m);
}}
"#
    )
}

/// `<m>_init` of a vehicle: `maneuver::settle_at_speed` (free-rolling spin rates by the
/// fixed point `ω ← ω V_x / (V_x − V_sx)` between static settles of chassis z, roll, pitch and
/// the suspension; the settle is `vdyn_runtime::settle`: Newton with `K`, a backtracking line
/// search and a central-difference Jacobian where `K` gives no descent).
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
    let setups: Vec<String> = plan
        .tyres
        .iter()
        .map(|t| format!("&p->{}_setup", t.name))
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
static const int forward_coordinate = {forward};
static const int settled_coordinates[{up}_NF] = {{{settled}}};
static const int wheel_spin[{up}_NW] = {{{spins}}};
static const int wheel_first_tyre[{up}_NW + 1] = {{{first}}};
static const int wheel_tyres[{ntyres}] = {{{tyres}}};
/* Frame origin heights of the wheels at q = 0: first guesses of the rolling radii (m). */
static const double wheel_design_height[{up}_NW] = {{{heights}}};
/* Settle tolerance: 1e-10 of the model's weight (N), as vdyn_runtime::SettleOptions. */
static const double settle_tolerance = 1.0e-10 * {weight};
static const int settle_max_iterations = 100;
/* Fixed-point passes of the free-rolling spin rates (maneuver::initial_state::ROLLING_PASSES). */
static const int rolling_passes = {passes};

static void reduced_forces(const {p}_matrices *m, double r[{up}_NF])
{{
    int a;
    for (a = 0; a < {up}_NF; ++a) {{
        r[a] = m->forces[settled_coordinates[a]];
    }}
}}

static double max_norm(const double r[{up}_NF])
{{
    double w = 0.0;
    int a;
    for (a = 0; a < {up}_NF; ++a) {{
        w = fabs(r[a]) > w ? fabs(r[a]) : w;
    }}
    return w;
}}

static double two_norm(const double r[{up}_NF])
{{
    double s = 0.0;
    int a;
    for (a = 0; a < {up}_NF; ++a) {{
        s += r[a] * r[a];
    }}
    return sqrt(s);
}}

/* P a = L U in place, partial pivoting (vdyn_runtime::linear_solve::lu_factor); 0 when
 * regular, 1 when a pivot is below n eps max|a|. */
static int lu_factor(double a[{up}_NF][{up}_NF], int pivots[{up}_NF])
{{
    double scale = 0.0, threshold;
    int i, j, k;
    for (i = 0; i < {up}_NF; ++i) {{
        for (j = 0; j < {up}_NF; ++j) {{
            scale = fabs(a[i][j]) > scale ? fabs(a[i][j]) : scale;
        }}
    }}
    threshold = scale * (double){up}_NF * DBL_EPSILON;
    for (k = 0; k < {up}_NF; ++k) {{
        int best_row = k;
        double best = fabs(a[k][k]);
        for (i = k + 1; i < {up}_NF; ++i) {{
            if (fabs(a[i][k]) > best) {{
                best = fabs(a[i][k]);
                best_row = i;
            }}
        }}
        if (isnan(best) || best <= threshold) {{
            return 1;
        }}
        pivots[k] = best_row;
        if (best_row != k) {{
            for (j = 0; j < {up}_NF; ++j) {{
                const double swap = a[k][j];
                a[k][j] = a[best_row][j];
                a[best_row][j] = swap;
            }}
        }}
        for (i = k + 1; i < {up}_NF; ++i) {{
            const double l = a[i][k] / a[k][k];
            a[i][k] = l;
            if (l != 0.0) {{
                for (j = k + 1; j < {up}_NF; ++j) {{
                    a[i][j] -= l * a[k][j];
                }}
            }}
        }}
    }}
    return 0;
}}

static void lu_solve(double a[{up}_NF][{up}_NF], const int pivots[{up}_NF], double b[{up}_NF])
{{
    int r, c;
    for (r = 0; r < {up}_NF; ++r) {{
        const double swap = b[r];
        b[r] = b[pivots[r]];
        b[pivots[r]] = swap;
    }}
    for (r = 0; r < {up}_NF; ++r) {{
        double s = b[r];
        for (c = 0; c < r; ++c) {{
            s -= a[r][c] * b[c];
        }}
        b[r] = s;
    }}
    for (r = {up}_NF - 1; r >= 0; --r) {{
        double s = b[r];
        for (c = r + 1; c < {up}_NF; ++c) {{
            s -= a[r][c] * b[c];
        }}
        b[r] = s / a[r][r];
    }}
}}

/* -dQ/dq over the settled coordinates by central differences (the fallback Jacobian). */
static void finite_difference_stiffness(const {p}_params *p, const double q[{up}_NQ],
                                        const double qd[{up}_NQ], const {p}_inputs *inputs,
                                        unsigned long *clamps, {p}_matrices *m,
                                        double jac[{up}_NF][{up}_NF])
{{
    double trial[{up}_NQ], plus[{up}_NF], minus[{up}_NF];
    int a, b;
    memcpy(trial, q, sizeof trial);
    for (b = 0; b < {up}_NF; ++b) {{
        const int k = settled_coordinates[b];
        const double h = 1e-6 * (1.0 + fabs(q[k]));
        trial[k] = q[k] + h;
        {p}_evaluate(p, trial, qd, inputs, m, clamps);
        reduced_forces(m, plus);
        trial[k] = q[k] - h;
        {p}_evaluate(p, trial, qd, inputs, m, clamps);
        reduced_forces(m, minus);
        for (a = 0; a < {up}_NF; ++a) {{
            jac[a][b] = -(plus[a] - minus[a]) / (2.0 * h);
        }}
        trial[k] = q[k];
    }}
}}

/* Static equilibrium Q = 0 of the settled coordinates at held velocities (vdyn_runtime::settle).
 * On return m holds the evaluation at q. 0, or SETTLE_FAILED. */
static int settle(const {p}_params *p, double q[{up}_NQ], const double qd[{up}_NQ],
                  const {p}_inputs *inputs, unsigned long *clamps, {p}_matrices *m)
{{
    double r[{up}_NF], trial_r[{up}_NF], delta[{up}_NF], jac[{up}_NF][{up}_NF];
    double trial[{up}_NQ];
    int pivots[{up}_NF];
    int iteration, a, b;
    {p}_evaluate(p, q, qd, inputs, m, clamps);
    reduced_forces(m, r);
    for (iteration = 0; iteration < settle_max_iterations; ++iteration) {{
        const double merit = two_norm(r);
        double stiffness[{up}_NF][{up}_NF];
        int use_fd, accepted = 0;
        if (max_norm(r) <= settle_tolerance) {{
            return {up}_CONVERGED;
        }}
        for (a = 0; a < {up}_NF; ++a) {{
            for (b = 0; b < {up}_NF; ++b) {{
                stiffness[a][b] = m->stiffness[settled_coordinates[a]][settled_coordinates[b]];
            }}
        }}
        for (use_fd = 0; use_fd < 2 && !accepted; ++use_fd) {{
            double alpha = 1.0;
            int search;
            if (use_fd) {{
                finite_difference_stiffness(p, q, qd, inputs, clamps, m, jac);
            }} else {{
                memcpy(jac, stiffness, sizeof jac);
            }}
            if (lu_factor(jac, pivots) != 0) {{
                continue;
            }}
            /* K delta = Q (Newton on Q = 0 with dQ/dq = -K) */
            memcpy(delta, r, sizeof delta);
            lu_solve(jac, pivots, delta);
            if (!all_finite(delta, {up}_NF)) {{
                continue;
            }}
            for (search = 0; search < 30; ++search) {{
                memcpy(trial, q, sizeof trial);
                for (a = 0; a < {up}_NF; ++a) {{
                    trial[settled_coordinates[a]] += alpha * delta[a];
                }}
                {p}_evaluate(p, trial, qd, inputs, m, clamps);
                if (all_finite(m->forces, {up}_NQ)) {{
                    reduced_forces(m, trial_r);
                    if (two_norm(trial_r) < (1.0 - 1e-4 * alpha) * merit) {{
                        memcpy(q, trial, sizeof trial);
                        memcpy(r, trial_r, sizeof r);
                        accepted = 1;
                        break;
                    }}
                }}
                alpha *= 0.5;
            }}
        }}
        if (!accepted) {{
            {p}_evaluate(p, q, qd, inputs, m, clamps);
            return {up}_SETTLE_FAILED;
        }}
    }}
    return max_norm(r) <= settle_tolerance ? {up}_CONVERGED : {up}_SETTLE_FAILED;
}}

static double dot3(const double *a, const double *b)
{{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}}

/* The velocity of the wheel's material point at r (global): sdot + w x r. */
static void velocity_at(const double wheel[{nargs}], const double r[3], double v[3])
{{
    const double *sdot = wheel + 12;
    const double *w = wheel + 15;
    v[0] = sdot[0] + (w[1] * r[2] - w[2] * r[1]);
    v[1] = sdot[1] + (w[2] * r[0] - w[0] * r[2]);
    v[2] = sdot[2] + (w[0] * r[1] - w[1] * r[0]);
}}

int {p}_init({p}_state *state, const {p}_params *p, const {p}_inputs *inputs, double speed)
{{
    const vdyn_tyre_setup *setups[{up}_NT] = {{{setups}}};
    const double low_speed[{up}_NT] = {{{low_speeds}}};
    double radius[{up}_NW];
    {p}_matrices m;
    int i, w, pass;
    const int passes = speed == 0.0 ? 1 : rolling_passes;
    memset(&m, 0, sizeof m);
    state->t = 0.0;
    state->table_clamps = 0;
    for (i = 0; i < {up}_NQ; ++i) {{
        state->q[i] = 0.0;
        state->qd[i] = 0.0;
    }}
    state->qd[forward_coordinate] = speed;
    for (w = 0; w < {up}_NW; ++w) {{
        radius[w] = wheel_design_height[w];
    }}
    for (pass = 0; pass < passes; ++pass) {{
        for (w = 0; w < {up}_NW; ++w) {{
            state->qd[wheel_spin[w]] = speed / radius[w];
        }}
        if (settle(p, state->q, state->qd, inputs, &state->table_clamps, &m) != {up}_CONVERGED) {{
            return {up}_SETTLE_FAILED;
        }}
        if (speed == 0.0) {{
            break;
        }}
        for (w = 0; w < {up}_NW; ++w) {{
            /* omega_new = V_x / R with R = (V_x - V_sx) / omega, means over the wheel's tyres in
             * contact (the contact point's slip velocity V_sx = (sdot + w x P) . x) */
            double vx = 0.0, rolling = 0.0, n = 0.0;
            const double omega = state->qd[wheel_spin[w]];
            int j;
            for (j = wheel_first_tyre[w]; j < wheel_first_tyre[w + 1]; ++j) {{
                const int k = wheel_tyres[j];
                const double *wheel = m.tyre_wheel[k];
                const double *out = m.tyre_out[k];
                const double *rotation = wheel;
                const double *offset = setups[k]->offset;
                const double v_low = low_speed[k] > 1e-3 ? low_speed[k] : 1e-3;
                double centre[3], v_centre[3], v_contact[3], vx_centre, speed_k;
                int c;
                if (dot3(out + 9, out + 9) == 0.0) {{
                    continue; /* not in contact: the call returned zeros */
                }}
                for (c = 0; c < 3; ++c) {{
                    centre[c] = wheel[9 + c] + dot3(rotation + 3 * c, offset);
                }}
                velocity_at(wheel, centre, v_centre);
                velocity_at(wheel, out + 6, v_contact);
                vx_centre = dot3(v_centre, out + 12);
                /* vdyn_runtime::tyre_force::smooth_speed */
                speed_k = fabs(vx_centre) >= 2.0 * v_low ? fabs(vx_centre)
                                                          : v_low + vx_centre * vx_centre / (4.0 * v_low);
                vx += speed_k;
                rolling += speed_k - dot3(v_contact, out + 12);
                n += 1.0;
            }}
            if (n == 0.0) {{
                continue;
            }}
            vx /= n;
            rolling /= n;
            if (fabs(rolling) > 0.0 && omega != 0.0) {{
                radius[w] = speed / (omega * vx / rolling);
            }}
        }}
    }}
    return initial_acceleration(state, p, inputs, &m);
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
        passes = vdyn_runtime::maneuver::initial_state::ROLLING_PASSES,
        setups = setups.join(", "),
        low_speeds = low_speeds.join(", "),
        nargs = TYRE_ARGUMENTS,
    )
}

/// `<m>_coordinate_name`, `<m>_input_name`: fixed-width character arrays (read-only data, no
/// pointer table).
fn name_tables(plan: &Plan, names: &Names) -> String {
    let p = &names.prefix;
    let mut s = String::new();
    for (what, list) in [("coordinate", &plan.coordinates), ("input", &plan.inputs)] {
        let width = list.iter().map(|c| c.name.len() + 1).max().unwrap_or(1);
        let entries: Vec<String> = list.iter().map(|c| format!("\"{}\"", c.name)).collect();
        let _ = write!(
            s,
            "const char *{p}_{what}_name(int k)\n{{\n    static const char names[{}][{width}] = {{{}}};\n    \
             return k >= 0 && k < {} ? names[k] : NULL;\n}}\n\n",
            list.len().max(1),
            if entries.is_empty() { "\"\"".to_string() } else { entries.join(", ") },
            list.len(),
        );
    }
    s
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
        "#include \"{p}.h\"\n\n#include <float.h>\n#include <math.h>\n#include <string.h>\n"
    );
    s.push_str(&default_params(plan, names)?);
    s.push_str(&name_tables(plan, names));
    for k in &plan.kernels {
        let (signature, arguments) = kernel_signature(names, k);
        let _ = writeln!(s, "{signature}\n{{");
        for a in arguments {
            let _ = writeln!(s, "    (void){a};");
        }
        s.push_str(&kernel_body(plan, k));
        let _ = writeln!(s, "}}\n");
    }
    s.push_str(&step_driver(plan, names));
    match &plan.vehicle {
        Some(v) => s.push_str(&init_vehicle(plan, v, names)),
        None => s.push_str(&init_at_rest(names)),
    }
    Ok(s)
}

/// What the C runtime (vdyn-runtime/c) lacks of the plan's tyres and road, refused by name
/// rather than emitted wrong: it has single-point contact without slip relaxation, and the
/// printer emits the flat road (`vdyn_flat_road`) only.
fn c_runtime_supports(plan: &Plan) -> Result<(), CodegenError> {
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
        if t.contact != vdyn_runtime::model::ContactMethod::SinglePoint {
            return lacks(format!("tyre `{}` has enveloping contact", t.name));
        }
    }
    use vdyn_runtime::road::RoadConfig;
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
    })
}
