//! Lowering: the semi-recursive equations of the reference solver (vdyn-runtime's `joint`,
//! `kinematics`, `mass_matrix`, `forces`) written once more over traced scalars, one to one and
//! in the same order, so that the plan computes what the generic solver computes, touching only
//! the structural non-zeros (DESIGN §3–5).

use std::collections::BTreeMap;

use nalgebra::Matrix3;
use vdyn_runtime::model::{BodyPoint, ForceKind, JointKind, Law, Model, SignalMap, TyreElement};
use vdyn_runtime::road::config::RoadConfig;
use vdyn_runtime::tyre::TyreParams;
use vdyn_runtime::tyre_force::file_side;

use super::parameters::{identifier, FieldId, Parameters};
use super::plan::{
    Kernel, KernelKind, Load, Op, PlanRoad, PlanRoadFile, PlanTyre, Store, TyreFile, ValueId,
    TYRE_ARGUMENTS,
};
use super::tracer::{stage, trace_stages, Sym, TableCall, TyreCall};
use super::CodegenError;
use vdyn_runtime::spatial::{Mat3, Mat6, Vec3, Vec6};

/// The formulation's algebra over traced scalars.
pub(super) type V3 = Vec3<Sym>;
pub(super) type M3 = Mat3<Sym>;
pub(super) type V6 = Vec6<Sym>;
pub(super) type M6 = Mat6<Sym>;

/// The kinematic map of one joint (runtime `joint::JointMap`), traced.
struct JointMap {
    position: V3,
    rotation: M3,
    position_partials: Vec<V3>,
    angular_partials: Vec<V3>,
    position_partials_rate: Vec<V3>,
    angular_partials_rate: Vec<V3>,
    position_signal_partial: V3,
    angular_signal_partial: V3,
    position_signal_partial_rate: V3,
    angular_signal_partial_rate: V3,
}

impl JointMap {
    fn new(n: usize) -> JointMap {
        JointMap {
            position: V3::zeros(),
            rotation: M3::identity(),
            position_partials: vec![V3::zeros(); n],
            angular_partials: vec![V3::zeros(); n],
            position_partials_rate: vec![V3::zeros(); n],
            angular_partials_rate: vec![V3::zeros(); n],
            position_signal_partial: V3::zeros(),
            angular_signal_partial: V3::zeros(),
            position_signal_partial_rate: V3::zeros(),
            angular_signal_partial_rate: V3::zeros(),
        }
    }
}

/// A signal sample `δ, δ̇, δ̈`.
#[derive(Clone, Copy)]
struct Sample {
    /// `δ`: the table argument of rheonomic macro-joints (lowered with the tables).
    #[allow(dead_code)]
    value: Sym,
    rate: Sym,
    accel: Sym,
}

/// Per body after the forward pass (runtime `data::BodyState`).
#[derive(Clone, Copy)]
pub(super) struct BodyState {
    pub position: V3,
    pub rotation: M3,
    pub com: V3,
    pub velocity: V6,
    pub bias_acceleration: V6,
    pub inertia: M3,
}

impl BodyState {
    fn ground() -> BodyState {
        BodyState {
            position: V3::zeros(),
            rotation: M3::identity(),
            com: V3::zeros(),
            velocity: V6::zeros(),
            bias_acceleration: V6::zeros(),
            inertia: M3::zeros(),
        }
    }

    pub fn angular_velocity(&self) -> V3 {
        self.velocity.bottom()
    }

    pub fn point_position(&self, local: &V3) -> V3 {
        self.position.add(&self.rotation.mul_vec(local))
    }

    pub fn velocity_at(&self, r: &V3) -> V3 {
        self.velocity.top().add(&self.angular_velocity().cross(r))
    }
}

fn rot_x(a: Sym) -> M3 {
    let (s, c) = (a.sin(), a.cos());
    let (z, o) = (Sym::zero(), Sym::one());
    M3::from_rows([[o, z, z], [z, c, -s], [z, s, c]])
}

fn rot_y(a: Sym) -> M3 {
    let (s, c) = (a.sin(), a.cos());
    let (z, o) = (Sym::zero(), Sym::one());
    M3::from_rows([[c, z, s], [z, o, z], [-s, z, c]])
}

pub(super) fn rot_z(a: Sym) -> M3 {
    let (s, c) = (a.sin(), a.cos());
    let (z, o) = (Sym::zero(), Sym::one());
    M3::from_rows([[c, -s, z], [s, c, z], [z, z, o]])
}

