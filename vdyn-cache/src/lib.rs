//! Compiled models on demand (DESIGN §5, §7): `vdyn sim|bench MODEL --solver generated` of a
//! model that `vdyn-generated` has no module for. The model's C (vdyn-gen's C printer, bit
//! for bit the generated Rust's arithmetic) and the C runtime (vdyn-runtime/c, embedded in
//! vdyn-gen) are compiled by the system C compiler (`$CC` or `cc`, the flags of the FMU build:
//! [`vdyn_gen::fmu::compile_shared`]) into a shared library in a cache directory, loaded with
//! `libloading`, and stepped through the [`Dynamics`] trait the generic solver and the
//! generated Rust implement: every maneuver, metric, event and CSV runs on it unchanged.
//!
//! The cache ([`cache_dir`]): one folder per [`cache_key`] (the plan's fingerprint, the
//! compiler, its flags, vdyn's version, the C runtime and the loader's ABI), holding
//! `lib<model>.so` and the C it was built from. A miss builds into a temporary folder inside
//! the cache and renames it into place (atomic: a reader sees a whole library or none),
//! under an exclusive lock on `<key>.lock` so that concurrent runs compile a key once; a hit
//! only loads. The library's `<model>_model_api()` (`vdyn_model_api`, vdyn_model.h) gives
//! the sizes, member offsets and functions the loader needs without the model's header.

use std::ffi::{c_char, c_int, c_ulong, c_void, CStr};
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use vdyn_formulation::model::Model;
use vdyn_gen::codegen::plan::Plan;
use vdyn_gen::fmu::{c_compiler, compile_shared, model_c_sources, CompileError, C_FLAGS};
use vdyn_runtime::error::{Name, NonFiniteQuantity};
use vdyn_runtime::physical::BodyDefect;
use vdyn_runtime::{Dynamics, InputSample, SolverError, StepReport};

/// `VDYN_MODEL_API_VERSION` of vdyn_model.h: the layout of [`ModelApi`].
pub const MODEL_API_VERSION: c_int = 2;

