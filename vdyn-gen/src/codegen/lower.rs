//! Lowering: a driver that runs the formulation of vdyn-formulation (`joint`, `kinematics`,
//! `mass_matrix`, `forces`, `tyre_force::project_tyre`, written once over the scalar) with the
//! traced scalar [`Sym`] and a tracing [`Context`](vdyn_formulation::context::Context) (parameter
//! loads, table and tyre calls), so that the plan computes what the generic solver computes,
//! touching only the structural non-zeros (DESIGN §3–5).

use std::collections::BTreeMap;

use vdyn_formulation::model::{ForceKind, JointKind, Model, SignalMap, TyreElement};
use vdyn_formulation::road::config::RoadConfig;
use vdyn_formulation::tyre::TyreParams;
use vdyn_formulation::tyre_force::file_side;

use super::parameters::{identifier, FieldId, Parameters};
use super::plan::{
    Kernel, KernelKind, Load, Op, PlanRoad, PlanRoadFile, PlanTyre, Store, TyreFile, ValueId,
    TYRE_ARGUMENTS,
};
use super::tracer::{stage, trace_stages, Sym, TableCall, TyreCall};
use super::CodegenError;
use vdyn_formulation::context::{Context, ForceConstant, TableOutputs};
use vdyn_formulation::forces::{force_element, project_tyre, Accumulator, ForceWork, TyreResult};
use vdyn_formulation::kinematics::{forward_kinematics, BodyKinematics, JointKinematics};
use vdyn_formulation::mass_matrix::{body_mass_and_forces, composite_and_project};
use vdyn_formulation::signal::{signal, Sample};
use vdyn_formulation::spatial::{Mat6, Vec3, Vec6};

/// The formulation's algebra over traced scalars.
pub(super) type V6 = Vec6<Sym>;
pub(super) type M6 = Mat6<Sym>;
/// Per body and joint after the traced forward pass.
pub(super) type BodyState = BodyKinematics<Sym>;
pub(super) type JointState = JointKinematics<Sym>;

/// The formulation's context over traced scalars: the model's numbers are loads from the
/// parameter struct (a structural zero stays a constant), its tables calls into the runtime.
pub(super) struct Traced<'a> {
    p: &'a Parameters,
    mp: &'a ModelParameters,
}

impl TableOutputs<Sym> for TableCall {
    fn value(&self, output: usize) -> Sym {
        TableCall::value(self, output)
    }

    fn d(&self, output: usize, i: usize) -> Sym {
        TableCall::d(self, output, i)
    }

    fn dd(&self, output: usize, i: usize, j: usize) -> Sym {
        TableCall::dd(self, output, i, j)
    }
}

/// A table registered for every macro-joint, table law and table map (`register_parameters`).
fn registered_table(table: Option<usize>) -> usize {
    table.expect("register_parameters registers a table for every element with a table")
}

impl Context<Sym> for Traced<'_> {
    type Table = TableCall;

    fn input(&self, input: usize, order: u8) -> Sym {
        Sym::load(Load::Input { input, order })
    }

    fn gravity(&self, k: usize) -> Sym {
        self.p.get(self.mp.gravity, k)
    }

    fn mass(&self, body: usize) -> Sym {
        self.p.get(self.mp.mass, body)
    }

    fn com(&self, body: usize, k: usize) -> Sym {
        self.p.get(self.mp.com, 3 * body + k)
    }

    fn inertia(&self, body: usize, r: usize, c: usize) -> Sym {
        self.p.get(self.mp.inertia, 9 * body + 3 * r + c)
    }

    fn joint_origin(&self, joint: usize, k: usize) -> Sym {
        self.p.get(self.mp.joint_origin, 3 * joint + k)
    }

    fn signal_gain(&self, signal: usize) -> Sym {
        self.mp.signal_gain[signal]
            .map(|f| self.p.get(f, 0))
            .unwrap_or_else(Sym::zero)
    }

    fn force_constant(&self, force: usize, constant: ForceConstant) -> Sym {
        match self.mp.force[force].get(constant.key()) {
            Some(&f) => self.p.get(f, 0),
            None => Sym::zero(),
        }
    }

    fn joint_table(&self, joint: usize, x: &[Sym]) -> TableCall {
        TableCall::new(registered_table(self.mp.joint_table[joint]), x)
    }

    fn signal_table(&self, signal: usize, x: Sym) -> TableCall {
        TableCall::new(registered_table(self.mp.signal_table[signal]), &[x])
    }

    fn force_table(&self, force: usize, x: Sym) -> TableCall {
        TableCall::new(registered_table(self.mp.force_table[force]), &[x])
    }

    fn stage(&self, category: &str, item: &str) {
        stage(format!("{category} | {item}"));
    }
}

