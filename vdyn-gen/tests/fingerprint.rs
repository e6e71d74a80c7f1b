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
