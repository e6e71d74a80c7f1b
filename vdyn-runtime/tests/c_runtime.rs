//! The C runtime (`vdyn-runtime/c`) against the Rust runtime, in-process: the C is compiled
//! into a shared library with the `cc` crate's compiler under
//! `-std=c99 -Wall -Wextra -Werror -pedantic -O2` and loaded with dlopen
//! (`support/c_library.rs`), then both are evaluated at the same inputs. Worst errors are
//! printed (`--nocapture`).
//!
//! Tolerances: tables (every table of models/*.yaml and random ones, inside and outside their
//! range) value, ∂ and ∂² to 1e-13 relative; the Magic Formula steady state (every row of the
//! three reference CSVs, random inputs in every use mode) and `tyre_call` (random wheel states
//! on flat and mesh roads), all outputs to 1e-12 relative of max(|Rust|, scale) with scale
//! FNOMIN for forces, FNOMIN·R0 for moments, R0 for lengths, 1 otherwise; mesh-road point
//! queries to 1e-13.

#[path = "support/c_library.rs"]
mod c_library;
#[path = "support/data.rs"]
mod data;
use data::data_path;

use std::ffi::c_int;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use c_library::CLibrary;
use vdyn_runtime::table::{Axis, Extrapolation, Table, TableValue};

/// The C runtime, built once per test process.
fn runtime() -> &'static CLibrary {
    static LIBRARY: OnceLock<CLibrary> = OnceLock::new();
    LIBRARY.get_or_init(|| {
        CLibrary::build("vdyn_c_runtime", &c_library::runtime_sources(), &[])
            .unwrap_or_else(|e| panic!("{e}"))
    })
}

/// Deterministic pseudo-random numbers (SplitMix64).
struct Random(u64);

impl Random {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [a, b).
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Largest |c - r| / max(|r|, floor) seen, with where.
#[derive(Debug, Default)]
struct Worst {
    error: f64,
    at: String,
}

impl Worst {
    fn record(&mut self, c: f64, r: f64, floor: f64, at: impl FnOnce() -> String) {
        let error = if c == r || (c.is_nan() && r.is_nan()) {
            0.0
        } else {
            (c - r).abs() / r.abs().max(floor)
        };
        let error = if error.is_nan() { f64::INFINITY } else { error };
        if error > self.error {
            self.error = error;
            self.at = at();
        }
    }
}

// ---- Tables ------------------------------------------------------------------------------

/// `vdyn_table` of vdyn_runtime.h.
#[repr(C)]
struct CTable {
    nvars: c_int,
    noutputs: c_int,
    start: [f64; 2],
    step: [f64; 2],
    len: [c_int; 2],
    coefficients: *const f64,
    extrapolate: c_int,
}

/// `vdyn_table_value` of vdyn_runtime.h: the same layout as the Rust `TableValue`.
#[repr(C)]
#[derive(Clone, Copy, Default)]
struct CTableValue {
    value: f64,
    d: [f64; 2],
    dd: [[f64; 2]; 2],
}

type TableEval = unsafe extern "C" fn(*const CTable, *const f64, *mut CTableValue) -> c_int;

fn c_table(table: &Table) -> CTable {
    let axes = table.axes();
    let axis = |i: usize| {
        axes.get(i)
            .map_or((0.0, 0.0, 0), |a| (a.start, a.step, a.len))
    };
    let (a0, a1) = (axis(0), axis(1));
    CTable {
        nvars: axes.len() as c_int,
        noutputs: table.outputs().len() as c_int,
        start: [a0.0, a1.0],
        step: [a0.1, a1.1],
        len: [a0.2 as c_int, a1.2 as c_int],
        coefficients: table.coefficients().as_ptr(),
        extrapolate: table.extrapolation().c_code(),
    }
}

/// Compares C and Rust on `table` at `points`; returns the worst relative error.
fn compare_table(name: &str, table: &Table, points: &[[f64; 2]], worst: &mut Worst) {
    let eval: TableEval = unsafe { runtime().symbol("vdyn_table_eval") };
    let ct = c_table(table);
    let n = table.outputs().len();
    let mut rust = vec![TableValue::default(); n];
    let mut c = vec![CTableValue::default(); n];
    // magnitude floors per quantity: the largest |.| over the points (relative to the table)
    for x in points {
        let x = &x[..table.n_vars()];
        let rust_clamped = table.eval(x, &mut rust);
        let c_clamped = unsafe { eval(&ct, x.as_ptr(), c.as_mut_ptr()) };
        assert_eq!(rust_clamped, c_clamped != 0, "{name} at {x:?}: clamp flag");
        for k in 0..n {
            let (r, cv) = (rust[k], c[k]);
            let pairs = [
                (cv.value, r.value),
                (cv.d[0], r.d[0]),
                (cv.d[1], r.d[1]),
                (cv.dd[0][0], r.dd[0][0]),
                (cv.dd[0][1], r.dd[0][1]),
                (cv.dd[1][0], r.dd[1][0]),
                (cv.dd[1][1], r.dd[1][1]),
            ];
            for (j, (cj, rj)) in pairs.into_iter().enumerate() {
                worst.record(cj, rj, 1e-300, || {
                    format!("{name} output {k} quantity {j} at {x:?}: C {cj:e}, Rust {rj:e}")
                });
            }
        }
    }
}

/// Points over `table`'s range and 20 % beyond it, plus every grid node and the ends
/// exactly, and a NaN.
fn table_points(table: &Table, random: &mut Random, count: usize) -> Vec<[f64; 2]> {
    let range = |i: usize| {
        let (a, b) = table.range(i);
        if a.is_nan() {
            (0.0, 0.0)
        } else {
            (a, b)
        }
    };
    let (r0, r1) = (range(0), range(1));
    let widen = |(a, b): (f64, f64), t: f64| a + (b - a) * t;
    let mut points: Vec<[f64; 2]> = (0..count)
        .map(|_| {
            [
                widen(r0, random.uniform(-0.2, 1.2)),
                widen(r1, random.uniform(-0.2, 1.2)),
            ]
        })
        .collect();
    let axes = table.axes();
    let node = |i: usize, k: usize| axes.get(i).map_or(0.0, |a| a.start + a.step * k as f64);
    for _ in 0..count / 4 {
        let k0 = random.below(axes[0].len);
        let k1 = axes.get(1).map_or(0, |a| random.below(a.len));
        points.push([node(0, k0), node(1, k1)]);
    }
    points.push([r0.0, r1.0]);
    points.push([r0.1, r1.1]);
    points.push([f64::NAN, r1.0]);
    points.push([f64::INFINITY, f64::NEG_INFINITY]);
    points
}

/// The table files the models name (`table: tables/...` in models/*.yaml).
fn model_table_files() -> Vec<PathBuf> {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut files = Vec::new();
    for entry in std::fs::read_dir(&models).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        // YAML comments (`# ...`) may say "table:" too
        let code: String = text
            .lines()
            .map(|l| l.split('#').next().unwrap_or(""))
            .collect::<Vec<_>>()
            .join("\n");
        for piece in code.split("table:").skip(1) {
            let name: String = piece
                .trim_start()
                .chars()
                .take_while(|c| !matches!(c, '}' | ',' | ' ' | '\n'))
                .collect();
            let file = models.join(name.trim());
            if name.ends_with(".csv") && !files.contains(&file) {
                files.push(file);
            }
        }
    }
    files.sort();
    files
}

