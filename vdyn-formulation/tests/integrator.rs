//! Time integration: energy conservation of a conservative model, the free-body parabola, the
//! quarter car's static deflection (settle and integration to rest), and bad input.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{quarter_car, unit, v3, Builder, QC_K_SUSPENSION, QC_K_TYRE, QC_SPRUNG, QC_UNSPRUNG};
use vdyn_formulation::energy::{kinetic_energy, potential_energy};
use vdyn_formulation::error::NonFiniteQuantity;
use vdyn_formulation::model::{IntegratorSettings, JointKind, Model};
use vdyn_formulation::{
    evaluate, settle, step, Data, InputSample, SettleOptions, SolverError, State,
};

fn tight(b: &mut Builder, dt: f64) {
    b.integrator = IntegratorSettings {
        dt,
        max_iterations: 30,
        tolerance: 1e-12,
        ..IntegratorSettings::default()
    };
}

/// Spring pendulum in 3-D: an arm on a revolute joint, a bob sliding along it on a coordinate
/// spring, a second link on a skewed revolute joint, and a point spring from the ground to the
/// bob. Springs and gravity only: conservative, strongly nonlinear (chaotic).
fn spring_pendulum(dt: f64) -> Model {
    let mut b = Builder::new();
    tight(&mut b, dt);
    let arm = b.body(
        "arm",
        1.0,
        [0.0, 0.0, -0.5],
        [0.08, 0.09, 0.01, 0.0, 0.005, 0.0],
    );
    let bob = b.body(
        "bob",
        2.0,
        [0.0, 0.02, 0.0],
        [0.02, 0.02, 0.02, 0.001, 0.0, 0.0],
    );
    let link = b.body(
        "link",
        0.5,
        [0.05, 0.0, -0.3],
        [0.02, 0.025, 0.004, 0.0, 0.001, 0.002],
    );
    b.revolute("hinge", None, arm, v3(0.0, 0.0, 0.0), v3(0.0, 1.0, 0.0));
    b.prismatic(
        "slide",
        Some(arm),
        bob,
        v3(0.0, 0.0, -0.8),
        v3(0.0, 0.0, -1.0),
    );
    b.revolute(
        "swing",
        Some(bob),
        link,
        v3(0.0, 0.0, 0.0),
        unit(0.3, 1.0, 0.2),
    );
    b.coordinate_spring("slide_spring", 1, 1.0, 300.0, 0.0);
    b.point_spring(
        "tether",
        None,
        v3(0.6, 0.2, -0.3),
        Some(bob),
        v3(0.0, 0.0, 0.0),
        40.0,
        0.0,
        0.5,
    );
    b.build()
}

