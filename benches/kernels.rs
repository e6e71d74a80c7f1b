//! Criterion benchmarks, generic vs generated, per kernel and per step (compiler issue item 5).
//!
//! The generated API fuses forward kinematics, `M`, `Q`, `K` and `C` into one `evaluate`
//! kernel (one straight-line plan, CSE across them), so the kernels benched are what both
//! sides expose: `evaluate` (kinematics + M, Q, K, C), the tangent `T = M + dt/2 C + dt²/4 K`
//! factorisation and solve (generic: dense LU with pivoting; generated: static LDLᵀ), one
//! whole step, and the Magic Formula steady state alone (`vdyn_runtime::tyre`).
//!
//! `cargo bench --bench kernels [-- FILTER]`. Not built by `cargo test` (bench targets are only
//! built with `--benches`/`--all-targets`).

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use vdyn_runtime::linear_solve::{lu_factor, lu_solve};
use vdyn_runtime::maneuver::initial_state::settle_at_speed;
use vdyn_runtime::maneuver::vehicle::Vehicle;
use vdyn_runtime::model::Model;
use vdyn_runtime::nalgebra::{DMatrix, DVector};
use vdyn_runtime::tyre::{MagicFormula, TyreInput, TyreParams, UseMode};
use vdyn_runtime::{Data, Dynamics, GenericSimulation, InputSample};

/// Every model file; the step bench runs the generated side for each one `vdyn-generated`
/// holds a module of (the truck included once its module is generated).
const MODELS: &[&str] = &[
    "pendulum",
    "double_pendulum",
    "spring_pendulum",
    "prismatic_line",
    "macro_linear",
    "driven_cart",
    "quarter_car",
    "floating_tree",
    "steered_knuckle",
    "truck",
];

/// Steps of one simulation before a fresh one is made (untimed), so a long criterion sample
/// never drifts far from the initial state (a falling tree, a coasting truck).
const STEPS_PER_RUN: u64 = 2000;

