//! An hour of driving with the energy balance closed (issue 11 item 7): the truck on the
//! generated solver, settled at 80 km/h, a steering sine sweep (20° at the wheel, 0.1 →
//! 1.5 Hz over 60 s) repeated for 3600 s with speed held by the maneuvers' PI drive-torque
//! controller. The energy ledger (`vdyn_formulation::energy`, DESIGN §3) runs on the reference
//! model at every accepted state; the residual `E − E0 − W` (W: dampers, tyres, aero, drive
//! torque, steering actuators) must stay within what the integrator's error and the
//! round-off of positions far from the origin explain (the bounds at the end of the test).
//!
//! Run in release: `cargo test --release --test energy_balance -- --nocapture` (prints the
//! ledger, the residual's bounds and its drift; about 4.3 minutes of CPU on this 2-core
//! machine, 12 to 14 minutes of wall time when it is shared with other builds).
//!
//! The loop is written here rather than run through `vdyn sim`: a 3.6-million-row run of
//! the maneuver driver keeps every row in memory (gigabytes) and the sine sweep of the
//! library ends with its steering dropping to 0 in one step; here each sweep fades out over
//! its last 2 s, so the steering is C² over the hour and every change of the prescribed motion
//! is a smooth one the ledger's quadrature sees.

use std::path::PathBuf;

use vdyn_formulation::data::Data;
use vdyn_formulation::energy::EnergyLedger;
use vdyn_formulation::model::Model;
use vdyn_formulation::outputs::OutputStage;
use vdyn_formulation::InputSample;
use vdyn_maneuver::{settle_at_speed, SineSweep, SpeedController, Vehicle};

fn truck() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/truck.yaml");
    vdyn_model::load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `(w, w', w'')` of the quintic smoothstep `6x⁵ − 15x⁴ + 10x³` on [0, 1] (C²).
fn smoothstep(x: f64) -> (f64, f64, f64) {
    if x <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if x >= 1.0 {
        (1.0, 0.0, 0.0)
    } else {
        (
            x * x * x * (10.0 + x * (-15.0 + 6.0 * x)),
            30.0 * x * x * (1.0 - x) * (1.0 - x),
            60.0 * x * (1.0 - x) * (1.0 - 2.0 * x),
        )
    }
}

/// The repeated sweep at `t`: each period is the library's sweep (its run-in and fade-in)
/// faded out over its last `FADE_OUT` s, so the steering and its rate reach 0 smoothly.
fn steering(sweep: &SineSweep, t: f64) -> InputSample {
    const FADE_OUT: f64 = 2.0;
    let period = sweep.duration();
    let tau = t % period;
    let s = sweep.steering(tau);
    let (w, dw, ddw) = smoothstep((period - tau) / FADE_OUT);
    let (dw, ddw) = (-dw / FADE_OUT, ddw / (FADE_OUT * FADE_OUT));
    InputSample {
        value: w * s.value,
        rate: dw * s.value + w * s.rate,
        accel: ddw * s.value + 2.0 * dw * s.rate + w * s.accel,
    }
}

