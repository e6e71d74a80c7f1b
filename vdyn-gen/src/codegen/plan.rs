//! The plan: one straight-line, single-assignment list of scalar instructions per kernel, the
//! only thing the printers see (one plan, several printers: Rust now, C next). A value is the
//! index of the instruction that defines it; operands always precede their uses.

/// Index of an instruction (and of the value it defines) in [`Kernel::instructions`].
pub type ValueId = u32;

/// What a kernel reads from outside: the state, the inputs, the parameter struct.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Load {
    /// `q[i]`.
    Coordinate(usize),
    /// `q̇[i]`.
    Rate(usize),
    /// `q̈[i]` (the outputs kernel: the caller decides which accelerations).
    Acceleration(usize),
    /// Input `i`: value, first or second time derivative (`order` 0, 1, 2).
    Input { input: usize, order: u8 },
    /// Entry `flat` (row-major) of parameter field `field` of [`Plan::parameters`].
    Parameter { field: usize, flat: usize },
    /// An entry of an evaluated matrix (the Newton correction reads `M`, `K`, `C`).
    Matrix {
        matrix: MatrixName,
        row: usize,
        column: usize,
    },
    /// The right-hand side of a linear solve.
    RightHandSide(usize),
    /// The time step `dt` (an argument: `dt = 0` makes the tangent `M`).
    TimeStep,
    /// Entry `i` of the precomputed array (`precomputed[i]`, length [`Plan::precomputed`]):
    /// a parameter-only value the [`KernelKind::Precompute`] kernel stored
    /// ([`Store::Precomputed`]) when the parameters were set.
    Precomputed(usize),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MatrixName {
    Mass,
    Stiffness,
    Damping,
}

/// One scalar instruction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    Constant(f64),
    Load(Load),
    Add(ValueId, ValueId),
    Sub(ValueId, ValueId),
    Mul(ValueId, ValueId),
    Div(ValueId, ValueId),
    Neg(ValueId),
    Sin(ValueId),
    Cos(ValueId),
    Sqrt(ValueId),
    Tan(ValueId),
    Atan(ValueId),
    Exp(ValueId),
    /// The natural logarithm.
    Ln(ValueId),
    Abs(ValueId),
    /// `base^exponent` (C `pow`, Rust `base.powf(exponent)`).
    Powf(ValueId, ValueId),
    /// `atan2(y, x)`, the angle of `(x, y)` in `(-π, π]` (C `atan2`, Rust `y.atan2(x)`).
    Atan2(ValueId, ValueId),
    /// `if c > 0 { a } else { b }` (both operands are computed: straight-line code).
    SelectPositive(ValueId, ValueId, ValueId),
    /// Evaluates the outputs of table `table` of [`Plan::tables`] at its `arguments`
    /// (the first `table`'s variable count are used) by a call into vdyn-runtime; the values
    /// and derivatives are read by [`Op::TableOutput`]. `parts`: the numbers the kernel reads
    /// (set after dead-code elimination, `table_parts::mark_used_parts`; all until then).
    TableCall {
        table: usize,
        arguments: [ValueId; 2],
        parts: TableParts,
    },
    /// One number of a [`Op::TableCall`]: output `output`, `part` 0 the value, 1–2 `∂/∂x_i`,
    /// 3–6 `∂²/∂x_i∂x_j` (`3 + 2 i + j`).
    TableOutput {
        call: ValueId,
        output: usize,
        part: u8,
    },
    /// Evaluates tyre element `tyre` of [`Plan::tyres`] by a call into vdyn-runtime
    /// (`tyre_force::tyre_call`, the generic solver's implementation) at the wheel's
    /// rotation (row-major), frame origin, `ṡ`, `ω` and spin rate; the results are read by
    /// [`Op::TyreOutput`].
    TyreCall {
        tyre: usize,
        arguments: [ValueId; TYRE_ARGUMENTS],
    },
    /// Result `output` of a [`Op::TyreCall`] (the order of `tyre_force::tyre_call`).
    TyreOutput {
        call: ValueId,
        output: u8,
    },
}