/// A table file read with its leading 2 (else 1) columns as the variables: macro-joint tables
/// have 1 or 2 coordinates (plus a rheonomic signal), force laws and signal maps 1.
fn read_model_table(path: &Path) -> Table {
    let text = std::fs::read_to_string(path).unwrap();
    let header = text
        .lines()
        .find(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .unwrap();
    let columns: Vec<&str> = header.split(',').map(|c| c.trim()).collect();
    for vars in [2, 1] {
        if columns.len() > vars {
            if let Ok(t) = Table::from_csv(path, &columns[..vars], &columns[vars..]) {
                return t;
            }
        }
    }
    panic!("{}: not a table of 1 or 2 variables", path.display());
}

#[test]
fn c_tables_of_the_models_equal_rust() {
    let files = model_table_files();
    assert!(files.len() >= 15, "found only {} table files", files.len());
    let mut random = Random(1);
    let mut worst = Worst::default();
    let mut two_d = 0;
    for file in &files {
        let table = read_model_table(file);
        two_d += usize::from(table.n_vars() == 2);
        let points = table_points(&table, &mut random, 2000);
        compare_table(&file.display().to_string(), &table, &points, &mut worst);
    }
    assert!(two_d >= 3, "only {two_d} 2-D tables");
    println!(
        "model tables ({}): worst relative error {:e} ({})",
        files.len(),
        worst.error,
        worst.at
    );
    assert!(worst.error <= 1e-13, "{worst:?}");
}

/// Every behaviour outside the range (`extrapolate:`), cycled over the random tables.
const MODES: [Extrapolation; 3] = [
    Extrapolation::Linear,
    Extrapolation::Clamp,
    Extrapolation::Error,
];

/// Beyond the range, in every mode, C and Rust agree bit for bit (values, derivatives, the
/// range-exit flag) on the models' tables, at points up to a whole range beyond either end
/// of either variable and in the corners.
#[test]
fn c_tables_beyond_their_range_equal_rust_bit_for_bit() {
    let eval: TableEval = unsafe { runtime().symbol("vdyn_table_eval") };
    let mut compared = 0usize;
    for file in model_table_files() {
        for mode in MODES {
            let table = read_model_table(&file).with_extrapolation(mode);
            let ct = c_table(&table);
            let n = table.outputs().len();
            let mut rust = vec![TableValue::default(); n];
            let mut c = vec![CTableValue::default(); n];
            let at = |i: usize, t: f64| {
                let (a, b) = table.range(i);
                if a.is_nan() {
                    0.0
                } else {
                    a + (b - a) * t
                }
            };
            let fractions = [-1.0, -0.25, -1e-3, 0.37, 1.0 + 1e-3, 1.25, 2.0];
            for t0 in fractions {
                for t1 in fractions {
                    let point = [at(0, t0), at(1, t1)];
                    let x = &point[..table.n_vars()];
                    let rust_outside = table.eval(x, &mut rust);
                    let c_outside = unsafe { eval(&ct, x.as_ptr(), c.as_mut_ptr()) };
                    let name = file.display();
                    assert_eq!(rust_outside, c_outside != 0, "{name} {mode:?} at {x:?}");
                    for k in 0..n {
                        let r = c_value_parts(&CTableValue {
                            value: rust[k].value,
                            d: rust[k].d,
                            dd: rust[k].dd,
                        });
                        let cv = c_value_parts(&c[k]);
                        for part in 0..7 {
                            assert!(r[part].is_finite(), "{name} {mode:?} at {x:?}: not finite");
                            assert_eq!(
                                cv[part].to_bits(),
                                r[part].to_bits(),
                                "{name} {mode:?} output {k} part {part} at {x:?}: C {:e}, Rust {:e}",
                                cv[part],
                                r[part]
                            );
                            compared += 1;
                        }
                    }
                }
            }
        }
    }
    println!("{compared} numbers beyond the tables' ranges, C == Rust bit for bit");
    assert!(compared > 10_000, "only {compared} numbers compared");
}

#[test]
fn c_random_tables_equal_rust() {
    let mut random = Random(7);
    let mut worst = Worst::default();
    for case in 0..60 {
        let vars = 1 + case % 2;
        let axes: Vec<Axis> = (0..vars)
            .map(|i| Axis {
                name: format!("x{i}"),
                start: random.uniform(-5.0, 5.0),
                step: random.uniform(0.01, 2.0),
                len: 2 + random.below(12),
            })
            .collect();
        let points: usize = axes.iter().map(|a| a.len).product();
        let outputs = 1 + random.below(6);
        let values = (0..outputs)
            .map(|_| {
                let scale = 10f64.powf(random.uniform(-3.0, 4.0));
                (0..points)
                    .map(|_| scale * random.uniform(-1.0, 1.0))
                    .collect()
            })
            .collect();
        let names = (0..outputs).map(|k| format!("y{k}")).collect();
        let table = Table::from_grid(axes, names, values)
            .unwrap()
            .with_extrapolation(MODES[case % 3]);
        let points = table_points(&table, &mut random, 400);
        compare_table(&format!("random table {case}"), &table, &points, &mut worst);
    }
    println!(
        "random tables: worst relative error {:e} ({})",
        worst.error, worst.at
    );
    assert!(worst.error <= 1e-13, "{worst:?}");
}

type TableEvalParts =
    unsafe extern "C" fn(*const CTable, *const f64, *const u8, *mut CTableValue) -> c_int;

fn c_value_parts(v: &CTableValue) -> [f64; 7] {
    [
        v.value, v.d[0], v.d[1], v.dd[0][0], v.dd[0][1], v.dd[1][0], v.dd[1][1],
    ]
}

/// `vdyn_table_eval_parts` on random tables (1-D and 2-D, 1 to 6 outputs, in and out of range,
/// NaN and infinite points) with random per-output part masks: every number asked for has the
/// bits of `vdyn_table_eval`'s and of Rust `Table::eval_parts`' (which equals Rust `eval`), every
/// other is left as it was, and the clamp flag agrees.
#[test]
fn c_partial_table_evaluation_equals_the_full_one_bit_for_bit() {
    let eval: TableEval = unsafe { runtime().symbol("vdyn_table_eval") };
    let eval_parts: TableEvalParts = unsafe { runtime().symbol("vdyn_table_eval_parts") };
    let sentinel = CTableValue {
        value: 1234.5,
        d: [-7.25, 3.5],
        dd: [[0.125, -9.0], [42.0, -0.5]],
    };
    let mut random = Random(23);
    let mut compared = 0usize;
    for case in 0..60 {
        let vars = 1 + case % 2;
        let axes: Vec<Axis> = (0..vars)
            .map(|i| Axis {
                name: format!("x{i}"),
                start: random.uniform(-5.0, 5.0),
                step: random.uniform(0.01, 2.0),
                len: 2 + random.below(12),
            })
            .collect();
        let grid: usize = axes.iter().map(|a| a.len).product();
        let outputs = 1 + random.below(6);
        let values = (0..outputs)
            .map(|_| {
                let scale = 10f64.powf(random.uniform(-3.0, 4.0));
                (0..grid)
                    .map(|_| scale * random.uniform(-1.0, 1.0))
                    .collect()
            })
            .collect();
        let names = (0..outputs).map(|k| format!("y{k}")).collect();
        let table = Table::from_grid(axes, names, values)
            .unwrap()
            .with_extrapolation(MODES[case % 3]);
        let ct = c_table(&table);
        let mut full = vec![CTableValue::default(); outputs];
        let mut partial = vec![sentinel; outputs];
        let mut rust = vec![TableValue::default(); outputs];
        for x in table_points(&table, &mut random, 300) {
            let x = &x[..vars];
            let masks: Vec<u8> = (0..outputs)
                .map(|_| match random.below(8) {
                    0 => 0,
                    1 => 0x7f,
                    _ => (random.next_u64() & 0x7f) as u8,
                })
                .collect();
            partial.fill(sentinel);
            rust.fill(TableValue {
                value: sentinel.value,
                d: sentinel.d,
                dd: sentinel.dd,
            });
            let c_full = unsafe { eval(&ct, x.as_ptr(), full.as_mut_ptr()) };
            let c_partial =
                unsafe { eval_parts(&ct, x.as_ptr(), masks.as_ptr(), partial.as_mut_ptr()) };
            let rust_partial = table.eval_parts(x, &masks, &mut rust);
            assert_eq!(c_full, c_partial, "case {case} at {x:?}: clamp flag");
            assert_eq!(
                rust_partial,
                c_partial != 0,
                "case {case} at {x:?}: clamp flag"
            );
            for k in 0..outputs {
                let f = c_value_parts(&full[k]);
                let p = c_value_parts(&partial[k]);
                let s = c_value_parts(&sentinel);
                let r = c_value_parts(&CTableValue {
                    value: rust[k].value,
                    d: rust[k].d,
                    dd: rust[k].dd,
                });
                for part in 0..7 {
                    let expected = if masks[k] & (1 << part) != 0 {
                        compared += 1;
                        f[part]
                    } else {
                        s[part]
                    };
                    assert_eq!(
                        (p[part].to_bits(), r[part].to_bits()),
                        (expected.to_bits(), expected.to_bits()),
                        "case {case}, output {k}, part {part}, mask {:#04x}, at {x:?}: C {:e}, \
                         Rust {:e}, expected {expected:e}",
                        masks[k],
                        p[part],
                        r[part]
                    );
                }
            }
        }
    }
    println!("partial table evaluation: {compared} numbers bit-identical to the full one");
    assert!(compared > 50_000, "only {compared} numbers compared");
}

// ---- Magic Formula -----------------------------------------------------------------------

use vdyn_runtime::contact::ContactMethod;
use vdyn_runtime::nalgebra::Vector3;
use vdyn_runtime::road::{build, RoadConfig};
use vdyn_runtime::tyre::{MagicFormula, TyreForces, TyreInput, TyreOutput, TyreParams, UseMode};
use vdyn_runtime::tyre_force::{tyre_call, TyreSetup, TYRE_CALL_ARGUMENTS, TYRE_CALL_OUTPUTS};

/// The MFeval example tyres (data/tyres) and the truck's.
fn tyre_files() -> Vec<PathBuf> {
    let tires = data_path("tyres");
    let mut files: Vec<PathBuf> = [
        "MagicFormula61_Parameters",
        "MagicFormula52_Parameters",
        "PacejkaBook_Defaults",
    ]
    .iter()
    .map(|s| tires.join(format!("{s}.tir")))
    .collect();
    files.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/tyres/truck_195_75R16C.tir"));
    files
}

fn load_tyre(path: &Path) -> MagicFormula {
    MagicFormula::new(TyreParams::from_file(path).unwrap_or_else(|e| panic!("{e}")))
}

/// An MF 6.2 tyre (none of the files is one): the MF 6.1 file read as FITTYP 62, with the 6.2
/// vertical law's camber (Q_CAM1-3), asymmetry (Q_FYS1-3) and lateral-force (Q_FCY, Q_FCY2)
/// terms, and Q_FCX, Q_V1, Q_V2, PFZ1 non-zero so that every term of both vertical laws counts.
fn mf62_tyre() -> MagicFormula {
    let mut tyre = load_tyre(&tyre_files()[0]);
    let p = &mut tyre.params;
    p.version = vdyn_runtime::tyre::MfVersion::Mf62;
    p.fittyp = 62;
    let v = &mut p.vertical;
    (v.q_cam1, v.q_cam2, v.q_cam3) = (0.8, 0.3, 0.05);
    (v.q_fys1, v.q_fys2, v.q_fys3) = (0.02, -0.01, 0.005);
    (v.q_fcx, v.q_fcy, v.q_fcy2) = (0.1, 0.15, 0.5);
    (v.q_v1, v.q_v2, v.pfz1) = (2e-4, 0.04, 0.7);
    tyre
}

/// The test tyres: the files, the MF 6.2 variant, and the truck with the vertical terms of
/// `mf62_tyre` (speed, Fx, Fy, camber and pressure dependence of the 6.1 law).
fn test_tyres() -> Vec<(String, MagicFormula)> {
    let mut tyres: Vec<(String, MagicFormula)> = tyre_files()
        .iter()
        .map(|f| {
            (
                f.file_name().unwrap().to_string_lossy().into_owned(),
                load_tyre(f),
            )
        })
        .collect();
    tyres.push(("MF 6.2 variant".into(), mf62_tyre()));
    let mut stiffened = load_tyre(&tyre_files()[3]);
    let v = &mut stiffened.params.vertical;
    (v.q_fcx, v.q_fcy, v.q_v1, v.q_v2, v.pfz1, v.q_fz3) = (0.1, 0.15, 2e-4, 0.04, 0.7, 0.4);
    tyres.push(("truck with vertical terms".into(), stiffened));
    tyres
}

/// A `vdyn_mf` as the C sees it: `c_fields()` values in declaration order (the layout test
/// checks that the struct is exactly these doubles, in this order, without padding).
fn c_mf(tyre: &MagicFormula) -> Vec<f64> {
    tyre.c_fields().iter().map(|(_, v)| *v).collect()
}

/// `vdyn_use_mode`
#[repr(C)]
#[derive(Clone, Copy)]
struct CUseMode {
    limit_checks: c_int,
    alpha_star: c_int,
    turn_slip: c_int,
}

impl From<UseMode> for CUseMode {
    fn from(m: UseMode) -> Self {
        CUseMode {
            limit_checks: m.limit_checks.into(),
            alpha_star: m.alpha_star.into(),
            turn_slip: m.turn_slip.into(),
        }
    }
}

/// `vdyn_tyre_input`
#[repr(C)]
struct CTyreInput {
    fz: f64,
    kappa: f64,
    alpha: f64,
    gamma: f64,
    phit: f64,
    vx: f64,
    p: f64,
    omega_given: c_int,
    omega: f64,
}

/// `vdyn_tyre_output`: 24 doubles in `TyreOutput`'s order.
const OUTPUT_NAMES: [&str; 24] = [
    "fx",
    "fy",
    "mz",
    "mx",
    "my",
    "t",
    "mzr",
    "mux",
    "muy",
    "kxk",
    "kya",
    "sigma_kappa",
    "sigma_alpha",
    "cx",
    "cy",
    "re",
    "omega",
    "rho",
    "rl",
    "contact_length_2a",
    "contact_width_2b",
    "cz",
    "dfx_dkappa",
    "dfy_dalpha",
];

fn output_values(o: &TyreOutput) -> [f64; 24] {
    [
        o.fx,
        o.fy,
        o.mz,
        o.mx,
        o.my,
        o.t,
        o.mzr,
        o.mux,
        o.muy,
        o.kxk,
        o.kya,
        o.sigma_kappa,
        o.sigma_alpha,
        o.cx,
        o.cy,
        o.re,
        o.omega,
        o.rho,
        o.rl,
        o.contact_length_2a,
        o.contact_width_2b,
        o.cz,
        o.dfx_dkappa,
        o.dfy_dalpha,
    ]
}

/// The magnitude each output is compared relative to (|reference| when larger): FNOMIN for
/// forces and force-per-slip, FNOMIN·R0 for moments, R0 for lengths, 1 otherwise.
fn output_scales(tyre: &MagicFormula) -> [f64; 24] {
    let fz0 = tyre.params.vertical.fnomin;
    let r0 = tyre.params.dimension.unloaded_radius;
    let m = fz0 * r0;
    [
        fz0, fz0, m, m, m, r0, m, 1.0, 1.0, fz0, fz0, r0, r0, 1.0, 1.0, r0, 1.0, r0, r0, r0, r0,
        1.0, fz0, fz0,
    ]
}

type SteadyState = unsafe extern "C" fn(*const f64, CUseMode, *const CTyreInput, *mut [f64; 24]);

fn c_steady_state(mf: &[f64], mode: UseMode, input: &TyreInput) -> [f64; 24] {
    let f: SteadyState = unsafe { runtime().symbol("vdyn_mf_steady_state") };
    let c_input = CTyreInput {
        fz: input.fz,
        kappa: input.kappa,
        alpha: input.alpha,
        gamma: input.gamma,
        phit: input.phit,
        vx: input.vx,
        p: input.p,
        omega_given: input.omega.is_some().into(),
        omega: input.omega.unwrap_or(0.0),
    };
    let mut out = [f64::NAN; 24];
    unsafe { f(mf.as_ptr(), mode.into(), &c_input, &mut out) };
    out
}

/// Worst error per output over many evaluations.
struct OutputErrors {
    worst: Vec<Worst>,
}

impl OutputErrors {
    fn new(n: usize) -> Self {
        OutputErrors {
            worst: (0..n).map(|_| Worst::default()).collect(),
        }
    }
    fn record(&mut self, c: &[f64], r: &[f64], scales: &[f64], at: &dyn Fn() -> String) {
        for k in 0..r.len() {
            self.worst[k].record(c[k], r[k], scales[k], at);
        }
    }
    fn max(&self) -> f64 {
        self.worst.iter().map(|w| w.error).fold(0.0, f64::max)
    }
    fn report(&self, what: &str, names: &[&str]) {
        let (k, w) = self
            .worst
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.error.total_cmp(&b.1.error))
            .unwrap();
        println!(
            "{what}: worst relative error {:e} in {} ({})",
            w.error, names[k], w.at
        );
    }
}

