//! Compiled models on demand (vdyn-cache, DESIGN §5): `vdyn sim MODEL --solver generated` of a
//! model that vdyn-generated has no module for compiles the model's C into the cache, loads
//! it and steps it through `Dynamics`. It equals the generic solver as the checked-in
//! generated code does (tests/sim_solver.rs: 1e-9), a second run reuses the library (no
//! compile line), so does a run with a changed stiffness and mass (equal to the generic solver
//! with them; `--params` gives the same run), a changed structure (one more force element) is a new key, and the truck's
//! step-steer through the loaded C is bit for bit the checked-in generated Rust's.

use std::path::{Path, PathBuf};
use std::process::Command;

use vdyn_formulation::{Dynamics, InputSample};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(what: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-compiled-{what}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    dir
}

/// A model of the user's own, not in models/: an arm on a hinge with a bob on a slide.
const ARM: &str = "vdyn: 1
name: my_arm
gravity: [0, 0, -9.81]
bodies:
  - {name: arm, mass: 0.5, com: [0, 0, -0.25], inertia: [0.0105, 0.0105, 0.0001, 0, 0, 0]}
  - {name: bob, mass: 1.0, com: [0, 0, 0], inertia: [0.001, 0.001, 0.001, 0, 0, 0]}
joints:
  - {name: hinge, type: revolute, parent: ground, child: arm,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [theta]}
  - {name: slide, type: prismatic, parent: arm, child: bob,
     origin: [0, 0, -0.5], axis: [0, 0, -1], coordinates: [r]}
forces:
  - {name: slide_spring, type: coordinate_spring, coordinate: r, stiffness: 200.0}
  - {name: hinge_spring, type: coordinate_spring, coordinate: theta, stiffness: 5.0}
";

/// `vdyn sim MODEL free` for 1.5 s from theta = 0.3 rad, run in the model's folder (relative
/// paths in `extra` are from there): success, stderr.
fn sim(model: &Path, state: &Path, extra: &[&str], out: &Path) -> (bool, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .current_dir(model.parent().expect("folder"))
        .arg("sim")
        .arg(model)
        .args(["free", "--duration", "1.5", "--state"])
        .arg(state)
        .arg("-o")
        .arg(out)
        .args(extra)
        .output()
        .expect("vdyn runs");
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .expect("csv")
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect()
}

/// The largest relative difference of two CSVs of the same shape.
fn worst(a: &Path, b: &Path) -> f64 {
    let (ra, rb) = (rows(a), rows(b));
    assert_eq!(ra.len(), rb.len());
    assert_eq!(ra.len(), 1501);
    let mut worst = 0.0_f64;
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!(x.len(), y.len());
        for (u, v) in x.iter().zip(y) {
            worst = worst.max((u - v).abs() / (1.0 + v.abs()));
        }
    }
    worst
}

/// The compiled libraries in `cache` (one folder per key).
fn libraries(cache: &Path) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(cache)
        .expect("cache")
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.join("libmy_arm.so").exists())
        .collect();
    found.sort();
    found
}

