//! The repository is self-contained (issue 10, item 6): a user's clone has nothing beside it,
//! so no test, source or tool may read a folder outside the repository (such as the
//! workplace's `shared` folder beside the checkout), the data they read is in `data/` with its
//! provenance and licence, and CI runs exactly the README's test command. `.ci/run` proves the
//! first on a clone in an empty temporary folder; this test catches a regression without CI.

use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// What a file reading outside the repository would contain. Spelt in pieces so that this
/// file does not match itself.
const FORBIDDEN: [&str; 2] = [concat!("..", "/shared"), concat!("VDYN_", "SHARED_DATA")];

/// Every file under `dir`, recursively (no `target/` folders).
fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.expect("readable directory entry").path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "target") {
                files_under(&path, out);
            }
        } else {
            out.push(path);
        }
    }
}

/// The sources, tests, benches, examples and build scripts of every crate of the workspace
/// (the root and each top-level folder with a Cargo.toml), the model tools and CI.
fn checked_files() -> Vec<PathBuf> {
    let root = repo();
    let mut crates = vec![root.clone()];
    for entry in std::fs::read_dir(&root).expect("repository root") {
        let path = entry.expect("readable root entry").path();
        if path.join("Cargo.toml").is_file() && path.file_name().is_some_and(|n| n != "target") {
            crates.push(path);
        }
    }
    let mut files = Vec::new();
    for krate in &crates {
        for sub in ["src", "tests", "benches", "examples"] {
            files_under(&krate.join(sub), &mut files);
        }
        let build = krate.join("build.rs");
        if build.is_file() {
            files.push(build);
        }
    }
    files_under(&root.join("models/tools"), &mut files);
    files_under(&root.join(".ci"), &mut files);
    files
}

#[test]
fn no_source_test_or_tool_reads_outside_the_repository() {
    let files = checked_files();
    // The walk found the crates: the test would pass vacuously otherwise.
    for expected in [
        "tests/tire_cli.rs",
        "vdyn-runtime/tests/tyre_reference.rs",
        "vdyn-gen/tests/generated_roads.rs",
        "models/tools/make_truck_tir.py",
        ".ci/run",
    ] {
        assert!(
            files.contains(&repo().join(expected)),
            "{expected} not among the checked files"
        );
    }
    let mut offenders = Vec::new();
    for path in &files {
        // Binary files (embedded road data, images) cannot hold a path we would follow.
        let Ok(text) = std::fs::read_to_string(path) else {
            continue;
        };
        for (number, line) in text.lines().enumerate() {
            if FORBIDDEN.iter().any(|needle| line.contains(needle)) {
                offenders.push(format!(
                    "{}:{}: {}",
                    path.strip_prefix(repo()).unwrap_or(path).display(),
                    number + 1,
                    line.trim()
                ));
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "these read outside the repository (use data/ through the crate's test helper):\n{}",
        offenders.join("\n")
    );
}

#[test]
fn every_data_folder_has_its_provenance_and_licence() {
    let data = repo().join("data");
    assert!(data.join("README.md").is_file(), "data/README.md missing");
    for folder in ["tyres", "roads", "tracks"] {
        let dir = data.join(folder);
        assert!(
            dir.join("README.md").is_file(),
            "data/{folder}/README.md missing"
        );
        let licence = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("data/{folder}: {e}"))
            .filter_map(|e| e.ok())
            .any(|e| e.file_name().to_string_lossy().starts_with("LICENSE"));
        assert!(licence, "data/{folder} has no LICENSE file");
    }
}

#[test]
fn ci_runs_the_readmes_test_command() {
    let readme = std::fs::read_to_string(repo().join("README.md")).expect("README.md");
    let command = readme
        .lines()
        .find(|l| l.starts_with("bash tests/python-env.sh"))
        .expect("the README's test command (`bash tests/python-env.sh && cargo test ...`)");
    let ci = std::fs::read_to_string(repo().join(".ci/run")).expect(".ci/run");
    assert!(
        ci.lines().any(|l| l.trim() == command.trim()),
        ".ci/run does not run the README's test command `{command}`"
    );
    // ... on a clone in a fresh temporary folder, where nothing lies beside the repository.
    assert!(ci.contains("mktemp -d") && ci.contains("git clone"));
}