/// Which numbers of a [`Op::TableCall`] its kernel reads: bit `7 k + part` for output `k`
/// (`part` as in [`Op::TableOutput`]), for outputs `k < TableParts::OUTPUTS` (plan tables have
/// at most 6, `MACRO_TABLE_OUTPUTS`); later outputs always count as fully read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TableParts(pub u64);

impl TableParts {
    /// Outputs a mask can tell apart.
    pub const OUTPUTS: usize = 9;
    /// Every part of every output (the full evaluation).
    pub const ALL: TableParts = TableParts(u64::MAX);
    pub const NONE: TableParts = TableParts(0);

    pub fn insert(&mut self, output: usize, part: u8) {
        if output < Self::OUTPUTS && part < 7 {
            self.0 |= 1 << (7 * output + usize::from(part));
        }
    }

    /// The part mask of output `output` (bit `part`, as `vdyn_formulation::table::part_bit`).
    pub fn output(self, output: usize) -> u8 {
        if output < Self::OUTPUTS {
            ((self.0 >> (7 * output)) & 0x7f) as u8
        } else {
            0x7f
        }
    }
}

/// Arguments of a tyre call (`vdyn_formulation::tyre_force::TYRE_CALL_ARGUMENTS`).
pub const TYRE_ARGUMENTS: usize = vdyn_formulation::tyre_force::TYRE_CALL_ARGUMENTS;

impl Op {
    /// Floating-point operations this instruction costs (loads and constants are free; a
    /// transcendental counts as one, as it does in the seed's operation counts).
    pub fn flops(&self) -> usize {
        match self {
            Op::Constant(_)
            | Op::Load(_)
            | Op::SelectPositive(..)
            | Op::TableCall { .. }
            | Op::TableOutput { .. }
            | Op::TyreCall { .. }
            | Op::TyreOutput { .. } => 0,
            _ => 1,
        }
    }
}

/// Where a kernel writes a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Store {
    /// `M[r][c]`.
    Mass(usize, usize),
    /// `Q[r]`.
    Force(usize),
    /// `K[r][c]`.
    Stiffness(usize, usize),
    /// `C[r][c]`.
    Damping(usize, usize),
    /// Entry of the solution of a linear solve.
    Solution(usize),
    /// Output channel `i` of [`Plan::outputs`].
    Output(usize),
    /// `precomputed[i]` (written by the [`KernelKind::Precompute`] kernel only).
    Precomputed(usize),
}

/// What a kernel reads and writes: its signature in every printer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelKind {
    /// `(parameters) -> precomputed[Plan::precomputed]`: the parameter-only values of the
    /// evaluate kernel (`m·com`, inertia sums, constant blocks), run once per parameter set
    /// (when the simulation is built and when its parameters are replaced), never per step.
    /// Its loads are parameters and constants, its stores [`Store::Precomputed`].
    Precompute,
    /// `(parameters, precomputed, q, q̇, inputs) -> M, Q, K, C`; reads the precompute kernel's
    /// results through [`Load::Precomputed`].
    Evaluate,
    /// `(M, K, C, dt, rhs) -> (M + dt/2 C + dt²/4 K)⁻¹ rhs` by the static-pattern `LDLᵀ`.
    TangentSolve,
    /// `(parameters, q, q̇, q̈, inputs) -> outputs`: the vehicle channels of [`Plan::outputs`].
    Outputs,
    /// The evaluate kernel's signature, restricted to the stores of one [`Stage`]: the same
    /// instructions in the same order, minus those the stage's stores do not need (dead-code
    /// elimination), so its entries are bit-identical to `evaluate`'s; the other members of
    /// the matrices are left untouched. Not called by the step (per-kernel benchmarks).
    Stage(Stage),
}

