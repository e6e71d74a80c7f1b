//! Whole 10 s input programmes (DESIGN §8: "trajectories over a 10 s maneuver to 1e-9") on
//! the steered knuckle, generated against generic: a step steer (steering-wheel ramp to
//! 2 rad in 0.2 s at t = 1 s) and a sine sweep (±1.5 rad, 0.2 → 2 Hz), with a drive torque.
//! The vehicle-level maneuvers on the truck follow with its tyres.

use vdyn_formulation::{step, Data, InputSample, State};
use vdyn_generated::steered_knuckle as g;

/// Max relative error of (q, q̇) and, separately, of q̈ (q̈ = 4/dt² q + …: Newton's 1e-9
/// tolerance on Δq allows it 4/dt² times more).
fn run(program: impl Fn(f64) -> [InputSample; g::NI]) -> (f64, f64) {
    let path = format!(
        "{}/../models/steered_knuckle.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let model = vdyn_gen::load_model(std::path::Path::new(&path)).expect("model");
    let mut data = Data::new(&model).expect("data");
    let (q0, qd0) = ([0.0, 0.02, 0.0], [0.0, 0.0, 5.0]);
    let mut generic =
        State::initial(&model, &mut data, 0.0, &q0, &qd0, &program(0.0)).expect("generic");
    let mut generated = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        q0,
        qd0,
        &program(0.0),
    )
    .expect("generated");
    let mut worst = 0.0_f64;
    let mut worst_acceleration = 0.0_f64;
    for _ in 0..10_000 {
        let inputs = program(generic.t + g::DT);
        step(&model, &mut data, &mut generic, &inputs).expect("generic step");
        generated.step(&inputs).expect("generated step");
        for k in 0..g::NQ {
            for (a, b) in [
                (generated.state.q[k], generic.q[k]),
                (generated.state.qd[k], generic.qd[k]),
            ] {
                worst = worst.max((a - b).abs() / (1.0 + b.abs()));
            }
            let (a, b) = (generated.state.qdd[k], generic.qdd[k]);
            worst_acceleration = worst_acceleration.max((a - b).abs() / (1.0 + b.abs()));
        }
    }
    assert!((generic.t - 10.0).abs() < 1e-9);
    (worst, worst_acceleration)
}

fn torque(t: f64) -> InputSample {
    InputSample {
        value: 20.0 * (0.5 * t).sin(),
        rate: 10.0 * (0.5 * t).cos(),
        accel: 0.0,
    }
}

#[test]
fn step_steer_10_s_generated_equals_generic() {
    let (worst, acc) = run(|t| {
        let (value, rate) = if t < 1.0 {
            (0.0, 0.0)
        } else if t < 1.2 {
            (10.0 * (t - 1.0), 10.0)
        } else {
            (2.0, 0.0)
        };
        [
            InputSample {
                value,
                rate,
                accel: 0.0,
            },
            torque(t),
        ]
    });
    eprintln!("step steer: max error q, q̇ {worst:.2e}, q̈ {acc:.2e}");
    assert!(worst <= 1e-9, "{worst:e}");
    assert!(acc <= 1e-6, "{acc:e}");
}

#[test]
fn sine_sweep_10_s_generated_equals_generic() {
    let (worst, acc) = run(|t| {
        // f(t) = 0.2 + 0.18 t Hz: phase 2π (0.2 t + 0.09 t²).
        let phase = 2.0 * std::f64::consts::PI * (0.2 * t + 0.09 * t * t);
        let omega = 2.0 * std::f64::consts::PI * (0.2 + 0.18 * t);
        let accel = -1.5 * omega * omega * phase.sin()
            + 1.5 * 2.0 * std::f64::consts::PI * 0.18 * phase.cos();
        [
            InputSample {
                value: 1.5 * phase.sin(),
                rate: 1.5 * omega * phase.cos(),
                accel,
            },
            torque(t),
        ]
    });
    eprintln!("sine sweep: max error q, q̇ {worst:.2e}, q̈ {acc:.2e}");
    assert!(worst <= 1e-9, "{worst:e}");
    assert!(acc <= 1e-6, "{acc:e}");
}
