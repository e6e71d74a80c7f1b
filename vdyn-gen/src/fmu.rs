//! FMI 2.0 co-simulation packaging (DESIGN §5, issue 5 item 6): `vdyn-gen MODEL --fmu [-o DIR]`
//! writes `DIR/<model>.fmu`, a zip of
//! - `modelDescription.xml`: inputs (causality input: the model's inputs as the YAML names
//!   them), outputs (the outputs kernel's ISO 8855 channels with units), tunable parameters
//!   (body masses, the CoG point of the outputs, linear spring/damper rates, point
//!   spring-damper rates, tyre scaling factors), the initial speed, unit definitions and a
//!   DefaultExperiment with the model's step;
//! - `binaries/linux64/<model>.so`: the generated C, the C runtime and the wrapper
//!   `vdyn-gen/fmi/fmi2_wrapper.c` with the vendored FMI 2.0 headers (BSD-2-Clause, Modelica
//!   Association: `fmi/headers/LICENSE.txt`, also packed as `documentation/licenses/`), built
//!   by the system C compiler (`$CC` or `cc`);
//! - `sources/`: every C file of the binary.
//!
//! The start state is the vehicle settled in straight running at the `initial_speed`
//! parameter by the generated `<model>_init` (as `maneuver::settle_at_speed`, which
//! `vdyn sim MODEL <maneuver>` starts from); the CoG parameters start at the CoG of that settled
//! state at the default speed (computed here with the generic solver), so the FMU's channels
//! are the maneuver CSV's.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use vdyn_formulation::data::Data;
use vdyn_formulation::initial_state::settle_at_speed;
use vdyn_formulation::model::Model;
use vdyn_formulation::signal::InputSample;
use vdyn_formulation::vehicle::Vehicle;

use crate::codegen::parameters::identifier;
use crate::codegen::plan::{Plan, PlanTyre};

/// The wrapper and the FMI headers, embedded so that the binary builds FMUs anywhere.
const WRAPPER: &str = include_str!("../fmi/fmi2_wrapper.c");
const HEADERS: [(&str, &str); 3] = [
    (
        "fmi2Functions.h",
        include_str!("../fmi/headers/fmi2Functions.h"),
    ),
    (
        "fmi2FunctionTypes.h",
        include_str!("../fmi/headers/fmi2FunctionTypes.h"),
    ),
    (
        "fmi2TypesPlatform.h",
        include_str!("../fmi/headers/fmi2TypesPlatform.h"),
    ),
];
const HEADERS_LICENSE: &str = include_str!("../fmi/headers/LICENSE.txt");

/// The C runtime (`vdyn-runtime/c`, COMMON interface 2), embedded likewise.
pub const C_RUNTIME: [(&str, &str); 23] = [
    (
        "vdyn_runtime.h",
        include_str!("../../vdyn-runtime/c/vdyn_runtime.h"),
    ),
    (
        "vdyn_model.h",
        include_str!("../../vdyn-runtime/c/vdyn_model.h"),
    ),
    (
        "vdyn_mf_internal.h",
        include_str!("../../vdyn-runtime/c/vdyn_mf_internal.h"),
    ),
    (
        "vdyn_check.c",
        include_str!("../../vdyn-runtime/c/vdyn_check.c"),
    ),
    (
        "vdyn_contact.c",
        include_str!("../../vdyn-runtime/c/vdyn_contact.c"),
    ),
    (
        "vdyn_events.c",
        include_str!("../../vdyn-runtime/c/vdyn_events.c"),
    ),
    (
        "vdyn_init.c",
        include_str!("../../vdyn-runtime/c/vdyn_init.c"),
    ),
    (
        "vdyn_mf_aligning.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_aligning.c"),
    ),
    (
        "vdyn_mf_inputs.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_inputs.c"),
    ),
    (
        "vdyn_mf_lateral.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_lateral.c"),
    ),
    (
        "vdyn_mf_longitudinal.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_longitudinal.c"),
    ),
    (
        "vdyn_mf_overturning.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_overturning.c"),
    ),
    (
        "vdyn_mf_relaxation.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_relaxation.c"),
    ),
    (
        "vdyn_mf_rolling_resistance.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_rolling_resistance.c"),
    ),
    (
        "vdyn_mf_steady_state.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_steady_state.c"),
    ),
    (
        "vdyn_mf_turn_slip.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_turn_slip.c"),
    ),
    (
        "vdyn_mf_vertical.c",
        include_str!("../../vdyn-runtime/c/vdyn_mf_vertical.c"),
    ),
    (
        "vdyn_road_flat.c",
        include_str!("../../vdyn-runtime/c/vdyn_road_flat.c"),
    ),
    (
        "vdyn_road_mesh.c",
        include_str!("../../vdyn-runtime/c/vdyn_road_mesh.c"),
    ),
    (
        "vdyn_settle.c",
        include_str!("../../vdyn-runtime/c/vdyn_settle.c"),
    ),
    (
        "vdyn_step.c",
        include_str!("../../vdyn-runtime/c/vdyn_step.c"),
    ),
    (
        "vdyn_table.c",
        include_str!("../../vdyn-runtime/c/vdyn_table.c"),
    ),
    (
        "vdyn_tyre_call.c",
        include_str!("../../vdyn-runtime/c/vdyn_tyre_call.c"),
    ),
];

