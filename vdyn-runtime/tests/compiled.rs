//! The generic simulation of `vdyn_runtime::compiled` on its own, over a hand-written
//! one-coordinate model (a mass on a spring and damper, driven by a force input) in the shape
//! vdyn-gen prints: the closed form of the trapezoidal rule, the model file's settings, the
//! error messages and the state kept on error, `set_parameters`, the `Dynamics` impl.

use vdyn_runtime::compiled::{CompiledKernels, CompiledModel, Matrices, Settings, Simulation};
use vdyn_runtime::error::NonFiniteQuantity;
use vdyn_runtime::tyre_force::RelaxationState;
use vdyn_runtime::{Dynamics, InputSample, SolverError};

#[derive(Debug, Clone)]
struct Parameters {
    mass: [f64; 1],
    /// The body's inertia (not read by the kernels: the set_parameters check's)
    inertia: [[f64; 9]; 1],
    stiffness: f64,
    damping: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Oscillator;

impl CompiledModel for Oscillator {
    type Parameters = Parameters;
    /// `k/m`, parameter-only (so that `set_parameters` must refresh it).
    type Precomputed = [f64; 1];
    const DT: f64 = 0.01;
    const MAX_ITERATIONS: usize = 5;
    const TOLERANCE: f64 = 1e-12;
    const MAX_HALVINGS: usize = 4;
    const BODY_NAMES: &'static [&'static str] = &["block"];
    const INPUT_NAMES: &'static [&'static str] = &["force"];

    fn precomputed(p: &Parameters) -> [f64; 1] {
        [p.stiffness / p.mass[0]]
    }

    fn bodies(p: &Parameters) -> (&[f64], &[[f64; 9]]) {
        (&p.mass, &p.inertia)
    }
}

impl CompiledKernels<1, 1, 0> for Oscillator {
    const COORDINATE_NAMES: [&'static str; 1] = ["X"];
    const MASS_PATTERN: &'static [(usize, usize)] = &[(0, 0)];

    // m ẍ = −k x − c ẋ + u
    fn evaluate(
        p: &Parameters,
        pre: &[f64; 1],
        q: &[f64; 1],
        qd: &[f64; 1],
        inputs: &[InputSample; 1],
        out: &mut Matrices<1>,
        _relaxation: &mut [RelaxationState; 0],
        _step_dt: Option<f64>,
    ) {
        let k = pre[0] * p.mass[0];
        out.mass[0][0] = p.mass[0];
        out.forces[0] = -k * q[0] - p.damping * qd[0] + inputs[0].value;
        out.stiffness[0][0] = k;
        out.damping[0][0] = p.damping;
    }

    fn tangent_solve(m: &Matrices<1>, dt: f64, rhs: &[f64; 1], x: &mut [f64; 1]) {
        let t = m.mass[0][0] + dt / 2.0 * m.damping[0][0] + dt * dt / 4.0 * m.stiffness[0][0];
        x[0] = rhs[0] / t;
    }
}

type Sim = Simulation<Oscillator, 1, 1, 0>;

fn undamped() -> Parameters {
    Parameters {
        mass: [2.0],
        inertia: [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]],
        stiffness: 50.0,
        damping: 0.0,
    }
}

const FREE: [InputSample; 1] = [InputSample {
    value: 0.0,
    rate: 0.0,
    accel: 0.0,
}];

#[test]
fn settings_default_to_the_model_file() {
    let s = Settings::<Oscillator>::default();
    assert_eq!(
        (s.dt, s.max_iterations, s.tolerance, s.max_halvings),
        (0.01, 5, 1e-12, 4)
    );
}

/// The trapezoidal rule on `m ẍ + k x = 0` turns the state `(x, ẋ/ω)` by
/// `θ = 2 atan(ω dt / 2)` per step: from rest at `x₀`, `x_n = x₀ cos(n θ)`.
#[test]
fn undamped_steps_follow_the_closed_form_of_the_trapezoidal_rule() {
    let p = undamped();
    let omega = (p.stiffness / p.mass[0]).sqrt();
    let mut sim = Sim::new(p, Settings::default(), 0.0, [0.1], [0.0], &FREE).expect("initial");
    assert!((sim.state.qdd[0] + omega * omega * 0.1).abs() < 1e-15);
    let theta = 2.0 * (omega * Oscillator::DT / 2.0).atan();
    let mut worst = 0.0_f64;
    for n in 1..=2000 {
        let report = sim.step(&FREE).expect("step");
        assert!(report.converged, "step {n}: {report:?}");
        let expected = 0.1 * (n as f64 * theta).cos();
        worst = worst.max((sim.state.q[0] - expected).abs());
    }
    assert!((sim.state.t - 20.0).abs() < 1e-9);
    assert!(worst < 1e-12, "largest error {worst:e}");
}