/// The parameter fields the lowering reads, registered once per model.
struct ModelParameters {
    gravity: FieldId,
    mass: FieldId,
    com: FieldId,
    inertia: FieldId,
    joint_origin: FieldId,
    /// Per force element: its scalar constants by name.
    force: Vec<BTreeMap<&'static str, FieldId>>,
    /// Per signal with a gain map.
    signal_gain: Vec<Option<FieldId>>,
    /// Index into `Parameters::tables` per joint, force element and signal that has one.
    joint_table: Vec<Option<usize>>,
    force_table: Vec<Option<usize>>,
    signal_table: Vec<Option<usize>>,
}

fn register_parameters(model: &Model, p: &mut Parameters) -> ModelParameters {
    let g = model.gravity;
    let gravity = p.add(
        "gravity",
        "Gravity (m/s², global).",
        &[3],
        vec![g.x, g.y, g.z],
    );
    let nb = model.bodies.len();
    let mass = p.add(
        "mass",
        "Body masses (kg), model body order.",
        &[nb],
        model.bodies.iter().map(|b| b.mass).collect(),
    );
    let com = p.add(
        "com",
        "Centres of mass in the body frames (m).",
        &[nb, 3],
        model
            .bodies
            .iter()
            .flat_map(|b| [b.com.x, b.com.y, b.com.z])
            .collect(),
    );
    let inertia = p.add(
        "inertia",
        "Inertia tensors about the COMs, body axes (kg m²), row-major 3×3.",
        &[nb, 9],
        model
            .bodies
            .iter()
            .flat_map(|b| {
                let j = &b.inertia;
                [
                    j[(0, 0)],
                    j[(0, 1)],
                    j[(0, 2)],
                    j[(1, 0)],
                    j[(1, 1)],
                    j[(1, 2)],
                    j[(2, 0)],
                    j[(2, 1)],
                    j[(2, 2)],
                ]
            })
            .collect(),
    );
    let joint_origin = p.add(
        "joint_origin",
        "Origins of the revolute and prismatic joints in their parent frames (m); zero for \
         other kinds.",
        &[model.joints.len(), 3],
        model
            .joints
            .iter()
            .flat_map(|j| match &j.kind {
                JointKind::Revolute { origin, .. } | JointKind::Prismatic { origin, .. } => {
                    [origin.x, origin.y, origin.z]
                }
                _ => [0.0; 3],
            })
            .collect(),
    );
    let mut force = Vec::new();
    for f in &model.forces {
        let mut fields = BTreeMap::new();
        let base = identifier(&f.name);
        let mut scalar = |p: &mut Parameters, key: &'static str, doc: &str, v: f64| {
            fields.insert(key, p.add(&format!("{base}_{key}"), doc, &[], vec![v]));
        };
        // the element's one list of constants (its formulation file's `constants`)
        f.kind
            .constants(&mut |c| scalar(p, c.constant.key(), c.doc, c.value));
        force.push(fields);
    }
    let signal_gain = model
        .signals
        .iter()
        .map(|s| match &s.map {
            SignalMap::Gain(g) => Some(p.add(
                &format!("{}_gain", identifier(&s.name)),
                "Gain of the signal map (signal per unit input).",
                &[],
                vec![*g],
            )),
            SignalMap::Table(_) => None,
        })
        .collect();
    let joint_table = model
        .joints
        .iter()
        .map(|j| match &j.kind {
            JointKind::Macro(m) => Some(p.add_table(
                &format!("{}_table", identifier(&j.name)),
                &j.name,
                "Macro-joint table: child frame origin and Cardan angles (seed §II-D).",
                &m.table,
            )),
            _ => None,
        })
        .collect();
    let force_table = model
        .forces
        .iter()
        .map(|f| {
            f.kind.law_table().map(|t| {
                p.add_table(
                    &format!("{}_table", identifier(&f.name)),
                    &f.name,
                    "Force law table.",
                    t,
                )
            })
        })
        .collect();
    let signal_table = model
        .signals
        .iter()
        .map(|s| match &s.map {
            SignalMap::Table(t) => Some(p.add_table(
                &format!("{}_table", identifier(&s.name)),
                &s.name,
                "Signal map table (signal against its input).",
                t,
            )),
            SignalMap::Gain(_) => None,
        })
        .collect();
    ModelParameters {
        joint_table,
        force_table,
        signal_table,
        gravity,
        mass,
        com,
        inertia,
        joint_origin,
        force,
        signal_gain,
    }
}

