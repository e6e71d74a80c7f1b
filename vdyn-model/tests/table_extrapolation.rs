//! The model option `extrapolate: linear | clamp | error` of tables (DESIGN §3, issue 11): the
//! loader's checks with file:line:column, and what the generic solver does beyond a table's
//! range in each mode, on models/macro_linear.yaml (a block on a linear macro-joint table over
//! s ∈ [-1, 1]) against its prismatic twin models/prismatic_line.yaml.

use std::path::{Path, PathBuf};

use vdyn_formulation::dynamics::Dynamics;
use vdyn_formulation::error::SolverError;
use vdyn_formulation::table::Extrapolation;
use vdyn_formulation::GenericSimulation;
use vdyn_model::{load_model_str, ModelFileError};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../models")
}

/// models/<name>.yaml with `replace` (pattern, replacement) applied to its text.
fn load(
    name: &str,
    replace: (&str, &str),
) -> Result<vdyn_formulation::model::Model, ModelFileError> {
    let path = models_dir().join(format!("{name}.yaml"));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains(replace.0),
        "{name}.yaml has no `{}`",
        replace.0
    );
    load_model_str(&text.replace(replace.0, replace.1), &path, &models_dir())
}

const TABLE_KEY: &str = "table: tables/macro_linear.csv}";

/// The line of models/macro_linear.yaml the macro joint's `table:` key is on (1-based).
fn table_key_line() -> u64 {
    let text = std::fs::read_to_string(models_dir().join("macro_linear.yaml")).unwrap();
    let line = text.lines().position(|l| l.contains(TABLE_KEY)).unwrap();
    line as u64 + 1
}

/// The block pushed from s = 0.9 at 10 m/s along the line: it leaves the table's range [-1, 1]
/// after about 10 ms, reaches s ≈ 1.3 and comes back on the spring after about 0.2 s. Steps until `t_end` or an
/// error; the trajectory of s.
fn push_beyond(
    model: vdyn_formulation::model::Model,
    t_end: f64,
) -> (GenericSimulation, Vec<f64>, Option<SolverError>) {
    let mut sim = GenericSimulation::new(model, 0.0, &[0.9], &[10.0], &[]).unwrap();
    let mut s = vec![sim.q()[0]];
    while sim.time() < t_end - 1e-12 {
        if let Err(e) = sim.step(&[]) {
            return (sim, s, Some(e));
        }
        s.push(sim.q()[0]);
    }
    (sim, s, None)
}

#[test]
fn linear_extrapolation_runs_a_macro_joint_beyond_its_table_exactly_as_its_prismatic_twin() {
    let macro_model = load("macro_linear", (TABLE_KEY, TABLE_KEY)).unwrap();
    let prismatic = load("prismatic_line", ("[s]", "[s]")).unwrap();
    let (sim, s_macro, error) = push_beyond(macro_model, 0.3);
    assert!(error.is_none(), "{error:?}");
    let (_, s_prismatic, error) = push_beyond(prismatic, 0.3);
    assert!(error.is_none(), "{error:?}");
    let furthest = s_macro.iter().cloned().fold(f64::MIN, f64::max);
    assert!(
        furthest > 1.05,
        "the block did not leave the table's range (s ≤ {furthest})"
    );
    let deviation = s_macro
        .iter()
        .zip(&s_prismatic)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "s up to {furthest:.3} m beyond the table's 1 m; macro vs prismatic {deviation:.2e} m"
    );
    assert!(
        deviation < 1e-9,
        "macro and prismatic differ by {deviation:e} m"
    );
    let exits = sim.table_range_exits();
    assert_eq!(exits.len(), 1);
    assert_eq!(exits[0].0, "line");
    assert!(exits[0].1 > 10, "{exits:?}");
    assert_eq!(exits[0].1, sim.table_clamps());
}