/// Builds `out_dir/<model>.fmu` for `model` compiled to `plan` (the generated C, the C
/// runtime, the wrapper), its start state settled at `speed`.
pub fn write_fmu(
    model: &Model,
    plan: &Plan,
    speed: f64,
    out_dir: &Path,
) -> Result<PathBuf, FmuError> {
    let spec = spec(model, plan, speed)?;
    let sources = model_c_sources(plan).map_err(|e| FmuError::Model(e.to_string()))?;
    build(&spec, &sources, out_dir)
}

/// Every C file of a shared library of `plan` (name, text): the generated header, source and
/// table data (`<model>.h`, `.c`, `_data.c`) and the C runtime.
pub fn model_c_sources(plan: &Plan) -> Result<Vec<(String, String)>, crate::codegen::CodegenError> {
    let c = crate::codegen::c_printer::print(plan)?;
    let prefix = &identifier(&plan.model);
    let mut sources: Vec<(String, String)> = vec![
        (format!("{prefix}.h"), c.header),
        (format!("{prefix}.c"), c.source),
    ];
    if let Some(data) = c.data {
        // the tables' coefficients the kernels' file declares `extern`
        sources.push((crate::codegen::c_printer::data_file(prefix), data));
    }
    sources.extend(
        C_RUNTIME
            .iter()
            .map(|(n, t)| (n.to_string(), t.to_string())),
    );
    Ok(sources)
}

/// Value references of the wrapper (`fmi2_wrapper.c`).
pub const VR_OUTPUT: u32 = 1000;
pub const VR_INITIAL_SPEED: u32 = 2000;
pub const VR_PARAMETER: u32 = 2001;

/// The default initial speed, m/s (80 km/h, the speed of `vdyn bench` and the maneuvers'
/// examples).
pub const DEFAULT_SPEED: f64 = 80.0 / 3.6;

/// Tyre scaling factors exposed as tunable parameters (MF 6.1, Pacejka 2006 §4.3.2): used per
/// evaluation, so changing one between steps needs no re-derivation.
pub const TYRE_SCALING: [&str; 12] = [
    "lmux", "lmuy", "lkx", "lky", "lcx", "lcy", "lex", "ley", "lhx", "lhy", "lvx", "lvy",
];

#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    #[error("--fmu: {0}")]
    Model(String),
    #[error("--fmu: {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("--fmu: {0}")]
    Compile(#[from] CompileError),
}

/// What goes wrong building a shared library from C sources ([`compile_shared`]).
#[derive(Debug, thiserror::Error)]
pub enum CompileError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "cannot run the C compiler `{compiler}` ({source}): set $CC to a C99 compiler or \
         install `cc`"
    )]
    NoCompiler {
        compiler: String,
        source: std::io::Error,
    },
    #[error("the C compiler failed ({command}):\n{output}")]
    Failed { command: String, output: String },
}

