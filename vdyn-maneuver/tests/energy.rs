//! The energy ledger on the repository's models (DESIGN §3, "Energy ledger"): the rheonomic
//! steering's actuator work on `steered_knuckle`, and the truck's sine sweep with its tyres,
//! dampers, drive torque, aero and steering, on the generic solver.
//!
//! Run in release: `cargo test --release -p vdyn-maneuver --test energy`.

use std::path::PathBuf;

use vdyn_formulation::dynamics::{Dynamics, GenericSimulation};
use vdyn_formulation::energy::{EnergyLedger, EnergySample};
use vdyn_formulation::model::Model;
use vdyn_formulation::outputs::OutputStage;
use vdyn_formulation::InputSample;
use vdyn_maneuver::{self as maneuver, sink, Maneuver, RunOptions, SineSweep};

fn model(name: &str) -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../models/{name}.yaml"));
    vdyn_model::load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The ledger at every accepted state of `steered_knuckle` at step `dt` under a steering
/// sine of 1.5 Hz (± 1.5 rad at the wheel, the model's table ratio) and a drive torque.
fn knuckle_run(dt: f64) -> Vec<EnergySample> {
    let mut model = model("steered_knuckle");
    model.integrator.dt = dt;
    model.integrator.tolerance = 1e-12;
    model.integrator.max_iterations = 30;
    let (swa, drive) = (0, 1);
    let omega = 2.0 * std::f64::consts::PI * 1.5;
    let amplitude = 1.5;
    let inputs_at = |t: f64| {
        let mut inputs = vec![InputSample::default(); model.inputs.len()];
        inputs[swa] = InputSample {
            value: amplitude * (omega * t).sin(),
            rate: amplitude * omega * (omega * t).cos(),
            accel: -amplitude * omega * omega * (omega * t).sin(),
        };
        inputs[drive] = InputSample::constant(2.0);
        inputs
    };
    let nq = model.nq();
    let mut inputs = inputs_at(0.0);
    let zero = vec![0.0; nq];
    let mut sim = GenericSimulation::new(model.clone(), 0.0, &zero, &zero, &inputs).unwrap();
    let mut stage = OutputStage::new(&model).unwrap();
    let mut ledger = EnergyLedger::new(&model).unwrap();
    let steps = (4.0 / dt).round() as usize;
    let mut samples = Vec::new();
    for n in 0..=steps {
        if n > 0 {
            inputs = inputs_at(n as f64 * dt);
            let report = sim.step(&inputs).unwrap();
            assert!(report.converged);
        }
        stage.evaluate(&model, &sim, &inputs).unwrap();
        samples.push(
            ledger
                .accept(
                    &model,
                    stage.data(),
                    sim.q(),
                    sim.qd(),
                    stage.qdd(),
                    &inputs,
                )
                .unwrap(),
        );
    }
    samples
}

fn max_abs(samples: &[EnergySample], f: impl Fn(&EnergySample) -> f64) -> f64 {
    samples.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
}

#[test]
fn steering_actuator_work_closes_the_balance_of_a_rheonomic_model() {
    // steered_knuckle: a chassis on a heave slide, a knuckle on a macro-joint steered by a
    // signal (table ratio), a wheel on it held to the ground by a damped point spring (so the
    // steering moves the spring's attachment: its force has a component along the steer), a
    // drive torque on the wheel; released from q = 0, it drops onto its springs. The actuator
    // works by tens of J; leaving it out would leave that in the residual. With it the
    // residual is the trapezoidal rule's energy error: O(dt²) (halving dt divides it by
    // about 4, which a missing power term would not do) and below 1e-3 of the actuator's work.
    let coarse = knuckle_run(1e-3);
    let fine = knuckle_run(5e-4);
    let actuators = max_abs(&fine, |s| s.work.actuators);
    let (r_coarse, r_fine) = (
        max_abs(&coarse, |s| s.residual),
        max_abs(&fine, |s| s.residual),
    );
    let last = fine.last().unwrap();
    println!(
        "steered_knuckle, 4 s of a 1.5 Hz steering sine: max |W_actuators| {actuators:.4e} J, W_inputs {:.4e} J, W_dampers {:.4e} J; max |residual| dt 1 ms {r_coarse:.3e} J, dt 0.5 ms {r_fine:.3e} J (ratio {:.2})",
        last.work.inputs,
        last.work.dampers,
        r_coarse / r_fine
    );
    assert!(
        actuators > 1.0,
        "the steering must work the model: {actuators}"
    );
    assert!(last.work.dampers < -100.0 && last.work.inputs.abs() > 0.1);
    assert!(
        r_fine < 1e-3 * actuators,
        "residual {r_fine:e} J against the actuator work {actuators:e} J"
    );
    assert!(
        (3.0..5.0).contains(&(r_coarse / r_fine)),
        "the residual is not the integrator's O(dt²)"
    );
}

