//! The tyre force element with road contact (tyre issue items 6, 7): a quarter-car-like rig
//! (a heavy sled on a longitudinal slide, a hub on a vertical slide, a wheel on the hub) on
//! the truck's tyre, models/tyres/truck_195_75R16C.tir.

mod common;

use std::path::PathBuf;

use common::{v3, Builder};
use vdyn_formulation::model::{ContactMethod, ForceKind, Model, TyreElement, TyreSide};
use vdyn_formulation::road::RoadConfig;
use vdyn_formulation::tyre::{MagicFormula, TyreInput, TyreParams, UseMode};
use vdyn_formulation::{evaluate_force_element, step, Data, InputSample, State};

const HUB_MASS: f64 = 400.0;
const WHEEL_MASS: f64 = 20.0;
const G: f64 = 9.81;

fn tir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/tyres/truck_195_75R16C.tir")
}

/// Coordinates: 0 sled x, 1 hub z, 2 wheel spin.
fn rig(contact: ContactMethod, road: RoadConfig) -> Model {
    rig_with(contact, road, false, 1.2, 2000.0)
}

/// The rig with optional slip relaxation and the wheel's spin inertia.
fn rig_with(
    contact: ContactMethod,
    road: RoadConfig,
    relaxation: bool,
    spin_inertia: f64,
    sled_mass: f64,
) -> Model {
    let mut b = Builder::new();
    b.integrator.max_iterations = 30;
    let sled = b.body(
        "sled",
        sled_mass,
        [0.0; 3],
        [100.0, 100.0, 100.0, 0.0, 0.0, 0.0],
    );
    let hub = b.body("hub", HUB_MASS, [0.0; 3], [10.0, 10.0, 10.0, 0.0, 0.0, 0.0]);
    let wheel = b.body(
        "wheel",
        WHEEL_MASS,
        [0.0; 3],
        [0.8, spin_inertia, 0.8, 0.0, 0.0, 0.0],
    );
    b.prismatic("slide", None, sled, v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    b.prismatic(
        "heave",
        Some(sled),
        hub,
        v3(0.0, 0.0, 0.0),
        v3(0.0, 0.0, 1.0),
    );
    let spin = b.revolute(
        "spin",
        Some(hub),
        wheel,
        v3(0.0, 0.0, 0.0),
        v3(0.0, 1.0, 0.0),
    );
    b.force(
        "tyre",
        ForceKind::Tyre(TyreElement {
            wheel,
            spin_joint: spin,
            tir: tir(),
            offset: v3(0.0, 0.0, 0.0),
            side: TyreSide::Left,
            contact,
            use_mode: UseMode::from_code(211).unwrap(),
            relaxation,
        }),
    );
    let mut model = b.build();
    model.road = road;
    model
}

fn static_deflection() -> f64 {
    (HUB_MASS + WHEEL_MASS) * G / 320_000.0
}

/// Q of the tyre element alone at (q, q̇).
fn tyre_q(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> Vec<f64> {
    evaluate_force_element(model, data, 0.0, q, qd, &[], 0).unwrap();
    data.forces.as_slice().to_vec()
}

/// A rolling state with slip: 10 m/s, 2 % drive slip, the tyre 12 mm into the road.
fn rolling_state() -> (Vec<f64>, Vec<f64>) {
    let rl = 0.349 - 0.012;
    (vec![0.3, rl, 0.7], vec![10.0, -0.05, 10.0 * 1.02 / rl])
}

#[test]
fn derived_tyre_has_table_1_cornering_stiffness_and_rolling_resistance() {
    let tyre = MagicFormula::new(TyreParams::from_file(&tir()).unwrap());
    let front_load = 3267.0 * G * 2.563 / 3.725 / 2.0;
    let rear_load = 3267.0 * G * 1.162 / 3.725 / 4.0;
    let out = tyre.steady_state(
        &TyreInput::new(front_load, 0.0, 0.0, 0.0, 0.0, 80.0 / 3.6),
        UseMode::DEFAULT,
    );
    let per_degree = -out.kya * std::f64::consts::PI / 180.0;
    println!("cornering stiffness at {front_load:.1} N: {per_degree:.4} N/deg");
    assert!((per_degree / 1791.0 - 1.0).abs() < 1e-3);
    // Vehicle rolling-resistance coefficient Σ −My / (R0 Σ Fz) over the two front and four
    // rear tyres at their static loads, at 80 km/h and 30 km/h.
    for speed in [80.0 / 3.6, 30.0 / 3.6] {
        let my = |fz: f64| {
            tyre.steady_state(
                &TyreInput::new(fz, 0.0, 0.0, 0.0, 0.0, speed),
                UseMode::DEFAULT,
            )
            .my
        };
        let total_my = 2.0 * my(front_load) + 4.0 * my(rear_load);
        let coefficient = -total_my / (0.349 * (2.0 * front_load + 4.0 * rear_load));
        println!("rolling resistance coefficient at {speed:.2} m/s: {coefficient:.6}");
        assert!((coefficient - 0.009).abs() < 1e-9);
    }
}

#[test]
fn enveloping_contact_on_a_flat_road_equals_the_single_point_contact() {
    let (q, qd) = rolling_state();
    let single = rig(ContactMethod::SinglePoint, RoadConfig::flat(1.0));
    let enveloping = rig(ContactMethod::Enveloping, RoadConfig::flat(1.0));
    let a = tyre_q(&single, &mut Data::new(&single).unwrap(), &q, &qd);
    let b = tyre_q(&enveloping, &mut Data::new(&enveloping).unwrap(), &q, &qd);
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst = a
        .iter()
        .zip(&b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale;
    println!(
        "flat road: single point Q {a:?}, enveloping Q {b:?}, relative difference {worst:.3e}"
    );
    assert!(a[1] > 3000.0, "the tyre carries load");
    assert!(worst < 1e-6);
}

#[test]
fn a_flat_mesh_road_equals_the_flat_road() {
    let dir = std::env::temp_dir().join(format!("vdyn_contact_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = dir.join("plane.obj");
    std::fs::write(
        &obj,
        "# a level square, 100 m\nv -50 -50 0\nv 50 -50 0\nv 50 50 0\nv -50 50 0\nf 1 2 3\nf 1 3 4\n",
    )
    .unwrap();
    let (q, qd) = rolling_state();
    let flat = rig(ContactMethod::SinglePoint, RoadConfig::flat(1.0));
    let mesh = rig(ContactMethod::SinglePoint, RoadConfig::mesh(&obj, 1.0));
    let a = tyre_q(&flat, &mut Data::new(&flat).unwrap(), &q, &qd);
    let b = tyre_q(&mesh, &mut Data::new(&mesh).unwrap(), &q, &qd);
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst = a
        .iter()
        .zip(&b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale;
    println!("flat mesh vs flat road: relative difference {worst:.3e}");
    std::fs::remove_dir_all(&dir).ok();
    assert!(worst < 1e-12);
}

#[test]
fn tangents_match_finite_differences_of_q() {
    let (q, qd) = rolling_state();
    let model = rig(ContactMethod::SinglePoint, RoadConfig::flat(1.0));
    let mut data = Data::new(&model).unwrap();
    evaluate_force_element(&model, &mut data, 0.0, &q, &qd, &[], 0).unwrap();
    let (k, c) = (data.stiffness.clone(), data.damping.clone());
    let fd = |data: &mut Data, wrt_rate: bool, j: usize| {
        let h = 1e-7;
        let (mut qp, mut qdp) = (q.clone(), qd.clone());
        let (mut qm, mut qdm) = (q.clone(), qd.clone());
        if wrt_rate {
            qdp[j] += h;
            qdm[j] -= h;
        } else {
            qp[j] += h;
            qm[j] -= h;
        }
        let plus = tyre_q(&model, data, &qp, &qdp);
        let minus = tyre_q(&model, data, &qm, &qdm);
        (0..3)
            .map(|i| -(plus[i] - minus[i]) / (2.0 * h))
            .collect::<Vec<f64>>()
    };
    // vertical: K_zz = k_z and C_zz = c_z, exact (up to the difference quotient)
    let kz = fd(&mut data, false, 1);
    let cz = fd(&mut data, true, 1);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    println!(
        "K_zz {:.6e} (FD {:.6e}, rel {:.2e}); C_zz {:.6e} (FD {:.6e}, rel {:.2e})",
        k[(1, 1)],
        kz[1],
        rel(k[(1, 1)], kz[1]),
        c[(1, 1)],
        cz[1],
        rel(c[(1, 1)], cz[1])
    );
    assert!(rel(k[(1, 1)], kz[1]) < 1e-6);
    assert!(rel(c[(1, 1)], cz[1]) < 1e-6);
    // longitudinal slip damping: C over (x, spin) against the difference quotients (the
    // element leaves out ∂κ/∂V_x · κ and the load-dependence of Fx: a few per cent)
    let cx = fd(&mut data, true, 0);
    let cs = fd(&mut data, true, 2);
    let mut worst: f64 = 0.0;
    for (j, column) in [(0, &cx), (2, &cs)] {
        for i in [0, 2] {
            let e = rel(c[(i, j)], column[i]);
            println!(
                "C[{i},{j}] {:.6e} FD {:.6e} rel {e:.2e}",
                c[(i, j)],
                column[i]
            );
            worst = worst.max(e);
        }
    }
    assert!(worst < 0.05);
}

/// Runs the rig at 20 km/h over a 20 mm cleat; returns the vertical tyre force every step.
fn cleat_run(contact: ContactMethod) -> Vec<f64> {
    let mut road = RoadConfig::cleat(1.0, 0.1, 0.02);
    if let RoadConfig::Cleat { edge, .. } = &mut road {
        *edge = 0.001; // nearly square flanks
    }
    let model = rig(contact, road);
    let mut data = Data::new(&model).unwrap();
    let speed = 20.0 / 3.6;
    let rl = 0.349 - static_deflection();
    let q = [0.0, rl, 0.0];
    let qd = [speed, 0.0, speed / rl];
    let mut state = State::initial(&model, &mut data, 0.0, &q, &qd, &[]).unwrap();
    let mut fz = Vec::new();
    let inputs: [InputSample; 0] = [];
    let mut worst_iterations = 0;
    let mut unconverged = 0;
    for _ in 0..300 {
        let report = step(&model, &mut data, &mut state, &inputs).unwrap();
        worst_iterations = worst_iterations.max(report.iterations);
        unconverged += usize::from(!report.converged);
        fz.push(data.tyres[0].output.fz);
    }
    println!(
        "{contact:?}: at most {worst_iterations} Newton iterations per step, {unconverged} steps not converged"
    );
    // the single-point contact meets the cleat's corner as a step in the road: Newton may
    // not settle there; the enveloping contact must
    if contact == ContactMethod::Enveloping {
        assert_eq!(unconverged, 0);
    }
    assert!(
        state.q[0] > 1.3,
        "the rig crossed the cleat ({} m)",
        state.q[0]
    );
    fz
}

#[test]
fn enveloping_contact_crosses_a_cleat_without_force_steps() {
    let static_load = (HUB_MASS + WHEEL_MASS) * G;
    let largest_jump = |fz: &[f64]| {
        fz.windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
            / static_load
    };
    let enveloping = cleat_run(ContactMethod::Enveloping);
    let single = cleat_run(ContactMethod::SinglePoint);
    let peak = enveloping.iter().fold(0.0_f64, |m, x| m.max(*x));
    println!(
        "cleat 20 mm at 20 km/h: largest step-to-step change of Fz / static load: enveloping {:.3}, single point {:.3}; enveloping peak {:.0} N (static {static_load:.0} N)",
        largest_jump(&enveloping),
        largest_jump(&single),
        peak
    );
    assert!(peak > 1.3 * static_load, "the cleat must be felt");
    assert!(largest_jump(&enveloping) < 0.2);
    assert!(largest_jump(&single) > 0.2);
}

/// The slip κ the Magic Formula sees (transient κ' with relaxation) every step for `steps` steps, starting at 10 m/s with the wheel
/// spinning at 3 % drive slip; a heavy wheel keeps the slip nearly constant.
fn slip_run(relaxation: bool, steps: usize) -> (Vec<f64>, f64) {
    // a very heavy sled and wheel: speed and slip stay constant while the force builds up
    let model = rig_with(
        ContactMethod::SinglePoint,
        RoadConfig::flat(1.0),
        relaxation,
        1.0e6,
        1.0e8,
    );
    let mut data = Data::new(&model).unwrap();
    // start in vertical equilibrium: the tyre is stiffer at speed by (1 + Q_V2 R0 |Ω| / LONGVL)
    let p = &data.tyres[0].tyre.params;
    let (q_v2, r0, longvl) = (p.vertical.q_v2, p.dimension.unloaded_radius, p.model.longvl);
    let mut rl = r0 - static_deflection();
    for _ in 0..50 {
        let omega = 10.0 * 1.03 / rl;
        rl = r0 - static_deflection() / (1.0 + q_v2 * r0 / longvl * omega);
    }
    let q = [0.0, rl, 0.0];
    let qd = [10.0, 0.0, 10.0 * 1.03 / rl];
    let mut state = State::initial(&model, &mut data, 0.0, &q, &qd, &[]).unwrap();
    let mut fx = Vec::new();
    for _ in 0..steps {
        let report = step(&model, &mut data, &mut state, &[]).unwrap();
        assert!(report.converged, "{report:?}");
        fx.push(data.tyres[0].output.kappa);
    }
    (fx, data.tyres[0].output.fz)
}

#[test]
fn slip_relaxation_lags_by_the_relaxation_length() {
    let (steady, _) = slip_run(false, 100);
    let (relaxed, fz) = slip_run(true, 100);
    assert!(
        (fz / ((HUB_MASS + WHEEL_MASS) * G) - 1.0).abs() < 1e-6,
        "{fz}"
    );
    let tyre = MagicFormula::new(TyreParams::from_file(&tir()).unwrap());
    let sigma = tyre
        .steady_state(
            &TyreInput::new(fz, 0.03, 0.0, 0.0, 0.0, 10.0),
            UseMode::from_code(211).unwrap(),
        )
        .sigma_kappa;
    // first-order lag: κ'(t) = (1 − exp(−V t/σ)) κ (constant speed and slip)
    let tau = sigma / 10.0;
    let mut worst: f64 = 0.0;
    for (n, (r, s)) in relaxed.iter().zip(&steady).enumerate() {
        let t = (n + 1) as f64 * 1e-3;
        let expected = 1.0 - (-t / tau).exp();
        worst = worst.max((r / s - expected).abs());
    }
    println!(
        "relaxation length {sigma:.4} m (τ = {:.2} ms at 10 m/s); κ'/κ after 1 ms {:.4}, after τ {:.4} (1 − 1/e = 0.6321); largest deviation from the first-order lag {worst:.2e}",
        tau * 1e3,
        relaxed[0] / steady[0],
        relaxed[(tau / 1e-3).round() as usize - 1] / steady[(tau / 1e-3).round() as usize - 1]
    );
    assert!((steady[0] - 0.03).abs() < 1e-4, "{}", steady[0]);
    assert!(worst < 1e-3);
}

#[test]
fn relaxed_tyre_stands_still() {
    let model = rig_with(
        ContactMethod::SinglePoint,
        RoadConfig::flat(1.0),
        true,
        1.2,
        2000.0,
    );
    let mut data = Data::new(&model).unwrap();
    let rl = 0.349 - static_deflection();
    let mut state =
        State::initial(&model, &mut data, 0.0, &[0.0, rl, 0.0], &[0.0; 3], &[]).unwrap();
    for _ in 0..10_000 {
        let report = step(&model, &mut data, &mut state, &[]).unwrap();
        assert!(report.converged);
    }
    println!(
        "relaxed rig at rest 10 s: x {:.3e} m, hub z change {:.3e} m, spin {:.3e} rad",
        state.q[0],
        state.q[1] - rl,
        state.q[2]
    );
    assert!(state.q.iter().chain(state.qd.iter()).all(|v| v.is_finite()));
    assert!(state.q[0].abs() < 1e-3);
}

/// The rig with a hub torque on the wheel (input 0), steady or relaxed slips.
fn torque_rig(relaxation: bool) -> Model {
    let mut model = rig_with(
        ContactMethod::SinglePoint,
        RoadConfig::flat(1.0),
        relaxation,
        1.2,
        2000.0,
    );
    model.inputs.push(vdyn_formulation::model::Input {
        name: "torque".into(),
        unit: "N m".into(),
    });
    model.forces.push(vdyn_formulation::model::Force {
        name: "hub_torque".into(),
        kind: ForceKind::WheelTorque { joint: 2, input: 0 },
    });
    model
}

/// From rest, 400 N m of drive for 2 s, then a brake torque of 600 N m against the spin
/// (`−600 tanh(Ω/0.5 rad/s)`, applied from the last step's spin) until 6 s. Returns the sled
/// speed and the tyre's Fx every step.
fn start_and_stop(relaxation: bool) -> (Vec<f64>, Vec<f64>) {
    let model = torque_rig(relaxation);
    let mut data = Data::new(&model).unwrap();
    let rl = 0.349 - static_deflection();
    let mut state = State::initial(
        &model,
        &mut data,
        0.0,
        &[0.0, rl, 0.0],
        &[0.0; 3],
        &[InputSample::default()],
    )
    .unwrap();
    let (mut speed, mut fx) = (Vec::new(), Vec::new());
    for n in 0..6000 {
        let torque = if n < 2000 {
            400.0
        } else {
            -600.0 * (state.qd[2] / 0.5).tanh()
        };
        let report = step(
            &model,
            &mut data,
            &mut state,
            &[InputSample::constant(torque)],
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(report.converged, "step {n}: {report:?}");
        speed.push(state.qd[0]);
        fx.push(data.tyres[0].output.fx);
    }
    (speed, fx)
}

#[test]
fn starts_from_rest_and_brakes_to_a_stop_smoothly() {
    for relaxation in [false, true] {
        let (speed, fx) = start_and_stop(relaxation);
        let top = speed.iter().fold(0.0_f64, |m, v| m.max(*v));
        let final_speed = *speed.last().unwrap();
        // smoothness: the largest change of Fx between steps, relative to the peak
        let peak = fx.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
        // (away from the torque steps at the start and at the drive-to-brake switch)
        let jump = fx
            .windows(2)
            .enumerate()
            .filter(|(n, _)| *n >= 200 && !(1995..2200).contains(n))
            .map(|(n, w)| ((w[1] - w[0]).abs(), n))
            .fold((0.0, 0), |m, x| if x.0 > m.0 { x } else { m });
        let (jump, at) = (jump.0 / peak, jump.1);
        // chattering: sign changes of the sled speed after it first stops under the brake
        let stop = 2000
            + speed[2000..]
                .iter()
                .position(|v| *v < 1e-3)
                .unwrap_or(speed.len() - 2000);
        let reversals = speed[stop.min(speed.len() - 1)..]
            .windows(2)
            .filter(|w| w[0].signum() != w[1].signum() && w[0].abs().max(w[1].abs()) > 1e-6)
            .count();
        // chattering of the force at standstill: sign changes of Fx after the stop (above
        // 0.1 % of the peak)
        let fx_reversals = fx[stop.min(fx.len() - 1)..]
            .windows(2)
            .filter(|w| w[0].signum() != w[1].signum() && w[0].abs().max(w[1].abs()) > 1e-3 * peak)
            .count();
        println!(
            "relaxation {relaxation}: top speed {top:.3} m/s, final {final_speed:.2e} m/s, stopped at step {stop}, largest Fx step {jump:.4} of the peak {peak:.0} N (step {at}), speed reversals after stopping {reversals}, Fx sign changes {fx_reversals}"
        );
        assert!(top > 0.9);
        assert!(stop < 5000, "the brake stops the rig");
        assert!(final_speed.abs() < 1e-3);
        // steady slips are viscous at low speed; relaxed slips make the carcass a spring at
        // low speed, damped in parallel by the low-speed damping (tyre::relaxation): both
        // smooth to 1 % of the peak per step
        assert!(jump < 0.01, "{jump}");
        assert_eq!(reversals, 0);
        assert_eq!(fx_reversals, 0);
    }
}

/// `tyre_call_relaxed` (generated code) is `evaluate_tyre` with relaxation states (the generic
/// element): same outputs, same trial and committed states, inside and outside a step.
#[test]
fn relaxed_tyre_call_equals_the_element_with_states() {
    use vdyn_formulation::nalgebra::{Matrix3, Vector3};
    use vdyn_formulation::tyre_force::{
        evaluate_tyre, tyre_call, tyre_call_relaxed, RelaxationState, TyreSetup, WheelKinematics,
    };
    let tyre = MagicFormula::new(TyreParams::from_file(&tir()).unwrap());
    let road = vdyn_formulation::road::build(&RoadConfig::cleat(0.2, 0.05, 0.02)).unwrap();
    let setup = TyreSetup {
        mirror: false,
        use_mode: UseMode::default(),
        contact: ContactMethod::Enveloping,
        offset: Vector3::zeros(),
        spin_axis: Vector3::y(),
    };
    // rolling at 11 m/s with 3 % brake slip and a small side slip, 25 mm deflection
    let r0 = tyre.params.dimension.unloaded_radius;
    let (vx, omega) = (11.0, 11.0 * 0.97 / (r0 - 0.025));
    let centre = Vector3::new(-1.0, 0.0, r0 - 0.025);
    let angular_velocity = Vector3::new(0.0, omega, 0.0);
    let wheel = WheelKinematics {
        position: centre,
        rotation: Matrix3::identity(),
        // `ṡ`: the velocity of the body point at the global origin
        velocity: Vector3::new(vx, 0.3, 0.0) - angular_velocity.cross(&centre),
        angular_velocity,
        spin_rate: omega,
    };
    let mut flat = [0.0; 19];
    flat[..9].copy_from_slice(wheel.rotation.transpose().as_slice());
    flat[9..12].copy_from_slice(wheel.position.as_slice());
    flat[12..15].copy_from_slice(wheel.velocity.as_slice());
    flat[15..18].copy_from_slice(wheel.angular_velocity.as_slice());
    flat[18] = omega;
    let (mut generic, mut generated) = (RelaxationState::default(), RelaxationState::default());
    for step_dt in [None, Some(1.0e-3), Some(1.0e-3), None] {
        for _ in 0..3 {
            let e = evaluate_tyre(
                &tyre,
                &setup,
                road.as_ref(),
                &wheel,
                Some((&mut generic, step_dt)),
            )
            .expect("in contact");
            let out =
                tyre_call_relaxed(&tyre, &setup, road.as_ref(), &flat, &mut generated, step_dt);
            assert_eq!(&out[..3], e.force.as_slice());
            assert_eq!(&out[3..6], e.moment.as_slice());
            assert_eq!(
                &out[18..],
                &[e.tangents.kz, e.tangents.cz, e.tangents.cx, e.tangents.cy]
            );
            assert_eq!(generic, generated);
            if step_dt.is_some() {
                generic.commit();
                generated.commit();
            }
        }
    }
    assert!(generated.u < 0.0 && generated.v > 0.0, "{generated:?}");
    // undeflected (u = v = 0) the relaxed tyre has no slip force yet; the steady one has
    let steady = tyre_call(&tyre, &setup, road.as_ref(), &flat);
    let mut fresh = RelaxationState::default();
    let relaxed = tyre_call_relaxed(&tyre, &setup, road.as_ref(), &flat, &mut fresh, None);
    assert!(steady[0] < -5.0e3, "steady Fx {}", steady[0]);
    assert!(
        relaxed[0].abs() < 0.05 * steady[0].abs(),
        "{} vs {}",
        relaxed[0],
        steady[0]
    );
}