/// The flags of every shared library vdyn builds from generated C (an FMU's binary, a
/// compiled model of `vdyn sim --solver generated`): C99, optimised, position independent,
/// and no contraction of `a * b + c` into a fused multiply-add, as Rust never contracts (the
/// C then steps bit for bit as the generated Rust; vdyn_model.h).
pub const C_FLAGS: [&str; 5] = ["-std=c99", "-O2", "-ffp-contract=off", "-fPIC", "-shared"];

/// The system C compiler: `$CC`, else `cc`.
pub fn c_compiler() -> String {
    std::env::var("CC")
        .ok()
        .filter(|c| !c.trim().is_empty())
        .unwrap_or_else(|| "cc".into())
}

/// Writes `files` (name, text) into `work` and compiles its `.c` files with [`c_compiler`]
/// and [`C_FLAGS`] into the shared library `so` (linked with libm).
pub fn compile_shared(
    work: &Path,
    files: &[(String, String)],
    so: &Path,
) -> Result<(), CompileError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CompileError::Io { path, source }
    };
    for (name, text) in files {
        let path = work.join(name);
        std::fs::write(&path, text).map_err(io(&path))?;
    }
    // the compiler runs in `work`: a relative output path is the caller's, made absolute
    let so = std::path::absolute(so).map_err(io(so))?;
    let cc = c_compiler();
    let mut cmd = Command::new(&cc);
    cmd.current_dir(work)
        .args(C_FLAGS)
        .arg("-I.")
        .args(
            files
                .iter()
                .filter(|(n, _)| n.ends_with(".c"))
                .map(|(n, _)| n.as_str()),
        )
        .arg("-o")
        .arg(&so)
        .arg("-lm");
    let command = format!("{cmd:?}");
    let output = cmd.output().map_err(|source| CompileError::NoCompiler {
        compiler: cc.clone(),
        source,
    })?;
    if !output.status.success() {
        return Err(CompileError::Failed {
            command,
            output: format!(
                "{}{}",
                String::from_utf8_lossy(&output.stdout),
                String::from_utf8_lossy(&output.stderr)
            ),
        });
    }
    Ok(())
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> FmuError + '_ {
    move |source| FmuError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A tunable parameter: its FMI name, description, unit, start value and the C lvalue of
/// the generated parameter struct `p` it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct TunableParameter {
    pub name: String,
    pub description: String,
    pub unit: Option<String>,
    pub start: f64,
    pub c_lvalue: String,
}

/// What the FMU is made of, beyond the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuSpec {
    pub model: String,
    pub guid: String,
    pub dt: f64,
    pub inputs: Vec<(String, String)>,
    /// Name, unit and index in the outputs kernel of each output variable: the kernel's
    /// channels except those named like an input (the steering-wheel angle echoes its input;
    /// FMI names are unique).
    pub outputs: Vec<(String, String, u32)>,
    pub parameters: Vec<TunableParameter>,
    pub initial_speed: f64,
}

/// The C lvalue of entry `flat` of a plan parameter field (`p->mass[3]`, `p->com[1][2]`).
fn field_lvalue(plan: &Plan, name: &str, flat: usize) -> Option<String> {
    let field = plan.parameters.iter().find(|f| f.name == name)?;
    let mut s = format!("p->{}", field.name);
    let mut rest = flat;
    for (d, _) in field.shape.iter().enumerate() {
        let stride: usize = field.shape[d + 1..].iter().product();
        let _ = write!(s, "[{}]", rest / stride);
        rest %= stride;
    }
    Some(s)
}

fn field_value(plan: &Plan, name: &str, flat: usize) -> Option<f64> {
    plan.parameters
        .iter()
        .find(|f| f.name == name)
        .and_then(|f| f.values.get(flat).copied())
}

