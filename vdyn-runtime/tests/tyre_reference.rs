//! MF 6.1 / 5.2 against MFeval 4.3.1 (data/tyres/reference_*_public.csv): every row,
//! in its own use mode. Tolerances: forces 1e-6·FNOMIN; moments 1e-6·FNOMIN·R0; stiffnesses
//! lengths (t, Re, rho, Rl, 2a, 2b) 1e-6·R0; Kxk, Kya, sigma_kappa, sigma_alpha, Cx, Cy, Cz,
//! omega, mux, muy relative 1e-6 of max(|reference|, 1).
//! NaN references (rho, Rl, Cz of PacejkaBook_Defaults: Q_FZ2 = 0) are skipped. Worst errors
//! are printed (`--nocapture`).

#[path = "support/data.rs"]
mod data;
use data::data_path;
use vdyn_runtime::tyre::{MagicFormula, TyreInput, TyreOutput, TyreParams, UseMode};

#[derive(Clone, Copy)]
enum Scale {
    /// absolute tolerance factor × FNOMIN
    Force,
    /// × FNOMIN·R0
    Moment,
    /// × R0
    Length,
    /// relative to max(|reference|, 1)
    Relative,
}

/// (column, accessor, tolerance factor, scale)
type Column = (&'static str, fn(&TyreOutput) -> f64, f64, Scale);
const COLUMNS: &[Column] = &[
    ("Fx", |o| o.fx, 1e-6, Scale::Force),
    ("Fy", |o| o.fy, 1e-6, Scale::Force),
    ("Mz", |o| o.mz, 1e-6, Scale::Moment),
    ("Mx", |o| o.mx, 1e-6, Scale::Moment),
    ("My", |o| o.my, 1e-6, Scale::Moment),
    ("t", |o| o.t, 1e-6, Scale::Length),
    ("Mzr", |o| o.mzr, 1e-6, Scale::Moment),
    ("Kxk", |o| o.kxk, 1e-6, Scale::Relative),
    ("Kya", |o| o.kya, 1e-6, Scale::Relative),
    ("sigma_kappa", |o| o.sigma_kappa, 1e-6, Scale::Relative),
    ("sigma_alpha", |o| o.sigma_alpha, 1e-6, Scale::Relative),
    ("Re", |o| o.re, 1e-6, Scale::Length),
    ("Cx", |o| o.cx, 1e-6, Scale::Relative),
    ("Cy", |o| o.cy, 1e-6, Scale::Relative),
    ("omega", |o| o.omega, 1e-6, Scale::Relative),
    ("rho", |o| o.rho, 1e-6, Scale::Length),
    ("Rl", |o| o.rl, 1e-6, Scale::Length),
    (
        "contact_length_2a",
        |o| o.contact_length_2a,
        1e-6,
        Scale::Length,
    ),
    (
        "contact_width_2b",
        |o| o.contact_width_2b,
        1e-6,
        Scale::Length,
    ),
    ("Cz", |o| o.cz, 1e-6, Scale::Relative),
    ("mux", |o| o.mux, 1e-6, Scale::Relative),
    ("muy", |o| o.muy, 1e-6, Scale::Relative),
];

/// `expected_modes`: (use mode, number of rows) the file must hold.
fn check_file(stem: &str, expected_modes: &[(i64, usize)]) {
    let dir = data_path("tyres");
    let params = TyreParams::from_file(&dir.join(format!("{stem}.tir"))).unwrap();
    let fz0 = params.vertical.fnomin;
    let r0 = params.dimension.unloaded_radius;
    let tyre = MagicFormula::new(params);
    let csv_path = dir.join(format!("reference_{stem}_public.csv"));
    let mut reader = csv::Reader::from_path(&csv_path).unwrap();
    let headers = reader.headers().unwrap().clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let inputs: Vec<usize> = [
        "use_mode", "Fz", "kappa", "alpha", "gamma", "phit", "Vx", "P",
    ]
    .iter()
    .map(|n| col(n))
    .collect();
    let outputs: Vec<usize> = COLUMNS.iter().map(|(n, ..)| col(n)).collect();
    // worst (error, tolerance, row) per column
    let mut worst = vec![(0.0f64, 1.0f64, 0usize, 0usize); COLUMNS.len()];
    let mut compared = vec![0usize; COLUMNS.len()];
    let mut failures = Vec::new();
    let mut rows = 0;
    let mut mode_counts: Vec<(i64, usize)> = Vec::new();
    for (index, record) in reader.records().enumerate() {
        let record = record.unwrap();
        let v = |i: usize| -> f64 { record[i].parse().unwrap() };
        let mode = UseMode::from_code(v(inputs[0]) as i64).unwrap();
        let input = TyreInput {
            fz: v(inputs[1]),
            kappa: v(inputs[2]),
            alpha: v(inputs[3]),
            gamma: v(inputs[4]),
            phit: v(inputs[5]),
            vx: v(inputs[6]),
            p: v(inputs[7]),
            omega: None,
        };
        let out = tyre.steady_state(&input, mode);
        rows += 1;
        match mode_counts.iter_mut().find(|(m, _)| *m == mode.code()) {
            Some((_, n)) => *n += 1,
            None => mode_counts.push((mode.code(), 1)),
        }
        for (k, (name, get, factor, scale)) in COLUMNS.iter().enumerate() {
            let reference = v(outputs[k]);
            if reference.is_nan() {
                continue;
            }
            compared[k] += 1;
            let got = get(&out);
            let tol = factor
                * match scale {
                    Scale::Force => fz0,
                    Scale::Moment => fz0 * r0,
                    Scale::Length => r0,
                    Scale::Relative => reference.abs().max(1.0),
                };
            let err = (got - reference).abs();
            let err = if err.is_nan() { f64::INFINITY } else { err };
            let within = err <= tol;
            if err / tol >= worst[k].0 / worst[k].1 {
                worst[k] = (err, tol, index + 2, mode.code() as usize);
            }
            if !within && failures.len() < 20 {
                failures.push(format!(
                    "{stem} line {} mode {}: {name} = {got} expected {reference} (err {err:.3e} > tol {tol:.3e}) input {input:?}",
                    index + 2,
                    mode.code()
                ));
            }
        }
    }
    println!("{stem}: {rows} rows; worst absolute error per column (tolerance, csv line, mode):");
    for (k, (name, ..)) in COLUMNS.iter().enumerate() {
        let (err, tol, line, mode) = worst[k];
        if compared[k] == 0 {
            println!("  {name:>18}: NaN in every reference row, not compared");
        } else {
            println!(
                "  {name:>18}: {err:.3e}  (tol {tol:.1e}, line {line}, mode {mode}, {} rows)",
                compared[k]
            );
        }
    }
    // Only rho, Rl, Cz may be absent (NaN), and only for the Q_FZ2 = 0 book file.
    for (k, (name, ..)) in COLUMNS.iter().enumerate() {
        if !matches!(*name, "rho" | "Rl" | "Cz") {
            assert_eq!(
                compared[k], rows,
                "{stem}: column {name} not compared on every row"
            );
        }
    }
    assert_eq!(mode_counts, expected_modes, "{stem}: rows per use mode");
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn magic_formula_61_matches_mfeval() {
    check_file(
        "MagicFormula61_Parameters",
        &[(111, 858), (121, 858), (212, 120)],
    );
}

#[test]
fn pacejka_book_defaults_match_mfeval() {
    check_file("PacejkaBook_Defaults", &[(111, 858), (121, 858)]);
}

#[test]
fn magic_formula_52_matches_mfeval() {
    check_file("MagicFormula52_Parameters", &[(111, 858), (121, 858)]);
}
