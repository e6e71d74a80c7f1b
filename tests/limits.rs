//! The limits suite (issue 11 item 7), end to end on the `vdyn` binary, release mode: hard
//! maneuvers on the truck must run to their end (or, once vehicle events exist, to a named
//! event), never stop on a matrix failure, leave their rows on disk and no NaN in them. The
//! first case is the one that failed before issue 11: a step steer at 120 km/h with 270° at
//! the wheel, which stopped at 4.6 s with a singular mass matrix (the rear axle's macro-joint
//! table clamped: zero slopes, an empty column of `M`) and wrote no CSV; it now rolls over
//! and stops at that event.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn vdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("vdyn runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-limits-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The CSV's header and rows (comment lines, `# stopped: …`, left out).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or_else(|e| panic!("{v:?}: {e}")))
                .collect()
        })
        .collect();
    (header, rows)
}

/// The truck at 120 km/h with 270° at the wheel rolls over (it lifts its front left tyre
/// first): by default the run stops at the rollover event, a successful run that ended early,
/// its rows up to the event on disk; with `--stop-on none` it goes on to the end of the
/// maneuver or to the Cardan singularity of the chassis angles, never to a matrix failure.
fn step_steer_120_kmh_270_deg(solver: &str, stop_on: Option<&str>) {
    let dir = scratch(&format!("{solver}-{}", stop_on.unwrap_or("default")));
    let csv = dir.join("run.csv");
    let metrics = dir.join("run.json");
    let mut args = vec![
        "sim",
        "models/truck.yaml",
        "step-steer",
        "--speed",
        "120",
        "--swa",
        "270",
        "--solver",
        solver,
        "-o",
        csv.to_str().unwrap(),
        "--metrics",
        metrics.to_str().unwrap(),
    ];
    if let Some(s) = stop_on {
        args.extend(["--stop-on", s]);
    }
    let out = vdyn(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{solver}: {stderr}");
    assert!(!stderr.contains("singular matrix"), "{solver}: {stderr}");
    assert!(!stderr.contains("is singular"), "{solver}: {stderr}");

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(json["failed"], false, "{json}");
    assert_eq!(json["unconverged_steps"], 0, "{json}");
    let t_stop = json["t_stop"].as_f64().unwrap();
    let events = json["events"].as_array().expect("an events list");
    let first = |kind: &str| events.iter().find(|e| e["kind"] == kind);
    let lift_of = |tyre: &str| {
        events
            .iter()
            .find(|e| e["kind"] == "wheel_lift" && e["element"] == tyre)
            .and_then(|e| e["t_start"].as_f64())
            .unwrap_or_else(|| panic!("no wheel lift of {tyre}: {json}"))
    };
    let rollover = first("rollover").unwrap_or_else(|| panic!("no rollover: {json}"));
    let t_rollover = rollover["t_start"].as_f64().unwrap();
    // The inner (left) side of the left turn lifts, the rear axle's tyres first (its roll
    // stiffness is the larger), the front left last (at 4.40 s): the whole left side in the
    // air is the rollover, held up to 50 ms after the front left's load went to zero.
    let t_front = lift_of("tyre_fl");
    for rear in ["tyre_rl_outer", "tyre_rl_inner"] {
        assert!(lift_of(rear) < t_front, "{json}");
    }
    assert!(
        t_front < t_rollover && t_rollover <= t_front + 0.0515,
        "{json}"
    );
    assert!(
        stderr.contains("event wheel_lift of `tyre_fl` at t = "),
        "{stderr}"
    );
    assert!(stderr.contains("event rollover at t = "), "{stderr}");

    let text = std::fs::read_to_string(&csv).unwrap();
    let (header, rows) = read_csv(&csv);
    assert_eq!(header[0], "t [s]");
    assert!(
        rows.iter().flatten().all(|v| v.is_finite()),
        "{solver}: NaN in the CSV"
    );
    let last = rows.last().unwrap()[0];
    assert!(
        (last - t_stop).abs() < 1e-9,
        "last row {last}, t_stop {t_stop}"
    );
    let roll = header.iter().position(|h| h == "roll [rad]").unwrap();
    let max_roll = rows.iter().map(|r| r[roll].abs()).fold(0.0, f64::max);
    match stop_on {
        None => {
            // Stopped at the rollover, the run's last row is the event's state.
            assert_eq!(json["stopped_at_event"], "rollover", "{json}");
            assert!((t_stop - t_rollover).abs() < 1e-9, "{json}");
            let reason = json["stop_reason"].as_str().unwrap();
            assert!(reason.starts_with("rollover at t = "), "{reason}");
            assert!(
                text.lines()
                    .last()
                    .unwrap()
                    .starts_with("# stopped: rollover at t = "),
                "{}",
                text.lines().last().unwrap()
            );
            assert!(
                stderr.contains("stopped at the event: rollover"),
                "{stderr}"
            );
            assert!(reason.contains("every tyre of one side lifted"), "{reason}");
            // On two wheels, still far from the 45° of a rollover by roll angle.
            assert!(max_roll > 0.1, "max |roll| {max_roll} rad");
            assert!(max_roll < 45f64.to_radians(), "max |roll| {max_roll} rad");
        }
        Some(_) => {
            // Past the rollover: to the end of the maneuver, or to the singularity event.
            assert!(t_stop > t_rollover, "{json}");
            match json["stopped_at_event"].as_str() {
                None => assert!(!text.contains("# stopped"), "{solver}"),
                Some(kind) => {
                    assert_eq!(kind, "cardan_singularity", "{json}");
                    assert!(first("cardan_singularity").is_some(), "{json}");
                    assert!(
                        text.lines()
                            .last()
                            .unwrap()
                            .starts_with("# stopped: cardan_singularity at t = "),
                        "{solver}"
                    );
                }
            }
            // The truck goes over (|roll| far past 45°) and the step goes on: the rear axle
            // leaves its table, counted by name, and the table continues linearly; some steps
            // at the limit need substeps, each reported.
            assert!(max_roll > 60f64.to_radians(), "max |roll| {max_roll} rad");
            assert!(
                json["table_range_exits"]["axle_r"].as_u64().unwrap() > 0,
                "{json}"
            );
            assert!(json["recovered_steps"].as_u64().unwrap() > 0, "{json}");
            assert!(stderr.contains("steps recovered by substeps"), "{stderr}");
            assert!(stderr.contains("axle_r: "), "{stderr}");
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn step_steer_120_kmh_270_deg_stops_at_rollover_generated() {
    step_steer_120_kmh_270_deg("generated", None);
}

#[test]
fn step_steer_120_kmh_270_deg_stops_at_rollover_generic() {
    step_steer_120_kmh_270_deg("generic", None);
}

#[test]
fn step_steer_120_kmh_270_deg_without_stop_never_fails_generated() {
    step_steer_120_kmh_270_deg("generated", Some("none"));
}

// ---- The other cases (issue 11 item 7): each on the generated truck and the generic solver.

/// A finished run of `vdyn sim models/truck.yaml ARGS --solver SOLVER` in `dir`: its metrics
/// JSON, CSV header and rows, and stderr, after the checks every case shares: success, no
/// matrix failure, no unconverged step, rows on disk to the stop time, no NaN.
fn run_case(
    dir: &Path,
    solver: &str,
    args: &[&str],
) -> (serde_json::Value, Vec<String>, Vec<Vec<f64>>, String) {
    let csv = dir.join(format!("{solver}.csv"));
    let metrics = dir.join(format!("{solver}.json"));
    let mut all = vec!["sim", "models/truck.yaml"];
    all.extend_from_slice(args);
    all.extend_from_slice(&[
        "--solver",
        solver,
        "-o",
        csv.to_str().unwrap(),
        "--metrics",
        metrics.to_str().unwrap(),
    ]);
    let out = vdyn(&all);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{solver} {args:?}: {stderr}");
    assert!(!stderr.contains("singular"), "{solver}: {stderr}");
    assert!(
        stderr.contains(&format!("({solver} solver)")),
        "{solver}: {stderr}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(json["failed"], false, "{json}");
    assert_eq!(json["unconverged_steps"], 0, "{json}");
    let (header, rows) = read_csv(&csv);
    assert!(rows.len() > 10, "{} rows", rows.len());
    assert!(
        rows.iter().flatten().all(|v| v.is_finite()),
        "{solver} {args:?}: NaN in the CSV"
    );
    let last = rows.last().unwrap()[0];
    let t_stop = json["t_stop"].as_f64().unwrap();
    assert!(
        (last - t_stop).abs() < 1e-9,
        "last row {last}, t_stop {t_stop}"
    );
    (json, header, rows, stderr)
}

/// The events of kind `kind` in a run's metrics JSON (`"events"`, issue 11 item 4).
fn events_of<'a>(json: &'a serde_json::Value, kind: &str) -> Vec<&'a serde_json::Value> {
    json["events"]
        .as_array()
        .expect("a vehicle's run reports its events")
        .iter()
        .filter(|e| e["kind"] == kind)
        .collect()
}

/// The column `name` (header `name [unit]`).
fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let k = header
        .iter()
        .position(|h| h.split(" [").next() == Some(name))
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[k]).collect()
}

/// The value of `y` at the first `t ≥ at`.
fn at(t: &[f64], y: &[f64], at: f64) -> f64 {
    y[t.partition_point(|&s| s < at).min(t.len() - 1)]
}

/// A road file in `dir` (the keys of a model's `road:` block).
fn road_file(dir: &Path, name: &str, yaml: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, yaml).unwrap();
    path
}