/// The tunable parameters of the FMU, in value-reference order.
fn tunable_parameters(
    model: &Model,
    plan: &Plan,
    cog: [f64; 3],
) -> Result<Vec<TunableParameter>, FmuError> {
    let mut out = Vec::new();
    let mut push = |name: String,
                    description: String,
                    unit: &str,
                    field: &str,
                    flat: usize,
                    start: Option<f64>| {
        // Structural zeros are folded into the code: setting them would do nothing.
        let value = field_value(plan, field, flat).unwrap_or(0.0);
        if field != "cog" && value == 0.0 {
            return;
        }
        if let Some(c_lvalue) = field_lvalue(plan, field, flat) {
            out.push(TunableParameter {
                name,
                description,
                unit: (!unit.is_empty()).then(|| unit.to_string()),
                start: start.unwrap_or(value),
                c_lvalue,
            });
        }
    };
    for (b, body) in model.bodies.iter().enumerate() {
        push(
            format!("mass_{}", identifier(&body.name)),
            format!("Mass of body `{}`.", body.name),
            "kg",
            "mass",
            b,
            None,
        );
    }
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        push(
            format!("cog_{axis}"),
            format!(
                "CoG point of the outputs in the chassis frame, {axis} (m): the vehicle's \
                 centre of mass in the settled start state."
            ),
            "m",
            "cog",
            k,
            Some(cog[k]),
        );
    }
    for force in &model.forces {
        let base = identifier(&force.name);
        // the element's one list of constants (its formulation file's `constants`)
        let mut tunables = Vec::new();
        force.kind.constants(&mut |c| {
            if let Some(t) = c.tunable {
                tunables.push((c.constant.key(), t));
            }
        });
        for (key, t) in tunables {
            push(
                format!("{base}_{key}"),
                format!("{} `{}`{}.", t.what, force.name, t.note),
                t.unit,
                &format!("{base}_{key}"),
                0,
                None,
            );
        }
    }
    for tyre in &plan.tyres {
        let params = tyre_params(plan, tyre)?;
        for key in TYRE_SCALING {
            let value = scaling(&params, key);
            out.push(TunableParameter {
                name: format!("{}_{}", tyre.name, key),
                description: format!(
                    "Magic Formula scaling factor {} of tyre `{}`.",
                    key.to_ascii_uppercase(),
                    tyre.name
                ),
                unit: None,
                start: value,
                c_lvalue: format!("p->{}.{}", tyre.name, key),
            });
        }
    }
    Ok(out)
}

fn tyre_params(
    plan: &Plan,
    tyre: &PlanTyre,
) -> Result<vdyn_formulation::tyre::TyreParams, FmuError> {
    let file = &plan.tyre_files[tyre.file];
    vdyn_formulation::tyre::TyreParams::from_str(&file.text, Path::new(&file.name))
        .map_err(|e| FmuError::Model(format!("tyre `{}`: {e}", tyre.name)))
}

fn scaling(p: &vdyn_formulation::tyre::TyreParams, key: &str) -> f64 {
    let s = &p.scaling;
    match key {
        "lmux" => s.lmux,
        "lmuy" => s.lmuy,
        "lkx" => s.lkx,
        "lky" => s.lky,
        "lcx" => s.lcx,
        "lcy" => s.lcy,
        "lex" => s.lex,
        "ley" => s.ley,
        "lhx" => s.lhx,
        "lhy" => s.lhy,
        "lvx" => s.lvx,
        _ => s.lvy,
    }
}

/// A deterministic GUID from the text it identifies (two FNV-1a 64-bit hashes).
fn guid(text: &str) -> String {
    let fnv = |seed: u64| {
        text.bytes().fold(seed, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        })
    };
    let (a, b) = (fnv(0xcbf2_9ce4_8422_2325), fnv(0x8422_2325_cbf2_9ce4));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The FMU's variables and start state for `model` compiled to `plan`, settled at `speed`.
