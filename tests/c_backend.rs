//! The generated C (generated/c, built with the C runtime by build.rs and called through FFI)
//! against the generated Rust (DESIGN §8: "generated C equals generated Rust the same way"):
//! matrices and one step from random states to 1e-12 relative, 10 s input programmes to 1e-9,
//! the truck's C initialiser against `maneuver::settle_at_speed` to 1e-6, and every file
//! compiled with the strict flags of the issue.

include!(concat!(env!("OUT_DIR"), "/c_models.rs"));

use std::path::{Path, PathBuf};

use vdyn_formulation::initial_state::settle_at_speed;
use vdyn_formulation::vehicle::Vehicle;
use vdyn_formulation::{Data, Dynamics};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model_file(module: &str) -> vdyn_formulation::model::Model {
    vdyn_gen::load_model(&root().join(format!("models/{module}.yaml"))).expect("model")
}

/// xorshift64*: reproducible pseudo-random numbers in [-1, 1].
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + b.abs())
}

fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| relative(*x, *y))
        .fold(0.0, f64::max)
}

fn rust_model(
    module: &str,
    t: f64,
    q: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
) -> Box<dyn Dynamics> {
    vdyn_generated::simulation(module, t, q, qd, inputs)
        .unwrap_or_else(|| panic!("no generated Rust module `{module}`"))
        .unwrap_or_else(|e| panic!("{module}: {e}"))
}

/// A vehicle (`truck`, `car`) settled straight at `speed` by the Rust maneuver code.
fn vehicle_settled(module: &str, speed: f64) -> (Vec<f64>, Vec<f64>) {
    let model = model_file(module);
    let vehicle = Vehicle::from_model(&model).expect("vehicle");
    let mut data = Data::new(&model).expect("data");
    let inputs = vec![InputSample::default(); model.inputs.len()];
    let s = settle_at_speed(&model, &mut data, &vehicle, speed, &inputs).expect("settle");
    (s.q.as_slice().to_vec(), s.qd.as_slice().to_vec())
}

fn truck_settled(speed: f64) -> (Vec<f64>, Vec<f64>) {
    vehicle_settled("truck", speed)
}

/// The truck settled at 80 km/h, computed once.
fn truck_at_80() -> &'static (Vec<f64>, Vec<f64>) {
    static SETTLED: std::sync::OnceLock<(Vec<f64>, Vec<f64>)> = std::sync::OnceLock::new();
    SETTLED.get_or_init(|| truck_settled(80.0 / 3.6))
}

/// The car settled at 80 km/h, computed once.
fn car_at_80() -> &'static (Vec<f64>, Vec<f64>) {
    static SETTLED: std::sync::OnceLock<(Vec<f64>, Vec<f64>)> = std::sync::OnceLock::new();
    SETTLED.get_or_init(|| vehicle_settled("car", 80.0 / 3.6))
}

/// A random state of `module` (a vehicle: around its settled 80 km/h state, in contact).
fn random_state(module: &str, nq: usize, rng: &mut Random) -> (Vec<f64>, Vec<f64>) {
    let settled = match module {
        "truck" => Some(truck_at_80()),
        "car" => Some(car_at_80()),
        _ => None,
    };
    if let Some(settled) = settled {
        let (mut q, mut qd) = settled.clone();
        for k in 0..nq {
            q[k] += 2e-3 * rng.next();
            qd[k] += 0.05 * rng.next();
        }
        (q, qd)
    } else {
        (
            (0..nq).map(|_| 0.5 * rng.next()).collect(),
            (0..nq).map(|_| rng.next()).collect(),
        )
    }
}

#[test]
fn every_generated_rust_module_has_its_c_twin() {
    for module in [
        "pendulum",
        "floating_tree",
        "steered_knuckle",
        "truck",
        "car",
    ] {
        assert!(MODELS.contains(&module), "no C for {module}: {MODELS:?}");
    }
}

