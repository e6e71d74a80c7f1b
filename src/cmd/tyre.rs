//! `vdyn tyre FILE.tir --input IN.csv [--use-mode N] [-o OUT.csv]` (`vdyn tire` is an alias):
//! evaluate a Magic Formula tyre property file on rows of operating points (DESIGN §7).
//!
//! IN has a header with the columns `Fz,kappa,alpha,gamma,phit,Vx` (N, -, rad, rad, 1/m, m/s)
//! and optionally `P` (Pa; absent, empty or 0 = INFLPRES of the file), `omega` (wheel speed,
//! rad/s; absent or empty: from Vx and kappa) and `use_mode`; other columns are ignored. OUT (stdout without `-o`) repeats the inputs (P as used) and adds
//! `Fx,Fy,Mz,Mx,My,t,Mzr,mux,muy,Kxk,Kya,sigma_kappa,sigma_alpha,Re,Rl,rho` and
//! `omega,Cx,Cy,Cz,contact_length_2a,contact_width_2b`, ISO-W axes, SI units.
//!
//! Use mode (MFeval's 3 digits, see `vdyn_formulation::tyre::UseMode`): `--use-mode` if given,
//! else the row's `use_mode` column if present, else 111. The `.tir` file's own USE_MODE key
//! is ADAMS' switch (which forces are computed) and is not mapped.

use super::CmdError;
use std::io::Write;
use std::path::PathBuf;
use vdyn_formulation::tyre::{MagicFormula, TyreInput, TyreOutput, TyreParams, UseMode};

#[derive(clap::Args)]
pub struct TyreArgs {
    /// Tyre property file (.tir, TNO/ADAMS format; MF 5.2, 6.1 or 6.2 parameter set).
    pub file: PathBuf,
    /// CSV of operating points: Fz,kappa,alpha,gamma,phit,Vx[,P][,omega][,use_mode].
    #[arg(long, short = 'i')]
    pub input: PathBuf,
    /// MFeval use mode: 111 (default), 112, 121, 122, 211, 212, 221, 222.
    #[arg(long)]
    pub use_mode: Option<i64>,
    /// Road friction multiplier on LMUX and LMUY.
    #[arg(long, default_value_t = 1.0)]
    pub mu_road: f64,
    /// Output CSV (stdout if absent).
    #[arg(long, short = 'o')]
    pub output: Option<PathBuf>,
}

const INPUT_COLUMNS: [&str; 6] = ["Fz", "kappa", "alpha", "gamma", "phit", "Vx"];

