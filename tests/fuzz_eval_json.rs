//! Fuzzing the `vdyn eval` state file (method in vdyn-runtime/tests/support/fuzz.rs): mutated
//! state JSON is read by the CLI's own reader (`src/cmd/eval.rs`, compiled into this test) for
//! models with 1, 2 coordinates and an input, then evaluated as `vdyn eval` does: no panic, no
//! input up to 1 MB taking over 1 s, no allocation beyond what the text holds.

#[path = "../vdyn-runtime/tests/support/fuzz.rs"]
mod fuzz_support;

/// The CLI's reader of state files, as the binary compiles it (its `super::CmdError` is this
/// crate's).
#[path = "../src/cmd/eval.rs"]
#[allow(dead_code)]
mod eval;
type CmdError = Box<dyn std::error::Error>;

use std::path::{Path, PathBuf};

use eval::StateFile;
use fuzz_support::{check_input, check_regressions, fuzz, Reader};
use vdyn_formulation::model::Model;
use vdyn_formulation::{evaluate, Data};

#[global_allocator]
static ALLOCATOR: fuzz_support::LargestAllocation = fuzz_support::LargestAllocation;

const CASES: u32 = 3000;

const JSON_TOKENS: &[&str] = &[
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"q\": [0.1], ",
    "\"qd\": [], ",
    "\"t\": 1e999, ",
    "\"t\": -0, ",
    "\"inputs\": {\"drive_torque\": 1e308}, ",
    "\"input_rates\": {\"drive_torque\": -1e308}, ",
    "\"inputs\": {\"nope\": 1}, ",
    "\"extra\": null, ",
    "null",
    "NaN",
    "Infinity",
    "\"\\ud800\"",
    "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[",
];

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

fn models() -> Vec<Model> {
    ["pendulum", "double_pendulum", "driven_cart"]
        .iter()
        .map(|m| vdyn_model::load_model(&models_dir().join(format!("{m}.yaml"))).unwrap())
        .collect()
}

thread_local! {
    static STATE_FILE: PathBuf = std::env::temp_dir().join(format!(
        "vdyn-fuzz-{}-{:?}.json",
        std::process::id(),
        std::thread::current().id()
    ));
}

/// What `vdyn eval` does with a state file, for each model: read it, then evaluate M, Q, K, C.
fn read_state(models: &[Model], bytes: &[u8]) -> Result<(), String> {
    STATE_FILE.with(|file| {
        std::fs::write(file, bytes).unwrap();
        let mut outcome = Ok(());
        for model in models {
            outcome = (|| -> Result<(), CmdError> {
                let state = StateFile::read(file, model)?;
                let mut data = Data::new(model)?;
                let inputs = state.input_samples(model);
                evaluate(model, &mut data, state.t, &state.q, &state.qd, &inputs)?;
                Ok(())
            })()
            .map_err(|e| e.to_string());
        }
        outcome
    })
}

fn seeds() -> Vec<Vec<u8>> {
    [
        r#"{"t": 0.0, "q": [0.3], "qd": [1.3], "inputs": {}}"#,
        r#"{"q": [0.01, -0.02], "qd": [0.1, 0.2]}"#,
        r#"{"t": 2.5, "q": [0.5, 0.1], "qd": [-1.0, 3.0], "inputs": {"drive_torque": 12.5}, "input_rates": {"drive_torque": 0.5}}"#,
        "{\n  \"t\": 0.0,\n  \"q\": [\n    1.0e-3,\n    -2.5e+1\n  ],\n  \"qd\": [\n    0,\n    0\n  ]\n}\n",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect()
}

#[test]
fn fuzz_eval_state_json() {
    let models = models();
    let read = |bytes: &[u8]| read_state(&models, bytes);
    let reader = Reader {
        name: "eval_json",
        seeds: seeds(),
        dictionary: JSON_TOKENS,
        read: &read,
    };
    fuzz(&reader, CASES);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions/eval_json");
    let n = check_regressions(&reader, &dir);
    eprintln!("{n} kept inputs replayed");

    // 1 MB: a state with a long `q` (refused: wrong length) and deep whitespace.
    let mut big = String::from("{\"t\": 0, \"qd\": [0], \"q\": [");
    while big.len() < 1 << 20 {
        big.push_str("0.125, ");
    }
    big.push_str("0]}");
    check_input(&reader, big.as_bytes()).unwrap();
    assert!(read_state(&models, big.as_bytes()).is_err());
}
