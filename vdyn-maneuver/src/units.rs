//! The unit of every number of the metrics JSON `vdyn sim --metrics` writes: its `units`
//! object (`{"metrics.yaw_rate.gain": "1/s", ...}`, one entry per numeric key path, `[]` for
//! a list's elements, `*` for a key named by the model: a table, a compared signal) and
//! `docs/metrics.md`, both from the tables here. A test checks that every numeric key of
//! every maneuver's metrics has a unit.

use serde_json::{Map, Value};

use crate::ManeuverMetrics;

/// Where `docs/metrics.md` lives, relative to the workspace root, and how to refresh it.
pub const MARKDOWN_PATH: &str = "docs/metrics.md";
pub const REFRESH_COMMAND: &str =
    "cargo run --release -p vdyn-maneuver --example metrics_reference";

/// A key path of the metrics JSON, its unit (`1`: dimensionless, `count`: a number of
/// things) and what it is.
pub type UnitEntry = (&'static str, &'static str, &'static str);

/// The run's fields, beside `metrics` (written by `vdyn sim --metrics` for every maneuver).
pub const RUN_UNITS: &[UnitEntry] = &[
    (
        "t_stop",
        "s",
        "Time of the last row (the end of the run, or where it stopped).",
    ),
    ("steps", "count", "Accepted integration steps."),
    (
        "max_newton_iterations",
        "count",
        "Most Newton iterations one step took.",
    ),
    (
        "unconverged_steps",
        "count",
        "Steps whose Newton iterations did not converge.",
    ),
    (
        "recovered_steps",
        "count",
        "Steps recovered by halved substeps (step recovery).",
    ),
    (
        "table_clamps",
        "count",
        "Table evaluations outside their range, all tables.",
    ),
    (
        "table_range_exits.*",
        "count",
        "Evaluations outside its range, per table (by element).",
    ),
    (
        "steering_ratio",
        "rad/rad",
        "Overall steering ratio dSWA/dδ at centre.",
    ),
    (
        "wheelbase",
        "m",
        "Distance along the chassis x between the steered and the other wheels.",
    ),
    (
        "mass_eff",
        "kg",
        "Mass plus the wheels' spin inertias over their rolling radii squared.",
    ),
    ("events[].t_start", "s", "When the event started."),
    (
        "events[].t_end",
        "s",
        "When it ended (null: at the end of the run).",
    ),
    (
        "events[].value",
        "rad",
        "The angle that crossed its threshold (roll, sideslip, β).",
    ),
    (
        "comparison.*.rmse",
        "unit of the signal",
        "RMS error of the signal against the compared run.",
    ),
    (
        "comparison.*.nrmse",
        "1",
        "RMSE over the measurement's range (max − min).",
    ),
    (
        "comparison.*.samples",
        "count",
        "Measurement samples compared.",
    ),
    (
        "comparison.*.span",
        "s",
        "The common time span [start, end].",
    ),
    (
        "diagnostics.iterations",
        "count",
        "A failed run: Newton iterations of the failing step.",
    ),
    (
        "diagnostics.residual_norm",
        "N or N m",
        "A failed run: ‖f‖∞ of the last residual evaluated.",
    ),
    ("energy.t", "s", "Time of the energy ledger's last sample."),
    ("energy.E0", "J", "Energy T + V at the start."),
    ("energy.E_kin", "J", "Kinetic energy at the end."),
    (
        "energy.E_pot",
        "J",
        "Potential energy (gravity, springs) at the end.",
    ),
    ("energy.W_dampers", "J", "Work of the dampers."),
    ("energy.W_tyres", "J", "Work of the tyres."),
    ("energy.W_aero", "J", "Work of the aerodynamic drag."),
    ("energy.W_inputs", "J", "Work of the input torques."),
    (
        "energy.W_actuators",
        "J",
        "Work of the rheonomic (prescribed) motions.",
    ),
    ("energy.residual", "J", "E − E0 − W at the end."),
    (
        "energy.max_abs_residual",
        "J",
        "Largest |residual| over the run.",
    ),
];

/// `metrics` of a step steer (ISO 7401).
pub const STEP_STEER_UNITS: &[UnitEntry] = &[
    ("metrics.speed", "m/s", "Speed held."),
    (
        "metrics.swa_initial",
        "rad",
        "Steering-wheel angle before the step.",
    ),
    (
        "metrics.swa_final",
        "rad",
        "Steering-wheel angle over the steady-state window.",
    ),
    (
        "metrics.t_swa_50",
        "s",
        "When the SWA passes 50 % of its change (ISO 7401 time origin).",
    ),
    (
        "metrics.swa_rise_time",
        "s",
        "SWA rise time, 10 % to 90 % of the change.",
    ),
    (
        "metrics.steady_window",
        "s",
        "The steady-state window [start, end].",
    ),
    (
        "metrics.yaw_rate.initial",
        "rad/s",
        "Yaw rate before the step.",
    ),
    (
        "metrics.yaw_rate.steady_state",
        "rad/s",
        "Steady-state yaw rate.",
    ),
    (
        "metrics.yaw_rate.gain",
        "1/s",
        "Steady-state yaw-rate gain per rad of SWA.",
    ),
    (
        "metrics.yaw_rate.response_time",
        "s",
        "Yaw-rate response time (50 % input to 90 % response).",
    ),
    (
        "metrics.yaw_rate.peak_response_time",
        "s",
        "Yaw-rate peak response time (null: no overshoot).",
    ),
    (
        "metrics.yaw_rate.peak",
        "rad/s",
        "Yaw-rate peak (null: no overshoot).",
    ),
    ("metrics.yaw_rate.overshoot", "1", "Yaw-rate overshoot."),
    (
        "metrics.lateral_acceleration.initial",
        "m/s²",
        "Lateral acceleration before the step.",
    ),
    (
        "metrics.lateral_acceleration.steady_state",
        "m/s²",
        "Steady-state lateral acceleration.",
    ),
    (
        "metrics.lateral_acceleration.gain",
        "m/s²/rad",
        "Steady-state lateral-acceleration gain per rad of SWA.",
    ),
    (
        "metrics.lateral_acceleration.response_time",
        "s",
        "Lateral-acceleration response time.",
    ),
    (
        "metrics.lateral_acceleration.peak_response_time",
        "s",
        "Lateral-acceleration peak response time (null: no overshoot).",
    ),
    (
        "metrics.lateral_acceleration.peak",
        "m/s²",
        "Lateral-acceleration peak (null: no overshoot).",
    ),
    (
        "metrics.lateral_acceleration.overshoot",
        "1",
        "Lateral-acceleration overshoot.",
    ),
];

/// `metrics` of a ramp steer (ISO 4138).
pub const RAMP_STEER_UNITS: &[UnitEntry] = &[
    ("metrics.speed", "m/s", "Speed held."),
    (
        "metrics.steering_ratio",
        "rad/rad",
        "Overall steering ratio used for the road-wheel angle.",
    ),
    (
        "metrics.wheelbase",
        "m",
        "Wheelbase used for the Ackermann part.",
    ),
    (
        "metrics.linear_limit",
        "m/s²",
        "The |ay| bound of the linear range actually used.",
    ),
    (
        "metrics.linear_samples",
        "count",
        "Samples in the linear-range fit.",
    ),
    (
        "metrics.swa_gradient",
        "rad/(m/s²)",
        "Steering-wheel angle gradient dSWA/day.",
    ),
    (
        "metrics.steer_gradient",
        "rad/(m/s²)",
        "Road-wheel steer-angle gradient dδ/day.",
    ),
    (
        "metrics.ackermann_gradient",
        "rad/(m/s²)",
        "Kinematic (Ackermann) part L dρ/day.",
    ),
    (
        "metrics.understeer_gradient",
        "rad/(m/s²)",
        "Understeer gradient K_us; positive understeers.",
    ),
    (
        "metrics.understeer_gradient_deg_per_g",
        "deg/g",
        "Understeer gradient in deg/g.",
    ),
    (
        "metrics.swa_offset",
        "rad",
        "SWA of the linear fit at zero lateral acceleration.",
    ),
    (
        "metrics.steer_fit_rms",
        "rad",
        "RMS residual of the δ(ay) fit.",
    ),
    (
        "metrics.max_lateral_acceleration",
        "m/s²",
        "Maximum |ay| of the smoothed signal.",
    ),
    (
        "metrics.swa_at_max_lateral_acceleration",
        "rad",
        "SWA at that maximum.",
    ),
];

/// `metrics` of a sine sweep (frequency response of the yaw rate to the SWA).
pub const SINE_SWEEP_UNITS: &[UnitEntry] = &[
    ("metrics.speed", "m/s", "Speed held."),
    (
        "metrics.amplitude",
        "rad",
        "Steering-wheel angle amplitude.",
    ),
    (
        "metrics.yaw_rate.frequency",
        "Hz",
        "Frequencies, log-spaced.",
    ),
    (
        "metrics.yaw_rate.gain",
        "1/s",
        "Yaw-rate gain |H1| per rad of SWA, per frequency.",
    ),
    (
        "metrics.yaw_rate.phase_deg",
        "deg",
        "Phase arg H1, unwrapped, per frequency.",
    ),
    (
        "metrics.yaw_rate.coherence",
        "1",
        "Magnitude-squared coherence, 0..1, per frequency.",
    ),
    (
        "metrics.yaw_rate.bandwidth",
        "Hz",
        "−3 dB bandwidth (null: the gain stays within 3 dB).",
    ),
    (
        "metrics.yaw_rate.segment_duration",
        "s",
        "Welch segment length used.",
    ),
    (
        "metrics.yaw_rate.segments",
        "count",
        "Welch segments averaged.",
    ),
];

/// `metrics` of a coast-down (road-load fit `F = a + b v + c v²`).
pub const COAST_DOWN_UNITS: &[UnitEntry] = &[
    ("metrics.speed", "m/s", "Initial speed."),
    (
        "metrics.mass_eff",
        "kg",
        "Mass plus the wheels' spin inertias over their rolling radii squared.",
    ),
    ("metrics.a", "N", "Constant road load."),
    ("metrics.b", "N/(m/s)", "Linear coefficient."),
    (
        "metrics.c",
        "N/(m/s)²",
        "Quadratic (aerodynamic) coefficient.",
    ),
    (
        "metrics.standard_error",
        "N, N/(m/s), N/(m/s)²",
        "Standard errors of a, b, c.",
    ),
    ("metrics.v0", "m/s", "Fitted initial speed."),
    (
        "metrics.rmse",
        "m/s",
        "RMS difference between the fitted and the simulated speed.",
    ),
    ("metrics.samples", "count", "Samples used."),
    (
        "metrics.iterations",
        "count",
        "Levenberg–Marquardt iterations taken.",
    ),
];

/// `metrics` of a J-turn.
pub const J_TURN_UNITS: &[UnitEntry] = &[
    ("metrics.speed", "m/s", "Entry speed."),
    ("metrics.swa", "rad", "Steering-wheel angle reached."),
    ("metrics.peak_ay", "m/s²", "Peak |ay| of the CoG."),
    ("metrics.peak_roll", "rad", "Peak |roll|."),
    ("metrics.peak_yaw_rate", "rad/s", "Peak |yaw rate|."),
    (
        "metrics.peak_sideslip",
        "rad",
        "Peak |sideslip| of the CoG.",
    ),
    (
        "metrics.final_speed",
        "m/s",
        "Forward speed at the end of the run.",
    ),
];

/// `metrics` of a sine with dwell (FMVSS 126).
pub const SINE_WITH_DWELL_UNITS: &[UnitEntry] = &[
    ("metrics.speed", "m/s", "Entry speed."),
    (
        "metrics.amplitude",
        "rad",
        "Steering-wheel amplitude (positive: left first).",
    ),
    (
        "metrics.peak_yaw_rate",
        "rad/s",
        "Peak yaw rate after the steering reversal.",
    ),
    (
        "metrics.yaw_rate_ratio_1_0",
        "1",
        "Yaw rate 1.0 s after COS over the peak (FMVSS 126: ≤ 0.35).",
    ),
    (
        "metrics.yaw_rate_ratio_1_75",
        "1",
        "Yaw rate 1.75 s after COS over the peak (FMVSS 126: ≤ 0.20).",
    ),
    (
        "metrics.lateral_displacement",
        "m",
        "Lateral displacement of the CoG 1.07 s after BOS.",
    ),
    ("metrics.peak_sideslip", "rad", "Peak |sideslip| after BOS."),
];

/// `metrics` of a straight-line brake.
pub const BRAKE_UNITS: &[UnitEntry] = &[
    (
        "metrics.speed",
        "m/s",
        "Speed over ground at the start of braking.",
    ),
    ("metrics.decel_demand", "m/s²", "Deceleration demand."),
    (
        "metrics.stopping_distance",
        "m",
        "Distance from the start of braking to the end of the run.",
    ),
    (
        "metrics.stopping_time",
        "s",
        "Time from the start of braking to the end of the run.",
    ),
    (
        "metrics.mfdd",
        "m/s²",
        "Mean fully developed deceleration (ECE R13).",
    ),
    (
        "metrics.yaw_deviation",
        "rad",
        "Yaw angle change from the start of braking at the end (positive: left).",
    ),
    (
        "metrics.max_yaw_deviation",
        "rad",
        "Largest |yaw change| during braking.",
    ),
    (
        "metrics.lateral_deviation",
        "m",
        "Lateral deviation of the CoG from the initial heading (positive: left).",
    ),
    (
        "metrics.final_speed",
        "m/s",
        "Speed over ground at the end.",
    ),
];

/// `metrics` of a replay with `--compare`: per compared signal.
pub const REPLAY_UNITS: &[UnitEntry] = &[
    (
        "metrics.*.rmse",
        "unit of the signal",
        "RMS error of the signal.",
    ),
    ("metrics.*.nrmse", "1", "RMSE over the measurement's range."),
    (
        "metrics.*.samples",
        "count",
        "Measurement samples compared.",
    ),
    ("metrics.*.span", "s", "The common time span [start, end]."),
];

/// Every maneuver's table, by the maneuver's name, for the reference.
pub const MANEUVER_UNITS: &[(&str, &[UnitEntry])] = &[
    ("step_steer", STEP_STEER_UNITS),
    ("ramp_steer", RAMP_STEER_UNITS),
    ("sine_sweep", SINE_SWEEP_UNITS),
    ("coast_down", COAST_DOWN_UNITS),
    ("j_turn", J_TURN_UNITS),
    ("sine_with_dwell", SINE_WITH_DWELL_UNITS),
    ("brake", BRAKE_UNITS),
    ("replay", REPLAY_UNITS),
];

impl ManeuverMetrics {
    /// The units of this maneuver's `metrics` keys (paths from the JSON's top level).
    pub fn units(&self) -> &'static [UnitEntry] {
        match self {
            ManeuverMetrics::CoastDown(_) => COAST_DOWN_UNITS,
            ManeuverMetrics::StepSteer(_) => STEP_STEER_UNITS,
            ManeuverMetrics::RampSteer(_) => RAMP_STEER_UNITS,
            ManeuverMetrics::SineSweep(_) => SINE_SWEEP_UNITS,
            ManeuverMetrics::JTurn(_) => J_TURN_UNITS,
            ManeuverMetrics::SineWithDwell(_) => SINE_WITH_DWELL_UNITS,
            ManeuverMetrics::Brake(_) => BRAKE_UNITS,
            ManeuverMetrics::Replay(_) => REPLAY_UNITS,
        }
    }
}