fn mode_of(code: i64) -> UseMode {
    UseMode::from_code(code).unwrap()
}

#[test]
fn c_steady_state_equals_rust_at_every_reference_row() {
    let tires = data_path("tyres");
    let mut all = 0.0f64;
    for stem in [
        "MagicFormula61_Parameters",
        "MagicFormula52_Parameters",
        "PacejkaBook_Defaults",
    ] {
        let tyre = load_tyre(&tires.join(format!("{stem}.tir")));
        let mf = c_mf(&tyre);
        let scales = output_scales(&tyre);
        let mut reader =
            csv::Reader::from_path(tires.join(format!("reference_{stem}_public.csv"))).unwrap();
        let headers = reader.headers().unwrap().clone();
        let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
        let columns: Vec<usize> = [
            "use_mode", "Fz", "kappa", "alpha", "gamma", "phit", "Vx", "P",
        ]
        .iter()
        .map(|n| col(n))
        .collect();
        let mut errors = OutputErrors::new(24);
        let mut rows = 0;
        for record in reader.records() {
            let record = record.unwrap();
            let v = |i: usize| -> f64 { record[columns[i]].parse().unwrap() };
            let mode = mode_of(v(0) as i64);
            let input = TyreInput {
                p: v(7),
                ..TyreInput::new(v(1), v(2), v(3), v(4), v(5), v(6))
            };
            let rust = output_values(&tyre.steady_state(&input, mode));
            let c = c_steady_state(&mf, mode, &input);
            errors.record(&c, &rust, &scales, &|| {
                format!("row {rows}, {input:?}, {mode:?}")
            });
            rows += 1;
        }
        assert!(rows > 1000, "{stem}: {rows} rows");
        errors.report(&format!("{stem}: {rows} reference rows"), &OUTPUT_NAMES);
        all = all.max(errors.max());
    }
    assert!(all <= 1e-12, "worst {all:e}");
}

