//! From the file as written ([`ModelFile`]) to the runtime [`Model`]: every name resolved,
//! every number checked, every table loaded, every mistake reported with its place.

use super::schema::Spanned;
use nalgebra::Vector3;
use serde_saphyr::Location;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use vdyn_formulation::events::EventLimits;
use vdyn_formulation::model::{
    AntiRollBar, Body, BodyId, BodyPoint, ContactMethod, CoordinateId, Force, ForceKind, Input,
    InputId, IntegratorSettings, Joint, JointId, JointKind, Law, MacroJoint, Model,
    PointAntiRollBar, RoadSpec, Signal, SignalId, SignalMap, TyreElement, TyreSide,
    MACRO_TABLE_OUTPUTS,
};
use vdyn_formulation::road::RoadConfig;
use vdyn_formulation::table::{Extrapolation, Table};
use vdyn_formulation::tyre::UseMode;
use vdyn_formulation::vehicle::{
    BrakeRole, SteeringRole, SuspensionCorner, Vehicle, VehicleRoles, WheelRole,
};

use super::error::{ModelFileError, Place};
use super::inertia::{check_inertia, inertia_tensor, InertiaDefect};
use super::schema::{
    BarSideFile, BodyFile, BodyPointFile, ForceFile, JointFile, ModelFile, NameList, RoadFile,
    SignalFile, Vec3, VehicleFile,
};
use super::topology::check_tree;

/// The only format version this compiler reads.
pub const FORMAT_VERSION: u32 = 1;

pub use super::schema::GROUND;

type Result<T> = std::result::Result<T, ModelFileError>;

/// The context every check needs: which file, and where its relative paths start.
pub(crate) struct Builder<'a> {
    pub file: &'a Path,
    pub base_dir: &'a Path,
}

/// A name table: name -> index, for one kind of thing (bodies, inputs, ...).
pub(crate) struct Names {
    plural: &'static str,
    index: HashMap<String, usize>,
    /// In definition order, for "known names: ..." hints.
    ordered: Vec<String>,
}

impl Names {
    pub fn get(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// "(known bodies: a, b, c)" or "(no bodies are defined)".
    pub fn hint(&self) -> String {
        if self.ordered.is_empty() {
            format!("(no {} are defined)", self.plural)
        } else {
            format!("(known {}: {})", self.plural, self.ordered.join(", "))
        }
    }
}

impl<'a> Builder<'a> {
    pub fn error(
        &self,
        location: Location,
        key_path: impl Into<String>,
        message: impl Into<String>,
    ) -> ModelFileError {
        ModelFileError::new(self.file, Place::new(location, key_path), message)
    }

    fn finite(&self, value: &Spanned<f64>, key_path: &str, owner: &str) -> Result<f64> {
        if value.value.is_finite() {
            Ok(value.value)
        } else {
            Err(self.error(
                value.referenced,
                key_path,
                format!("{owner}: {} is not a finite number", value.value),
            ))
        }
    }

