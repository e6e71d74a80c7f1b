//! The plan fingerprint in the emitted module's `FINGERPRINT` and the C header's
//! `<MODEL>_FINGERPRINT` (what `vdyn sim` and `vdyn bench` compare instead of regenerating):
//! it is the plan's, independent of the path given for the header, and any change of a number
//! of the model changes it.

mod common;

use vdyn_gen::codegen::{emit_c, emit_rust, fingerprint, module_fingerprint};

#[test]
fn header_carries_the_plan_fingerprint_and_a_changed_model_changes_it() {
    let dir = common::models_dir();
    let path = dir.join("spring_pendulum.yaml");
    let model = vdyn_gen::load_model(&path).expect("model");
    let text = emit_rust(&model, "models/spring_pendulum.yaml").expect("emit");
    let other_path = emit_rust(&model, "/elsewhere/spring_pendulum.yaml").expect("emit");
    let f = fingerprint(&model).expect("fingerprint");
    assert_eq!(module_fingerprint(&text.module), Some(f));
    assert_eq!(module_fingerprint(&other_path.module), Some(f));
    assert_eq!(module_fingerprint("// one line only\n"), None);
    let c = emit_c(&model, "models/spring_pendulum.yaml").expect("emit c");
    let define = format!("#define SPRING_PENDULUM_FINGERPRINT 0x{f:016x}ULL\n");
    assert!(c.header.contains(&define), "{}", c.header);

    let yaml = std::fs::read_to_string(&path).expect("yaml");
    let changed = yaml.replacen("mass: ", "mass: 1.0001e0 # was ", 1);
    assert_ne!(changed, yaml);
    let changed = vdyn_gen::load_model_str(&changed, &path, &dir).expect("changed model");
    assert_ne!(fingerprint(&changed).expect("fingerprint"), f);
}

/// The structure fingerprint (`STRUCTURE_FINGERPRINT`, `<MODEL>_STRUCTURE_FINGERPRINT`) is
/// blind to the numbers the code reads at run time and sees what it folded: a changed mass or
/// spring rate keeps it (and changes the parameter values), an exact zero made non-zero or a
/// table's extrapolation changes it; the headers carry it with the parameter set's length.
#[test]
fn the_structure_fingerprint_ignores_numbers_and_sees_folded_zeros() {
    let dir = common::models_dir();
    let path = dir.join("spring_pendulum.yaml");
    let model = vdyn_gen::load_model(&path).expect("model");
    let plan = vdyn_gen::codegen::lowered(&model).expect("plan");
    let s = plan.structure_fingerprint();
    let text = emit_rust(&model, "models/spring_pendulum.yaml").expect("emit");
    assert!(text.module.contains(&format!(
        "pub const STRUCTURE_FINGERPRINT: u64 = 0x{s:016x};"
    )));
    assert!(text.module.contains(&format!(
        "pub const N_VALUES: usize = {};",
        plan.parameter_layout().len()
    )));
    let c = emit_c(&model, "models/spring_pendulum.yaml").expect("emit c");
    assert!(c.header.contains(&format!(
        "#define SPRING_PENDULUM_STRUCTURE_FINGERPRINT 0x{s:016x}ULL\n"
    )));
    assert!(c.header.contains(&format!(
        "#define SPRING_PENDULUM_N_VALUES {}\n",
        plan.parameter_layout().len()
    )));
    assert!(c.header.contains(
        "int spring_pendulum_params_from_values(spring_pendulum_params *p, const double *values, size_t n);"
    ));

    let mut heavier = model.clone();
    heavier.bodies[0].mass *= 1.3;
    let changed = vdyn_gen::codegen::lowered(&heavier).expect("plan");
    assert_eq!(changed.structure_fingerprint(), s);
    assert_ne!(changed.fingerprint(), plan.fingerprint());
    assert_ne!(changed.parameter_values(), plan.parameter_values());

    // a centre of mass off the frame origin: the zeros folded into the code now are numbers
    let folded = plan.parameter_layout();
    assert!(folded.iter().any(|v| v.folded && v.name == "com[0][1]"));
    let mut off_centre = model.clone();
    off_centre.bodies[0].com.y = 0.01;
    let changed = vdyn_gen::codegen::lowered(&off_centre).expect("plan");
    assert_ne!(changed.structure_fingerprint(), s);
}