/// A random operating point: loads from 0 (and negative) to 2.5 FNOMIN, slips beyond the
/// ranges, speeds through zero, the file's and other pressures, wheel speed given or not.
fn random_input(random: &mut Random, tyre: &MagicFormula) -> TyreInput {
    let fz0 = tyre.params.vertical.fnomin;
    let nompres = tyre.params.operating.nompres;
    let r0 = tyre.params.dimension.unloaded_radius;
    let pick = |random: &mut Random, special: &[f64], a: f64, b: f64| {
        if random.below(8) == 0 {
            special[random.below(special.len())]
        } else {
            random.uniform(a, b)
        }
    };
    let fz = pick(random, &[0.0, -100.0, 1e-3], 0.0, 2.5 * fz0);
    let kappa = pick(random, &[0.0, -1.0, 2.0, -2.0], -1.2, 1.2);
    let alpha = pick(random, &[0.0, 1.7, -1.7], -0.6, 0.6);
    let gamma = pick(random, &[0.0, 0.3, -0.3], -0.15, 0.15);
    let phit = pick(random, &[0.0], -0.5, 0.5);
    let vx = pick(random, &[0.0, 0.3, -0.3, 1.0, -1.0], -30.0, 45.0);
    let p = pick(random, &[0.0, -1.0], 0.7 * nompres, 1.3 * nompres);
    let omega = match random.below(3) {
        0 => None,
        1 => Some((1.0 + kappa) * vx / (0.97 * r0)),
        _ => Some(random.uniform(-150.0, 150.0)),
    };
    TyreInput {
        fz,
        kappa,
        alpha,
        gamma,
        phit,
        vx,
        p,
        omega,
    }
}

const USE_MODES: [i64; 8] = [111, 112, 121, 122, 211, 212, 221, 222];

#[test]
fn c_steady_state_equals_rust_at_random_inputs_in_every_use_mode() {
    let mut random = Random(11);
    let mut all = 0.0f64;
    for (name, mut tyre) in test_tyres() {
        let mut errors = OutputErrors::new(24);
        let scales = output_scales(&tyre);
        for sample in 0..4000 {
            // road friction through mu_road on some samples
            tyre.mu_road = if sample % 5 == 0 {
                random.uniform(0.2, 1.2)
            } else {
                1.0
            };
            let mf = c_mf(&tyre);
            let mode = mode_of(USE_MODES[sample % USE_MODES.len()]);
            let input = random_input(&mut random, &tyre);
            let rust = output_values(&tyre.steady_state(&input, mode));
            let c = c_steady_state(&mf, mode, &input);
            errors.record(&c, &rust, &scales, &|| {
                format!("{input:?}, {mode:?}, mu_road {}", tyre.mu_road)
            });
        }
        errors.report(&format!("{name}: 4000 random inputs"), &OUTPUT_NAMES);
        all = all.max(errors.max());
    }
    assert!(all <= 1e-12, "worst {all:e}");
}

/// `vdyn_tyre_forces`: the 14 outputs of Rust `TyreForces`, in declaration order.
fn forces_values(f: &TyreForces) -> [f64; 14] {
    [
        f.fx,
        f.fy,
        f.mz,
        f.mx,
        f.my,
        f.t,
        f.mzr,
        f.mux,
        f.muy,
        f.kxk,
        f.kya,
        f.omega,
        f.dfx_dkappa,
        f.dfy_dalpha,
    ]
}

const FORCES_NAMES: [&str; 14] = [
    "fx",
    "fy",
    "mz",
    "mx",
    "my",
    "t",
    "mzr",
    "mux",
    "muy",
    "kxk",
    "kya",
    "omega",
    "dfx_dkappa",
    "dfy_dalpha",
];

type ForcesOnRoad =
    unsafe extern "C" fn(*const f64, CUseMode, *const CTyreInput, f64, *mut [f64; 14]);
type SteadyStateOnRoad =
    unsafe extern "C" fn(*const f64, CUseMode, *const CTyreInput, f64, *mut [f64; 24]);

/// `vdyn_mf_forces_on_road` (the forces-only path `vdyn_tyre_call` takes) equals Rust
/// `MagicFormula::forces_on_road`, and `vdyn_mf_steady_state_on_road` gives the same forces,
/// at random inputs, use modes and road frictions.
#[test]
fn c_forces_on_road_equal_rust_in_every_use_mode() {
    let forces: ForcesOnRoad = unsafe { runtime().symbol("vdyn_mf_forces_on_road") };
    let steady: SteadyStateOnRoad = unsafe { runtime().symbol("vdyn_mf_steady_state_on_road") };
    let mut random = Random(29);
    let mut all = 0.0f64;
    for (name, tyre) in test_tyres() {
        let mf = c_mf(&tyre);
        let full = output_scales(&tyre);
        // TyreForces members in TyreOutput: fx..kya are 0..10, omega 16, the slopes 22, 23
        let picks = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 16, 22, 23];
        let scales: Vec<f64> = picks.iter().map(|&k| full[k]).collect();
        let mut errors = OutputErrors::new(14);
        for sample in 0..2000 {
            let road_mu = if sample % 4 == 0 {
                1.0
            } else {
                random.uniform(0.2, 1.3)
            };
            let mode = mode_of(USE_MODES[sample % USE_MODES.len()]);
            let input = random_input(&mut random, &tyre);
            let rust = forces_values(&tyre.forces_on_road(&input, mode, road_mu));
            let c_input = CTyreInput {
                fz: input.fz,
                kappa: input.kappa,
                alpha: input.alpha,
                gamma: input.gamma,
                phit: input.phit,
                vx: input.vx,
                p: input.p,
                omega_given: input.omega.is_some().into(),
                omega: input.omega.unwrap_or(0.0),
            };
            let mut c = [f64::NAN; 14];
            let mut c_full = [f64::NAN; 24];
            unsafe {
                forces(mf.as_ptr(), mode.into(), &c_input, road_mu, &mut c);
                steady(mf.as_ptr(), mode.into(), &c_input, road_mu, &mut c_full);
            }
            for (k, &j) in picks.iter().enumerate() {
                assert!(
                    c[k].to_bits() == c_full[j].to_bits() || (c[k].is_nan() && c_full[j].is_nan()),
                    "{name}: {} {} vs steady state {} at {input:?}",
                    FORCES_NAMES[k],
                    c[k],
                    c_full[j]
                );
            }
            errors.record(&c, &rust, &scales, &|| {
                format!("{input:?}, {mode:?}, road mu {road_mu}")
            });
        }
        errors.report(
            &format!("{name}: forces_on_road at 2000 inputs"),
            &FORCES_NAMES,
        );
        all = all.max(errors.max());
    }
    assert!(all <= 1e-12, "worst {all:e}");
}

