//! Vehicle events on the `vdyn` binary (issue 11 item 4, DESIGN §7): a tyre leaving a mesh
//! road is the `off_road` event (before, its forces silently went to zero like a lifted
//! wheel's), `--stop-on` ends a run there as a success, and a free run of a vehicle reports
//! its events too. The limit step steer's wheel lift and rollover are in tests/limits.rs.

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
    let dir = std::env::temp_dir().join(format!("vdyn-events-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A level square-gridded mesh road (2 m cells) over `x0..x1`, `y0..y1`.
fn write_mesh(path: &Path, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) {
    let (nx, ny) = (((x1 - x0) / 2.0) as usize, ((y1 - y0) / 2.0) as usize);
    let mut text = String::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let (x, y) = (x0 + 2.0 * i as f64, y0 + 2.0 * j as f64);
            text += &format!("v {x} {y} 0\n");
        }
    }
    let v = |i: usize, j: usize| j * (nx + 1) + i + 1;
    for j in 0..ny {
        for i in 0..nx {
            // counter-clockwise seen from above: normals up
            text += &format!("f {} {} {}\n", v(i, j), v(i + 1, j), v(i + 1, j + 1));
            text += &format!("f {} {} {}\n", v(i, j), v(i + 1, j + 1), v(i, j + 1));
        }
    }
    std::fs::write(path, text).unwrap();
}

/// The truck on the mesh `obj`, as a model file in `dir` (its tables and tyres by absolute
/// path).
fn truck_on_mesh(dir: &Path, obj: &Path) -> PathBuf {
    let models = repo().join("models");
    let text = std::fs::read_to_string(models.join("truck.yaml")).unwrap();
    let text = text
        .replace("tables/", &format!("{}/tables/", models.display()))
        .replace("tir: tyres/", &format!("tir: {}/tyres/", models.display()));
    let flat = "road: {type: flat, mu: 1.0}";
    assert!(text.contains(flat), "models/truck.yaml's road changed");
    let text = text.replace(
        flat,
        &format!("road: {{type: mesh, file: {}, mu: 1.0}}", obj.display()),
    );
    let path = dir.join("truck_on_mesh.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn driving_off_a_mesh_road_is_the_off_road_event_and_stops_there() {
    let dir = scratch("off-mesh");
    let obj = dir.join("pad.obj");
    // The truck starts with its chassis origin at x = 0 (front axle near it): the pad ends
    // 12 m ahead; at 36 km/h the front tyres leave it after about a second.
    write_mesh(&obj, (-10.0, 12.0), (-6.0, 6.0));
    let model = truck_on_mesh(&dir, &obj);
    let (csv, metrics) = (dir.join("run.csv"), dir.join("run.json"));
    let out = vdyn(&[
        "sim",
        model.to_str().unwrap(),
        "coast-down",
        "--speed",
        "36",
        "--solver",
        "generic",
        "--stop-on",
        "off_road",
        "-o",
        csv.to_str().unwrap(),
        "--metrics",
        metrics.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(json["failed"], false, "{json}");
    assert_eq!(json["stopped_at_event"], "off_road", "{json}");
    let events = json["events"].as_array().unwrap();
    let off: Vec<_> = events.iter().filter(|e| e["kind"] == "off_road").collect();
    // Both front tyres leave the pad at the same step (a straight run, level pad).
    let mut names: Vec<&str> = off.iter().map(|e| e["element"].as_str().unwrap()).collect();
    names.sort();
    assert_eq!(names, ["tyre_fl", "tyre_fr"], "{json}");
    // No lift: a tyre off the road is not a lifted one.
    assert!(events.iter().all(|e| e["kind"] != "wheel_lift"), "{json}");
    let t_stop = json["t_stop"].as_f64().unwrap();
    let t_off = off[0]["t_start"].as_f64().unwrap();
    assert!((t_stop - t_off).abs() < 1e-12, "{json}");
    // The front wheel centres are a little ahead of the chassis origin: at 10 m/s from x ≈ 0
    // the pad's edge at 12 m comes after 0.9–1.3 s.
    assert!((0.9..1.3).contains(&t_off), "t_off {t_off}");
    assert!(
        stderr.contains("event off_road of `tyre_fl` at t = "),
        "{stderr}"
    );
    assert!(
        stderr.contains("stopped at the event: off_road"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("# stopped: off_road at t = "), "{last}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_free_run_of_a_vehicle_reports_its_events() {
    let dir = scratch("free");
    let metrics = dir.join("free.json");
    // From q = 0 the truck's tyres start above or in the road and it settles onto them: the
    // events list is there (whatever it holds), and the run is a success.
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "free",
        "--duration",
        "0.2",
        "--solver",
        "generic",
        "-o",
        dir.join("free.csv").to_str().unwrap(),
        "--metrics",
        metrics.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert!(json["events"].is_array(), "{json}");
    assert_eq!(json["failed"], false, "{json}");
    // A model that is no vehicle has no events (null).
    let out = vdyn(&[
        "sim",
        "models/pendulum.yaml",
        "free",
        "--duration",
        "0.01",
        "-o",
        dir.join("p.csv").to_str().unwrap(),
        "--metrics",
        metrics.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert!(json["events"].is_null(), "{json}");
    let _ = std::fs::remove_dir_all(dir);
}

/// Near the singularity of the chassis' x-y-z Cardan angles (β → 90°, where `G` of seed
/// eq. 27 and so `M` lose rank) every run stops, named as that event, `--stop-on none`
/// included: the truck in the air, β 84° and turning at 1 rad/s, passes 85° after ~17 ms.
#[test]
fn the_cardan_singularity_ends_even_a_run_that_stops_on_nothing() {
    let dir = scratch("cardan");
    let model = vdyn_model::load_model(&repo().join("models/truck.yaml")).unwrap();
    let nq = model.nq();
    let k = |name: &str| {
        model
            .coordinates
            .iter()
            .position(|c| c.name == name)
            .unwrap()
    };
    let (mut q, mut qd) = (vec![0.0; nq], vec![0.0; nq]);
    q[k("z")] = 5.0;
    q[k("beta")] = 84f64.to_radians();
    qd[k("beta")] = 1.0;
    let state = dir.join("state.json");
    std::fs::write(
        &state,
        serde_json::json!({"t": 0.0, "q": q, "qd": qd}).to_string(),
    )
    .unwrap();
    let (csv, metrics) = (dir.join("run.csv"), dir.join("run.json"));
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "free",
        "--duration",
        "0.5",
        "--state",
        state.to_str().unwrap(),
        "--stop-on",
        "none",
        "--solver",
        "generic",
        "-o",
        csv.to_str().unwrap(),
        "--metrics",
        metrics.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(json["failed"], false, "{json}");
    assert_eq!(json["stopped_at_event"], "cardan_singularity", "{json}");
    let t_stop = json["t_stop"].as_f64().unwrap();
    assert!((0.01..0.03).contains(&t_stop), "{json}");
    let reason = json["stop_reason"].as_str().unwrap();
    assert!(reason.starts_with("cardan_singularity at t = "), "{reason}");
    let last = std::fs::read_to_string(&csv).unwrap();
    let last = last.lines().last().unwrap();
    assert!(
        last.starts_with("# stopped: cardan_singularity at t = "),
        "{last}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