#[test]
fn matrices_and_one_step_from_random_states_equal_generated_rust() {
    let mut rng = Random(0x9E37_79B9_7F4A_7C15);
    for &module in MODELS {
        let model = model_file(module);
        let mut data = Data::new(&model).expect("data");
        let mut c = model_c(module);
        let (nq, ni) = (c.nq(), c.ni());
        let (mut matrices, mut states) = (0.0_f64, 0.0_f64);
        let (mut iterations, mut compared) = (0, 0);
        for _ in 0..200 {
            if compared == 20 {
                break;
            }
            let (q, qd) = random_state(module, nq, &mut rng);
            let inputs: Vec<InputSample> = (0..ni)
                .map(|_| InputSample {
                    value: rng.next(),
                    rate: rng.next(),
                    accel: rng.next(),
                })
                .collect();
            // C evaluate against the generic solver (the Rust module equals it to 1e-17).
            vdyn_formulation::evaluate(&model, &mut data, 0.0, &q, &qd, &inputs).expect("evaluate");
            let (m, f, k, d) = c.evaluate(&q, &qd, &inputs);
            let scale = |v: &[f64]| v.iter().fold(1.0_f64, |s, x| s.max(x.abs()));
            let generic = |x: &vdyn_formulation::nalgebra::DMatrix<f64>| -> Vec<f64> {
                (0..nq)
                    .flat_map(|r| (0..nq).map(move |c| (r, c)))
                    .map(|(r, c)| x[(r, c)])
                    .collect()
            };
            for (mine, theirs) in [
                (m, generic(&data.mass)),
                (f, data.forces.as_slice().to_vec()),
                (k, generic(&data.stiffness)),
                (d, generic(&data.damping)),
            ] {
                let s = scale(&theirs);
                let e = mine
                    .iter()
                    .zip(&theirs)
                    .map(|(a, b)| (a - b).abs() / s)
                    .fold(0.0, f64::max);
                matrices = matrices.max(e);
            }
            // One step from the same state (q̈ from the Rust module's M q̈ = Q). A random state
            // outside a macro-joint table's range can have a singular M: draw another.
            let Some(Ok(mut rust)) = vdyn_generated::simulation(module, 0.0, &q, &qd, &inputs)
            else {
                continue;
            };
            compared += 1;
            c.set_state(0.0, &q, &qd, rust.qdd());
            let report = rust.step(&inputs).expect("rust step");
            let status = c.step(&inputs);
            assert_eq!(
                status.code,
                if report.converged { 0 } else { 1 },
                "{module}"
            );
            assert_eq!(status.iterations as usize, report.iterations, "{module}");
            iterations += report.iterations;
            for (a, b) in [
                (c.q(), rust.q()),
                (c.qd(), rust.qd()),
                (c.qdd(), rust.qdd()),
            ] {
                states = states.max(worst(a, b));
            }
        }
        assert_eq!(compared, 20, "{module}: too few regular random states");
        eprintln!(
            "{module}: M,Q,K,C C vs generic {matrices:.1e}, one step q,qd,qdd C vs Rust {states:.1e} ({iterations} Newton iterations)"
        );
        assert!(matrices <= 1e-12, "{module}: matrices {matrices:e}");
        assert!(states <= 1e-12, "{module}: step {states:e}");
    }
}

/// `fn rust_stage(module, stage, q, q̇, inputs)`: the generated Rust stage kernel `stage`
/// (0 `mass_matrix`, 1 `generalized_forces`, 2 `tangent_matrices`) into zeroed matrices,
/// `(M, Q, K, C)` row-major, as `CModel::stage`.
macro_rules! rust_stage {
    ($($module:ident),*) => {
        fn rust_stage(
            module: &str,
            stage: usize,
            q: &[f64],
            qd: &[f64],
            inputs: &[InputSample],
        ) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
            match module {
                $(stringify!($module) => {
                    use vdyn_generated::$module as g;
                    type Kernel = fn(
                        &g::Parameters,
                        &g::Precomputed,
                        &[f64; g::NQ],
                        &[f64; g::NQ],
                        &[InputSample; g::NI],
                        &mut g::Matrices,
                    );
                    let kernels: [Kernel; 3] =
                        [g::mass_matrix, g::generalized_forces, g::tangent_matrices];
                    let p = g::Parameters::default();
                    let mut out = g::Matrices::default();
                    kernels[stage](
                        &p,
                        &g::precomputed(&p),
                        q.try_into().expect("nq"),
                        qd.try_into().expect("nq"),
                        inputs.try_into().expect("ni"),
                        &mut out,
                    );
                    let flat = |x: &[[f64; g::NQ]; g::NQ]| x.iter().flatten().copied().collect();
                    (flat(&out.mass), out.forces.to_vec(), flat(&out.stiffness), flat(&out.damping))
                })*
                _ => panic!("no generated Rust module `{module}`"),
            }
        }
    };
}