    fn positive(&self, value: &Spanned<f64>, key_path: &str, owner: &str) -> Result<f64> {
        let v = self.finite(value, key_path, owner)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.error(
                value.referenced,
                key_path,
                format!("{owner}: must be positive, found {v}"),
            ))
        }
    }

    fn non_negative(&self, value: &Spanned<f64>, key_path: &str, owner: &str) -> Result<f64> {
        let v = self.finite(value, key_path, owner)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.error(
                value.referenced,
                key_path,
                format!("{owner}: must not be negative, found {v}"),
            ))
        }
    }

    fn finite_array<const N: usize>(
        &self,
        value: &Spanned<[f64; N]>,
        key_path: &str,
        owner: &str,
    ) -> Result<[f64; N]> {
        for (i, v) in value.value.iter().enumerate() {
            if !v.is_finite() {
                return Err(self.error(
                    value.referenced,
                    format!("{key_path}[{i}]"),
                    format!("{owner}: {v} is not a finite number"),
                ));
            }
        }
        Ok(value.value)
    }

    fn vec3(&self, value: &Vec3, key_path: &str, owner: &str) -> Result<Vector3<f64>> {
        Ok(Vector3::from(self.finite_array(value, key_path, owner)?))
    }

    fn vec3_or_zero(
        &self,
        value: &Option<Vec3>,
        key_path: &str,
        owner: &str,
    ) -> Result<Vector3<f64>> {
        match value {
            Some(v) => self.vec3(v, key_path, owner),
            None => Ok(Vector3::zeros()),
        }
    }

    /// Collects the names of one list, rejecting empty, non-identifier and duplicate names.
    /// Names become identifiers in generated code and column headers in tables, hence the
    /// identifier rule.
    pub fn names<'n>(
        &self,
        what: &'static str,
        list: &'static str,
        names: impl Iterator<Item = &'n Spanned<String>>,
    ) -> Result<Names> {
        let mut table = Names {
            plural: list,
            index: HashMap::new(),
            ordered: Vec::new(),
        };
        let mut lines: Vec<Location> = Vec::new();
        for (i, name) in names.enumerate() {
            let key_path = format!("{list}[{i}].name");
            self.identifier(name, &key_path, what)?;
            if let Some(&first) = table.index.get(&name.value) {
                return Err(self.error(
                    name.referenced,
                    key_path,
                    format!(
                        "duplicate {what} name `{}` (first defined at line {}, {list}[{first}])",
                        name.value,
                        lines[first].line()
                    ),
                ));
            }
            table.index.insert(name.value.clone(), i);
            table.ordered.push(name.value.clone());
            lines.push(name.referenced);
        }
        Ok(table)
    }

    pub fn identifier(&self, name: &Spanned<String>, key_path: &str, what: &str) -> Result<()> {
        let text = &name.value;
        let mut chars = text.chars();
        let ok = match chars.next() {
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {
                chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
            }
            _ => false,
        };
        if ok {
            Ok(())
        } else if text.is_empty() {
            Err(self.error(name.referenced, key_path, format!("a {what} needs a name")))
        } else {
            Err(self.error(
                name.referenced,
                key_path,
                format!(
                    "{what} name `{text}` is not an identifier (letters, digits and `_`, not \
                     starting with a digit: names become identifiers in generated code)"
                ),
            ))
        }
    }

    /// Resolves a path relative to the model file's folder.
    fn resolve(&self, relative: &str) -> PathBuf {
        self.base_dir.join(relative)
    }

    /// Loads a table, wrapping the loader's error (which names the CSV file and row) with
    /// the YAML place of the `table:` key, and gives it the behaviour outside its range of
    /// the sibling `extrapolate:` key (`extrapolate_path`).
    fn table(
        &self,
        path: &Spanned<String>,
        key_path: &str,
        owner: &str,
        variables: &[&str],
        outputs: &[&str],
        extrapolate: (&Option<Spanned<String>>, &str),
    ) -> Result<Table> {
        let extrapolation = self.extrapolation(extrapolate.0, extrapolate.1, owner)?;
        let file = self.resolve(&path.value);
        Table::from_csv(&file, variables, outputs)
            .map(|t| t.with_extrapolation(extrapolation))
            .map_err(|e| {
                self.error(path.referenced, key_path, format!("{owner}: table {e}"))
                    .with_cause(e)
            })
    }

    /// `extrapolate: linear | clamp | error` (DESIGN §3); absent: linear.
    fn extrapolation(
        &self,
        value: &Option<Spanned<String>>,
        key_path: &str,
        owner: &str,
    ) -> Result<Extrapolation> {
        let Some(value) = value else {
            return Ok(Extrapolation::Linear);
        };
        match value.value.as_str() {
            "linear" => Ok(Extrapolation::Linear),
            "clamp" => Ok(Extrapolation::Clamp),
            "error" => Ok(Extrapolation::Error),
            other => Err(self.error(
                value.referenced,
                key_path,
                format!("{owner}: unknown extrapolation `{other}` (one of: linear, clamp, error)"),
            )),
        }
    }

    /// Rejects keys that do not belong to an element's type.
    fn allowed_keys(
        &self,
        present: &[(&'static str, Location)],
        allowed: &[&str],
        list_path: &str,
        owner: &str,
    ) -> Result<()> {
        for (key, location) in present {
            if !allowed.contains(key) {
                return Err(self.error(
                    *location,
                    format!("{list_path}.{key}"),
                    format!(
                        "{owner}: `{key}` is not a key of this type (its keys: {})",
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    fn required<'v, T>(
        &self,
        value: &'v Option<Spanned<T>>,
        key: &str,
        element: Location,
        list_path: &str,
        owner: &str,
    ) -> Result<&'v Spanned<T>> {
        value
            .as_ref()
            .ok_or_else(|| self.error(element, list_path, format!("{owner}: missing key `{key}`")))
    }
}

/// The name resolution every section shares.
pub(crate) struct Scope {
    pub inputs: Names,
    pub signals: Names,
    pub bodies: Names,
    pub coordinates: Names,
}

impl Scope {
    fn body(
        &self,
        builder: &Builder,
        name: &Spanned<String>,
        key_path: &str,
        owner: &str,
        ground_allowed: bool,
    ) -> Result<Option<BodyId>> {
        if name.value == GROUND {
            if ground_allowed {
                return Ok(None);
            }
            return Err(builder.error(
                name.referenced,
                key_path,
                format!("{owner}: `{GROUND}` cannot be used here, a body is needed"),
            ));
        }
        match self.bodies.get(&name.value) {
            Some(b) => Ok(Some(b)),
            None => Err(builder.error(
                name.referenced,
                key_path,
                format!(
                    "{owner}: unknown body `{}` {}",
                    name.value,
                    self.bodies.hint()
                ),
            )),
        }
    }
}

pub(crate) fn build(builder: &Builder, file: ModelFile) -> Result<Model> {
    if file.vdyn.value != FORMAT_VERSION {
        return Err(builder.error(
            file.vdyn.referenced,
            "vdyn",
            format!(
                "unsupported format version {} (this vdyn-gen reads version {FORMAT_VERSION})",
                file.vdyn.value
            ),
        ));
    }
    builder.identifier(&file.name, "name", "model")?;
    let gravity = match &file.gravity {
        Some(g) => builder.vec3(g, "gravity", "gravity")?,
        None => Vector3::new(0.0, 0.0, -9.81),
    };
    let integrator = integrator(builder, &file)?;

    let inputs = builder.names("input", "inputs", file.inputs.iter().map(|i| &i.value.name))?;
    let signals = builder.names(
        "signal",
        "signals",
        file.signals.iter().map(|s| &s.value.name),
    )?;
    let bodies = builder.names("body", "bodies", file.bodies.iter().map(|b| &b.value.name))?;
    builder.names("joint", "joints", file.joints.iter().map(|j| &j.value.name))?;
    let force_names =
        builder.names("force", "forces", file.forces.iter().map(|f| &f.value.name))?;
    if let Some(i) = bodies.get(GROUND) {
        return Err(builder.error(
            file.bodies[i].value.name.referenced,
            format!("bodies[{i}].name"),
            format!("`{GROUND}` is reserved for the ground; give the body another name"),
        ));
    }
    let coordinates = coordinate_names(builder, &file.joints)?;
    let scope = Scope {
        inputs,
        signals,
        bodies,
        coordinates,
    };

    let model_inputs: Vec<Input> = file
        .inputs
        .iter()
        .map(|i| Input {
            name: i.value.name.value.clone(),
            unit: i
                .value
                .unit
                .as_ref()
                .map(|u| u.value.clone())
                .unwrap_or_default(),
        })
        .collect();
    let model_signals = file
        .signals
        .iter()
        .enumerate()
        .map(|(i, s)| signal(builder, &scope, i, &s.value))
        .collect::<Result<Vec<_>>>()?;
    let model_bodies = file
        .bodies
        .iter()
        .enumerate()
        .map(|(i, b)| body(builder, i, &b.value))
        .collect::<Result<Vec<_>>>()?;
    if file.bodies.is_empty() {
        return Err(builder.error(Location::UNKNOWN, "bodies", "the model has no bodies"));
    }
    let mut model_joints = Vec::with_capacity(file.joints.len());
    let mut coordinate_list = Vec::new();
    for (j, joint_file) in file.joints.iter().enumerate() {
        let joint = joint(builder, &scope, j, joint_file, coordinate_list.len())?;
        coordinate_list.extend(
            joint_file
                .value
                .coordinates
                .value
                .iter()
                .map(|c| c.value.clone()),
        );
        model_joints.push(joint);
    }
    check_tree(builder.file, &file, &model_joints)?;
    // parent_joint[b] exists for every body now that the tree is checked.
    let mut parent_joint: Vec<Option<JointId>> = vec![None; model_bodies.len()];
    for (j, joint) in model_joints.iter().enumerate() {
        parent_joint[joint.child] = Some(j);
    }
    let model_forces = file
        .forces
        .iter()
        .enumerate()
        .map(|(i, f)| force(builder, &scope, &model_joints, &parent_joint, i, f))
        .collect::<Result<Vec<_>>>()?;
    let road = road(builder, &file.road)?;
    let events = events(builder, &file)?;

    let mut model = Model::new(
        file.name.value.clone(),
        gravity,
        integrator,
        model_inputs,
        model_signals,
        model_bodies,
        model_joints,
        coordinate_list,
        model_forces,
        road,
    )
    .map_err(|e| {
        builder
            .error(Location::UNKNOWN, "joints", e.to_string())
            .with_cause(e)
    })?;
    model.events = events;
    if let Some(vehicle) = &file.vehicle {
        model.roles = vehicle_roles(builder, &scope, &force_names, vehicle)?;
        // the declared roles must fit the model (a chassis on a free joint, tyres on their
        // wheels, ...): `Vehicle::from_model` resolves them, its error points at the key
        if let Err(e) = Vehicle::from_model(&model) {
            let v = &vehicle.value;
            let location = match e.role {
                Some("chassis") => v.chassis.as_ref().map(|c| c.referenced),
                Some("steering") => v.steering.as_ref().map(|c| c.referenced),
                Some("drive") => v.drive.as_ref().map(|c| c.referenced),
                Some("brakes") => v.brakes.as_ref().map(|c| c.referenced),
                Some("wheels") => v.wheels.as_ref().map(|c| c.referenced),
                Some("suspension") => v.suspension.as_ref().map(|c| c.referenced),
                _ => None,
            }
            .unwrap_or(vehicle.referenced);
            let key = e
                .role
                .map_or("vehicle".to_string(), |r| format!("vehicle.{r}"));
            // `key: vehicle: message` as every other error of the loader
            let message = e
                .message
                .strip_prefix(&format!("{key}: "))
                .unwrap_or(&e.message);
            return Err(builder.error(location, &key, format!("vehicle: {message}")));
        }
    }
    Ok(model)
}

/// `vehicle:`: the declared roles, names resolved to indices (`Vehicle::from_model` checks
/// that they fit the model and finds the undeclared ones).
fn vehicle_roles(
    builder: &Builder,
    scope: &Scope,
    forces: &Names,
    file: &Spanned<VehicleFile>,
) -> Result<VehicleRoles> {
    let v = &file.value;
    // A name without a location of its own (a single name for a list) takes its key's.
    let at = |name: &Spanned<String>, outer: Location| {
        if name.referenced == Location::UNKNOWN {
            outer
        } else {
            name.referenced
        }
    };
    let lookup = |names: &Names,
                  what: &str,
                  name: &Spanned<String>,
                  outer: Location,
                  key: &str|
     -> Result<usize> {
        names.get(&name.value).ok_or_else(|| {
            builder.error(
                at(name, outer),
                format!("vehicle.{key}"),
                format!("vehicle: unknown {what} `{}` {}", name.value, names.hint()),
            )
        })
    };
    let list = |names: &Names, what: &str, l: &Spanned<NameList>, key: &str| {
        l.value
            .0
            .iter()
            .map(|n| lookup(names, what, n, l.referenced, key))
            .collect::<Result<Vec<usize>>>()
    };
    let mut roles = VehicleRoles::default();
    if let Some(c) = &v.chassis {
        roles.chassis = Some(lookup(&scope.bodies, "body", c, c.referenced, "chassis")?);
    }
    if let Some(s) = &v.steering {
        let st = &s.value;
        let ratio = match &st.ratio {
            Some(r) => Some(builder.positive(r, "vehicle.steering.ratio", "vehicle.steering")?),
            None => None,
        };
        roles.steering = Some(SteeringRole {
            input: lookup(
                &scope.inputs,
                "input",
                &st.input,
                s.referenced,
                "steering.input",
            )?,
            ratio,
            signals: match &st.signals {
                Some(l) => Some(list(&scope.signals, "signal", l, "steering.signals")?),
                None => None,
            },
        });
    }
    if let Some(d) = &v.drive {
        roles.drive = Some(list(&scope.inputs, "input", d, "drive")?);
    }
    // One name per map entry (`input: wheel`), or none (a plain list).
    let single =
        |value: &Option<Spanned<NameList>>, key: &str| -> Result<Option<Spanned<String>>> {
            let Some(l) = value else { return Ok(None) };
            match l.value.0.as_slice() {
                [one] => Ok(Some(Spanned::new(
                    one.value.clone(),
                    at(one, l.referenced),
                    at(one, l.referenced),
                ))),
                _ => Err(builder.error(
                    l.referenced,
                    format!("vehicle.{key}"),
                    format!("vehicle: one name, found {}", l.value.0.len()),
                )),
            }
        };
    if let Some(b) = &v.brakes {
        let mut brakes = Vec::new();
        for (input, wheel) in &b.value.0 {
            let wheel = match single(wheel, "brakes")? {
                Some(w) => Some(lookup(&scope.bodies, "body", &w, w.referenced, "brakes")?),
                None => None,
            };
            brakes.push(BrakeRole {
                input: lookup(&scope.inputs, "input", input, b.referenced, "brakes")?,
                wheel,
            });
        }
        roles.brakes = Some(brakes);
    }
    if let Some(w) = &v.wheels {
        let mut wheels = Vec::new();
        for (body, tyres) in &w.value.0 {
            wheels.push(WheelRole {
                body: lookup(&scope.bodies, "body", body, w.referenced, "wheels")?,
                tyres: match tyres {
                    Some(l) => Some(list(forces, "force", l, "wheels")?),
                    None => None,
                },
            });
        }
        roles.wheels = Some(wheels);
    }
    if let Some(s) = &v.suspension {
        let mut corners = Vec::new();
        for (corner, coordinates) in &s.value.0 {
            let corner_coordinates = match coordinates {
                Some(l) => list(&scope.coordinates, "coordinate", l, "suspension")?,
                // a plain list: each coordinate is its own corner
                None => vec![lookup(
                    &scope.coordinates,
                    "coordinate",
                    corner,
                    s.referenced,
                    "suspension",
                )?],
            };
            corners.push(SuspensionCorner {
                corner: corner.value.clone(),
                coordinates: corner_coordinates,
            });
        }
        roles.suspension = Some(corners);
    }
    Ok(roles)
}

/// `events:`: the thresholds of the vehicle events (angles in degrees in the file).
fn events(builder: &Builder, file: &ModelFile) -> Result<EventLimits> {
    let mut limits = EventLimits::default();
    let Some(spanned) = &file.events else {
        return Ok(limits);
    };
    let events = &spanned.value;
    let angle = |value: &Spanned<f64>, key: &str| -> Result<f64> {
        let deg = builder.positive(value, key, "events")?;
        if deg < 180.0 {
            Ok(deg.to_radians())
        } else {
            Err(builder.error(
                value.referenced,
                key,
                format!("events: an angle in degrees below 180, found {deg}"),
            ))
        }
    };
    if let Some(a) = &events.rollover_angle_deg {
        limits.rollover_angle = angle(a, "events.rollover_angle_deg")?;
    }
    if let Some(a) = &events.spin_out_angle_deg {
        limits.spin_out_angle = angle(a, "events.spin_out_angle_deg")?;
    }
    if let Some(t) = &events.wheel_lift_time {
        limits.wheel_lift_time = builder.positive(t, "events.wheel_lift_time", "events")?;
    }
    Ok(limits)
}

fn integrator(builder: &Builder, file: &ModelFile) -> Result<IntegratorSettings> {
    let mut settings = IntegratorSettings::default();
    let Some(spanned) = &file.integrator else {
        return Ok(settings);
    };
    let integrator = &spanned.value;
    if let Some(dt) = &integrator.dt {
        settings.dt = builder.positive(dt, "integrator.dt", "integrator")?;
    }
    if let Some(n) = &integrator.max_iterations {
        if n.value == 0 {
            return Err(builder.error(
                n.referenced,
                "integrator.max_iterations",
                "integrator: at least one Newton iteration is needed",
            ));
        }
        settings.max_iterations = n.value as usize;
    }
    if let Some(tol) = &integrator.tolerance {
        settings.tolerance = builder.positive(tol, "integrator.tolerance", "integrator")?;
    }
    if let Some(n) = &integrator.max_halvings {
        let limit = vdyn_formulation::step_driver::MAX_HALVINGS_LIMIT;
        if n.value > limit as u64 {
            return Err(builder.error(
                n.referenced,
                "integrator.max_halvings",
                format!(
                    "integrator: max_halvings {} is more than {limit} (dt/2^{limit} is far below \
                     any time scale of a vehicle; 0 turns step recovery off)",
                    n.value
                ),
            ));
        }
        settings.max_halvings = n.value as usize;
    }
    Ok(settings)
}

fn signal(builder: &Builder, scope: &Scope, i: usize, file: &SignalFile) -> Result<Signal> {
    let path = format!("signals[{i}]");
    let owner = format!("signal `{}`", file.name.value);
    let input: InputId = scope.inputs.get(&file.from.value).ok_or_else(|| {
        builder.error(
            file.from.referenced,
            format!("{path}.from"),
            format!(
                "{owner}: unknown input `{}` {}",
                file.from.value,
                scope.inputs.hint()
            ),
        )
    })?;
    let map = match (&file.gain, &file.table) {
        (Some(gain), None) => {
            SignalMap::Gain(builder.finite(gain, &format!("{path}.gain"), &owner)?)
        }
        (None, Some(table)) => SignalMap::Table(builder.table(
            table,
            &format!("{path}.table"),
            &owner,
            &[file.from.value.as_str()],
            &[file.name.value.as_str()],
            (&file.extrapolate, &format!("{path}.extrapolate")),
        )?),
        (Some(_), Some(table)) => {
            return Err(builder.error(
                table.referenced,
                format!("{path}.table"),
                format!("{owner}: give either `gain` or `table`, not both"),
            ))
        }
        (None, None) => {
            return Err(builder.error(
                file.name.referenced,
                path,
                format!("{owner}: missing key `gain` or `table`"),
            ))
        }
    };
    Ok(Signal {
        name: file.name.value.clone(),
        input,
        map,
    })
}

fn body(builder: &Builder, i: usize, file: &BodyFile) -> Result<Body> {
    let path = format!("bodies[{i}]");
    let owner = format!("body `{}`", file.name.value);
    let mass = builder.positive(&file.mass, &format!("{path}.mass"), &owner)?;
    let com = builder.vec3_or_zero(&file.com, &format!("{path}.com"), &owner)?;
    let entries = builder.finite_array(&file.inertia, &format!("{path}.inertia"), &owner)?;
    let inertia = inertia_tensor(entries);
    if let Err(defect) = check_inertia(&inertia) {
        let message = match defect {
            InertiaDefect::NotPositiveDefinite(m) => format!(
                "{owner}: the inertia tensor is not positive definite (principal moments \
                 {}, {}, {})",
                significant(m[0]),
                significant(m[1]),
                significant(m[2])
            ),
            InertiaDefect::TriangleInequality(m) => format!(
                "{owner}: the inertia tensor breaks the triangle inequality: principal moment \
                 {} exceeds the sum of the other two ({} + {}); no rigid body has such an \
                 inertia",
                significant(m[2]),
                significant(m[0]),
                significant(m[1])
            ),
        };
        return Err(builder.error(file.inertia.referenced, format!("{path}.inertia"), message));
    }
    Ok(Body {
        name: file.name.value.clone(),
        mass,
        com,
        inertia,
    })
}

/// A number to 6 significant digits, printed plainly (`18.0036`, not `1.800362e1`).
fn significant(x: f64) -> String {
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    format!("{rounded}")
}

/// All coordinate names, unique across the model, in numbering order.
fn coordinate_names(builder: &Builder, joints: &[Spanned<JointFile>]) -> Result<Names> {
    let mut names = Names {
        plural: "coordinates",
        index: HashMap::new(),
        ordered: Vec::new(),
    };
    let mut places: Vec<String> = Vec::new();
    for (j, joint) in joints.iter().enumerate() {
        for (k, name) in joint.value.coordinates.value.iter().enumerate() {
            let key_path = format!("joints[{j}].coordinates[{k}]");
            builder.identifier(name, &key_path, "coordinate")?;
            if let Some(&first) = names.index.get(&name.value) {
                return Err(builder.error(
                    name.referenced,
                    key_path,
                    format!(
                        "joint `{}`: duplicate coordinate name `{}` (already a coordinate of {})",
                        joint.value.name.value, name.value, places[first]
                    ),
                ));
            }
            names.index.insert(name.value.clone(), names.ordered.len());
            names.ordered.push(name.value.clone());
            places.push(format!("joint `{}`", joint.value.name.value));
        }
    }
    Ok(names)
}

impl JointFile {
    fn present_keys(&self) -> Vec<(&'static str, Location)> {
        let mut keys = Vec::new();
        if let Some(v) = &self.origin {
            keys.push(("origin", v.referenced));
        }
        if let Some(v) = &self.axis {
            keys.push(("axis", v.referenced));
        }
        if let Some(v) = &self.table {
            keys.push(("table", v.referenced));
        }
        if let Some(v) = &self.rheonomic {
            keys.push(("rheonomic", v.referenced));
        }
        if let Some(v) = &self.extrapolate {
            keys.push(("extrapolate", v.referenced));
        }
        keys
    }
}

const JOINT_TYPES: &str = "free, revolute, prismatic, macro";

fn joint(
    builder: &Builder,
    scope: &Scope,
    j: usize,
    spanned: &Spanned<JointFile>,
    first_coordinate: CoordinateId,
) -> Result<Joint> {
    let file = &spanned.value;
    let path = format!("joints[{j}]");
    let owner = format!("joint `{}`", file.name.value);
    const COMMON: [&str; 6] = [
        "name",
        "type",
        "parent",
        "child",
        "coordinates",
        "allow_lints",
    ];
    let keys = |extra: &[&'static str]| -> Vec<&'static str> {
        COMMON.iter().chain(extra).copied().collect()
    };
    let present = file.present_keys();
    let n = file.coordinates.value.len();
    let count_error = |expected: &str| {
        builder.error(
            file.coordinates.referenced,
            format!("{path}.coordinates"),
            format!(
                "{owner}: a {} joint has {expected}, found {n}",
                file.kind.value
            ),
        )
    };
    let parent = scope.body(
        builder,
        &file.parent,
        &format!("{path}.parent"),
        &owner,
        true,
    )?;
    let child = scope
        .body(
            builder,
            &file.child,
            &format!("{path}.child"),
            &owner,
            false,
        )?
        .unwrap_or_default();
    let axis_kind = |prismatic: bool| -> Result<JointKind> {
        builder.allowed_keys(&present, &keys(&["origin", "axis"]), &path, &owner)?;
        if n != 1 {
            return Err(count_error("1 coordinate"));
        }
        let axis_file = builder.required(&file.axis, "axis", spanned.referenced, &path, &owner)?;
        let axis_path = format!("{path}.axis");
        let axis = builder.vec3(axis_file, &axis_path, &owner)?;
        let norm = axis.norm();
        if norm < 1e-12 {
            return Err(builder.error(
                axis_file.referenced,
                axis_path,
                format!("{owner}: the axis is zero; give a direction such as [0, 1, 0]"),
            ));
        }
        let axis = axis / norm;
        let origin = builder.vec3_or_zero(&file.origin, &format!("{path}.origin"), &owner)?;
        Ok(if prismatic {
            JointKind::Prismatic { origin, axis }
        } else {
            JointKind::Revolute { origin, axis }
        })
    };
    let kind = match file.kind.value.as_str() {
        "free" => {
            builder.allowed_keys(&present, &keys(&[]), &path, &owner)?;
            if n != 6 {
                return Err(count_error(
                    "6 coordinates (x, y, z, then Cardan x-y-z angles)",
                ));
            }
            JointKind::Free
        }
        "revolute" => axis_kind(false)?,
        "prismatic" => axis_kind(true)?,
        "macro" => {
            builder.allowed_keys(
                &present,
                &keys(&["table", "rheonomic", "extrapolate"]),
                &path,
                &owner,
            )?;
            if !(1..=2).contains(&n) {
                return Err(count_error("1 or 2 coordinates"));
            }
            let rheonomic: Option<SignalId> = match &file.rheonomic {
                None => None,
                Some(signal) => {
                    if n == 2 {
                        return Err(builder.error(
                            signal.referenced,
                            format!("{path}.rheonomic"),
                            format!(
                                "{owner}: a macro table has at most 2 variables; this joint \
                                 has 2 coordinates and a rheonomic signal `{}`",
                                signal.value
                            ),
                        ));
                    }
                    Some(scope.signals.get(&signal.value).ok_or_else(|| {
                        builder.error(
                            signal.referenced,
                            format!("{path}.rheonomic"),
                            format!(
                                "{owner}: unknown signal `{}` {}",
                                signal.value,
                                scope.signals.hint()
                            ),
                        )
                    })?)
                }
            };
            let table_file =
                builder.required(&file.table, "table", spanned.referenced, &path, &owner)?;
            let variables: Vec<&str> = file
                .coordinates
                .value
                .iter()
                .map(|c| c.value.as_str())
                .chain(file.rheonomic.as_ref().map(|s| s.value.as_str()))
                .collect();
            // A clamped macro-joint table has zero slopes beyond its range: the joint's columns
            // of the Jacobians, hence of `M`, vanish and `M` is singular. Keeping the edge
            // slope with a held value instead would make the velocity `P̄ q̇` disagree with the
            // position, which the formulation's kinematics assume consistent: refuse it.
            if let Some(mode) = &file.extrapolate {
                if mode.value == "clamp" {
                    return Err(builder.error(
                        mode.referenced,
                        format!("{path}.extrapolate"),
                        format!(
                            "{owner}: `extrapolate: clamp` is refused on a macro-joint table: \
                             clamped, the table's slopes are zero beyond its range, the \
                             joint's columns of the mass matrix vanish and it is singular; use \
                             `linear` (the default, C¹ continuation) or `error` (stop the run)"
                        ),
                    ));
                }
            }
            let table = builder.table(
                table_file,
                &format!("{path}.table"),
                &owner,
                &variables,
                &MACRO_TABLE_OUTPUTS,
                (&file.extrapolate, &format!("{path}.extrapolate")),
            )?;
            JointKind::Macro(MacroJoint {
                dofs: n,
                rheonomic,
                table,
            })
        }
        other => {
            return Err(builder.error(
                file.kind.referenced,
                format!("{path}.type"),
                format!("{owner}: unknown joint type `{other}` (known types: {JOINT_TYPES})"),
            ))
        }
    };
    Ok(Joint {
        name: file.name.value.clone(),
        parent,
        child,
        kind,
        first_coordinate,
    })
}

impl ForceFile {
    fn present_keys(&self) -> Vec<(&'static str, Location)> {
        fn at<T>(
            keys: &mut Vec<(&'static str, Location)>,
            key: &'static str,
            v: &Option<Spanned<T>>,
        ) {
            if let Some(v) = v {
                keys.push((key, v.referenced));
            }
        }
        let mut keys = Vec::new();
        at(&mut keys, "coordinate", &self.coordinate);
        at(&mut keys, "motion_ratio", &self.motion_ratio);
        at(&mut keys, "stiffness", &self.stiffness);
        at(&mut keys, "preload", &self.preload);
        at(&mut keys, "force", &self.force);
        at(&mut keys, "damping", &self.damping);
        at(&mut keys, "a", &self.a);
        at(&mut keys, "b", &self.b);
        at(&mut keys, "free_length", &self.free_length);
        at(&mut keys, "wheel", &self.wheel);
        at(&mut keys, "input", &self.input);
        at(&mut keys, "body", &self.body);
        at(&mut keys, "point", &self.point);
        at(&mut keys, "cd", &self.cd);
        at(&mut keys, "area", &self.area);
        at(&mut keys, "air_density", &self.air_density);
        at(&mut keys, "tir", &self.tir);
        at(&mut keys, "offset", &self.offset);
        at(&mut keys, "side", &self.side);
        at(&mut keys, "contact", &self.contact);
        at(&mut keys, "use_mode", &self.use_mode);
        at(&mut keys, "relaxation", &self.relaxation);
        at(&mut keys, "left", &self.left);
        at(&mut keys, "right", &self.right);
        keys
    }
}

const FORCE_TYPES: &str = "coordinate_spring, coordinate_damper, point_spring_damper, \
     wheel_torque, aero, tyre, anti_roll_bar";

fn force(
    builder: &Builder,
    scope: &Scope,
    joints: &[Joint],
    parent_joint: &[Option<JointId>],
    i: usize,
    spanned: &Spanned<ForceFile>,
) -> Result<Force> {
    let file = &spanned.value;
    let path = format!("forces[{i}]");
    let owner = format!("force `{}`", file.name.value);
    let present = file.present_keys();
    let allow = |extra: &[&str]| {
        let keys: Vec<&str> = ["name", "type", "allow_lints"]
            .iter()
            .chain(extra)
            .copied()
            .collect();
        builder.allowed_keys(&present, &keys, &path, &owner)
    };
    let missing = |key: &str| {
        builder.error(
            spanned.referenced,
            path.as_str(),
            format!("{owner}: missing key `{key}`"),
        )
    };
    let key = |k: &str| format!("{path}.{k}");
    let coordinate = || -> Result<(CoordinateId, f64)> {
        let c = builder.required(
            &file.coordinate,
            "coordinate",
            spanned.referenced,
            &path,
            &owner,
        )?;
        let id = scope.coordinates.get(&c.value).ok_or_else(|| {
            builder.error(
                c.referenced,
                key("coordinate"),
                format!(
                    "{owner}: unknown coordinate `{}` {}",
                    c.value,
                    scope.coordinates.hint()
                ),
            )
        })?;
        let motion_ratio = match &file.motion_ratio {
            None => 1.0,
            Some(mr) => {
                let v = builder.finite(mr, &key("motion_ratio"), &owner)?;
                if v == 0.0 {
                    return Err(builder.error(
                        mr.referenced,
                        key("motion_ratio"),
                        format!("{owner}: a motion ratio of zero disconnects the element"),
                    ));
                }
                v
            }
        };
        Ok((id, motion_ratio))
    };
    // The revolute spin joint of a wheel body.
    let spin_joint = |wheel: &Spanned<String>| -> Result<(BodyId, JointId)> {
        let body = scope
            .body(builder, wheel, &key("wheel"), &owner, false)?
            .unwrap_or_default();
        let j = parent_joint[body].unwrap_or_default();
        match joints[j].kind {
            JointKind::Revolute { .. } => Ok((body, j)),
            _ => Err(builder.error(
                wheel.referenced,
                key("wheel"),
                format!(
                    "{owner}: the parent joint `{}` of wheel `{}` is not revolute; a wheel spins \
                     on a revolute joint",
                    joints[j].name, wheel.value
                ),
            )),
        }
    };
    let table_law = |variable: &str| -> Result<Option<Law>> {
        match &file.force {
            None => Ok(None),
            Some(f) => Ok(Some(Law::Table(builder.table(
                &f.value.table,
                &format!("{path}.force.table"),
                &owner,
                &[variable],
                &["force"],
                (&f.value.extrapolate, &format!("{path}.force.extrapolate")),
            )?))),
        }
    };
    let kind = match file.kind.value.as_str() {
        "coordinate_spring" => {
            allow(&[
                "coordinate",
                "motion_ratio",
                "stiffness",
                "preload",
                "force",
            ])?;
            let (coordinate, motion_ratio) = coordinate()?;
            let law = match (&file.stiffness, table_law("deflection")?) {
                (Some(k), None) => Law::Linear {
                    slope: builder.non_negative(k, &key("stiffness"), &owner)?,
                    offset: match &file.preload {
                        Some(p) => builder.finite(p, &key("preload"), &owner)?,
                        None => 0.0,
                    },
                },
                (None, Some(law)) => {
                    if let Some(p) = &file.preload {
                        return Err(builder.error(
                            p.referenced,
                            key("preload"),
                            format!(
                                "{owner}: `preload` goes with `stiffness`; a force table \
                                 holds its own preload"
                            ),
                        ));
                    }
                    law
                }
                (Some(k), Some(_)) => {
                    return Err(builder.error(
                        k.referenced,
                        key("stiffness"),
                        format!("{owner}: give either `stiffness` or `force`, not both"),
                    ))
                }
                (None, None) => return Err(missing("stiffness` or `force")),
            };
            ForceKind::CoordinateSpring {
                coordinate,
                motion_ratio,
                law,
            }
        }
        "coordinate_damper" => {
            allow(&["coordinate", "motion_ratio", "damping", "force"])?;
            let (coordinate, motion_ratio) = coordinate()?;
            let law = match (&file.damping, table_law("velocity")?) {
                (Some(c), None) => Law::Linear {
                    slope: builder.non_negative(c, &key("damping"), &owner)?,
                    offset: 0.0,
                },
                (None, Some(law)) => law,
                (Some(c), Some(_)) => {
                    return Err(builder.error(
                        c.referenced,
                        key("damping"),
                        format!("{owner}: give either `damping` or `force`, not both"),
                    ))
                }
                (None, None) => return Err(missing("damping` or `force")),
            };
            ForceKind::CoordinateDamper {
                coordinate,
                motion_ratio,
                law,
            }
        }
        "point_spring_damper" => {
            allow(&["a", "b", "stiffness", "damping", "free_length"])?;
            let end = |p: &Option<Spanned<BodyPointFile>>, k: &str| -> Result<BodyPoint> {
                let p = builder.required(p, k, spanned.referenced, &path, &owner)?;
                Ok(BodyPoint {
                    body: scope.body(
                        builder,
                        &p.value.body,
                        &key(&format!("{k}.body")),
                        &owner,
                        true,
                    )?,
                    point: builder.vec3(&p.value.point, &key(&format!("{k}.point")), &owner)?,
                })
            };
            let a = end(&file.a, "a")?;
            let b = end(&file.b, "b")?;
            if a.body == b.body {
                let b_file = file.b.as_ref().map(|b| b.value.body.referenced);
                return Err(builder.error(
                    b_file.unwrap_or(spanned.referenced),
                    key("b.body"),
                    format!(
                        "{owner}: both ends are on `{}`; a spring-damper joins two different \
                         bodies",
                        file.a
                            .as_ref()
                            .map(|a| a.value.body.value.as_str())
                            .unwrap_or("")
                    ),
                ));
            }
            let stiffness = builder.required(
                &file.stiffness,
                "stiffness",
                spanned.referenced,
                &path,
                &owner,
            )?;
            let free_length = builder.required(
                &file.free_length,
                "free_length",
                spanned.referenced,
                &path,
                &owner,
            )?;
            ForceKind::PointSpringDamper {
                a,
                b,
                stiffness: builder.non_negative(stiffness, &key("stiffness"), &owner)?,
                damping: match &file.damping {
                    Some(c) => builder.non_negative(c, &key("damping"), &owner)?,
                    None => 0.0,
                },
                free_length: builder.non_negative(free_length, &key("free_length"), &owner)?,
            }
        }
        "wheel_torque" => {
            allow(&["wheel", "input"])?;
            let wheel =
                builder.required(&file.wheel, "wheel", spanned.referenced, &path, &owner)?;
            let input =
                builder.required(&file.input, "input", spanned.referenced, &path, &owner)?;
            let (_, joint) = spin_joint(wheel)?;
            let input_id = scope.inputs.get(&input.value).ok_or_else(|| {
                builder.error(
                    input.referenced,
                    key("input"),
                    format!(
                        "{owner}: unknown input `{}` {}",
                        input.value,
                        scope.inputs.hint()
                    ),
                )
            })?;
            ForceKind::WheelTorque {
                joint,
                input: input_id,
            }
        }
        "aero" => {
            allow(&["body", "point", "cd", "area", "air_density"])?;
            let body = builder.required(&file.body, "body", spanned.referenced, &path, &owner)?;
            let point =
                builder.required(&file.point, "point", spanned.referenced, &path, &owner)?;
            let cd = builder.required(&file.cd, "cd", spanned.referenced, &path, &owner)?;
            let area = builder.required(&file.area, "area", spanned.referenced, &path, &owner)?;
            ForceKind::Aero {
                body: scope
                    .body(builder, body, &key("body"), &owner, false)?
                    .unwrap_or_default(),
                point: builder.vec3(point, &key("point"), &owner)?,
                cd: builder.non_negative(cd, &key("cd"), &owner)?,
                area: builder.non_negative(area, &key("area"), &owner)?,
                air_density: match &file.air_density {
                    Some(rho) => builder.positive(rho, &key("air_density"), &owner)?,
                    None => 1.206,
                },
            }
        }
        "tyre" => {
            allow(&[
                "wheel",
                "tir",
                "offset",
                "side",
                "contact",
                "use_mode",
                "relaxation",
            ])?;
            let wheel =
                builder.required(&file.wheel, "wheel", spanned.referenced, &path, &owner)?;
            let tir = builder.required(&file.tir, "tir", spanned.referenced, &path, &owner)?;
            let (wheel_body, joint) = spin_joint(wheel)?;
            let tir_path = builder.resolve(&tir.value);
            if !tir_path.is_file() {
                return Err(builder.error(
                    tir.referenced,
                    key("tir"),
                    format!(
                        "{owner}: tyre property file `{}` not found (looked for {})",
                        tir.value,
                        tir_path.display()
                    ),
                ));
            }
            ForceKind::Tyre(TyreElement {
                wheel: wheel_body,
                spin_joint: joint,
                tir: tir_path,
                offset: builder.vec3_or_zero(&file.offset, &key("offset"), &owner)?,
                side: match &file.side {
                    None => TyreSide::Left,
                    Some(side) => match side.value.as_str() {
                        "left" => TyreSide::Left,
                        "right" => TyreSide::Right,
                        other => {
                            return Err(builder.error(
                                side.referenced,
                                key("side"),
                                format!("{owner}: unknown tyre side `{other}` (known: left, right)"),
                            ))
                        }
                    },
                },
                contact: match &file.contact {
                    None => ContactMethod::SinglePoint,
                    Some(contact) => match contact.value.as_str() {
                        "single_point" => ContactMethod::SinglePoint,
                        "enveloping" => ContactMethod::Enveloping,
                        other => {
                            return Err(builder.error(
                                contact.referenced,
                                key("contact"),
                                format!(
                                    "{owner}: unknown contact method `{other}` (known: single_point, enveloping)"
                                ),
                            ))
                        }
                    },
                },
                use_mode: match &file.use_mode {
                    None => TYRE_USE_MODE,
                    Some(code) => UseMode::from_code(code.value).map_err(|e| {
                        builder.error(code.referenced, key("use_mode"), format!("{owner}: {e}"))
                    })?,
                },
                relaxation: file.relaxation.as_ref().is_some_and(|r| r.value),
            })
        }
        "anti_roll_bar"
            if [&file.left, &file.right]
                .iter()
                .any(|s| s.as_ref().is_some_and(|s| s.value.coordinate.is_none())) =>
        {
            point_anti_roll_bar(builder, scope, joints, parent_joint, spanned, &path, &owner)?
        }
        "anti_roll_bar" => {
            // `body` is a key of the type (the point form's mount), listed so the message
            // names both forms' keys; with coordinate sides it is refused by its cause
            allow(&["stiffness", "damping", "left", "right", "body"])?;
            if let Some(b) = &file.body {
                return Err(builder.error(
                    b.referenced,
                    key("body"),
                    format!(
                        "{owner}: `body` (the bar's mount) belongs to the point form: give each \
                         side `body` and `point` in place of `coordinate` and `motion_ratio`, or \
                         leave `body` out"
                    ),
                ));
            }
            let side = |name: &str| -> Result<(CoordinateId, f64, f64, Location)> {
                let side = builder.required(
                    if name == "left" {
                        &file.left
                    } else {
                        &file.right
                    },
                    name,
                    spanned.referenced,
                    &path,
                    &owner,
                )?;
                let Some(c) = &side.value.coordinate else {
                    unreachable!("a side without `coordinate` is the point form, built above")
                };
                if let Some(b) = &side.value.body {
                    return Err(builder.error(
                        b.referenced,
                        key(&format!("{name}.body")),
                        format!(
                            "{owner}: `{name}` gives both `coordinate` (the coordinate form) and \
                             `body` (the point form); give one"
                        ),
                    ));
                }
                let id = scope.coordinates.get(&c.value).ok_or_else(|| {
                    builder.error(
                        c.referenced,
                        key(&format!("{name}.coordinate")),
                        format!(
                            "{owner}: unknown coordinate `{}` {}",
                            c.value,
                            scope.coordinates.hint()
                        ),
                    )
                })?;
                let lever_arm = builder.positive(
                    &side.value.lever_arm,
                    &key(&format!("{name}.lever_arm")),
                    &owner,
                )?;
                let motion_ratio = match &side.value.motion_ratio {
                    None => 1.0,
                    Some(mr) => {
                        let k = key(&format!("{name}.motion_ratio"));
                        let v = builder.finite(mr, &k, &owner)?;
                        if v == 0.0 {
                            return Err(builder.error(
                                mr.referenced,
                                k,
                                format!("{owner}: a motion ratio of zero disconnects the side"),
                            ));
                        }
                        v
                    }
                };
                Ok((id, lever_arm, motion_ratio, c.referenced))
            };
            let (left, lever_left, ratio_left, _) = side("left")?;
            let (right, lever_right, ratio_right, at_right) = side("right")?;
            if left == right {
                return Err(builder.error(
                    at_right,
                    key("right.coordinate"),
                    format!(
                        "{owner}: both sides are on coordinate `{}`; a bar couples two \
                         different coordinates",
                        scope_name(&file.right)
                    ),
                ));
            }
            let stiffness = builder.required(
                &file.stiffness,
                "stiffness",
                spanned.referenced,
                &path,
                &owner,
            )?;
            ForceKind::AntiRollBar(AntiRollBar {
                coordinates: [left, right],
                stiffness: builder.non_negative(stiffness, &key("stiffness"), &owner)?,
                damping: match &file.damping {
                    Some(c) => builder.non_negative(c, &key("damping"), &owner)?,
                    None => 0.0,
                },
                lever_arms: [lever_left, lever_right],
                motion_ratios: [ratio_left, ratio_right],
            })
        }
        other => {
            return Err(builder.error(
                file.kind.referenced,
                key("type"),
                format!("{owner}: unknown force type `{other}` (known types: {FORCE_TYPES})"),
            ))
        }
    };
    Ok(Force {
        name: file.name.value.clone(),
        kind,
    })
}

/// The point form of `anti_roll_bar` (`forces::anti_roll_bar`, "The point form"): the bar
/// mounted on `body`, each side `{body, point, lever_arm}`, the drop-link body below the mount.
fn point_anti_roll_bar(
    builder: &Builder,
    scope: &Scope,
    joints: &[Joint],
    parent_joint: &[Option<JointId>],
    spanned: &Spanned<ForceFile>,
    path: &str,
    owner: &str,
) -> Result<ForceKind> {
    let file = &spanned.value;
    let key = |k: &str| format!("{path}.{k}");
    builder.allowed_keys(
        &file.present_keys(),
        &[
            "name",
            "type",
            "allow_lints",
            "body",
            "stiffness",
            "damping",
            "left",
            "right",
        ],
        path,
        owner,
    )?;
    let mount_name = builder.required(&file.body, "body", spanned.referenced, path, owner)?;
    let mount = scope
        .body(builder, mount_name, &key("body"), owner, false)?
        .unwrap_or_default();
    let mut ends = Vec::new();
    let mut lever_arms = [0.0; 2];
    for (s, name) in ["left", "right"].into_iter().enumerate() {
        let side = builder.required(
            if s == 0 { &file.left } else { &file.right },
            name,
            spanned.referenced,
            path,
            owner,
        )?;
        let side_key = |k: &str| key(&format!("{name}.{k}"));
        if let Some(c) = &side.value.coordinate {
            return Err(builder.error(
                c.referenced,
                side_key("coordinate"),
                format!(
                    "{owner}: one side gives `body` and `point` (the point form), `{name}` a \
                     `coordinate`: give both sides in the same form"
                ),
            ));
        }
        if let Some(mr) = &side.value.motion_ratio {
            return Err(builder.error(
                mr.referenced,
                side_key("motion_ratio"),
                format!(
                    "{owner}: the point form takes its motion ratio from the geometry; \
                     `motion_ratio` belongs to the coordinate form"
                ),
            ));
        }
        let body_name = builder.required(&side.value.body, "body", side.referenced, path, owner)?;
        let point = builder.required(&side.value.point, "point", side.referenced, path, owner)?;
        let body = scope
            .body(builder, body_name, &side_key("body"), owner, false)?
            .unwrap_or_default();
        // the drop-link body must hang below the mount, or its lift over the mount is not
        // the suspension's travel
        let mut current = Some(body);
        let mut below = false;
        while let Some(b) = current {
            if b == mount {
                below = b != body;
                break;
            }
            current = parent_joint[b].and_then(|j| joints[j].parent);
        }
        if !below {
            return Err(builder.error(
                body_name.referenced,
                side_key("body"),
                format!(
                    "{owner}: `{}` is not below the bar's mount `{}` in the joint tree",
                    body_name.value, mount_name.value
                ),
            ));
        }
        lever_arms[s] = builder.positive(&side.value.lever_arm, &side_key("lever_arm"), owner)?;
        ends.push(BodyPoint {
            body: Some(body),
            point: builder.vec3(point, &side_key("point"), owner)?,
        });
    }
    if ends[0].body == ends[1].body {
        return Err(builder.error(
            file.right
                .as_ref()
                .map(|r| r.referenced)
                .unwrap_or(spanned.referenced),
            key("right.body"),
            format!("{owner}: both drop links are on the same body"),
        ));
    }
    let stiffness = builder.required(
        &file.stiffness,
        "stiffness",
        spanned.referenced,
        path,
        owner,
    )?;
    Ok(ForceKind::PointAntiRollBar(PointAntiRollBar {
        mount,
        ends: [ends[0].clone(), ends[1].clone()],
        stiffness: builder.non_negative(stiffness, &key("stiffness"), owner)?,
        damping: match &file.damping {
            Some(c) => builder.non_negative(c, &key("damping"), owner)?,
            None => 0.0,
        },
        lever_arms,
    }))
}

/// The coordinate named by a bar side, as written.
fn scope_name(side: &Option<Spanned<BarSideFile>>) -> &str {
    side.as_ref()
        .and_then(|s| s.value.coordinate.as_ref())
        .map(|c| c.value.as_str())
        .unwrap_or("")
}

/// The tyre element's default use mode, 211: limit checks off (the element does its own
/// low-speed treatment), TNO alpha*, no turn slip.
const TYRE_USE_MODE: UseMode = UseMode {
    limit_checks: false,
    alpha_star: false,
    turn_slip: false,
};

impl RoadFile {
    fn present_keys(&self) -> Vec<(&'static str, Location)> {
        fn at<T>(
            keys: &mut Vec<(&'static str, Location)>,
            key: &'static str,
            v: &Option<Spanned<T>>,
        ) {
            if let Some(v) = v {
                keys.push((key, v.referenced));
            }
        }
        let mut keys = Vec::new();
        at(&mut keys, "mu", &self.mu);
        at(&mut keys, "height0", &self.height0);
        at(&mut keys, "slope", &self.slope);
        at(&mut keys, "bank", &self.bank);
        at(&mut keys, "x0", &self.x0);
        at(&mut keys, "length", &self.length);
        at(&mut keys, "height", &self.height);
        at(&mut keys, "edge", &self.edge);
        at(&mut keys, "amplitude", &self.amplitude);
        at(&mut keys, "wavelength", &self.wavelength);
        at(&mut keys, "amplitude_y", &self.amplitude_y);
        at(&mut keys, "wavelength_y", &self.wavelength_y);
        at(&mut keys, "file", &self.file);
        at(&mut keys, "interpolation", &self.interpolation);
        at(&mut keys, "triangle_size", &self.triangle_size);
        at(&mut keys, "cell_size", &self.cell_size);
        at(&mut keys, "placement", &self.placement);
        at(&mut keys, "regions", &self.regions);
        keys
    }
}

const ROAD_TYPES: &str = "flat, ramp, bump, cleat, sine, height_grid, mesh, crg";

pub(crate) fn road(builder: &Builder, file: &Option<Spanned<RoadFile>>) -> Result<RoadSpec> {
    use vdyn_formulation::road::{
        CrgNanFill, CrgPlacement, FrictionRegion, GridInterpolation, DEFAULT_TRIANGLE_SIZE,
        FLAT_TRIANGLE_SIZE,
    };
    let Some(spanned) = file else {
        return Ok(RoadSpec::default());
    };
    let road = &spanned.value;
    let owner = format!("road `{}`", road.kind.value);
    let present = road.present_keys();
    let allow = |extra: &[&str]| {
        let keys: Vec<&str> = ["type", "mu", "regions"]
            .iter()
            .chain(extra)
            .copied()
            .collect();
        builder.allowed_keys(&present, &keys, "road", &owner)
    };
    let key = |k: &str| format!("road.{k}");
    let required = |value: &Option<Spanned<f64>>, k: &str| -> Result<f64> {
        let v = builder.required(value, k, spanned.referenced, "road", &owner)?;
        builder.finite(v, &key(k), &owner)
    };
    let positive = |value: &Option<Spanned<f64>>, k: &str| -> Result<f64> {
        let v = builder.required(value, k, spanned.referenced, "road", &owner)?;
        builder.positive(v, &key(k), &owner)
    };
    let optional = |value: &Option<Spanned<f64>>, k: &str, default: f64| -> Result<f64> {
        match value {
            Some(v) => builder.finite(v, &key(k), &owner),
            None => Ok(default),
        }
    };
    let optional_positive = |value: &Option<Spanned<f64>>, k: &str, default: f64| -> Result<f64> {
        match value {
            Some(v) => builder.positive(v, &key(k), &owner),
            None => Ok(default),
        }
    };
    let file_path = || -> Result<PathBuf> {
        let f = builder.required(&road.file, "file", spanned.referenced, "road", &owner)?;
        let path = builder.resolve(&f.value);
        if !path.is_file() {
            return Err(builder.error(
                f.referenced,
                key("file"),
                format!(
                    "{owner}: road file `{}` not found (looked for {})",
                    f.value,
                    path.display()
                ),
            ));
        }
        Ok(path)
    };
    let mu = optional_positive(&road.mu, "mu", 1.0)?;
    let mut regions = Vec::new();
    if let Some(list) = &road.regions {
        for (i, region) in list.value.iter().enumerate() {
            let r = &region.value;
            let path = format!("road.regions[{i}]");
            let bound = |v: &Option<Spanned<f64>>, k: &str, default: f64| -> Result<f64> {
                match v {
                    Some(v) => builder.finite(v, &format!("{path}.{k}"), &owner),
                    None => Ok(default),
                }
            };
            let (x_min, x_max) = (
                bound(&r.x_min, "x_min", f64::NEG_INFINITY)?,
                bound(&r.x_max, "x_max", f64::INFINITY)?,
            );
            let (y_min, y_max) = (
                bound(&r.y_min, "y_min", f64::NEG_INFINITY)?,
                bound(&r.y_max, "y_max", f64::INFINITY)?,
            );
            if !(x_min < x_max && y_min < y_max) {
                return Err(builder.error(
                    region.referenced,
                    path,
                    format!("{owner}: friction region {i} is empty (x {x_min} .. {x_max}, y {y_min} .. {y_max})"),
                ));
            }
            regions.push(FrictionRegion::rectangle(
                x_min,
                x_max,
                y_min,
                y_max,
                builder.positive(&r.mu, &format!("{path}.mu"), &owner)?,
            ));
        }
    }
    let height0 = optional(&road.height0, "height0", 0.0)?;
    Ok(match road.kind.value.as_str() {
        "flat" => {
            allow(&["height0", "slope", "bank", "triangle_size"])?;
            RoadConfig::Flat {
                height0,
                slope: optional(&road.slope, "slope", 0.0)?,
                bank: optional(&road.bank, "bank", 0.0)?,
                mu,
                regions,
                triangle_size: optional_positive(
                    &road.triangle_size,
                    "triangle_size",
                    FLAT_TRIANGLE_SIZE,
                )?,
            }
        }
        kind @ ("ramp" | "bump") => {
            allow(&["height0", "x0", "length", "height", "triangle_size"])?;
            let (x0, length, height) = (
                required(&road.x0, "x0")?,
                positive(&road.length, "length")?,
                required(&road.height, "height")?,
            );
            let triangle_size =
                optional_positive(&road.triangle_size, "triangle_size", DEFAULT_TRIANGLE_SIZE)?;
            if kind == "ramp" {
                RoadConfig::Ramp {
                    height0,
                    x0,
                    length,
                    height,
                    mu,
                    regions,
                    triangle_size,
                }
            } else {
                RoadConfig::Bump {
                    height0,
                    x0,
                    length,
                    height,
                    mu,
                    regions,
                    triangle_size,
                }
            }
        }
        "cleat" => {
            allow(&["height0", "x0", "length", "height", "edge", "triangle_size"])?;
            let length = positive(&road.length, "length")?;
            let edge = optional_positive(&road.edge, "edge", (0.25 * length).min(0.005))?;
            if 2.0 * edge > length {
                let at = road
                    .edge
                    .as_ref()
                    .map_or(spanned.referenced, |e| e.referenced);
                return Err(builder.error(
                    at,
                    key("edge"),
                    format!("{owner}: the two flanks ({edge} m each) are longer than the cleat ({length} m)"),
                ));
            }
            RoadConfig::Cleat {
                height0,
                x0: required(&road.x0, "x0")?,
                length,
                height: required(&road.height, "height")?,
                edge,
                mu,
                regions,
                triangle_size: optional_positive(
                    &road.triangle_size,
                    "triangle_size",
                    DEFAULT_TRIANGLE_SIZE.min(0.5 * edge),
                )?,
            }
        }
        "sine" => {
            allow(&[
                "height0",
                "x0",
                "amplitude",
                "wavelength",
                "amplitude_y",
                "wavelength_y",
                "triangle_size",
            ])?;
            let wavelength_y = match &road.wavelength_y {
                Some(w) => builder.non_negative(w, &key("wavelength_y"), &owner)?,
                None => 0.0,
            };
            RoadConfig::Sine {
                height0,
                x0: optional(&road.x0, "x0", 0.0)?,
                amplitude: required(&road.amplitude, "amplitude")?,
                wavelength: positive(&road.wavelength, "wavelength")?,
                amplitude_y: optional(&road.amplitude_y, "amplitude_y", 0.0)?,
                wavelength_y,
                mu,
                regions,
                triangle_size: optional_positive(
                    &road.triangle_size,
                    "triangle_size",
                    DEFAULT_TRIANGLE_SIZE,
                )?,
            }
        }
        "height_grid" => {
            allow(&["file", "interpolation", "triangle_size"])?;
            let interpolation = match &road.interpolation {
                None => GridInterpolation::Bilinear,
                Some(i) => match i.value.as_str() {
                    "bilinear" => GridInterpolation::Bilinear,
                    "bicubic" => GridInterpolation::Bicubic,
                    other => {
                        return Err(builder.error(
                            i.referenced,
                            key("interpolation"),
                            format!(
                            "{owner}: unknown interpolation `{other}` (known: bilinear, bicubic)"
                        ),
                        ))
                    }
                },
            };
            RoadConfig::HeightGrid {
                path: file_path()?,
                interpolation,
                mu,
                regions,
                triangle_size: optional_positive(
                    &road.triangle_size,
                    "triangle_size",
                    DEFAULT_TRIANGLE_SIZE,
                )?,
            }
        }
        "mesh" => {
            allow(&["file", "cell_size"])?;
            RoadConfig::Mesh {
                obj: file_path()?,
                mu,
                materials: Vec::new(),
                regions,
                cell_size: match &road.cell_size {
                    Some(c) => Some(builder.positive(c, &key("cell_size"), &owner)?),
                    None => None,
                },
            }
        }
        "crg" => {
            allow(&["file", "placement", "triangle_size"])?;
            let placement = match &road.placement {
                Some(p) => {
                    let [dx, dy, dz, dphi] = builder.finite_array(p, &key("placement"), &owner)?;
                    CrgPlacement { dx, dy, dz, dphi }
                }
                None => CrgPlacement::default(),
            };
            RoadConfig::Crg {
                path: file_path()?,
                placement,
                nan_fill: CrgNanFill::default(),
                mu,
                regions,
                triangle_size: optional_positive(
                    &road.triangle_size,
                    "triangle_size",
                    DEFAULT_TRIANGLE_SIZE,
                )?,
            }
        }
        other => {
            return Err(builder.error(
                road.kind.referenced,
                "road.type",
                format!("road: unknown road type `{other}` (known types: {ROAD_TYPES})"),
            ))
        }
    })
}