/// Everything one evaluation accumulates, by coordinate pair.
struct Accumulated {
    forces: Vec<Sym>,
    stiffness: BTreeMap<(usize, usize), Sym>,
    damping: BTreeMap<(usize, usize), Sym>,
}

/// The plan's sparse `Q`, `K`, `C` as the force elements' accumulator: an entry exists once
/// an element adds to it.
impl Accumulator<Sym> for Accumulated {
    fn force(&mut self, i: usize) -> &mut Sym {
        &mut self.forces[i]
    }

    fn stiffness(&mut self, r: usize, c: usize) -> &mut Sym {
        self.stiffness.entry((r, c)).or_insert_with(Sym::zero)
    }

    fn damping(&mut self, r: usize, c: usize) -> &mut Sym {
        self.damping.entry((r, c)).or_insert_with(Sym::zero)
    }
}

/// The parameter fields and tyres of a model, registered once for all its kernels.
pub struct Registered {
    parameters: ModelParameters,
    /// The index in `Parameters::tyres` per force element that is a tyre.
    tyre_of_force: Vec<Option<usize>>,
}

impl Registered {
    pub(super) fn tyre_of_force(&self, force: usize) -> Option<usize> {
        self.tyre_of_force.get(force).copied().flatten()
    }

    /// The formulation's context over traced scalars, reading the parameter struct `p`.
    pub(super) fn context<'a>(&'a self, p: &'a Parameters) -> Traced<'a> {
        Traced {
            p,
            mp: &self.parameters,
        }
    }
}

/// Registers every parameter field, table and tyre the kernels of `model` read.
pub fn register(model: &Model, parameters: &mut Parameters) -> Result<Registered, CodegenError> {
    let tyre_of_force = register_tyres(model, parameters)?;
    Ok(Registered {
        parameters: register_parameters(model, parameters),
        tyre_of_force,
    })
}

/// The traced state after the forward pass: `q` (cyclic coordinates at zero), `q̇` and every
/// body's kinematics (runtime `Data` after `forward_kinematics`). Call inside [`trace`].
pub(super) struct ForwardPass {
    pub q: Vec<Sym>,
    pub qd: Vec<Sym>,
    pub bodies: Vec<BodyState>,
    pub joints: Vec<JointState>,
}

pub(super) fn forward_pass(
    model: &Model,
    cyclic: &[usize],
    p: &Parameters,
    registered: &Registered,
) -> ForwardPass {
    let ctx = Traced {
        p,
        mp: &registered.parameters,
    };
    let nq = model.nq();
    let q: Vec<Sym> = (0..nq)
        .map(|i| {
            if cyclic.contains(&i) {
                Sym::zero()
            } else {
                Sym::load(Load::Coordinate(i))
            }
        })
        .collect();
    let qd: Vec<Sym> = (0..nq).map(|i| Sym::load(Load::Rate(i))).collect();
    stage("signals | all");
    let signals: Vec<Sample<Sym>> = (0..model.signals.len())
        .map(|k| signal(&ctx, model, k))
        .collect();
    let mut bodies = vec![BodyState::ground(); model.bodies.len()];
    let mut joints = vec![JointState::new(); model.joints.len()];
    forward_kinematics(model, &ctx, &q, &qd, &signals, &mut bodies, &mut joints);
    ForwardPass {
        q,
        qd,
        bodies,
        joints,
    }
}

