//! Generated == generic through the maneuver driver (issue 4 item 4): the truck's generated
//! module (`vdyn_generated::truck`) and the generic solver run the same maneuvers (a 10 s
//! step steer, the CLI's default 60 s sine sweep) from the same settled state, at the model's
//! own integrator settings. Errors are `|generated − generic| / (1 + |generic|)`, the largest
//! over every row, per output channel.
//!
//! The outputs are computed from the reference model at each solver's accepted state
//! (`maneuver::OutputStage`), so the check compares the two solvers' trajectories `q, q̇` as
//! every channel (positions, speeds, accelerations from `M q̈ = Q`, tyre forces) sees them.
//!
//! One step from the same state the two solvers agree to rounding (measured ≤ 1.2e-17 rad/s
//! on q̇, equal Newton iteration counts), but the truck's trajectory amplifies rounding
//! differences: over the step steer the states drift apart to ~1e-10 relative, and the tyre
//! forces, stiff functions of those states (Fx ≈ Cκ (ωR − vx)/vx, Cκ ~ 2e5 N), to 6e-8 (step
//! steer) and 6.5e-7 (sweep) relative. That is the rounding floor of the problem, not a
//! difference of the two solvers: the generic solver against itself with every input value
//! perturbed by one part in 2⁵² at every step (a rounding-level difference injected as the
//! generated code's different operation order does) drifts as far. Each channel is checked
//! to `max(1e-9, 10 × that floor)`, and the kinematic and suspension channels to 1e-9 outright.

use std::path::PathBuf;

use vdyn_formulation::model::Model;
use vdyn_formulation::{Dynamics, GenericSimulation, InputSample, SolverError};
use vdyn_generated::truck;
use vdyn_maneuver::{self as maneuver, sine_sweep, Maneuver, ManeuverRun, SineSweep, StepSteer};

#[path = "support/perturbed.rs"]
mod perturbed;
use perturbed::Perturbed;

fn truck_model() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/truck.yaml");
    vdyn_gen::load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The generated truck with its default parameters and the integrator settings of `model`.
fn generated(
    model: &Model,
    t: f64,
    q: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
) -> Result<Box<dyn Dynamics>, SolverError> {
    let dimension = |what, found| SolverError::Dimension {
        what,
        expected: truck::NQ,
        found,
    };
    let q: [f64; truck::NQ] = q.try_into().map_err(|_| dimension("q", q.len()))?;
    let qd: [f64; truck::NQ] = qd.try_into().map_err(|_| dimension("qd", qd.len()))?;
    let inputs: &[InputSample; truck::NI] = inputs
        .try_into()
        .map_err(|_| dimension("inputs", inputs.len()))?;
    let mut settings = truck::Settings::default();
    settings.dt = model.integrator.dt;
    settings.max_iterations = model.integrator.max_iterations;
    settings.tolerance = model.integrator.tolerance;
    assert_eq!(settings.dt, truck::Settings::default().dt);
    let s = truck::Simulation::new(truck::Parameters::default(), settings, t, q, qd, inputs)?;
    Ok(Box::new(s))
}

/// The largest `|a − b| / (1 + |b|)` over every row, per channel, worst first.
fn differences(generated: &ManeuverRun, generic: &ManeuverRun) -> Vec<(String, f64)> {
    assert_eq!(generated.channels, generic.channels);
    assert_eq!(generated.steps, generic.steps);
    let mut worst: Vec<(String, f64)> = generated
        .channels
        .iter()
        .zip(generated.columns.iter().zip(&generic.columns))
        .map(|(c, (a, b))| {
            assert_eq!(a.len(), b.len(), "{}", c.name);
            let e = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
                .fold(0.0, f64::max);
            (c.name.clone(), e)
        })
        .collect();
    worst.sort_by(|a, b| b.1.total_cmp(&a.1));
    worst
}

/// Channels whose generated − generic error must be below 1e-9 whatever the floor: the
/// vehicle's position, attitude, speeds, steer angles and suspension travel.
const KINEMATIC: &[&str] = &[
    "t",
    "x",
    "yaw",
    "vx",
    "yaw_rate",
    "roll",
    "pitch",
    "sideslip",
    "steering_wheel_angle",
    "steer_fl",
    "steer_fr",
    "wheel_fl_speed",
    "wheel_fr_speed",
    "wheel_rl_speed",
    "wheel_rr_speed",
    "zbar_fl",
    "zbar_fr",
    "zbar_ra",
    "alpha_ra",
];

