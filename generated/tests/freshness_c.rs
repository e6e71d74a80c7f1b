//! `generated/c/` is what `vdyn-gen --emit c` makes of `models/*.yaml` today: every model is
//! printed as C in memory and compared byte for byte with its `.h`, `.c` and `_data.c`; a
//! model vdyn-gen cannot compile must say why and have no stale files; no other file is in
//! the folder.

use std::path::Path;

#[test]
fn generated_c_sources_are_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut yaml: Vec<_> = std::fs::read_dir(root.join("../models"))
        .expect("models/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    yaml.sort();
    let mut expected_files = Vec::new();
    let mut stale = Vec::new();
    let mut refused = Vec::new();
    for path in &yaml {
        let file = path.file_name().and_then(|f| f.to_str()).expect("utf-8");
        let model = vdyn_gen::load_model(path).unwrap_or_else(|e| panic!("{e}"));
        let stem = vdyn_gen::codegen::module_name(&model);
        let data_name = vdyn_gen::codegen::c_printer::data_file(&stem);
        let targets = [
            root.join("c").join(format!("{stem}.h")),
            root.join("c").join(format!("{stem}.c")),
            root.join("c").join(&data_name),
        ];
        match vdyn_gen::codegen::emit_c(&model, &format!("models/{file}")) {
            Ok(sources) => {
                let texts = [
                    Some(&sources.header),
                    Some(&sources.source),
                    sources.data.as_ref(),
                ];
                for (target, text) in targets.iter().zip(texts) {
                    let Some(text) = text else { continue };
                    if std::fs::read_to_string(target).unwrap_or_default() != *text {
                        stale.push(target.display().to_string());
                    }
                    expected_files.push(
                        target
                            .file_name()
                            .and_then(|n| n.to_str())
                            .expect("utf-8")
                            .to_string(),
                    );
                }
            }
            Err(vdyn_gen::codegen::CodegenError::Unsupported(why)) => {
                eprintln!("{file}: no C yet: {why}");
                refused.push((stem.clone(), why));
                for target in &targets {
                    assert!(!target.exists(), "{} is stale", target.display());
                }
            }
            Err(e) => panic!("{file}: {e}"),
        }
    }
    let mut on_disk: Vec<String> = std::fs::read_dir(root.join("c"))
        .expect("generated/c")
        .filter_map(|e| {
            e.ok()
                .and_then(|e| e.file_name().to_str().map(str::to_string))
        })
        .collect();
    // the C runtime lacks what the tyre rig uses: the refusal names the feature
    let rig = refused
        .iter()
        .find(|(m, _)| m == "tyre_rig")
        .map(|(_, why)| why.as_str());
    assert_eq!(
        rig,
        Some(
            "tyre `tyre` has slip relaxation: the C runtime has single-point tyre contact \
             without slip relaxation on a flat road without friction regions (use the \
             generated Rust)"
        )
    );
    on_disk.sort();
    expected_files.sort();
    assert_eq!(on_disk, expected_files, "files in generated/c");
    assert!(
        stale.is_empty(),
        "stale generated C (run `cargo run -p vdyn-gen -- models/X.yaml --emit c` from the repository root): {stale:?}"
    );
}

/// Two C emissions of one model are byte-identical.
#[test]
fn c_emission_is_deterministic() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/steered_knuckle.yaml");
    let model = vdyn_gen::load_model(&path).expect("model");
    let a = vdyn_gen::codegen::emit_c(&model, "models/steered_knuckle.yaml").expect("emit");
    let b = vdyn_gen::codegen::emit_c(&model, "models/steered_knuckle.yaml").expect("emit");
    assert_eq!(a, b);
}