/// The `units` object of a metrics JSON: the run's fields and the maneuver's metrics.
pub fn units_object(metrics: Option<&ManeuverMetrics>) -> Value {
    let mut units = Map::new();
    for (path, unit, _) in RUN_UNITS
        .iter()
        .chain(metrics.map_or(&[][..], |m| m.units()))
    {
        units.insert((*path).to_string(), Value::String((*unit).to_string()));
    }
    Value::Object(units)
}

/// The paths of the numbers in `json` (outside `units`) that `units` gives no unit for.
pub fn numbers_without_unit(json: &Value, units: &Value) -> Vec<String> {
    fn matches(pattern: &str, path: &str) -> bool {
        let (p, q): (Vec<&str>, Vec<&str>) =
            (pattern.split('.').collect(), path.split('.').collect());
        p.len() == q.len()
            && p.iter()
                .zip(&q)
                .all(|(a, b)| *a == *b || (a.starts_with('*') && b.ends_with(&a[1..])))
    }
    fn walk(value: &Value, path: &str, out: &mut Vec<String>) {
        match value {
            Value::Number(_) => out.push(path.to_string()),
            Value::Array(items) => {
                // A list of numbers is one key (`steady_window`, `frequency`); a list of
                // objects is `key[].field`.
                for item in items {
                    match item {
                        Value::Number(_) => {
                            out.push(path.to_string());
                            break;
                        }
                        other => walk(other, &format!("{path}[]"), out),
                    }
                }
            }
            Value::Object(map) => {
                for (k, v) in map {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(v, &p, out);
                }
            }
            _ => {}
        }
    }
    let mut paths = Vec::new();
    if let Value::Object(map) = json {
        for (k, v) in map {
            if k != "units" {
                walk(v, k, &mut paths);
            }
        }
    }
    let patterns: Vec<&str> = units
        .as_object()
        .map(|u| u.keys().map(String::as_str).collect())
        .unwrap_or_default();
    paths.sort();
    paths.dedup();
    paths
        .into_iter()
        .filter(|p| !patterns.iter().any(|pattern| matches(pattern, p)))
        .collect()
}

