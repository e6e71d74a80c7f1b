//! The truck FMU in FMPy, a real FMI importer (issue 5 item 7): `vdyn_gen::fmu::write_fmu`
//! builds `truck.fmu` into a temporary folder, `tests/fmu_check.py` runs FMPy's validation (the
//! checks of `fmpy validate`) and simulates it through FMPy's FMI 2.0 co-simulation API with a
//! steering ramp (5 ms communication steps, inputs with their derivatives, an FMU state saved,
//! restored and serialised halfway), and every output channel is compared with
//! `vdyn sim MODEL replay` on the same input file to 1e-6 (`|Δ| ≤ 1e-6 max(1, |value|)`).
//! Then `tests/fmu_bad_numbers.py` feeds the same FMU bad numbers (a NaN steering angle, an
//! infinite torque, a chassis mass of −1 and 0, a tyre scaling that overflows the forces).
//! The Python environment (with fmpy) is made by `tests/python-env.sh`; without it the test
//! fails.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The Python with FMPy: `$VDYN_PYTHON`, else `target/pyenv/bin/python`.
fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("VDYN_PYTHON") {
        return PathBuf::from(p);
    }
    let p = repo().join("target/pyenv/bin/python");
    assert!(
        p.exists(),
        "no Python environment for the FMPy check at {}: run `bash tests/python-env.sh` first \
         (the README's test command does)",
        p.display()
    );
    p
}

/// `(header names without units, rows)` of a CSV.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader =
        csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = reader
        .headers()
        .unwrap()
        .iter()
        .map(|h| h.split('[').next().unwrap_or(h).trim().to_string())
        .collect();
    let rows = reader
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|x| x.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn the_truck_fmu_validates_in_fmpy_and_reproduces_vdyn_sim() {
    let dir = std::env::temp_dir().join(format!("vdyn-fmu-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model_path = repo().join("models/truck.yaml");
    let model = vdyn_gen::load_model(&model_path).unwrap();
    let analysis = vdyn_gen::Analysis::new(&model);
    let plan = vdyn_gen::codegen::plan(&model, &analysis, "models/truck.yaml").unwrap();
    let fmu = vdyn_gen::fmu::write_fmu(&model, &plan, 80.0 / 3.6, &dir).unwrap();
    assert_eq!(fmu, dir.join("truck.fmu"));

    // a steering-wheel ramp of 0.3 rad/s from straight running at 80 km/h, coasting
    let inputs = dir.join("steer.csv");
    std::fs::write(&inputs, "t,steering_wheel_angle\n0,0\n2.0,0.6\n").unwrap();
    let sim = dir.join("sim.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .arg("sim")
        .arg(&model_path)
        .args(["replay", "--speed", "80", "--inputs"])
        .arg(&inputs)
        .arg("-o")
        .arg(&sim)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "vdyn sim: {}",
        String::from_utf8_lossy(&out.stderr)
    );

    let fmpy_out = dir.join("fmpy.csv");
    let out = Command::new(python())
        .arg(repo().join("tests/fmu_check.py"))
        .arg(&fmu)
        .arg(&inputs)
        .arg("0.005")
        .arg(&fmpy_out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "fmu_check.py failed:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("fmpy validate: 0 problem(s)"), "{stdout}");

    let (sim_header, sim_rows) = read_csv(&sim);
    let (fmu_header, fmu_rows) = read_csv(&fmpy_out);
    let sim_column: HashMap<&str, usize> = sim_header
        .iter()
        .enumerate()
        .map(|(k, n)| (n.as_str(), k))
        .collect();
    let compared: Vec<(usize, usize)> = fmu_header
        .iter()
        .enumerate()
        .skip(1)
        .filter_map(|(k, n)| sim_column.get(n.as_str()).map(|&s| (k, s)))
        .collect();
    assert!(compared.len() >= 30, "{} common channels", compared.len());
    let t_sim: Vec<f64> = sim_rows.iter().map(|r| r[0]).collect();
    let (mut worst, mut worst_abs, mut rows_compared) = ((0.0_f64, String::new(), 0.0), 0.0_f64, 0);
    for row in &fmu_rows {
        let t = row[0];
        // The last step of the replay samples the file's end, where its rate is zero (held);
        // the FMU extrapolates with the ramp's slope: compare before it.
        if t > 2.0 - 1e-3 {
            continue;
        }
        let k = t_sim
            .iter()
            .position(|&ts| (ts - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no vdyn sim row at t = {t}"));
        for &(f, s) in &compared {
            let (a, b) = (row[f], sim_rows[k][s]);
            let e = (a - b).abs() / b.abs().max(1.0);
            worst_abs = worst_abs.max((a - b).abs());
            assert!(
                e <= 1e-6,
                "t = {t}: {}: FMU {a} vdyn sim {b}",
                fmu_header[f]
            );
            if e > worst.0 {
                worst = (e, fmu_header[f].clone(), t);
            }
        }
        rows_compared += 1;
    }
    assert!(rows_compared >= 390, "{rows_compared} rows compared");
    let ay = fmu_header.iter().position(|n| n == "ay").unwrap();
    let peak_ay = fmu_rows.iter().map(|r| r[ay].abs()).fold(0.0, f64::max);
    assert!(peak_ay > 1.0, "the ramp must corner (peak ay {peak_ay})");
    eprintln!(
        "FMU vs vdyn sim: {} channels x {rows_compared} rows, max |Δ|/max(1,|v|) {:.2e} ({} at t = {}), \
         max |Δ| {worst_abs:.2e}, peak ay {peak_ay:.2} m/s^2",
        compared.len(),
        worst.0,
        worst.1,
        worst.2
    );

    // Bad numbers at run time (issue 11 item 5): refused by name through the FMI logger, the
    // FMU at its last good step and usable again (tests/fmu_bad_numbers.py).
    let out = Command::new(python())
        .arg(repo().join("tests/fmu_bad_numbers.py"))
        .arg(&fmu)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "fmu_bad_numbers.py failed:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("bad numbers: 0 failure(s)"), "{stdout}");
    std::fs::remove_dir_all(&dir).ok();
}