/// A part of the evaluate kernel that can be run alone (issue 4: per-kernel benchmarks).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// `M` (and the kinematics it needs).
    MassMatrix,
    /// `Q` (gravity, velocity terms, force elements, tyres).
    GeneralizedForces,
    /// `K` and `C`.
    TangentMatrices,
}

impl Stage {
    /// In the order the plan holds them.
    pub const ALL: [Stage; 3] = [
        Stage::MassMatrix,
        Stage::GeneralizedForces,
        Stage::TangentMatrices,
    ];

    /// The kernel's name (Rust `fn`, C `<m>_<name>`).
    pub fn name(self) -> &'static str {
        match self {
            Stage::MassMatrix => "mass_matrix",
            Stage::GeneralizedForces => "generalized_forces",
            Stage::TangentMatrices => "tangent_matrices",
        }
    }

    /// Whether the stage keeps this store of the evaluate kernel.
    pub fn owns(self, store: Store) -> bool {
        match self {
            Stage::MassMatrix => matches!(store, Store::Mass(..)),
            Stage::GeneralizedForces => matches!(store, Store::Force(_)),
            Stage::TangentMatrices => matches!(store, Store::Stiffness(..) | Store::Damping(..)),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    pub name: String,
    pub kind: KernelKind,
    pub doc: String,
    pub instructions: Vec<Op>,
    /// In the order they are written.
    pub stores: Vec<(Store, ValueId)>,
    /// The stages of the lowering its instructions came from (`tracer::stage`: `"category |
    /// item"`, the first instruction of the stage), in instruction order; a stage owns the
    /// instructions up to the next one's first. The printers print them as comments at the
    /// stage boundaries (empty for kernels traced without stages).
    pub stages: Vec<(String, ValueId)>,
}

/// The stage marks `(name, first instruction)` of a kernel's instructions carried over to
/// the instructions `kept` of them (dead-code elimination, in order): a mark moves to the
/// first kept instruction at or after it; marks left without a kept instruction of their own
/// are dropped.
pub fn carry_stages<'a>(
    stages: impl IntoIterator<Item = (&'a str, usize)>,
    kept: &[bool],
) -> Vec<(String, ValueId)> {
    let mut before = Vec::with_capacity(kept.len() + 1);
    let mut n: ValueId = 0;
    for &k in kept {
        before.push(n);
        n += ValueId::from(k);
    }
    before.push(n);
    let mut carried: Vec<(String, ValueId)> = Vec::new();
    for (name, start) in stages {
        let at = before[start.min(kept.len())];
        // an earlier mark at the same place owns nothing
        if carried.last().is_some_and(|(_, a)| *a == at) {
            carried.pop();
        }
        carried.push((name.to_string(), at));
    }
    // a trailing mark owns nothing
    if carried.last().is_some_and(|(_, a)| *a == n) {
        carried.pop();
    }
    carried
}

impl Kernel {
    /// Floating-point operations of one call.
    pub fn flops(&self) -> usize {
        self.instructions.iter().map(Op::flops).sum()
    }

    /// Table evaluations of one call (not in [`Kernel::flops`]).
    pub fn table_calls(&self) -> usize {
        self.instructions
            .iter()
            .filter(|op| matches!(op, Op::TableCall { .. }))
            .count()
    }

    /// Tyre evaluations of one call (not in [`Kernel::flops`]).
    pub fn tyre_calls(&self) -> usize {
        self.instructions
            .iter()
            .filter(|op| matches!(op, Op::TyreCall { .. }))
            .count()
    }
}

/// One array of numbers of the parameter struct (masses, inertias, geometry, force laws):
/// `shape` gives its dimensions (`[]` a scalar), `values` its `Default`, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterField {
    pub name: String,
    pub doc: String,
    pub shape: Vec<usize>,
    pub values: Vec<f64>,
}