/// `M` (its non-zero entries, both triangles) and `Q` (gravity and velocity terms) by the
/// formulation's backward pass (`vdyn_formulation::mass_matrix`, seed eqs. 5–8), traced.
fn mass_and_forces(
    model: &Model,
    ctx: &Traced,
    bodies: &[BodyState],
    joints: &[JointState],
) -> (BTreeMap<(usize, usize), Sym>, Vec<Sym>) {
    let nb = model.bodies.len();
    let mut composite_mass = vec![M6::zeros(); nb];
    let mut composite_force = vec![V6::zeros(); nb];
    body_mass_and_forces(
        model,
        ctx,
        bodies,
        &mut composite_mass,
        &mut composite_force,
    );
    let mut mass = BTreeMap::new();
    let mut forces = vec![Sym::zero(); model.nq()];
    composite_and_project(
        model,
        ctx,
        joints,
        &mut composite_mass,
        &mut composite_force,
        &mut forces,
        |r, c, v| {
            // overwrites like the generic solver's assignment; a structural zero is no entry
            if v.is_zero() {
                mass.remove(&(r, c));
                mass.remove(&(c, r));
            } else {
                mass.insert((r, c), v);
                mass.insert((c, r), v);
            }
        },
    );
    (mass, forces)
}

/// Traces `M`, `Q`, `K`, `C` at `q, q̇` and the inputs (runtime `evaluate::evaluate`).
/// Cyclic coordinates (`cyclic`, DESIGN §4) are traced at zero: their value appears in no
/// result, so their rotations fold to the identity and nothing is computed from them.
pub fn evaluate_kernel(
    model: &Model,
    cyclic: &[usize],
    p: &Parameters,
    registered: &Registered,
) -> Result<Kernel, CodegenError> {
    let traced = trace_evaluate(model, cyclic, p, registered)?;
    Ok(compact_staged(
        "evaluate",
        KernelKind::Evaluate,
        "`M`, `Q`, `K`, `C` at `q, q̇` and the inputs (the generic solver's `evaluate`): \
         forward kinematics in a fixed body order, body mass matrices and forces, composites \
         leaves-first, projection, force elements. Writes only the structural non-zeros.",
        traced.instructions,
        &traced.stages,
        traced.stores,
    ))
}

/// The evaluate kernel as traced, before dead-code elimination: its instructions, the
/// stages of the lowering that created them (`"category | item"`, [`stage`]) and its stores.
pub struct TracedEvaluate {
    pub instructions: Vec<Op>,
    pub stages: Vec<(String, usize)>,
    pub stores: Vec<(Store, Sym)>,
}

/// Traces the evaluate kernel (see [`evaluate_kernel`]) with its stages marked.
pub fn trace_evaluate(
    model: &Model,
    cyclic: &[usize],
    p: &Parameters,
    registered: &Registered,
) -> Result<TracedEvaluate, CodegenError> {
    let mp = &registered.parameters;
    let tyre_of_force = &registered.tyre_of_force;
    let nq = model.nq();
    let (instructions, stages, stores) =
        trace_stages(|| -> Result<Vec<(Store, Sym)>, CodegenError> {
            let ForwardPass {
                q,
                qd,
                bodies,
                joints,
            } = forward_pass(model, cyclic, p, registered);
            let ctx = Traced { p, mp };
            let (mass, mut forces) = mass_and_forces(model, &ctx, &bodies, &joints);
            let mut acc = Accumulated {
                forces: std::mem::take(&mut forces),
                stiffness: BTreeMap::new(),
                damping: BTreeMap::new(),
            };
            let mut work = ForceWork::new(nq);
            for (index, force) in model.forces.iter().enumerate() {
                stage(format!("force element Q | {}", force.name));
                force_element(
                    model, &ctx, index, &bodies, &joints, &q, &qd, &mut work, &mut acc,
                )
                .map_err(|e| CodegenError::Unsupported(e.to_string()))?;
                if let (ForceKind::Tyre(t), Some(tyre)) = (&force.kind, tyre_of_force[index]) {
                    add_tyre_element(
                        model,
                        &ctx,
                        &force.name,
                        t,
                        tyre,
                        &bodies,
                        &joints,
                        &qd,
                        &mut acc,
                    );
                }
            }
            stage("stores | all");
            let mut stores = Vec::new();
            for r in 0..nq {
                for c in 0..nq {
                    if let Some(v) = mass.get(&(r, c)) {
                        stores.push((Store::Mass(r, c), *v));
                    }
                }
            }
            for (r, v) in acc.forces.iter().enumerate() {
                stores.push((Store::Force(r), *v));
            }
            for (&(r, c), v) in &acc.stiffness {
                stores.push((Store::Stiffness(r, c), *v));
            }
            for (&(r, c), v) in &acc.damping {
                stores.push((Store::Damping(r, c), *v));
            }
            Ok(stores)
        });
    Ok(TracedEvaluate {
        instructions,
        stages,
        stores: stores?,
    })
}