/// The truck's sine sweep (80 km/h, 20° at the wheel, 0.1 → 1.5 Hz over `sweep` s) with
/// the energy ledger, generic solver, Newton to `tolerance` (`None`: the model's 1e-9 in at
/// most 4 iterations).
fn truck_sweep(sweep: f64, tolerance: Option<f64>) -> maneuver::ManeuverRun {
    let mut model = model("truck");
    if let Some(tolerance) = tolerance {
        model.integrator.tolerance = tolerance;
        model.integrator.max_iterations = 30;
    }
    let sweep = Maneuver::SineSweep(
        SineSweep::new(80.0 / 3.6, 20f64.to_radians(), 0.1, 1.5, sweep).unwrap(),
    );
    maneuver::run_streaming_with(
        &model,
        &sweep,
        &RunOptions {
            energy: true,
            ..RunOptions::default()
        },
        |t, q, qd, inputs| {
            GenericSimulation::new(model.clone(), t, q, qd, inputs)
                .map(|s| Box::new(s) as Box<dyn Dynamics>)
        },
        &mut sink::Discard,
    )
    .unwrap()
}

#[test]
fn truck_sine_sweep_energy_balance_is_bounded_without_drift() {
    // Every channel works: the drive torque feeds the tyres' slip losses and the aero drag,
    // the steering actuators and the dampers exchange energy with the body motion. The
    // residual is the step's own error (the Newton tolerance's, see below): bounded by 1e-7 of the largest work term (the
    // drive's 5e5 J) and, over the sweep, drifting no faster than 1e-3 J/s (measured: max
    // 1.6e-3 J, 3e-9 of it; slope about −1e-4 J/s).
    let run = truck_sweep(20.0, None);
    let e = run.energy.expect("energy asked for");
    let col = |name: &str| run.column(name).unwrap().to_vec();
    let (t, residual) = (col("t"), col("energy_residual"));
    // The sweep's last sample jumps to 0 (`SineSweep::steering` is 0 from the end on, the
    // run ends there): a step change of the prescribed steer within one step, whose energy
    // (0.45 J here) no quadrature of the actuator's power can see. The balance is judged on
    // the smooth part, every row but the last.
    let (t, residual) = (&t[..t.len() - 1], &residual[..residual.len() - 1]);
    let max_residual = residual.iter().fold(0.0_f64, |m, r| m.max(r.abs()));
    let largest = [e.dampers, e.tyres, e.aero, e.inputs, e.actuators]
        .iter()
        .fold(0.0_f64, |m, w| m.max(w.abs()));
    // drift: the least-squares slope of the residual over the run
    let n = t.len() as f64;
    let (mt, mr) = (t.iter().sum::<f64>() / n, residual.iter().sum::<f64>() / n);
    let slope = t
        .iter()
        .zip(residual)
        .map(|(t, r)| (t - mt) * (r - mr))
        .sum::<f64>()
        / t.iter().map(|t| (t - mt) * (t - mt)).sum::<f64>();
    println!(
        "truck sine sweep 22 s (generic): W_dampers {:.4e} W_tyres {:.4e} W_aero {:.4e} W_inputs {:.4e} W_actuators {:.4e} J; E − E0 {:.4e} J; residual at the end {:.3e} J, max |residual| before the last step {max_residual:.3e} J ({:.2e} of the largest work); drift {slope:.3e} J/s",
        e.dampers,
        e.tyres,
        e.aero,
        e.inputs,
        e.actuators,
        e.kinetic + e.potential - e.initial,
        e.residual,
        max_residual / largest
    );
    assert!(
        e.inputs > 1e4,
        "the drive torque works against the road load"
    );
    assert!(e.tyres < 0.0 && e.aero < 0.0 && e.dampers < 0.0);
    assert!(
        e.actuators.abs() > 1.0,
        "the steering works: {}",
        e.actuators
    );
    assert!(max_residual < 1e-7 * largest, "residual {max_residual:e} J");
    assert!(slope.abs() < 1e-3, "residual drifts at {slope:e} J/s");
}

/// The least-squares slope (J/s) of the residual over a run's rows but the last (the sweep's
/// last sample drops the steering to 0 in one step), and its largest |value| there.
fn residual_drift(run: &maneuver::ManeuverRun) -> (f64, f64) {
    let t = run.column("t").unwrap();
    let r = run.column("energy_residual").unwrap();
    let (t, r) = (&t[..t.len() - 1], &r[..r.len() - 1]);
    let n = t.len() as f64;
    let (mt, mr) = (t.iter().sum::<f64>() / n, r.iter().sum::<f64>() / n);
    let slope = t
        .iter()
        .zip(r)
        .map(|(t, r)| (t - mt) * (r - mr))
        .sum::<f64>()
        / t.iter().map(|t| (t - mt) * (t - mt)).sum::<f64>();
    (slope, r.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
}

#[test]
fn truck_residual_drift_is_the_newton_tolerance() {
    // What sets the truck's residual: not the trapezoidal rule's O(dt²) energy error (halving
    // dt changes the 12 s drift by a factor 1.2 only, measured) but the Newton tolerance: the
    // step is accepted when the correction is below 1e-9, and what is left of it does work
    // no force did. Newton to 1e-12 cuts the drift by more than 5 (measured: −1.4e-4 J/s at
    // 1e-9, −9.6e-6 J/s at 1e-12).
    let (default, default_max) = residual_drift(&truck_sweep(10.0, None));
    let (tight, tight_max) = residual_drift(&truck_sweep(10.0, Some(1e-12)));
    println!(
        "truck sine sweep 12 s: residual drift, Newton 1e-9: {default:.3e} J/s (max |residual| {default_max:.3e} J); Newton 1e-12: {tight:.3e} J/s ({tight_max:.3e} J)"
    );
    assert!(
        tight.abs() < 0.2 * default.abs(),
        "{tight:e} vs {default:e}"
    );
    assert!(default_max < 1e-2);
}
