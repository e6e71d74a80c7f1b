//! `.tir` reading: every sample file parses, unknown keys are kept, bad files give
//! `file:line` errors, and a file written in mm/kN/degree/bar gives the same tyre.

use std::path::{Path, PathBuf};
use vdyn_runtime::tyre::units::{Dimension, UnitSystem};
use vdyn_runtime::tyre::{MagicFormula, MfVersion, TyreInput, TyreParams, UseMode};

#[path = "support/data.rs"]
mod data;
use data::data_path;

/// The MFeval example tyres, data/tyres.
fn tires_dir() -> PathBuf {
    data_path("tyres")
}

fn sample(name: &str) -> String {
    std::fs::read_to_string(tires_dir().join(name)).unwrap()
}

#[test]
fn every_sample_file_parses() {
    let mut count = 0;
    for entry in std::fs::read_dir(tires_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "tir") {
            let p = TyreParams::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(p.vertical.fnomin > 0.0 && p.dimension.unloaded_radius > 0.0);
            // every key of the samples is a known parameter
            assert!(
                p.unknown_keys().is_empty(),
                "{}: {:?}",
                path.display(),
                p.unknown_keys()
            );
            count += 1;
        }
    }
    assert_eq!(count, 3);
    let mf61 = TyreParams::from_file(&tires_dir().join("MagicFormula61_Parameters.tir")).unwrap();
    assert_eq!(mf61.version, MfVersion::Mf61);
    assert_eq!(mf61.vertical.fnomin, 6752.0);
    assert_eq!(mf61.lateral.pky1, -28.3155);
    assert_eq!(mf61.turn_slip.qdrp1, 1.0);
    assert_eq!(mf61.inertia.mass, 17.451);
    assert_eq!(mf61.text("TYRESIDE"), Some("RIGHT"));
    // Every key of the MF 6.1 sample is known.
    assert!(mf61.unknown_keys().is_empty(), "{:?}", mf61.unknown_keys());

    let mf52 = TyreParams::from_file(&tires_dir().join("MagicFormula52_Parameters.tir")).unwrap();
    assert_eq!(mf52.version, MfVersion::Mf52);
    assert_eq!(mf52.fittyp, 6);
    assert_eq!(mf52.longitudinal.phx1, 8.731e-5);
    assert_eq!(mf52.lateral.phy3, 0.006973);
    assert_eq!(mf52.tables.len(), 1);
    assert_eq!(mf52.tables[0].1.len(), 4);
    // Absent keys take MF-Tyre defaults.
    assert_eq!(mf52.vertical.q_fz2, 1e-4);
    assert_eq!(mf52.turn_slip.phyp4, -4.0);
    assert_eq!(mf52.scaling.lmp, 1.0);
}

#[test]
fn unknown_keys_are_kept_and_listed() {
    let text = sample("PacejkaBook_Defaults.tir")
        .replace("[VERTICAL]\n", "[VERTICAL]\nMY_OWN_KEY = 42 $ not MF\n");
    let p = TyreParams::from_str(&text, Path::new("book.tir")).unwrap();
    let unknown = p.unknown_keys();
    assert_eq!(unknown.len(), 1);
    assert_eq!(unknown[0].key, "MY_OWN_KEY");
    assert_eq!(unknown[0].value, "42");
    assert_eq!(unknown[0].section, "VERTICAL");
    assert!(unknown[0].line > 1);
}

fn error_of(text: &str) -> String {
    TyreParams::from_str(text, Path::new("bad.tir"))
        .unwrap_err()
        .to_string()
}

/// 1-based line of the first line containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn malformed_line_names_file_and_line() {
    let good = sample("MagicFormula61_Parameters.tir");
    let bad = good.replace("PDX2                     =", "PDX2 is not assigned");
    let e = error_of(&bad);
    assert!(
        e.starts_with(&format!("bad.tir:{}:", line_of(&bad, "PDX2 is not"))),
        "{e}"
    );
}

