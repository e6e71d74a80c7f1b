//! Lints of a model file (DESIGN §7a): the file-only ones ([`Linter::static_findings`]:
//! angles in degrees, steering ratios given as gains, lengths in millimetres) and the placing
//! of every finding, also the settled-state and run-time ones of `vdyn_formulation::lint` and
//! `vdyn_maneuver::lint`, at the file:line:column of the element or key it is about, with the
//! file's `lint: {allow: [...]}` and each element's `allow_lints: [...]` applied.

use std::f64::consts::TAU;
use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde_saphyr::Location;
use vdyn_formulation::lint::{Element, Finding, LintName, MILLIMETRE_LENGTH};
use vdyn_formulation::model::{ForceKind, JointKind, Model, SignalMap, MACRO_TABLE_OUTPUTS};
use vdyn_formulation::table::Table;

use crate::error::{ModelFileError, Place};
use crate::schema::{AllowLints, ModelFile, Spanned};

/// A placed finding: `file:line:column: warning[name]: key.path: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct Lint {
    pub name: LintName,
    pub file: PathBuf,
    pub place: Place,
    pub message: String,
}

impl fmt::Display for Lint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, column)) = self.place.line_column {
            write!(f, ":{line}:{column}")?;
        }
        write!(f, ": warning[{}]: ", self.name)?;
        if !self.place.key_path.is_empty() {
            write!(f, "{}: ", self.place.key_path)?;
        }
        f.write_str(&self.message)
    }
}

/// The file's spans and allow lists, read once beside `load_model`.
pub struct Linter {
    path: PathBuf,
    file: ModelFile,
    allow: Vec<LintName>,
}