rust_stage!(
    car,
    double_pendulum,
    driven_cart,
    floating_tree,
    macro_linear,
    pendulum,
    prismatic_line,
    quarter_car,
    roll_bar_axle,
    roll_bar_point,
    spring_pendulum,
    steered_knuckle,
    truck
);

/// Beyond their tables' ranges (macro-joint coordinates a whole range outside, DESIGN §3:
/// linear extrapolation) the C stage kernels still equal the Rust ones bit for bit.
#[test]
fn stage_kernels_beyond_the_tables_equal_generated_rust() {
    let mut rng = Random(0x51_7CC1_B727_220A);
    for module in ["macro_linear", "steered_knuckle"] {
        let c = model_c(module);
        let (nq, ni) = (c.nq(), c.ni());
        for _ in 0..20 {
            let q: Vec<f64> = (0..nq)
                .map(|_| {
                    let x = rng.next();
                    x.signum() * 1.5 + 2.0 * x
                })
                .collect();
            let qd: Vec<f64> = (0..nq).map(|_| rng.next()).collect();
            let inputs: Vec<InputSample> = (0..ni)
                .map(|_| InputSample {
                    value: 20.0 * rng.next(),
                    rate: rng.next(),
                    accel: rng.next(),
                })
                .collect();
            for stage in 0..3 {
                let (cm, cf, ck, cd) = c.stage(stage, &q, &qd, &inputs);
                let (rm, rf, rk, rd) = rust_stage(module, stage, &q, &qd, &inputs);
                for (what, a, b) in [("M", cm, rm), ("Q", cf, rf), ("K", ck, rk), ("C", cd, rd)] {
                    assert!(a.iter().all(|x| x.is_finite()), "{module} {what} at {q:?}");
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(
                        bits(&a),
                        bits(&b),
                        "{module} stage {stage}: {what} at {q:?}"
                    );
                }
            }
        }
    }
}

/// The C stage kernels (`<m>_mass_matrix`, `<m>_generalized_forces`, `<m>_tangent_matrices`)
/// equal the Rust ones bit for bit at random states, and leave what they do not own zero.
#[test]
fn stage_kernels_equal_generated_rust() {
    let mut rng = Random(0x2545_F491_4F6C_DD1D);
    for &module in MODELS {
        let c = model_c(module);
        let (nq, ni) = (c.nq(), c.ni());
        for _ in 0..20 {
            let (q, qd) = random_state(module, nq, &mut rng);
            let inputs: Vec<InputSample> = (0..ni)
                .map(|_| InputSample {
                    value: rng.next(),
                    rate: rng.next(),
                    accel: rng.next(),
                })
                .collect();
            for stage in 0..3 {
                let (cm, cf, ck, cd) = c.stage(stage, &q, &qd, &inputs);
                let (rm, rf, rk, rd) = rust_stage(module, stage, &q, &qd, &inputs);
                for (what, a, b) in [("M", cm, rm), ("Q", cf, rf), ("K", ck, rk), ("C", cd, rd)] {
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&a), bits(&b), "{module} stage {stage}: {what}");
                    let owned = match stage {
                        0 => what == "M",
                        1 => what == "Q",
                        _ => what == "K" || what == "C",
                    };
                    if !owned {
                        assert!(
                            a.iter().all(|x| *x == 0.0),
                            "{module} stage {stage} wrote {what}"
                        );
                    }
                }
            }
        }
    }
}

fn model_c(module: &str) -> Box<dyn CModel> {
    model(module).unwrap_or_else(|| panic!("no C model `{module}`"))
}

/// Runs `steps` steps of C and Rust side by side from the same state; max relative error of
/// (q, q̇) and of q̈.
fn programme(
    module: &str,
    q0: &[f64],
    qd0: &[f64],
    steps: usize,
    inputs_at: impl Fn(f64) -> Vec<InputSample>,
) -> (f64, f64) {
    let mut rust = rust_model(module, 0.0, q0, qd0, &inputs_at(0.0));
    let mut c = model_c(module);
    c.set_state(0.0, q0, qd0, rust.qdd());
    let dt = model_file(module).integrator.dt;
    let (mut states, mut accelerations) = (0.0_f64, 0.0_f64);
    for n in 0..steps {
        let inputs = inputs_at(rust.time() + dt);
        rust.step(&inputs)
            .unwrap_or_else(|e| panic!("{module}: Rust step {n}: {e}"));
        let status = c.step(&inputs);
        assert!(status.code <= 1, "{module}: C step {n}: {status:?}");
        states = states
            .max(worst(c.q(), rust.q()))
            .max(worst(c.qd(), rust.qd()));
        accelerations = accelerations.max(worst(c.qdd(), rust.qdd()));
    }
    assert!((c.time() - rust.time()).abs() < 1e-12);
    (states, accelerations)
}