/// Registers the tyre elements (their `.tir` text embedded, parsed here once to decide the
/// mirror image as `Data::new` does; contact method and slip relaxation passed to the runtime
/// call) and the road (every kind, built here once so a bad road fails at generation);
/// returns the tyre index per force element. Refuses a spin joint that is not revolute.
fn register_tyres(
    model: &Model,
    parameters: &mut Parameters,
) -> Result<Vec<Option<usize>>, CodegenError> {
    let mut of_force = vec![None; model.forces.len()];
    let mut relaxed = 0;
    for (index, force) in model.forces.iter().enumerate() {
        let ForceKind::Tyre(t) = &force.kind else {
            continue;
        };
        let unsupported = |what: &str| {
            CodegenError::Unsupported(format!("tyre `{}`: {what} is not emitted yet", force.name))
        };
        let spin_axis = match &model.joints[t.spin_joint].kind {
            JointKind::Revolute { axis, .. } => *axis,
            _ => return Err(unsupported("a spin joint that is not revolute")),
        };
        let bytes = std::fs::read(&t.tir).map_err(|e| {
            CodegenError::Tyre(format!(
                "tyre `{}`: cannot read {}: {e}",
                force.name,
                t.tir.display()
            ))
        })?;
        // as `TirDocument::read`: Latin-1 bytes of comments are replaced
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let name = t
            .tir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let params = TyreParams::from_str(&text, std::path::Path::new(&name))
            .map_err(|e| CodegenError::Tyre(format!("tyre `{}`: {e}", force.name)))?;
        let file = match parameters.tyre_files.iter().position(|f| f.text == text) {
            Some(i) => i,
            None => {
                parameters.tyre_files.push(TyreFile { name, text });
                parameters.tyre_files.len() - 1
            }
        };
        of_force[index] = Some(parameters.tyres.len());
        parameters.tyres.push(PlanTyre {
            name: identifier(&force.name),
            doc: format!("Magic Formula of tyre `{}`.", force.name),
            file,
            mirror: file_side(&params) != t.side,
            use_mode: t.use_mode.code(),
            contact: t.contact,
            offset: [t.offset.x, t.offset.y, t.offset.z],
            spin_axis: [spin_axis.x, spin_axis.y, spin_axis.z],
            relaxation: t.relaxation.then_some(relaxed),
        });
        relaxed += usize::from(t.relaxation);
    }
    if !parameters.tyres.is_empty() {
        parameters.road = Some(plan_road(&model.road)?);
    }
    Ok(of_force)
}