impl Linter {
    /// Reads the model file again for its spans and `allow` lists; an unknown lint name in
    /// them is an error at its line.
    pub fn read(path: &Path) -> Result<Linter, ModelFileError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            ModelFileError::new(
                path,
                Place::key_path(""),
                format!("cannot read the model file: {e}"),
            )
            .with_cause(e)
        })?;
        Linter::from_str(&text, path)
    }

    /// [`Linter::read`] from the file's text; `path` names it in the lints.
    pub fn from_str(text: &str, path: &Path) -> Result<Linter, ModelFileError> {
        let options = serde_saphyr::options! { with_snippet: false };
        let file: ModelFile = serde_saphyr::from_str_with_options(text, options)
            .map_err(|e| ModelFileError::from_yaml(path, &e))?;
        let check = |names: &[Spanned<String>], key: &str| -> Result<Vec<LintName>, _> {
            names
                .iter()
                .map(|n| {
                    LintName::from_name(&n.value).ok_or_else(|| {
                        let known: Vec<&str> = LintName::ALL.iter().map(|l| l.name()).collect();
                        ModelFileError::new(
                            path,
                            Place::new(n.referenced, key),
                            format!("unknown lint `{}` (lints: {})", n.value, known.join(", ")),
                        )
                    })
                })
                .collect()
        };
        let allow = match &file.lint {
            Some(l) => check(&l.value.allow, "lint.allow")?,
            None => Vec::new(),
        };
        let lists = (file.bodies.iter().map(|b| &b.value.allow_lints).enumerate())
            .map(|(i, l)| (l, format!("bodies[{i}].allow_lints")))
            .chain(
                (file.joints.iter().map(|j| &j.value.allow_lints).enumerate())
                    .map(|(i, l)| (l, format!("joints[{i}].allow_lints"))),
            )
            .chain(
                (file
                    .signals
                    .iter()
                    .map(|s| &s.value.allow_lints)
                    .enumerate())
                .map(|(i, l)| (l, format!("signals[{i}].allow_lints"))),
            )
            .chain(
                (file.forces.iter().map(|f| &f.value.allow_lints).enumerate())
                    .map(|(i, l)| (l, format!("forces[{i}].allow_lints"))),
            );
        for (list, key) in lists.filter_map(|(l, key)| Some((l.as_ref()?, key))) {
            check(&list.value, &key)?;
        }
        Ok(Linter {
            path: path.to_path_buf(),
            file,
            allow,
        })
    }

    /// Places `findings` in the file, leaving out the silenced ones.
    pub fn place(&self, findings: &[Finding]) -> Vec<Lint> {
        findings.iter().filter_map(|f| self.place_one(f)).collect()
    }

    fn place_one(&self, finding: &Finding) -> Option<Lint> {
        if self.allow.contains(&finding.lint) {
            return None;
        }
        let allowed = |list: &AllowLints| {
            list.as_ref()
                .is_some_and(|l| l.value.iter().any(|n| n.value == finding.lint.name()))
        };
        let key = finding.key;
        let at = |path: String, location: Location| Some(Place::new(location, path));
        let place = match &finding.element {
            Element::Model => at(String::new(), self.file.name.referenced),
            Element::Road => {
                let road = self.file.road.as_ref();
                at(
                    format!("road{}", key.map(|k| format!(".{k}")).unwrap_or_default()),
                    road.map_or(Location::UNKNOWN, |r| {
                        key.and_then(|k| road_key(&r.value, k))
                            .unwrap_or(r.referenced)
                    }),
                )
            }
            Element::Body(name) => {
                let (i, b) = find(&self.file.bodies, |b| &b.name.value == name)?;
                if allowed(&b.value.allow_lints) {
                    return None;
                }
                let location = match key {
                    Some("com") => b.value.com.as_ref().map(|c| c.referenced),
                    _ => None,
                };
                keyed(format!("bodies[{i}]"), key, location, b.referenced)
            }
            Element::Joint(name) => {
                let (i, j) = find(&self.file.joints, |j| &j.name.value == name)?;
                if allowed(&j.value.allow_lints) {
                    return None;
                }
                let location = match key {
                    Some("origin") => j.value.origin.as_ref().map(|v| v.referenced),
                    Some("table") => j.value.table.as_ref().map(|v| v.referenced),
                    _ => None,
                };
                keyed(format!("joints[{i}]"), key, location, j.referenced)
            }
            Element::Signal(name) => {
                let (i, s) = find(&self.file.signals, |s| &s.name.value == name)?;
                if allowed(&s.value.allow_lints) {
                    return None;
                }
                let location = match key {
                    Some("gain") => s.value.gain.as_ref().map(|v| v.referenced),
                    Some("table") => s.value.table.as_ref().map(|v| v.referenced),
                    _ => None,
                };
                keyed(format!("signals[{i}]"), key, location, s.referenced)
            }
            Element::Force(name) => {
                let (i, f) = find(&self.file.forces, |f| &f.name.value == name)?;
                if allowed(&f.value.allow_lints) {
                    return None;
                }
                let v = &f.value;
                let location = match key {
                    Some("tir") => v.tir.as_ref().map(|x| x.referenced),
                    Some("a") => v.a.as_ref().map(|x| x.value.point.referenced),
                    Some("b") => v.b.as_ref().map(|x| x.value.point.referenced),
                    Some("point") => v.point.as_ref().map(|x| x.referenced),
                    Some("offset") => v.offset.as_ref().map(|x| x.referenced),
                    Some("free_length") => v.free_length.as_ref().map(|x| x.referenced),
                    Some("force") => v.force.as_ref().map(|x| x.value.table.referenced),
                    _ => None,
                };
                keyed(format!("forces[{i}]"), key, location, f.referenced)
            }
            Element::Table(name) => {
                // The table of a macro-joint, a force law or a signal map, in the order of
                // `Model::for_each_table`.
                let joint = find(&self.file.joints, |j| {
                    &j.name.value == name && j.table.is_some()
                });
                let force = find(&self.file.forces, |f| {
                    &f.name.value == name && f.force.is_some()
                });
                let signal = find(&self.file.signals, |s| {
                    &s.name.value == name && s.table.is_some()
                });
                if let Some((i, j)) = joint {
                    if allowed(&j.value.allow_lints) {
                        return None;
                    }
                    let t = j.value.table.as_ref().map(|t| t.referenced);
                    keyed(format!("joints[{i}]"), Some("table"), t, j.referenced)
                } else if let Some((i, f)) = force {
                    if allowed(&f.value.allow_lints) {
                        return None;
                    }
                    let t = f.value.force.as_ref().map(|t| t.value.table.referenced);
                    keyed(format!("forces[{i}]"), Some("force.table"), t, f.referenced)
                } else if let Some((i, s)) = signal {
                    if allowed(&s.value.allow_lints) {
                        return None;
                    }
                    let t = s.value.table.as_ref().map(|t| t.referenced);
                    keyed(format!("signals[{i}]"), Some("table"), t, s.referenced)
                } else {
                    at(String::new(), Location::UNKNOWN)
                }
            }
        };
        Some(Lint {
            name: finding.lint,
            file: self.path.clone(),
            place: place.unwrap_or_else(|| Place::key_path("")),
            message: finding.message.clone(),
        })
    }

    /// The lints of the file alone (no settle): angles beyond 2π, steering gains above 1,
    /// lengths that look like millimetres.
    pub fn static_findings(&self, model: &Model) -> Vec<Finding> {
        let mut out = Vec::new();
        angles_in_degrees(model, &self.file, &mut out);
        steering_ratios(model, &mut out);
        millimetres(model, &mut out);
        out
    }

    /// [`Linter::static_findings`], placed.
    pub fn static_lints(&self, model: &Model) -> Vec<Lint> {
        self.place(&self.static_findings(model))
    }
}