/// A table the kernels call (macro-joint, force law, signal map), embedded by its fitted
/// spline coefficients so the generated code reads no file.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanTable {
    /// Field of the parameter struct.
    pub name: String,
    /// The model element (macro-joint, force, signal) the table belongs to: its name in
    /// reports of range exits (`for_each_table`).
    pub element: String,
    /// What the table does outside its range (model option `extrapolate`).
    pub extrapolation: vdyn_formulation::table::Extrapolation,
    pub doc: String,
    /// `(name, start, step, len)` per variable.
    pub axes: Vec<(String, f64, f64, usize)>,
    pub outputs: Vec<String>,
    pub coefficients: Vec<f64>,
}

/// A tyre element the kernels call: its Magic Formula parsed at `Default` from the embedded
/// property file text (start-up, not step), and its fixed set-up.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanTyre {
    /// Field of the parameter struct (`<field>` the Magic Formula, `<field>_setup` the rest).
    pub name: String,
    pub doc: String,
    /// Index in [`Plan::tyre_files`].
    pub file: usize,
    pub mirror: bool,
    /// MFeval's 3-digit use-mode code.
    pub use_mode: i64,
    /// Single-point or enveloping contact (the runtime call does either).
    pub contact: vdyn_formulation::model::ContactMethod,
    pub offset: [f64; 3],
    pub spin_axis: [f64; 3],
    /// `Some(k)`: the tyre has slip relaxation, its states are entry `k` of the generated
    /// state's relaxation array ([`Plan::relaxation_states`] long).
    pub relaxation: Option<usize>,
}

/// An embedded `.tir` property file: its name (errors only) and text.
#[derive(Debug, Clone, PartialEq)]
pub struct TyreFile {
    pub name: String,
    pub text: String,
}

/// The road the tyres run on (DESIGN §6), built at `Default` from the model's road:
/// procedural kinds from their numbers, file kinds (height grid CSV, OBJ mesh, OpenCRG) from
/// the file's bytes embedded in the module (no file is read at run time).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRoad {
    /// The model's road; a file kind's path is reduced to the file name (it only names the
    /// source in errors of `road::build_embedded`).
    pub config: vdyn_formulation::road::RoadConfig,
    /// The file of a file kind.
    pub file: Option<PlanRoadFile>,
}

/// The file of a [`PlanRoad`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRoadFile {
    /// The file as the loaded model names it: the Rust printer points `include_bytes!` at it
    /// (relative to the module). Not part of [`Plan::fingerprint`] (machine-dependent).
    pub path: std::path::PathBuf,
    /// Length and 64-bit FNV-1a hash of its bytes: part of the fingerprint, so a changed road
    /// file makes the module stale.
    pub len: usize,
    pub digest: u64,
}

/// An output channel of the outputs kernel: name and SI unit (`vx`, `m/s`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputChannel {
    pub name: String,
    pub unit: String,
}

/// The roles of a vehicle's parts (a free chassis on tyres), found at generation time by
/// `vdyn_formulation::maneuver::Vehicle::from_model`: what a printer's initialiser needs to settle
/// the vehicle at speed as `maneuver::settle_at_speed` does.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanVehicle {
    /// The chassis' forward coordinate (its free joint's x).
    pub forward: usize,
    /// The settled coordinates: chassis z, roll, pitch, then every macro-joint coordinate.
    pub settled: Vec<usize>,
    pub wheels: Vec<PlanWheel>,
    /// `Σ m |g|` of the model file (N): the scale of the settle tolerance.
    pub weight: f64,
    /// What `<m>_events_update` feeds the C event detector (`vdyn_events_update`).
    pub events: PlanEvents,
}

/// The vehicle events' wiring (issue 11 item 4, DESIGN §5): the model file's thresholds and
/// where the detector's inputs are in the state and the outputs, as `vdyn_maneuver`'s
/// `EventMonitor` takes them from the output stage.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanEvents {
    /// The model's `events:` thresholds (`Model::events`).
    pub limits: vdyn_formulation::events::EventLimits,
    /// The chassis coordinate β (the middle Cardan angle, `Vehicle::chassis_coordinates[4]`).
    pub beta: usize,
    /// Indices into [`Plan::outputs`] of `roll`, `sideslip`, `vx`, `vy`.
    pub roll: usize,
    pub sideslip: usize,
    pub vx: usize,
    pub vy: usize,
    /// Per tyre in [`Plan::tyres`] order (`Vehicle::tyres`): the output index of its `Fz`
    /// and whether it is a left tyre.
    pub tyres: Vec<(usize, bool)>,
}