/// Steering-wheel ramp to `amplitude` in 0.2 s at t = 1 s.
fn step_steer(t: f64, amplitude: f64) -> InputSample {
    let (value, rate) = if t < 1.0 {
        (0.0, 0.0)
    } else if t < 1.2 {
        (amplitude * (t - 1.0) / 0.2, amplitude / 0.2)
    } else {
        (amplitude, 0.0)
    };
    InputSample {
        value,
        rate,
        accel: 0.0,
    }
}

/// A sine sweep of `amplitude`, 0.2 → 2 Hz over 10 s: phase 2π (0.2 t + 0.09 t²).
fn sine_sweep(t: f64, amplitude: f64) -> InputSample {
    let phase = 2.0 * std::f64::consts::PI * (0.2 * t + 0.09 * t * t);
    let omega = 2.0 * std::f64::consts::PI * (0.2 + 0.18 * t);
    InputSample {
        value: amplitude * phase.sin(),
        rate: amplitude * omega * phase.cos(),
        accel: -amplitude * omega * omega * phase.sin()
            + amplitude * 2.0 * std::f64::consts::PI * 0.18 * phase.cos(),
    }
}

fn torque(t: f64) -> InputSample {
    InputSample {
        value: 20.0 * (0.5 * t).sin(),
        rate: 10.0 * (0.5 * t).cos(),
        accel: -5.0 * (0.5 * t).sin(),
    }
}

/// q̈ = 4/dt² q + …: Newton's 1e-9 tolerance on Δq allows it 4/dt² times more than q (as
/// generated/tests/maneuvers.rs), so q̈ is held to 1e-6.
fn check(what: &str, (states, accelerations): (f64, f64)) {
    eprintln!("{what}: max error C vs Rust q, qd {states:.2e}, qdd {accelerations:.2e}");
    assert!(states <= 1e-9, "{what}: q, qd {states:e}");
    assert!(accelerations <= 1e-6, "{what}: qdd {accelerations:e}");
}

#[test]
fn steered_knuckle_10_s_step_steer_and_sine_sweep() {
    let (q0, qd0) = ([0.0, 0.02, 0.0], [0.0, 0.0, 5.0]);
    check(
        "steered_knuckle step steer",
        programme("steered_knuckle", &q0, &qd0, 10_000, |t| {
            vec![step_steer(t, 2.0), torque(t)]
        }),
    );
    check(
        "steered_knuckle sine sweep",
        programme("steered_knuckle", &q0, &qd0, 10_000, |t| {
            vec![sine_sweep(t, 1.5), torque(t)]
        }),
    );
}

#[test]
fn driven_cart_10_s_drive_programme() {
    let nq = model_file("driven_cart").nq();
    check(
        "driven_cart drive torque",
        programme("driven_cart", &vec![0.0; nq], &vec![0.0; nq], 10_000, |t| {
            vec![torque(t)]
        }),
    );
}

/// The truck from its settled 80 km/h state: a steering-wheel step (0.4 rad) and a sine sweep
/// (±0.4 rad, 0.2 → 2 Hz), other inputs zero.
#[test]
fn truck_10_s_step_steer_and_sine_sweep_from_80_kmh() {
    let model = model_file("truck");
    let steer = model
        .inputs
        .iter()
        .position(|i| i.name == "steering_wheel_angle")
        .expect("steering input");
    let ni = model.inputs.len();
    let (q0, qd0) = truck_at_80().clone();
    let with = |s: InputSample| {
        let mut v = vec![InputSample::default(); ni];
        v[steer] = s;
        v
    };
    check(
        "truck step steer",
        programme("truck", &q0, &qd0, 10_000, |t| with(step_steer(t, 0.4))),
    );
    check(
        "truck sine sweep",
        programme("truck", &q0, &qd0, 10_000, |t| with(sine_sweep(t, 0.4))),
    );
}