/// The model's road for the plan: built once from its file's bytes as the generated module
/// will build it (`road::build_embedded`), so a bad road fails here, not at `Default`.
fn plan_road(config: &RoadConfig) -> Result<PlanRoad, CodegenError> {
    let road_error = |e: &dyn std::fmt::Display| CodegenError::Road(format!("road: {e}"));
    let Some(path) = vdyn_formulation::road::road_file(config) else {
        vdyn_formulation::road::build(config).map_err(|e| road_error(&e))?;
        return Ok(PlanRoad {
            config: config.clone(),
            file: None,
        });
    };
    let bytes = std::fs::read(path)
        .map_err(|e| road_error(&format_args!("cannot read {}: {e}", path.display())))?;
    // the module's road names its file, not where it lay when generated
    let name = std::path::PathBuf::from(path.file_name().unwrap_or_default());
    let mut embedded = config.clone();
    match &mut embedded {
        RoadConfig::HeightGrid { path, .. } | RoadConfig::Crg { path, .. } => *path = name,
        RoadConfig::Mesh { obj, .. } => *obj = name,
        _ => {}
    }
    vdyn_formulation::road::build_embedded(&embedded, &bytes).map_err(|e| road_error(&e))?;
    Ok(PlanRoad {
        config: embedded,
        file: Some(PlanRoadFile {
            path: path.to_path_buf(),
            len: bytes.len(),
            digest: fnv1a(&bytes),
        }),
    })
}

/// 64-bit FNV-1a of `bytes` (the road file's part of the plan fingerprint).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The runtime tyre call of tyre `tyre` (element `element`) at the traced wheel state.
pub(super) fn wheel_tyre_call(
    model: &Model,
    element: &TyreElement,
    tyre: usize,
    bodies: &[BodyState],
    qd: &[Sym],
) -> TyreCall {
    let wheel = &bodies[element.wheel];
    let rotation = wheel.rotation.0;
    let (position, s, omega) = (
        wheel.position.0,
        wheel.velocity.top().0,
        wheel.angular_velocity().0,
    );
    let spin_rate = qd[model.joints[element.spin_joint].first_coordinate];
    let mut arguments = [Sym::zero(); TYRE_ARGUMENTS];
    for r in 0..3 {
        for c in 0..3 {
            arguments[3 * r + c] = rotation[r][c];
        }
        arguments[9 + r] = position[r];
        arguments[12 + r] = s[r];
        arguments[15 + r] = omega[r];
    }
    arguments[18] = spin_rate;
    TyreCall::new(tyre, arguments)
}

/// What the formulation reads of a runtime tyre call (`tyre_force::tyre_call`'s outputs: force,
/// moment, contact point, normal, x and y axes, all global, then `k_z, c_z, c_x, c_y`).
pub(super) fn tyre_result(call: &TyreCall) -> TyreResult<Sym> {
    let v3 = |first: u8| {
        Vec3([
            call.output(first),
            call.output(first + 1),
            call.output(first + 2),
        ])
    };
    TyreResult {
        force: v3(0),
        moment: v3(3),
        point: v3(6),
        normal: v3(9),
        x: v3(12),
        y: v3(15),
        kz: call.output(18),
        cz: call.output(19),
        cx: call.output(20),
        cy: call.output(21),
    }
}

/// The tyre element: the wheel's kinematics into the runtime call (the Magic Formula stays
/// an opaque call), then the formulation's projection (`forces::project_tyre`).
#[allow(clippy::too_many_arguments)]
fn add_tyre_element(
    model: &Model,
    ctx: &Traced,
    name: &str,
    element: &TyreElement,
    tyre: usize,
    bodies: &[BodyState],
    joints: &[JointState],
    qd: &[Sym],
    acc: &mut Accumulated,
) {
    stage(format!("tyre: arguments | {}", name));
    let call = wheel_tyre_call(model, element, tyre, bodies, qd);
    stage(format!("tyre: Q projection | {}", name));
    let result = tyre_result(&call);
    let mut path = Vec::new();
    project_tyre(
        model,
        ctx,
        name,
        element.wheel,
        joints,
        &result,
        &mut path,
        acc,
    );
}

/// Drops instructions no store needs and renumbers the rest (dead code of the traced
/// equations: products with structural zeros already vanished, but partial results may not
/// reach any output).
pub(super) fn compact(
    name: &str,
    kind: KernelKind,
    doc: &str,
    instructions: Vec<Op>,
    stores: Vec<(Store, Sym)>,
) -> Kernel {
    compact_staged(name, kind, doc, instructions, &[], stores)
}