#[test]
fn a_non_finite_input_is_refused_by_name_before_the_step() {
    let mut sim =
        Sim::new(undamped(), Settings::default(), 0.0, [0.1], [0.0], &FREE).expect("initial");
    sim.step(&FREE).expect("step");
    let before = sim.state;
    for bad in [
        InputSample::constant(f64::NAN),
        InputSample {
            rate: f64::INFINITY,
            ..FREE[0]
        },
    ] {
        let err = sim.step(&[bad]).unwrap_err();
        let SolverError::NonFiniteInput { index, name, .. } = &err else {
            panic!("a non-finite input must be refused: {err}");
        };
        assert_eq!((*index, name.as_ref()), (0, "force"));
        assert!(err.to_string().contains("input `force`"), "{err}");
        assert_eq!(sim.state, before);
    }
    let Err(SolverError::NonFiniteInput { .. }) = Sim::new(
        undamped(),
        Settings::default(),
        0.0,
        [0.1],
        [0.0],
        &[InputSample::constant(f64::NEG_INFINITY)],
    ) else {
        panic!("a non-finite initial input must be an error");
    };
    // the run goes on from the last good state with good inputs
    sim.step(&FREE).expect("step after the refused one");
    assert!(sim.state.t > before.t);
}

#[test]
fn a_non_finite_force_names_the_coordinate_and_keeps_the_state() {
    let mut sim =
        Sim::new(undamped(), Settings::default(), 0.0, [0.1], [0.0], &FREE).expect("initial");
    sim.step(&FREE).expect("step");
    let before = sim.state;
    // a stiffness that makes the spring force blow up (not a body parameter: accepted)
    sim.set_parameters(Parameters {
        stiffness: f64::INFINITY,
        ..undamped()
    })
    .expect("a stiffness is not checked");
    let err = sim.step(&FREE).unwrap_err();
    let SolverError::NonFinite {
        quantity,
        coordinate,
        iteration,
        ..
    } = &err
    else {
        panic!("an infinite force must be an error: {err}");
    };
    assert_eq!(*quantity, NonFiniteQuantity::GeneralisedForce);
    assert_eq!(coordinate.as_deref(), Some("X"));
    assert_eq!(*iteration, Some(0));
    assert_eq!(
        err.to_string(),
        format!(
            "non-finite generalised force of `X` at t = {} (Newton iteration 0)",
            before.t + Oscillator::DT
        )
    );
    assert_eq!(sim.state, before);
    let Err(SolverError::NonFinite {
        quantity,
        coordinate,
        ..
    }) = Sim::new(
        undamped(),
        Settings::default(),
        0.0,
        [f64::INFINITY],
        [0.0],
        &FREE,
    )
    else {
        panic!("a non-finite initial state must be an error");
    };
    assert_eq!(
        (quantity, coordinate.as_deref()),
        (NonFiniteQuantity::Position, Some("X"))
    );
}

#[test]
fn a_state_made_non_finite_is_refused_at_the_step() {
    let mut sim =
        Sim::new(undamped(), Settings::default(), 0.0, [0.1], [0.0], &FREE).expect("initial");
    sim.state.qd[0] = f64::NAN;
    let before = sim.state;
    let Err(SolverError::NonFinite {
        quantity,
        coordinate,
        iteration: None,
        ..
    }) = sim.step(&FREE)
    else {
        panic!("a NaN rate must be refused");
    };
    assert_eq!(
        (quantity, coordinate.as_deref()),
        (NonFiniteQuantity::Rate, Some("X"))
    );
    assert_eq!(sim.state.t, before.t);
}