pub fn spec(model: &Model, plan: &Plan, speed: f64) -> Result<FmuSpec, FmuError> {
    if plan.outputs.is_empty() {
        return Err(FmuError::Model(format!(
            "model `{}` is not a vehicle (a free chassis with tyres): its FMU would have no outputs",
            model.name
        )));
    }
    let vehicle = Vehicle::from_model(model).map_err(|e| FmuError::Model(e.to_string()))?;
    let mut data = Data::new(model).map_err(|e| FmuError::Model(e.to_string()))?;
    let inputs = vec![InputSample::default(); model.inputs.len()];
    let settled = settle_at_speed(model, &mut data, &vehicle, speed, &inputs)
        .map_err(|e| FmuError::Model(format!("settling at {speed} m/s: {e}")))?;
    let c = settled.cog_in_chassis;
    let parameters = tunable_parameters(model, plan, [c.x, c.y, c.z])?;
    let inputs: Vec<(String, String)> = model
        .inputs
        .iter()
        .map(|i| (i.name.clone(), i.unit.clone()))
        .collect();
    let outputs: Vec<(String, String, u32)> = plan
        .outputs
        .iter()
        .enumerate()
        .filter(|(_, o)| !inputs.iter().any(|(n, _)| *n == o.name))
        .map(|(k, o)| (o.name.clone(), o.unit.clone(), k as u32))
        .collect();
    let mut identity = format!("{}\n{}\n", plan.model, plan.source);
    for (n, u) in &inputs {
        let _ = writeln!(identity, "{n} [{u}]");
    }
    for (n, u, k) in &outputs {
        let _ = writeln!(identity, "{n} [{u}] {k}");
    }
    for p in &parameters {
        let _ = writeln!(identity, "{} = {:e}", p.name, p.start);
    }
    Ok(FmuSpec {
        model: identifier(&model.name),
        guid: guid(&identity),
        dt: plan.dt,
        inputs,
        outputs,
        parameters,
        initial_speed: speed,
    })
}

/// SI base-unit exponents of a unit string (`N m` → kg 1, m 2, s −2); `None`: unknown.
fn base_units(unit: &str) -> Option<Vec<(&'static str, i32)>> {
    let u: &[(&str, i32)] = match unit {
        "m" => &[("m", 1)],
        "s" => &[("s", 1)],
        "kg" => &[("kg", 1)],
        "rad" => &[("rad", 1)],
        "m/s" => &[("m", 1), ("s", -1)],
        "m/s^2" => &[("m", 1), ("s", -2)],
        "rad/s" => &[("rad", 1), ("s", -1)],
        "N" => &[("kg", 1), ("m", 1), ("s", -2)],
        "N m" => &[("kg", 1), ("m", 2), ("s", -2)],
        "N/m" => &[("kg", 1), ("s", -2)],
        "N s/m" => &[("kg", 1), ("s", -1)],
        _ => return None,
    };
    Some(u.to_vec())
}

fn element<'a>(name: &'a str, attributes: &[(&'a str, String)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (k, v) in attributes {
        e.push_attribute((*k, v.as_str()));
    }
    e
}

/// A float as FMI writes it: the shortest text that reads back to the same `f64`.
fn real(v: f64) -> String {
    format!("{v:?}")
}