#[test]
fn an_hour_of_sine_sweeps_keeps_the_energy_balance() {
    let model = truck();
    let vehicle = Vehicle::from_model(&model).unwrap();
    let speed = 80.0 / 3.6;
    let sweep = SineSweep::new(speed, 20f64.to_radians(), 0.1, 1.5, 60.0).unwrap();
    let steer = vehicle.require_steering("sine-sweep").unwrap();
    let mut data = Data::new(&model).unwrap();
    let mut inputs = vec![InputSample::default(); model.inputs.len()];
    let initial = settle_at_speed(&model, &mut data, &vehicle, speed, &inputs).unwrap();
    let radius = initial.rolling_radius[vehicle.driven_wheels[0]];
    let mut controller = SpeedController::new(speed, vehicle.mass, radius, 9.81, 0.0);
    let mut solver = vdyn_generated::simulation(
        "truck",
        0.0,
        initial.q.as_slice(),
        initial.qd.as_slice(),
        &inputs,
    )
    .expect("a generated truck")
    .unwrap();
    let mut stage = OutputStage::new(&model).unwrap();
    let mut ledger = EnergyLedger::new(&model).unwrap();
    let cog = initial.cog_in_chassis;

    let dt = model.integrator.dt;
    let duration = 3600.0;
    let steps = (duration / dt).round() as usize;
    // Per minute: the residual at its end and the largest |residual| in it.
    let mut minutes: Vec<(f64, f64)> = Vec::new();
    let mut minute_max = 0.0_f64;
    let mut recovered = 0usize;
    // Σ_n (m |v| δv_n)²: the round-off of the trapezoidal velocity update at the chassis'
    // distance from the origin (see the bound below).
    let [cx, cy, ..] = vehicle.chassis_coordinates;
    let mut roundoff_squares = 0.0_f64;
    let mut at_10_min = (0.0_f64, 0.0_f64);
    let wall = std::time::Instant::now();
    stage.evaluate(&model, solver.as_ref(), &inputs).unwrap();
    let (q, qd) = stage.state();
    ledger
        .accept(&model, stage.data(), q, qd, stage.qdd(), &inputs)
        .unwrap();
    let e0 = ledger.initial_energy().unwrap();
    for n in 1..=steps {
        let t = n as f64 * dt;
        let vx = stage.motion(&model, &vehicle, &cog).velocity.x;
        let torque = controller.torque(vx, dt) / vehicle.drive_inputs.len() as f64;
        for &i in &vehicle.drive_inputs {
            inputs[i] = InputSample::constant(torque);
        }
        inputs[steer] = steering(&sweep, t);
        let report = solver
            .step(&inputs)
            .unwrap_or_else(|e| panic!("t = {t}: {e}"));
        assert!(report.converged, "t = {t}: {report:?}");
        recovered += usize::from(report.recovered());
        stage.evaluate(&model, solver.as_ref(), &inputs).unwrap();
        let (q, qd) = stage.state();
        let sample = ledger
            .accept(&model, stage.data(), q, qd, stage.qdd(), &inputs)
            .unwrap();
        minute_max = minute_max.max(sample.residual.abs());
        let (q, qd) = stage.state();
        let (distance, speed) = (q[cx].hypot(q[cy]), qd[cx].hypot(qd[cy]));
        let dv = 2.0 * f64::EPSILON * distance / dt;
        roundoff_squares += (vehicle.mass * speed * dv).powi(2);
        if n == 600_000 {
            at_10_min = (ledger.max_abs_residual(), sample.work.inputs);
        }
        if n % 60_000 == 0 {
            minutes.push((sample.residual, minute_max));
            minute_max = 0.0;
        }
    }
    let last = ledger.last();
    let w = last.work;
    let largest = [w.dampers, w.tyres, w.aero, w.inputs, w.actuators]
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    // Drift: the least-squares slope of the per-minute residual over the hour.
    let n = minutes.len() as f64;
    let tm: Vec<f64> = (1..=minutes.len()).map(|k| 60.0 * k as f64).collect();
    let (mt, mr) = (
        tm.iter().sum::<f64>() / n,
        minutes.iter().map(|m| m.0).sum::<f64>() / n,
    );
    let slope = tm
        .iter()
        .zip(&minutes)
        .map(|(t, m)| (t - mt) * (m.0 - mr))
        .sum::<f64>()
        / tm.iter().map(|t| (t - mt) * (t - mt)).sum::<f64>();
    let first10 = minutes[..10].iter().map(|m| m.1).fold(0.0, f64::max);
    let last10 = minutes[50..].iter().map(|m| m.1).fold(0.0, f64::max);
    println!(
        "truck, 3600 s of repeated sine sweeps (generated solver, {:.0} s wall, {recovered} recovered steps): E0 {e0:.6e} J, E − E0 {:.4e} J; W_dampers {:.4e} W_tyres {:.4e} W_aero {:.4e} W_inputs {:.4e} W_actuators {:.4e} J; residual at 1 h {:.3e} J, max |residual| {:.3e} J ({:.2e} of the largest work), first 10 min {first10:.3e} J, last 10 min {last10:.3e} J, drift {slope:.3e} J/s",
        wall.elapsed().as_secs_f64(),
        last.energy() - e0,
        w.dampers,
        w.tyres,
        w.aero,
        w.inputs,
        w.actuators,
        last.residual,
        ledger.max_abs_residual(),
        ledger.max_abs_residual() / largest
    );
    // Every channel works over the hour.
    assert!(w.inputs > 1e7 && w.tyres < 0.0 && w.aero < 0.0 && w.dampers < 0.0);
    assert!(w.actuators.abs() > 1.0);
    // Two bounds, from two sources of error. (1) The step: while the truck is near the
    // origin the residual is set by the Newton tolerance (vdyn-maneuver/tests/energy.rs:
    // 3.4e-9 of the largest work over the 22 s sweep, a drift of 1.4e-4 J/s that Newton to
    // 1e-12 cuts 15-fold); over the first 10 minutes it must stay below 1e-7 of
    // the drive's work (measured 0.14 J of 1.5e7 J). (2) Round-off at a distance: the
    // trapezoidal update `q̇ = 2/dt (q_{n+1} − q_n) − q̇_n` of the chassis position `x` loses
    // `ulp(x)`: at `x` metres from the origin each step's velocity carries
    // `δv ≈ 2 ε x / dt` (3.5e-8 m/s at 80 km), an energy `m v δv` the forces did not do; summed
    // as a random walk over the hour `√Σ (m v δv)²` (2.8 J) and, with the correlation of the
    // roundings of a steadily growing `x`, measured at 10.5 J (3.7 times it). The hour's
    // residual must stay below 10 times the random walk: 28 J, far below every work
    // term (the steering actuators' 550 J, the dampers' 6e4 J), so a missing power term or a
    // potential left out would still fail it.
    let random_walk = roundoff_squares.sqrt();
    println!(
        "round-off random walk {random_walk:.3e} J; first 10 min: max |residual| {:.3e} J of W_inputs {:.3e} J",
        at_10_min.0, at_10_min.1
    );
    assert!(
        at_10_min.0 < 1e-7 * at_10_min.1,
        "first 10 min: max |residual| {:e} J",
        at_10_min.0
    );
    assert!(
        ledger.max_abs_residual() < 10.0 * random_walk,
        "max |residual| {:e} J against the round-off random walk {random_walk:e} J",
        ledger.max_abs_residual()
    );
    assert!(10.0 * random_walk < 0.1 * w.actuators.abs());
}

