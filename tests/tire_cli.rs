//! `vdyn tyre` (alias `vdyn tire`) end to end: rows of the MFeval reference files in, the same
//! forces out; bad CSV and bad .tir files named with their line.

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "support/data.rs"]
mod data;

/// The MFeval example tyres and reference outputs, data/tyres.
fn tires_dir() -> PathBuf {
    data::data_path("tyres")
}

fn scratch(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("tire_cli_{}_{name}", std::process::id()))
}

/// Reference rows (as header→value maps) of `stem` in use mode `mode`, every `step`-th one.
fn reference_rows(stem: &str, mode: &str, step: usize) -> Vec<Vec<(String, String)>> {
    let path = tires_dir().join(format!("reference_{stem}_public.csv"));
    let mut reader = csv::Reader::from_path(path).unwrap();
    let headers: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[1] == mode)
        .step_by(step)
        .map(|r| {
            headers
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn get<'a>(row: &'a [(String, String)], key: &str) -> &'a str {
    &row.iter()
        .find(|(k, _)| k == key)
        .unwrap_or_else(|| panic!("no {key}"))
        .1
}

fn run(args: &[&str]) -> (bool, String, String) {
    run_as("tyre", args)
}

/// `vdyn <spelling> args...`: success, stdout, stderr.
fn run_as(spelling: &str, args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .arg(spelling)
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn check(stem: &str, mode: &str, step: usize, use_mode_column: bool) {
    let rows = reference_rows(stem, mode, step);
    assert!(rows.len() >= 5, "{stem} {mode}: only {} rows", rows.len());
    let input = scratch(&format!("{stem}_{mode}_{use_mode_column}.csv"));
    let inputs = ["Fz", "kappa", "alpha", "gamma", "phit", "Vx", "P"];
    let mut text = inputs.join(",");
    if use_mode_column {
        text.push_str(",use_mode");
    }
    text.push('\n');
    for row in &rows {
        let values: Vec<&str> = inputs.iter().map(|k| get(row, k)).collect();
        text.push_str(&values.join(","));
        if use_mode_column {
            text.push_str(&format!(",{mode}"));
        }
        text.push('\n');
    }
    std::fs::write(&input, text).unwrap();
    let tir = tires_dir().join(format!("{stem}.tir"));
    let output = scratch(&format!("{stem}_{mode}_{use_mode_column}_out.csv"));
    let mut args = vec![
        tir.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ];
    if !use_mode_column {
        args.extend(["--use-mode", mode]);
    }
    let (ok, _, stderr) = run(&args);
    assert!(ok, "{stderr}");
    let mut reader = csv::Reader::from_path(&output).unwrap();
    let headers: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let results: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(results.len(), rows.len());
    let fz0: f64 = get(&rows[0], "Fz").parse::<f64>().unwrap(); // a load of the grid: scale of the forces
    for (row, result) in rows.iter().zip(&results) {
        for column in [
            "Fx",
            "Fy",
            "Mz",
            "Mx",
            "My",
            "t",
            "Mzr",
            "Kxk",
            "Kya",
            "sigma_kappa",
            "sigma_alpha",
            "Re",
            "rho",
            "Rl",
        ] {
            let expected: f64 = get(row, column).parse().unwrap();
            if expected.is_nan() {
                continue;
            }
            let at = headers.iter().position(|h| h == column).unwrap();
            let got: f64 = result[at].parse().unwrap();
            let tol = 1e-9 * expected.abs().max(1.0) + 1e-9 * fz0;
            assert!(
                (got - expected).abs() <= tol,
                "{stem} {mode} {column}: {got} vs {expected}"
            );
        }
        for column in ["Fz", "kappa", "alpha", "gamma", "phit", "Vx"] {
            let at = headers.iter().position(|h| h == column).unwrap();
            assert_eq!(
                result[at].parse::<f64>().unwrap(),
                get(row, column).parse::<f64>().unwrap()
            );
        }
    }
}

#[test]
fn reproduces_reference_rows() {
    check("MagicFormula61_Parameters", "111", 97, false);
    check("MagicFormula61_Parameters", "121", 101, true);
    check("MagicFormula61_Parameters", "212", 13, false);
    check("MagicFormula52_Parameters", "111", 89, false);
    check("PacejkaBook_Defaults", "121", 83, true);
}

#[test]
fn writes_stdout_and_defaults_to_111() {
    let input = scratch("stdout.csv");
    std::fs::write(
        &input,
        "Fz,kappa,alpha,gamma,phit,Vx\n4000,0.05,0.02,0,0,16.7\n",
    )
    .unwrap();
    let tir = tires_dir().join("PacejkaBook_Defaults.tir");
    let (ok, a, err) = run(&[tir.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (ok, b, err) = run(&[
        tir.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
        "--use-mode",
        "111",
    ]);
    assert!(ok, "{err}");
    assert_eq!(a, b);
    let lines: Vec<&str> = a.lines().collect();
    assert_eq!(lines.len(), 2);
    assert!(lines[0].starts_with("Fz,kappa,alpha,gamma,phit,Vx,P,Fx,Fy,Mz,Mx,My,t,Mzr,mux,muy,Kxk,Kya,sigma_kappa,sigma_alpha,Re,Rl,rho"));
    // P defaults to INFLPRES
    assert_eq!(lines[1].split(',').nth(6), Some("220000"));
}

#[test]
fn bad_csv_names_file_and_line() {
    let tir = tires_dir().join("MagicFormula61_Parameters.tir");
    let input = scratch("bad_value.csv");
    std::fs::write(
        &input,
        "Fz,kappa,alpha,gamma,phit,Vx\n4000,0,0,0,0,10\n4000,0,abc,0,0,10\n",
    )
    .unwrap();
    let (ok, stdout, stderr) = run(&[tir.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(!ok);
    assert!(stdout.is_empty(), "partial output: {stdout}");
    assert!(
        stderr.contains(&format!("{}:3:", input.display())),
        "{stderr}"
    );
    assert!(stderr.contains("alpha"), "{stderr}");

    let input = scratch("short_row.csv");
    std::fs::write(
        &input,
        "Fz,kappa,alpha,gamma,phit,Vx\n4000,0,0,0,0,10\n4000,0,0\n",
    )
    .unwrap();
    let (ok, _, stderr) = run(&[tir.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains(&format!("{}:3:", input.display())),
        "{stderr}"
    );

    let input = scratch("missing_column.csv");
    std::fs::write(&input, "Fz,kappa,alpha,gamma,Vx\n4000,0,0,0,10\n").unwrap();
    let (ok, _, stderr) = run(&[tir.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains(&format!("{}:1:", input.display())) && stderr.contains("phit"),
        "{stderr}"
    );
}

#[test]
fn bad_tir_names_file_and_line() {
    let text = std::fs::read_to_string(tires_dir().join("MagicFormula61_Parameters.tir")).unwrap();
    let bad = text.replace(
        "PCY1                     =    1.4759",
        "PCY1                     =    one",
    );
    let line = bad.lines().position(|l| l.contains("=    one")).unwrap() + 1;
    let tir = scratch("bad.tir");
    std::fs::write(&tir, bad).unwrap();
    let input = scratch("ok.csv");
    std::fs::write(&input, "Fz,kappa,alpha,gamma,phit,Vx\n4000,0,0,0,0,10\n").unwrap();
    let (ok, _, stderr) = run(&[tir.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains(&format!("{}:{line}:", tir.display())),
        "{stderr}"
    );
    let (ok, _, stderr) = run(&[
        tires_dir()
            .join("MagicFormula61_Parameters.tir")
            .to_str()
            .unwrap(),
        "--input",
        input.to_str().unwrap(),
        "--use-mode",
        "131",
    ]);
    assert!(!ok);
    assert!(stderr.contains("131"), "{stderr}");
}

#[test]
fn warns_about_unknown_keys_and_applies_road_friction() {
    let text = std::fs::read_to_string(tires_dir().join("PacejkaBook_Defaults.tir")).unwrap();
    let tir = scratch("extra_key.tir");
    std::fs::write(
        &tir,
        text.replace("[VERTICAL]\n", "[VERTICAL]\nMY_KEY = 1\n"),
    )
    .unwrap();
    let line = std::fs::read_to_string(&tir)
        .unwrap()
        .lines()
        .position(|l| l.starts_with("MY_KEY"))
        .unwrap()
        + 1;
    let input = scratch("friction.csv");
    std::fs::write(
        &input,
        "Fz,kappa,alpha,gamma,phit,Vx\n4000,0.3,0,0,0,16.7\n",
    )
    .unwrap();
    let (ok, full, stderr) = run(&[tir.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains(&format!("{}:{line}: unknown key MY_KEY", tir.display())),
        "{stderr}"
    );
    let (ok, half, _) = run(&[
        tir.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
        "--mu-road",
        "0.5",
    ]);
    assert!(ok);
    // --mu-road 0.5 is the file with LMUX = LMUY = 0.5.
    let scaled = scratch("scaled.tir");
    let scaled_text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("LMUX ") || l.starts_with("LMUY ") {
                format!("{} = 0.5\n", &l[..4])
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    std::fs::write(&scaled, scaled_text).unwrap();
    let (ok, by_file, stderr) =
        run(&[scaled.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert_eq!(half, by_file);
    assert_ne!(half, full);
    let (ok, _, stderr) = run(&[
        tir.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
        "--mu-road=-1",
    ]);
    assert!(!ok && stderr.contains("mu-road"), "{stderr}");
}

#[test]
fn tire_is_an_alias_of_tyre() {
    let input = scratch("alias.csv");
    std::fs::write(
        &input,
        "Fz,kappa,alpha,gamma,phit,Vx\n4000,0.05,0.02,0,0,16.7\n",
    )
    .unwrap();
    let tir = tires_dir().join("MagicFormula61_Parameters.tir");
    let args = [tir.to_str().unwrap(), "--input", input.to_str().unwrap()];
    let (ok, tyre, err) = run_as("tyre", &args);
    assert!(ok, "{err}");
    let (ok, tire, err) = run_as("tire", &args);
    assert!(ok, "{err}");
    assert_eq!(tyre, tire);
    assert!(
        tyre.starts_with("Fz,kappa,alpha") && tyre.lines().count() == 2,
        "{tyre}"
    );
}