/// What goes wrong getting a compiled model.
#[derive(Debug, thiserror::Error)]
pub enum CacheError {
    #[error("the C backend cannot compile model `{model}`: {reason}; `--solver generic` runs it")]
    Unsupported { model: String, reason: String },
    #[error(
        "compiling model `{model}` needs a C compiler: {source}. `--solver generic` runs \
         without one"
    )]
    NoCompiler { model: String, source: CompileError },
    #[error("compiling model `{model}`: {source}")]
    Compile { model: String, source: CompileError },
    #[error("the compile cache {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("no compile cache folder: set --cache-dir, $VDYN_CACHE, $XDG_CACHE_HOME or $HOME")]
    NoCacheDir,
    #[error("loading the compiled model {path}: {reason}")]
    Load { path: PathBuf, reason: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CacheError + '_ {
    move |source| CacheError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The cache folder: `explicit` (`--cache-dir`), else `$VDYN_CACHE`, else
/// `$XDG_CACHE_HOME/vdyn`, else `~/.cache/vdyn`.
pub fn cache_dir(explicit: Option<&Path>) -> Result<PathBuf, CacheError> {
    let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
    if let Some(dir) = explicit {
        return Ok(dir.to_path_buf());
    }
    if let Some(dir) = var("VDYN_CACHE") {
        return Ok(PathBuf::from(dir));
    }
    if let Some(dir) = var("XDG_CACHE_HOME") {
        return Ok(PathBuf::from(dir).join("vdyn"));
    }
    var("HOME")
        .map(|home| PathBuf::from(home).join(".cache").join("vdyn"))
        .ok_or(CacheError::NoCacheDir)
}

/// FNV-1a 64 over `parts` (each followed by a separator byte): the cache key's hash (the
/// plan's own fingerprint is FNV-1a too; no cryptographic strength is needed, the key only
/// has to change with what the library is made of).
fn fnv(parts: &[&[u8]]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325_u64;
    for part in parts {
        for b in part.iter().chain(&[0xff]) {
            h = (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// The cache key of `plan`'s library: a hash of the plan's structure fingerprint (what the
/// kernels are specialised on, not the numbers), the C compiler and its flags, vdyn's version, the C runtime's text
/// and the loader's ABI version. The one place the key is made.
pub fn cache_key(plan: &Plan) -> String {
    // The structure only (DESIGN §5): the numbers are set at run time
    // (`<m>_params_from_values`), so a changed stiffness reuses the library.
    let fingerprint = plan.structure_fingerprint().to_le_bytes();
    let compiler = c_compiler();
    let flags = C_FLAGS.join(" ");
    let runtime: Vec<&[u8]> = vdyn_gen::fmu::C_RUNTIME
        .iter()
        .flat_map(|(name, text)| [name.as_bytes(), text.as_bytes()])
        .collect();
    let api = MODEL_API_VERSION.to_le_bytes();
    let mut parts: Vec<&[u8]> = vec![
        &fingerprint,
        compiler.as_bytes(),
        flags.as_bytes(),
        env!("CARGO_PKG_VERSION").as_bytes(),
        &api,
    ];
    parts.extend(runtime);
    format!("{:016x}", fnv(&parts))
}

/// `vdyn_status` of vdyn_model.h.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
struct Status {
    code: c_int,
    iterations: c_int,
    delta_norm: f64,
    substeps: c_int,
    index: c_int,
}

type EvaluateKernel = unsafe extern "C" fn(
    params: *const c_void,
    q: *const f64,
    qd: *const f64,
    inputs: *const c_void,
    matrices: *mut c_void,
    table_exits: *mut c_ulong,
);
type NameFn = unsafe extern "C" fn(k: c_int) -> *const c_char;

/// `vdyn_model_api` of vdyn_model.h, member for member.
#[repr(C)]
struct ModelApi {
    version: c_int,
    name: *const c_char,
    fingerprint: u64,
    structure_fingerprint: u64,
    n_values: usize,
    nq: c_int,
    ni: c_int,
    no: c_int,
    ntables: c_int,
    nb: c_int,
    params_size: usize,
    state_size: usize,
    inputs_size: usize,
    matrices_size: usize,
    state_t: usize,
    state_q: usize,
    state_qd: usize,
    state_qdd: usize,
    state_table_clamps: usize,
    state_recovered_steps: usize,
    state_table_exits: usize,
    inputs_value: usize,
    inputs_rate: usize,
    inputs_accel: usize,
    mass_offset: usize,
    forces_offset: usize,
    stiffness_offset: usize,
    damping_offset: usize,
    params_invalid_body: usize,
    params_body_defect: usize,
    params_dt: usize,
    params_max_iterations: usize,
    params_tolerance: usize,
    params_max_halvings: usize,
    params_road: usize,
    default_params: unsafe extern "C" fn(params: *mut c_void),
    params_from_values:
        unsafe extern "C" fn(params: *mut c_void, values: *const f64, n: usize) -> c_int,
    precompute: unsafe extern "C" fn(params: *mut c_void),
    initial_acceleration: unsafe extern "C" fn(
        state: *mut c_void,
        params: *const c_void,
        inputs: *const c_void,
        matrices: *mut c_void,
    ) -> c_int,
    step: unsafe extern "C" fn(
        state: *mut c_void,
        params: *const c_void,
        inputs: *const c_void,
        matrices: *mut c_void,
        y: *mut f64,
    ) -> Status,
    evaluate: EvaluateKernel,
    coordinate_name: NameFn,
    input_name: NameFn,
    body_name: NameFn,
    table_name: NameFn,
}

/// A model's shared library, loaded: what a [`CompiledSimulation`] steps. Shared (`Arc`) by
/// every simulation of the run; unloaded when the last one is dropped.
pub struct CompiledModel {
    /// The library file.
    pub path: PathBuf,
    /// Whether this call compiled it (a cache miss).
    pub compiled: bool,
    api: &'static ModelApi,
    /// The model file's numbers (`Plan::parameter_values`), its integrator settings and flat
    /// road: what every simulation's params are set from. The tables' coefficients of the
    /// params point into `values`, which lives as long as the library.
    values: Vec<f64>,
    settings: vdyn_formulation::model::IntegratorSettings,
    road: Option<[f64; 4]>,
    coordinates: Vec<String>,
    inputs: Vec<String>,
    bodies: Vec<String>,
    tables: Vec<String>,
    // Last: dropped after everything that points into it.
    _library: libloading::Library,
}

impl std::fmt::Debug for CompiledModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompiledModel")
            .field("path", &self.path)
            .field("compiled", &self.compiled)
            .finish_non_exhaustive()
    }
}

// SAFETY: after loading nothing in a `CompiledModel` changes: the API struct is the
// library's static const data, the library stays loaded while the value lives, and the
// generated C and the C runtime are reentrant (no mutable globals: the `.data`/`.bss` check
// of tests/c_backend.rs), every call working on the caller's own structs only.
unsafe impl Send for CompiledModel {}
unsafe impl Sync for CompiledModel {}

impl PartialEq for CompiledModel {
    fn eq(&self, other: &Self) -> bool {
        self.path == other.path
    }
}

impl Eq for CompiledModel {}

/// The names `name(0 .. n)` of a library's name function.
fn names(name: NameFn, n: c_int) -> Vec<String> {
    (0..n)
        .map(|k| {
            // SAFETY: the generated name functions return NULL or a static C string.
            let p = unsafe { name(k) };
            if p.is_null() {
                String::new()
            } else {
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        })
        .collect()
}

impl CompiledModel {
    /// Loads `path` and checks its `<module>_model_api()` against the structure fingerprint
    /// and the number of values of `plan` and the loader's ABI version.
    fn load(
        path: &Path,
        module: &str,
        plan: &Plan,
        settings: &vdyn_formulation::model::IntegratorSettings,
    ) -> Result<CompiledModel, CacheError> {
        let fingerprint = plan.structure_fingerprint();
        let values = plan.parameter_values();
        let fail = |reason: String| CacheError::Load {
            path: path.to_path_buf(),
            reason,
        };
        // SAFETY: the library is one vdyn built from generated C: its initialisers are the C
        // runtime's (none) and the symbol has the type the C printer writes.
        let library = unsafe { libloading::Library::new(path) }.map_err(|e| fail(e.to_string()))?;
        let symbol = format!("{module}_model_api");
        let api: *const ModelApi = unsafe {
            let entry: libloading::Symbol<unsafe extern "C" fn() -> *const ModelApi> = library
                .get(symbol.as_bytes())
                .map_err(|e| fail(e.to_string()))?;
            entry()
        };
        if api.is_null() {
            return Err(fail(format!("{symbol}() returned NULL")));
        }
        // SAFETY: a static const struct of the library, which `_library` keeps loaded for as
        // long as the reference lives (the struct owns both).
        let api: &'static ModelApi = unsafe { &*api };
        if api.version != MODEL_API_VERSION {
            return Err(fail(format!(
                "model API version {}, this vdyn loads {MODEL_API_VERSION}",
                api.version
            )));
        }
        if api.structure_fingerprint != fingerprint || api.n_values != values.len() {
            return Err(fail(format!(
                "structure fingerprint {:#x} with {} values, the model's is {fingerprint:#x} \
                 with {}",
                api.structure_fingerprint,
                api.n_values,
                values.len()
            )));
        }
        let road = match plan.road.as_ref().map(|r| &r.config) {
            Some(vdyn_formulation::road::RoadConfig::Flat {
                height0,
                slope,
                bank,
                mu,
                ..
            }) => Some([*height0, *slope, *bank, *mu]),
            _ => None,
        };
        Ok(CompiledModel {
            path: path.to_path_buf(),
            compiled: false,
            coordinates: names(api.coordinate_name, api.nq),
            inputs: names(api.input_name, api.ni),
            bodies: names(api.body_name, api.nb),
            tables: names(api.table_name, api.ntables),
            api,
            values,
            settings: *settings,
            road,
            _library: library,
        })
    }

    /// Generalised coordinates.
    pub fn nq(&self) -> usize {
        self.api.nq.max(0) as usize
    }

    /// Inputs.
    pub fn ni(&self) -> usize {
        self.api.ni.max(0) as usize
    }
}

/// The compiled library of `model` from the cache `cache` ([`cache_dir`]), compiling it on a
/// miss (one line on stderr: `compiled MODEL into DIR in X s`; nothing on a hit).
pub fn compiled_model(model: &Model, cache: &Path) -> Result<Arc<CompiledModel>, CacheError> {
    let cache = &std::path::absolute(cache).map_err(io(cache))?;
    let module = vdyn_gen::codegen::module_name(model);
    let unsupported = |reason: String| CacheError::Unsupported {
        model: model.name.clone(),
        reason,
    };
    let analysis = vdyn_gen::analysis::Analysis::new(model);
    let plan = vdyn_gen::codegen::plan(model, &analysis, &model.name)
        .map_err(|e| unsupported(e.to_string()))?;
    // refused by name before any cache lookup: a cached library of the same structure would
    // run a model the C backend cannot (its road is structure-free run-time data)
    vdyn_gen::codegen::c_printer::c_runtime_supports(&plan)
        .map_err(|e| unsupported(e.to_string()))?;
    let key = cache_key(&plan);
    let dir = cache.join(format!("{module}-{key}"));
    let library = dir.join(format!("lib{module}.so"));
    if library.exists() {
        if let Ok(m) = CompiledModel::load(&library, &module, &plan, &model.integrator) {
            return Ok(Arc::new(m));
        }
    }
    std::fs::create_dir_all(cache).map_err(io(cache))?;
    // One compiler per key at a time: a second run waits here, then finds the library.
    let lock_path = cache.join(format!("{module}-{key}.lock"));
    let lock = File::create(&lock_path).map_err(io(&lock_path))?;
    lock.lock().map_err(io(&lock_path))?;
    if library.exists() {
        if let Ok(m) = CompiledModel::load(&library, &module, &plan, &model.integrator) {
            return Ok(Arc::new(m));
        }
        // a library that does not load (another vdyn's, a broken file): built again
        std::fs::remove_dir_all(&dir).map_err(io(&dir))?;
    }
    let start = Instant::now();
    let sources = model_c_sources(&plan).map_err(|e| unsupported(e.to_string()))?;
    let work = cache.join(format!(".build-{module}-{key}-{}", std::process::id()));
    if work.exists() {
        std::fs::remove_dir_all(&work).map_err(io(&work))?;
    }
    std::fs::create_dir_all(&work).map_err(io(&work))?;
    let built = work.join(format!("lib{module}.so"));
    let compiled = compile_shared(&work, &sources, &built);
    if let Err(source) = compiled {
        std::fs::remove_dir_all(&work).ok();
        let model = model.name.clone();
        return Err(match source {
            CompileError::NoCompiler { .. } => CacheError::NoCompiler { model, source },
            source => CacheError::Compile { model, source },
        });
    }
    std::fs::rename(&work, &dir).map_err(io(&dir))?;
    drop(lock);
    eprintln!(
        "compiled {} into {} in {:.1} s",
        model.name,
        dir.display(),
        start.elapsed().as_secs_f64()
    );
    let mut m = CompiledModel::load(&library, &module, &plan, &model.integrator)?;
    m.compiled = true;
    Ok(Arc::new(m))
}

/// A zeroed buffer for a C struct of `size` bytes, 8-byte aligned (the structs hold doubles,
/// ints and pointers).
fn buffer(size: usize) -> Vec<f64> {
    vec![0.0; size.div_ceil(8).max(1)]
}

/// A compiled model ready to step: the library's params, state, inputs and matrices structs.
pub struct CompiledSimulation {
    model: Arc<CompiledModel>,
    params: Vec<f64>,
    state: Vec<f64>,
    inputs: Vec<f64>,
    matrices: Vec<f64>,
}

impl std::fmt::Debug for CompiledSimulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompiledSimulation")
            .field("model", &self.model)
            .field("t", &self.time())
            .finish_non_exhaustive()
    }
}

/// Sets up the parameters struct `params` of `model`: the model file's numbers
/// (`<m>_params_from_values` of its parameter values, which precomputes), its integrator
/// settings and its flat road. The one place the numbers are set.
fn set_up_parameters(model: &CompiledModel, params: &mut [f64]) -> Result<(), SolverError> {
    let api = model.api;
    let p: *mut u8 = params.as_mut_ptr().cast();
    let s = &model.settings;
    // SAFETY: `params` holds `params_size` bytes (`buffer`) and the offsets are the library's
    // own `<m>_params` members; `values` has `n_values` entries (checked by `load`) and lives
    // in `model`, as long as the params that point into it.
    unsafe {
        (api.default_params)(p.cast());
        let code = (api.params_from_values)(p.cast(), model.values.as_ptr(), model.values.len());
        if code != 0 {
            // `load` checked the count; a non-zero code is a folded entry given non-zero,
            // which the structure fingerprint rules out: refused rather than run wrong
            return Err(SolverError::InvalidModel(format!(
                "{}: the library refused the model file's numbers (code {code})",
                model.path.display()
            )));
        }
        *p.add(api.params_dt).cast::<f64>() = s.dt;
        *p.add(api.params_max_iterations).cast::<c_int>() = s.max_iterations as c_int;
        *p.add(api.params_tolerance).cast::<f64>() = s.tolerance;
        *p.add(api.params_max_halvings).cast::<c_int>() = s.max_halvings as c_int;
        if let (Some(road), true) = (model.road, api.params_road != usize::MAX) {
            std::ptr::copy_nonoverlapping(road.as_ptr(), p.add(api.params_road).cast(), 4);
        }
        (api.precompute)(p.cast());
    }
    Ok(())
}

impl CompiledSimulation {
    /// The state at `t, q, q̇` with `q̈₀` from `M q̈ = Q`, the model file's parameters (as
    /// `vdyn_runtime::compiled::Simulation::new`): refuses non-finite state entries or inputs
    /// and bodies whose mass or inertia is not a rigid body's.
    pub fn new(
        model: Arc<CompiledModel>,
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<CompiledSimulation, SolverError> {
        let api = model.api;
        let (nq, ni) = (model.nq(), model.ni());
        for (what, v, quantity) in [
            ("q", q, NonFiniteQuantity::Position),
            ("qd", qd, NonFiniteQuantity::Rate),
        ] {
            if v.len() != nq {
                return Err(SolverError::Dimension {
                    what,
                    expected: nq,
                    found: v.len(),
                });
            }
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                return Err(SolverError::NonFinite {
                    quantity,
                    coordinate: Some(Name::Owned(model.coordinates[k].clone())),
                    element: None,
                    t,
                    iteration: None,
                });
            }
        }
        if inputs.len() != ni {
            return Err(SolverError::Dimension {
                what: "inputs",
                expected: ni,
                found: inputs.len(),
            });
        }
        let mut params = buffer(api.params_size);
        set_up_parameters(&model, &mut params)?;
        let mut simulation = CompiledSimulation {
            params,
            state: buffer(api.state_size),
            inputs: buffer(api.inputs_size),
            matrices: buffer(api.matrices_size),
            model,
        };
        simulation.parameter_error()?;
        simulation.set_inputs(inputs, t)?;
        let s = simulation.state_mut_ptr();
        // SAFETY: offsets of the library's own `<m>_state`, inside `state_size` bytes.
        unsafe {
            *s.add(api.state_t).cast::<f64>() = t;
            std::ptr::copy_nonoverlapping(q.as_ptr(), s.add(api.state_q).cast(), nq);
            std::ptr::copy_nonoverlapping(qd.as_ptr(), s.add(api.state_qd).cast(), nq);
        }
        let code = unsafe {
            (api.initial_acceleration)(
                s.cast(),
                simulation.params.as_ptr().cast(),
                simulation.inputs.as_ptr().cast(),
                simulation.matrices.as_mut_ptr().cast(),
            )
        };
        if code != 0 {
            let k = simulation.qdd().iter().position(|x| !x.is_finite());
            return Err(SolverError::NonFinite {
                quantity: NonFiniteQuantity::InitialAcceleration,
                coordinate: k.map(|k| simulation.coordinate(k)),
                element: None,
                t,
                iteration: None,
            });
        }
        Ok(simulation)
    }

    /// The library the simulation runs.
    pub fn model(&self) -> &Arc<CompiledModel> {
        &self.model
    }

    fn coordinate(&self, k: usize) -> Name {
        Name::Owned(self.model.coordinates.get(k).cloned().unwrap_or_default())
    }

    fn state_ptr(&self) -> *const u8 {
        self.state.as_ptr().cast()
    }

    fn state_mut_ptr(&mut self) -> *mut u8 {
        self.state.as_mut_ptr().cast()
    }

    /// `n` doubles of a struct at byte `offset`.
    fn doubles(buffer: &[f64], offset: usize, n: usize) -> &[f64] {
        // SAFETY: offsets and sizes of the library's own structs, inside the buffer; every
        // double member is 8-byte aligned in a C struct the buffer aligns to 8.
        unsafe { std::slice::from_raw_parts(buffer.as_ptr().cast::<u8>().add(offset).cast(), n) }
    }

    /// The error of the body the parameters' `invalid_body` names, if any.
    fn parameter_error(&self) -> Result<(), SolverError> {
        let api = self.model.api;
        let p = self.params.as_ptr().cast::<u8>();
        // SAFETY: ints of the library's `<m>_params`.
        let (index, defect) = unsafe {
            (
                *p.add(api.params_invalid_body).cast::<c_int>(),
                *p.add(api.params_body_defect).cast::<c_int>(),
            )
        };
        if index < 0 {
            return Ok(());
        }
        let index = index as usize;
        Err(SolverError::InvalidParameter {
            index,
            name: Name::Owned(self.model.bodies.get(index).cloned().unwrap_or_default()),
            defect: body_defect(defect),
        })
    }

    /// Writes the inputs into the library's `<m>_inputs`; a non-finite one is refused.
    fn set_inputs(&mut self, inputs: &[InputSample], t: f64) -> Result<(), SolverError> {
        let api = self.model.api;
        if inputs.len() != self.model.ni() {
            return Err(SolverError::Dimension {
                what: "inputs",
                expected: self.model.ni(),
                found: inputs.len(),
            });
        }
        if let Some(index) = vdyn_runtime::physical::first_non_finite_input(inputs) {
            let s = inputs[index];
            return Err(SolverError::NonFiniteInput {
                index,
                name: Name::Owned(self.model.inputs[index].clone()),
                value: s.value,
                rate: s.rate,
                accel: s.accel,
                t,
            });
        }
        let u = self.inputs.as_mut_ptr().cast::<u8>();
        for (i, s) in inputs.iter().enumerate() {
            // SAFETY: max(ni, 1) doubles each of the library's `<m>_inputs`.
            unsafe {
                *u.add(api.inputs_value).cast::<f64>().add(i) = s.value;
                *u.add(api.inputs_rate).cast::<f64>().add(i) = s.rate;
                *u.add(api.inputs_accel).cast::<f64>().add(i) = s.accel;
            }
        }
        Ok(())
    }

    /// The per-table range exits of the state (`c_ulong`, u64 on the LP64 targets the
    /// cache builds for).
    fn table_exits(&self) -> &[u64] {
        let n = self.model.tables.len();
        const _: () = assert!(std::mem::size_of::<c_ulong>() == std::mem::size_of::<u64>());
        // SAFETY: ntables (at least one entry) unsigned longs of the library's `<m>_state`.
        unsafe {
            std::slice::from_raw_parts(
                self.state_ptr()
                    .add(self.model.api.state_table_exits)
                    .cast(),
                n,
            )
        }
    }

    /// The error of a C step status that is not a step (`code` > 1 and not RECOVERED).
    fn status_error(&self, status: Status, t: f64) -> SolverError {
        let index = usize::try_from(status.index).ok();
        let iteration = status.iterations.max(0) as usize;
        match status.code {
            // VDYN_NON_FINITE: `index` the coordinate that turned non-finite
            2 => SolverError::NonFinite {
                quantity: NonFiniteQuantity::Position,
                coordinate: index.map(|k| self.coordinate(k)),
                element: None,
                t,
                iteration: Some(iteration),
            },
            // VDYN_BAD_PARAMETER: the params' invalid_body
            7 => self
                .parameter_error()
                .err()
                .unwrap_or(SolverError::InvalidModel("a body is not physical".into())),
            // VDYN_TABLE_RANGE: `index` the table that stopped the step (the C step does not
            // report the argument: its table's range is in the model file)
            8 => SolverError::TableRange {
                table: index
                    .and_then(|k| self.model.tables.get(k).cloned())
                    .unwrap_or_default(),
                variable: "its argument".into(),
                value: 0.0,
                min: 0.0,
                max: 0.0,
                t,
            },
            // VDYN_DIVERGED
            _ => SolverError::Diverged {
                t,
                iteration,
                reason: format!(
                    "the Newton correction ran away or the tangent is singular (compiled C \
                     step, status {}, last correction {:.3e})",
                    status.code, status.delta_norm
                ),
                residual_norm: None,
                coordinate: index.map(|k| self.coordinate(k).into_owned()),
            },
        }
    }
}

/// The body defect of a `VDYN_BODY_*` code (vdyn_model.h).
fn body_defect(code: c_int) -> BodyDefect {
    match code {
        2 => BodyDefect::MassNotPositive { mass: f64::NAN },
        3 => BodyDefect::InertiaNotSymmetric,
        4 => BodyDefect::InertiaNotPositiveDefinite,
        5 => BodyDefect::TriangleInequality,
        _ => BodyDefect::NonFinite,
    }
}

impl Dynamics for CompiledSimulation {
    fn nq(&self) -> usize {
        self.model.nq()
    }

    fn ni(&self) -> usize {
        self.model.ni()
    }

    fn time(&self) -> f64 {
        Self::doubles(&self.state, self.model.api.state_t, 1)[0]
    }

    fn q(&self) -> &[f64] {
        Self::doubles(&self.state, self.model.api.state_q, self.model.nq())
    }

    fn qd(&self) -> &[f64] {
        Self::doubles(&self.state, self.model.api.state_qd, self.model.nq())
    }

    fn qdd(&self) -> &[f64] {
        Self::doubles(&self.state, self.model.api.state_qdd, self.model.nq())
    }

    /// One step of the library's `<m>_step` (the C runtime's vdyn_step: the trapezoidal
    /// Newton step with step recovery). The C status has no residual norm: the report's is
    /// 0.
    fn step(&mut self, inputs: &[InputSample]) -> Result<StepReport, SolverError> {
        let api = self.model.api;
        let t = self.time();
        // SAFETY: a double of the library's `<m>_params` (its first member, dt)
        let dt = self.params[0];
        self.set_inputs(inputs, t + dt)?;
        let state = self.state.as_mut_ptr().cast();
        // SAFETY: the library's own structs, sized by it.
        let status = unsafe {
            (api.step)(
                state,
                self.params.as_ptr().cast(),
                self.inputs.as_ptr().cast(),
                self.matrices.as_mut_ptr().cast(),
                std::ptr::null_mut(),
            )
        };
        match status.code {
            0 | 1 | 5 => Ok(StepReport {
                iterations: status.iterations.max(0) as usize,
                converged: status.code != 1,
                residual_norm: 0.0,
                delta_norm: status.delta_norm,
                substeps: status.substeps.max(1) as usize,
            }),
            6 => {
                // refused by the library (the loader checked first: not reached)
                Err(SolverError::InvalidModel("a non-finite input".into()))
            }
            _ => Err(self.status_error(status, t + dt)),
        }
    }

    fn table_clamps(&self) -> u64 {
        self.table_exits().iter().sum()
    }

    fn table_range_exits(&self) -> Vec<(String, u64)> {
        self.model
            .tables
            .iter()
            .cloned()
            .zip(self.table_exits().iter().copied())
            .collect()
    }

    fn evaluate(&mut self, inputs: &[InputSample]) -> Result<(), SolverError> {
        let api = self.model.api;
        self.set_inputs(inputs, self.time())?;
        let s = self.state.as_mut_ptr().cast::<u8>();
        // SAFETY: the library's own structs and offsets.
        unsafe {
            (api.evaluate)(
                self.params.as_ptr().cast(),
                s.add(api.state_q).cast(),
                s.add(api.state_qd).cast(),
                self.inputs.as_ptr().cast(),
                self.matrices.as_mut_ptr().cast(),
                s.add(api.state_table_exits).cast(),
            );
        }
        Ok(())
    }

    fn matrices(
        &self,
        mass: &mut [f64],
        forces: &mut [f64],
        stiffness: &mut [f64],
        damping: &mut [f64],
    ) -> Result<(), SolverError> {
        let api = self.model.api;
        let nq = self.model.nq();
        vdyn_runtime::dynamics::check_matrix_buffers(nq, mass, forces, stiffness, damping)?;
        let m = &self.matrices;
        mass.copy_from_slice(Self::doubles(m, api.mass_offset, nq * nq));
        forces.copy_from_slice(Self::doubles(m, api.forces_offset, nq));
        stiffness.copy_from_slice(Self::doubles(m, api.stiffness_offset, nq * nq));
        damping.copy_from_slice(Self::doubles(m, api.damping_offset, nq * nq));
        Ok(())
    }
}