#[test]
fn missing_required_key_is_an_error() {
    let good = sample("MagicFormula61_Parameters.tir");
    let bad: String = good
        .lines()
        .filter(|l| !l.starts_with("FNOMIN"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = error_of(&bad);
    assert!(
        e.starts_with(&format!("bad.tir:{}:", line_of(&bad, "[VERTICAL]"))),
        "{e}"
    );
    assert!(e.contains("FNOMIN"), "{e}");
    let bad: String = good
        .lines()
        .filter(|l| !l.starts_with("PKY1 "))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(error_of(&bad).contains("PKY1"));
}

#[test]
fn non_numeric_value_is_an_error() {
    let good = sample("MagicFormula61_Parameters.tir");
    let bad = good.replace(
        "0.14171        $Tyre overall",
        "'soft'         $Tyre overall",
    );
    let e = error_of(&bad);
    assert!(
        e.starts_with(&format!("bad.tir:{}:", line_of(&bad, "'soft'"))),
        "{e}"
    );
    assert!(e.contains("PCFX1"), "{e}");
    let bad = good.replace(
        "FNOMIN                   =    6752",
        "FNOMIN                   =    6752N",
    );
    let e = error_of(&bad);
    assert!(
        e.starts_with(&format!("bad.tir:{}:", line_of(&bad, "6752N"))),
        "{e}"
    );
}

#[test]
fn unknown_fittyp_is_an_error() {
    let good = sample("MagicFormula61_Parameters.tir");
    for bad_value in ["52", "61.5", "'sixtyone'"] {
        let bad = good.replace(
            "FITTYP                   =    61 ",
            &format!("FITTYP                   =    {bad_value} "),
        );
        let e = error_of(&bad);
        assert!(
            e.starts_with(&format!("bad.tir:{}:", line_of(&bad, "FITTYP"))),
            "{e}"
        );
    }
}

#[test]
fn unknown_unit_is_an_error() {
    let good = sample("MagicFormula61_Parameters.tir");
    let bad = good.replace("'meter'", "'furlong'");
    let e = error_of(&bad);
    assert!(
        e.starts_with(&format!("bad.tir:{}:", line_of(&bad, "furlong"))),
        "{e}"
    );
}

/// Rewrite the SI sample in mm / kN / degree / gram / millisecond (pressure then derives as
/// kN/mm², or is given in bar), converting every dimensional value by hand.
fn convert_units(si: &str, pressure_unit: Option<(&str, f64)>) -> String {
    let mut units = UnitSystem::default();
    units.set("LENGTH", "mm").unwrap();
    units.set("FORCE", "kN").unwrap();
    units.set("ANGLE", "degree").unwrap();
    units.set("MASS", "gram").unwrap();
    units.set("TIME", "millisecond").unwrap();
    if let Some((name, _)) = pressure_unit {
        units.set("PRESSURE", name).unwrap();
    }
    let mut out = String::new();
    let mut section = String::new();
    for line in si.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            section = trimmed.to_string();
            out.push_str(line);
            out.push('\n');
            if section == "[UNITS]" {
                out.push_str("LENGTH = 'mm'\nFORCE = 'kN'\nANGLE = 'degree'\nMASS = 'gram'\nTIME = 'millisecond'\n");
                if let Some((name, _)) = pressure_unit {
                    out.push_str(&format!("PRESSURE = '{name}'\n"));
                }
            }
            continue;
        }
        if section == "[UNITS]" {
            continue;
        }
        if let Some(eq) = line.find('=') {
            let key = line[..eq].trim();
            if let Some(dim) = TyreParams::dimension_of(key) {
                if dim != Dimension::None {
                    let rest = &line[eq + 1..];
                    let (value, comment) = match rest.find('$') {
                        Some(i) => (&rest[..i], &rest[i..]),
                        None => (rest, ""),
                    };
                    let si_value: f64 = value.trim().parse().unwrap();
                    let written = si_value / units.factor(dim);
                    out.push_str(&format!("{key} = {written:e} {comment}\n"));
                    continue;
                }
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

#[test]
fn units_are_converted_to_si() {
    let si_text = sample("MagicFormula61_Parameters.tir");
    let si = TyreParams::from_str(&si_text, Path::new("si.tir")).unwrap();
    for pressure in [None, Some(("bar", 1e5))] {
        let converted = convert_units(&si_text, pressure);
        // Spot checks of the rewritten file itself.
        assert!(converted.contains("FNOMIN = 6.752e0"), "FNOMIN not in kN");
        assert!(converted.contains("UNLOADED_RADIUS = 3.94"), "R0 not in mm");
        let other = TyreParams::from_str(&converted, Path::new("mm_kn.tir")).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
        assert!(rel(other.vertical.fnomin, 6752.0) < 1e-14);
        assert!(rel(other.dimension.unloaded_radius, 0.3943) < 1e-14);
        assert!(rel(other.vertical.vertical_stiffness, 314931.2969) < 1e-14);
        assert!(rel(other.operating.inflpres, 260000.0) < 1e-14);
        assert!(rel(other.ranges.cammax, 0.105) < 1e-14);
        assert!(rel(other.model.longvl, 16.6) < 1e-14);
        assert!(rel(other.inertia.iyy, 0.7) < 1e-14);
        assert!(rel(other.structural.freq_long, 80.0) < 1e-14);
        let (a, b) = (MagicFormula::new(si.clone()), MagicFormula::new(other));
        for mode in [111, 121, 212] {
            let mode = UseMode::from_code(mode).unwrap();
            for (kappa, alpha, gamma, phit) in [
                (0.1, -0.05, 0.03, 0.0),
                (-0.2, 0.2, -0.05, 0.02),
                (0.0, 0.1, 0.0, -0.1),
            ] {
                let input = TyreInput {
                    fz: 5000.0,
                    kappa,
                    alpha,
                    gamma,
                    phit,
                    vx: 20.0,
                    p: 0.0,
                    omega: None,
                };
                let (x, y) = (a.steady_state(&input, mode), b.steady_state(&input, mode));
                for (u, v) in [
                    (x.fx, y.fx),
                    (x.fy, y.fy),
                    (x.mz, y.mz),
                    (x.mx, y.mx),
                    (x.my, y.my),
                    (x.re, y.re),
                    (x.rho, y.rho),
                ] {
                    assert!((u - v).abs() <= 1e-9 * u.abs().max(1.0), "{u} vs {v}");
                }
            }
        }
    }
}
