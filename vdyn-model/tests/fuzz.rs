//! Fuzzing the YAML model reader (method in vdyn-runtime/tests/support/fuzz.rs): every model of
//! models/ mutated (lines, numbers, YAML tokens, bytes) must load or fail with a
//! `ModelFileError` naming the file: no panic, no input up to 1 MB taking over 1 s, no
//! allocation beyond what the text holds (aliases expanded a billion times are refused).

#[path = "../../vdyn-runtime/tests/support/fuzz.rs"]
mod fuzz_support;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fuzz_support::{check_input, check_regressions, fuzz, largest_allocation, Reader};

#[global_allocator]
static ALLOCATOR: fuzz_support::LargestAllocation = fuzz_support::LargestAllocation;

/// Cases in CI; the truck (tables, tyres) makes a case cost ~ms. `VDYN_FUZZ_CASES` for more.
const CASES: u32 = 3000;

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../models")
}

const YAML_TOKENS: &[&str] = &[
    "- ",
    ": ",
    "{",
    "}",
    "[",
    "]",
    "&a ",
    "*a\n",
    "<<: *a\n",
    "!!binary aGVsbG8=\n",
    "!!str ",
    "? ",
    "---\n",
    "...\n",
    "%YAML 1.2\n",
    "\t",
    "\"\\u0000\"\n",
    "'\n",
    "mass: -1\n",
    "mass: .nan\n",
    "mass: .inf\n",
    "mass: 1e308\n",
    "inertia: [1e308, 1e308, 1e308, 1e308, 1e308, 1e308]\n",
    "axis: [0, 0, 0]\n",
    "coordinates: [theta, theta]\n",
    "parent: bob\n",
    "child: ground\n",
    "table: missing.csv\n",
    "table: tables/macro_linear.csv\n",
    "file: tyres/truck_195_75R16C.tir\n",
    "dt: 0\n",
    "dt: -1\n",
    "max_iterations: 18446744073709551615\n",
    "vdyn: 2\n",
    "name: \n",
];

fn read_model(bytes: &[u8]) -> Result<(), String> {
    let file = models_dir().join("fuzz.yaml");
    match vdyn_model::load_model_str(&String::from_utf8_lossy(bytes), &file, &models_dir()) {
        Ok(_) => Ok(()),
        Err(e) => {
            let message = e.to_string();
            // Model-file errors name the file (and the line:column where the parser has it).
            assert!(
                message.starts_with(&file.display().to_string()),
                "error without the file: {message}"
            );
            Err(message)
        }
    }
}

fn model_reader() -> Reader<'static> {
    Reader {
        name: "model_yaml",
        seeds: fuzz_support::seeds_in(&models_dir(), ".yaml"),
        dictionary: YAML_TOKENS,
        read: &read_model,
    }
}

#[test]
fn fuzz_model_yaml() {
    let reader = model_reader();
    assert!(reader.seeds.len() >= 10);
    fuzz(&reader, CASES);
}

#[test]
fn fuzz_regressions_replay() {
    let reader = model_reader();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions/model_yaml");
    let n = check_regressions(&reader, &dir);
    eprintln!("{n} kept inputs replayed");
}

/// A model of about 1 MB (a chain of 2000 pendulum links) reads within the time bound (it took
/// 1.4 s before the tree check was made linear, 0.12 s after on an idle machine).
#[test]
fn one_megabyte_model_within_the_time_bound() {
    let mut text = String::from(
        "vdyn: 1\nname: chain\ngravity: [0, 0, -9.81]\n\
         integrator: {dt: 0.001, max_iterations: 4, tolerance: 1.0e-9}\nbodies:\n",
    );
    let n = 2000;
    for k in 0..n {
        writeln!(
            text,
            "  - {{name: link{k}, mass: 1.0, com: [0, 0, -0.1], inertia: [0.004, 0.004, 0.004, 0, 0, 0]}}   # {}",
            "padding ".repeat(19)
        )
        .unwrap();
    }
    text.push_str("joints:\n");
    for k in 0..n {
        let parent = if k == 0 {
            "ground".to_string()
        } else {
            format!("link{}", k - 1)
        };
        writeln!(
            text,
            "  - {{name: j{k}, type: revolute, parent: {parent}, child: link{k}, origin: [0, 0, -0.1], axis: [0, 1, 0], coordinates: [q{k}]}}   # {}",
            "padding ".repeat(19)
        )
        .unwrap();
    }
    assert!(text.len() > 1 << 20, "{} bytes", text.len());
    check_input(&model_reader(), text.as_bytes()).unwrap();
}