/// One wheel of a [`PlanVehicle`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlanWheel {
    pub spin_coordinate: usize,
    /// Indices into [`Plan::tyres`] of its tyre elements.
    pub tyres: Vec<usize>,
    /// Height of its frame origin at `q = 0` (m; 1 when not above the ground): the first guess
    /// of its rolling radius.
    pub design_height: f64,
}

impl Plan {
    /// Number of tyres with slip relaxation (the length of the generated state's relaxation
    /// array).
    pub fn relaxation_states(&self) -> usize {
        self.tyres.iter().filter(|t| t.relaxation.is_some()).count()
    }
}

/// A named index constant (`coordinate::THETA = 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct IndexConstant {
    pub name: String,
    pub value: usize,
}

/// One number of a generated module's run-time parameter set ([`Plan::parameter_layout`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValue {
    /// The member it sets, as the Rust `Parameters` and the C `<m>_params` spell it
    /// (`spring_slope`, `mass[1]`, `com[0][2]`, `susp_table.start[0]`, `tyre_fl.pdy1`,
    /// `tyre_fl_setup.offset[2]`).
    pub name: String,
    /// Its value in the model file the plan was lowered from.
    pub value: f64,
    /// Exactly zero and read by no kernel: folded into the code (structure). A parameter set
    /// with another value here does not fit the module.
    pub folded: bool,
}

/// A parameter field entry's member name: `field`, `field[i]`, `field[i][j]`.
fn entry_name(field: &ParameterField, flat: usize) -> String {
    let mut name = field.name.clone();
    let mut rest = flat;
    for d in 0..field.shape.len() {
        let stride: usize = field.shape[d + 1..].iter().product();
        name.push_str(&format!("[{}]", rest / stride));
        rest %= stride;
    }
    name
}

impl PlanTyre {
    /// The Magic Formula of the tyre's embedded property file (parsed when the plan was made:
    /// an error here is a bug of the plan).
    pub fn magic_formula(
        &self,
        files: &[TyreFile],
    ) -> Result<vdyn_formulation::tyre::MagicFormula, String> {
        let file = &files[self.file];
        vdyn_formulation::tyre::TyreParams::from_str(&file.text, std::path::Path::new(&file.name))
            .map(vdyn_formulation::tyre::MagicFormula::new)
            .map_err(|e| format!("{}: {e}", file.name))
    }
}

impl Plan {
    /// The run-time parameter set of the printed module, written once for both printers
    /// (Rust `Parameters::from_values`, C `<m>_params_from_values`; DESIGN §5): in order,
    /// 1. every entry of every parameter field (row-major; structural zeros included, marked
    ///    [`ParameterValue::folded`]),
    /// 2. per table its axes' `start` and `step` (per variable), then its coefficients
    ///    (`Table::coefficients` layout),
    /// 3. per tyre element the Magic Formula numbers (`MagicFormula::c_values`: the members
    ///    of `vdyn_mf` after `fittyp`), then its set-up `offset` and `spin_axis`.
    ///
    /// The road (run-time data of its own: `Simulation::set_road`, C `p->road`) and the
    /// integrator settings are not in it.
    pub fn parameter_layout(&self) -> Vec<ParameterValue> {
        let mut loaded = std::collections::BTreeSet::new();
        for kernel in &self.kernels {
            for op in &kernel.instructions {
                if let Op::Load(Load::Parameter { field, flat }) = op {
                    loaded.insert((*field, *flat));
                }
            }
        }
        let mut out = Vec::new();
        for (k, f) in self.parameters.iter().enumerate() {
            for (flat, &value) in f.values.iter().enumerate() {
                out.push(ParameterValue {
                    name: entry_name(f, flat),
                    value,
                    folded: value == 0.0 && !loaded.contains(&(k, flat)),
                });
            }
        }
        let mut push = |name: String, value: f64| {
            out.push(ParameterValue {
                name,
                value,
                folded: false,
            })
        };
        for t in &self.tables {
            for (d, (_, start, step, _)) in t.axes.iter().enumerate() {
                push(format!("{}.start[{d}]", t.name), *start);
                push(format!("{}.step[{d}]", t.name), *step);
            }
            for (i, &c) in t.coefficients.iter().enumerate() {
                push(format!("{}.coefficients[{i}]", t.name), c);
            }
        }
        for t in &self.tyres {
            // the plan parsed every embedded file when it was made
            if let Ok(mf) = t.magic_formula(&self.tyre_files) {
                for (member, value) in mf.c_fields().into_iter().skip(1) {
                    push(format!("{}.{member}", t.name), value);
                }
            }
            for (k, v) in t.offset.iter().enumerate() {
                push(format!("{}_setup.offset[{k}]", t.name), *v);
            }
            for (k, v) in t.spin_axis.iter().enumerate() {
                push(format!("{}_setup.spin_axis[{k}]", t.name), *v);
            }
        }
        out
    }