/// [`compact`], carrying the stage marks `(name, first instruction)` of `instructions` over to
/// the kept instructions ([`Kernel::stages`], the printers' comments).
pub(super) fn compact_staged(
    name: &str,
    kind: KernelKind,
    doc: &str,
    instructions: Vec<Op>,
    stages: &[(String, usize)],
    stores: Vec<(Store, Sym)>,
) -> Kernel {
    let mut live = vec![false; instructions.len()];
    for (_, v) in &stores {
        live[v.0 as usize] = true;
    }
    for i in (0..instructions.len()).rev() {
        if !live[i] {
            continue;
        }
        for o in operands(&instructions[i]) {
            live[o as usize] = true;
        }
    }
    let mut renumber = vec![0 as ValueId; instructions.len()];
    let mut kept = Vec::new();
    for (i, op) in instructions.iter().enumerate() {
        if !live[i] {
            continue;
        }
        renumber[i] = kept.len() as ValueId;
        let r = |v: ValueId| renumber[v as usize];
        kept.push(match *op {
            Op::Add(a, b) => Op::Add(r(a), r(b)),
            Op::Sub(a, b) => Op::Sub(r(a), r(b)),
            Op::Mul(a, b) => Op::Mul(r(a), r(b)),
            Op::Div(a, b) => Op::Div(r(a), r(b)),
            Op::Atan2(a, b) => Op::Atan2(r(a), r(b)),
            Op::Neg(a) => Op::Neg(r(a)),
            Op::Sin(a) => Op::Sin(r(a)),
            Op::Cos(a) => Op::Cos(r(a)),
            Op::Sqrt(a) => Op::Sqrt(r(a)),
            Op::Tan(a) => Op::Tan(r(a)),
            Op::Atan(a) => Op::Atan(r(a)),
            Op::Exp(a) => Op::Exp(r(a)),
            Op::Ln(a) => Op::Ln(r(a)),
            Op::Abs(a) => Op::Abs(r(a)),
            Op::Powf(a, b) => Op::Powf(r(a), r(b)),
            Op::SelectPositive(c, a, b) => Op::SelectPositive(r(c), r(a), r(b)),
            Op::TableCall {
                table,
                arguments,
                parts,
            } => Op::TableCall {
                table,
                arguments: arguments.map(r),
                parts,
            },
            Op::TableOutput { call, output, part } => Op::TableOutput {
                call: r(call),
                output,
                part,
            },
            Op::TyreCall { tyre, arguments } => Op::TyreCall {
                tyre,
                arguments: arguments.map(r),
            },
            Op::TyreOutput { call, output } => Op::TyreOutput {
                call: r(call),
                output,
            },
            other => other,
        });
    }
    Kernel {
        name: name.to_string(),
        kind,
        doc: doc.to_string(),
        instructions: kept,
        stores: stores
            .into_iter()
            .map(|(s, v)| (s, renumber[v.0 as usize]))
            .collect(),
        stages: super::plan::carry_stages(stages.iter().map(|(n, s)| (n.as_str(), *s)), &live),
    }
}

/// The operands of an instruction.
pub fn operands(op: &Op) -> Vec<ValueId> {
    match *op {
        Op::Constant(_) | Op::Load(_) => vec![],
        Op::Add(a, b)
        | Op::Sub(a, b)
        | Op::Mul(a, b)
        | Op::Div(a, b)
        | Op::Atan2(a, b)
        | Op::Powf(a, b) => vec![a, b],
        Op::Neg(a)
        | Op::Sin(a)
        | Op::Cos(a)
        | Op::Sqrt(a)
        | Op::Tan(a)
        | Op::Atan(a)
        | Op::Exp(a)
        | Op::Ln(a)
        | Op::Abs(a) => vec![a],
        Op::SelectPositive(c, a, b) => vec![c, a, b],
        Op::TableCall { arguments, .. } => arguments.to_vec(),
        Op::TableOutput { call, .. } | Op::TyreOutput { call, .. } => vec![call],
        Op::TyreCall { arguments, .. } => arguments.to_vec(),
    }
}