#[test]
fn error_mode_stops_the_run_naming_the_table_and_the_coordinate() {
    let model = load(
        "macro_linear",
        (
            TABLE_KEY,
            "table: tables/macro_linear.csv, extrapolate: error}",
        ),
    )
    .unwrap();
    let joint = &model.joints[0];
    match &joint.kind {
        vdyn_formulation::model::JointKind::Macro(m) => {
            assert_eq!(m.table.extrapolation(), Extrapolation::Error)
        }
        other => panic!("not a macro-joint: {other:?}"),
    }
    let (sim, s, error) = push_beyond(model, 0.3);
    let error = error.expect("the run went beyond the table without stopping");
    match &error {
        SolverError::TableRange {
            table,
            variable,
            value,
            min,
            max,
            ..
        } => {
            assert_eq!((table.as_str(), variable.as_str()), ("line", "s"));
            assert!(*value > 1.0 && *value < 1.2, "s = {value}");
            assert_eq!((*min, *max), (-1.0, 1.0));
        }
        other => panic!("not a table range error: {other}"),
    }
    let message = error.to_string();
    assert!(
        message.contains("`line`")
            && message.contains("s = 1.")
            && message.contains("extrapolate: error"),
        "{message}"
    );
    // The state is the last one inside: the step that left the range was not committed.
    assert!(*s.last().unwrap() <= 1.0, "{s:?}");
    assert!(sim.time() > 0.0 && sim.time() < 0.1, "t = {}", sim.time());
}

#[test]
fn clamp_on_a_macro_joint_table_is_refused_with_its_place_and_reason() {
    let error = load(
        "macro_linear",
        (
            TABLE_KEY,
            "table: tables/macro_linear.csv, extrapolate: clamp}",
        ),
    )
    .unwrap_err();
    let message = error.to_string();
    assert!(message.contains("macro_linear.yaml"), "{message}");
    assert_eq!(error.line(), Some(table_key_line()), "{message}");
    assert!(error.column().is_some(), "{message}");
    assert!(
        message.contains("extrapolate: clamp") && message.contains("singular"),
        "{message}"
    );
}

#[test]
fn an_unknown_extrapolation_is_refused_with_its_place() {
    let error = load(
        "macro_linear",
        (
            TABLE_KEY,
            "table: tables/macro_linear.csv, extrapolate: cubic}",
        ),
    )
    .unwrap_err();
    let message = error.to_string();
    assert_eq!(error.line(), Some(table_key_line()), "{message}");
    assert!(
        message.contains("unknown extrapolation `cubic`")
            && message.contains("linear, clamp, error"),
        "{message}"
    );
}

/// `clamp` on a force-law or signal-map table is allowed: the truck's front spring law clamped
/// and its steering map in `error` mode load with those modes (and the others stay linear).
#[test]
fn clamp_and_error_load_on_force_and_signal_tables() {
    let path = models_dir().join("truck.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let spring = "force: {table: tables/truck_front_spring.csv}";
    let steer = "table: tables/truck_steer_left.csv";
    assert!(
        text.contains(spring) && text.contains(steer),
        "truck.yaml changed"
    );
    let text = text
        .replace(
            spring,
            "force: {table: tables/truck_front_spring.csv, extrapolate: clamp}",
        )
        .replace(
            steer,
            "table: tables/truck_steer_left.csv, extrapolate: error",
        );
    let model = load_model_str(&text, &path, &models_dir()).unwrap();
    let mut modes = Vec::new();
    model.for_each_table(|name, table| modes.push((name.to_string(), table.extrapolation())));
    assert!(modes.len() >= 10, "{modes:?}");
    for (name, mode) in &modes {
        let expected = match name.as_str() {
            "spring_fl" | "spring_fr" => Extrapolation::Clamp,
            "steer_fl" => Extrapolation::Error,
            _ => Extrapolation::Linear,
        };
        assert_eq!(*mode, expected, "table of `{name}`");
    }
    assert_eq!(
        modes
            .iter()
            .filter(|(_, m)| *m == Extrapolation::Clamp)
            .count(),
        2,
        "{modes:?}"
    );
}
