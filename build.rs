//! Builds the generated C models (`generated/c/*.c`) and the C runtime they call
//! (`vdyn-runtime/c/*.c`) into one static library for `vdyn bench` and the C-vs-Rust tests,
//! and writes their Rust FFI declarations (`$OUT_DIR/c_models.rs`) from the headers'
//! `#define`s. The package has no library target, so the link line reaches every target
//! (the binary and `tests/*.rs`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `#define <UP>_<what> n` of a generated header.
fn define(header: &str, up: &str, what: &str) -> usize {
    let key = format!("#define {up}_{what} ");
    header
        .lines()
        .find_map(|l| l.strip_prefix(&key))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("generated header of `{up}` lacks `{key}`"))
}

/// `#define <UP>_FINGERPRINT 0x<16 hex digits>ULL` of a generated header.
fn fingerprint(header: &str, up: &str) -> u64 {
    let key = format!("#define {up}_FINGERPRINT 0x");
    header
        .lines()
        .find_map(|l| l.strip_prefix(&key))
        .and_then(|v| u64::from_str_radix(v.trim().strip_suffix("ULL")?, 16).ok())
        .unwrap_or_else(|| panic!("generated header of `{up}` lacks `{key}…ULL`"))
}

fn sorted_files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == ext))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    let models_dir = root.join("generated/c");
    let runtime_dir = root.join("vdyn-runtime/c");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=generated/c");
    println!("cargo:rerun-if-changed=vdyn-runtime/c");

    let mut shim = String::from(
        "/* Sizes of the generated parameter structs, for the Rust side (build.rs). */\n\
         #include <stddef.h>\n",
    );
    let mut bindings = String::from(
        "// Written by build.rs from generated/c/*.h: FFI declarations of the generated C models.\n\
         use std::os::raw::{c_char, c_int, c_ulong};\n\
         use vdyn_formulation::InputSample;\n\n\
         /// What a C step returned (`<m>_status`).\n\
         #[repr(C)]\n#[derive(Debug, Clone, Copy, PartialEq)]\n\
         pub struct Status { pub code: c_int, pub iterations: c_int, pub delta_norm: f64, pub substeps: c_int, pub index: c_int }\n\n\
         /// The C runtime's `vdyn_table` (vdyn_runtime.h), to read or set a table's mode.\n\
         #[repr(C)]\n#[derive(Debug)]\n\
         pub struct Table { pub nvars: c_int, pub noutputs: c_int, pub start: [f64; 2], pub step: [f64; 2], pub len: [c_int; 2], pub coefficients: *const f64, pub extrapolate: c_int }\n\n\
         /// One generated C model behind a uniform interface (the bench and the tests).\n\
         pub trait CModel {\n\
         \x20   fn nq(&self) -> usize;\n\
         \x20   fn ni(&self) -> usize;\n\
         \x20   /// `<m>_init`: returns its code.\n\
         \x20   fn init(&mut self, inputs: &[InputSample], speed: f64) -> i32;\n\
         \x20   fn set_state(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64]);\n\
         \x20   /// `<m>_step` with the inputs at `t + dt`.\n\
         \x20   fn step(&mut self, inputs: &[InputSample]) -> Status;\n\
         \x20   fn time(&self) -> f64;\n\
         \x20   fn q(&self) -> &[f64];\n\
         \x20   fn qd(&self) -> &[f64];\n\
         \x20   fn qdd(&self) -> &[f64];\n\
         \x20   /// `<m>_evaluate` at `q, q̇`: `(M, Q, K, C)` row-major.\n\
         \x20   fn evaluate(&self, q: &[f64], qd: &[f64], inputs: &[InputSample]) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);\n\
         \x20   /// Stage kernel `stage` (0 `<m>_mass_matrix`, 1 `<m>_generalized_forces`, 2 `<m>_tangent_matrices`)\n\
         \x20   /// into zeroed matrices: `(M, Q, K, C)` row-major.\n\
         \x20   fn stage(&self, stage: usize, q: &[f64], qd: &[f64], inputs: &[InputSample]) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);\n\
         \x20   /// Body `b`'s mass and inertia written into the parameter struct, then `<m>_precompute`\n\
         \x20   /// (which checks them): `(invalid_body, body_defect)` of the struct afterwards.\n\
         \x20   fn set_body(&mut self, b: usize, mass: f64, inertia: &[f64; 9]) -> (i32, i32);\n\
         \x20   /// Body `b`'s mass and inertia in the parameter struct.\n\
         \x20   fn body(&self, b: usize) -> (f64, [f64; 9]);\n\
         \x20   /// Gravity written into the parameter struct, then `<m>_precompute`.\n\
         \x20   fn set_gravity(&mut self, g: [f64; 3]);\n\
         \x20   /// Per table (`<m>_table_name`, plan order), `state.table_exits`.\n\
         \x20   fn table_exits(&self) -> Vec<(String, u64)>;\n\
         \x20   /// `state.table_clamps`: the sum of the per-table exits.\n\
         \x20   fn table_clamps(&self) -> u64;\n\
         \x20   /// Sets the `extrapolate` mode of table `k` in the parameters (`<m>_table`); false: no such table.\n\
         \x20   fn set_extrapolate(&mut self, k: usize, mode: i32) -> bool;\n\
         \x20   /// `<m>_params_from_values` with a copy of `values` the model keeps (the tables point into it):\n\
         \x20   /// 0, or its error code (the parameters unchanged).\n\
         \x20   fn set_values(&mut self, values: &[f64]) -> i32;\n\
         \x20   /// The integrator settings of the parameter struct (`dt`, `max_iterations`, `tolerance`, `max_halvings`).\n\
         \x20   fn set_settings(&mut self, dt: f64, max_iterations: usize, tolerance: f64, max_halvings: usize);\n\
         }\n\n",
    );
    let mut registry = String::new();
    let mut fingerprints = String::new();
    let mut structures = String::new();
    let mut names = Vec::new();
    for header_path in sorted_files(&models_dir, "h") {
        let stem = header_path
            .file_stem()
            .and_then(|s| s.to_str())
            .expect("utf-8 file name")
            .to_string();
        let header = std::fs::read_to_string(&header_path).expect("readable header");
        let up = stem.to_ascii_uppercase();
        let (nq, ni, nt, ntables) = (
            define(&header, &up, "NQ"),
            define(&header, &up, "NI"),
            define(&header, &up, "NT"),
            define(&header, &up, "N_TABLES"),
        );
        let _ = writeln!(
            shim,
            "#include \"{stem}.h\"\nsize_t vdyn_c_{stem}_params_size(void);\n\
             size_t vdyn_c_{stem}_params_size(void) {{ return sizeof({stem}_params); }}\n\
             double *vdyn_c_{stem}_mass({stem}_params *p);\n\
             double *vdyn_c_{stem}_mass({stem}_params *p) {{ return p->mass; }}\n\
             double *vdyn_c_{stem}_inertia({stem}_params *p);\n\
             double *vdyn_c_{stem}_inertia({stem}_params *p) {{ return &p->inertia[0][0]; }}\n\
             int *vdyn_c_{stem}_invalid_body({stem}_params *p);\n\
             int *vdyn_c_{stem}_invalid_body({stem}_params *p) {{ return &p->invalid_body; }}\n\
             int *vdyn_c_{stem}_body_defect({stem}_params *p);\n\
             int *vdyn_c_{stem}_body_defect({stem}_params *p) {{ return &p->body_defect; }}\n\
             double *vdyn_c_{stem}_gravity({stem}_params *p);\n\
             double *vdyn_c_{stem}_gravity({stem}_params *p) {{ return p->gravity; }}\n\
             void vdyn_c_{stem}_set_settings({stem}_params *p, double dt, int it, double tol, int h);\n\
             void vdyn_c_{stem}_set_settings({stem}_params *p, double dt, int it, double tol, int h) \
             {{ p->dt = dt; p->max_iterations = it; p->tolerance = tol; p->max_halvings = h; }}"
        );
        let tyres = if nt > 0 {
            format!(
                "pub tyre_wheel: [[f64; {}]; {nt}], pub tyre_out: [[f64; {}]; {nt}],",
                19, 22
            )
        } else {
            String::new()
        };
        let ni1 = ni.max(1);
        let ntables1 = ntables.max(1);
        let _ = write!(
            bindings,
            r#"#[allow(dead_code)]
pub mod {stem} {{
    use super::*;
    pub const NQ: usize = {nq};
    pub const NI: usize = {ni};
    #[repr(C)]
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct State {{ pub t: f64, pub q: [f64; NQ], pub qd: [f64; NQ], pub qdd: [f64; NQ], pub table_clamps: c_ulong, pub recovered_steps: c_ulong, pub table_exits: [c_ulong; {ntables1}] }}
    pub const N_TABLES: usize = {ntables};
    #[repr(C)]
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Inputs {{ pub value: [f64; {ni1}], pub rate: [f64; {ni1}], pub accel: [f64; {ni1}] }}
    #[repr(C)]
    pub struct Outputs {{ pub y: [f64; 1] }}
    #[repr(C)]
    #[derive(Debug, Clone, Copy)]
    pub struct Matrices {{ pub mass: [[f64; NQ]; NQ], pub forces: [f64; NQ], pub stiffness: [[f64; NQ]; NQ], pub damping: [[f64; NQ]; NQ], {tyres} }}
    extern "C" {{
        fn {stem}_default_params(p: *mut u64);
        fn {stem}_params_from_values(p: *mut u64, values: *const f64, n: usize) -> c_int;
        fn {stem}_init(s: *mut State, p: *const u64, i: *const Inputs, speed: f64) -> c_int;
        fn {stem}_step(s: *mut State, p: *const u64, i: *const Inputs, o: *mut Outputs) -> Status;
        fn {stem}_evaluate(p: *const u64, q: *const f64, qd: *const f64, i: *const Inputs, out: *mut Matrices, clamps: *mut c_ulong);
        fn {stem}_mass_matrix(p: *const u64, q: *const f64, qd: *const f64, i: *const Inputs, out: *mut Matrices, clamps: *mut c_ulong);
        fn {stem}_generalized_forces(p: *const u64, q: *const f64, qd: *const f64, i: *const Inputs, out: *mut Matrices, clamps: *mut c_ulong);
        fn {stem}_tangent_matrices(p: *const u64, q: *const f64, qd: *const f64, i: *const Inputs, out: *mut Matrices, clamps: *mut c_ulong);
        fn {stem}_table_name(k: c_int) -> *const c_char;
        fn {stem}_table(p: *mut u64, k: c_int) -> *mut Table;
        fn vdyn_c_{stem}_params_size() -> usize;
        fn {stem}_precompute(p: *mut u64);
        fn vdyn_c_{stem}_mass(p: *mut u64) -> *mut f64;
        fn vdyn_c_{stem}_inertia(p: *mut u64) -> *mut f64;
        fn vdyn_c_{stem}_invalid_body(p: *mut u64) -> *mut c_int;
        fn vdyn_c_{stem}_body_defect(p: *mut u64) -> *mut c_int;
        fn vdyn_c_{stem}_gravity(p: *mut u64) -> *mut f64;
        fn vdyn_c_{stem}_set_settings(p: *mut u64, dt: f64, max_iterations: c_int, tolerance: f64, max_halvings: c_int);
    }}
    /// The C parameter struct, filled by `<m>_default_params`, in an 8-byte aligned buffer.
    pub fn default_params() -> Vec<u64> {{
        // SAFETY: the buffer holds `sizeof(<m>_params)` bytes, 8-byte aligned.
        unsafe {{
            let mut p = vec![0u64; vdyn_c_{stem}_params_size().div_ceil(8)];
            {stem}_default_params(p.as_mut_ptr());
            p
        }}
    }}
    pub fn inputs(samples: &[InputSample]) -> Inputs {{
        let mut i = Inputs {{ value: [0.0; {ni1}], rate: [0.0; {ni1}], accel: [0.0; {ni1}] }};
        for (k, s) in samples.iter().enumerate().take(NI) {{
            i.value[k] = s.value;
            i.rate[k] = s.rate;
            i.accel[k] = s.accel;
        }}
        i
    }}
    /// The C model with its default parameters and a zero state.
    pub struct Model {{ pub params: Vec<u64>, pub state: State, values: Vec<f64> }}
    /// A kernel of `<m>_evaluate`'s signature (evaluate and the stage kernels).
    type Kernel = unsafe extern "C" fn(*const u64, *const f64, *const f64, *const Inputs, *mut Matrices, *mut c_ulong);
    impl Model {{
        pub fn new() -> Model {{
            Model {{ values: Vec::new(), params: default_params(), state: State {{ t: 0.0, q: [0.0; NQ], qd: [0.0; NQ], qdd: [0.0; NQ], table_clamps: 0, recovered_steps: 0, table_exits: [0; {ntables1}] }} }}
        }}
        /// `kernel` at (q, q̇, inputs) into zeroed matrices: M, Q, K, C row-major.
        fn run_kernel(&self, kernel: Kernel, q: &[f64], qd: &[f64], samples: &[InputSample]) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {{
            let i = inputs(samples);
            let (mut a, mut b) = ([0.0; NQ], [0.0; NQ]);
            a.copy_from_slice(q);
            b.copy_from_slice(qd);
            // SAFETY: all-zero bytes are a valid `Matrices` (plain doubles).
            let mut m: Matrices = unsafe {{ std::mem::zeroed() }};
            let mut exits: [c_ulong; {ntables1}] = [0; {ntables1}];
            // SAFETY: pointers to live structs of the declared layouts.
            unsafe {{ kernel(self.params.as_ptr(), a.as_ptr(), b.as_ptr(), &i, &mut m, exits.as_mut_ptr()) }};
            let flat = |x: &[[f64; NQ]; NQ]| x.iter().flatten().copied().collect::<Vec<f64>>();
            (flat(&m.mass), m.forces.to_vec(), flat(&m.stiffness), flat(&m.damping))
        }}
    }}
    impl CModel for Model {{
        fn nq(&self) -> usize {{ NQ }}
        fn ni(&self) -> usize {{ NI }}
        fn init(&mut self, samples: &[InputSample], speed: f64) -> i32 {{
            let i = inputs(samples);
            // SAFETY: pointers to live structs of the declared layouts.
            unsafe {{ {stem}_init(&mut self.state, self.params.as_ptr(), &i, speed) }}
        }}
        fn set_state(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64]) {{
            self.state.t = t;
            self.state.q.copy_from_slice(q);
            self.state.qd.copy_from_slice(qd);
            self.state.qdd.copy_from_slice(qdd);
        }}
        fn step(&mut self, samples: &[InputSample]) -> Status {{
            let i = inputs(samples);
            // SAFETY: as in `init`; outputs may be NULL.
            unsafe {{ {stem}_step(&mut self.state, self.params.as_ptr(), &i, std::ptr::null_mut()) }}
        }}
        fn time(&self) -> f64 {{ self.state.t }}
        fn q(&self) -> &[f64] {{ &self.state.q }}
        fn qd(&self) -> &[f64] {{ &self.state.qd }}
        fn qdd(&self) -> &[f64] {{ &self.state.qdd }}
        fn evaluate(&self, q: &[f64], qd: &[f64], samples: &[InputSample]) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {{
            self.run_kernel({stem}_evaluate, q, qd, samples)
        }}
        fn stage(&self, stage: usize, q: &[f64], qd: &[f64], samples: &[InputSample]) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {{
            self.run_kernel([{stem}_mass_matrix as Kernel, {stem}_generalized_forces as Kernel, {stem}_tangent_matrices as Kernel][stage], q, qd, samples)
        }}
        fn set_body(&mut self, b: usize, mass: f64, inertia: &[f64; 9]) -> (i32, i32) {{
            let p = self.params.as_mut_ptr();
            // SAFETY: the struct's `mass[NB]` and `inertia[NB][9]`; the caller's b < NB.
            unsafe {{
                *vdyn_c_{stem}_mass(p).add(b) = mass;
                std::ptr::copy_nonoverlapping(inertia.as_ptr(), vdyn_c_{stem}_inertia(p).add(9 * b), 9);
                {stem}_precompute(p);
                (*vdyn_c_{stem}_invalid_body(p), *vdyn_c_{stem}_body_defect(p))
            }}
        }}
        fn body(&self, b: usize) -> (f64, [f64; 9]) {{
            let p = self.params.as_ptr() as *mut u64;
            let mut inertia = [0.0; 9];
            // SAFETY: as in `set_body`; read only.
            unsafe {{
                std::ptr::copy_nonoverlapping(vdyn_c_{stem}_inertia(p).add(9 * b), inertia.as_mut_ptr(), 9);
                (*vdyn_c_{stem}_mass(p).add(b), inertia)
            }}
        }}
        fn set_gravity(&mut self, g: [f64; 3]) {{
            let p = self.params.as_mut_ptr();
            // SAFETY: the struct's `gravity[3]`.
            unsafe {{
                std::ptr::copy_nonoverlapping(g.as_ptr(), vdyn_c_{stem}_gravity(p), 3);
                {stem}_precompute(p);
            }}
        }}
        fn table_exits(&self) -> Vec<(String, u64)> {{
            (0..N_TABLES)
                .map(|k| {{
                    // SAFETY: k < N_TABLES: a static NUL-terminated name.
                    let name = unsafe {{ std::ffi::CStr::from_ptr({stem}_table_name(k as c_int)) }};
                    (name.to_string_lossy().into_owned(), self.state.table_exits[k] as u64)
                }})
                .collect()
        }}
        fn table_clamps(&self) -> u64 {{ self.state.table_clamps as u64 }}
        fn set_settings(&mut self, dt: f64, max_iterations: usize, tolerance: f64, max_halvings: usize) {{
            let to_int = |n: usize| c_int::try_from(n).unwrap_or(c_int::MAX);
            // SAFETY: a live `<m>_params`.
            unsafe {{ vdyn_c_{stem}_set_settings(self.params.as_mut_ptr(), dt, to_int(max_iterations), tolerance, to_int(max_halvings)) }}
        }}
        fn set_values(&mut self, values: &[f64]) -> i32 {{
            let previous = std::mem::replace(&mut self.values, values.to_vec());
            // SAFETY: a live `<m>_params` and `values.len()` doubles the model keeps alive.
            let code = unsafe {{ {stem}_params_from_values(self.params.as_mut_ptr(), self.values.as_ptr(), self.values.len()) }};
            if code != 0 {{
                self.values = previous;
            }}
            code
        }}
        fn set_extrapolate(&mut self, k: usize, mode: i32) -> bool {{
            // SAFETY: the parameter buffer is a live `<m>_params`; NULL out of range.
            let table = unsafe {{ {stem}_table(self.params.as_mut_ptr(), k as c_int) }};
            // SAFETY: non-NULL: a `vdyn_table` inside the parameters.
            match unsafe {{ table.as_mut() }} {{
                Some(t) => {{
                    t.extrapolate = mode;
                    true
                }}
                None => false,
            }}
        }}
    }}
}}

"#
        );
        let _ = writeln!(
            registry,
            "        \"{stem}\" => Some(Box::new({stem}::Model::new())),"
        );
        let _ = writeln!(
            fingerprints,
            "        \"{stem}\" => Some(0x{:016x}),",
            fingerprint(&header, &up)
        );
        let _ = writeln!(
            structures,
            "        \"{stem}\" => Some(0x{:016x}),",
            fingerprint(&header, &format!("{up}_STRUCTURE"))
        );
        names.push(stem);
    }
    let _ = write!(
        bindings,
        "/// Module names of the models that have generated C.\n\
         #[allow(dead_code)]\npub const MODELS: &[&str] = &[{}];\n\n\
         /// A generated C model by module name, default parameters, zero state.\n\
         #[allow(dead_code)]\npub fn model(name: &str) -> Option<Box<dyn CModel>> {{\n    match name {{\n{registry}        _ => None,\n    }}\n}}\n\n\
         /// The plan fingerprint a model's C was generated from (`<MODEL>_FINGERPRINT`), for\n\
         /// freshness checks.\n\
         #[allow(dead_code)]\npub fn fingerprint(name: &str) -> Option<u64> {{\n    match name {{\n{fingerprints}        _ => None,\n    }}\n}}\n\n\
         /// The structure fingerprint of a model's C (`<MODEL>_STRUCTURE_FINGERPRINT`): a model of\n\
         /// that structure runs on it with its numbers (`CModel::set_values`).\n\
         #[allow(dead_code)]\npub fn structure_fingerprint(name: &str) -> Option<u64> {{\n    match name {{\n{structures}        _ => None,\n    }}\n}}\n",
        names
            .iter()
            .map(|n| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let shim_path = out.join("c_shim.c");
    std::fs::write(&shim_path, shim).expect("write the shim");
    std::fs::write(out.join("c_models.rs"), bindings).expect("write the bindings");

    let mut build = cc::Build::new();
    build
        .files(sorted_files(&models_dir, "c"))
        .files(sorted_files(&runtime_dir, "c"))
        .file(&shim_path)
        .include(&models_dir)
        .include(&runtime_dir)
        .flag("-std=c99")
        // Rust never contracts a * b + c into an FMA: neither may the C (same bits).
        .flag_if_supported("-ffp-contract=off")
        .opt_level(2)
        .debug(false)
        .warnings(false);
    build.compile("vdyn_c_models");
    println!("cargo:rustc-link-lib=m");
}
