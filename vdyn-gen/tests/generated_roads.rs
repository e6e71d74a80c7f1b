//! Roads with files in the generated Rust (issue 4): the tyre rig on an OpenCRG road and on
//! an OBJ mesh road, through the lowering: the plan is built (the road built from the
//! file's bytes as the module will build it), the module embeds the file by a path relative
//! to its folder, the fingerprint follows the file's contents (not where it lies), and the C
//! printer refuses what the C runtime lacks by name.

mod common;

use std::path::PathBuf;

use common::{data_path, models_dir, Scratch};
use vdyn_gen::codegen::{c_printer, plan, rust_printer, CodegenError};
use vdyn_gen::Analysis;

/// The tyre rig's YAML on `road` (the tyre file by absolute path), single point contact and
/// no relaxation when `plain`.
fn rig_yaml(road: &str, plain: bool) -> String {
    let tir = models_dir().join("tyres/truck_195_75R16C.tir");
    let yaml = std::fs::read_to_string(models_dir().join("tyre_rig.yaml")).expect("tyre_rig");
    let mut yaml = yaml
        .replace("tyres/truck_195_75R16C.tir", &tir.to_string_lossy())
        .replace(
            "road: {type: cleat, x0: 2.0, length: 0.05, height: 0.02}",
            road,
        );
    if plain {
        yaml = yaml.replace(
            "contact: enveloping, relaxation: true",
            "contact: single_point",
        );
    }
    assert!(yaml.contains(road));
    yaml
}

fn plan_of(scratch: &Scratch, yaml: &str) -> Result<vdyn_gen::codegen::plan::Plan, CodegenError> {
    let path = scratch.write("tyre_rig.yaml", yaml);
    let model = vdyn_gen::load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    plan(&model, &Analysis::new(&model), "tyre_rig.yaml")
}

#[test]
fn crg_road_is_embedded_relative_to_the_module_and_refused_in_c() {
    let crg = std::fs::read(data_path("roads/handmade_straight.crg")).expect("crg");
    let scratch = Scratch::new("crg-road");
    let file = scratch.dir.join("roads/straight.crg");
    std::fs::create_dir_all(file.parent().unwrap()).unwrap();
    std::fs::write(&file, &crg).unwrap();
    let yaml = rig_yaml(
        "road: {type: crg, file: roads/straight.crg, mu: 0.9}",
        false,
    );
    let p = plan_of(&scratch, &yaml).expect("plan");
    let road = p.road.as_ref().expect("a road");
    let embedded = road.file.as_ref().expect("a road file");
    assert_eq!(embedded.len, crg.len());
    // the module's road names the file only
    assert!(matches!(&road.config,
        vdyn_formulation::road::RoadConfig::Crg { path, .. } if path == &PathBuf::from("straight.crg")));
    let src = scratch.dir.join("generated/src");
    std::fs::create_dir_all(&src).unwrap();
    let text = rust_printer::print_in(&p, Some(&src))
        .expect("module")
        .module;
    assert!(
        text.contains(r#"include_bytes!("../../roads/straight.crg")"#),
        "{}",
        text.lines()
            .filter(|l| l.contains("include_bytes"))
            .collect::<String>()
    );
    // the road is a parameter: `Simulation::set_road` (vdyn_runtime::compiled) swaps it
    assert!(text.contains("impl vdyn_runtime::compiled::CompiledRoad for Model"));
    assert!(text.contains("tyre_call_relaxed("));
    assert!(text.contains("contact: ContactMethod::Enveloping"));
    // without the module's folder there is no relative path to print
    assert!(matches!(
        rust_printer::print(&p),
        Err(CodegenError::Print(_))
    ));
    // C: the relaxation is refused first; without it and enveloping, the road
    let Err(refused) = c_printer::print(&p) else {
        panic!("C refuses relaxation")
    };
    let refused = refused.to_string();
    assert!(
        refused.contains("tyre `tyre` has slip relaxation"),
        "{refused}"
    );
    let plain = plan_of(
        &scratch,
        &rig_yaml("road: {type: crg, file: roads/straight.crg, mu: 0.9}", true),
    )
    .expect("plan");
    let Err(refused) = c_printer::print(&plain) else {
        panic!("C refuses the CRG road")
    };
    let refused = refused.to_string();
    assert!(
        refused.contains("the road (OpenCRG) is not flat"),
        "{refused}"
    );
}

#[test]
fn fingerprint_follows_the_road_file_contents() {
    // a 4 m x 4 m patch in two triangles, rising 10 mm along x, plus a far square
    let obj = |rise: &str| {
        format!("v -2 -2 0\nv 40 -2 {rise}\nv 40 2 {rise}\nv -2 2 0\nf 1 2 3\nf 1 3 4\n")
    };
    let fingerprint = |scratch: &Scratch, text: &str| {
        scratch.write("road.obj", text);
        let p = plan_of(
            scratch,
            &rig_yaml("road: {type: mesh, file: road.obj}", false),
        )
        .expect("plan");
        assert_eq!(
            p.road.as_ref().and_then(|r| r.file.as_ref()).map(|f| f.len),
            Some(text.len())
        );
        p.fingerprint()
    };
    let (a, b) = (Scratch::new("mesh-a"), Scratch::new("mesh-b"));
    let first = fingerprint(&a, &obj("0.01"));
    // the same file elsewhere: the same plan
    assert_eq!(fingerprint(&b, &obj("0.01")), first);
    // one number of the file changed: another plan (the module is stale)
    assert_ne!(fingerprint(&a, &obj("0.02")), first);
    // an unreadable road fails at generation, naming the file
    a.write("road.obj", "v 0 0 0\nf 1 2 3\n");
    let Err(e) = plan_of(&a, &rig_yaml("road: {type: mesh, file: road.obj}", false)) else {
        panic!("a bad mesh is refused")
    };
    assert!(
        matches!(&e, CodegenError::Road(m) if m.contains("road.obj")),
        "{e}"
    );
}