/// Aliases that would expand to 10⁹ nodes ("billion laughs") are refused by the parser's
/// budget, before the expansion is allocated.
#[test]
fn alias_expansion_claiming_a_gigabyte_is_refused() {
    let mut text = String::from(
        "vdyn: 1\nname: laughs\nl0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n",
    );
    for k in 1..10 {
        let p = k - 1;
        writeln!(
            text,
            "l{k}: &l{k} [*l{p}, *l{p}, *l{p}, *l{p}, *l{p}, *l{p}, *l{p}, *l{p}, *l{p}, *l{p}]"
        )
        .unwrap();
    }
    text.push_str("bodies: *l9\n");
    let (outcome, largest) = largest_allocation(|| read_model(text.as_bytes()));
    let err = outcome.expect_err("a billion laughs is not a model");
    assert!(largest < 1 << 24, "{largest}-byte allocation ({err})");
    check_input(&model_reader(), text.as_bytes()).unwrap();
}

/// The tree check walks each body up once (found by the 1 MB chain above, which took 1.4 s
/// when every walk went to the ground): a cycle behind a body that reaches the ground is still
/// found, and named from where the walk entered it.
#[test]
fn joint_cycle_found_by_the_linear_tree_walk() {
    let body = |n: &str| {
        format!("  - {{name: {n}, mass: 1, com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]}}\n")
    };
    let joint = |n: &str, p: &str, c: &str| {
        format!("  - {{name: {n}, type: revolute, parent: {p}, child: {c}, origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [q_{n}]}}\n")
    };
    let text = format!(
        "vdyn: 1\nname: cyclic\ngravity: [0, 0, -9.81]\n\
         integrator: {{dt: 0.001, max_iterations: 4, tolerance: 1.0e-9}}\nbodies:\n{}{}{}{}joints:\n{}{}{}{}",
        body("a"),
        body("b"),
        body("c"),
        body("d"),
        joint("ja", "ground", "a"),
        joint("jb", "a", "b"),
        joint("jc", "d", "c"),
        joint("jd", "c", "d"),
    );
    let err = read_model(text.as_bytes()).unwrap_err();
    assert!(
        err.contains("joints[2].parent: joint `jc`") && err.contains("form a cycle (c <- d <- c)"),
        "{err}"
    );
}

/// A model naming a device as its table or tyre file (`/dev/zero`, endless) gets an error
/// at once instead of reading until memory runs out.
#[cfg(unix)]
#[test]
fn model_naming_a_device_as_a_file_is_refused() {
    for (model, file) in [
        ("macro_linear", "tables/macro_linear.csv"),
        ("tyre_rig", "tyres/truck_195_75R16C.tir"),
    ] {
        let text = std::fs::read_to_string(models_dir().join(format!("{model}.yaml"))).unwrap();
        assert!(text.contains(file));
        let text = text.replace(file, "/dev/zero");
        let (outcome, largest) = largest_allocation(|| read_model(text.as_bytes()));
        let err = outcome.unwrap_err();
        // The model loader refuses a tyre path that is not a file itself; a table reaches the
        // table reader, which refuses it.
        assert!(
            err.contains("/dev/zero")
                && (err.contains("not a regular file") || err.contains("not found")),
            "{err}"
        );
        assert!(largest < 1 << 24, "{largest}-byte allocation");
    }
}
