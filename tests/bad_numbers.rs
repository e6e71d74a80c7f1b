//! Bad numbers at run time (issue 11 item 5, DESIGN §5) on every backend: a NaN steering
//! angle, an infinite drive torque, a body mass set to −1 or 0, an inertia set non-positive or
//! breaking the triangle inequality, a state made non-finite by hand, and a parameter that
//! makes the forces blow up (infinite gravity). Each is a typed error (Rust) or a status code
//! naming the input, body or coordinate (C), never a panic or a NaN state: the state stays at
//! the last good step, it is finite, and the run goes on with good numbers. The generic
//! solver and the generated Rust run `models/steered_knuckle.yaml` (two inputs, three
//! bodies), the generated truck one case, the generated C the same model through FFI. The FMU
//! is `tests/fmu.rs` (the truck in FMPy) and `vdyn-gen/tests/fmi_wrapper.rs`.

include!(concat!(env!("OUT_DIR"), "/c_models.rs"));

use std::path::PathBuf;

use vdyn_formulation::error::NonFiniteQuantity;
use vdyn_formulation::nalgebra::{Matrix3, Vector3};
use vdyn_formulation::physical::BodyDefect;
use vdyn_formulation::{Dynamics, GenericSimulation, SolverError};
use vdyn_generated::steered_knuckle as knuckle;

fn model_file(module: &str) -> vdyn_formulation::model::Model {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    vdyn_gen::load_model(&root.join(format!("models/{module}.yaml"))).expect("model")
}

/// A slow steering ramp and a small drive torque at `t` (steering_wheel_angle, drive_torque).
fn good_inputs(t: f64) -> [InputSample; 2] {
    [
        InputSample {
            value: 0.2 * t,
            rate: 0.2,
            accel: 0.0,
        },
        InputSample::constant(5.0),
    ]
}

fn with(input: usize, sample: InputSample, t: f64) -> [InputSample; 2] {
    let mut u = good_inputs(t);
    u[input] = sample;
    u
}

const INFINITE: InputSample = InputSample {
    value: f64::INFINITY,
    rate: 0.0,
    accel: 0.0,
};

/// The state of any backend, to compare before and after a refused step.
fn snapshot(sim: &dyn Dynamics) -> (f64, Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        sim.time(),
        sim.q().to_vec(),
        sim.qd().to_vec(),
        sim.qdd().to_vec(),
    )
}

fn all_finite(s: &(f64, Vec<f64>, Vec<f64>, Vec<f64>)) -> bool {
    s.0.is_finite() && s.1.iter().chain(&s.2).chain(&s.3).all(|x| x.is_finite())
}

/// Steps `sim` 50 times with good inputs.
fn run(sim: &mut dyn Dynamics) {
    for _ in 0..50 {
        let t = sim.time() + 0.001;
        sim.step(&good_inputs(t)).expect("a good step");
    }
}

/// The input cases on any backend: refused by name, the state unchanged, the run going on.
fn refuses_non_finite_inputs(sim: &mut dyn Dynamics, what: &str) {
    run(sim);
    for (input, sample, name) in [
        (0, InputSample::constant(f64::NAN), "steering_wheel_angle"),
        (1, INFINITE, "drive_torque"),
        (
            0,
            InputSample {
                rate: f64::NEG_INFINITY,
                ..InputSample::constant(0.0)
            },
            "steering_wheel_angle",
        ),
    ] {
        let before = snapshot(sim);
        let t = sim.time() + 0.001;
        let err = sim.step(&with(input, sample, t)).unwrap_err();
        match &err {
            SolverError::NonFiniteInput { index, name: n, .. } => {
                assert_eq!((*index, n.as_ref()), (input, name), "{what}: {err}");
            }
            other => panic!("{what}: not a non-finite input error: {other}"),
        }
        assert!(err.to_string().contains(name), "{what}: {err}");
        assert_eq!(snapshot(sim), before, "{what}: the state must stay");
        assert!(all_finite(&before));
    }
    run(sim);
}

