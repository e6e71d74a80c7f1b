//! Criterion benchmarks, generic vs generated, per kernel and per step (compiler issue item 5;
//! issue 4: "the speed-up of each kernel").
//!
//! `cargo bench --bench kernels [-- FILTER]`. Not built by `cargo test` (bench targets are only
//! built with `--benches`/`--all-targets`). Vehicles are benched at their settled straight
//! 80 km/h state (tyres in contact), other models at `bench_state`. Groups, `<kernel>/<model>`
//! with ids `generic` and `generated` where both sides have the kernel:
//!
//! | group | generic (`vdyn_formulation`) | generated (`vdyn_generated::<model>`) |
//! |---|---|---|
//! | `kinematics` | `evaluate::prepare`: argument checks, signals, forward kinematics | — (fused into each kernel below) |
//! | `mass_matrix` | `mass_matrix_and_inertial_forces`: `M` **and** the inertial part of `Q` (gravity, velocity terms; the backward pass computes both), after `prepare` | `mass_matrix`: `M` only, with the kinematics it needs |
//! | `force_elements` | `force_elements`: `Q`, `K`, `C` of every force element, tyres included, after `prepare` | — |
//! | `generalized_forces` | — | `generalized_forces`: all of `Q` (inertial, elements, tyre calls) with its kinematics |
//! | `tangent_matrices` | — | `tangent_matrices`: `K`, `C` (tyre calls included) with their kinematics |
//! | `tyres` | the tyre elements alone (`add_force_element` on each: contact, Magic Formula, projection on `Q`, `K`, `C`), after `prepare` | `generated_calls`: the runtime `tyre_call`s `evaluate` makes, at the arguments it passes (the projection is straight-line code, in the kernels above) |
//! | `evaluate` | `evaluate`: all of the above | `evaluate`: the one fused kernel the step calls |
//! | `tangent_solve` | the factorisation: `T = M + dt/2 C + dt²/4 K`, dense LU with pivoting, solve | `tangent_solve`: static-pattern `LDLᵀ` and solves |
//! | `step` (every model) | `integrator::step` | the generated Newton step |
//! | `tyre` | Magic Formula steady state and slip tangent alone (`vdyn_formulation::tyre`) | — |
//!
//! The generated stage kernels each repeat the kinematics they need (they are `evaluate` cut
//! down by dead-code elimination), so `mass_matrix + generalized_forces + tangent_matrices` is
//! more than `evaluate`; the generic `kinematics` is not in its `mass_matrix`/`force_elements`.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use vdyn_formulation::evaluate::add_force_element;
use vdyn_formulation::evaluate::{force_elements, mass_matrix_and_inertial_forces, prepare};
use vdyn_formulation::initial_state::settle_at_speed;
use vdyn_formulation::linear_solve::{lu_factor, lu_solve};
use vdyn_formulation::model::ForceKind;
use vdyn_formulation::model::Model;
use vdyn_formulation::nalgebra::{DMatrix, DVector};
use vdyn_formulation::tyre::{MagicFormula, TyreInput, TyreParams, UseMode};
use vdyn_formulation::tyre_force::{tyre_call, TyreSetup, TYRE_CALL_ARGUMENTS};
use vdyn_formulation::vehicle::Vehicle;
use vdyn_formulation::{Data, Dynamics, GenericSimulation, InputSample};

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
    vdyn_model::load_model(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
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
        if vdyn_generated::fingerprint(&module).is_some() {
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

/// The wheel state tyre element `index` hands to `tyre_call` (rotation row-major, frame
/// origin, `ṡ`, `ω`, spin rate: the arguments the generated `evaluate` traces), from the
/// generic forward pass in `data`.
fn tyre_arguments(
    model: &Model,
    data: &Data,
    qd: &[f64],
    index: usize,
) -> [f64; TYRE_CALL_ARGUMENTS] {
    let ForceKind::Tyre(t) = &model.forces[index].kind else {
        panic!("force element {index} is not a tyre");
    };
    let wheel = &data.bodies[t.wheel];
    let (omega, s) = (wheel.angular_velocity(), wheel.velocity.fixed_rows::<3>(0));
    let mut a = [0.0; TYRE_CALL_ARGUMENTS];
    for r in 0..3 {
        for c in 0..3 {
            a[3 * r + c] = wheel.rotation[(r, c)];
        }
        a[9 + r] = wheel.position[r];
        a[12 + r] = s[r];
        a[15 + r] = omega[r];
    }
    a[18] = qd[model.joints[t.spin_joint].first_coordinate];
    a
}

/// The per-kernel groups of the table at the top (all but `tyres`) for a model with a
/// generated module.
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
        let p = g::Parameters::default();
        let pre = g::precomputed(&p);
        let q_fixed: [f64; g::NQ] = q.as_slice().try_into().expect("nq");
        let qd_fixed: [f64; g::NQ] = qd.as_slice().try_into().expect("nq");
        let inputs_fixed: [InputSample; g::NI] = [InputSample::constant(0.0); g::NI];
        let mut out = g::Matrices::default();
        // one generated kernel of `evaluate`'s signature, at the bench state
        type Kernel = fn(
            &g::Parameters,
            &g::Precomputed,
            &[f64; g::NQ],
            &[f64; g::NQ],
            &[InputSample; g::NI],
            &mut g::Matrices,
        );
        let mut run = |kernel: Kernel| {
            kernel(
                &p,
                &pre,
                black_box(&q_fixed),
                black_box(&qd_fixed),
                &inputs_fixed,
                &mut out,
            )
        };

        let mut group = $c.benchmark_group(format!("kinematics/{name}"));
        group.bench_function("generic", |b| {
            b.iter(|| {
                prepare(&model, &mut data, 0.0, black_box(&q), black_box(&qd), &inputs)
                    .expect("prepare")
            })
        });
        group.finish();
        // the stages below run on this forward pass (as `evaluate` does)
        prepare(&model, &mut data, 0.0, &q, &qd, &inputs).expect("prepare");

        let mut group = $c.benchmark_group(format!("mass_matrix/{name}"));
        // generic: M and the inertial part of Q (one backward pass computes both)
        group.bench_function("generic", |b| {
            b.iter(|| mass_matrix_and_inertial_forces(&model, black_box(&mut data)))
        });
        group.bench_function("generated", |b| {
            b.iter(|| run(g::mass_matrix))
        });
        group.finish();

        // Q, K, C of the elements (Q accumulates over the iterations: the cost does not depend on it)
        let mut group = $c.benchmark_group(format!("force_elements/{name}"));
        group.bench_function("generic", |b| {
            b.iter(|| {
                force_elements(&model, black_box(&mut data), &q, &qd, &inputs)
                    .expect("force elements")
            })
        });
        group.finish();

        let mut group = $c.benchmark_group(format!("generalized_forces/{name}"));
        group.bench_function("generated", |b| {
            b.iter(|| run(g::generalized_forces))
        });
        group.finish();

        let mut group = $c.benchmark_group(format!("tangent_matrices/{name}"));
        group.bench_function("generated", |b| {
            b.iter(|| run(g::tangent_matrices))
        });
        group.finish();

        let mut group = $c.benchmark_group(format!("evaluate/{name}"));
        group.bench_function("generic", |b| {
            b.iter(|| {
                vdyn_formulation::evaluate(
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
        group.bench_function("generated", |b| {
            b.iter(|| run(g::evaluate))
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

/// The `tyres` group of a model with tyres and a generated module; `[(field, setup field),
/// ...]` names the generated `Parameters`' tyre fields in force-element order (checked against
/// the model).
macro_rules! tyres {
    ($c:expr, $module:ident, [$(($tyre:ident, $setup:ident)),+]) => {{
        use vdyn_generated::$module as g;
        let name = stringify!($module);
        let model = load(name);
        let inputs = vec![InputSample::constant(0.0); g::NI];
        let (q, qd) = step_state(&model, &inputs);
        let mut data = Data::new(&model).expect("workspace");
        let p = g::Parameters::default();
        // the tyre elements run on this forward pass (as `evaluate` does)
        prepare(&model, &mut data, 0.0, &q, &qd, &inputs).expect("prepare");
        let tyre_elements: Vec<usize> = (0..model.forces.len())
            .filter(|&i| matches!(model.forces[i].kind, ForceKind::Tyre(_)))
            .collect();
        let tyre_fields: &[&str] = &[$(stringify!($tyre)),*];
        assert_eq!(
            tyre_fields,
            tyre_elements
                .iter()
                .map(|&i| vdyn_gen::codegen::parameters::identifier(&model.forces[i].name))
                .collect::<Vec<_>>(),
            "{name}: the tyre fields of the generated parameters, in force-element order"
        );
        let mut group = $c.benchmark_group(format!("tyres/{name}"));
        group.bench_function("generic", |b| {
            b.iter(|| {
                for &i in &tyre_elements {
                    add_force_element(&model, black_box(&mut data), i, &q, &qd, &inputs)
                        .expect("tyre element");
                }
            })
        });
        // the arguments the generated evaluate passes, from the same forward pass; each
        // call's normal force equals the generic element's F_z (the arguments are right)
        vdyn_formulation::evaluate(&model, &mut data, 0.0, &q, &qd, &inputs).expect("evaluate");
        let arguments: Vec<[f64; TYRE_CALL_ARGUMENTS]> = tyre_elements
            .iter()
            .map(|&i| tyre_arguments(&model, &data, &qd, i))
            .collect();
        let tyres: &[(&MagicFormula, &TyreSetup)] = &[$((&p.$tyre, &p.$setup)),*];
        for (k, ((tyre, setup), wheel)) in tyres.iter().zip(&arguments).enumerate() {
            let r = tyre_call(tyre, setup, p.road.road(), wheel);
            let fz = r[0] * r[9] + r[1] * r[10] + r[2] * r[11];
            let generic = data.tyres[k].output.fz;
            assert!(
                generic > 0.0 && (fz - generic).abs() <= 1e-9 * generic,
                "{name}: tyre {k}: F_z {fz} from the call, {generic} generic"
            );
        }
        group.bench_function("generated_calls", |b| {
            b.iter(|| {
                for ((tyre, setup), wheel) in tyres.iter().zip(&arguments) {
                    black_box(tyre_call(tyre, setup, p.road.road(), black_box(wheel)));
                }
            })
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
    tyres!(
        c,
        truck,
        [
            (tyre_fl, tyre_fl_setup),
            (tyre_fr, tyre_fr_setup),
            (tyre_rl_outer, tyre_rl_outer_setup),
            (tyre_rl_inner, tyre_rl_inner_setup),
            (tyre_rr_inner, tyre_rr_inner_setup),
            (tyre_rr_outer, tyre_rr_outer_setup)
        ]
    );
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