fn find<T>(items: &[Spanned<T>], is: impl Fn(&T) -> bool) -> Option<(usize, &Spanned<T>)> {
    items.iter().enumerate().find(|(_, x)| is(&x.value))
}

/// `bodies[2].com` at the key's value, or `bodies[2]` at the element when the key is absent.
fn keyed(
    path: String,
    key: Option<&str>,
    location: Option<Location>,
    element: Location,
) -> Option<Place> {
    match (key, location) {
        (Some(k), Some(l)) => Some(Place::new(l, format!("{path}.{k}"))),
        _ => Some(Place::new(element, path)),
    }
}

fn road_key(road: &crate::schema::RoadFile, key: &str) -> Option<Location> {
    match key {
        "bank" => road.bank.as_ref().map(|v| v.referenced),
        "slope" => road.slope.as_ref().map(|v| v.referenced),
        _ => None,
    }
}

/// Every grid point of a table (1 or 2 variables).
fn grid_points(table: &Table) -> Vec<Vec<f64>> {
    let at = |k: usize, i: usize| {
        let a = &table.axes()[k];
        a.start + a.step * i as f64
    };
    match table.axes() {
        [a] => (0..a.len).map(|i| vec![at(0, i)]).collect(),
        [a, b] => (0..a.len)
            .flat_map(|i| (0..b.len).map(move |j| (i, j)))
            .map(|(i, j)| vec![at(0, i), at(1, j)])
            .collect(),
        _ => Vec::new(),
    }
}

/// The largest `|value|` of output `k` over the grid (the file's values: the spline
/// interpolates them).
fn max_abs_output(table: &Table, k: usize) -> f64 {
    grid_points(table)
        .iter()
        .map(|x| table.eval_output(k, x).value.abs())
        .fold(0.0, f64::max)
}

fn table_file(table: &Table) -> String {
    table
        .source()
        .map(|p| format!(" of {}", p.display()))
        .unwrap_or_default()
}

/// Macro tables' angle columns `ax`, `ay`, `az`, the tables of the signals that steer a
/// macro-joint and the road's bank beyond 2π: degrees where the format wants radians.
fn angles_in_degrees(model: &Model, file: &ModelFile, out: &mut Vec<Finding>) {
    let mut steer_signals = Vec::new();
    for joint in &model.joints {
        let JointKind::Macro(m) = &joint.kind else {
            continue;
        };
        steer_signals.extend(m.rheonomic);
        for column in &MACRO_TABLE_OUTPUTS[3..] {
            let Some(index) = m.table.output_index(column) else {
                continue;
            };
            let worst = max_abs_output(&m.table, index);
            if worst > TAU {
                out.push(Finding {
                    lint: LintName::AngleDegrees,
                    element: Element::Table(joint.name.clone()),
                    key: Some("table"),
                    message: format!(
                        "joint `{}`: column `{column}`{} reaches {worst:.4} rad, beyond 2π: its \
                         angles look like degrees (the format is in radians)",
                        joint.name,
                        table_file(&m.table)
                    ),
                });
            }
        }
    }
    for &s in &steer_signals {
        let signal = &model.signals[s];
        if let SignalMap::Table(t) = &signal.map {
            let worst = max_abs_output(t, 0);
            if worst > TAU {
                out.push(Finding {
                    lint: LintName::AngleDegrees,
                    element: Element::Signal(signal.name.clone()),
                    key: Some("table"),
                    message: format!(
                        "signal `{}` (a steer angle){} reaches {worst:.4} rad, beyond 2π: degrees \
                         suspected (the format is in radians)",
                        signal.name,
                        table_file(t)
                    ),
                });
            }
        }
    }
    if let Some(bank) = file.road.as_ref().and_then(|r| r.value.bank.as_ref()) {
        if bank.value.abs() > TAU {
            out.push(Finding {
                lint: LintName::AngleDegrees,
                element: Element::Road,
                key: Some("bank"),
                message: format!(
                    "road: bank {} rad is beyond 2π: degrees suspected (the format is in radians)",
                    bank.value
                ),
            });
        }
    }
}

