//! `generated/` is what vdyn-gen makes of `models/*.yaml` today (DESIGN §5): every model is
//! regenerated in memory and compared byte for byte (module, table data file, `lib.rs`); a
//! model vdyn-gen cannot compile yet must say why and have no stale module; no other file is
//! in `generated/src`. This is the one snapshot of the emitted Rust: a printer change shows up
//! as a failing test here and a reviewed diff of `generated/`.

use std::path::Path;

#[test]
fn generated_sources_are_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let models_dir = root.join("../models");
    let mut yaml: Vec<_> = std::fs::read_dir(&models_dir)
        .expect("models/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    yaml.sort();
    assert!(!yaml.is_empty());
    let mut modules = Vec::new();
    let mut expected_files = vec!["lib.rs".to_string()];
    let mut stale = Vec::new();
    for path in &yaml {
        let file = path
            .file_name()
            .and_then(|f| f.to_str())
            .expect("utf-8 name");
        let model = vdyn_gen::load_model(path).unwrap_or_else(|e| panic!("{e}"));
        let module = vdyn_gen::codegen::module_name(&model);
        let target = root.join("src").join(format!("{module}.rs"));
        let tables_name = vdyn_gen::codegen::rust_printer::tables_file(&module);
        let tables = root.join("src").join(&tables_name);
        // road files are embedded relative to the module's folder
        match vdyn_gen::codegen::emit_rust_in(&model, &format!("models/{file}"), &root.join("src"))
        {
            Ok(sources) => {
                let on_disk = std::fs::read_to_string(&target).unwrap_or_default();
                if on_disk != sources.module {
                    stale.push(target.display().to_string());
                }
                expected_files.push(format!("{module}.rs"));
                if let Some(bytes) = &sources.tables {
                    if std::fs::read(&tables).unwrap_or_default() != *bytes {
                        stale.push(tables.display().to_string());
                    }
                    expected_files.push(tables_name);
                }
                modules.push(vdyn_gen::codegen::rust_printer::LibModule::from_source(
                    &module,
                    &sources.module,
                ));
            }
            Err(vdyn_gen::codegen::CodegenError::Unsupported(why)) => {
                eprintln!("{file}: not compiled yet: {why}");
                assert!(
                    !target.exists(),
                    "{} is stale: the model no longer compiles",
                    target.display()
                );
            }
            Err(e) => panic!("{file}: {e}"),
        }
    }
    modules.sort_by(|a, b| a.name.cmp(&b.name));
    // every tyre feature and road kind reaches the generated Rust (enveloping contact, slip
    // relaxation, a cleat road)
    assert!(modules.iter().any(|m| m.name == "tyre_rig"), "{modules:?}");
    // the registry runs the tyre models on another road
    assert!(
        modules.iter().any(|m| m.name == "truck" && m.has_road),
        "{modules:?}"
    );
    let lib = vdyn_gen::codegen::rust_printer::print_lib(&modules).expect("lib.rs");
    if std::fs::read_to_string(root.join("src/lib.rs")).unwrap_or_default() != lib {
        stale.push("generated/src/lib.rs".into());
    }
    let mut on_disk: Vec<String> = std::fs::read_dir(root.join("src"))
        .expect("generated/src")
        .filter_map(|e| {
            e.ok()
                .and_then(|e| e.file_name().to_str().map(str::to_string))
        })
        .collect();
    on_disk.sort();
    expected_files.sort();
    assert_eq!(on_disk, expected_files, "files in generated/src");
    assert!(
        stale.is_empty(),
        "stale generated files (run `cargo run -p vdyn-gen -- models/X.yaml` from the repository root): {stale:?}"
    );
}

/// Two emissions of one model are byte-identical (module and table data: a model with
/// tables).
#[test]
fn emission_is_deterministic() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/macro_linear.yaml");
    let model = vdyn_gen::load_model(&path).expect("model");
    let a = vdyn_gen::codegen::emit_rust(&model, "models/macro_linear.yaml").expect("emit");
    let b = vdyn_gen::codegen::emit_rust(&model, "models/macro_linear.yaml").expect("emit");
    assert!(a.tables.is_some());
    assert_eq!(a, b);
}