/// A 2-dof spring-mass chain (horizontal carts) carrying a 2 m pendulum, a point spring from
/// the ground to the second cart: conservative, mildly nonlinear.
fn chain_and_pendulum(dt: f64) -> Model {
    let mut b = Builder::new();
    tight(&mut b, dt);
    let cart1 = b.body("cart1", 5.0, [0.0; 3], [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]);
    let cart2 = b.body("cart2", 3.0, [0.0; 3], [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]);
    let bob = b.body(
        "pendulum",
        2.0,
        [0.0, 0.0, -2.0],
        [0.3, 0.3, 0.01, 0.0, 0.01, 0.0],
    );
    b.prismatic("x1", None, cart1, v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    b.prismatic(
        "x2",
        Some(cart1),
        cart2,
        v3(1.0, 0.0, 0.0),
        v3(1.0, 0.0, 0.0),
    );
    b.revolute(
        "swing",
        Some(cart2),
        bob,
        v3(0.0, 0.0, 0.0),
        v3(0.0, 1.0, 0.0),
    );
    b.coordinate_spring("k1", 0, 1.0, 80.0, 0.0);
    b.coordinate_spring("k2", 1, 1.0, 60.0, 0.0);
    b.point_spring(
        "tether",
        None,
        v3(3.0, 0.0, 0.0),
        Some(cart2),
        v3(0.0, 0.0, 0.0),
        20.0,
        0.0,
        1.6,
    );
    b.build()
}

fn total_energy(model: &Model, data: &Data, q: &[f64]) -> (f64, f64) {
    let t = kinetic_energy(model, data);
    (t + potential_energy(model, data, q), t)
}

struct EnergyRun {
    /// max |E − E0| over the largest kinetic energy of the run (the energy exchanged, a
    /// stricter scale than |E|).
    relative_drift: f64,
    mean_iterations: f64,
    max_iterations: usize,
}

fn energy_run(model: &Model, q0: &[f64], qd0: &[f64], duration: f64) -> EnergyRun {
    let mut data = Data::new(model).unwrap();
    let mut state = State::initial(model, &mut data, 0.0, q0, qd0, &[]).unwrap();
    let (e0, _) = total_energy(model, &data, q0);
    let (mut drift, mut t_max) = (0.0_f64, 0.0_f64);
    let (mut iterations, mut max_iterations) = (0usize, 0usize);
    let steps = (duration / model.integrator.dt).round() as usize;
    for _ in 0..steps {
        let report = step(model, &mut data, &mut state, &[]).unwrap();
        assert!(report.converged, "{report:?}");
        iterations += report.iterations;
        max_iterations = max_iterations.max(report.iterations);
        let (e, t) = total_energy(model, &data, state.q.as_slice());
        drift = drift.max((e - e0).abs());
        t_max = t_max.max(t);
    }
    EnergyRun {
        relative_drift: drift / t_max,
        mean_iterations: iterations as f64 / steps as f64,
        max_iterations,
    }
}

#[test]
fn trapezoidal_rule_conserves_energy() {
    let model = chain_and_pendulum(1e-3);
    let run = energy_run(&model, &[0.05, -0.1, 0.2], &[0.0, 0.2, 0.0], 10.0);
    println!(
        "energy (chain + pendulum, 10 s, dt 1 ms): relative drift {:.2e}; Newton iterations per step mean {:.2}, max {}",
        run.relative_drift, run.mean_iterations, run.max_iterations
    );
    assert!(
        run.relative_drift < 1e-6,
        "energy drift {:e}",
        run.relative_drift
    );
}

#[test]
fn energy_error_is_second_order_in_dt_on_a_chaotic_model() {
    // The trapezoidal rule conserves energy exactly only for linear systems; on a strongly
    // nonlinear one the error is O(dt²): halving dt divides it by about 4.
    let q0 = [0.6, 0.05, -0.4];
    let qd0 = [0.0, 0.3, 1.0];
    let coarse = energy_run(&spring_pendulum(2e-3), &q0, &qd0, 1.0);
    let fine = energy_run(&spring_pendulum(1e-3), &q0, &qd0, 1.0);
    let ratio = coarse.relative_drift / fine.relative_drift;
    println!(
        "energy (3-D spring pendulum, 1 s): dt 2 ms {:.2e}, dt 1 ms {:.2e}, ratio {ratio:.2}; Newton iterations per step mean {:.2}, max {}",
        coarse.relative_drift, fine.relative_drift, fine.mean_iterations, fine.max_iterations
    );
    assert!(fine.relative_drift < 1e-4);
    assert!((3.0..5.0).contains(&ratio), "energy error ratio {ratio}");
}

#[test]
fn free_body_follows_the_parabola() {
    for com in [[0.0, 0.0, 0.0], [0.3, -0.2, 0.1]] {
        let mut b = Builder::new();
        tight(&mut b, 1e-3);
        let body = b.body("body", 3.0, com, [0.4, 0.6, 0.5, 0.02, -0.01, 0.03]);
        b.joint("free", None, body, JointKind::Free);
        let model = b.build();
        let mut data = Data::new(&model).unwrap();
        let r0 = v3(1.0, -2.0, 0.5);
        let v0 = v3(3.0, -1.0, 5.0);
        // A spinning body (COM at the origin) or a non-rotating one with the COM offset.
        let spinning = com == [0.0, 0.0, 0.0];
        let w0 = if spinning { [0.7, -0.4, 2.0] } else { [0.0; 3] };
        let q0 = [r0.x, r0.y, r0.z, 0.1, -0.2, 0.3];
        let qd0 = [v0.x, v0.y, v0.z, w0[0], w0[1], w0[2]];
        let mut state = State::initial(&model, &mut data, 0.0, &q0, &qd0, &[]).unwrap();
        let g0 = data.bodies[0].com;
        let mut worst = 0.0_f64;
        for _ in 0..2000 {
            let report = step(&model, &mut data, &mut state, &[]).unwrap();
            assert!(report.converged);
            let t = state.t;
            let expected = g0 + v0 * t + model.gravity * (0.5 * t * t);
            worst = worst.max((data.bodies[0].com - expected).amax());
        }
        println!("free body (spinning {spinning}): max COM error {worst:.2e} m over 2 s");
        assert!(worst < 1e-9, "COM off the parabola by {worst:e}");
    }
}

fn quarter_car_model() -> Model {
    let mut b = quarter_car();
    tight(&mut b, 1e-3);
    b.build()
}

#[test]
fn quarter_car_settles_at_the_static_deflection() {
    let model = quarter_car_model();
    let g = 9.81;
    let expected = [
        -(QC_SPRUNG + QC_UNSPRUNG) * g / QC_K_TYRE,
        -QC_SPRUNG * g / QC_K_SUSPENSION,
    ];
    let mut data = Data::new(&model).unwrap();
    let settled = settle(
        &model,
        &mut data,
        &[0.0, 0.0],
        &[0.0, 0.0],
        &[],
        &[true, true],
        &SettleOptions::default(),
    )
    .unwrap();
    for k in 0..2 {
        assert!(
            (settled.q[k] - expected[k]).abs() < 1e-9 * expected[k].abs(),
            "settle: {} vs {}",
            settled.q[k],
            expected[k]
        );
    }
    // Integrate from the undeflected springs to rest.
    let mut state = State::initial(&model, &mut data, 0.0, &[0.0, 0.0], &[0.0, 0.0], &[]).unwrap();
    let (mut iterations, mut max_iterations) = (0usize, 0usize);
    let steps = 20_000;
    for _ in 0..steps {
        let report = step(&model, &mut data, &mut state, &[]).unwrap();
        assert!(report.converged);
        iterations += report.iterations;
        max_iterations = max_iterations.max(report.iterations);
    }
    println!(
        "quarter car after 20 s: q = [{:.9}, {:.9}], expected [{:.9}, {:.9}]; Newton iterations per step mean {:.2}, max {max_iterations}; settle iterations {}",
        state.q[0],
        state.q[1],
        expected[0],
        expected[1],
        iterations as f64 / steps as f64,
        settled.iterations
    );
    for k in 0..2 {
        assert!((state.q[k] - expected[k]).abs() < 1e-6 * expected[k].abs());
        assert!(state.qd[k].abs() < 1e-6);
    }
}

#[test]
fn settle_holds_fixed_coordinates_and_reports_failure() {
    let model = quarter_car_model();
    let mut data = Data::new(&model).unwrap();
    // Only the suspension free: the wheel stays where it is put.
    let settled = settle(
        &model,
        &mut data,
        &[0.01, 0.0],
        &[0.0, 0.0],
        &[],
        &[false, true],
        &SettleOptions::default(),
    )
    .unwrap();
    assert_eq!(settled.q[0], 0.01);
    assert!((settled.q[1] + QC_SPRUNG * 9.81 / QC_K_SUSPENSION).abs() < 1e-12);
    // A coordinate with no restoring force cannot be settled: a clear error naming it.
    let mut b = Builder::new();
    let body = b.body("b", 1.0, [0.0; 3], [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
    b.prismatic("drop", None, body, v3(0.0, 0.0, 0.0), v3(0.0, 0.0, 1.0));
    let falling = b.build();
    let mut data = Data::new(&falling).unwrap();
    let err = settle(
        &falling,
        &mut data,
        &[0.0],
        &[0.0],
        &[],
        &[true],
        &SettleOptions::default(),
    )
    .unwrap_err();
    match &err {
        SolverError::SettleFailed { coordinate, .. } => assert_eq!(coordinate, "drop_0"),
        other => panic!("unexpected {other:?}"),
    }
    println!("{err}");
}

#[test]
fn settle_a_pendulum_whose_stiffness_neglects_gravity() {
    // K holds only the tether's s_qᵀ k s_q; gravity's stiffness is neglected, so settle must
    // still find Q = 0 (line search, finite-difference fallback).
    let model = spring_pendulum(1e-3);
    let mut data = Data::new(&model).unwrap();
    let settled = settle(
        &model,
        &mut data,
        &[0.6, 0.05, -0.4],
        &[0.0; 3],
        &[],
        &[true; 3],
        &SettleOptions::default(),
    )
    .unwrap();
    evaluate(&model, &mut data, 0.0, settled.q.as_slice(), &[0.0; 3], &[]).unwrap();
    let weight = 3.5 * 9.81;
    assert!(
        data.forces.amax() < 1e-9 * weight,
        "Q at the equilibrium {}",
        data.forces
    );
    println!(
        "pendulum settle: {} iterations, residual {:.2e}",
        settled.iterations, settled.residual_norm
    );
}

#[test]
fn unconverged_step_is_reported_not_an_error() {
    let mut model = spring_pendulum(1e-2);
    model.integrator.max_iterations = 1;
    let mut data = Data::new(&model).unwrap();
    let mut state = State::initial(
        &model,
        &mut data,
        0.0,
        &[0.6, 0.05, -0.4],
        &[0.0, 0.3, 1.0],
        &[],
    )
    .unwrap();
    let report = step(&model, &mut data, &mut state, &[]).unwrap();
    assert_eq!(report.iterations, 1);
    assert!(!report.converged && report.delta_norm > model.integrator.tolerance);
    assert!(report.residual_norm > 0.0 && state.t == 1e-2);
}

#[test]
fn singular_mass_matrix_is_reported() {
    // A massless slider: its coordinate moves nothing with inertia.
    let mut b = Builder::new();
    let body = b.body("ghost", 0.0, [0.0; 3], [0.0; 6]);
    b.prismatic("slide", None, body, v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    let model = b.build();
    let mut data = Data::new(&model).unwrap();
    let err = State::initial(&model, &mut data, 0.0, &[0.0], &[0.0], &[]).unwrap_err();
    assert!(
        matches!(&err, SolverError::Diverged { reason, .. } if reason.contains("slide_0")),
        "{err}"
    );
}

#[test]
fn non_finite_input_is_an_error_and_leaves_the_state() {
    let mut b = quarter_car();
    b.input("unused");
    let model = b.build();
    let mut data = Data::new(&model).unwrap();
    let err = evaluate(
        &model,
        &mut data,
        0.0,
        &[f64::NAN, 0.0],
        &[0.0, 0.0],
        &[InputSample::default()],
    )
    .unwrap_err();
    assert!(
        matches!(&err, SolverError::NonFinite { quantity: NonFiniteQuantity::Position, coordinate: Some(c), .. } if c == "tyre_0"),
        "{err}"
    );
    let mut state = State::initial(
        &model,
        &mut data,
        0.0,
        &[0.0, 0.0],
        &[0.0, 0.0],
        &[InputSample::default()],
    )
    .unwrap();
    let before = state.clone();
    let bad = [InputSample {
        value: f64::NAN,
        rate: 0.0,
        accel: 0.0,
    }];
    let err = step(&model, &mut data, &mut state, &bad).unwrap_err();
    assert!(
        matches!(
            &err,
            SolverError::NonFiniteInput {
                index: 0,
                name,
                ..
            } if name == "unused"
        ),
        "{err}"
    );
    assert_eq!(state, before);
    // A NaN in the state itself: an error, and the state is not replaced by a NaN-free lie.
    let mut nan_state = before.clone();
    nan_state.q[1] = f64::NAN;
    let copy = nan_state.clone();
    assert!(step(&model, &mut data, &mut nan_state, &[InputSample::default()]).is_err());
    assert!(nan_state.q[1].is_nan() && nan_state.qd == copy.qd);
}

#[test]
fn diverging_step_is_an_error_and_leaves_the_state() {
    // A pendulum held by an absurdly stiff tether, stepped with a huge dt.
    let mut b = Builder::new();
    b.integrator = IntegratorSettings {
        dt: 10.0,
        max_iterations: 50,
        tolerance: 1e-12,
        ..IntegratorSettings::default()
    };
    let arm = b.body(
        "arm",
        1.0,
        [0.0, 0.0, -1.0],
        [0.1, 0.1, 0.01, 0.0, 0.0, 0.0],
    );
    b.revolute("hinge", None, arm, v3(0.0, 0.0, 0.0), v3(0.0, 1.0, 0.0));
    b.point_spring(
        "tether",
        None,
        v3(2.0, 0.0, 0.0),
        Some(arm),
        v3(0.0, 0.0, -1.0),
        1e30,
        0.0,
        0.5,
    );
    let model = b.build();
    let mut data = Data::new(&model).unwrap();
    let mut state = State::initial(&model, &mut data, 0.0, &[0.3], &[5.0], &[]).unwrap();
    let before = state.clone();
    let err = step(&model, &mut data, &mut state, &[]).unwrap_err();
    println!("diverging step: {err}");
    assert!(
        matches!(
            err,
            SolverError::Diverged { .. } | SolverError::NonFinite { .. }
        ),
        "{err}"
    );
    assert_eq!(state, before);
}

/// Step recovery in the generic solver: a step whose full solve does not converge is the
/// substeps done by hand (the model's `dt` halved, no recovery), bit for bit.
#[test]
fn a_failed_step_is_recovered_by_the_substeps_done_by_hand() {
    // tolerance 1e-12 and 4 iterations: some full steps converge, others need substeps
    let mut model = spring_pendulum(1e-2);
    model.integrator.max_iterations = 4;
    let mut data = Data::new(&model).unwrap();
    let mut state = State::initial(
        &model,
        &mut data,
        0.0,
        &[0.6, 0.05, -0.4],
        &[0.0, 0.3, 1.0],
        &[],
    )
    .unwrap();
    let mut recovered = [0usize; 5];
    for n in 1..=200 {
        let before = state.clone();
        let report = step(&model, &mut data, &mut state, &[]).unwrap();
        assert!(report.converged, "step {n}: {report:?}");
        let h = report.substeps.trailing_zeros() as usize;
        recovered[h] += 1;
        if h == 0 {
            continue;
        }
        let mut by_hand_model = model.clone();
        by_hand_model.integrator.dt = model.integrator.dt / report.substeps as f64;
        by_hand_model.integrator.max_halvings = 0;
        let mut by_hand = before.clone();
        let mut hand_data = Data::new(&by_hand_model).unwrap();
        for _ in 0..report.substeps {
            let r = step(&by_hand_model, &mut hand_data, &mut by_hand, &[]).unwrap();
            assert!(r.converged, "step {n}");
        }
        for (a, b) in [
            (&by_hand.q, &state.q),
            (&by_hand.qd, &state.qd),
            (&by_hand.qdd, &state.qdd),
        ] {
            let (a, b): (Vec<u64>, Vec<u64>) = (
                a.iter().map(|x| x.to_bits()).collect(),
                b.iter().map(|x| x.to_bits()).collect(),
            );
            assert_eq!(a, b, "step {n}");
        }
    }
    assert!(
        recovered[0] > 0 && recovered[1..].iter().sum::<usize>() > 0,
        "{recovered:?}"
    );
}