/// A Wavefront OBJ of a level road with a curb of `height` along the left side: for
/// `y ≥ y_edge` the surface rises from 0 at `x0` to `height` at `x0 + bevel` (a mountable
/// kerb's chamfer) and stays there; the curb's side face at `y_edge` is a steep strip well
/// inboard of the left wheels (the truck's left tyres run at y ≈ 0.7 .. 0.9 m). Heights on an
/// x-y grid of lines at the breaks, two triangles per cell.
fn curb_obj(path: &Path, x0: f64, bevel: f64, height: f64, y_edge: f64) {
    let xs = [-30.0, x0, x0 + bevel, 80.0];
    let ys = [-6.0, y_edge, y_edge + 0.02, 6.0];
    let z = |i: usize, j: usize| if i >= 2 && j >= 2 { height } else { 0.0 };
    let mut text = String::from("# a curb under the left wheels\n");
    for (i, x) in xs.iter().enumerate() {
        for (j, y) in ys.iter().enumerate() {
            text += &format!("v {x} {y} {}\n", z(i, j));
        }
    }
    let v = |i: usize, j: usize| i * ys.len() + j + 1;
    for i in 0..xs.len() - 1 {
        for j in 0..ys.len() - 1 {
            // counter-clockwise seen from above: normals up
            text += &format!("f {} {} {}\n", v(i, j), v(i + 1, j), v(i + 1, j + 1));
            text += &format!("f {} {} {}\n", v(i, j), v(i + 1, j + 1), v(i, j + 1));
        }
    }
    std::fs::write(path, text).unwrap();
}