/// `truck_init` (the C settle at speed) equals `settle_at_speed`, and q̈ the Rust module's.
#[test]
fn truck_init_settles_as_settle_at_speed() {
    let model = model_file("truck");
    let inputs = vec![InputSample::default(); model.inputs.len()];
    for speed in [80.0 / 3.6, 0.0] {
        let (q, qd) = truck_settled(speed);
        let mut c = model_c("truck");
        assert_eq!(c.init(&inputs, speed), 0, "truck_init at {speed} m/s");
        let rust = rust_model("truck", 0.0, &q, &qd, &inputs);
        let (eq, eqd, eqdd) = (
            worst(c.q(), &q),
            worst(c.qd(), &qd),
            worst(c.qdd(), rust.qdd()),
        );
        eprintln!("truck_init at {speed:.3} m/s vs settle_at_speed: q {eq:.1e}, qd {eqd:.1e}, qdd {eqdd:.1e}");
        assert!(eq <= 1e-6 && eqd <= 1e-6, "q {eq:e}, qd {eqd:e}");
        assert!(eqdd <= 1e-6, "qdd {eqdd:e}");
        assert_eq!(c.time(), 0.0);
    }
}

/// A model that is not a vehicle starts at rest at q = 0 with q̈ from M q̈ = Q.
#[test]
fn init_of_other_models_is_rest_at_zero() {
    for module in ["floating_tree", "double_pendulum"] {
        let mut c = model_c(module);
        let nq = c.nq();
        let zeros = vec![0.0; nq];
        assert_eq!(c.init(&[], 3.0), 0);
        let rust = rust_model(module, 0.0, &zeros, &zeros, &[]);
        assert_eq!(c.q(), &zeros[..]);
        assert_eq!(c.qd(), &zeros[..]);
        assert!(worst(c.qdd(), rust.qdd()) <= 1e-12, "{module}");
    }
}

fn c_sources(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("C folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "c"))
        .collect();
    files.sort();
    files
}

/// Every generated file compiles with exactly `cc -std=c99 -Wall -Wextra -Werror -pedantic -O2`.
#[test]
fn generated_c_is_clean_under_strict_flags() {
    let scratch = std::env::temp_dir().join(format!("vdyn-c-strict-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch");
    let files = c_sources(&root().join("generated/c"));
    assert!(!files.is_empty());
    let out = std::process::Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-c",
        ])
        .arg("-I")
        .arg(root().join("generated/c"))
        .arg("-I")
        .arg(root().join("vdyn-runtime/c"))
        .args(&files)
        .current_dir(&scratch)
        .output()
        .expect("run cc");
    assert!(
        out.status.success() && out.stderr.is_empty(),
        "cc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Reentrant and heap-free: no writable data (sections .data and .bss empty; constant
    // tables holding pointers live in .data.rel.ro, read-only after relocation) and no allocator.
    let objects: Vec<PathBuf> = files
        .iter()
        .map(|f| scratch.join(f.with_extension("o").file_name().expect("name")))
        .collect();
    let sections = std::process::Command::new("size")
        .arg("-A")
        .args(&objects)
        .output()
        .expect("run size");
    assert!(sections.status.success(), "size failed");
    for line in String::from_utf8_lossy(&sections.stdout).lines() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        if let [name, bytes, ..] = fields.as_slice() {
            let writable = *name == ".data"
                || *name == ".bss"
                || (name.starts_with(".data.") && !name.starts_with(".data.rel.ro"))
                || name.starts_with(".bss.");
            if writable {
                assert_eq!(*bytes, "0", "writable section {name} in the generated C");
            }
        }
    }
    let nm = std::process::Command::new("nm")
        .args(&objects)
        .output()
        .expect("run nm");
    let symbols = String::from_utf8_lossy(&nm.stdout).into_owned();
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(nm.status.success(), "nm failed");
    for line in symbols.lines() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        if let [.., kind, name] = fields.as_slice() {
            assert!(
                !matches!(*kind, "B" | "b" | "C"),
                "zero-initialised global `{name}` in the generated C"
            );
            assert!(
                !matches!(*name, "malloc" | "calloc" | "realloc" | "free"),
                "the generated C calls `{name}`"
            );
        }
    }
}