/// `modelDescription.xml` (FMI 2.0, co-simulation).
pub fn model_description(spec: &FmuSpec) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let write = |w: &mut Writer<Vec<u8>>, e: Event| {
        w.write_event(e)
            .expect("writing XML into memory cannot fail");
    };
    write(
        &mut w,
        Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)),
    );
    write(
        &mut w,
        Event::Start(element(
            "fmiModelDescription",
            &[
                ("fmiVersion", "2.0".into()),
                ("modelName", spec.model.clone()),
                ("guid", spec.guid.clone()),
                (
                    "description",
                    format!(
                        "vdyn model `{}`: semi-recursive multibody vehicle, trapezoidal rule with \
                         Newton iterations at a fixed {} s step",
                        spec.model, spec.dt
                    ),
                ),
                (
                    "generationTool",
                    format!("vdyn-gen {}", env!("CARGO_PKG_VERSION")),
                ),
                ("variableNamingConvention", "flat".into()),
                ("numberOfEventIndicators", "0".into()),
            ],
        )),
    );
    write(
        &mut w,
        Event::Empty(element(
            "CoSimulation",
            &[
                ("modelIdentifier", spec.model.clone()),
                ("needsExecutionTool", "false".into()),
                ("canHandleVariableCommunicationStepSize", "true".into()),
                ("canInterpolateInputs", "true".into()),
                ("maxOutputDerivativeOrder", "0".into()),
                ("canRunAsynchronuously", "false".into()),
                ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
                ("canNotUseMemoryManagementFunctions", "false".into()),
                ("canGetAndSetFMUstate", "true".into()),
                ("canSerializeFMUstate", "true".into()),
                ("providesDirectionalDerivative", "false".into()),
            ],
        )),
    );
    let mut units: Vec<&str> = spec
        .inputs
        .iter()
        .map(|(_, u)| u.as_str())
        .chain(spec.outputs.iter().map(|(_, u, _)| u.as_str()))
        .chain(spec.parameters.iter().filter_map(|p| p.unit.as_deref()))
        .chain(["m/s"])
        .filter(|u| fmi_unit(u).is_some())
        .collect();
    units.sort();
    units.dedup();
    write(&mut w, Event::Start(BytesStart::new("UnitDefinitions")));
    for u in &units {
        write(
            &mut w,
            Event::Start(element("Unit", &[("name", u.to_string())])),
        );
        if let Some(base) = base_units(u) {
            let attributes: Vec<(&str, String)> =
                base.iter().map(|(k, e)| (*k, e.to_string())).collect();
            write(&mut w, Event::Empty(element("BaseUnit", &attributes)));
        }
        write(&mut w, Event::End(BytesEnd::new("Unit")));
    }
    write(&mut w, Event::End(BytesEnd::new("UnitDefinitions")));
    write(
        &mut w,
        Event::Empty(element(
            "DefaultExperiment",
            &[("startTime", "0.0".into()), ("stepSize", real(spec.dt))],
        )),
    );
    write(&mut w, Event::Start(BytesStart::new("ModelVariables")));
    let variable = |w: &mut Writer<Vec<u8>>,
                    name: &str,
                    vr: u32,
                    description: &str,
                    attributes: &[(&str, &str)],
                    unit: Option<&str>,
                    start: Option<f64>| {
        let mut a: Vec<(&str, String)> = vec![
            ("name", name.to_string()),
            ("valueReference", vr.to_string()),
            ("description", description.to_string()),
        ];
        a.extend(attributes.iter().map(|(k, v)| (*k, v.to_string())));
        write(w, Event::Start(element("ScalarVariable", &a)));
        let mut r: Vec<(&str, String)> = Vec::new();
        if let Some(u) = unit.and_then(fmi_unit) {
            r.push(("unit", u.to_string()));
        }
        if let Some(s) = start {
            r.push(("start", real(s)));
        }
        write(w, Event::Empty(element("Real", &r)));
        write(w, Event::End(BytesEnd::new("ScalarVariable")));
    };
    for (k, (name, unit)) in spec.inputs.iter().enumerate() {
        variable(
            &mut w,
            name,
            k as u32,
            "Model input (held, or extrapolated with fmi2SetRealInputDerivatives, over a step).",
            &[("causality", "input"), ("variability", "continuous")],
            Some(unit),
            Some(0.0),
        );
    }
    for (name, unit, k) in &spec.outputs {
        variable(
            &mut w,
            name,
            VR_OUTPUT + k,
            "Vehicle channel (ISO 8855, the maneuver CSV's).",
            &[
                ("causality", "output"),
                ("variability", "continuous"),
                ("initial", "calculated"),
            ],
            Some(unit),
            None,
        );
    }
    variable(
        &mut w,
        "initial_speed",
        VR_INITIAL_SPEED,
        "Forward speed of the start state (m/s): the vehicle settled in straight running.",
        &[
            ("causality", "parameter"),
            ("variability", "fixed"),
            ("initial", "exact"),
        ],
        Some("m/s"),
        Some(spec.initial_speed),
    );
    for (k, p) in spec.parameters.iter().enumerate() {
        variable(
            &mut w,
            &p.name,
            VR_PARAMETER + k as u32,
            &p.description,
            &[
                ("causality", "parameter"),
                ("variability", "tunable"),
                ("initial", "exact"),
            ],
            p.unit.as_deref(),
            Some(p.start),
        );
    }
    write(&mut w, Event::End(BytesEnd::new("ModelVariables")));
    write(&mut w, Event::Start(BytesStart::new("ModelStructure")));
    // ScalarVariable indices are 1-based in declaration order: inputs, then outputs.
    let first_output = spec.inputs.len() + 1;
    for section in ["Outputs", "InitialUnknowns"] {
        write(&mut w, Event::Start(BytesStart::new(section)));
        for k in 0..spec.outputs.len() {
            write(
                &mut w,
                Event::Empty(element(
                    "Unknown",
                    &[("index", (first_output + k).to_string())],
                )),
            );
        }
        write(&mut w, Event::End(BytesEnd::new(section)));
    }
    write(&mut w, Event::End(BytesEnd::new("ModelStructure")));
    write(&mut w, Event::End(BytesEnd::new("fmiModelDescription")));
    let mut text = String::from_utf8(w.into_inner()).expect("the writer wrote UTF-8");
    text.push('\n');
    text
}

