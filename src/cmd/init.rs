//! `vdyn init car|truck|quarter-car DIR`: writes a complete, commented starting model into
//! DIR, the YAML with the tables and the tyre file it names, so a user starts from a model
//! that validates and runs and edits its numbers. The files are the project's own models
//! (`models/`), embedded at build time, so the written model is what the tests run; the
//! YAML's relative paths (`tables/...`, `tyres/...`) resolve against DIR as against
//! `models/`. The format's JSON Schema is written beside it (`model.schema.json`, named by
//! the model's first line for a YAML language server). Existing files are never overwritten
//! without `--force`.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use super::CmdError;

#[derive(Args)]
pub struct InitArgs {
    /// The starting model: a ~1500 kg front-drive hatchback (McPherson front, multi-link
    /// rear, anti-roll bars), the seed's 3.3 t light truck, or a two-mass quarter car.
    pub template: Template,
    /// Folder to write into (created if missing).
    pub dir: PathBuf,
    /// Overwrite files that already exist.
    #[arg(long)]
    pub force: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Template {
    Car,
    Truck,
    QuarterCar,
}

/// A file of `models/`, its path relative to `models/` and its text.
macro_rules! file {
    ($path:literal) => {
        ($path, include_str!(concat!("../../models/", $path)))
    };
}

const CAR: &[(&str, &str)] = &[
    file!("car.yaml"),
    file!("tables/car_front_bumpstop.csv"),
    file!("tables/car_front_damper.csv"),
    file!("tables/car_front_left.csv"),
    file!("tables/car_front_right.csv"),
    file!("tables/car_rear_bumpstop.csv"),
    file!("tables/car_rear_damper.csv"),
    file!("tables/car_rear_left.csv"),
    file!("tables/car_rear_right.csv"),
    file!("tables/car_steer_left.csv"),
    file!("tables/car_steer_right.csv"),
    file!("tyres/car_205_60R15.tir"),
];

const TRUCK: &[(&str, &str)] = &[
    file!("truck.yaml"),
    file!("tables/truck_front_bumpstop.csv"),
    file!("tables/truck_front_damper.csv"),
    file!("tables/truck_front_left.csv"),
    file!("tables/truck_front_right.csv"),
    file!("tables/truck_front_spring.csv"),
    file!("tables/truck_rear_axle.csv"),
    file!("tables/truck_rear_bumpstop.csv"),
    file!("tables/truck_rear_bumpstop_roll.csv"),
    file!("tables/truck_rear_damper.csv"),
    file!("tables/truck_rear_damper_roll.csv"),
    file!("tables/truck_rear_spring.csv"),
    file!("tables/truck_steer_left.csv"),
    file!("tables/truck_steer_right.csv"),
    file!("tyres/truck_195_75R16C.tir"),
];

const QUARTER_CAR: &[(&str, &str)] = &[file!("quarter_car.yaml")];

/// The JSON Schema of the model format (docs/model.schema.json), written beside the model
/// for editors: the model's first line points a YAML language server at it.
const SCHEMA: &str = include_str!("../../docs/model.schema.json");
const SCHEMA_FILE: &str = "model.schema.json";
/// The bundled models' first line (their schema is in the repository's docs/).
const BUNDLED_MODELINE: &str = "# yaml-language-server: $schema=../docs/model.schema.json\n";

impl Template {
    /// The files of the template, the model file first.
    pub fn files(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Template::Car => CAR,
            Template::Truck => TRUCK,
            Template::QuarterCar => QUARTER_CAR,
        }
    }

    /// What to run next, for the message after writing.
    fn next_step(self, model: &Path) -> String {
        let model = model.display();
        match self {
            Template::QuarterCar => format!("vdyn sim {model} free --duration 2 --solver generic"),
            _ => format!("vdyn sim {model} step-steer --speed 80 --swa 30 --solver generated"),
        }
    }
}

/// The header put above the model's own comments: where it came from and how to change it.
fn header(template: Template) -> String {
    let tables = match template {
        Template::Car => {
            "# Its tables (tables/) and derived numbers were made by models/tools/make_car_tables.py\n\
             # of the vdyn repository (parameters in models/tools/car_params.py); models/README.md\n\
             # gives the reasoning behind every number.\n"
        }
        Template::Truck => {
            "# Its tables (tables/) were made by models/tools/make_truck_tables.py of the vdyn\n\
             # repository (parameters in models/tools/truck_params.py); models/README.md gives\n\
             # the reasoning behind every number.\n"
        }
        Template::QuarterCar => "",
    };
    format!(
        "# Written by `vdyn init {}`: a starting model to edit. Relative paths (tables, tyres)\n\
         # are relative to this file's folder. Check it with `vdyn eval` / `vdyn sim`.\n{tables}#\n",
        template
            .to_possible_value()
            .map(|v| v.get_name().to_string())
            .unwrap_or_default()
    )
}

pub fn run(args: &InitArgs) -> Result<(), CmdError> {
    let files = args.template.files();
    let mut targets: Vec<PathBuf> = files.iter().map(|(p, _)| args.dir.join(p)).collect();
    targets.push(args.dir.join(SCHEMA_FILE));
    if !args.force {
        let existing: Vec<String> = targets
            .iter()
            .filter(|p| p.exists())
            .map(|p| p.display().to_string())
            .collect();
        if !existing.is_empty() {
            return Err(format!(
                "not overwriting existing files (use --force to replace them): {}",
                existing.join(", ")
            )
            .into());
        }
    }
    let texts = files
        .iter()
        .map(|(_, text)| *text)
        .chain(std::iter::once(SCHEMA));
    for (k, (text, target)) in texts.zip(&targets).enumerate() {
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
        }
        let written = if k == 0 {
            let body = text.strip_prefix(BUNDLED_MODELINE).unwrap_or(text);
            format!(
                "# yaml-language-server: $schema={SCHEMA_FILE}\n{}{body}",
                header(args.template)
            )
        } else {
            text.to_string()
        };
        std::fs::write(target, written)
            .map_err(|e| format!("cannot write {}: {e}", target.display()))?;
    }
    println!(
        "wrote {} files into {}; next: {}",
        targets.len(),
        args.dir.display(),
        args.template.next_step(&targets[0])
    );
    Ok(())
}