/// The generated C truck's event wrapper (`truck_events_update`: the printed output indices,
/// tyre sides and `events:` thresholds around `vdyn_events_update`, vdyn-runtime/c/vdyn_events.c)
/// against the Rust detector (`vdyn_runtime::events::EventDetector`) in a limit step steer
/// (120 km/h, 270° at the wheel). The Rust detector is wired here from the model (roll,
/// sideslip, speed and each tyre's Fz found by channel name in the C step's outputs, the tyres'
/// sides, the chassis β, `Model::events`), as `vdyn_maneuver`'s `EventMonitor` does; both must
/// give the same flags and the same lifted tyres at every step, and the run must lift a wheel
/// (the test is about something).
#[test]
fn c_event_flags_equal_the_rust_detector_on_a_truck_limit_step_steer() {
    use vdyn_formulation::events::{EventDetector, EventLimits, EVENT_WHEEL_LIFT};
    use vdyn_formulation::model::ForceKind;
    use vdyn_formulation::outputs::channels;

    /// `vdyn_events` (vdyn_runtime.h).
    #[repr(C)]
    struct CDetector {
        unloaded_since: [f64; 32],
        unloaded: std::os::raw::c_ulong,
        lifted: std::os::raw::c_ulong,
        off_road: std::os::raw::c_ulong,
        flags: std::os::raw::c_uint,
    }
    /// `truck_events` (generated/c/truck.h).
    #[repr(C)]
    struct TruckEvents {
        limits: EventLimits,
        detector: CDetector,
    }
    extern "C" {
        fn truck_step(
            s: *mut truck::State,
            p: *const u64,
            i: *const truck::Inputs,
            o: *mut truck::Outputs,
        ) -> Status;
        fn truck_events_init(e: *mut TruckEvents);
        fn truck_events_update(
            e: *mut TruckEvents,
            s: *const truck::State,
            y: *const truck::Outputs,
        ) -> std::os::raw::c_uint;
    }

    let model = model_file("truck");
    let vehicle = Vehicle::from_model(&model).unwrap();
    // Output y[k] is channel k + 1 (the CSV's `t` is not an output).
    let chans = channels(&model, &vehicle);
    let y_of = |name: &str| chans.iter().position(|c| c.name == name).unwrap() - 1;
    let (roll, sideslip, vx, vy) = (y_of("roll"), y_of("sideslip"), y_of("vx"), y_of("vy"));
    let fz: Vec<usize> = vehicle
        .tyres
        .iter()
        .map(|&f| y_of(&format!("{}_fz", model.forces[f].name)))
        .collect();
    let sides: Vec<_> = vehicle
        .tyres
        .iter()
        .map(|&f| match &model.forces[f].kind {
            ForceKind::Tyre(t) => t.side,
            _ => unreachable!(),
        })
        .collect();
    let beta = vehicle.chassis_coordinates[4];
    let steer = vehicle.steering_input.unwrap();

    // SAFETY: a plain struct of the declared layout, live for the calls.
    let mut c_events: TruckEvents = unsafe { std::mem::zeroed() };
    unsafe { truck_events_init(&mut c_events) };
    assert_eq!(
        c_events.limits, model.events,
        "the C thresholds are the model file's"
    );
    let mut rust = EventDetector::new(model.events, &sides);

    let mut c = truck::Model::new();
    let ni = model.inputs.len();
    let mut inputs = vec![InputSample::default(); ni];
    assert_eq!(c.init(&inputs, 120.0 / 3.6), 0);
    let mut y = [0.0f64; 48];
    let (mut lifted_steps, mut steps) = (0, 0);
    let dt = model.integrator.dt;
    for n in 1..=8000 {
        let t = n as f64 * dt;
        inputs[steer] = step_steer(t, 270f64.to_radians());
        let i = truck::inputs(&inputs);
        // SAFETY: as above; `y` holds TRUCK_NO outputs (`truck_outputs` is their array).
        let status = unsafe {
            truck_step(
                &mut c.state,
                c.params.as_ptr(),
                &i,
                y.as_mut_ptr().cast::<truck::Outputs>(),
            )
        };
        assert!(
            status.code <= 1 || status.code == 5,
            "C step {n}: {status:?}"
        );
        let c_flags = unsafe {
            truck_events_update(&mut c_events, &c.state, y.as_ptr().cast::<truck::Outputs>())
        };
        let loads: Vec<f64> = fz.iter().map(|&k| y[k]).collect();
        let sample = vdyn_formulation::events::VehicleSample {
            t: c.state.t,
            roll: y[roll],
            sideslip: y[sideslip],
            speed: y[vx].hypot(y[vy]),
            cardan_beta: c.state.q[beta],
        };
        let rust_flags = rust.update(&sample, &loads, &vec![false; loads.len()]);
        assert_eq!(c_flags, rust_flags, "flags at step {n} (t = {t})");
        assert_eq!(
            c_events.detector.lifted as u32,
            rust.lifted(),
            "lifted at step {n}"
        );
        steps = n;
        lifted_steps += usize::from(c_flags & EVENT_WHEEL_LIFT != 0);
        if c_flags & vdyn_formulation::events::EVENT_ROLLOVER != 0 {
            break;
        }
    }
    let events: Vec<_> = rust
        .events()
        .iter()
        .map(|e| (e.kind, e.tyre, e.t_start))
        .collect();
    eprintln!("C truck 120 km/h 270 deg: {steps} steps, {lifted_steps} with a wheel lifted; events {events:?}");
    assert!(lifted_steps > 0, "the run lifts no wheel: {events:?}");
}

