//! Structure versus numbers (DESIGN §5): a checked-in module runs any model file of its
//! structure with that file's numbers. `Parameters::from_values` of the model file's own
//! values is `Parameters::default()` bit for bit; a changed spring rate, table or `.tir`
//! number keeps the structure fingerprint, and the module run from the changed file's values
//! equals the generic solver on the changed file (relative 1e-9 over every coordinate and
//! rate, the trajectory tests' measure); a structural zero made non-zero changes the
//! structure fingerprint and is refused by `from_values`.

use std::path::{Path, PathBuf};

use vdyn_formulation::dynamics::{Dynamics, GenericSimulation};
use vdyn_formulation::model::{ForceKind, Law, Model};
use vdyn_formulation::InputSample;
use vdyn_runtime::compiled::StepSettings;
use vdyn_runtime::parameter_values::ParameterValuesError;

fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models")
}

fn load(path: &Path) -> Model {
    vdyn_gen::load_model(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn model(name: &str) -> Model {
    load(&models().join(format!("{name}.yaml")))
}

fn settings(model: &Model) -> StepSettings {
    let i = &model.integrator;
    StepSettings {
        dt: i.dt,
        max_iterations: i.max_iterations,
        tolerance: i.tolerance,
        max_halvings: i.max_halvings,
    }
}

macro_rules! own_values_are_the_defaults {
    ($test:ident, $module:ident) => {
        #[test]
        fn $test() {
            use vdyn_generated::$module as g;
            let plan = vdyn_gen::codegen::lowered(&model(stringify!($module))).expect("plan");
            assert_eq!(plan.structure_fingerprint(), g::STRUCTURE_FINGERPRINT);
            let values = plan.parameter_values();
            assert_eq!(values.len(), g::N_VALUES);
            let from_values = g::Parameters::from_values(&values).expect("the model's values");
            // `{:?}` prints every f64 so that it reads back exactly
            assert_eq!(
                format!("{from_values:?}"),
                format!("{:?}", g::Parameters::default())
            );
            let short = g::Parameters::from_values(&values[1..]).unwrap_err();
            assert_eq!(
                short,
                ParameterValuesError::Length {
                    expected: g::N_VALUES,
                    found: g::N_VALUES - 1
                }
            );
            if let Some(&k) = g::FOLDED_VALUES.first() {
                let mut folded = values.clone();
                folded[k] = 0.25;
                assert!(matches!(
                    g::Parameters::from_values(&folded),
                    Err(ParameterValuesError::StructuralZero { index, .. }) if index == k
                ));
            }
        }
    };
}

own_values_are_the_defaults!(quarter_car_own_values_are_the_defaults, quarter_car);
own_values_are_the_defaults!(macro_linear_own_values_are_the_defaults, macro_linear);
own_values_are_the_defaults!(steered_knuckle_own_values_are_the_defaults, steered_knuckle);
own_values_are_the_defaults!(tyre_rig_own_values_are_the_defaults, tyre_rig);
own_values_are_the_defaults!(truck_own_values_are_the_defaults, truck);

/// `module` run from `model`'s values against the generic solver on `model`, `steps` steps
/// from `q0, qd0`: the largest relative difference of a coordinate or rate.
fn generated_against_generic(
    module: &str,
    model: &Model,
    q0: &[f64],
    qd0: &[f64],
    steps: usize,
) -> f64 {
    let plan = vdyn_gen::codegen::lowered(model).expect("plan");
    assert_eq!(
        Some(plan.structure_fingerprint()),
        vdyn_generated::structure_fingerprint(module),
        "a change in numbers keeps the structure"
    );
    let inputs = vec![InputSample::constant(0.0); model.inputs.len()];
    let mut generated = vdyn_generated::simulation_from_values(
        module,
        &plan.parameter_values(),
        None,
        settings(model),
        0.0,
        q0,
        qd0,
        &inputs,
    )
    .expect("a module")
    .expect("generated");
    let mut generic =
        GenericSimulation::new(model.clone(), 0.0, q0, qd0, &inputs).expect("generic");
    let mut worst = 0.0_f64;
    for _ in 0..steps {
        generated.step(&inputs).expect("generated step");
        generic.step(&inputs).expect("generic step");
        for (a, b) in [(generated.q(), generic.q()), (generated.qd(), generic.qd())] {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).abs() / (1.0 + y.abs()));
            }
        }
    }
    worst
}