#[test]
fn set_parameters_refuses_unphysical_masses_and_inertias_and_keeps_the_old_ones() {
    let mut sim =
        Sim::new(undamped(), Settings::default(), 0.0, [0.1], [0.0], &FREE).expect("initial");
    for (mass, inertia, defect) in [
        (
            -1.0,
            [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            "mass -1 kg is not positive",
        ),
        (
            0.0,
            [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            "mass 0 kg is not positive",
        ),
        (
            2.0,
            [-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            "not positive definite",
        ),
        (
            2.0,
            [3.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            "triangle inequality",
        ),
    ] {
        let err = sim
            .set_parameters(Parameters {
                mass: [mass],
                inertia: [inertia],
                ..undamped()
            })
            .unwrap_err();
        let SolverError::InvalidParameter { index: 0, name, .. } = &err else {
            panic!("{err}");
        };
        assert_eq!(name, "block");
        assert!(err.to_string().contains(defect), "{err}");
        assert_eq!(sim.parameters().mass, [2.0]);
        sim.step(&FREE).expect("the old parameters still step");
        assert!(sim.state.q[0].is_finite());
    }
    let Err(SolverError::InvalidParameter { .. }) = Sim::new(
        Parameters {
            mass: [-1.0],
            ..undamped()
        },
        Settings::default(),
        0.0,
        [0.1],
        [0.0],
        &FREE,
    ) else {
        panic!("a negative mass must be refused at the start");
    };
}

#[test]
fn set_parameters_recomputes_the_parameter_only_values() {
    let mut sim =
        Sim::new(undamped(), Settings::default(), 0.0, [0.1], [0.0], &FREE).expect("initial");
    assert_eq!(sim.matrices.forces[0], -5.0);
    sim.set_parameters(Parameters {
        stiffness: 80.0,
        ..undamped()
    })
    .expect("physical parameters");
    assert_eq!(sim.parameters().stiffness, 80.0);
    Dynamics::evaluate(&mut sim, &FREE).expect("evaluate");
    assert_eq!(sim.matrices.forces[0], -8.0);
    assert_eq!(sim.matrices.stiffness[0][0], 80.0);
}

#[test]
fn dynamics_checks_the_inputs_and_copies_the_matrices() {
    let p = Parameters {
        damping: 3.0,
        ..undamped()
    };
    let mut sim: Box<dyn Dynamics> =
        Box::new(Sim::new(p, Settings::default(), 0.0, [0.1], [0.2], &FREE).expect("initial"));
    assert_eq!((sim.nq(), sim.ni()), (1, 1));
    assert!(matches!(
        sim.step(&[]),
        Err(SolverError::Dimension {
            what: "inputs",
            expected: 1,
            found: 0
        })
    ));
    assert_eq!(sim.time(), 0.0);
    sim.step(&[InputSample::constant(1.0)]).expect("step");
    assert_eq!(sim.time(), 0.01);
    sim.evaluate(&[InputSample::constant(1.0)])
        .expect("evaluate");
    let (mut m, mut f, mut k, mut c) = ([0.0], [0.0], [0.0], [0.0]);
    sim.matrices(&mut m, &mut f, &mut k, &mut c)
        .expect("buffers");
    let (x, v) = (sim.q()[0], sim.qd()[0]);
    assert_eq!((m, k, c), ([2.0], [50.0], [3.0]));
    assert_eq!(f[0], -50.0 * x - 3.0 * v + 1.0);
    assert!(sim.matrices(&mut [], &mut f, &mut k, &mut c).is_err());
    assert_eq!(sim.table_clamps(), 0);
    assert_eq!(sim.relaxation_state(0), None);
}

/// A stiff hardening spring `m ẍ = −k x − k₃ x³ + u` (the cubic makes Newton need more
/// iterations the larger the step), for step recovery.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Hardening;

impl CompiledModel for Hardening {
    /// `[m, k, k₃]`.
    type Parameters = [f64; 3];
    type Precomputed = ();
    const DT: f64 = 0.01;
    // tight on purpose: the full step often runs out of iterations, its halves do not
    const MAX_ITERATIONS: usize = 3;
    const TOLERANCE: f64 = 1e-12;
    const MAX_HALVINGS: usize = 4;

    fn precomputed(_: &[f64; 3]) {}
}

impl CompiledKernels<1, 1, 0> for Hardening {
    const COORDINATE_NAMES: [&'static str; 1] = ["X"];
    const MASS_PATTERN: &'static [(usize, usize)] = &[(0, 0)];

    fn evaluate(
        &[m, k, k3]: &[f64; 3],
        _: &(),
        q: &[f64; 1],
        _qd: &[f64; 1],
        inputs: &[InputSample; 1],
        out: &mut Matrices<1>,
        _relaxation: &mut [RelaxationState; 0],
        _step_dt: Option<f64>,
    ) {
        let x = q[0];
        out.mass[0][0] = m;
        out.forces[0] = -k * x - k3 * x * x * x + inputs[0].value;
        out.stiffness[0][0] = k + 3.0 * k3 * x * x;
    }

    fn tangent_solve(m: &Matrices<1>, dt: f64, rhs: &[f64; 1], x: &mut [f64; 1]) {
        x[0] = rhs[0] / (m.mass[0][0] + dt * dt / 4.0 * m.stiffness[0][0]);
    }
}

type Stiff = Simulation<Hardening, 1, 1, 0>;

const HARDENING: [f64; 3] = [1.0, 100.0, 1.0e8];

fn stiff(max_halvings: usize) -> Stiff {
    let mut settings = Settings::default();
    settings.max_halvings = max_halvings;
    Stiff::new(HARDENING, settings, 0.0, [0.02], [0.0], &FREE).expect("initial")
}

/// The force input of step `n`: a ramp, so that the inputs a substep sees matter.
fn force(n: usize) -> [InputSample; 1] {
    [InputSample::constant(50.0 * n as f64)]
}

fn bits(sim: &Stiff) -> [u64; 3] {
    [sim.state.q[0], sim.state.qd[0], sim.state.qdd[0]].map(f64::to_bits)
}

#[test]
fn a_failed_step_is_recovered_by_the_substeps_done_by_hand() {
    let mut sim = stiff(4);
    let mut recovered = [0usize; 5];
    for n in 1..=300 {
        let before = sim.clone();
        let report = sim.step(&force(n)).expect("step");
        assert!(report.converged, "step {n}: {report:?}");
        let h = report.substeps.trailing_zeros() as usize;
        assert_eq!(report.substeps, 1 << h, "step {n}");
        recovered[h] += 1;
        assert_eq!(report.recovered(), h > 0);
        if h == 0 {
            continue;
        }
        // the full step and every coarser level fail without recovery ...
        for coarser in 0..h {
            let mut one = before.clone();
            one.settings.dt = Hardening::DT / f64::from(1 << coarser);
            one.settings.max_halvings = 0;
            let mut failed = false;
            for _ in 0..1 << coarser {
                failed |= !one.step(&force(n)).expect("no error").converged;
            }
            assert!(failed, "step {n}: level {coarser} converges");
        }
        // ... and 2^h substeps by hand, the step's inputs held, are the recovered step
        let mut by_hand = before.clone();
        by_hand.settings.dt = Hardening::DT / report.substeps as f64;
        by_hand.settings.max_halvings = 0;
        for _ in 0..report.substeps {
            assert!(by_hand.step(&force(n)).expect("substep").converged);
        }
        assert_eq!(bits(&by_hand), bits(&sim), "step {n}");
        assert_eq!(sim.state.t, before.state.t + Hardening::DT);
    }
    // the cases this test is about all occur
    assert!(recovered[0] > 0, "{recovered:?}");
    assert!(recovered[1] > 0, "{recovered:?}");
    assert!(recovered[2] > 0, "{recovered:?}");
}

#[test]
fn beyond_the_halvings_a_step_ends_as_without_recovery() {
    // a step that needs two halvings, with one allowed: the unconverged full step
    let mut sim = stiff(4);
    let n = (1..=300)
        .find(|&n| {
            let before = sim.clone();
            let report = sim.step(&force(n)).expect("step");
            if report.substeps == 4 {
                sim = before;
                true
            } else {
                false
            }
        })
        .expect("a step that needs two halvings");
    let (mut one, mut none) = (sim.clone(), sim.clone());
    one.settings.max_halvings = 1;
    none.settings.max_halvings = 0;
    let with_one = one.step(&force(n)).expect("kept, as without recovery");
    let without = none.step(&force(n)).expect("kept");
    assert!(!with_one.converged && !without.converged);
    assert_eq!(with_one, without);
    assert_eq!(bits(&one), bits(&none));
    // an error at every level: the full step's error, the state unchanged
    let before = sim.state;
    // a NaN stiffness makes the force NaN at every level (an input would be refused before)
    sim.set_parameters([1.0, f64::NAN, 1.0e8])
        .expect("no body parameters to check");
    let bad = force(n);
    let recovering = sim.step(&bad).expect_err("a NaN force");
    assert_eq!(sim.state, before);
    none = sim.clone();
    none.settings.max_halvings = 0;
    let without = none.step(&bad).expect_err("a NaN force");
    assert_eq!(recovering.to_string(), without.to_string());
    assert_eq!(
        recovering.to_string(),
        format!(
            "non-finite generalised force of `X` at t = {} (Newton iteration 0)",
            before.t + Hardening::DT
        )
    );
}

#[test]
fn recovered_runs_are_deterministic() {
    let run = || {
        let mut sim = stiff(4);
        let mut trace = Vec::new();
        for n in 1..=300 {
            let report = sim.step(&force(n)).expect("step");
            trace.push((report.substeps, report.iterations, bits(&sim)));
        }
        trace
    };
    let (a, b) = (run(), run());
    assert!(a.iter().any(|&(substeps, ..)| substeps > 1));
    assert_eq!(a, b);
}