/// The steered knuckle's inputs for the range tests: a steering-wheel step to 10 rad at 1 s,
/// beyond the steering table (±8 rad) and, through its ±0.645 rad output, beyond the knuckle
/// table's steer axis (±0.5 rad); the drive torque programme.
fn steer_beyond_the_tables(t: f64) -> Vec<InputSample> {
    vec![step_steer(t, 10.0), torque(t)]
}

/// Per-table range counters (DESIGN §3): on the same run the C state's `table_exits` equal
/// the Rust tables' `range_exits`, table by table and by element name, and the C total is
/// their sum.
#[test]
fn per_table_range_exits_equal_generated_rust() {
    for (module, q0, qd0, steps, inputs_at) in [
        (
            "steered_knuckle",
            vec![0.0, 0.02, 0.0],
            vec![0.0, 0.0, 5.0],
            3000,
            &steer_beyond_the_tables as &dyn Fn(f64) -> Vec<InputSample>,
        ),
        // from beyond its table's upper end (s = 1) at speed: out and back in
        ("macro_linear", vec![1.2], vec![3.0], 2000, &|_| vec![]),
    ] {
        let mut rust = rust_model(module, 0.0, &q0, &qd0, &inputs_at(0.0));
        // the Rust tables counted the initial evaluation; the C state starts at zero
        let start = rust.table_range_exits();
        let mut c = model_c(module);
        c.set_state(0.0, &q0, &qd0, rust.qdd());
        let dt = model_file(module).integrator.dt;
        for n in 0..steps {
            let inputs = inputs_at(rust.time() + dt);
            rust.step(&inputs)
                .unwrap_or_else(|e| panic!("{module}: Rust step {n}: {e}"));
            let status = c.step(&inputs);
            assert!(
                matches!(status.code, 0 | 1 | 5),
                "{module}: C step {n}: {status:?}"
            );
        }
        let rust_exits: Vec<(String, u64)> = rust
            .table_range_exits()
            .into_iter()
            .zip(&start)
            .map(|((name, n), (_, n0))| (name, n - n0))
            .collect();
        let c_exits = c.table_exits();
        eprintln!("{module}: range exits per table C {c_exits:?}, Rust {rust_exits:?}");
        assert_eq!(c_exits, rust_exits, "{module}");
        assert!(
            c_exits.iter().filter(|(_, n)| *n > 0).count() >= 1,
            "{module}: no table was left ({c_exits:?})"
        );
        assert_eq!(
            c.table_clamps(),
            c_exits.iter().map(|(_, n)| n).sum::<u64>(),
            "{module}: the total is the sum"
        );
    }
}