/// The final state of `module` with its defaults (the model file it was generated from).
fn default_run(module: &str, q0: &[f64], qd0: &[f64], ni: usize, steps: usize) -> Vec<f64> {
    let inputs = vec![InputSample::constant(0.0); ni];
    let mut sim = vdyn_generated::simulation(module, 0.0, q0, qd0, &inputs)
        .expect("a module")
        .expect("generated");
    for _ in 0..steps {
        sim.step(&inputs).expect("step");
    }
    sim.q().to_vec()
}

#[test]
fn a_changed_spring_rate_runs_on_the_checked_in_module_as_the_generic_solver() {
    let mut m = model("quarter_car");
    let mut changed = 0;
    for f in &mut m.forces {
        if let ForceKind::CoordinateSpring {
            law: Law::Linear { slope, .. },
            ..
        } = &mut f.kind
        {
            *slope *= 1.5;
            changed += 1;
        }
    }
    assert_eq!(changed, 1, "the quarter car has one linear spring");
    let (q0, qd0) = ([0.02, -0.01], [0.0, 0.3]);
    let worst = generated_against_generic("quarter_car", &m, &q0, &qd0, 1000);
    assert!(worst <= 1e-9, "generated vs generic: {worst:e}");
    // the changed rate is used: the run differs from the model file's
    let plan = vdyn_gen::codegen::lowered(&m).expect("plan");
    let inputs: Vec<InputSample> = Vec::new();
    let mut sim = vdyn_generated::simulation_from_values(
        "quarter_car",
        &plan.parameter_values(),
        None,
        settings(&m),
        0.0,
        &q0,
        &qd0,
        &inputs,
    )
    .expect("a module")
    .expect("generated");
    for _ in 0..1000 {
        sim.step(&inputs).expect("step");
    }
    let unchanged = default_run("quarter_car", &q0, &qd0, 0, 1000);
    assert!((sim.q()[0] - unchanged[0]).abs() > 1e-6);
}