    /// The values of [`Plan::parameter_layout`]: what `Parameters::from_values` and
    /// `<m>_params_from_values` take to run this plan's model file on a module of the same
    /// [`Plan::structure_fingerprint`].
    pub fn parameter_values(&self) -> Vec<f64> {
        self.parameter_layout().iter().map(|v| v.value).collect()
    }

    /// Indices into [`Plan::parameter_layout`] of the folded entries (structural zeros).
    pub fn folded_values(&self) -> Vec<usize> {
        self.parameter_layout()
            .iter()
            .enumerate()
            .filter(|(_, v)| v.folded)
            .map(|(k, _)| k)
            .collect()
    }

    /// 64-bit FNV-1a hash of what the printed code is specialised on (DESIGN §5): vdyn-gen's
    /// version, the kernels (topology, element kinds, joint axes and every constant folded
    /// into them), the parameter fields' names and shapes and which entries are folded
    /// (exactly zero and read by no kernel), the tables' names, grids (variables, lengths,
    /// outputs) and extrapolation, the tyres' kinds (property-file version, use mode, contact,
    /// side, relaxation), the vehicle's roles and the output channels. Not the numbers: the
    /// non-zero parameter values, table axes' start and step and coefficients, tyre
    /// property-file numbers and set-up geometry (the run-time parameter set,
    /// [`Plan::parameter_layout`]), the road (run-time data) and the integrator settings,
    /// nor the C initialiser's first guesses (settle tolerance scale, wheel design heights)
    /// and the event thresholds. A module whose structure fingerprint equals a model's runs
    /// that model from its parameter values (`vdyn sim`).
    pub fn structure_fingerprint(&self) -> u64 {
        let folded: std::collections::BTreeSet<usize> = self.folded_values().into_iter().collect();
        let mut k = 0;
        let mut structure = Plan {
            source: String::new(),
            road: None,
            dt: 0.0,
            max_iterations: 0,
            tolerance: 0.0,
            max_halvings: 0,
            ..self.clone()
        };
        for f in &mut structure.parameters {
            for v in &mut f.values {
                // 0: folded; 1: a number read at run time
                *v = if folded.contains(&k) { 0.0 } else { 1.0 };
                k += 1;
            }
        }
        for t in &mut structure.tables {
            for axis in &mut t.axes {
                axis.1 = 0.0;
                axis.2 = 0.0;
            }
            let n = t.coefficients.len();
            t.coefficients = vec![n as f64];
        }
        for t in &mut structure.tyres {
            t.offset = [0.0; 3];
            t.spin_axis = [0.0; 3];
        }
        for (file, original) in structure.tyre_files.iter_mut().zip(&self.tyre_files) {
            // what of a property file is structure: its version (the equations), its text
            // keys and table sections; its numbers are parameter values
            let params = vdyn_formulation::tyre::TyreParams::from_str(
                &original.text,
                std::path::Path::new(&original.name),
            );
            // the name only names the file in errors
            file.name = String::new();
            file.text = match params {
                Ok(p) => format!("{:?} {:?} {:?} {:?}", p.version, p.fittyp, p.text, p.tables),
                Err(e) => format!("unreadable: {e}"),
            };
        }
        if let Some(vehicle) = &mut structure.vehicle {
            vehicle.weight = 0.0;
            vehicle.events.limits = Default::default();
            for w in &mut vehicle.wheels {
                w.design_height = 0.0;
            }
        }
        hash(&format!(
            "vdyn-gen {} structure\n{structure:?}",
            env!("CARGO_PKG_VERSION")
        ))
    }

