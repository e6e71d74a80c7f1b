//! The compiler's back end (DESIGN §4–5): the analysed model is lowered by tracing
//! ([`tracer`], [`lower`]) into one straight-line [`plan::Plan`], which printers turn into
//! source text ([`rust_printer`] now; the C printer of the next issue reads the same plan).

pub mod c_printer;
pub mod lower;
pub mod lower_outputs;
pub mod parameters;
pub mod plan;
pub mod precompute;
pub mod rust_printer;
pub mod stage;
pub mod table_parts;
pub mod tangent_solve;
pub mod tracer;

use vdyn_formulation::model::Model;

use crate::analysis::Analysis;
use parameters::{identifier, Parameters};
use plan::{IndexConstant, Plan, PlanEvents, PlanVehicle, PlanWheel};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CodegenError {
    /// A model feature the emitter does not lower yet.
    #[error("cannot compile this model yet: {0}")]
    Unsupported(String),
    /// A tyre property file could not be read or parsed at generation time.
    #[error("{0}")]
    Tyre(String),
    /// The model's road could not be read or built at generation time.
    #[error("{0}")]
    Road(String),
    /// The printer produced text that does not parse (a bug in vdyn-gen).
    #[error("internal error of the printer: {0}")]
    Print(String),
}

/// Lowers `model` to its plan. `source` names the model file in the generated header
/// (`models/truck.yaml`).
pub fn plan(model: &Model, analysis: &Analysis, source: &str) -> Result<Plan, CodegenError> {
    let mut parameters = Parameters::default();
    let registered = lower::register(model, &mut parameters)?;
    let evaluate = lower::evaluate_kernel(model, &analysis.cyclic, &parameters, &registered)?;
    let solve = tangent_solve::tangent_solve_kernel(analysis, &evaluate)?;
    let (precompute, evaluate) = precompute::hoist_parameter_work(&evaluate);
    let precomputed = precompute.stores.len();
    // `M` only, `Q` only, `K`+`C` only: `evaluate` cut down, for the per-kernel benchmarks.
    let stages: Vec<_> = plan::Stage::ALL
        .iter()
        .map(|&s| stage::stage_kernel(&evaluate, s))
        .collect();
    let mut kernels = vec![precompute, evaluate, solve];
    let mut outputs = Vec::new();
    if let Some(vehicle) = lower_outputs::vehicle(model) {
        kernels.push(lower_outputs::outputs_kernel(
            model,
            &vehicle,
            &analysis.cyclic,
            &mut parameters,
            &registered,
        )?);
        outputs = lower_outputs::channels(model, &vehicle);
    }
    kernels.extend(stages);
    // Each kernel's table calls compute what that kernel reads (the stage kernels their own).
    for kernel in &mut kernels {
        table_parts::mark_used_parts(kernel);
    }
    let mut mass_pattern = Vec::new();
    for r in 0..analysis.nq {
        for c in 0..analysis.nq {
            if analysis.mass.get(r, c) {
                mass_pattern.push((r, c));
            }
        }
    }
    Ok(Plan {
        model: model.name.clone(),
        source: source.to_string(),
        nq: model.nq(),
        ni: model.inputs.len(),
        coordinates: model
            .coordinates
            .iter()
            .enumerate()
            .map(|(value, c)| IndexConstant {
                name: identifier(&c.name),
                value,
            })
            .collect(),
        inputs: model
            .inputs
            .iter()
            .enumerate()
            .map(|(value, i)| IndexConstant {
                name: identifier(&i.name),
                value,
            })
            .collect(),
        bodies: model.bodies.iter().map(|b| b.name.clone()).collect(),
        outputs,
        parameters: parameters.fields,
        tables: parameters.tables,
        tyres: parameters.tyres,
        tyre_files: parameters.tyre_files,
        road: parameters.road,
        kernels,
        precomputed,
        dt: model.integrator.dt,
        max_iterations: model.integrator.max_iterations,
        tolerance: model.integrator.tolerance,
        max_halvings: model.integrator.max_halvings,
        mass_pattern,
        vehicle: vehicle_roles(model)?,
    })
}

/// The vehicle roles of `model` (`None`: not a free chassis on tyres). The wheels' design
/// heights come from one generic evaluation at `q = 0` (as `settle_at_speed` starts).
fn vehicle_roles(model: &Model) -> Result<Option<PlanVehicle>, CodegenError> {
    use vdyn_formulation::vehicle::Vehicle;
    let Ok(vehicle) = Vehicle::from_model(model) else {
        return Ok(None);
    };
    if vehicle.tyres.is_empty() {
        return Ok(None);
    }
    let nq = model.nq();
    let failed = |e: vdyn_formulation::SolverError| {
        CodegenError::Unsupported(format!("the vehicle's design position: {e}"))
    };
    let mut data = vdyn_formulation::Data::new(model).map_err(failed)?;
    let inputs = vec![vdyn_formulation::InputSample::default(); model.inputs.len()];
    let zeros = vec![0.0; nq];
    vdyn_formulation::evaluate(model, &mut data, 0.0, &zeros, &zeros, &inputs).map_err(failed)?;
    let [_, _, cz, ca, cb, _] = vehicle.chassis_coordinates;
    let mut settled = vec![cz, ca, cb];
    settled.extend(vehicle.suspension.iter().copied());
    let wheels = vehicle
        .wheels
        .iter()
        .map(|w| {
            let h = data.bodies[w.body].position.z;
            PlanWheel {
                spin_coordinate: w.spin_coordinate,
                tyres: w
                    .tyres
                    .iter()
                    .filter_map(|f| vehicle.tyres.iter().position(|t| t == f))
                    .collect(),
                design_height: if h > 0.0 { h } else { 1.0 },
            }
        })
        .collect();
    Ok(Some(PlanVehicle {
        forward: vehicle.chassis_coordinates[0],
        settled,
        wheels,
        weight: model.bodies.iter().map(|b| b.mass).sum::<f64>() * model.gravity.norm(),
        events: vehicle_events(model, &vehicle)?,
    }))
}

