//! The run-time lints (DESIGN §7a), from what a run records: tables left during the run
//! (named, with the values reached against the table's range), the speed of a
//! constant-speed maneuver not held, and tyre loads outside the `.tir`'s FZMIN..FZMAX. The
//! findings name model elements; `vdyn_model::lint::Linter` places them in the file.

use vdyn_formulation::data::Data;
use vdyn_formulation::lint::{load_outside, Element, Finding, LintName};
use vdyn_formulation::model::Model;
use vdyn_formulation::table::{Extrapolation, TableExcursion};

use crate::{Maneuver, ManeuverRun};

/// The speed of a constant-speed maneuver is linted when `|target − vx|` exceeds this
/// fraction of the target while the controller holds it (or [`SPEED_ERROR_FLOOR`]).
pub const SPEED_ERROR_FRACTION: f64 = 0.05;
/// The smallest speed error linted, m/s.
pub const SPEED_ERROR_FLOOR: f64 = 1.0;

/// The findings of a finished run.
pub fn run_findings(model: &Model, maneuver: &Maneuver, run: &ManeuverRun) -> Vec<Finding> {
    let mut out = table_findings(&run.table_excursions);
    speed_findings(maneuver, run, &mut out);
    tyre_load_findings(model, maneuver.name(), run, &mut out);
    out
}

/// One `table_range` finding per table variable that left its range.
pub fn table_findings(excursions: &[TableExcursion]) -> Vec<Finding> {
    let mut out = Vec::new();
    for e in excursions {
        out.push(Finding {
            lint: LintName::TableRange,
            element: Element::Table(e.table.clone()),
            key: None,
            message: format!(
                "table of `{}`: `{}` reached {:.6} .. {:.6} during the run, outside the table's \
                 range {:.6} .. {:.6} ({} evaluations, {})",
                e.table,
                e.variable,
                e.reached.0,
                e.reached.1,
                e.range.0,
                e.range.1,
                e.exits,
                match e.extrapolation {
                    Extrapolation::Linear => "extrapolated linearly there",
                    Extrapolation::Clamp => "clamped there",
                    Extrapolation::Error => "the run stopped there (`extrapolate: error`)",
                }
            ),
        });
    }
    out
}

/// The constant-speed maneuvers' speed error while the controller holds the speed.
fn speed_findings(maneuver: &Maneuver, run: &ManeuverRun, out: &mut Vec<Finding>) {
    if let (Some(until), Ok(t), Ok(vx)) = (
        maneuver.speed_held_until(),
        run.column("t"),
        run.column("vx"),
    ) {
        let target = maneuver.speed();
        let mut worst = (0.0_f64, 0.0_f64);
        for (&t, &v) in t.iter().zip(vx) {
            if t <= until && (target - v).abs() > worst.0.abs() {
                worst = (target - v, t);
            }
        }
        let threshold = (SPEED_ERROR_FRACTION * target).max(SPEED_ERROR_FLOOR);
        if worst.0.abs() > threshold {
            out.push(Finding {
                lint: LintName::SpeedNotHeld,
                element: Element::Model,
                key: None,
                message: format!(
                    "{}: the speed was not held: {:.2} km/h at t = {:.3} s against the target \
                     {:.1} km/h (off by more than {:.1} km/h): the drive torque saturates (too \
                     little drive, too much resistance, or a wheel spinning); the metrics are \
                     not those of a constant-speed run",
                    maneuver.name(),
                    3.6 * (target - worst.0),
                    worst.1,
                    3.6 * target,
                    3.6 * threshold
                ),
            });
        }
    }
}

/// Tyre loads outside FZMIN..FZMAX over the run's rows (`<tyre>_fz`).
fn tyre_load_findings(model: &Model, maneuver: &str, run: &ManeuverRun, out: &mut Vec<Finding>) {
    if let Ok(data) = Data::new(model) {
        let t = run.column("t").unwrap_or(&[]);
        for slot in &data.tyres {
            let name = &model.forces[slot.force].name;
            let Ok(fz) = run.column(&format!("{name}_fz")) else {
                continue;
            };
            let ranges = &slot.tyre.params.ranges;
            // Out of contact (Fz = 0) is a wheel lift, its own event, not a load.
            let (mut low, mut high) = ((f64::INFINITY, 0.0), (f64::NEG_INFINITY, 0.0));
            for (k, &f) in fz.iter().enumerate() {
                let at = t.get(k).copied().unwrap_or(0.0);
                if f > 0.0 && f < low.0 {
                    low = (f, at);
                }
                if f > high.0 {
                    high = (f, at);
                }
            }
            for (f, at) in [high, low] {
                if !f.is_finite() {
                    continue;
                }
                if let Some(message) = load_outside(f, ranges.fzmin, ranges.fzmax) {
                    out.push(Finding {
                        lint: LintName::TyreLoad,
                        element: Element::Force(name.clone()),
                        key: Some("tir"),
                        message: format!(
                            "tyre `{name}` during {maneuver} at t = {at:.3} s: {message}"
                        ),
                    });
                }
            }
        }
    }
}