#[test]
fn changed_table_numbers_run_on_the_checked_in_module_as_the_generic_solver() {
    // the macro-joint's table through its file: every output scaled (new coefficients)
    let source = models().join("macro_linear.yaml");
    let text = std::fs::read_to_string(&source).expect("model");
    let dir = std::env::temp_dir().join(format!("vdyn-parameter-values-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("tables")).expect("scratch");
    let mut names = std::collections::BTreeSet::new();
    for line in text.lines() {
        if let Some(start) = line.find("tables/") {
            let rest = &line[start..];
            let end = rest
                .find(|c: char| matches!(c, ',' | '}' | ')') || c.is_whitespace())
                .unwrap_or(rest.len());
            names.insert(rest[..end].to_string());
        }
    }
    let mut rewritten = text.clone();
    for name in &names {
        let csv = std::fs::read_to_string(models().join(name)).expect("table");
        let mut scaled = String::new();
        for (k, row) in csv.lines().enumerate() {
            if k == 0 || row.starts_with('#') {
                scaled.push_str(row);
            } else {
                let cells: Vec<String> = row
                    .split(',')
                    .enumerate()
                    .map(|(c, v)| match (c, v.trim().parse::<f64>()) {
                        (0, _) | (_, Err(_)) => v.to_string(),
                        (_, Ok(x)) => format!("{:?}", 1.1 * x),
                    })
                    .collect();
                scaled.push_str(&cells.join(","));
            }
            scaled.push('\n');
        }
        std::fs::write(dir.join(name), scaled).expect("scaled table");
        rewritten = rewritten.replace(name.as_str(), &dir.join(name).display().to_string());
    }
    assert_ne!(rewritten, text, "macro_linear reads a table file");
    let changed = dir.join("macro_linear.yaml");
    std::fs::write(&changed, rewritten).expect("changed model");
    let m = load(&changed);
    let (q0, qd0) = (vec![0.1; m.nq()], vec![0.2; m.nq()]);
    let worst = generated_against_generic("macro_linear", &m, &q0, &qd0, 500);
    assert!(worst <= 1e-9, "generated vs generic: {worst:e}");
    let plan = vdyn_gen::codegen::lowered(&m).expect("plan");
    let own = vdyn_gen::codegen::lowered(&model("macro_linear")).expect("plan");
    assert_ne!(plan.parameter_values(), own.parameter_values());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_changed_tir_number_runs_on_the_checked_in_module_as_the_generic_solver() {
    let source = models().join("tyre_rig.yaml");
    let text = std::fs::read_to_string(&source).expect("model");
    let tir = models().join("tyres/truck_195_75R16C.tir");
    let tir_text = std::fs::read_to_string(&tir).expect("tir");
    let dir = std::env::temp_dir().join(format!("vdyn-parameter-tir-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    // the lateral friction and the vertical stiffness of the tyre; 0.4 s: over the cleat
    let changed_tir = tir_text
        .replace(
            "PDY1                     =    1.0085",
            "PDY1                     =    0.9",
        )
        .replace(
            "VERTICAL_STIFFNESS       =    320000",
            "VERTICAL_STIFFNESS       =    350000",
        );
    assert_ne!(changed_tir, tir_text);
    let new_tir = dir.join("changed.tir");
    std::fs::write(&new_tir, changed_tir).expect("tir");
    let changed = text.replace("tyres/truck_195_75R16C.tir", &new_tir.display().to_string());
    assert_ne!(changed, text);
    let path = dir.join("tyre_rig.yaml");
    std::fs::write(&path, changed).expect("model");
    let m = load(&path);
    let speed = 40.0 / 3.6;
    let (q0, qd0) = ([0.0; 3], [speed, 0.0, speed / 0.3361]);
    let worst = generated_against_generic("tyre_rig", &m, &q0, &qd0, 400);
    assert!(worst <= 1e-9, "generated vs generic: {worst:e}");
    let unchanged = default_run("tyre_rig", &q0, &qd0, 0, 400);
    let plan = vdyn_gen::codegen::lowered(&m).expect("plan");
    let mut sim = vdyn_generated::simulation_from_values(
        "tyre_rig",
        &plan.parameter_values(),
        None,
        settings(&m),
        0.0,
        &q0,
        &qd0,
        &[],
    )
    .expect("a module")
    .expect("generated");
    for _ in 0..400 {
        sim.step(&[]).expect("step");
    }
    assert!(
        (sim.q()[1] - unchanged[1]).abs() > 1e-7,
        "the stiffer tyre is used"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_structural_zero_made_non_zero_changes_the_structure() {
    let mut m = model("quarter_car");
    let own = vdyn_gen::codegen::lowered(&m).expect("plan");
    assert_eq!(
        own.structure_fingerprint(),
        vdyn_generated::quarter_car::STRUCTURE_FINGERPRINT
    );
    // the body's centre of mass is at its frame origin: structural zeros
    m.bodies[0].com.x = 0.05;
    let plan = vdyn_gen::codegen::lowered(&m).expect("plan");
    assert_ne!(plan.structure_fingerprint(), own.structure_fingerprint());
    // and the whole-plan fingerprint of a change in numbers only still tells them apart
    let mut renumbered = model("quarter_car");
    renumbered.bodies[0].mass *= 1.1;
    let plan = vdyn_gen::codegen::lowered(&renumbered).expect("plan");
    assert_eq!(plan.structure_fingerprint(), own.structure_fingerprint());
    assert_ne!(plan.fingerprint(), own.fingerprint());
}
