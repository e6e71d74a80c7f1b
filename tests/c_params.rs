//! The generated C's run-time parameter set (`<m>_params_from_values`, DESIGN §5 structure
//! versus numbers): from the model file's own values (`Plan::parameter_values`) it computes
//! what `<m>_default_params` gives bit for bit; from a model changed in numbers only (a spring
//! rate, a `.tir` number, a table) the C steps as the generic solver runs the changed model
//! (relative 1e-9 over every coordinate and rate); a wrong length or a non-zero folded entry
//! is refused with its code.

include!(concat!(env!("OUT_DIR"), "/c_models.rs"));

use std::path::PathBuf;

use vdyn_formulation::model::{ForceKind, Law, Model};
use vdyn_formulation::{Dynamics, GenericSimulation};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model_file(module: &str) -> Model {
    vdyn_gen::load_model(&root().join(format!("models/{module}.yaml"))).expect("model")
}

fn c(module: &str) -> Box<dyn CModel> {
    model(module).unwrap_or_else(|| panic!("no C model `{module}`"))
}

/// C evaluations at a few states and 200 steps, every number as bits.
fn fingerprint_run(c: &mut dyn CModel, nq: usize, ni: usize) -> Vec<u64> {
    let inputs = vec![InputSample::constant(0.0); ni];
    let mut bits = Vec::new();
    for k in 0..3 {
        let q: Vec<f64> = (0..nq).map(|i| 0.01 * (i + k) as f64).collect();
        let qd: Vec<f64> = (0..nq).map(|i| 0.1 * (i as f64 - k as f64)).collect();
        let (m, f, s, d) = c.evaluate(&q, &qd, &inputs);
        bits.extend(m.iter().chain(&f).chain(&s).chain(&d).map(|x| x.to_bits()));
    }
    let (q0, qd0): (Vec<f64>, Vec<f64>) =
        ((0..nq).map(|i| 0.001 * i as f64).collect(), vec![0.0; nq]);
    c.set_state(0.0, &q0, &qd0, &vec![0.0; nq]);
    for _ in 0..200 {
        let status = c.step(&inputs);
        bits.push(status.code as u64);
        bits.extend(c.q().iter().chain(c.qd()).map(|x| x.to_bits()));
    }
    bits
}

#[test]
fn params_from_the_model_files_values_equal_the_defaults_bit_for_bit() {
    for module in MODELS {
        let m = model_file(module);
        let plan = vdyn_gen::codegen::lowered(&m).expect("plan");
        assert_eq!(
            structure_fingerprint(module),
            Some(plan.structure_fingerprint()),
            "{module}"
        );
        let (nq, ni) = (m.nq(), m.inputs.len());
        let mut defaults = c(module);
        let mut from_values = c(module);
        let values = plan.parameter_values();
        assert_eq!(from_values.set_values(&values[1..]), 1, "{module}: length");
        assert_eq!(from_values.set_values(&values), 0, "{module}");
        assert_eq!(
            fingerprint_run(from_values.as_mut(), nq, ni),
            fingerprint_run(defaults.as_mut(), nq, ni),
            "{module}"
        );
        if let Some(k) = plan.folded_values().first() {
            let mut folded = values.clone();
            folded[*k] = 0.5;
            assert_eq!(from_values.set_values(&folded), 2, "{module}: folded entry");
        }
    }
}

/// The C run from `m`'s values against the generic solver on `m`: the largest relative
/// difference of a coordinate or rate over `steps` steps.
fn c_against_generic(module: &str, m: &Model, q0: &[f64], qd0: &[f64], steps: usize) -> f64 {
    let plan = vdyn_gen::codegen::lowered(m).expect("plan");
    assert_eq!(
        structure_fingerprint(module),
        Some(plan.structure_fingerprint())
    );
    let inputs = vec![InputSample::constant(0.0); m.inputs.len()];
    let mut generic = GenericSimulation::new(m.clone(), 0.0, q0, qd0, &inputs).expect("generic");
    let mut c = c(module);
    assert_eq!(c.set_values(&plan.parameter_values()), 0);
    c.set_state(0.0, q0, qd0, generic.qdd());
    let mut worst = 0.0_f64;
    for n in 0..steps {
        generic.step(&inputs).expect("generic step");
        let status = c.step(&inputs);
        assert!(status.code <= 1, "{module}: C step {n}: {status:?}");
        for (a, b) in [(c.q(), generic.q()), (c.qd(), generic.qd())] {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).abs() / (1.0 + y.abs()));
            }
        }
    }
    worst
}

#[test]
fn a_changed_spring_rate_set_through_values_steps_as_the_generic_solver() {
    let mut m = model_file("quarter_car");
    for f in &mut m.forces {
        if let ForceKind::CoordinateSpring {
            law: Law::Linear { slope, .. },
            ..
        } = &mut f.kind
        {
            *slope *= 1.5;
        }
    }
    let worst = c_against_generic("quarter_car", &m, &[0.02, -0.01], &[0.0, 0.3], 1000);
    eprintln!("quarter_car, spring rate x1.5: C vs generic {worst:.2e}");
    assert!(worst <= 1e-9, "C vs generic: {worst:e}");
}

#[test]
fn a_heavier_truck_set_through_values_steps_as_the_generic_solver() {
    // the chassis 10 % heavier and the front tyres' lateral friction changed: masses and
    // Magic Formula numbers through the values
    let mut m = model_file("truck");
    let vehicle = vdyn_formulation::vehicle::Vehicle::from_model(&m).expect("a vehicle");
    m.bodies[vehicle.chassis].mass *= 1.1;
    let dir = std::env::temp_dir().join(format!("vdyn-c-params-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let mut changed_files = 0;
    for f in &mut m.forces {
        if let ForceKind::Tyre(t) = &mut f.kind {
            let text = std::fs::read_to_string(&t.tir).expect("tir");
            let changed = text.replace(
                "PDY1                     =    1.0085",
                "PDY1                     =    0.95",
            );
            assert_ne!(changed, text, "{}: PDY1", t.tir.display());
            let path = dir.join(t.tir.file_name().expect("a file name"));
            std::fs::write(&path, changed).expect("tir");
            t.tir = path;
            changed_files += 1;
        }
    }
    assert!(changed_files > 0);
    let nq = m.nq();
    let (q0, mut qd0) = (vec![0.0; nq], vec![0.0; nq]);
    // rolling straight at 10 m/s from the design pose (not settled: the suspension moves)
    qd0[vehicle.chassis_coordinates[0]] = 10.0;
    for w in &vehicle.wheels {
        qd0[w.spin_coordinate] = 10.0 / 0.335;
    }
    let worst = c_against_generic("truck", &m, &q0, &qd0, 300);
    eprintln!("truck, heavier chassis, changed PDY1: C vs generic {worst:.2e}");
    assert!(worst <= 1e-9, "C vs generic: {worst:e}");
    let _ = std::fs::remove_dir_all(&dir);
}