#[test]
fn own_model_compiles_once_equals_generic_and_a_new_element_is_a_new_key() {
    let dir = scratch("own");
    let cache = dir.join("cache");
    let model = dir.join("my_arm.yaml");
    std::fs::write(&model, ARM).expect("model");
    let state = dir.join("state.json");
    std::fs::write(&state, r#"{"t": 0.0, "q": [0.3, 0.0], "qd": [0.0, 0.0]}"#).expect("state");
    // a cache folder relative to the working directory (the compiler runs elsewhere)
    let compiled = ["--solver", "generated", "--cache-dir", "cache"];

    let (ok, err) = sim(&model, &state, &compiled, &dir.join("first.csv"));
    assert!(ok, "{err}");
    assert!(err.contains("compiled my_arm into"), "{err}");
    assert!(err.contains("(generated solver)"), "{err}");
    assert_eq!(libraries(&cache).len(), 1);

    let (ok, err) = sim(
        &model,
        &state,
        &["--solver", "generic"],
        &dir.join("generic.csv"),
    );
    assert!(ok, "{err}");
    let w = worst(&dir.join("first.csv"), &dir.join("generic.csv"));
    assert!(w <= 1e-9, "compiled vs generic: {w:e}");

    // a hit: nothing compiled, the same numbers bit for bit
    let (ok, err) = sim(&model, &state, &compiled, &dir.join("second.csv"));
    assert!(ok, "{err}");
    assert!(!err.contains("compiled"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("first.csv")).unwrap(),
        std::fs::read_to_string(dir.join("second.csv")).unwrap()
    );
    assert_eq!(libraries(&cache).len(), 1);

    // a changed stiffness and mass (numbers, not structure: DESIGN §5): the same library,
    // nothing compiled, run with the new numbers, equal to the generic solver on them
    let stiffer = ARM
        .replace("stiffness: 200.0", "stiffness: 260.0")
        .replace("mass: 1.0", "mass: 1.3");
    assert_ne!(stiffer, ARM);
    std::fs::write(&model, &stiffer).expect("model");
    let (ok, err) = sim(&model, &state, &compiled, &dir.join("stiffer.csv"));
    assert!(ok, "{err}");
    assert!(
        !err.contains("compiled"),
        "a number needs no compile: {err}"
    );
    assert_eq!(libraries(&cache).len(), 1);
    let (ok, err) = sim(
        &model,
        &state,
        &["--solver", "generic"],
        &dir.join("stiffer_generic.csv"),
    );
    assert!(ok, "{err}");
    let w = worst(&dir.join("stiffer.csv"), &dir.join("stiffer_generic.csv"));
    assert!(w <= 1e-9, "compiled vs generic, changed numbers: {w:e}");
    // and the new numbers are the ones run
    assert!(worst(&dir.join("stiffer.csv"), &dir.join("first.csv")) > 1e-3);
    // the same numbers through --params on the original file: the same run
    std::fs::write(&model, ARM).expect("model");
    let params = dir.join("params.yaml");
    std::fs::write(
        &params,
        "slide_spring.stiffness: 260\nbodies.bob.mass: 1.3\n",
    )
    .expect("params");
    let mut with_params = compiled.to_vec();
    with_params.extend(["--params", "params.yaml"]);
    let (ok, err) = sim(&model, &state, &with_params, &dir.join("params.csv"));
    assert!(ok, "{err}");
    assert!(!err.contains("compiled"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("stiffer.csv")).unwrap(),
        std::fs::read_to_string(dir.join("params.csv")).unwrap()
    );

    // one more force element: another structure, another key, compiled again
    let extended = format!(
        "{ARM}  - {{name: hinge_damper, type: coordinate_damper, coordinate: theta, \
         damping: 0.2}}\n"
    );
    std::fs::write(&model, extended).expect("model");
    let (ok, err) = sim(&model, &state, &compiled, &dir.join("third.csv"));
    assert!(ok, "{err}");
    assert!(err.contains("compiled my_arm into"), "{err}");
    assert_eq!(libraries(&cache).len(), 2);
    let (ok, err) = sim(
        &model,
        &state,
        &["--solver", "generic"],
        &dir.join("generic3.csv"),
    );
    assert!(ok, "{err}");
    let w = worst(&dir.join("third.csv"), &dir.join("generic3.csv"));
    assert!(w <= 1e-9, "compiled vs generic with the damper: {w:e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_missing_compiler_names_cc_and_the_generic_solver() {
    let dir = scratch("nocc");
    let model = dir.join("my_arm.yaml");
    std::fs::write(&model, ARM).expect("model");
    let state = dir.join("state.json");
    std::fs::write(&state, r#"{"t": 0.0, "q": [0.3, 0.0], "qd": [0.0, 0.0]}"#).expect("state");
    let output = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .env("CC", dir.join("no-such-cc"))
        .arg("sim")
        .arg(&model)
        .args(["free", "--duration", "0.1", "--state"])
        .arg(&state)
        .args(["--solver", "generated", "--cache-dir"])
        .arg(dir.join("cache"))
        .arg("-o")
        .arg(dir.join("out.csv"))
        .output()
        .expect("vdyn runs");
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(err.contains("no-such-cc") && err.contains("$CC"), "{err}");
    assert!(err.contains("--solver generic"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_model_the_c_backend_refuses_names_why_and_the_generic_solver() {
    let dir = scratch("refused");
    // the tyre rig (enveloping contact, slip relaxation, a cleat road) under another name
    let text = std::fs::read_to_string(repo().join("models/tyre_rig.yaml")).expect("rig");
    let text = text.replace("name: tyre_rig", "name: my_rig").replace(
        "tir: tyres/",
        &format!("tir: {}/", repo().join("models/tyres").display()),
    );
    let model = dir.join("my_rig.yaml");
    std::fs::write(&model, text).expect("model");
    let output = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .arg("sim")
        .arg(&model)
        .args([
            "free",
            "--duration",
            "0.1",
            "--solver",
            "generated",
            "--cache-dir",
        ])
        .arg(dir.join("cache"))
        .arg("-o")
        .arg(dir.join("out.csv"))
        .output()
        .expect("vdyn runs");
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        err.contains("the C backend cannot compile model `my_rig`")
            && err.contains("single-point tyre contact")
            && err.contains("--solver generic"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Steering-wheel ramp to 40° in 0.2 s at t = 0.5 s.
fn step_steer(t: f64) -> InputSample {
    let amplitude = 40_f64.to_radians();
    let (value, rate) = if t < 0.5 {
        (0.0, 0.0)
    } else if t < 0.7 {
        (amplitude * (t - 0.5) / 0.2, amplitude / 0.2)
    } else {
        (amplitude, 0.0)
    };
    InputSample {
        value,
        rate,
        accel: 0.0,
    }
}

#[test]
fn truck_step_steer_through_the_loaded_c_equals_the_generated_rust() {
    let dir = scratch("truck");
    let model = vdyn_gen::load_model(&repo().join("models/truck.yaml")).expect("truck");
    let compiled = vdyn_cache::compiled_model(&model, &dir).expect("compiled truck");
    assert!(compiled.compiled);
    // settled straight running at 80 km/h, as every maneuver starts
    let mut data = vdyn_formulation::Data::new(&model).expect("data");
    let vehicle = vdyn_formulation::vehicle::Vehicle::from_model(&model).expect("vehicle");
    let ni = model.inputs.len();
    let zero = vec![InputSample::constant(0.0); ni];
    let settled = vdyn_formulation::initial_state::settle_at_speed(
        &model,
        &mut data,
        &vehicle,
        80.0 / 3.6,
        &zero,
    )
    .expect("settled");
    let (q0, qd0) = (
        settled.q.as_slice().to_vec(),
        settled.qd.as_slice().to_vec(),
    );
    let mut rust = vdyn_generated::simulation("truck", 0.0, &q0, &qd0, &zero)
        .expect("truck module")
        .expect("rust");
    let mut c = vdyn_cache::CompiledSimulation::new(compiled.clone(), 0.0, &q0, &qd0, &zero)
        .expect("loaded c");
    assert_eq!(c.qdd(), rust.qdd());
    let steer = model
        .inputs
        .iter()
        .position(|i| i.name == "steering_wheel_angle")
        .expect("steering input");
    let dt = model.integrator.dt;
    for n in 0..3000 {
        let mut inputs = zero.clone();
        inputs[steer] = step_steer((n + 1) as f64 * dt);
        let a = rust.step(&inputs).expect("rust step");
        let b = c.step(&inputs).expect("c step");
        assert_eq!(
            (a.iterations, a.converged),
            (b.iterations, b.converged),
            "step {n}"
        );
        assert_eq!(c.q(), rust.q(), "q at step {n}");
        assert_eq!(c.qd(), rust.qd(), "qd at step {n}");
        assert_eq!(c.qdd(), rust.qdd(), "qdd at step {n}");
    }
    assert_eq!(c.time(), rust.time());
    assert_eq!(c.table_range_exits(), rust.table_range_exits());
    // the matrices at the final state, through Dynamics::evaluate
    let nq = c.nq();
    let (mut a, mut b) = (vec![vec![0.0; nq * nq]; 3], vec![vec![0.0; nq * nq]; 3]);
    let (mut fa, mut fb) = (vec![0.0; nq], vec![0.0; nq]);
    let inputs = vec![InputSample::constant(0.0); ni];
    rust.evaluate(&inputs).unwrap();
    c.evaluate(&inputs).unwrap();
    let [ma, ka, ca] = &mut a[..] else {
        unreachable!()
    };
    rust.matrices(ma, &mut fa, ka, ca).unwrap();
    let [mb, kb, cb] = &mut b[..] else {
        unreachable!()
    };
    c.matrices(mb, &mut fb, kb, cb).unwrap();
    assert_eq!(a, b);
    assert_eq!(fa, fb);
    // a second load of the same model is a hit
    let again = vdyn_cache::compiled_model(&model, &dir).expect("hit");
    assert!(!again.compiled);
    drop(c);
    let _ = std::fs::remove_dir_all(&dir);
}