type OutputColumn = (&'static str, fn(&TyreOutput) -> f64);
const OUTPUT_COLUMNS: &[OutputColumn] = &[
    ("Fx", |o| o.fx),
    ("Fy", |o| o.fy),
    ("Mz", |o| o.mz),
    ("Mx", |o| o.mx),
    ("My", |o| o.my),
    ("t", |o| o.t),
    ("Mzr", |o| o.mzr),
    ("mux", |o| o.mux),
    ("muy", |o| o.muy),
    ("Kxk", |o| o.kxk),
    ("Kya", |o| o.kya),
    ("sigma_kappa", |o| o.sigma_kappa),
    ("sigma_alpha", |o| o.sigma_alpha),
    ("Re", |o| o.re),
    ("Rl", |o| o.rl),
    ("rho", |o| o.rho),
    ("omega", |o| o.omega),
    ("Cx", |o| o.cx),
    ("Cy", |o| o.cy),
    ("Cz", |o| o.cz),
    ("contact_length_2a", |o| o.contact_length_2a),
    ("contact_width_2b", |o| o.contact_width_2b),
];

pub fn run(args: &TyreArgs) -> Result<(), CmdError> {
    let params = TyreParams::from_file(&args.file)?;
    for key in params.unknown_keys() {
        eprintln!(
            "warning: {}:{}: unknown key {} in [{}] (kept, not used)",
            args.file.display(),
            key.line,
            key.key,
            key.section
        );
    }
    let mut tyre = MagicFormula::new(params);
    if !(args.mu_road.is_finite() && args.mu_road > 0.0) {
        return Err(format!("--mu-road {}: must be a positive number", args.mu_road).into());
    }
    tyre.mu_road = args.mu_road;
    let fixed_mode = args.use_mode.map(UseMode::from_code).transpose()?;

    let input_name = args.input.display().to_string();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(&args.input)
        .map_err(|e| format!("{input_name}: {e}"))?;
    let headers = reader
        .headers()
        .map_err(|e| csv_error(&input_name, &e))?
        .clone();
    let find = |name: &str| headers.iter().position(|h| h == name);
    let mut columns = [0usize; 6];
    for (slot, name) in columns.iter_mut().zip(INPUT_COLUMNS) {
        *slot = find(name).ok_or_else(|| {
            format!("{input_name}:1: missing column {name} (need Fz,kappa,alpha,gamma,phit,Vx[,P])")
        })?;
    }
    let pressure_column = find("P");
    let mode_column = find("use_mode");
    let omega_column = find("omega");

    // Read and check every row before writing anything.
    let mut rows: Vec<(TyreInput, UseMode)> = Vec::new();
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(&input_name, &e).into()),
        }
        let line = record.position().map_or(0, |p| p.line());
        let number = |index: usize, name: &str| -> Result<f64, String> {
            let text = record.get(index).unwrap_or("");
            text.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    format!("{input_name}:{line}: column {name}: {text:?} is not a number")
                })
        };
        let mut v = [0.0; 6];
        for (k, name) in INPUT_COLUMNS.iter().enumerate() {
            v[k] = number(columns[k], name)?;
        }
        let pressure = match pressure_column {
            Some(i) if !record.get(i).unwrap_or("").is_empty() => number(i, "P")?,
            _ => 0.0,
        };
        let mode = match (fixed_mode, mode_column) {
            (Some(m), _) => m,
            (None, Some(i)) => {
                let code = number(i, "use_mode")?;
                UseMode::from_code(code as i64).map_err(|e| format!("{input_name}:{line}: {e}"))?
            }
            (None, None) => UseMode::DEFAULT,
        };
        let input = TyreInput {
            fz: v[0],
            kappa: v[1],
            alpha: v[2],
            gamma: v[3],
            phit: v[4],
            vx: v[5],
            p: pressure,
            omega: match omega_column {
                Some(i) if !record.get(i).unwrap_or("").is_empty() => Some(number(i, "omega")?),
                _ => None,
            },
        };
        rows.push((input, mode));
    }

    let sink: Box<dyn Write> = match &args.output {
        Some(path) => {
            Box::new(std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        None => Box::new(std::io::stdout().lock()),
    };
    let mut writer = csv::Writer::from_writer(sink);
    let header: Vec<&str> = INPUT_COLUMNS
        .iter()
        .copied()
        .chain(["P"])
        .chain(OUTPUT_COLUMNS.iter().map(|(n, _)| *n))
        .collect();
    writer.write_record(&header)?;

    let mut fields: Vec<String> = Vec::with_capacity(header.len());
    for (input, mode) in &rows {
        let out = tyre.steady_state(input, *mode);
        let used_pressure = if input.p > 0.0 {
            input.p
        } else {
            tyre.params.operating.inflpres
        };
        let v = [
            input.fz,
            input.kappa,
            input.alpha,
            input.gamma,
            input.phit,
            input.vx,
            used_pressure,
        ];
        fields.clear();
        fields.extend(v.iter().map(|x| x.to_string()));
        fields.extend(OUTPUT_COLUMNS.iter().map(|(_, get)| get(&out).to_string()));
        writer.write_record(&fields)?;
    }
    writer.flush()?;
    Ok(())
}

/// A CSV error as `file:line: message`.
fn csv_error(file: &str, e: &csv::Error) -> String {
    match e.position() {
        Some(p) => format!("{file}:{}: {e}", p.line()),
        None => format!("{file}: {e}"),
    }
}