/// `docs/metrics.md`: the tables above.
pub fn markdown() -> String {
    let mut out = String::from("# The metrics JSON\n\n");
    out.push_str(&format!(
        "<!-- Generated from vdyn-maneuver/src/units.rs by `{REFRESH_COMMAND}`; do not edit. -->\n\n"
    ));
    out.push_str(
        "`vdyn sim MODEL MANEUVER --metrics FILE` writes the run's summary and the maneuver's \
         metrics as JSON. Its `units` object gives the unit of every number in it, keyed by \
         the number's path (`metrics.yaw_rate.gain`; `[]`: each element of a list; `*`: a \
         key named by the model or the run, such as a table or a compared signal; a list of \
         numbers has one unit). SI units and radians, except where a key says `_deg` or \
         `deg_per_g`; `1` is dimensionless, `count` a number of things, `output` the unit of \
         the response in question.\n\n",
    );
    let table = |out: &mut String, entries: &[UnitEntry]| {
        out.push_str("| Key | Unit | Meaning |\n| --- | --- | --- |\n");
        for (path, unit, meaning) in entries {
            out.push_str(&format!("| `{path}` | {unit} | {meaning} |\n"));
        }
        out.push('\n');
    };
    out.push_str("## Every run\n\n");
    table(&mut out, RUN_UNITS);
    for (name, entries) in MANEUVER_UNITS {
        out.push_str(&format!("## `{name}`\n\n"));
        table(&mut out, entries);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{
        CoastDown, Comparison, FrequencyResponse, RampSteerMetrics, StepResponse, StepSteerMetrics,
    };
    use crate::{brake, coast_down, j_turn, ramp_steer, sine_sweep, sine_with_dwell, step_steer};

    /// One report of every maneuver, every optional number present (a new field fails to
    /// compile here until it is added, and then fails the test until it has a unit).
    fn every_maneuver() -> Vec<ManeuverMetrics> {
        let response = StepResponse {
            initial: 0.0,
            steady_state: 0.2,
            gain: 0.3,
            response_time: 0.25,
            peak_response_time: Some(0.4),
            peak: Some(0.22),
            overshoot: 0.1,
        };
        let comparison = Comparison {
            rmse: 0.5,
            nrmse: Some(0.1),
            samples: 3,
            span: [0.0, 2.0],
        };
        vec![
            ManeuverMetrics::CoastDown(coast_down::CoastDownReport {
                speed: 27.0,
                mass_eff: 3000.0,
                road_load: CoastDown {
                    a: 100.0,
                    b: 0.1,
                    c: 0.9,
                    standard_error: [1.0, 0.01, 0.001],
                    v0: 27.0,
                    rmse: 0.01,
                    samples: 100,
                    iterations: 5,
                },
            }),
            ManeuverMetrics::StepSteer(step_steer::StepSteerReport {
                speed: 22.0,
                metrics: StepSteerMetrics {
                    swa_initial: 0.0,
                    swa_final: 0.4,
                    t_swa_50: 1.1,
                    swa_rise_time: 0.2,
                    steady_window: [2.0, 3.0],
                    yaw_rate: response,
                    lateral_acceleration: response,
                },
            }),
            ManeuverMetrics::RampSteer(ramp_steer::RampSteerReport {
                speed: 27.0,
                steering_ratio: 20.0,
                wheelbase: 3.0,
                metrics: RampSteerMetrics {
                    linear_limit: 4.0,
                    linear_samples: 100,
                    swa_gradient: 0.1,
                    steer_gradient: 0.005,
                    ackermann_gradient: 0.001,
                    understeer_gradient: 0.004,
                    understeer_gradient_deg_per_g: 2.2,
                    swa_offset: 0.0,
                    steer_fit_rms: 1e-4,
                    max_lateral_acceleration: 7.0,
                    swa_at_max_lateral_acceleration: 3.0,
                },
            }),
            ManeuverMetrics::SineSweep(sine_sweep::SineSweepReport {
                speed: 22.0,
                amplitude: 0.3,
                yaw_rate: FrequencyResponse {
                    frequency: vec![0.2, 1.0],
                    gain: vec![0.3, 0.2],
                    phase_deg: vec![-5.0, -40.0],
                    coherence: vec![1.0, 0.99],
                    bandwidth: Some(1.5),
                    segment_duration: 10.0,
                    segments: 3,
                },
            }),
            ManeuverMetrics::JTurn(j_turn::JTurnReport {
                speed: 20.0,
                swa: 3.0,
                peak_ay: 7.0,
                peak_roll: 0.1,
                peak_yaw_rate: 0.5,
                peak_sideslip: 0.05,
                final_speed: 18.0,
            }),
            ManeuverMetrics::SineWithDwell(sine_with_dwell::SineWithDwellReport {
                speed: 22.0,
                amplitude: 3.0,
                peak_yaw_rate: 0.6,
                yaw_rate_ratio_1_0: 0.1,
                yaw_rate_ratio_1_75: 0.05,
                lateral_displacement: 2.5,
                peak_sideslip: 0.05,
            }),
            ManeuverMetrics::Brake(brake::BrakeReport {
                speed: 27.0,
                decel_demand: 6.0,
                stopping_distance: 60.0,
                stopping_time: 4.5,
                mfdd: 6.0,
                yaw_deviation: 0.01,
                max_yaw_deviation: 0.02,
                lateral_deviation: 0.1,
                final_speed: 0.0,
            }),
            ManeuverMetrics::Replay([("yaw_rate".to_string(), comparison)].into()),
        ]
    }

    #[test]
    fn every_number_of_every_maneuvers_metrics_has_a_unit() {
        for metrics in every_maneuver() {
            let json = serde_json::json!({ "metrics": metrics });
            let units = units_object(Some(&metrics));
            let missing = numbers_without_unit(&json, &units);
            assert!(
                missing.is_empty(),
                "no unit in vdyn-maneuver/src/units.rs for {missing:?}"
            );
            // And no unit for a key that is not there (a renamed field).
            for (path, _, _) in metrics.units() {
                let found = numbers_without_unit(&json, &serde_json::json!({}));
                assert!(
                    found
                        .iter()
                        .any(|p| p.split('.').count() == path.split('.').count()
                            && p.split('.')
                                .zip(path.split('.'))
                                .all(|(a, b)| a == b || b == "*")),
                    "{path} is not a key of {json}"
                );
            }
        }
    }

    #[test]
    fn a_failed_runs_diagnostics_have_units() {
        let diagnostics = crate::sink::StepDiagnostics {
            kind: "diverged",
            iterations: Some(4),
            residual_norm: Some(1.0e6),
            coordinate: Some("z".into()),
            what: None,
        };
        let json = serde_json::json!({"t_stop": 1.0, "steps": 3, "diagnostics": diagnostics});
        assert_eq!(
            numbers_without_unit(&json, &units_object(None)),
            Vec::<String>::new()
        );
    }

    #[test]
    fn a_number_without_a_unit_is_found() {
        let json = serde_json::json!({"t_stop": 1.0, "metrics": {"speed": 2.0, "new_thing": 3.0},
            "events": [{"kind": "rollover", "t_start": 1.0, "t_end": null, "value": 0.8}],
            "table_range_exits": {"spring_fl": 3}});
        let units = units_object(None);
        assert_eq!(
            numbers_without_unit(&json, &units),
            vec!["metrics.new_thing".to_string(), "metrics.speed".to_string()]
        );
    }

    #[test]
    fn the_checked_in_metrics_reference_is_fresh() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(MARKDOWN_PATH);
        let on_disk = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            on_disk == markdown(),
            "{MARKDOWN_PATH} is stale: regenerate it with `{REFRESH_COMMAND}`"
        );
    }
}