#[test]
fn vdyn_sim_energy_writes_the_ledger_channels_and_metrics() {
    // `vdyn sim … --energy` on the generic solver: the eight ledger channels after the
    // vehicle's, the final ledger in the metrics, its residual small against the work (the
    // sweep's last sample, where the library's sweep drops its steering to 0, excepted: the
    // largest |residual| before it is the check).
    let dir = std::env::temp_dir().join(format!("vdyn-energy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, json) = (dir.join("run.csv"), dir.join("run.json"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args([
            "sim",
            "models/truck.yaml",
            "sine-sweep",
            "--speed",
            "80",
            "--amplitude",
            "20",
            "--duration",
            "8",
            "--f0",
            "1",
            "--f1",
            "3",
            "--solver",
            "generic",
            "--energy",
            "-o",
            csv.to_str().unwrap(),
            "--metrics",
            json.to_str().unwrap(),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let names = [
        "E_kin [J]",
        "E_pot [J]",
        "W_dampers [J]",
        "W_tyres [J]",
        "W_aero [J]",
        "W_inputs [J]",
        "W_actuators [J]",
        "energy_residual [J]",
    ];
    assert_eq!(&header[header.len() - 8..], names.as_slice());
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let residual = header.len() - 1;
    let before_last = rows[..rows.len() - 1]
        .iter()
        .map(|r| r[residual].abs())
        .fold(0.0, f64::max);
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let energy = &metrics["energy"];
    let w_inputs = energy["W_inputs"].as_f64().unwrap();
    assert!(w_inputs > 1e4, "{energy}");
    assert_eq!(
        energy["residual"].as_f64().unwrap(),
        rows.last().unwrap()[residual]
    );
    assert!(energy["max_abs_residual"].as_f64().unwrap() >= before_last);
    assert!(before_last < 1e-7 * w_inputs, "residual {before_last:e} J");
}