/// A state made non-finite by hand is refused at the step, naming the coordinate.
fn refused_state(what: &str, e: &SolverError, quantity: NonFiniteQuantity, coordinate: &str) {
    match e {
        SolverError::NonFinite {
            quantity: q,
            coordinate: Some(c),
            iteration: None,
            ..
        } => {
            assert_eq!((*q, c.as_ref()), (quantity, coordinate), "{what}: {e}");
        }
        other => panic!("{what}: {other}"),
    }
}

#[test]
fn generic_solver_refuses_bad_numbers_by_name_and_keeps_the_last_good_state() {
    let model = model_file("steered_knuckle");
    let mut sim =
        GenericSimulation::new(model.clone(), 0.0, &[0.0; 3], &[0.0; 3], &good_inputs(0.0))
            .expect("start");
    refuses_non_finite_inputs(&mut sim, "generic");

    // masses and inertias through the API: refused, the body unchanged, the run going on
    let body = model.bodies[0].clone();
    let diag = |a: f64, b: f64, c: f64| Matrix3::from_diagonal(&Vector3::new(a, b, c));
    for (mass, inertia, defect) in [
        (
            -1.0,
            body.inertia,
            BodyDefect::MassNotPositive { mass: -1.0 },
        ),
        (0.0, body.inertia, BodyDefect::MassNotPositive { mass: 0.0 }),
        (
            body.mass,
            diag(60.0, 120.0, -150.0),
            BodyDefect::InertiaNotPositiveDefinite,
        ),
        (
            body.mass,
            diag(60.0, 120.0, 200.0),
            BodyDefect::TriangleInequality,
        ),
    ] {
        let before = snapshot(&sim);
        let err = sim.set_body(0, mass, inertia).unwrap_err();
        assert_eq!(
            err,
            SolverError::InvalidParameter {
                index: 0,
                name: "chassis".into(),
                defect
            }
        );
        assert!(err.to_string().contains("body `chassis`"), "{err}");
        assert_eq!(sim.model.bodies[0].mass, body.mass);
        assert_eq!(sim.model.bodies[0].inertia, body.inertia);
        assert_eq!(snapshot(&sim), before);
        run(&mut sim);
    }
    // a body changed by hand through the public model: the step refuses it
    sim.model.bodies[2].mass = -1.0;
    let before = snapshot(&sim);
    let err = sim.step(&good_inputs(sim.time() + 0.001)).unwrap_err();
    assert!(
        matches!(&err, SolverError::InvalidParameter { index: 2, name, .. } if name == "wheel"),
        "{err}"
    );
    assert_eq!(snapshot(&sim), before);
    sim.model.bodies[2].mass = model.bodies[2].mass;

    // a state made non-finite by hand
    let good = sim.state.clone();
    sim.state.qd[1] = f64::NAN;
    let err = sim.step(&good_inputs(sim.time() + 0.001)).unwrap_err();
    refused_state("generic", &err, NonFiniteQuantity::Rate, "zbar");
    sim.state = good;

    // a parameter that makes the forces blow up: the step fails naming the coordinate
    let before = snapshot(&sim);
    sim.model.gravity.z = f64::INFINITY;
    let err = sim.step(&good_inputs(sim.time() + 0.001)).unwrap_err();
    assert!(
        matches!(
            &err,
            SolverError::NonFinite {
                quantity: NonFiniteQuantity::GeneralisedForce,
                coordinate: Some(_),
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(snapshot(&sim), before);
    assert!(all_finite(&before));
    sim.model.gravity.z = -9.81;
    run(&mut sim);
}

#[test]
fn generated_rust_refuses_bad_numbers_by_name_and_keeps_the_last_good_state() {
    let mut sim = knuckle::Simulation::new(
        knuckle::Parameters::default(),
        knuckle::Settings::default(),
        0.0,
        [0.0; 3],
        [0.0; 3],
        &good_inputs(0.0),
    )
    .expect("start");
    refuses_non_finite_inputs(&mut sim, "generated Rust");

    let defaults = knuckle::Parameters::default();
    for (body, mass, inertia, defect) in [
        (0, -1.0, defaults.inertia[0], "mass -1 kg is not positive"),
        (1, 0.0, defaults.inertia[1], "mass 0 kg is not positive"),
        (
            2,
            20.0,
            [0.8, 0.0, 0.0, 0.0, -1.4, 0.0, 0.0, 0.0, 0.8],
            "not positive definite",
        ),
        (
            2,
            20.0,
            [0.8, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.8],
            "triangle inequality",
        ),
    ] {
        let mut p = defaults.clone();
        p.mass[body] = mass;
        p.inertia[body] = inertia;
        let before = snapshot(&sim);
        let err = sim.set_parameters(p).unwrap_err();
        let SolverError::InvalidParameter { index, name, .. } = &err else {
            panic!("{err}");
        };
        assert_eq!((*index, name.as_ref()), (body, knuckle::BODY_NAMES[body]));
        assert!(err.to_string().contains(defect), "{err}");
        assert_eq!(sim.parameters().mass, defaults.mass);
        assert_eq!(snapshot(&sim), before);
        run(&mut sim);
    }
    let Err(SolverError::InvalidParameter { index: 0, .. }) = knuckle::Simulation::new(
        knuckle::Parameters {
            mass: [-1.0, 15.0, 20.0],
            ..defaults.clone()
        },
        knuckle::Settings::default(),
        0.0,
        [0.0; 3],
        [0.0; 3],
        &good_inputs(0.0),
    ) else {
        panic!("a negative mass must be refused at the start");
    };

    let good = sim.state;
    sim.state.q[knuckle::coordinate::PHI] = f64::INFINITY;
    let err = sim.step(&good_inputs(sim.state.t + 0.001)).unwrap_err();
    refused_state("generated", &err, NonFiniteQuantity::Position, "PHI");
    sim.state = good;

    let before = snapshot(&sim);
    sim.set_parameters(knuckle::Parameters {
        gravity: [0.0, 0.0, f64::INFINITY],
        ..defaults.clone()
    })
    .expect("gravity is not a body parameter");
    let err = sim.step(&good_inputs(sim.state.t + 0.001)).unwrap_err();
    assert!(
        matches!(
            &err,
            SolverError::NonFinite {
                quantity: NonFiniteQuantity::GeneralisedForce,
                coordinate: Some(_),
                iteration: Some(0),
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(snapshot(&sim), before);
    sim.set_parameters(defaults).expect("defaults");
    run(&mut sim);
}

#[test]
fn the_generated_truck_refuses_a_nan_steering_angle_and_a_negative_chassis_mass() {
    use vdyn_formulation::initial_state::settle_at_speed;
    use vdyn_formulation::vehicle::Vehicle;
    use vdyn_generated::truck;
    // settled straight at 80 km/h, as the maneuvers start
    let model = model_file("truck");
    let vehicle = Vehicle::from_model(&model).expect("vehicle");
    let mut data = vdyn_formulation::Data::new(&model).expect("data");
    let inputs = [InputSample::default(); truck::NI];
    let settled =
        settle_at_speed(&model, &mut data, &vehicle, 80.0 / 3.6, &inputs).expect("settle");
    let (mut q, mut qd) = ([0.0; truck::NQ], [0.0; truck::NQ]);
    q.copy_from_slice(settled.q.as_slice());
    qd.copy_from_slice(settled.qd.as_slice());
    let mut sim = truck::Simulation::new(
        truck::Parameters::default(),
        truck::Settings::default(),
        0.0,
        q,
        qd,
        &inputs,
    )
    .expect("start");
    sim.step(&inputs).expect("a step");
    let before = sim.state;
    let mut bad = inputs;
    bad[truck::input::STEERING_WHEEL_ANGLE] = InputSample::constant(f64::NAN);
    let err = sim.step(&bad).unwrap_err();
    assert!(
        matches!(&err, SolverError::NonFiniteInput { name, .. } if name == "steering_wheel_angle"),
        "{err}"
    );
    assert_eq!(sim.state, before);
    let mut p = truck::Parameters::default();
    p.mass[0] = -1.0;
    let err = sim.set_parameters(p).unwrap_err();
    assert!(
        matches!(&err, SolverError::InvalidParameter { index: 0, name, .. } if name == truck::BODY_NAMES[0]),
        "{err}"
    );
    sim.step(&inputs).expect("the truck steps on");
    assert!(sim.state.q.iter().all(|x| x.is_finite()));
}

// The C status codes (vdyn-runtime/c/vdyn_model.h).
const C_NON_FINITE: i32 = 2;
const C_BAD_INPUT: i32 = 6;
const C_BAD_PARAMETER: i32 = 7;

/// The C model's state.
fn c_snapshot(c: &dyn CModel) -> (f64, Vec<f64>, Vec<f64>, Vec<f64>) {
    (c.time(), c.q().to_vec(), c.qd().to_vec(), c.qdd().to_vec())
}

fn c_run(c: &mut dyn CModel) {
    for _ in 0..50 {
        let t = c.time() + 0.001;
        let s = c.step(&good_inputs(t));
        assert!(s.code == 0 || s.code == 5, "a good C step: {s:?}");
    }
}

#[test]
fn generated_c_refuses_bad_numbers_with_status_codes_naming_them() {
    let mut c = model("steered_knuckle").expect("C steered_knuckle");
    assert_eq!(c.init(&good_inputs(0.0), 0.0), 0);
    c_run(c.as_mut());

    for (input, sample) in [
        (0, InputSample::constant(f64::NAN)),
        (1, INFINITE),
        (
            1,
            InputSample {
                accel: f64::NAN,
                ..InputSample::constant(1.0)
            },
        ),
    ] {
        let before = c_snapshot(c.as_ref());
        let s = c.step(&with(input, sample, c.time() + 0.001));
        assert_eq!(
            (s.code, s.index, s.iterations),
            (C_BAD_INPUT, input as i32, 0)
        );
        assert_eq!(c_snapshot(c.as_ref()), before);
    }
    c_run(c.as_mut());

    let (mass, inertia) = c.body(0);
    for (body, m, i, defect) in [
        (0, -1.0, inertia, 2),
        (0, 0.0, inertia, 2),
        (
            0,
            mass,
            [60.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, -150.0],
            4,
        ),
        (
            0,
            mass,
            [60.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 200.0],
            5,
        ),
        (
            0,
            mass,
            [60.0, 1.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 150.0],
            3,
        ),
    ] {
        assert_eq!(c.set_body(body, m, &i), (body as i32, defect));
        let before = c_snapshot(c.as_ref());
        let s = c.step(&good_inputs(c.time() + 0.001));
        assert_eq!((s.code, s.index), (C_BAD_PARAMETER, body as i32));
        assert_eq!(c_snapshot(c.as_ref()), before);
        let mut fresh = model("steered_knuckle").expect("C steered_knuckle");
        fresh.set_body(body, m, &i);
        assert_eq!(fresh.init(&good_inputs(0.0), 0.0), C_BAD_PARAMETER);
        assert_eq!(c.set_body(body, mass, &inertia), (-1, 0));
        c_run(c.as_mut());
    }
    // the Rust check and the C check agree on every defect
    for (m, i) in [
        (-1.0, inertia),
        (mass, [60.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 200.0]),
        (mass, [60.0, 1.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 150.0]),
        (f64::NAN, inertia),
    ] {
        let rust = vdyn_formulation::physical::body_defect(m, &i).map_or(0, BodyDefect::code);
        assert_eq!(c.set_body(0, m, &i).1, rust);
    }
    assert_eq!(c.set_body(0, mass, &inertia), (-1, 0));

    // a state made non-finite by hand
    let good = c_snapshot(c.as_ref());
    let mut q = good.1.clone();
    q[1] = f64::NAN;
    c.set_state(good.0, &q, &good.2, &good.3);
    let s = c.step(&good_inputs(good.0 + 0.001));
    assert_eq!((s.code, s.index), (C_NON_FINITE, 1));
    assert_eq!(c.time(), good.0);
    c.set_state(good.0, &good.1, &good.2, &good.3);

    // a parameter that makes the forces blow up
    let before = c_snapshot(c.as_ref());
    c.set_gravity([0.0, 0.0, f64::INFINITY]);
    let s = c.step(&good_inputs(before.0 + 0.001));
    assert_eq!(s.code, C_NON_FINITE, "{s:?}");
    assert!((0..3).contains(&s.index), "{s:?}");
    assert_eq!(c_snapshot(c.as_ref()), before);
    assert!(all_finite(&before));
    c.set_gravity([0.0, 0.0, -9.81]);
    c_run(c.as_mut());
}