/// Where the event detector's inputs are (the outputs kernel's channels, the chassis β).
fn vehicle_events(
    model: &Model,
    vehicle: &vdyn_formulation::vehicle::Vehicle,
) -> Result<PlanEvents, CodegenError> {
    use vdyn_formulation::model::ForceKind;
    use vdyn_formulation::tyre_force::TyreSide;
    let channels = lower_outputs::channels(model, vehicle);
    let output = |name: &str| {
        channels.iter().position(|c| c.name == name).ok_or_else(|| {
            CodegenError::Print(format!("the vehicle's outputs have no channel `{name}`"))
        })
    };
    let tyres = vehicle
        .tyres
        .iter()
        .map(|&f| {
            let side = match &model.forces[f].kind {
                ForceKind::Tyre(t) => t.side,
                _ => unreachable!("Vehicle::tyres are tyre elements"),
            };
            Ok((
                output(&format!("{}_fz", model.forces[f].name))?,
                side == TyreSide::Left,
            ))
        })
        .collect::<Result<_, CodegenError>>()?;
    Ok(PlanEvents {
        limits: model.events,
        beta: vehicle.chassis_coordinates[4],
        roll: output("roll")?,
        sideslip: output("sideslip")?,
        vx: output("vx")?,
        vy: output("vy")?,
        tyres,
    })
}

/// The Rust module of `model` (`generated/src/<model>.rs` and its table data file; a road
/// file is refused: see [`emit_rust_in`]).
pub fn emit_rust(model: &Model, source: &str) -> Result<rust_printer::RustSources, CodegenError> {
    let analysis = Analysis::new(model);
    rust_printer::print(&plan(model, &analysis, source)?)
}

/// The Rust module of `model` to be written into the folder `module_dir` (a road file is
/// embedded by a path relative to it).
pub fn emit_rust_in(
    model: &Model,
    source: &str,
    module_dir: &std::path::Path,
) -> Result<rust_printer::RustSources, CodegenError> {
    let analysis = Analysis::new(model);
    rust_printer::print_in(&plan(model, &analysis, source)?, Some(module_dir))
}

/// The C header, source and table data of `model` (`generated/c/<model>.h`, `.c`,
/// `_data.c`).
pub fn emit_c(model: &Model, source: &str) -> Result<c_printer::CSources, CodegenError> {
    let analysis = Analysis::new(model);
    c_printer::print(&plan(model, &analysis, source)?)
}

/// The fingerprint [`Plan::fingerprint`] of `model`'s plan, as the emitted module's
/// `FINGERPRINT` constant (Rust) and `<MODEL>_FINGERPRINT` macro (C) hold it.
pub fn fingerprint(model: &Model) -> Result<u64, CodegenError> {
    let analysis = Analysis::new(model);
    Ok(plan(model, &analysis, "")?.fingerprint())
}

/// `model` lowered to its plan (no printing: ~0.1 s on the truck), for its
/// [`Plan::structure_fingerprint`] and [`Plan::parameter_values`]: what `vdyn sim` needs to
/// run the model's numbers on a checked-in module of the same structure.
pub fn lowered(model: &Model) -> Result<Plan, CodegenError> {
    let analysis = Analysis::new(model);
    plan(model, &analysis, "")
}

/// The structure fingerprint [`Plan::structure_fingerprint`] of `model`'s plan, as the
/// emitted module's `STRUCTURE_FINGERPRINT` constant (Rust) and
/// `<MODEL>_STRUCTURE_FINGERPRINT` macro (C) hold it.
pub fn structure_fingerprint(model: &Model) -> Result<u64, CodegenError> {
    Ok(lowered(model)?.structure_fingerprint())
}

/// The `FINGERPRINT` constant in an emitted Rust module's text (`None`: no such line).
pub fn module_fingerprint(module_text: &str) -> Option<u64> {
    module_text.lines().find_map(|line| {
        let hex = line.strip_prefix("pub const FINGERPRINT: u64 = 0x")?;
        u64::from_str_radix(hex.strip_suffix(';')?, 16).ok()
    })
}

/// The module name of a model in `generated/src/`.
pub fn module_name(model: &Model) -> String {
    identifier(&model.name)
}
