//! The tyre rig (models/tyre_rig.yaml: the truck's tyre with enveloping contact and slip
//! relaxation rolling over a 20 mm x 50 mm cleat at 40 km/h): generated == generic over 2 s
//! on every coordinate and rate (relative 1e-9, the maneuver tests' measure), on `M`, `Q`,
//! `K`, `C` through `Dynamics::evaluate` (the tyre forces: `Q` is gravity and the tyre) and
//! on the committed relaxation states (`Dynamics::relaxation_state`).

use vdyn_formulation::dynamics::{Dynamics, GenericSimulation};
use vdyn_formulation::InputSample;
use vdyn_generated::tyre_rig as g;

const SPEED: f64 = 40.0 / 3.6;
/// Loaded radius at q = 0 (the model file).
const LOADED_RADIUS: f64 = 0.3361;

fn load() -> vdyn_formulation::model::Model {
    let path = format!("{}/../models/tyre_rig.yaml", env!("CARGO_MANIFEST_DIR"));
    vdyn_gen::load_model(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// `|a − b| / (1 + |b|)`, the largest over the entries.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
        .fold(0.0, f64::max)
}

/// M, Q, K, C of the last evaluation, row-major, concatenated.
fn matrices(d: &dyn Dynamics) -> (Vec<f64>, Vec<f64>) {
    let n = d.nq();
    let (mut m, mut q, mut k, mut c) = (
        vec![0.0; n * n],
        vec![0.0; n],
        vec![0.0; n * n],
        vec![0.0; n * n],
    );
    d.matrices(&mut m, &mut q, &mut k, &mut c).expect("buffers");
    m.extend(k);
    m.extend(c);
    (q, m)
}

#[test]
fn tyre_rig_over_a_cleat_generated_equals_generic() {
    let model = load();
    let dt = model.integrator.dt;
    let inputs: [InputSample; g::NI] = [];
    let q0 = [0.0; g::NQ];
    let qd0 = [SPEED, 0.0, SPEED / LOADED_RADIUS];
    let mut generic = GenericSimulation::new(model, 0.0, &q0, &qd0, &inputs).expect("generic");
    let mut generated = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        q0,
        qd0,
        &inputs,
    )
    .expect("generated");
    let (mut state_error, mut force_error, mut tangent_error, mut relaxation_error) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let (mut iterations, mut peak_force, mut evaluations) = (0, 0.0_f64, 0);
    let steps = (2.0 / dt).round() as usize;
    for n in 1..=steps {
        let a = generic.step(&inputs).expect("generic step");
        let b = Dynamics::step(&mut generated, &inputs).expect("generated step");
        assert_eq!(a.converged, b.converged, "step {n}");
        iterations += b.iterations;
        for (x, y) in [(generated.q(), generic.q()), (generated.qd(), generic.qd())] {
            state_error = state_error.max(relative(x, y));
        }
        let (r, s) = (
            generic.relaxation_state(0).expect("generic states"),
            generated.relaxation_state(0).expect("generated states"),
        );
        relaxation_error = relaxation_error.max(relative(
            &[s.u, s.v, s.u_rate, s.v_rate],
            &[r.u, r.v, r.u_rate, r.v_rate],
        ));
        // the tyre forces at the accepted state, every 10 ms and across the cleat every step
        // (the evaluation refreshes the committed rates on both sides alike)
        let x = generic.q()[g::coordinate::X];
        if n % 10 == 0 || (1.6..2.5).contains(&x) {
            generic.evaluate(&inputs).expect("generic evaluate");
            generated.evaluate(&inputs).expect("generated evaluate");
            let ((qa, ta), (qb, tb)) = (matrices(&generic), matrices(&generated));
            force_error = force_error.max(relative(&qb, &qa));
            tangent_error = tangent_error.max(relative(&tb, &ta));
            peak_force = peak_force.max(generic.data.tyres[0].output.fz);
            evaluations += 1;
        }
    }
    // the corner and the wheel rest on the tyre (the carriage runs on its slide)
    let static_load = 420.0 * 9.81;
    eprintln!(
        "tyre_rig: {steps} steps, {iterations} Newton iterations, x = {:.3} m; max relative \
         error q, q̇ {state_error:.2e}, relaxation states {relaxation_error:.2e}, \
         M/K/C {tangent_error:.2e}, Q {force_error:.2e} ({evaluations} evaluations); peak Fz \
         {peak_force:.0} N",
        generic.q()[g::coordinate::X]
    );
    assert!(state_error <= 1e-9, "q, q̇ error {state_error:e}");
    assert!(
        relaxation_error <= 1e-9,
        "relaxation error {relaxation_error:e}"
    );
    assert!(force_error <= 1e-9, "Q error {force_error:e}");
    assert!(tangent_error <= 1e-9, "M, K, C error {tangent_error:e}");
    assert!((generated.time() - generic.time()).abs() < 1e-12);
    // the run is what it claims: across the cleat at about 40 km/h, the cleat felt
    assert!(generic.q()[g::coordinate::X] > 20.0);
    assert!(
        peak_force > 1.3 * static_load,
        "the cleat must be felt: {peak_force} N"
    );
}