fn load(name: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(format!("{name}.yaml"));
    vdyn_gen::load_model(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A state away from the design position, the same for both sides.
fn bench_state(nq: usize) -> (Vec<f64>, Vec<f64>) {
    let q = (0..nq).map(|k| 0.05 * ((k + 1) as f64).sin()).collect();
    let qd = (0..nq).map(|k| 0.1 * ((k + 1) as f64).cos()).collect();
    (q, qd)
}

/// The step bench's initial state: a vehicle (free chassis and tyres) settled in straight
/// running at 80 km/h, as `vdyn bench`; any other model at [`bench_state`].
fn step_state(model: &Model, inputs: &[InputSample]) -> (Vec<f64>, Vec<f64>) {
    match Vehicle::from_model(model) {
        Ok(vehicle) if !vehicle.tyres.is_empty() => {
            let mut data = Data::new(model).expect("workspace");
            let s = settle_at_speed(model, &mut data, &vehicle, 80.0 / 3.6, inputs)
                .expect("settled state");
            (s.q.as_slice().to_vec(), s.qd.as_slice().to_vec())
        }
        _ => bench_state(model.nq()),
    }
}

/// Times `iters` steps of fresh simulations made by `make`, `STEPS_PER_RUN` at a time.
fn time_steps(
    iters: u64,
    make: &dyn Fn() -> Box<dyn Dynamics>,
    inputs: &[InputSample],
) -> Duration {
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let mut sim = make();
        let n = left.min(STEPS_PER_RUN);
        let start = Instant::now();
        for _ in 0..n {
            black_box(sim.step(black_box(inputs)).expect("step"));
        }
        total += start.elapsed();
        left -= n;
    }
    total
}

fn step(c: &mut Criterion) {
    for &name in MODELS {
        let model = load(name);
        let inputs = vec![InputSample::constant(0.0); model.inputs.len()];
        let (q, qd) = step_state(&model, &inputs);
        let mut group = c.benchmark_group(format!("step/{name}"));
        let generic = || -> Box<dyn Dynamics> {
            Box::new(
                GenericSimulation::new(model.clone(), 0.0, &q, &qd, &inputs)
                    .expect("initial state"),
            )
        };
        group.bench_function("generic", |b| {
            b.iter_custom(|iters| time_steps(iters, &generic, &inputs))
        });
        let module = vdyn_gen::codegen::module_name(&model);
        if vdyn_generated::source(&module).is_some() {
            let generated = || -> Box<dyn Dynamics> {
                vdyn_generated::simulation(&module, 0.0, &q, &qd, &inputs)
                    .expect("module")
                    .expect("initial state")
            };
            group.bench_function("generated", |b| {
                b.iter_custom(|iters| time_steps(iters, &generated, &inputs))
            });
        }
        group.finish();
    }
}

/// The generic tangent solve of the integrator: `T = M + dt/2 C + dt²/4 K`, LU, solve.
fn generic_tangent_solve(
    data: &Data,
    dt: f64,
    tangent: &mut DMatrix<f64>,
    pivots: &mut [usize],
    rhs: &mut DVector<f64>,
) {
    tangent.copy_from(&data.mass);
    tangent
        .iter_mut()
        .zip(data.damping.iter().zip(data.stiffness.iter()))
        .for_each(|(t, (c, k))| *t += dt / 2.0 * c + dt * dt / 4.0 * k);
    lu_factor(tangent, pivots).expect("regular tangent");
    lu_solve(tangent, pivots, rhs);
}

/// `evaluate` and `tangent_solve`, generic vs generated, for a model with a generated module.
macro_rules! kernels {
    ($c:expr, $module:ident) => {{
        use vdyn_generated::$module as g;
        let name = stringify!($module);
        let model = load(name);
        let dt = model.integrator.dt;
        let inputs = vec![InputSample::constant(0.0); g::NI];
        // a vehicle settled at 80 km/h (tyres in contact), any other model at `bench_state`
        let (q, qd) = step_state(&model, &inputs);
        let mut data = Data::new(&model).expect("workspace");

        let mut group = $c.benchmark_group(format!("evaluate/{name}"));
        group.bench_function("generic", |b| {
            b.iter(|| {
                vdyn_runtime::evaluate(
                    &model,
                    &mut data,
                    0.0,
                    black_box(&q),
                    black_box(&qd),
                    &inputs,
                )
                .expect("evaluate")
            })
        });
        let p = g::Parameters::default();
        let pre = g::precomputed(&p);
        let q_fixed: [f64; g::NQ] = q.as_slice().try_into().expect("nq");
        let qd_fixed: [f64; g::NQ] = qd.as_slice().try_into().expect("nq");
        let inputs_fixed: [InputSample; g::NI] = [InputSample::constant(0.0); g::NI];
        let mut out = g::Matrices::default();
        group.bench_function("generated", |b| {
            b.iter(|| {
                g::evaluate(
                    &p,
                    &pre,
                    black_box(&q_fixed),
                    black_box(&qd_fixed),
                    &inputs_fixed,
                    &mut out,
                )
            })
        });
        group.finish();

        let mut group = $c.benchmark_group(format!("tangent_solve/{name}"));
        let rhs: DVector<f64> = DVector::from_fn(g::NQ, |k, _| 1.0 + k as f64);
        let mut tangent = DMatrix::zeros(g::NQ, g::NQ);
        let mut pivots = vec![0; g::NQ];
        let mut x = rhs.clone();
        group.bench_function("generic", |b| {
            b.iter(|| {
                x.copy_from(&rhs);
                generic_tangent_solve(&data, black_box(dt), &mut tangent, &mut pivots, &mut x)
            })
        });
        let rhs_fixed: [f64; g::NQ] = rhs.as_slice().try_into().expect("nq");
        let mut x_fixed = [0.0; g::NQ];
        group.bench_function("generated", |b| {
            b.iter(|| g::tangent_solve(&out, black_box(dt), black_box(&rhs_fixed), &mut x_fixed))
        });
        group.finish();
    }};
}

fn kernels(c: &mut Criterion) {
    kernels!(c, pendulum);
    kernels!(c, floating_tree);
    kernels!(c, steered_knuckle);
    kernels!(c, quarter_car);
    kernels!(c, truck);
}

fn tyre(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/tyres/truck_195_75R16C.tir");
    let params = TyreParams::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mf = MagicFormula::new(params);
    // Combined slip at a cornering truck's front-wheel load, 80 km/h.
    let input = TyreInput::new(4000.0, 0.02, 0.03, 0.01, 0.0, 80.0 / 3.6);
    let mut group = c.benchmark_group("tyre");
    group.bench_function("steady_state", |b| {
        b.iter(|| mf.steady_state(black_box(&input), UseMode::DEFAULT))
    });
    group.bench_function("slip_tangent", |b| {
        b.iter(|| mf.slip_tangent(black_box(&input), UseMode::DEFAULT))
    });
    group.finish();
}

criterion_group!(benches, kernels, step, tyre);
criterion_main!(benches);