// ---- vdyn_mf layout --------------------------------------------------------------------

/// A C literal for `value` (`{:?}` of a finite f64 is an exact decimal literal).
fn c_literal(value: f64) -> String {
    if value.is_nan() {
        "NAN".into()
    } else if value.is_infinite() {
        if value > 0.0 { "INFINITY" } else { "-INFINITY" }.into()
    } else {
        format!("{value:?}")
    }
}

/// `c_fields()` written as designated initialisers (as vdyn-gen writes them) compile under
/// -Werror, every member lands at its list position (offsetof) with nothing else in the struct
/// (sizeof), and the struct's bytes round-trip the values.
#[test]
fn c_fields_initialise_vdyn_mf_member_for_member() {
    for (k, file) in tyre_files().iter().enumerate() {
        let mut tyre = load_tyre(file);
        tyre.mu_road = 0.85;
        let fields = tyre.c_fields();
        let mut source = String::from(
            "#include \"vdyn_runtime.h\"\n#include <math.h>\n#include <stddef.h>\n\
             #include <string.h>\n\nstatic const vdyn_mf tyre = {\n",
        );
        for (name, value) in &fields {
            source += &format!("    .{name} = {},\n", c_literal(*value));
        }
        source += "};\n\nint vdyn_test_layout_errors(void);\nint vdyn_test_layout_errors(void)\n{\n    int errors = 0;\n";
        for (i, (name, _)) in fields.iter().enumerate() {
            source +=
                &format!("    errors += offsetof(vdyn_mf, {name}) != {i} * sizeof(double);\n");
        }
        source += &format!(
            "    errors += sizeof(vdyn_mf) != {} * sizeof(double);\n    return errors;\n}}\n\n",
            fields.len()
        );
        source += "void vdyn_test_values(double *out);\nvoid vdyn_test_values(double *out)\n{\n    memcpy(out, &tyre, sizeof tyre);\n}\n";
        let path = c_library::scratch_dir().join(format!("mf_layout_{k}-{}.c", std::process::id()));
        std::fs::write(&path, source).unwrap();
        let library = CLibrary::build(&format!("mf_layout_{k}"), std::slice::from_ref(&path), &[])
            .unwrap_or_else(|e| panic!("{e}"));
        std::fs::remove_file(&path).unwrap();
        let errors: unsafe extern "C" fn() -> c_int =
            unsafe { library.symbol("vdyn_test_layout_errors") };
        assert_eq!(unsafe { errors() }, 0, "{}: layout", file.display());
        let values: unsafe extern "C" fn(*mut f64) = unsafe { library.symbol("vdyn_test_values") };
        let mut out = vec![f64::NAN; fields.len()];
        unsafe { values(out.as_mut_ptr()) };
        for ((name, value), c) in fields.iter().zip(&out) {
            assert_eq!(value.to_bits(), c.to_bits(), "{}: {name}", file.display());
        }
    }
}

// ---- The tyre force element ------------------------------------------------------------

/// `vdyn_tyre_setup`
#[repr(C)]
struct CTyreSetup {
    mirror: c_int,
    use_mode: c_int,
    contact: c_int,
    offset: [f64; 3],
    spin_axis: [f64; 3],
}

/// `vdyn_flat_road`
#[repr(C)]
struct CFlatRoad {
    height0: f64,
    slope: f64,
    bank: f64,
    mu: f64,
}

type TyreCall = unsafe extern "C" fn(
    *const f64,
    *const CTyreSetup,
    *const CFlatRoad,
    *const [f64; TYRE_CALL_ARGUMENTS],
    *mut [f64; TYRE_CALL_OUTPUTS],
);

const CALL_OUTPUT_NAMES: [&str; TYRE_CALL_OUTPUTS] = [
    "Fx", "Fy", "Fz", "Mx", "My", "Mz", "Px", "Py", "Pz", "nx", "ny", "nz", "xx", "xy", "xz", "yx",
    "yy", "yz", "kz", "cz", "cx", "cy",
];

/// Rotation matrix (row-major) of roll φ, pitch θ, yaw ψ (z-y-x).
fn rotation(roll: f64, pitch: f64, yaw: f64) -> [f64; 9] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    ]
}

#[test]
fn c_tyre_call_equals_rust_at_random_wheel_states() {
    let call: TyreCall = unsafe { runtime().symbol("vdyn_tyre_call") };
    let mut random = Random(23);
    let mut all = 0.0f64;
    for (name, tyre) in test_tyres() {
        let mf = c_mf(&tyre);
        let fz0 = tyre.params.vertical.fnomin;
        let r0 = tyre.params.dimension.unloaded_radius;
        let mut scales = [1.0; TYRE_CALL_OUTPUTS];
        scales[..3].fill(fz0);
        scales[3..6].fill(fz0 * r0);
        let mut errors = OutputErrors::new(TYRE_CALL_OUTPUTS);
        let (mut contacts, samples) = (0, 3000);
        for sample in 0..samples {
            let (height0, slope, bank) = if sample % 3 == 0 {
                (0.0, 0.0, 0.0)
            } else {
                (
                    random.uniform(-0.5, 0.5),
                    random.uniform(-0.15, 0.15),
                    random.uniform(-0.1, 0.1),
                )
            };
            let mu = random.uniform(0.3, 1.2);
            let road = build(&RoadConfig::Flat {
                height0,
                slope,
                bank,
                mu,
                regions: Vec::new(),
                triangle_size: 0.1,
            })
            .unwrap();
            let c_road = CFlatRoad {
                height0,
                slope,
                bank,
                mu,
            };
            let code = USE_MODES[random.below(USE_MODES.len())];
            let offset = if sample % 2 == 0 {
                Vector3::zeros()
            } else {
                Vector3::new(
                    0.0,
                    random.uniform(-0.15, 0.15),
                    random.uniform(-0.01, 0.01),
                )
            };
            let spin_axis = if sample % 4 == 0 {
                Vector3::new(
                    random.uniform(-0.05, 0.05),
                    1.0,
                    random.uniform(-0.05, 0.05),
                )
                .normalize()
            } else {
                Vector3::y()
            };
            let setup = TyreSetup {
                mirror: random.below(2) == 1,
                use_mode: mode_of(code),
                contact: ContactMethod::SinglePoint,
                offset,
                spin_axis,
            };
            let c_setup = CTyreSetup {
                mirror: setup.mirror.into(),
                use_mode: code as c_int,
                contact: 0,
                offset: offset.into(),
                spin_axis: spin_axis.into(),
            };
            // wheel state: centre near the road with penetrations from -2 cm to 8 cm
            // every 50th wheel lies flat (spin axis along the normal: no contact frame),
            // every 50th (others) has its centre below the road
            let roll = if sample % 50 == 7 {
                std::f64::consts::FRAC_PI_2
            } else {
                random.uniform(-0.12, 0.12)
            };
            let r = rotation(roll, random.uniform(-3.2, 3.2), random.uniform(-3.2, 3.2));
            let (x, y) = (random.uniform(-50.0, 50.0), random.uniform(-20.0, 20.0));
            let ground = height0 + x * slope.tan() + y * bank.tan();
            let z = if sample % 50 == 13 {
                ground - random.uniform(0.0, 0.5)
            } else {
                ground + r0 - random.uniform(-0.02, 0.08)
            };
            let speed = if random.below(6) == 0 {
                random.uniform(-0.5, 0.5)
            } else {
                random.uniform(-35.0, 35.0)
            };
            let spin =
                speed / (0.97 * r0) * (1.0 + random.uniform(-0.3, 0.3)) + random.uniform(-1.0, 1.0);
            let mut wheel = [0.0; TYRE_CALL_ARGUMENTS];
            wheel[..9].copy_from_slice(&r);
            wheel[9..12].copy_from_slice(&[x, y, z]);
            // ṡ = v_O - ω × O for a centre velocity of about `speed` along x
            let omega = [
                random.uniform(-0.5, 0.5),
                random.uniform(-0.5, 0.5) + spin * r[4],
                random.uniform(-0.8, 0.8),
            ];
            let v = [speed, random.uniform(-2.0, 2.0), random.uniform(-0.5, 0.5)];
            let o = [x, y, z];
            let w_cross_o = [
                omega[1] * o[2] - omega[2] * o[1],
                omega[2] * o[0] - omega[0] * o[2],
                omega[0] * o[1] - omega[1] * o[0],
            ];
            for i in 0..3 {
                wheel[12 + i] = v[i] - w_cross_o[i];
                wheel[15 + i] = omega[i];
            }
            wheel[18] = spin;
            let rust = tyre_call(&tyre, &setup, road.as_ref(), &wheel);
            let mut c = [f64::NAN; TYRE_CALL_OUTPUTS];
            unsafe { call(mf.as_ptr(), &c_setup, &c_road, &wheel, &mut c) };
            contacts += usize::from(rust[2] != 0.0);
            if rust.iter().all(|v| *v == 0.0) {
                assert!(c.iter().all(|v| *v == 0.0), "no contact in Rust, C {c:?}");
            }
            errors.record(&c, &rust, &scales, &|| {
                format!("sample {sample}: wheel {wheel:?}")
            });
        }
        assert!(
            contacts > samples / 2 && contacts < samples,
            "{contacts} of {samples} in contact"
        );
        errors.report(
            &format!("{name}: tyre_call at {samples} wheel states ({contacts} in contact)"),
            &CALL_OUTPUT_NAMES,
        );
        all = all.max(errors.max());
    }
    assert!(all <= 1e-12, "worst {all:e}");
}