/// Signals that steer a macro-joint (or are driven by the steering input) with a gain, or a
/// table slope, above 1: a steering ratio (16) written where its inverse was meant.
fn steering_ratios(model: &Model, out: &mut Vec<Finding>) {
    let steering_input = model.input_index(vdyn_formulation::vehicle::STEERING_INPUT);
    let steers: Vec<usize> = model
        .joints
        .iter()
        .filter_map(|j| match &j.kind {
            JointKind::Macro(m) => m.rheonomic,
            _ => None,
        })
        .collect();
    for (s, signal) in model.signals.iter().enumerate() {
        if !(steers.contains(&s) || Some(signal.input) == steering_input) {
            continue;
        }
        let input = &model.inputs[signal.input].name;
        match &signal.map {
            SignalMap::Gain(g) if g.abs() > 1.0 => out.push(Finding {
                lint: LintName::SteeringRatio,
                element: Element::Signal(signal.name.clone()),
                key: Some("gain"),
                message: format!(
                    "signal `{}`: gain {g} (steer per unit of `{input}`) is above 1: a steering \
                     ratio suspected; the gain is its inverse (1/{g} = {:.6})",
                    signal.name,
                    1.0 / g
                ),
            }),
            SignalMap::Table(t) => {
                let slope = grid_points(t)
                    .iter()
                    .map(|x| t.eval_output(0, x).d[0].abs())
                    .fold(0.0, f64::max);
                if slope > 1.0 {
                    out.push(Finding {
                        lint: LintName::SteeringRatio,
                        element: Element::Signal(signal.name.clone()),
                        key: Some("table"),
                        message: format!(
                            "signal `{}`{}: slope {slope:.4} (steer per unit of `{input}`) is \
                             above 1: a steering ratio suspected where its inverse was meant",
                            signal.name,
                            table_file(t)
                        ),
                    });
                }
            }
            _ => {}
        }
    }
}

fn too_long(v: &Vector3<f64>) -> Option<f64> {
    let worst = v.amax();
    (worst > MILLIMETRE_LENGTH).then_some(worst)
}

fn mm_message(what: &str, worst: f64) -> String {
    format!(
        "{what} has a component of {worst} m, beyond {MILLIMETRE_LENGTH} m: millimetres \
         suspected (the format is in metres)"
    )
}

/// Lengths beyond [`MILLIMETRE_LENGTH`] (COMs, joint origins, force points, tyre offsets,
/// macro tables' `x, y, z`), and bodies whose COM lies far outside the vehicle (the box of
/// the body frames at the design state).
fn millimetres(model: &Model, out: &mut Vec<Finding>) {
    let mut push = |element: Element, key: &'static str, message: String| {
        out.push(Finding {
            lint: LintName::LengthMillimetres,
            element,
            key: Some(key),
            message,
        })
    };
    for body in &model.bodies {
        if let Some(w) = too_long(&body.com) {
            push(
                Element::Body(body.name.clone()),
                "com",
                mm_message(&format!("body `{}`: the COM", body.name), w),
            );
        }
    }
    for joint in &model.joints {
        match &joint.kind {
            JointKind::Revolute { origin, .. } | JointKind::Prismatic { origin, .. } => {
                if let Some(w) = too_long(origin) {
                    push(
                        Element::Joint(joint.name.clone()),
                        "origin",
                        mm_message(&format!("joint `{}`: the origin", joint.name), w),
                    );
                }
            }
            JointKind::Macro(m) => {
                let worst = (0..3)
                    .filter_map(|k| m.table.output_index(MACRO_TABLE_OUTPUTS[k]))
                    .map(|k| max_abs_output(&m.table, k))
                    .fold(0.0, f64::max);
                if worst > MILLIMETRE_LENGTH {
                    push(
                        Element::Table(joint.name.clone()),
                        "table",
                        mm_message(
                            &format!(
                                "joint `{}`: the table{} (columns x, y, z)",
                                joint.name,
                                table_file(&m.table)
                            ),
                            worst,
                        ),
                    );
                }
            }
            JointKind::Free => {}
        }
    }
    for force in &model.forces {
        let name = &force.name;
        let element = || Element::Force(name.clone());
        match &force.kind {
            ForceKind::PointSpringDamper {
                a, b, free_length, ..
            } => {
                for (key, p) in [("a", a), ("b", b)] {
                    if let Some(w) = too_long(&p.point) {
                        push(
                            element(),
                            key,
                            mm_message(&format!("force `{name}`: point `{key}`"), w),
                        );
                    }
                }
                if free_length.abs() > MILLIMETRE_LENGTH {
                    push(
                        element(),
                        "free_length",
                        mm_message(&format!("force `{name}`: the free length"), *free_length),
                    );
                }
            }
            ForceKind::Aero { point, .. } => {
                if let Some(w) = too_long(point) {
                    push(
                        element(),
                        "point",
                        mm_message(&format!("force `{name}`: the point"), w),
                    );
                }
            }
            ForceKind::Tyre(t) => {
                if let Some(w) = too_long(&t.offset) {
                    push(
                        element(),
                        "offset",
                        mm_message(&format!("tyre `{name}`: the offset"), w),
                    );
                }
            }
            _ => {}
        }
    }
    // A COM far outside the vehicle: beyond the box of the body frames at the design state
    // by more than the box's diagonal (at least 2 m).
    let Ok(mut data) = vdyn_formulation::data::Data::new(model) else {
        return;
    };
    let zeros = vec![0.0; model.nq()];
    let inputs = vec![Default::default(); model.inputs.len()];
    if vdyn_formulation::evaluate(model, &mut data, 0.0, &zeros, &zeros, &inputs).is_err() {
        return;
    }
    let (mut low, mut high) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for b in &data.bodies {
        low = low.inf(&b.position);
        high = high.sup(&b.position);
    }
    let margin = (high - low).norm().max(2.0);
    for (body, state) in model.bodies.iter().zip(&data.bodies) {
        let outside = (low - state.com)
            .sup(&(state.com - high))
            .sup(&Vector3::zeros());
        // Not repeated for a COM the component check already named.
        if outside.norm() > margin && too_long(&body.com).is_none() {
            push(
                Element::Body(body.name.clone()),
                "com",
                format!(
                    "body `{}`: the COM is {:.2} m outside the vehicle (the box of the body \
                     frames, {:.2} m across): millimetres suspected (the format is in metres)",
                    body.name,
                    outside.norm(),
                    (high - low).norm()
                ),
            );
        }
    }
}