/// Steps whose Newton iteration count may differ between the solvers: a count flips where
/// ‖Δq‖∞ lands within rounding of the tolerance, which two solvers that round differently
/// cannot avoid on a long run; more than this fraction of steps would be a real difference.
const ITERATION_FLIPS: f64 = 1e-3;

/// Runs `m` on the generated and the generic solver of `model` (and on the perturbed generic
/// one for the rounding floor) and checks every channel.
fn check(name: &str, model: &Model, m: &Maneuver) {
    let generic = maneuver::run(model, m).unwrap_or_else(|e| panic!("generic {name}: {e}"));
    let fast = maneuver::run_with(model, m, |t, q, qd, inputs| {
        generated(model, t, q, qd, inputs)
    })
    .unwrap_or_else(|e| panic!("generated {name}: {e}"));
    let perturbed = maneuver::run_with(model, m, |t, q, qd, inputs| {
        let inner = GenericSimulation::new(model.clone(), t, q, qd, inputs)?;
        Ok(Box::new(Perturbed::new(inner)) as Box<dyn Dynamics>)
    })
    .unwrap_or_else(|e| panic!("perturbed generic {name}: {e}"));
    assert_eq!(fast.stop_reason, generic.stop_reason);
    assert_eq!(fast.unconverged_steps, 0);
    assert_eq!(generic.unconverged_steps, 0);
    let worst = differences(&fast, &generic);
    let floor: std::collections::HashMap<String, f64> =
        differences(&perturbed, &generic).into_iter().collect();
    let shown: Vec<String> = worst
        .iter()
        .map(|(c, e)| format!("{c} {e:.2e} (floor {:.2e})", floor[c]))
        .collect();
    println!(
        "{name}: {} steps, {} channels; |generated − generic|/(1 + |generic|) (generic against itself perturbed by 1 ulp): {}",
        generic.steps,
        worst.len(),
        shown.join(", ")
    );
    let (a, b) = (
        fast.column("newton_iterations").unwrap(),
        generic.column("newton_iterations").unwrap(),
    );
    let flips = a.iter().zip(b).filter(|(x, y)| x != y).count();
    assert!(
        flips as f64 <= ITERATION_FLIPS * a.len() as f64,
        "{name}: Newton iteration counts differ on {flips} of {} steps",
        a.len()
    );
    for (channel, e) in &worst {
        if channel == "newton_iterations" {
            continue; // checked above: counts, not values
        }
        let bound = if KINEMATIC.contains(&channel.as_str()) {
            1e-9
        } else {
            1e-9_f64.max(10.0 * floor[channel])
        };
        assert!(
            *e <= bound,
            "{name}: {channel} differs by {e:e} (bound {bound:e}, floor {:e})",
            floor[channel]
        );
    }
    // the run did something: the steering moved the truck off its line
    let yaw_rate = generic.column("yaw_rate").unwrap();
    assert!(yaw_rate.iter().fold(0.0_f64, |m, r| m.max(r.abs())) > 0.05);
}

/// 10 s ISO 7401 step steer: 80 km/h, 22° of steering-wheel angle at 400 deg/s.
fn step_steer() -> Maneuver {
    let mut s = StepSteer::new(80.0 / 3.6, 22f64.to_radians(), 400f64.to_radians()).unwrap();
    s.duration = 10.0;
    Maneuver::StepSteer(s)
}

#[test]
fn step_steer_generated_equals_generic() {
    check("step steer 80 km/h 22° 10 s", &truck_model(), &step_steer());
}

#[test]
fn sine_sweep_generated_equals_generic() {
    // The CLI's defaults: 0.1 → 4 Hz over 60 s after 1 s straight, 80 km/h, 20° amplitude.
    let s = SineSweep::new(
        80.0 / 3.6,
        20f64.to_radians(),
        sine_sweep::DEFAULT_F0,
        sine_sweep::DEFAULT_F1,
        sine_sweep::DEFAULT_SWEEP_DURATION,
    )
    .unwrap();
    check(
        "sine sweep 80 km/h 20° 0.1-4 Hz 60 s",
        &truck_model(),
        &Maneuver::SineSweep(s),
    );
}
