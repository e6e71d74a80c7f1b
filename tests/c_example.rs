//! examples/c: `make` builds the HiL loop against generated/c/truck.c and vdyn-runtime/c with
//! the strict C99 flags, and a 1.5 s run (step steer at 1 s from 80 km/h) prints its step-time
//! summary and writes the CSV of the state; `host_jitter` (the same loop without the model)
//! runs for 0.2 s and prints its latency and gap summary (no timing is asserted).

use std::path::PathBuf;
use std::process::Command;

#[test]
fn example_builds_and_runs_a_short_step_steer() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scratch = std::env::temp_dir().join(format!("vdyn-c-example-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch");
    let make = Command::new("make")
        .arg("-C")
        .arg(root.join("examples/c"))
        .arg(format!("BUILD={}", scratch.display()))
        .output()
        .expect("run make");
    assert!(
        make.status.success(),
        "make: {}{}",
        String::from_utf8_lossy(&make.stdout),
        String::from_utf8_lossy(&make.stderr)
    );
    let csv = scratch.join("run.csv");
    let run = Command::new(scratch.join("truck_hil"))
        .args(["--seconds", "1.5", "--csv"])
        .arg(&csv)
        .output()
        .expect("run the example");
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    eprintln!("{stdout}");
    assert!(stdout.contains("1500 steps of 1 ms"), "{stdout}");
    for field in ["mean", "99th percentile", "max"] {
        assert!(stdout.contains(field), "{stdout}");
    }
    for field in ["wake-up latency mean", "missed deadlines"] {
        assert!(stdout.contains(field), "{stdout}");
    }
    let jitter = Command::new(scratch.join("host_jitter"))
        .args(["--seconds", "0.2", "--spin-us", "10"])
        .output()
        .expect("run host_jitter");
    let jitter_out = String::from_utf8_lossy(&jitter.stdout).into_owned();
    assert!(jitter.status.success(), "{jitter_out}");
    eprintln!("{jitter_out}");
    for field in [
        "200 periods of 1 ms",
        "wake-up latency mean",
        "largest gap in the spins",
        "gaps over 50 us",
    ] {
        assert!(jitter_out.contains(field), "{jitter_out}");
    }
    let text = std::fs::read_to_string(&csv).expect("csv");
    let _ = std::fs::remove_dir_all(&scratch);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header[..3], ["t", "steering_wheel_angle", "x"]);
    assert_eq!(header.last(), Some(&"step_us"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), 1500);
    let last = rows.last().expect("rows");
    assert!((last[0] - 1.5).abs() < 1e-9, "t {}", last[0]);
    // Steering left from 1 s: the truck yaws left (ISO 8855: positive yaw rate).
    let gamma_rate = header
        .iter()
        .position(|h| *h == "gamma_rate")
        .expect("gamma_rate");
    assert!(last[gamma_rate] > 0.01, "yaw rate {}", last[gamma_rate]);
    // Coasting from 80 km/h before the step (aero and rolling resistance: ~0.2 m/s² here).
    let x_rate = header.iter().position(|h| *h == "x_rate").expect("x_rate");
    assert!(
        (rows[900][x_rate] - 80.0 / 3.6).abs() < 0.5,
        "{}",
        rows[900][x_rate]
    );
}