/// Everything `vdyn-gen --lint` prints: the placed lints (file-only and settled-state), the
/// settled state (ride heights, wheel loads) of a vehicle, or why it did not settle.
pub struct LintReport {
    pub lints: Vec<Lint>,
    /// `None` for a model that is no vehicle (nothing to settle in straight running).
    pub settled: Option<Result<vdyn_formulation::lint::SettledState, String>>,
}

impl LintReport {
    /// The report as text: one lint per line, then the settled ride heights and wheel loads
    /// (or the settle's failure with the likely cause), then the count.
    pub fn text(&self) -> String {
        let mut out = String::new();
        for lint in &self.lints {
            out.push_str(&format!("{lint}\n"));
        }
        match &self.settled {
            Some(Ok(s)) => out.push_str(&format!("{}\n", s.summary())),
            Some(Err(e)) => out.push_str(&format!("settle: {e}\n")),
            None => {}
        }
        out.push_str(&format!("{} lint(s)\n", self.lints.len()));
        out
    }
}

/// Lints `model` (read from the file `linter` holds): the file-only lints, then, for a
/// vehicle on tyres, the settled state in straight running at `speed` (m/s) and its lints. A settle
/// that fails is reported with the file-only lints as its likely cause
/// ([`settle_failure`]).
pub fn lint_model(linter: &Linter, model: &Model, speed: f64) -> LintReport {
    let mut lints = linter.static_lints(model);
    // A vehicle on tyres: without them there is no settled straight running to lint.
    let settled = vdyn_formulation::vehicle::Vehicle::from_model(model)
        .is_ok_and(|v| !v.tyres.is_empty())
        .then(|| {
            vdyn_formulation::lint::settled_state(model, speed)
                .inspect(|s| lints.extend(linter.place(&s.findings)))
                .map_err(|e| settle_failure(&e.to_string(), &lints))
        });
    LintReport { lints, settled }
}

/// A settle failure's message with the likely cause: the lints that fired before the settle
/// (`settle did not converge … on zbar_fr; likely cause: car.yaml:12:10: warning[...]`).
pub fn settle_failure(message: &str, lints: &[Lint]) -> String {
    if lints.is_empty() {
        return message.to_string();
    }
    let causes: Vec<String> = lints.iter().map(|l| format!("  {l}")).collect();
    format!(
        "{message}\nlikely cause (the model's lints):\n{}",
        causes.join("\n")
    )
}
