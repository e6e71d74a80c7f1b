//! The C-only check: tests/c/sanitize_harness.c with the generated models and the C
//! runtime, built once with gcc `-fsanitize=address,undefined -fno-sanitize-recover=all` and
//! run; any sanitizer report (or a failed step) fails the test.

use std::path::PathBuf;
use std::process::Command;

fn c_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("C folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "c"))
        .collect();
    files.sort();
    files
}

#[test]
fn harness_is_clean_under_address_and_undefined_behaviour_sanitizers() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scratch = std::env::temp_dir().join(format!("vdyn-c-sanitize-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch");
    let exe = scratch.join("harness");
    let generated = root.join("generated/c");
    let runtime = root.join("vdyn-runtime/c");
    let models = [
        "double_pendulum",
        "floating_tree",
        "steered_knuckle",
        "truck",
    ]
    .map(|m| generated.join(format!("{m}.c")));
    // the coefficients of the models' tables (steered_knuckle, truck)
    let data: Vec<PathBuf> = ["steered_knuckle", "truck"]
        .iter()
        .map(|m| generated.join(format!("{m}_data.c")))
        .collect();
    let build = Command::new("gcc")
        .args(["-std=c99", "-O1", "-g1", "-fno-omit-frame-pointer"])
        .args(["-fsanitize=address,undefined", "-fno-sanitize-recover=all"])
        .arg("-I")
        .arg(&generated)
        .arg("-I")
        .arg(&runtime)
        .arg(root.join("tests/c/sanitize_harness.c"))
        .args(models)
        .args(&data)
        .args(c_files(&runtime))
        .arg("-lm")
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("run gcc");
    assert!(
        build.status.success(),
        "gcc: {}",
        String::from_utf8_lossy(&build.stderr)
    );
    let run = Command::new(&exe)
        .env("ASAN_OPTIONS", "detect_leaks=1:abort_on_error=0")
        .env("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1")
        .output()
        .expect("run the harness");
    let _ = std::fs::remove_dir_all(&scratch);
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    eprintln!("{stdout}{stderr}");
    assert!(run.status.success(), "harness failed: {stderr}");
    assert!(
        !stderr.contains("runtime error") && !stderr.contains("Sanitizer"),
        "sanitizer report: {stderr}"
    );
    for model in [
        "double_pendulum",
        "floating_tree",
        "steered_knuckle",
        "truck",
    ] {
        assert!(stdout.contains(&format!("{model}: t 3.000 s")), "{stdout}");
    }
}