/// Zero inputs for `duration` s (a coasting run: `replay` from settled straight running).
fn coasting_inputs(dir: &Path, duration: f64) -> PathBuf {
    let path = dir.join("coast.csv");
    std::fs::write(
        &path,
        format!("t,steering_wheel_angle\n0,0\n{duration},0\n"),
    )
    .unwrap();
    path
}

/// (a) 40 km/h over a 150 mm curb under the left wheels (a mesh road, `--road`): the left
/// front wheel is pushed up into its travel, the body rolls to the right as the left side
/// climbs, and the truck ends with its left wheels on the curb (roll ≈ atan(0.15 / track)).
fn curb_40_kmh(solver: &str) {
    let dir = scratch(&format!("curb-{solver}"));
    curb_obj(&dir.join("curb.obj"), 8.0, 0.15, 0.15, 0.35);
    let road = road_file(&dir, "curb.yaml", "type: mesh\nfile: curb.obj\nmu: 1.0\n");
    let inputs = coasting_inputs(&dir, 3.0);
    let (_, header, rows, _) = run_case(
        &dir,
        solver,
        &[
            "replay",
            "--speed",
            "40",
            "--inputs",
            inputs.to_str().unwrap(),
            "--road",
            road.to_str().unwrap(),
        ],
    );
    let t = column(&header, &rows, "t");
    assert!((t.last().unwrap() - 3.0).abs() < 1e-9);
    let travel = column(&header, &rows, "zbar_fl");
    let travel_right = column(&header, &rows, "zbar_fr");
    let roll = column(&header, &rows, "roll");
    let fz = column(&header, &rows, "tyre_fl_fz");
    // The strike: the left front wheel is pushed up into its travel well beyond the right's,
    // and its tyre load peaks far above the static ~11 kN.
    let peak = |x: &[f64]| x.iter().copied().fold(f64::MIN, f64::max);
    assert!(peak(&travel) > 0.04, "peak zbar_fl {}", peak(&travel));
    assert!(peak(&travel) > peak(&travel_right) + 0.03);
    assert!(
        peak(&fz) > 2.0 * fz[0],
        "peak fz {} vs {}",
        peak(&fz),
        fz[0]
    );
    // Up on the curb: the left side is 150 mm higher over a ~1.75 m track.
    let roll_on_curb = (0.15f64 / 1.745).atan();
    let final_roll = *roll.last().unwrap();
    assert!(
        (final_roll - roll_on_curb).abs() < 0.3 * roll_on_curb,
        "final roll {final_roll} rad, on the curb {roll_on_curb}"
    );
    // Before the curb (x0 = 8 m at 11 m/s) the truck runs level.
    assert!(at(&t, &roll, 0.5).abs() < 0.005);
    // The left tyres carry load on top of the curb at the end.
    assert!(*fz.last().unwrap() > 5000.0);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn curb_40_kmh_generated() {
    curb_40_kmh("generated");
}

#[test]
fn curb_40_kmh_generic() {
    curb_40_kmh("generic");
}

/// (b) µ-split braking from 80 km/h (µ 0.2 under the left wheels, 1.0 under the right),
/// 6 m/s² demand with the static axle-load split, the wheel held straight (no driver
/// correction, no ABS): the left wheels lock on 0.2, the braking forces of the right side
/// yaw the truck toward the high-µ (right) side, and it spins round (about half a turn)
/// before it stops below 1 km/h; a spin-out event will name it once vehicle events exist.
fn mu_split_braking_80_kmh(solver: &str) {
    let dir = scratch(&format!("mu-split-{solver}"));
    let road = road_file(
        &dir,
        "split.yaml",
        "type: flat\nmu: 1.0\nregions:\n  - {y_min: 0.0, mu: 0.2}\n",
    );
    let (json, header, rows, _) = run_case(
        &dir,
        solver,
        &[
            "brake",
            "--speed",
            "80",
            "--decel",
            "6",
            "--road",
            road.to_str().unwrap(),
        ],
    );
    let stop = json["stop_reason"].as_str().unwrap();
    assert!(stop.starts_with("speed below"), "{stop}");
    let m = &json["metrics"];
    let mfdd = m["mfdd"].as_f64().unwrap();
    // Between the low-µ side's limit and the high-µ side's (the spin slides on both).
    assert!(mfdd > 0.2 * 9.81 && mfdd < 9.81, "MFDD {mfdd} m/s^2");
    let distance = m["stopping_distance"].as_f64().unwrap();
    // v²/(2a) between the demand and the low-µ side's limit
    let v0 = 80.0 / 3.6;
    assert!(
        distance > v0 * v0 / (2.0 * 6.0) && distance < v0 * v0 / (2.0 * 2.0),
        "stopping distance {distance} m"
    );
    // Yaw toward the high-µ side: clockwise (negative, ISO 8855) from the start of braking.
    let t = column(&header, &rows, "t");
    let yaw = column(&header, &rows, "yaw");
    let yaw_rate = column(&header, &rows, "yaw_rate");
    let yaw0 = at(&t, &yaw, 1.0);
    assert!(
        at(&t, &yaw, 2.0) - yaw0 < -0.005,
        "{}",
        at(&t, &yaw, 2.0) - yaw0
    );
    assert!(at(&t, &yaw_rate, 1.8) < 0.0);
    assert!(m["yaw_deviation"].as_f64().unwrap() < -1.0, "{m}");
    // The spin is reported as the spin-out event (|sideslip| > 30°) and does not stop the run
    // (the default stops at rollover only). The body turns clockwise over a path that keeps
    // its direction: the velocity points to the left of the heading, sideslip positive.
    let spins = events_of(&json, "spin_out");
    assert!(!spins.is_empty(), "{}", json["events"]);
    assert!(
        spins[0]["value"].as_f64().unwrap() > 0.0,
        "{}",
        json["events"]
    );
    assert!(
        events_of(&json, "rollover").is_empty(),
        "{}",
        json["events"]
    );
    // The left (low-µ) wheels run far slower than the right ones: they lock.
    let (left, right) = (
        column(&header, &rows, "wheel_fl_speed"),
        column(&header, &rows, "wheel_fr_speed"),
    );
    assert!(at(&t, &left, 2.0) < 0.1 * at(&t, &right, 2.0));
    // Locked, not spun backwards by the brake torque while the truck still runs forward.
    let k = t.partition_point(|&s| s < 2.0);
    assert!(left[..k].iter().all(|w| *w > -1e-3));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn mu_split_braking_80_kmh_generated() {
    mu_split_braking_80_kmh("generated");
}

#[test]
fn mu_split_braking_80_kmh_generic() {
    mu_split_braking_80_kmh("generic");
}

/// (c) Full-lock steer at 10 km/h (the steering tables' end, 12.5 rad at the wheel): the
/// CoG's path radius `v/ψ̇` at the end is close to the kinematic one of the steered angles
/// there (mean Ackermann: `R_ra = L (cot δ_l + cot δ_r)/2` at the rear axle, `R = √(R_ra² +
/// b²)` at the CoG `b` ahead of it).
fn full_lock_10_kmh(solver: &str) {
    let dir = scratch(&format!("full-lock-{solver}"));
    let (json, header, rows, _) = run_case(
        &dir,
        solver,
        &["step-steer", "--speed", "10", "--full-lock"],
    );
    let swa = column(&header, &rows, "steering_wheel_angle");
    assert!(
        (swa.last().unwrap() - 12.5).abs() < 1e-9,
        "{:?}",
        swa.last()
    );
    let last = |name: &str| *column(&header, &rows, name).last().unwrap();
    let (vx, vy, r) = (last("vx"), last("vy"), last("yaw_rate"));
    let radius = vx.hypot(vy) / r;
    let wheelbase = json["wheelbase"].as_f64().unwrap();
    // CoG 1.162 m behind the front axle (models/truck.yaml, Table 1 of the seed)
    let b = wheelbase - 1.162;
    let (dl, dr) = (last("steer_fl"), last("steer_fr"));
    let r_axle = wheelbase * (1.0 / dl.tan() + 1.0 / dr.tan()) / 2.0;
    let kinematic = r_axle.hypot(b);
    assert!(
        (radius - kinematic).abs() < 0.1 * kinematic,
        "radius {radius} m, kinematic {kinematic} m (δ {dl}, {dr})"
    );
    assert!((vx - 10.0 / 3.6).abs() < 0.1, "vx {vx}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn full_lock_10_kmh_generated() {
    full_lock_10_kmh("generated");
}

#[test]
fn full_lock_10_kmh_generic() {
    full_lock_10_kmh("generic");
}

/// (d) NHTSA J-turn at 100 km/h: throttle released, 270° at 1000°/s, held. The truck
/// reaches its lateral limit (peak ay) and rolls far; the speed falls in the turn.
fn j_turn_100_kmh(solver: &str) {
    let dir = scratch(&format!("j-turn-{solver}"));
    let (json, _, _, _) = run_case(&dir, solver, &["j-turn", "--speed", "100", "--swa", "270"]);
    let stop = json["stop_reason"].as_str().unwrap();
    assert!(stop.starts_with("end of the maneuver"), "{stop}");
    let m = &json["metrics"];
    let peak_ay = m["peak_ay"].as_f64().unwrap();
    let peak_roll = m["peak_roll"].as_f64().unwrap();
    assert!(peak_ay > 5.0, "peak ay {peak_ay}");
    assert!(peak_roll > 0.1, "peak roll {peak_roll}");
    assert!(
        m["final_speed"].as_f64().unwrap() < 0.9 * 100.0 / 3.6,
        "{m}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn j_turn_100_kmh_generated() {
    j_turn_100_kmh("generated");
}

#[test]
fn j_turn_100_kmh_generic() {
    j_turn_100_kmh("generic");
}

/// (e) A spin on a low-µ road (µ 0.3). The truck understeers: a sine with dwell (FMVSS 126,
/// 270° at 80 km/h) does not spin it even on µ 0.15 (peak sideslip 0.01–0.04 rad, case
/// `sine_with_dwell_80_kmh` below). So oversteer is provoked by braking in a turn with the
/// rear wheels (ISO 7975 with `--front-share 0`): steady cornering at 60° of wheel, then
/// 3 m/s² on the rear brakes only; the rears lock, lose their side force, and the truck
/// spins: the sideslip passes 90° and the yaw turns through more than a half turn before
/// it stops. The run goes on to the stop (a spin-out event will name it once vehicle events
/// exist, issue 11 item 4).
fn spin_on_low_mu(solver: &str) {
    let dir = scratch(&format!("spin-{solver}"));
    let road = road_file(&dir, "ice.yaml", "type: flat\nmu: 0.3\n");
    let (json, header, rows, _) = run_case(
        &dir,
        solver,
        &[
            "brake",
            "--speed",
            "80",
            "--decel",
            "3",
            "--front-share",
            "0",
            "--swa",
            "60",
            "--road",
            road.to_str().unwrap(),
        ],
    );
    let stop = json["stop_reason"].as_str().unwrap();
    assert!(stop.starts_with("speed below"), "{stop}");
    let sideslip = column(&header, &rows, "sideslip");
    let peak = sideslip.iter().map(|b| b.abs()).fold(0.0, f64::max);
    assert!(
        peak > std::f64::consts::FRAC_PI_2,
        "peak |sideslip| {peak} rad"
    );
    // Reported as the spin-out event, after the brakes come on, and the run goes on.
    let spins = events_of(&json, "spin_out");
    assert!(!spins.is_empty(), "{}", json["events"]);
    assert!(
        spins[0]["t_start"].as_f64().unwrap() > 1.0,
        "{}",
        json["events"]
    );
    let m = &json["metrics"];
    let max_yaw = m["max_yaw_deviation"].as_f64().unwrap();
    assert!(
        max_yaw > std::f64::consts::PI,
        "max yaw deviation {max_yaw} rad"
    );
    // The spin is the rears' doing: the rear wheels stop turning, the fronts roll on.
    let t = column(&header, &rows, "t");
    let t_brake = 1.0 + 1.2 * 60.0 / 400.0 + 2.0;
    let (rear, front) = (
        column(&header, &rows, "wheel_rl_speed"),
        column(&header, &rows, "wheel_fl_speed"),
    );
    let k = t.partition_point(|&s| s < t_brake + 1.0);
    assert!(
        rear[k].abs() < 0.2 * front[k].abs(),
        "{} vs {}",
        rear[k],
        front[k]
    );
    // Sliding on µ 0.3: the mean deceleration over ground is bounded by µ g.
    let mfdd = m["mfdd"].as_f64().unwrap();
    assert!(mfdd > 0.5 && mfdd < 0.3 * 9.81 * 1.1, "MFDD {mfdd}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn spin_on_low_mu_generated() {
    spin_on_low_mu("generated");
}

#[test]
fn spin_on_low_mu_generic() {
    spin_on_low_mu("generic");
}

/// The sine with dwell itself (FMVSS 126 at 80 km/h, 270°, µ 1): the open-loop truck (no
/// ESC) is stable by the standard's yaw-rate criteria (≤ 35 % at COS + 1.0 s, ≤ 20 % at
/// COS + 1.75 s) and moves sideways toward the first steer; it does not spin.
fn sine_with_dwell_80_kmh(solver: &str) {
    let dir = scratch(&format!("swd-{solver}"));
    let (json, _, _, _) = run_case(
        &dir,
        solver,
        &["sine-with-dwell", "--speed", "80", "--amplitude", "270"],
    );
    let m = &json["metrics"];
    let ratio_1_0 = m["yaw_rate_ratio_1_0"].as_f64().unwrap();
    let ratio_1_75 = m["yaw_rate_ratio_1_75"].as_f64().unwrap();
    assert!(ratio_1_0.abs() < 0.35 && ratio_1_75.abs() < 0.20, "{m}");
    assert!(m["peak_yaw_rate"].as_f64().unwrap() > 0.1, "{m}");
    assert!(m["lateral_displacement"].as_f64().unwrap() > 0.5, "{m}");
    assert!(m["peak_sideslip"].as_f64().unwrap() < 0.2, "{m}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn sine_with_dwell_80_kmh_generated() {
    sine_with_dwell_80_kmh("generated");
}

#[test]
fn sine_with_dwell_80_kmh_generic() {
    sine_with_dwell_80_kmh("generic");
}

/// (f) One hour of simulated driving: a sine sweep of the steering wheel (0.1 → 4 Hz over the
/// hour, ±30°) at 80 km/h, rows at 20 Hz (`--output-rate`, the last row always written): no
/// failure, no NaN, no event, the speed held. The energy balance over an hour is
/// tests/energy_balance.rs.
fn one_hour_of_driving(solver: &str) {
    let dir = scratch(&format!("hour-{solver}"));
    let (json, header, rows, _) = run_case(
        &dir,
        solver,
        &[
            "sine-sweep",
            "--speed",
            "80",
            "--amplitude",
            "30",
            "--duration",
            "3599",
            "--output-rate",
            "20",
        ],
    );
    assert_eq!(json["steps"], 3_600_000, "{json}");
    let t = column(&header, &rows, "t");
    // 20 rows per second from t = 0 to 3600 s, both ends included
    assert_eq!(t.len(), 72_001);
    // (the solvers' time is a sum of 3.6 M steps of 1 ms: 2.7e-7 s of round-off at the end)
    assert!((t[1] - 0.05).abs() < 1e-9 && (t.last().unwrap() - 3600.0).abs() < 1e-6);
    let vx = column(&header, &rows, "vx");
    assert!(
        vx.iter().all(|v| (v - 80.0 / 3.6).abs() < 2.0),
        "the speed left 80 km/h"
    );
    let yaw_rate = column(&header, &rows, "yaw_rate");
    assert!(yaw_rate.iter().any(|r| r.abs() > 0.05));
    // No vehicle event in an hour of moderate driving.
    assert_eq!(
        json["events"].as_array().map(Vec::len),
        Some(0),
        "{}",
        json["events"]
    );
    // The energy balance over an hour of sweeps is tests/energy_balance.rs (the ledger's
    // residual against the dampers', tyres' and actuators' work, generated solver).
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn one_hour_of_driving_generated() {
    one_hour_of_driving("generated");
}

#[test]
fn one_hour_of_driving_generic() {
    one_hour_of_driving("generic");
}

/// `--road` is the same road for both solvers: the generated module (checked fresh against
/// the model file's own flat road) runs on the override as run-time data, and its rows equal
/// the generic solver's on a road with waves along and across.
#[test]
fn a_road_override_gives_both_solvers_the_same_road() {
    let dir = scratch("road-override");
    let road = road_file(
        &dir,
        "waves.yaml",
        "type: sine\namplitude: 0.02\nwavelength: 4.0\namplitude_y: 0.01\nwavelength_y: 3.0\n",
    );
    let inputs = coasting_inputs(&dir, 1.5);
    let args = [
        "replay",
        "--speed",
        "50",
        "--inputs",
        inputs.to_str().unwrap(),
        "--road",
        road.to_str().unwrap(),
    ];
    let (_, header, generated, _) = run_case(&dir, "generated", &args);
    let (_, _, generic, _) = run_case(&dir, "generic", &args);
    assert_eq!(generated.len(), generic.len());
    let iterations = header.len() - 1;
    let mut worst: f64 = 0.0;
    for (a, b) in generated.iter().zip(&generic) {
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            if k != iterations {
                worst = worst.max((x - y).abs() / (1.0 + y.abs()));
            }
        }
    }
    assert!(worst < 1e-7, "generated − generic: {worst}");
    // The waves are felt: the suspension works, the body pitches.
    let travel = column(&header, &generic, "zbar_fl");
    let spread = travel.iter().copied().fold(f64::MIN, f64::max)
        - travel.iter().copied().fold(f64::MAX, f64::min);
    assert!(spread > 0.005, "zbar_fl spread {spread}");
    // Without the override the same run is level: the override is what made the waves.
    let (_, _, flat, _) = run_case(&dir, "generated", &args[..5]);
    let flat_travel = column(&header, &flat, "zbar_fl");
    let flat_spread = flat_travel.iter().copied().fold(f64::MIN, f64::max)
        - flat_travel.iter().copied().fold(f64::MAX, f64::min);
    assert!(flat_spread < 0.2 * spread, "{flat_spread} vs {spread}");
    let _ = std::fs::remove_dir_all(dir);
}