/// The unit name FMI sees (`-`, dimensionless, has none).
fn fmi_unit(unit: &str) -> Option<&str> {
    (!unit.is_empty() && unit != "-").then_some(unit)
}

/// `vdyn_fmu_model.h`: binds the wrapper to the generated C API of the model (COMMON
/// interface 3).
pub fn binding_header(spec: &FmuSpec) -> String {
    let m = &spec.model;
    let big = m.to_ascii_uppercase();
    let mut h = String::new();
    let _ = writeln!(
        h,
        "/* @generated by vdyn-gen --fmu: binds fmi2_wrapper.c to the generated model `{m}`. */"
    );
    let _ = writeln!(
        h,
        "#include <stddef.h>\n#include <string.h>\n#include \"{m}.h\"\n"
    );
    let _ = writeln!(h, "#define VDYN_FMU_GUID \"{}\"", spec.guid);
    let _ = writeln!(h, "#define VDYN_FMU_NI {big}_NI");
    let _ = writeln!(h, "#define VDYN_FMU_NO {big}_NO");
    let _ = writeln!(h, "#define VDYN_FMU_DT {}", real(spec.dt));
    let _ = writeln!(h, "#define VDYN_FMU_NPARAMETERS {}", spec.parameters.len());
    let _ = writeln!(
        h,
        "#define VDYN_FMU_INITIAL_SPEED {}\n",
        real(spec.initial_speed)
    );
    for t in ["params", "state", "inputs", "outputs", "status"] {
        let _ = writeln!(h, "typedef {m}_{t} vdyn_fmu_{t};");
    }
    let _ = writeln!(
        h,
        "static double *vdyn_fmu_parameter(vdyn_fmu_params *p, unsigned int k)\n{{\n    switch (k) {{"
    );
    for (k, p) in spec.parameters.iter().enumerate() {
        let _ = writeln!(h, "    case {k}: return &{};", p.c_lvalue);
    }
    let _ = writeln!(h, "    default: return NULL;\n    }}\n}}\n");
    let _ = writeln!(
        h,
        "/* The modelDescription name of tunable parameter k (log messages). */\n\
         static const char *vdyn_fmu_parameter_name(int k)\n{{\n    switch (k) {{"
    );
    for (k, p) in spec.parameters.iter().enumerate() {
        let _ = writeln!(h, "    case {k}: return {:?};", p.name);
    }
    let _ = writeln!(h, "    default: return NULL;\n    }}\n}}\n");
    let _ = writeln!(
        h,
        "/* Names of inputs, bodies and coordinates (log messages), the status' index, and the\n \
         * bodies' check of {m}_precompute (bad numbers at run time, DESIGN §5). */\n\
         static const char *vdyn_fmu_input_name(int k) {{ return {m}_input_name(k); }}\n\
         static const char *vdyn_fmu_body_name(int k) {{ return {m}_body_name(k); }}\n\
         static const char *vdyn_fmu_coordinate_name(int k) {{ return {m}_coordinate_name(k); }}\n\
         static const char *vdyn_fmu_table_name(int k) {{ return {m}_table_name(k); }}\n\
         static int vdyn_fmu_status_index(const vdyn_fmu_status *s) {{ return s->index; }}\n\
         static int vdyn_fmu_invalid_body(const vdyn_fmu_params *p, int *defect)\n{{\n    \
         *defect = p->body_defect;\n    return p->invalid_body;\n}}\n"
    );
    let _ = writeln!(
        h,
        "/* The model file's parameters with the modelDescription start values. */\n\
         static void vdyn_fmu_default_params(vdyn_fmu_params *p)\n{{\n    {m}_default_params(p);"
    );
    for (k, p) in spec.parameters.iter().enumerate() {
        let _ = writeln!(h, "    *vdyn_fmu_parameter(p, {k}) = {};", real(p.start));
    }
    let _ = writeln!(h, "    {m}_precompute(p);\n}}\n");
    let _ = writeln!(
        h,
        "/* The parameter-only values the model hoists out of its step, after a change. */\n\
         static void vdyn_fmu_parameters_changed(vdyn_fmu_params *p)\n{{\n    {m}_precompute(p);\n}}\n"
    );
    let _ = writeln!(
        h,
        "static int vdyn_fmu_start(vdyn_fmu_state *s, const vdyn_fmu_params *p,\n\
         \x20                         const vdyn_fmu_inputs *u, double speed)\n{{\n\
         \x20   return {m}_init(s, p, u, speed);\n}}\n"
    );
    let _ = writeln!(
        h,
        "static vdyn_fmu_status vdyn_fmu_step(vdyn_fmu_state *s, const vdyn_fmu_params *p,\n\
         \x20                                    const vdyn_fmu_inputs *u, vdyn_fmu_outputs *y)\n{{\n\
         \x20   return {m}_step(s, p, u, y);\n}}\n"
    );
    let _ = writeln!(
        h,
        "static void vdyn_fmu_outputs_at(const vdyn_fmu_state *s, const vdyn_fmu_params *p,\n\
         \x20                               const vdyn_fmu_inputs *u, vdyn_fmu_outputs *y)\n{{\n\
         \x20   unsigned long clamps = 0;\n\
         \x20   {m}_compute_outputs(p, s->q, s->qd, s->qdd, u, y->y, &clamps);\n}}"
    );
    h
}

