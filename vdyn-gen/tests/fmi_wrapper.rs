//! The FMI 2.0 wrapper (`vdyn-gen/fmi/fmi2_wrapper.c`) on a hand-written model with the
//! generated C API (`tests/fmi/tiny.{h,c}`): built as a shared object by the system C
//! compiler (`$CC` or `cc`), strict flags, and driven through `dlopen` by `tests/fmi/harness.c`
//! as an importer would: every required co-simulation export, input extrapolation over
//! multi-step `fmi2DoStep`s equal (bit for bit) to the model called directly, refusal of
//! steps that are not multiples of the internal step, FMU state get/set and serialisation
//! round trips, bad numbers at run time (a NaN input, a negative or zero mass, an infinite
//! damping refused by name with nothing applied; a step that blows up fails naming the
//! coordinate, the state and outputs at the last good step, the instance usable again after
//! fmi2SetFMUstate), and every allocation freed through the callbacks.

use std::path::{Path, PathBuf};
use std::process::Command;

fn compiler() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".to_string())
}

fn run(cmd: &mut Command) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_wrapper_drives_a_model_with_the_generated_api_as_an_importer_expects() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fixture = root.join("tests/fmi");
    let headers = root.join("fmi/headers");
    let dir: PathBuf =
        std::env::temp_dir().join(format!("vdyn-fmi-wrapper-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let so = dir.join("tiny.so");
    let harness = dir.join("harness");
    run(Command::new(compiler())
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-fPIC",
            "-shared",
        ])
        .arg("-I")
        .arg(&fixture)
        .arg("-I")
        .arg(&headers)
        .arg(root.join("fmi/fmi2_wrapper.c"))
        .arg(fixture.join("tiny.c"))
        .arg("-o")
        .arg(&so)
        .arg("-lm"));
    run(Command::new(compiler())
        .args([
            "-std=c99",
            "-D_POSIX_C_SOURCE=200809L",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
        ])
        .arg("-I")
        .arg(&fixture)
        .arg("-I")
        .arg(&headers)
        .arg(fixture.join("harness.c"))
        .arg(fixture.join("tiny.c"))
        .arg("-o")
        .arg(&harness)
        .args(["-ldl", "-lm"]));
    let out = Command::new(&harness).arg(&so).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "harness failed:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("all checks passed"), "{stdout}");
    // The refusals were logged through the environment's logger, as errors.
    assert!(
        stdout.contains("multiple of the model's internal step"),
        "{stdout}"
    );
    // Bad numbers at run time: each refusal named what it refused, through the logger.
    for message in [
        "fmi2SetReal: `force` (value reference 0) is not finite; nothing of the call is applied",
        "fmi2SetReal: body `block` (body 0): its mass is not positive",
        "fmi2SetReal: `damping` (value reference 2003) is not finite",
        "failed (status 2): a non-finite value of coordinate `x`; the state and the outputs \
         stay at the last good step",
    ] {
        assert!(stdout.contains(message), "no log `{message}` in:\n{stdout}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