/// `Simulation::set_road` (a road is data): the generated rig moved onto a flat road with a
/// low-friction strip runs as the generic rig built on that road.
#[test]
fn set_road_swaps_the_road_without_regeneration() {
    use vdyn_formulation::road::{build, FrictionRegion, RoadConfig};
    let mut road = RoadConfig::flat(1.0);
    if let RoadConfig::Flat { regions, .. } = &mut road {
        regions.push(FrictionRegion::x_interval(0.3, 1.0, 0.2));
    }
    let mut model = load();
    model.road = road.clone();
    let inputs: [InputSample; g::NI] = [];
    // braking slip so that the friction strip matters
    let (q0, qd0) = ([0.0; g::NQ], [SPEED, 0.0, 0.9 * SPEED / LOADED_RADIUS]);
    let mut generic = GenericSimulation::new(model, 0.0, &q0, &qd0, &inputs).expect("generic");
    let mut generated = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        q0,
        qd0,
        &inputs,
    )
    .expect("generated");
    generated.set_road(vdyn_formulation::data::RoadSurface(std::sync::Arc::from(
        build(&road).expect("road"),
    )));
    // the initial q̈ came from the cleat road, flat at x = 0 with μ = 1 as the new one there
    // (to round-off: the two surfaces compute the same height differently)
    assert!(relative(generic.qdd(), generated.qdd()) < 1e-12);
    let mut worst = 0.0_f64;
    for _ in 0..150 {
        generic.step(&inputs).expect("generic step");
        Dynamics::step(&mut generated, &inputs).expect("generated step");
        worst = worst.max(relative(generated.q(), generic.q()));
        worst = worst.max(relative(generated.qd(), generic.qd()));
    }
    eprintln!("set_road: 150 steps over a μ = 0.2 strip, max relative error {worst:.2e}");
    assert!(worst <= 1e-9, "{worst:e}");
    // the strip was felt: the spin rate recovered differently from the μ = 1 road
    let mut reference = GenericSimulation::new(load(), 0.0, &q0, &qd0, &inputs).expect("generic");
    for _ in 0..150 {
        reference.step(&inputs).expect("step");
    }
    assert!((reference.qd()[2] - generic.qd()[2]).abs() > 1e-3);
}

/// Step recovery with slip relaxation: the rig over the cleat with a tight iteration bound
/// (the full steps across the cleat fail, their substeps converge) steps alike generated and
/// generic: the same substeps per step, q, q̇ and the committed relaxation states to 1e-9.
#[test]
fn recovered_steps_over_the_cleat_generated_equals_generic() {
    const MAX_ITERATIONS: usize = 2;
    let mut model = load();
    model.integrator.max_iterations = MAX_ITERATIONS;
    let dt = model.integrator.dt;
    let inputs: [InputSample; g::NI] = [];
    let q0 = [0.0; g::NQ];
    let qd0 = [SPEED, 0.0, SPEED / LOADED_RADIUS];
    let mut generic = GenericSimulation::new(model, 0.0, &q0, &qd0, &inputs).expect("generic");
    let mut settings = g::Settings::default();
    settings.max_iterations = MAX_ITERATIONS;
    let mut generated =
        g::Simulation::new(g::Parameters::default(), settings, 0.0, q0, qd0, &inputs)
            .expect("generated");
    let (mut state_error, mut relaxation_error, mut recovered) = (0.0_f64, 0.0_f64, 0);
    for n in 1..=(2.0 / dt).round() as usize {
        let a = generic.step(&inputs).expect("generic step");
        let b = Dynamics::step(&mut generated, &inputs).expect("generated step");
        assert_eq!(
            (a.converged, a.substeps),
            (b.converged, b.substeps),
            "step {n}"
        );
        recovered += usize::from(b.recovered());
        for (x, y) in [(generated.q(), generic.q()), (generated.qd(), generic.qd())] {
            state_error = state_error.max(relative(x, y));
        }
        let (r, s) = (
            generic.relaxation_state(0).expect("generic states"),
            generated.relaxation_state(0).expect("generated states"),
        );
        relaxation_error = relaxation_error.max(relative(
            &[s.u, s.v, s.u_rate, s.v_rate],
            &[r.u, r.v, r.u_rate, r.v_rate],
        ));
    }
    eprintln!(
        "tyre_rig, {MAX_ITERATIONS} iterations: {recovered} steps recovered; max relative error \
         q, q̇ {state_error:.2e}, relaxation states {relaxation_error:.2e}"
    );
    assert!(recovered > 0, "no step needed substeps");
    assert!(state_error <= 1e-9, "q, q̇ error {state_error:e}");
    assert!(
        relaxation_error <= 1e-9,
        "relaxation error {relaxation_error:e}"
    );
}