    /// 64-bit FNV-1a hash of everything the printed module is made of: vdyn-gen's version
    /// and the whole plan (kernels, parameters, tables' coefficients, tyre file texts, road,
    /// settings) except [`Plan::source`], the path as given on the command line. Printed in
    /// the module's header so that `vdyn sim` can tell a stale module from a fresh one by
    /// lowering the model (no printing: ~0.1 s on the truck instead of ~1 s); the freshness
    /// test still compares whole texts.
    pub fn fingerprint(&self) -> u64 {
        let mut unnamed = Plan {
            source: String::new(),
            ..self.clone()
        };
        // the road file counts by its contents (length, digest), not where it lies
        if let Some(file) = unnamed.road.as_mut().and_then(|r| r.file.as_mut()) {
            file.path = std::path::PathBuf::new();
        }
        // `{:?}` prints every f64 so that it reads back exactly: equal text, equal plan.
        hash(&format!(
            "vdyn-gen {}\n{unnamed:?}",
            env!("CARGO_PKG_VERSION")
        ))
    }
}

/// 64-bit FNV-1a of `text`.
fn hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Everything a printer needs to write one model's module.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub model: String,
    /// The YAML file the plan came from, as given on the command line (for the header).
    pub source: String,
    pub nq: usize,
    pub ni: usize,
    pub coordinates: Vec<IndexConstant>,
    pub inputs: Vec<IndexConstant>,
    /// The model file's body names, in body order (the `mass` and `inertia` parameters' order;
    /// for the run-time check of masses and inertias set through the API).
    pub bodies: Vec<String>,
    /// Channels of the [`KernelKind::Outputs`] kernel, in `Store::Output` order (empty when
    /// the model is not a vehicle and has no such kernel).
    pub outputs: Vec<OutputChannel>,
    pub parameters: Vec<ParameterField>,
    pub tables: Vec<PlanTable>,
    pub tyres: Vec<PlanTyre>,
    pub tyre_files: Vec<TyreFile>,
    /// `Some` when the model has tyres.
    pub road: Option<PlanRoad>,
    /// In call order: `precompute` (kind [`KernelKind::Precompute`]), `evaluate`,
    /// `tangent_solve`; then `outputs` (a vehicle) and the [`KernelKind::Stage`] kernels
    /// `mass_matrix`, `generalized_forces`, `tangent_matrices` (not called by the step).
    pub kernels: Vec<Kernel>,
    /// Length of the precomputed array (the stores of the precompute kernel; 0 when nothing
    /// depends on parameters only: printers still declare the array, with length 0).
    pub precomputed: usize,
    /// Integrator settings of the model file (the defaults of the generated step).
    pub dt: f64,
    pub max_iterations: usize,
    pub tolerance: f64,
    /// Step recovery: halvings of a failed step (DESIGN §5).
    pub max_halvings: usize,
    /// Structural non-zeros of `M`, `K`, `C` (row, column) the kernels write.
    pub mass_pattern: Vec<(usize, usize)>,
    /// `Some` for a vehicle (a free chassis with tyres).
    pub vehicle: Option<PlanVehicle>,
}