// ---- Build hygiene -----------------------------------------------------------------------

/// Each file of the C runtime compiles alone with exactly
/// `-std=c99 -Wall -Wextra -Werror -pedantic -O2`, and without a VLA (`-Wvla -Werror`); the
/// objects define no writable data (no globals or static variables: `nm` types B, C, D, G, S,
/// V) and call no allocator.
#[test]
fn c_runtime_compiles_clean_without_globals_or_allocation() {
    let dir = c_library::scratch_dir().join(format!("objects-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sources = c_library::runtime_sources();
    assert!(sources.len() >= 10, "{sources:?}");
    for source in &sources {
        let object = dir.join(source.file_stem().unwrap()).with_extension("o");
        let mut command = c_library::compiler_command();
        command
            .args(c_library::STRICT_FLAGS)
            .arg("-c")
            .arg(source)
            .arg("-o")
            .arg(&object);
        c_library::run(command).unwrap_or_else(|e| panic!("{e}"));
        // C99 allows variable-length arrays; the runtime has none (fixed stack use)
        let mut command = c_library::compiler_command();
        command
            .args(["-std=c99", "-Wvla", "-Werror", "-fsyntax-only"])
            .arg(source);
        c_library::run(command).unwrap_or_else(|e| panic!("{e}"));
        let output = std::process::Command::new("nm")
            .arg(&object)
            .output()
            .expect("nm (binutils)");
        assert!(output.status.success());
        std::fs::remove_file(&object).unwrap();
        for line in String::from_utf8_lossy(&output.stdout).lines() {
            let fields: Vec<&str> = line.split_whitespace().collect();
            let (kind, name) = match fields.as_slice() {
                [_, kind, name] | [kind, name] => (*kind, *name),
                _ => continue,
            };
            assert!(
                !matches!(
                    kind,
                    "B" | "b" | "C" | "D" | "d" | "G" | "g" | "S" | "s" | "V"
                ),
                "{}: writable data symbol {name} ({kind})",
                source.display()
            );
            assert!(
                !(kind == "U"
                    && matches!(name, "malloc" | "calloc" | "realloc" | "free" | "alloca")),
                "{}: calls {name}",
                source.display()
            );
        }
    }
    std::fs::remove_dir(&dir).unwrap();
}

// ---- Mesh road -------------------------------------------------------------------------

use vdyn_runtime::road::friction::FrictionMap;
use vdyn_runtime::road::mesh::{MeshRoad, MeshRoadData};
use vdyn_runtime::road::{FrictionRegion, Road};

/// `vdyn_mesh_road`, pointing into a `MeshRoadData` (which must outlive it).
#[repr(C)]
struct CMeshRoad {
    ntriangles: c_int,
    vertices: *const f64,
    normals: *const f64,
    mu: *const f64,
    bounds: *const f64,
    vertical: *const u8,
    x0: f64,
    y0: f64,
    cell: f64,
    nx: c_int,
    ny: c_int,
    cell_start: *const u32,
    cell_items: *const u32,
    nregions: c_int,
    regions: *const [f64; 5],
}

fn c_mesh(data: &MeshRoadData) -> CMeshRoad {
    CMeshRoad {
        ntriangles: data.mu.len() as c_int,
        vertices: data.vertices.as_ptr(),
        normals: data.normals.as_ptr(),
        mu: data.mu.as_ptr(),
        bounds: data.bounds.as_ptr(),
        vertical: data.vertical.as_ptr(),
        x0: data.x0,
        y0: data.y0,
        cell: data.cell,
        nx: data.nx as c_int,
        ny: data.ny as c_int,
        cell_start: data.cell_start.as_ptr(),
        cell_items: data.cell_items.as_ptr(),
        nregions: data.regions.len() as c_int,
        regions: data.regions.as_ptr(),
    }
}

/// `vdyn_surface_point`
#[repr(C)]
#[derive(Default)]
struct CSurfacePoint {
    height: f64,
    normal: [f64; 3],
    gradient: [f64; 2],
    mu: f64,
}

/// A test mesh: a bumpy jittered grid over [-10, 30] × [-6, 6] (two materials, each quad
/// split along a random diagonal), a bridge deck at z = 4 over x ∈ [5, 9] and a vertical wall
/// at x = 20; an ice region over it all. Returns the OBJ text.
fn test_mesh_obj(random: &mut Random) -> String {
    use std::fmt::Write;
    let (nx, ny) = (81, 25);
    let (x0, x1, y0, y1) = (-10.0, 30.0, -6.0, 6.0);
    let (hx, hy) = ((x1 - x0) / (nx - 1) as f64, (y1 - y0) / (ny - 1) as f64);
    let mut text = String::from("# c_runtime test mesh\no road\n");
    for j in 0..ny {
        for i in 0..nx {
            let interior = i > 0 && j > 0 && i + 1 < nx && j + 1 < ny;
            let (dx, dy) = if interior {
                (
                    random.uniform(-0.3, 0.3) * hx,
                    random.uniform(-0.3, 0.3) * hy,
                )
            } else {
                (0.0, 0.0)
            };
            let (x, y): (f64, f64) = (x0 + i as f64 * hx + dx, y0 + j as f64 * hy + dy);
            let z = 0.05 * (0.7 * x).sin() * (0.9 * y).cos() + 0.01 * x;
            writeln!(text, "v {x:?} {y:?} {z:?}").unwrap();
        }
    }
    let id = |i: usize, j: usize| j * nx + i + 1;
    for j in 0..ny - 1 {
        text += if j < ny / 2 {
            "usemtl asphalt\n"
        } else {
            "usemtl gravel\n"
        };
        for i in 0..nx - 1 {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if random.below(2) == 0 {
                writeln!(text, "f {a} {b} {c}\nf {a} {c} {d}").unwrap();
            } else {
                writeln!(text, "f {a} {b} {d}\nf {b} {c} {d}").unwrap();
            }
        }
    }
    let n = nx * ny;
    text += "v 5 -6 4\nv 9 -6 4.2\nv 9 6 4.2\nv 5 6 4\nv 20 -6 0\nv 20 6 0\nv 20 6 3\n";
    text += "usemtl deck\n";
    writeln!(
        text,
        "f {} {} {}\nf {} {} {}",
        n + 1,
        n + 2,
        n + 3,
        n + 1,
        n + 3,
        n + 4
    )
    .unwrap();
    writeln!(text, "f {} {} {}", n + 5, n + 6, n + 7).unwrap();
    text
}

/// The test mesh read as a `MeshRoad`; `name` makes its scratch file unique (tests run in
/// parallel).
fn test_mesh(random: &mut Random, name: &str) -> MeshRoad {
    let path = c_library::scratch_dir().join(format!("{name}-{}.obj", std::process::id()));
    std::fs::write(&path, test_mesh_obj(random)).unwrap();
    let friction = FrictionMap::new(
        1.0,
        &[
            FrictionRegion::rectangle(0.0, 3.0, -6.0, 6.0, 0.2),
            FrictionRegion::rectangle(2.0, 4.0, -1.0, 1.0, 0.05),
        ],
    )
    .unwrap();
    let materials = vec![("asphalt".to_string(), 0.95), ("deck".to_string(), 0.7)];
    let mesh = MeshRoad::load(&path, friction, &materials, None).unwrap();
    std::fs::remove_file(&path).unwrap();
    mesh
}

#[test]
fn c_mesh_road_point_queries_equal_rust() {
    type Surface = unsafe extern "C" fn(*const CMeshRoad, f64, f64, *mut CSurfacePoint) -> c_int;
    type SurfaceNear =
        unsafe extern "C" fn(*const CMeshRoad, f64, f64, f64, *mut CSurfacePoint) -> c_int;
    let surface: Surface = unsafe { runtime().symbol("vdyn_mesh_road_surface") };
    let surface_near: SurfaceNear = unsafe { runtime().symbol("vdyn_mesh_road_surface_near") };
    let mut random = Random(31);
    let mesh = test_mesh(&mut random, "mesh_queries");
    let data = mesh.c_data();
    let c_road = c_mesh(&data);
    let mut worst = Worst::default();
    let (mut found, samples) = (0, 20000);
    for sample in 0..samples {
        // random points, 10 % off the mesh, and every 10th exactly on a vertex
        let (x, y) = if sample % 10 == 0 {
            let t = random.below(data.mu.len());
            let v = 9 * t + 3 * random.below(3);
            (data.vertices[v], data.vertices[v + 1])
        } else {
            (random.uniform(-12.0, 32.0), random.uniform(-6.6, 6.6))
        };
        let z = random.uniform(-1.0, 6.0);
        let rust = [mesh.surface(x, y), mesh.surface_near(x, y, z)];
        let mut c = [CSurfacePoint::default(), CSurfacePoint::default()];
        let hit = unsafe {
            [
                surface(&c_road, x, y, &mut c[0]),
                surface_near(&c_road, x, y, z, &mut c[1]),
            ]
        };
        for k in 0..2 {
            assert_eq!(
                rust[k].is_some(),
                hit[k] != 0,
                "query {k} at ({x}, {y}, {z})"
            );
            if let Some(r) = rust[k] {
                found += 1;
                let ck = &c[k];
                let pairs = [
                    (ck.height, r.height),
                    (ck.normal[0], r.normal.x),
                    (ck.normal[1], r.normal.y),
                    (ck.normal[2], r.normal.z),
                    (ck.gradient[0], r.gradient[0]),
                    (ck.gradient[1], r.gradient[1]),
                    (ck.mu, r.mu),
                ];
                for (cv, rv) in pairs {
                    worst.record(cv, rv, 1.0, || format!("query {k} at ({x}, {y}, {z})"));
                }
            }
        }
    }
    assert!(found > samples, "only {found} hits");
    println!(
        "mesh road ({} triangles): {found} surfaces, worst error {:e} ({})",
        data.mu.len(),
        worst.error,
        worst.at
    );
    assert!(worst.error <= 1e-13, "{worst:?}");
}

#[test]
fn c_tyre_call_on_a_mesh_road_equals_rust() {
    type TyreCallMesh = unsafe extern "C" fn(
        *const f64,
        *const CTyreSetup,
        *const CMeshRoad,
        *const [f64; TYRE_CALL_ARGUMENTS],
        *mut [f64; TYRE_CALL_OUTPUTS],
    );
    let call: TyreCallMesh = unsafe { runtime().symbol("vdyn_tyre_call_mesh") };
    let mut random = Random(37);
    let mesh = test_mesh(&mut random, "mesh_tyre_call");
    let data = mesh.c_data();
    let c_road = c_mesh(&data);
    let tyre = load_tyre(&tyre_files()[3]);
    let mf = c_mf(&tyre);
    let (fz0, r0) = (
        tyre.params.vertical.fnomin,
        tyre.params.dimension.unloaded_radius,
    );
    let mut scales = [1.0; TYRE_CALL_OUTPUTS];
    scales[..3].fill(fz0);
    scales[3..6].fill(fz0 * r0);
    let mut errors = OutputErrors::new(TYRE_CALL_OUTPUTS);
    let (mut contacts, samples) = (0, 3000);
    for sample in 0..samples {
        let setup = TyreSetup {
            mirror: sample % 2 == 1,
            use_mode: mode_of(211),
            contact: ContactMethod::SinglePoint,
            offset: Vector3::zeros(),
            spin_axis: Vector3::y(),
        };
        let c_setup = CTyreSetup {
            mirror: setup.mirror.into(),
            use_mode: 211,
            contact: 0,
            offset: [0.0; 3],
            spin_axis: [0.0, 1.0, 0.0],
        };
        let r = rotation(
            random.uniform(-0.1, 0.1),
            random.uniform(-3.2, 3.2),
            random.uniform(-3.2, 3.2),
        );
        let (x, y) = (random.uniform(-11.0, 31.0), random.uniform(-6.5, 6.5));
        // on the ground layer, or on the bridge deck
        let ground = match mesh.surface_near(x, y, 1.0) {
            Some(s) if sample % 5 != 0 => s.height,
            _ => mesh.height(x, y).unwrap_or(0.0),
        };
        let z = ground + r0 - random.uniform(-0.02, 0.06);
        let speed = random.uniform(-30.0, 30.0);
        let mut wheel = [0.0; TYRE_CALL_ARGUMENTS];
        wheel[..9].copy_from_slice(&r);
        wheel[9..12].copy_from_slice(&[x, y, z]);
        let omega = [
            random.uniform(-0.3, 0.3),
            speed / r0,
            random.uniform(-0.5, 0.5),
        ];
        let v = [speed, random.uniform(-1.5, 1.5), random.uniform(-0.3, 0.3)];
        let o = [x, y, z];
        let w_cross_o = [
            omega[1] * o[2] - omega[2] * o[1],
            omega[2] * o[0] - omega[0] * o[2],
            omega[0] * o[1] - omega[1] * o[0],
        ];
        for i in 0..3 {
            wheel[12 + i] = v[i] - w_cross_o[i];
            wheel[15 + i] = omega[i];
        }
        wheel[18] = speed / r0 * random.uniform(0.8, 1.2);
        let rust = tyre_call(&tyre, &setup, &mesh, &wheel);
        let mut c = [f64::NAN; TYRE_CALL_OUTPUTS];
        unsafe { call(mf.as_ptr(), &c_setup, &c_road, &wheel, &mut c) };
        contacts += usize::from(rust[2] != 0.0);
        errors.record(&c, &rust, &scales, &|| {
            format!("sample {sample}: wheel {wheel:?}")
        });
    }
    assert!(contacts > samples / 2, "{contacts} of {samples} in contact");
    errors.report(
        &format!("mesh road: tyre_call at {samples} wheel states ({contacts} in contact)"),
        &CALL_OUTPUT_NAMES,
    );
    assert!(errors.max() <= 1e-12, "worst {:e}", errors.max());
}

/// `vdyn_vertical_force`
#[repr(C)]
struct CVerticalForce {
    fz: f64,
    dfz_drho: f64,
    dfz_drho_dot: f64,
}

#[test]
fn c_vertical_force_equals_rust() {
    type VerticalForce =
        unsafe extern "C" fn(*const f64, f64, f64, f64, f64, f64, f64, f64) -> CVerticalForce;
    let f: VerticalForce = unsafe { runtime().symbol("vdyn_mf_vertical_force") };
    let mut random = Random(41);
    let mut all = 0.0f64;
    for (name, tyre) in test_tyres() {
        let mf = c_mf(&tyre);
        let p = &tyre.params;
        let (fz0, r0) = (p.vertical.fnomin, p.dimension.unloaded_radius);
        // deflections up to beyond bottoming (R0 - rim - offset)
        let bottoming = r0 - p.dimension.rim_radius - p.vertical.bottom_offst;
        let mut errors = OutputErrors::new(3);
        let scales = [fz0, p.vertical.vertical_stiffness, 1.0];
        for _ in 0..5000 {
            let rho = random.uniform(-0.01, 1.2 * bottoming);
            let rho_dot = random.uniform(-3.0, 3.0);
            let omega = random.uniform(-150.0, 150.0);
            let gamma = random.uniform(-0.15, 0.15);
            let fx = random.uniform(-1.5, 1.5) * fz0;
            let fy = random.uniform(-1.5, 1.5) * fz0;
            let pressure = if random.below(4) == 0 {
                0.0
            } else {
                random.uniform(0.7, 1.3) * p.operating.nompres
            };
            let r = tyre.vertical_force(rho, rho_dot, omega, gamma, fx, fy, pressure);
            let c = unsafe { f(mf.as_ptr(), rho, rho_dot, omega, gamma, fx, fy, pressure) };
            errors.record(
                &[c.fz, c.dfz_drho, c.dfz_drho_dot],
                &[r.fz, r.dfz_drho, r.dfz_drho_dot],
                &scales,
                &|| format!("rho {rho}, rho_dot {rho_dot}, omega {omega}, gamma {gamma}, Fx {fx}, Fy {fy}, p {pressure}"),
            );
        }
        errors.report(
            &format!("{name}: vertical force"),
            &["Fz", "dFz/drho", "dFz/drho_dot"],
        );
        all = all.max(errors.max());
    }
    assert!(all <= 1e-12, "worst {all:e}");
}

/// Road friction reaches the forces the same way in C and Rust: a Rust flat road of μ = 1
/// with a friction region of μ_r under the wheel, a Rust flat road of μ = μ_r and the C flat
/// road of μ = μ_r give the same `tyre_call` outputs, and the forces do change with μ_r.
#[test]
fn c_tyre_call_on_a_low_friction_flat_road_equals_rust() {
    let call: TyreCall = unsafe { runtime().symbol("vdyn_tyre_call") };
    let tyre = load_tyre(&tyre_files()[3]);
    let mf = c_mf(&tyre);
    let fz0 = tyre.params.vertical.fnomin;
    let r0 = tyre.params.dimension.unloaded_radius;
    // rolling at 20 m/s, braking (spin below free rolling), side slip, 3 cm penetration
    let mut wheel = [0.0; TYRE_CALL_ARGUMENTS];
    wheel[..9].copy_from_slice(&rotation(0.03, 0.0, 0.08));
    wheel[9..12].copy_from_slice(&[4.0, -1.0, r0 - 0.03]);
    let omega = [0.0, -0.9 * 20.0 / r0, 0.1];
    let o = [4.0, -1.0, r0 - 0.03];
    let w_cross_o = [
        omega[1] * o[2] - omega[2] * o[1],
        omega[2] * o[0] - omega[0] * o[2],
        omega[0] * o[1] - omega[1] * o[0],
    ];
    let v = [20.0, 0.0, 0.0];
    for i in 0..3 {
        wheel[12 + i] = v[i] - w_cross_o[i];
        wheel[15 + i] = omega[i];
    }
    wheel[18] = 0.9 * 20.0 / r0;
    let mut previous_fx = None;
    for road_mu in [1.0, 0.8, 0.5, 0.3] {
        let flat = |mu: f64, regions: Vec<FrictionRegion>| {
            build(&RoadConfig::Flat {
                height0: 0.0,
                slope: 0.0,
                bank: 0.0,
                mu,
                regions,
                triangle_size: 0.1,
            })
            .unwrap()
        };
        let with_region = flat(
            1.0,
            vec![FrictionRegion::rectangle(0.0, 10.0, -5.0, 5.0, road_mu)],
        );
        let uniform = flat(road_mu, Vec::new());
        let c_road = CFlatRoad {
            height0: 0.0,
            slope: 0.0,
            bank: 0.0,
            mu: road_mu,
        };
        for (code, mirror) in [(211, false), (211, true), (121, false), (222, true)] {
            let setup = TyreSetup {
                mirror,
                use_mode: mode_of(code),
                contact: ContactMethod::SinglePoint,
                offset: Vector3::zeros(),
                spin_axis: Vector3::y(),
            };
            let c_setup = CTyreSetup {
                mirror: mirror.into(),
                use_mode: code as c_int,
                contact: 0,
                offset: [0.0; 3],
                spin_axis: [0.0, 1.0, 0.0],
            };
            let rust_region = tyre_call(&tyre, &setup, with_region.as_ref(), &wheel);
            let rust = tyre_call(&tyre, &setup, uniform.as_ref(), &wheel);
            let mut c = [f64::NAN; TYRE_CALL_OUTPUTS];
            unsafe { call(mf.as_ptr(), &c_setup, &c_road, &wheel, &mut c) };
            assert!(rust[2] > 0.0, "in contact: {rust:?}");
            for k in 0..TYRE_CALL_OUTPUTS {
                assert_eq!(
                    rust_region[k], rust[k],
                    "{} region vs road mu",
                    CALL_OUTPUT_NAMES[k]
                );
                let scale = if k < 3 {
                    fz0
                } else if k < 6 {
                    fz0 * r0
                } else {
                    1.0
                };
                let error = (c[k] - rust[k]).abs() / scale.max(rust[k].abs());
                assert!(
                    error <= 1e-12,
                    "mu {road_mu}, {code}: {} C {} Rust {}",
                    CALL_OUTPUT_NAMES[k],
                    c[k],
                    rust[k]
                );
            }
            if (code, mirror) == (211, false) {
                // braking at 10 % slip: |Fx| falls with the road's friction
                if let Some(fx) = previous_fx {
                    assert!(
                        rust[0].abs() < 0.95 * f64::abs(fx),
                        "mu {road_mu}: {} {fx}",
                        rust[0]
                    );
                }
                previous_fx = Some(rust[0]);
            }
        }
    }
}

/// An invalid use mode or the enveloping contact (not in C) give NaN, never a silent zero.
#[test]
fn c_tyre_call_rejects_what_it_cannot_evaluate() {
    let call: TyreCall = unsafe { runtime().symbol("vdyn_tyre_call") };
    let tyre = load_tyre(&tyre_files()[3]);
    let mf = c_mf(&tyre);
    let road = CFlatRoad {
        height0: 0.0,
        slope: 0.0,
        bank: 0.0,
        mu: 1.0,
    };
    let mut wheel = [0.0; TYRE_CALL_ARGUMENTS];
    wheel[..9].copy_from_slice(&rotation(0.0, 0.0, 0.0));
    wheel[11] = tyre.params.dimension.unloaded_radius - 0.02;
    for (use_mode, contact) in [(211, 0), (311, 0), (213, 0), (11, 0), (211, 1)] {
        let setup = CTyreSetup {
            mirror: 0,
            use_mode,
            contact,
            offset: [0.0; 3],
            spin_axis: [0.0, 1.0, 0.0],
        };
        let mut out = [0.0; TYRE_CALL_OUTPUTS];
        unsafe { call(mf.as_ptr(), &setup, &road, &wheel, &mut out) };
        if (use_mode, contact) == (211, 0) {
            assert!(out[2] > 0.0 && out.iter().all(|v| v.is_finite()), "{out:?}");
        } else {
            assert!(
                out.iter().all(|v| v.is_nan()),
                "{use_mode}/{contact}: {out:?}"
            );
        }
    }
}
