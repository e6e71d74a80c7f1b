//! `vdyn-gen MODEL -o DIR --crate`: DIR is a self-contained Cargo crate of the model that
//! `cargo build` builds (offline: the runtime's dependencies are those of this workspace).

mod common;

use std::process::Command;

#[test]
fn crate_of_the_pendulum_builds_on_its_own() {
    let dir = std::env::temp_dir().join(format!("vdyn-gen-crate-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let model = common::models_dir().join("pendulum.yaml");
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn-gen"))
        .arg(&model)
        .arg("-o")
        .arg(&dir)
        .arg("--crate")
        .output()
        .expect("run vdyn-gen");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).expect("Cargo.toml");
    assert!(manifest.contains("name = \"pendulum-model\""), "{manifest}");
    // this checkout's runtime, by path
    let runtime = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../vdyn-runtime")
        .canonicalize()
        .expect("runtime");
    assert!(
        manifest.contains(&format!(
            "vdyn-runtime = {{ path = \"{}\" }}",
            runtime.display()
        )),
        "{manifest}"
    );
    assert!(manifest.contains("[workspace]"), "{manifest}");
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).expect("lib.rs");
    assert!(lib.contains("pub mod pendulum;"), "{lib}");
    assert!(dir.join("src/pendulum.rs").exists());
    // builds alone, with the target folder of this workspace's builds (warm on reruns)
    let target = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/crate-output");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let build = Command::new(cargo)
        .current_dir(&dir)
        .args(["build", "--offline", "--quiet"])
        .env("CARGO_TARGET_DIR", &target)
        .output()
        .expect("run cargo");
    assert!(
        build.status.success(),
        "{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