/// Builds `out_dir/<model>.fmu` from `sources` (C files by name: the generated model and the
/// C runtime; headers included) with the system C compiler.
pub fn build(
    spec: &FmuSpec,
    sources: &[(String, String)],
    out_dir: &Path,
) -> Result<PathBuf, FmuError> {
    let work = std::env::temp_dir().join(format!(
        "vdyn-fmu-{}-{}-{}",
        spec.model,
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    std::fs::create_dir_all(&work).map_err(io(&work))?;
    let mut files: Vec<(String, String)> = sources.to_vec();
    files.push(("fmi2_wrapper.c".into(), WRAPPER.into()));
    files.push(("vdyn_fmu_model.h".into(), binding_header(spec)));
    for (name, text) in HEADERS {
        files.push((name.into(), text.into()));
    }
    let so = work.join(format!("{}.so", spec.model));
    compile_shared(&work, &files, &so)?;
    let binary = std::fs::read(&so).map_err(io(&so))?;
    std::fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    let fmu = out_dir.join(format!("{}.fmu", spec.model));
    let file = std::fs::File::create(&fmu).map_err(io(&fmu))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let zip_error = |e: zip::result::ZipError| FmuError::Io {
        path: fmu.clone(),
        source: std::io::Error::other(e),
    };
    let mut add = |name: &str, bytes: &[u8]| -> Result<(), FmuError> {
        zip.start_file(name, options).map_err(zip_error)?;
        zip.write_all(bytes).map_err(io(&fmu))
    };
    add("modelDescription.xml", model_description(spec).as_bytes())?;
    add(&format!("binaries/linux64/{}.so", spec.model), &binary)?;
    for (name, text) in &files {
        add(&format!("sources/{name}"), text.as_bytes())?;
    }
    add(
        "documentation/licenses/fmi2-headers.txt",
        HEADERS_LICENSE.as_bytes(),
    )?;
    zip.finish().map_err(zip_error)?;
    std::fs::remove_dir_all(&work).ok();
    Ok(fmu)
}