/// Seed eq. 27.
fn cardan_rate_matrix(theta: &V3) -> M3 {
    let (sa, ca) = (theta.0[0].sin(), theta.0[0].cos());
    let (sb, cb) = (theta.0[1].sin(), theta.0[1].cos());
    let (z, o) = (Sym::zero(), Sym::one());
    M3::from_rows([[o, z, sb], [z, ca, -sa * cb], [z, sa, ca * cb]])
}

fn cardan_rate_matrix_derivative(theta: &V3, theta_dot: &V3) -> M3 {
    let (sa, ca) = (theta.0[0].sin(), theta.0[0].cos());
    let (sb, cb) = (theta.0[1].sin(), theta.0[1].cos());
    let (ad, bd) = (theta_dot.0[0], theta_dot.0[1]);
    let z = Sym::zero();
    M3::from_rows([
        [z, z, cb * bd],
        [z, -sa * ad, -ca * cb * ad + sa * sb * bd],
        [z, ca * ad, -sa * cb * ad - ca * sb * bd],
    ])
}

fn constant_vector(v: &nalgebra::Vector3<f64>) -> V3 {
    V3::constant([v.x, v.y, v.z])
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
        match &f.kind {
            ForceKind::CoordinateSpring {
                motion_ratio, law, ..
            }
            | ForceKind::CoordinateDamper {
                motion_ratio, law, ..
            } => {
                scalar(
                    p,
                    "motion_ratio",
                    "Motion ratio of the element.",
                    *motion_ratio,
                );
                if let Law::Linear { slope, offset } = law {
                    scalar(p, "slope", "Slope of the linear law (N/m, N s/m).", *slope);
                    scalar(p, "offset", "Offset of the linear law (N).", *offset);
                }
            }
            ForceKind::PointSpringDamper {
                a,
                b,
                stiffness,
                damping,
                free_length,
            } => {
                scalar(p, "stiffness", "Stiffness (N/m).", *stiffness);
                scalar(p, "damping", "Damping (N s/m).", *damping);
                scalar(p, "free_length", "Free length (m).", *free_length);
                for (keys, point) in POINT_KEYS.iter().zip([a, b]) {
                    for (k, key) in keys.iter().enumerate() {
                        scalar(
                            p,
                            key,
                            "Attachment point in its body's frame (m).",
                            point.point[k],
                        );
                    }
                }
            }
            ForceKind::Aero {
                point,
                cd,
                area,
                air_density,
                ..
            } => {
                scalar(p, "cd", "Drag coefficient.", *cd);
                scalar(p, "area", "Frontal area (m²).", *area);
                scalar(p, "air_density", "Air density (kg/m³).", *air_density);
                scalar(p, "point_x", "Point of action, body frame (m).", point.x);
                scalar(p, "point_y", "Point of action, body frame (m).", point.y);
                scalar(p, "point_z", "Point of action, body frame (m).", point.z);
            }
            ForceKind::WheelTorque { .. } | ForceKind::Tyre(_) => {}
        }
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
                "Macro-joint table: child frame origin and Cardan angles (seed §II-D).",
                &m.table,
            )),
            _ => None,
        })
        .collect();
    let force_table = model
        .forces
        .iter()
        .map(|f| match &f.kind {
            ForceKind::CoordinateSpring {
                law: Law::Table(t), ..
            }
            | ForceKind::CoordinateDamper {
                law: Law::Table(t), ..
            } => Some(p.add_table(
                &format!("{}_table", identifier(&f.name)),
                "Force law table.",
                t,
            )),
            _ => None,
        })
        .collect();
    let signal_table = model
        .signals
        .iter()
        .map(|s| match &s.map {
            SignalMap::Table(t) => Some(p.add_table(
                &format!("{}_table", identifier(&s.name)),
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

/// Parameter names of the two points of a point spring-damper.
const POINT_KEYS: [[&str; 3]; 2] = [["a_x", "a_y", "a_z"], ["b_x", "b_y", "b_z"]];

/// Everything one evaluation accumulates, by coordinate pair.
struct Accumulated {
    forces: Vec<Sym>,
    stiffness: BTreeMap<(usize, usize), Sym>,
    damping: BTreeMap<(usize, usize), Sym>,
}

impl Accumulated {
    fn add(map: &mut BTreeMap<(usize, usize), Sym>, r: usize, c: usize, v: Sym) {
        let e = map.entry((r, c)).or_insert_with(Sym::zero);
        *e = *e + v;
    }

    /// Adds `v`, the `(r, c)` entry (`r ≤ c`) of a symmetric contribution, to `(r, c)` and
    /// to its mirror `(c, r)`: the lower triangle is not computed again. When every earlier
    /// contribution was symmetric too, both sums are the same instructions (hash-consing),
    /// so `K`, `C` cost one triangle. The generic solver computes `(c, r)` with its operands
    /// swapped: equal to round-off (`(s_r k) s_c` vs `(s_c k) s_r`), not bit for bit.
    fn add_symmetric(map: &mut BTreeMap<(usize, usize), Sym>, r: usize, c: usize, v: Sym) {
        Accumulated::add(map, r, c, v);
        if r != c {
            Accumulated::add(map, c, r, v);
        }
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

    /// The gravity field of the parameter struct.
    pub(super) fn gravity(&self) -> crate::codegen::parameters::FieldId {
        self.parameters.gravity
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
    let mp = &registered.parameters;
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
    let signals: Vec<Sample> = model
        .signals
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let input = |order| {
                Sym::load(Load::Input {
                    input: s.input,
                    order,
                })
            };
            // δ = map(u), δ̇ = map' u̇, δ̈ = map'' u̇² + map' ü (runtime `signal_sample`).
            let (value, slope, curvature) = match mp.signal_table[k] {
                Some(t) => {
                    let call = TableCall::new(t, &[input(0)]);
                    (call.value(0), call.d(0, 0), call.dd(0, 0, 0))
                }
                None => {
                    let g = mp.signal_gain[k]
                        .map(|f| p.get(f, 0))
                        .unwrap_or_else(Sym::zero);
                    (g * input(0), g, Sym::zero())
                }
            };
            Sample {
                value,
                rate: slope * input(1),
                accel: curvature * input(1) * input(1) + slope * input(2),
            }
        })
        .collect();
    let (bodies, joints) = forward_kinematics(model, p, mp, &q, &qd, &signals);
    ForwardPass {
        q,
        qd,
        bodies,
        joints,
    }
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
    Ok(compact(
        "evaluate",
        KernelKind::Evaluate,
        "`M`, `Q`, `K`, `C` at `q, q̇` and the inputs (the generic solver's `evaluate`): \
         forward kinematics in a fixed body order, body mass matrices and forces, composites \
         leaves-first, projection, force elements. Writes only the structural non-zeros.",
        traced.instructions,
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
            let (mass, mut forces) = mass_and_forces(model, p, mp, &bodies, &joints);
            let mut acc = Accumulated {
                forces: std::mem::take(&mut forces),
                stiffness: BTreeMap::new(),
                damping: BTreeMap::new(),
            };
            for (index, force) in model.forces.iter().enumerate() {
                stage(format!("force element Q | {}", force.name));
                add_force_element(
                    model,
                    p,
                    mp,
                    index,
                    &force.kind,
                    &bodies,
                    &joints,
                    &q,
                    &qd,
                    &mut acc,
                );
                if let (ForceKind::Tyre(t), Some(tyre)) = (&force.kind, tyre_of_force[index]) {
                    add_tyre_element(model, &force.name, t, tyre, &bodies, &joints, &qd, &mut acc);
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
    let Some(path) = vdyn_runtime::road::road_file(config) else {
        vdyn_runtime::road::build(config).map_err(|e| road_error(&e))?;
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
    vdyn_runtime::road::build_embedded(&embedded, &bytes).map_err(|e| road_error(&e))?;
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

/// Joint `b` columns and the forward-pass results per joint.
pub(super) struct JointState {
    pub b: Vec<V6>,
}

/// Runtime `joint::joint_map` for the kinds the lowering supports.
fn joint_map(
    kind: &JointKind,
    joint: usize,
    p: &Parameters,
    mp: &ModelParameters,
    q: &[Sym],
    qd: &[Sym],
    signal: Option<Sample>,
) -> JointMap {
    let mut map = JointMap::new(kind.dofs());
    match kind {
        JointKind::Free => {
            let theta = Vec3([q[3], q[4], q[5]]);
            let theta_dot = Vec3([qd[3], qd[4], qd[5]]);
            map.position = Vec3([q[0], q[1], q[2]]);
            map.rotation = rot_x(theta.0[0])
                .mul(&rot_y(theta.0[1]))
                .mul(&rot_z(theta.0[2]));
            let g = cardan_rate_matrix(&theta);
            let g_dot = cardan_rate_matrix_derivative(&theta, &theta_dot);
            for k in 0..3 {
                let mut e = V3::zeros();
                e.0[k] = Sym::one();
                map.position_partials[k] = e;
                map.angular_partials[3 + k] = g.column(k);
                map.angular_partials_rate[3 + k] = g_dot.column(k);
            }
        }
        JointKind::Revolute { axis, .. } => {
            // Rodrigues, I + sin q ã + (1 − cos q) ã²; the axis is topology, ã² is folded.
            let origin = Vec3([0, 1, 2].map(|k| p.get(mp.joint_origin, 3 * joint + k)));
            let a = vdyn_runtime::math::skew(axis);
            let a2: Matrix3<f64> = a * a;
            let am = M3::constant([0, 1, 2].map(|i| [0, 1, 2].map(|j| a[(i, j)])));
            let a2m = M3::constant([0, 1, 2].map(|i| [0, 1, 2].map(|j| a2[(i, j)])));
            let (s, c) = (q[0].sin(), q[0].cos());
            map.position = origin;
            map.rotation = M3::identity()
                .add(&am.scale(s))
                .add(&a2m.scale(Sym::one() - c));
            map.angular_partials[0] = constant_vector(axis);
        }
        JointKind::Prismatic { axis, .. } => {
            let origin = Vec3([0, 1, 2].map(|k| p.get(mp.joint_origin, 3 * joint + k)));
            let axis = constant_vector(axis);
            map.position = origin.add(&axis.scale(q[0]));
            map.position_partials[0] = axis;
        }
        JointKind::Macro(m) => {
            if let Some(t) = mp.joint_table[joint] {
                macro_joint_map(m.dofs, t, q, qd, signal, &mut map);
            }
        }
    }
    map
}

/// Runtime `joint::macro_joint_map` (seed §II-D, eqs. 24–29): the table gives `r̄(q, δ)` and
/// `θ̄(q, δ)` with analytic first and second partials over `x = (q, δ)`.
fn macro_joint_map(
    n: usize,
    table: usize,
    q: &[Sym],
    qd: &[Sym],
    signal: Option<Sample>,
    map: &mut JointMap,
) {
    let mut x = vec![q[0]];
    let mut xd = vec![qd[0]];
    if n > 1 {
        x.push(q[1]);
        xd.push(qd[1]);
    }
    if let Some(s) = signal {
        x.push(s.value);
        xd.push(s.rate);
    }
    let nvar = x.len();
    let out = TableCall::new(table, &x);
    let position = Vec3([0, 1, 2].map(|k| out.value(k)));
    let theta = Vec3([3, 4, 5].map(|k| out.value(k)));
    let partial = |first: usize, i: usize| Vec3([0, 1, 2].map(|r| out.d(first + r, i)));
    let partial_rate = |first: usize, i: usize| {
        let mut v = V3::zeros();
        for (mm, rate) in xd.iter().enumerate() {
            v = v.add(&Vec3([0, 1, 2].map(|r| out.dd(first + r, i, mm))).scale(*rate));
        }
        v
    };
    let mut theta_dot = V3::zeros();
    for (i, rate) in xd.iter().enumerate() {
        theta_dot = theta_dot.add(&partial(3, i).scale(*rate));
    }
    let g = cardan_rate_matrix(&theta);
    let g_dot = cardan_rate_matrix_derivative(&theta, &theta_dot);
    map.position = position;
    map.rotation = rot_x(theta.0[0])
        .mul(&rot_y(theta.0[1]))
        .mul(&rot_z(theta.0[2]));
    for i in 0..nvar {
        let pp = partial(0, i);
        let w = g.mul_vec(&partial(3, i));
        let p_rate = partial_rate(0, i);
        let w_rate = g_dot
            .mul_vec(&partial(3, i))
            .add(&g.mul_vec(&partial_rate(3, i)));
        if i < n {
            map.position_partials[i] = pp;
            map.angular_partials[i] = w;
            map.position_partials_rate[i] = p_rate;
            map.angular_partials_rate[i] = w_rate;
        } else {
            map.position_signal_partial = pp;
            map.angular_signal_partial = w;
            map.position_signal_partial_rate = p_rate;
            map.angular_signal_partial_rate = w_rate;
        }
    }
}

/// Runtime `kinematics::forward_kinematics`.
fn forward_kinematics(
    model: &Model,
    p: &Parameters,
    mp: &ModelParameters,
    q: &[Sym],
    qd: &[Sym],
    signals: &[Sample],
) -> (Vec<BodyState>, Vec<JointState>) {
    let mut bodies = vec![BodyState::ground(); model.bodies.len()];
    let mut joints: Vec<JointState> = model
        .joints
        .iter()
        .map(|_| JointState { b: Vec::new() })
        .collect();
    let ground = BodyState::ground();
    for &j in &model.order {
        let joint = &model.joints[j];
        stage(format!("kinematics: joint map | {}", joint.name));
        let range = joint.coordinates();
        let n = range.len();
        let sig = match &joint.kind {
            JointKind::Macro(m) => m.rheonomic.map(|s| signals[s]),
            _ => None,
        };
        let sig_or_zero = sig.unwrap_or(Sample {
            value: Sym::zero(),
            rate: Sym::zero(),
            accel: Sym::zero(),
        });
        let map = joint_map(
            &joint.kind,
            j,
            p,
            mp,
            &q[range.clone()],
            &qd[range.clone()],
            sig,
        );
        let sig = sig_or_zero;
        let parent = match joint.parent {
            Some(b) => bodies[b],
            None => ground,
        };
        let (r_p, a_p) = (parent.position, parent.rotation);
        let omega_p = parent.angular_velocity();
        let z_p = parent.velocity;
        let d_p = parent.bias_acceleration;

        stage(format!("kinematics: frame r, A | {}", joint.name));
        let r_c = r_p.add(&a_p.mul_vec(&map.position));
        let a_c = a_p.mul(&map.rotation);
        stage(format!("kinematics: b columns, velocity | {}", joint.name));

        // Z_c = Z_p + b q̇ + e δ̇ (seed eq. 3), b = [u + r_c × w; w].
        let mut z_c = z_p;
        let mut b = Vec::with_capacity(n);
        for k in 0..n {
            let u = a_p.mul_vec(&map.position_partials[k]);
            let w = a_p.mul_vec(&map.angular_partials[k]);
            let col = V6::from_parts(&u.add(&r_c.cross(&w)), &w);
            z_c = z_c.add(&col.scale(qd[range.start + k]));
            b.push(col);
        }
        let u_delta = a_p.mul_vec(&map.position_signal_partial);
        let w_delta = a_p.mul_vec(&map.angular_signal_partial);
        let e = V6::from_parts(&u_delta.add(&r_c.cross(&w_delta)), &w_delta);
        z_c = z_c.add(&e.scale(sig.rate));

        let omega_c = z_c.bottom();
        let r_c_dot = z_c.top().add(&omega_c.cross(&r_c));

        // ḃ = [u̇ + ṙ_c × w + r_c × ẇ; ẇ]; d = ḃ q̇ + ė δ̇ + e δ̈ (DESIGN §3).
        let motion_rate = |u: V3, w: V3, p_rate: V3, w_rate: V3| {
            let u_dot = omega_p.cross(&u).add(&a_p.mul_vec(&p_rate));
            let w_dot = omega_p.cross(&w).add(&a_p.mul_vec(&w_rate));
            let top = u_dot.add(&r_c_dot.cross(&w)).add(&r_c.cross(&w_dot));
            V6::from_parts(&top, &w_dot)
        };
        stage(format!("kinematics: bias acceleration d | {}", joint.name));
        // `motion_rate` is linear in its arguments, so Σ_k ḃ_k q̇_k + ė δ̇ is `motion_rate` of
        // the rate-weighted sums: one set of cross products per joint instead of one per
        // column (the runtime sums per column: equal to round-off, not bit for bit).
        let mut weighted = [V3::zeros(); 4];
        let columns = (0..n)
            .map(|k| {
                (
                    qd[range.start + k],
                    a_p.mul_vec(&map.position_partials[k]),
                    a_p.mul_vec(&map.angular_partials[k]),
                    map.position_partials_rate[k],
                    map.angular_partials_rate[k],
                )
            })
            .chain(std::iter::once((
                sig.rate,
                u_delta,
                w_delta,
                map.position_signal_partial_rate,
                map.angular_signal_partial_rate,
            )));
        for (rate, u, w, p_rate, w_rate) in columns {
            for (sum, v) in weighted.iter_mut().zip([u, w, p_rate, w_rate]) {
                *sum = sum.add(&v.scale(rate));
            }
        }
        let [u, w, p_rate, w_rate] = weighted;
        let d = motion_rate(u, w, p_rate, w_rate).add(&e.scale(sig.accel));

        let body = joint.child;
        stage(format!("kinematics: com, inertia | {}", joint.name));
        let com_local = Vec3([0, 1, 2].map(|k| p.get(mp.com, 3 * body + k)));
        let j_local =
            Mat3([0, 1, 2].map(|r| [0, 1, 2].map(|c| p.get(mp.inertia, 9 * body + 3 * r + c))));
        bodies[body] = BodyState {
            position: r_c,
            rotation: a_c,
            com: r_c.add(&a_c.mul_vec(&com_local)),
            // symmetric: one triangle, and the composite inertias stay symmetric instructions
            inertia: M3::congruence_symmetric(&a_c, &j_local),
            velocity: z_c,
            bias_acceleration: d_p.add(&d),
        };
        joints[j].b = b;
    }
    (bodies, joints)
}

/// Runtime `mass_matrix::{body_mass_and_forces, composite_and_project}`: returns the non-zero
/// entries of `M` (both triangles) and `Q` (gravity and velocity terms).
fn mass_and_forces(
    model: &Model,
    p: &Parameters,
    mp: &ModelParameters,
    bodies: &[BodyState],
    joints: &[JointState],
) -> (BTreeMap<(usize, usize), Sym>, Vec<Sym>) {
    let gravity = Vec3([0, 1, 2].map(|k| p.get(mp.gravity, k)));
    let nb = model.bodies.len();
    let mut composite_mass = Vec::with_capacity(nb);
    let mut composite_force = Vec::with_capacity(nb);
    for (b, state) in bodies.iter().enumerate() {
        stage(format!("mass: body blocks | {}", model.bodies[b].name));
        let m = p.get(mp.mass, b);
        let g = state.com;
        let gt = M3::skew(&g);
        let j = state.inertia;
        let mb = M6::from_blocks(
            &M3::identity().scale(m),
            &gt.neg().scale(m),
            &gt.scale(m),
            &j.sub(&gt.mul(&gt).scale(m)),
        );
        stage(format!(
            "Q: body gravity, velocity terms | {}",
            model.bodies[b].name
        ));
        // F_b − M_b d in one pass (the runtime forms F_b and M_b d apart, then subtracts):
        // with M_b = [m I, −m g̃; m g̃, J − m g̃g̃], F_b = [m γ − m ω×v_g; g×(m γ − m ω×v_g) −
        // ω×Jω] and d = [d_s; d_ω], the difference is [m a; g×(m a) − (ω×Jω + J d_ω)] with
        // a = (g×d_ω − d_s) + (γ − ω×v_g). Equal to round-off, not bit for bit.
        let omega = state.angular_velocity();
        let v_g = state.velocity_at(&g);
        let (d_s, d_omega) = (
            state.bias_acceleration.top(),
            state.bias_acceleration.bottom(),
        );
        let a = g
            .cross(&d_omega)
            .sub(&d_s)
            .add(&gravity.sub(&omega.cross(&v_g)));
        let top = a.scale(m);
        let bottom = g
            .cross(&top)
            .sub(&omega.cross(&j.mul_vec(&omega)).add(&j.mul_vec(&d_omega)));
        composite_force.push(V6::from_parts(&top, &bottom));
        composite_mass.push(mb);
    }
    for &j in model.order.iter().rev() {
        let joint = &model.joints[j];
        if let Some(parent) = joint.parent {
            stage(format!("composites | {}", joint.name));
            let (m_c, q_c) = (composite_mass[joint.child], composite_force[joint.child]);
            composite_mass[parent] = composite_mass[parent].add(&m_c);
            composite_force[parent] = composite_force[parent].add(&q_c);
        }
    }
    let mut mass = BTreeMap::new();
    let mut forces = vec![Sym::zero(); model.nq()];
    for &k in &model.order {
        let joint_k = &model.joints[k];
        let child = joint_k.child;
        let b_k = &joints[k].b;
        let rk = joint_k.coordinates();
        stage(format!("Q: projection b·F | {}", joint_k.name));
        for (a, c) in rk.clone().enumerate() {
            forces[c] = b_k[a].dot(&composite_force[child]);
        }
        stage(format!("mass: projection | {}", joint_k.name));
        // X = M̂_c(k) b_k; M_jk = b_jᵀ X for j = k and every ancestor joint of k.
        let x: Vec<V6> = b_k
            .iter()
            .map(|col| composite_mass[child].mul_vec(col))
            .collect();
        let mut current = Some(k);
        while let Some(j) = current {
            let joint_j = &model.joints[j];
            for (a, r) in joint_j.coordinates().enumerate() {
                for (bb, c) in rk.clone().enumerate() {
                    let v = joints[j].b[a].dot(&x[bb]);
                    // Overwrites like the generic solver's assignment.
                    if v.is_zero() {
                        mass.remove(&(r, c));
                        mass.remove(&(c, r));
                    } else {
                        mass.insert((r, c), v);
                        mass.insert((c, r), v);
                    }
                }
            }
            current = joint_j.parent.map(|pb| model.parent_joint[pb]);
        }
    }
    (mass, forces)
}

/// Global position and velocity of a body (or ground) point.
fn point_state(bodies: &[BodyState], point: &BodyPoint, local: &V3) -> (V3, V3) {
    match point.body {
        Some(b) => {
            let s = &bodies[b];
            let r = s.point_position(local);
            (r, s.velocity_at(&r))
        }
        None => (*local, V3::zeros()),
    }
}

/// Runtime `kinematics::point_jacobian`: the non-zero columns of a point's velocity Jacobian.
fn point_jacobian(
    model: &Model,
    joints: &[JointState],
    body: Option<usize>,
    r: &V3,
) -> BTreeMap<usize, V3> {
    let mut out = BTreeMap::new();
    let mut current = body;
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        for (k, c) in joint.coordinates().enumerate() {
            let col = joints[j].b[k];
            out.insert(c, col.top().add(&col.bottom().cross(r)));
        }
        current = joint.parent;
    }
    out
}

/// Runtime `forces::law_value`: `F(x)`, `F'(x)` of force element `index`'s law.
fn law_value(p: &Parameters, mp: &ModelParameters, index: usize, x: Sym) -> (Sym, Sym) {
    match mp.force_table[index] {
        Some(t) => {
            let call = TableCall::new(t, &[x]);
            (call.value(0), call.d(0, 0))
        }
        None => {
            let slope = p.get(mp.force[index]["slope"], 0);
            let offset = p.get(mp.force[index]["offset"], 0);
            (offset + slope * x, slope)
        }
    }
}

/// Runtime `forces::add_force_element`.
#[allow(clippy::too_many_arguments)]
fn add_force_element(
    model: &Model,
    p: &Parameters,
    mp: &ModelParameters,
    index: usize,
    kind: &ForceKind,
    bodies: &[BodyState],
    joints: &[JointState],
    q: &[Sym],
    qd: &[Sym],
    acc: &mut Accumulated,
) {
    let field = |key: &str| p.get(mp.force[index][key], 0);
    match kind {
        ForceKind::CoordinateSpring { coordinate, .. } => {
            // F = offset + slope (mr q): Q_q −= mr F, K_qq += mr² F'.
            let c = *coordinate;
            let mr = field("motion_ratio");
            let (f, df) = law_value(p, mp, index, mr * q[c]);
            acc.forces[c] = acc.forces[c] - mr * f;
            Accumulated::add(&mut acc.stiffness, c, c, mr * mr * df);
        }
        ForceKind::CoordinateDamper { coordinate, .. } => {
            let c = *coordinate;
            let mr = field("motion_ratio");
            let (f, df) = law_value(p, mp, index, mr * qd[c]);
            acc.forces[c] = acc.forces[c] - mr * f;
            Accumulated::add(&mut acc.damping, c, c, mr * mr * df);
        }
        ForceKind::PointSpringDamper { a, b, .. } => {
            let k = field("stiffness");
            let c = field("damping");
            let s0 = field("free_length");
            let la = Vec3([field("a_x"), field("a_y"), field("a_z")]);
            let lb = Vec3([field("b_x"), field("b_y"), field("b_z")]);
            let (r_a, v_a) = point_state(bodies, a, &la);
            let (r_b, v_b) = point_state(bodies, b, &lb);
            let d = r_b.sub(&r_a);
            let s = d.norm();
            // The generic solver reports a degenerate line of action; the generated step
            // reports the non-finite result it leads to.
            let u = Vec3(d.0.map(|x| x / s));
            let s_dot = u.dot(&v_b.sub(&v_a));
            let tension = k * (s - s0) + c * s_dot;
            let ja = point_jacobian(model, joints, a.body, &r_a);
            let jb = point_jacobian(model, joints, b.body, &r_b);
            let mut sq = BTreeMap::new();
            for i in 0..model.nq() {
                let col = |m: &BTreeMap<usize, V3>| m.get(&i).copied().unwrap_or_else(V3::zeros);
                let v = u.dot(&col(&jb).sub(&col(&ja)));
                if !v.is_zero() {
                    sq.insert(i, v);
                }
            }
            for (&i, &si) in &sq {
                stage(format!("force element K, C | {}", model.forces[index].name));
                acc.forces[i] = acc.forces[i] - si * tension;
                // k s sᵀ, c s sᵀ: the upper triangle (row-major operands, as the runtime's)
                for (&j, &sj) in sq.range(i..) {
                    Accumulated::add_symmetric(&mut acc.stiffness, i, j, si * k * sj);
                    Accumulated::add_symmetric(&mut acc.damping, i, j, si * c * sj);
                }
            }
        }
        ForceKind::WheelTorque { joint, input } => {
            let c = model.joints[*joint].first_coordinate;
            acc.forces[c] = acc.forces[c]
                + Sym::load(Load::Input {
                    input: *input,
                    order: 0,
                });
        }
        ForceKind::Aero { body, .. } => {
            let h = Sym::constant(0.5) * field("air_density") * field("cd") * field("area");
            let local = Vec3([field("point_x"), field("point_y"), field("point_z")]);
            let state = &bodies[*body];
            let r = state.point_position(&local);
            let v = state.velocity_at(&r);
            let speed = v.norm();
            let f = v.neg().scale(h * speed);
            // dF/dv = ½ρcdA (|v| I + v vᵀ/|v|), zero at standstill.
            let dfdv: [[Sym; 3]; 3] = std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    let diag = if i == j { speed } else { Sym::zero() };
                    let value = (diag + v.0[i] * v.0[j] / speed) * h;
                    speed.select_positive(value, Sym::zero())
                })
            });
            let jac = point_jacobian(model, joints, Some(*body), &r);
            stage(format!("force element K, C | {}", model.forces[index].name));
            for (&i, ji) in &jac {
                if ji.is_zero() {
                    continue;
                }
                acc.forces[i] = acc.forces[i] + ji.dot(&f);
                let row: [Sym; 3] = std::array::from_fn(|c| {
                    ji.0[0] * dfdv[0][c] + ji.0[1] * dfdv[1][c] + ji.0[2] * dfdv[2][c]
                });
                // Jᵀ (dF/dv) J is symmetric: the upper triangle, row i's operands as the runtime's
                for (&j, jj) in jac.range(i..) {
                    let v = row[0] * jj.0[0] + row[1] * jj.0[1] + row[2] * jj.0[2];
                    if !v.is_zero() {
                        Accumulated::add_symmetric(&mut acc.damping, i, j, v);
                    }
                }
            }
        }
        // `check_supported` refused it.
        ForceKind::Tyre(_) => {}
    }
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

/// Runtime `tyre_force::add_tyre_element`: the wheel's kinematics into the runtime call,
/// then `Q += J·F + W·M` and `K`, `C` over the contact point's Jacobian, same formulas.
#[allow(clippy::too_many_arguments)]
fn add_tyre_element(
    model: &Model,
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
    let v3 = |first: u8| {
        Vec3([
            call.output(first),
            call.output(first + 1),
            call.output(first + 2),
        ])
    };
    let (force, moment, point) = (v3(0), v3(3), v3(6));
    let (normal, x, y) = (v3(9), v3(12), v3(15));
    let (kz, cz, cx, cy) = (
        call.output(18),
        call.output(19),
        call.output(20),
        call.output(21),
    );
    // (coordinate, n·J, x·J, y·J) over the wheel's path, in the runtime's order
    let mut path = Vec::new();
    let mut current = Some(element.wheel);
    while let Some(b) = current {
        let j = model.parent_joint[b];
        let joint = &model.joints[j];
        for (k, c) in joint.coordinates().enumerate() {
            let col = joints[j].b[k];
            let w = col.bottom();
            let v = col.top().add(&w.cross(&point));
            acc.forces[c] = acc.forces[c] + (v.dot(&force) + w.dot(&moment));
            path.push((c, v.dot(&normal), v.dot(&x), v.dot(&y)));
        }
        current = joint.parent;
    }
    stage(format!("tyre: K, C | {}", name));
    // K, C are symmetric rank-1 sums: the entries with row ≤ column (coordinate order), the
    // runtime's operand order for that row and column, mirrored. `kz (nᵢ nⱼ)` is symmetric
    // as it stands (bit-equal to the runtime's both ways); `cx xᵢ xⱼ` is `(cx xᵢ) xⱼ`, one
    // `cx xᵢ` per coordinate (hash-consing) and one product per entry of the triangle.
    for &(i, ni, xi, yi) in &path {
        for &(j, nj, xj, yj) in &path {
            if i > j {
                continue;
            }
            let nn = ni * nj;
            let k = kz * nn;
            if !k.is_zero() {
                Accumulated::add_symmetric(&mut acc.stiffness, i, j, k);
            }
            let c = cz * nn + cx * xi * xj + cy * yi * yj;
            if !c.is_zero() {
                Accumulated::add_symmetric(&mut acc.damping, i, j, c);
            }
        }
    }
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