/// `extrapolate: error` in C (DESIGN §3): the steered knuckle's steering map `steer_fl` set to
/// stop outside its range, in the C parameters (`<m>_table`) and in the Rust ones. Both stop at
/// the same step, C with VDYN_TABLE_RANGE naming the table (`<m>_table_name`), Rust with
/// `SolverError::TableRange`; the state stays at the last good step, equal in both; a further
/// step stops again (the exit is recorded until the next init).
#[test]
fn an_error_table_stops_the_c_step_as_the_rust_step() {
    use vdyn_formulation::error::SolverError;
    use vdyn_formulation::table::Extrapolation;
    use vdyn_generated::steered_knuckle as g;
    const TABLE_RANGE: i32 = 8;
    let (q0, qd0) = ([0.0, 0.02, 0.0], [0.0, 0.0, 5.0]);
    let mut p = g::Parameters::default();
    p.steer_fl_table = p
        .steer_fl_table
        .clone()
        .with_extrapolation(Extrapolation::Error);
    let inputs0: [InputSample; g::NI] = steer_beyond_the_tables(0.0).try_into().expect("ni");
    let mut rust =
        g::Simulation::new(p, g::Settings::default(), 0.0, q0, qd0, &inputs0).expect("initial");
    let mut c = model_c("steered_knuckle");
    let names: Vec<String> = c.table_exits().into_iter().map(|(n, _)| n).collect();
    let k = names
        .iter()
        .position(|n| n == "steer_fl")
        .expect("the steering map among the C tables");
    assert!(c.set_extrapolate(k, 2), "VDYN_TABLE_ERROR on table {k}");
    assert!(!c.set_extrapolate(names.len(), 2), "no table past the last");
    c.set_state(0.0, &q0, &qd0, &rust.state.qdd);
    let dt = g::Settings::default().dt;
    let mut stopped = None;
    for n in 0..3000 {
        let inputs: [InputSample; g::NI] = steer_beyond_the_tables(rust.state.t + dt)
            .try_into()
            .expect("ni");
        let before = (c.time(), c.q().to_vec(), c.qd().to_vec(), c.qdd().to_vec());
        let rust_result = rust.step(&inputs);
        let status = c.step(&inputs);
        match rust_result {
            Ok(_) => {
                assert!(
                    matches!(status.code, 0 | 1 | 5),
                    "step {n}: C {status:?}, Rust went on"
                );
                assert_eq!(status.index, -1, "step {n}");
            }
            Err(SolverError::TableRange {
                table, variable, ..
            }) => {
                assert_eq!(status.code, TABLE_RANGE, "step {n}: {status:?}");
                assert_eq!(status.index as usize, k, "step {n}");
                assert_eq!(names[k], table, "the C and Rust names of the table");
                assert_eq!(variable, "steering_wheel_angle");
                // the state stays at the last good step, in both
                assert_eq!(
                    (c.time(), c.q().to_vec(), c.qd().to_vec(), c.qdd().to_vec()),
                    before,
                    "C state changed"
                );
                assert_eq!(rust.state.t, before.0);
                assert!(worst(&rust.state.q, &before.1) <= 1e-12);
                assert!(worst(&rust.state.qd, &before.2) <= 1e-12);
                stopped = Some(n);
                break;
            }
            Err(e) => panic!("step {n}: Rust {e}"),
        }
    }
    let n = stopped.expect("the steering map was left: the run must stop");
    // the ramp passes 8 rad at 1.16 s
    assert!((1100..1200).contains(&n), "stopped at step {n}");
    let exits: Vec<u64> = c.table_exits().into_iter().map(|(_, e)| e).collect();
    assert!(exits[k] > 0);
    // sticky: the next step stops again, state unchanged, in both
    let inputs: [InputSample; g::NI] = steer_beyond_the_tables(rust.state.t + dt)
        .try_into()
        .expect("ni");
    let t = c.time();
    assert_eq!(c.step(&inputs).code, TABLE_RANGE);
    assert_eq!(c.time(), t);
    assert!(matches!(
        rust.step(&inputs),
        Err(SolverError::TableRange { .. })
    ));
    // the C counters equal the Rust tables' (less the Rust initial evaluation's, none here)
    let rust_exits: Vec<u64> = vdyn_formulation::Dynamics::table_range_exits(&rust)
        .into_iter()
        .map(|(_, e)| e)
        .collect();
    assert_eq!(
        c.table_exits()
            .into_iter()
            .map(|(_, e)| e)
            .collect::<Vec<_>>(),
        rust_exits
    );
    // an init (steering at zero: in range) resets the counters, and with them the stop
    assert_eq!(c.init(&steer_beyond_the_tables(0.0), 0.0), 0);
    assert_eq!(c.table_clamps(), 0);
    let status = c.step(&steer_beyond_the_tables(dt));
    assert!(matches!(status.code, 0 | 1 | 5), "{status:?}");
}
