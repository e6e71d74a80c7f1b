//! `vdyn eval MODEL --state STATE.json`: the model's `M`, `Q`, `K`, `C` at one state, as JSON,
//! on the generic solver. `Q` holds every force (gravity, elements, velocity terms), so the
//! equations of motion are `M q̈ = Q`.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use vdyn_formulation::model::Model;
use vdyn_formulation::{evaluate, Data, InputSample};

use super::CmdError;

#[derive(clap::Args)]
pub struct EvalArgs {
    /// The model (YAML).
    pub model: PathBuf,
    /// `{"t": 0.0, "q": [...], "qd": [...], "inputs": {"name": value}}`, coordinates in model
    /// order; missing inputs are 0. Optional `"input_rates"` likewise (rheonomic joints).
    #[arg(long)]
    pub state: PathBuf,
}

/// A state file: time, coordinates, rates and inputs.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateFile {
    #[serde(default)]
    pub t: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    #[serde(default)]
    pub inputs: BTreeMap<String, f64>,
    #[serde(default)]
    pub input_rates: BTreeMap<String, f64>,
}

impl StateFile {
    pub fn read(path: &Path, model: &Model) -> Result<StateFile, CmdError> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let state: StateFile = serde_json::from_str(&text)
            .map_err(|e| format!("{}:{}:{}: {e}", path.display(), e.line(), e.column()))?;
        let nq = model.nq();
        for (key, v) in [("q", &state.q), ("qd", &state.qd)] {
            if v.len() != nq {
                return Err(format!(
                    "{}: `{key}` has {} values, the model `{}` has {nq} coordinates ({})",
                    path.display(),
                    v.len(),
                    model.name,
                    coordinate_names(model).join(", ")
                )
                .into());
            }
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                return Err(format!("{}: `{key}[{k}]` is not finite", path.display()).into());
            }
        }
        for (key, map) in [
            ("inputs", &state.inputs),
            ("input_rates", &state.input_rates),
        ] {
            for name in map.keys() {
                if model.input_index(name).is_none() {
                    return Err(format!(
                        "{}: `{key}`: `{name}` is not an input of the model (inputs: {})",
                        path.display(),
                        model
                            .inputs
                            .iter()
                            .map(|i| i.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                    .into());
                }
            }
        }
        Ok(state)
    }

    /// One sample per model input (missing inputs are 0, accelerations 0).
    pub fn input_samples(&self, model: &Model) -> Vec<InputSample> {
        model
            .inputs
            .iter()
            .map(|i| InputSample {
                value: self.inputs.get(&i.name).copied().unwrap_or(0.0),
                rate: self.input_rates.get(&i.name).copied().unwrap_or(0.0),
                accel: 0.0,
            })
            .collect()
    }
}

pub fn coordinate_names(model: &Model) -> Vec<&str> {
    model.coordinates.iter().map(|c| c.name.as_str()).collect()
}

#[derive(Serialize)]
struct Matrices<'a> {
    coordinates: Vec<&'a str>,
    #[serde(rename = "M")]
    mass: Vec<Vec<f64>>,
    #[serde(rename = "Q")]
    forces: Vec<f64>,
    #[serde(rename = "K")]
    stiffness: Vec<Vec<f64>>,
    #[serde(rename = "C")]
    damping: Vec<Vec<f64>>,
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

pub fn run(args: &EvalArgs) -> Result<(), CmdError> {
    let model = vdyn_model::load_model(&args.model)?;
    let state = StateFile::read(&args.state, &model)?;
    let inputs = state.input_samples(&model);
    let mut data = Data::new(&model)?;
    evaluate(&model, &mut data, state.t, &state.q, &state.qd, &inputs)?;
    let out = Matrices {
        coordinates: coordinate_names(&model),
        mass: rows(&data.mass),
        forces: data.forces.iter().copied().collect(),
        stiffness: rows(&data.stiffness),
        damping: rows(&data.damping),
    };
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{}", serde_json::to_string(&out)?)?;
    Ok(())
}
