//! The run-time workspace of the generic solver (Pinocchio's model/data split): everything a
//! model evaluation computes, allocated once by [`Data::new`] so that `evaluate` and a time step
//! do not allocate.

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, Vector3, Vector6};

use crate::error::SolverError;
use crate::forces::{ForceWork, Points, TyreResult};
use crate::joint::{JointMap, MAX_JOINT_DOFS};
use crate::kinematics::{self, point_jacobian, BodyKinematics, JointKinematics};
use crate::model::{
    BodyId, ForceKind, JointKind, Model, SignalMap, TyreElement, MACRO_TABLE_OUTPUTS,
};
use crate::road::build;
use crate::signal::InputSample;
use crate::spatial::{Mat6, Vec3, Vec6};
use crate::table::Table;
use crate::tyre::{MagicFormula, TyreParams};
use crate::tyre_force::{file_side, RelaxationState, TyreContactOutput, TyreSlot};
use std::sync::Arc;

/// 6 × `MAX_JOINT_DOFS` columns of body-coordinate velocities per unit joint rate (`b`, `ḃ`);
/// only the joint's first `n` columns are used.
pub type MotionColumns = SMatrix<f64, 6, MAX_JOINT_DOFS>;

/// The state of one body after an evaluation (all global; the forward pass's
/// [`BodyKinematics`] in nalgebra types for the force elements, outputs and callers).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyState {
    /// Frame origin `r`.
    pub position: Vector3<f64>,
    /// Frame rotation `A` (body to global).
    pub rotation: Matrix3<f64>,
    /// Centre of mass `g`.
    pub com: Vector3<f64>,
    /// Body coordinates `Z = [ṡ; ω]` (seed eq. 2): `ṡ` is the velocity of the body point at the
    /// global origin.
    pub velocity: Vector6<f64>,
    /// `D`: the part of `Ż` not proportional to `q̈` (`Ż = Σ_path b q̈ + D`).
    pub bias_acceleration: Vector6<f64>,
    /// Inertia about the COM, global axes, `J = A J_local Aᵀ`.
    pub inertia: Matrix3<f64>,
}

impl BodyState {
    fn new() -> BodyState {
        BodyState {
            position: Vector3::zeros(),
            rotation: Matrix3::identity(),
            com: Vector3::zeros(),
            velocity: Vector6::zeros(),
            bias_acceleration: Vector6::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// Angular velocity `ω`.
    pub fn angular_velocity(&self) -> Vector3<f64> {
        self.velocity.fixed_rows::<3>(3).into_owned()
    }

    /// Global position of a point given in the body frame.
    pub fn point_position(&self, local: &Vector3<f64>) -> Vector3<f64> {
        self.position + self.rotation * local
    }

    /// Velocity of the body point currently at global position `r` (`v = ṡ + ω × r`).
    pub fn velocity_at(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.velocity.fixed_rows::<3>(0) + self.angular_velocity().cross(r)
    }

    /// Velocity of a point given in the body frame.
    pub fn point_velocity(&self, local: &Vector3<f64>) -> Vector3<f64> {
        self.velocity_at(&self.point_position(local))
    }

    /// Velocity of the frame origin, `ṙ = ṡ − r × ω`.
    pub fn origin_velocity(&self) -> Vector3<f64> {
        self.velocity_at(&self.position)
    }
}

/// The kinematic quantities of one joint after an evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// The joint's kinematic map (parent frame).
    pub map: JointMap<f64>,
    /// `b = [u + r_c × w; w]` (global, DESIGN §3).
    pub b: MotionColumns,
    /// `e`: body-coordinate velocity per unit rheonomic rate `δ̇`.
    pub e: Vector6<f64>,
    /// `d = ḃ q̇ + ė δ̇ + e δ̈`.
    pub d: Vector6<f64>,
}

impl JointState {
    fn new() -> JointState {
        JointState {
            map: JointMap::default(),
            b: MotionColumns::zeros(),
            e: Vector6::zeros(),
            d: Vector6::zeros(),
        }
    }
}

/// Workspace of the Newton iterations (time step and settle).
#[derive(Debug, Clone, Default)]
pub(crate) struct NewtonWork {
    pub tangent: DMatrix<f64>,
    pub pivots: Vec<usize>,
    pub residual: DVector<f64>,
    pub rhs: DVector<f64>,
    pub delta: DVector<f64>,
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
    pub qd_star: DVector<f64>,
    pub qdd_star: DVector<f64>,
    /// The state at the start of a substep (step recovery).
    pub substep_q: DVector<f64>,
    pub substep_qd: DVector<f64>,
    pub substep_qdd: DVector<f64>,
    /// The committed slip-relaxation states at the start of a step, in `Data::tyres` order
    /// (restored when a level of substeps fails); sized by `Data::new`.
    pub relaxation_start: Vec<Option<RelaxationState>>,
}

impl NewtonWork {
    fn new(nq: usize) -> NewtonWork {
        NewtonWork {
            tangent: DMatrix::zeros(nq, nq),
            pivots: vec![0; nq],
            residual: DVector::zeros(nq),
            rhs: DVector::zeros(nq),
            delta: DVector::zeros(nq),
            q: DVector::zeros(nq),
            qd: DVector::zeros(nq),
            qdd: DVector::zeros(nq),
            qd_star: DVector::zeros(nq),
            qdd_star: DVector::zeros(nq),
            substep_q: DVector::zeros(nq),
            substep_qd: DVector::zeros(nq),
            substep_qdd: DVector::zeros(nq),
            relaxation_start: Vec::new(),
        }
    }
}

/// Everything `evaluate` computes, with public fields for outputs and the CLI.
#[derive(Debug, Clone)]
pub struct Data {
    /// Time of the last evaluation.
    pub t: f64,
    /// Per body, indexed like `Model::bodies`.
    pub bodies: Vec<BodyState>,
    /// Per joint, indexed like `Model::joints`.
    pub joints: Vec<JointState>,
    /// Signals `δ, δ̇, δ̈`, indexed like `Model::signals`.
    pub signals: Vec<InputSample>,
    /// `M` (nq × nq).
    pub mass: DMatrix<f64>,
    /// `Q`: gravity, force elements and velocity terms, so that `M q̈ = Q`.
    pub forces: DVector<f64>,
    /// `K = −∂Q/∂q` (force elements; gravity's is neglected).
    pub stiffness: DMatrix<f64>,
    /// `C = −∂Q/∂q̇`.
    pub damping: DMatrix<f64>,
    /// Table evaluations outside their range since `Data::new` (DESIGN §3: count and report;
    /// per table: `Table::range_exits`).
    pub table_clamps: u64,
    /// The forward pass's results per body and joint (the generic formulation's state).
    pub(crate) body_kinematics: Vec<BodyKinematics<f64>>,
    pub(crate) joint_kinematics: Vec<JointKinematics<f64>>,
    /// Composite `M̂` and `Q̂ = Q̄ − M̄ D + Σ children` per body (backward pass).
    pub(crate) composite_mass: Vec<Mat6<f64>>,
    pub(crate) composite_force: Vec<Vec6<f64>>,
    /// Workspace of the force elements (point Jacobians, a length's partials).
    pub(crate) force_work: ForceWork<f64>,
    pub(crate) newton: NewtonWork,
    /// The tyre elements' Magic Formulas and last outputs, in force-element order.
    pub tyres: Vec<TyreSlot>,
    /// `tyre_of_force[i]`: the index in `tyres` of force element `i`, if it is a tyre.
    pub(crate) tyre_of_force: Vec<Option<usize>>,
    /// Per tyre (as `tyres`): force, moment, contact point and axes (global) of its last
    /// evaluation as the projection read them (`None`: not in contact); the output channels
    /// read them (`vehicle_outputs::tyre_contact_forces`).
    pub(crate) tyre_results: Vec<Option<TyreResult<f64>>>,
    /// The road, built once from `Model::road`.
    pub(crate) road: RoadSurface,
    pub(crate) tyre_work: TyreWork,
    /// Set by the integrator during a step's Newton iterations: the step `dt`, so that slip
    /// relaxation states are advanced by the trapezoidal rule (`None`: use them as they are).
    pub(crate) step_dt: Option<f64>,
}

pub use vdyn_runtime::road::RoadSurface;

/// Workspace of the tyre element: per coordinate on the wheel's path, the contact point's
/// Jacobian projected on the contact axes (`forces::project_tyre`).
#[derive(Debug, Clone, Default)]
pub(crate) struct TyreWork {
    pub path: Vec<(usize, f64, f64, f64)>,
}

impl Data {
    /// Allocates the workspace of `model` and checks what `Model::new` does not: table shapes,
    /// unit axes, indices of force elements and signals, and supported element kinds.
    pub fn new(model: &Model) -> Result<Data, SolverError> {
        validate(model)?;
        let nq = model.nq();
        let road = build(&model.road).map_err(|e| invalid(format!("road: {e}")))?;
        let mut tyres = Vec::new();
        let mut tyre_of_force = vec![None; model.forces.len()];
        for (i, force) in model.forces.iter().enumerate() {
            if let ForceKind::Tyre(t) = &force.kind {
                let params = TyreParams::from_file(&t.tir)
                    .map_err(|e| invalid(format!("tyre `{}`: {e}", force.name)))?;
                tyre_of_force[i] = Some(tyres.len());
                let mirror = file_side(&params) != t.side;
                tyres.push(TyreSlot {
                    force: i,
                    mirror,
                    tyre: MagicFormula::new(params),
                    output: TyreContactOutput::default(),
                    relaxation: t.relaxation.then(RelaxationState::default),
                });
            }
        }
        let tyre_results = vec![None; tyres.len()];
        Ok(Data {
            t: 0.0,
            bodies: vec![BodyState::new(); model.bodies.len()],
            joints: vec![JointState::new(); model.joints.len()],
            signals: vec![InputSample::default(); model.signals.len()],
            mass: DMatrix::zeros(nq, nq),
            forces: DVector::zeros(nq),
            stiffness: DMatrix::zeros(nq, nq),
            damping: DMatrix::zeros(nq, nq),
            table_clamps: 0,
            body_kinematics: vec![BodyKinematics::ground(); model.bodies.len()],
            joint_kinematics: vec![JointKinematics::new(); model.joints.len()],
            composite_mass: vec![Mat6::zeros(); model.bodies.len()],
            composite_force: vec![Vec6::zeros(); model.bodies.len()],
            force_work: ForceWork::new(nq),
            newton: NewtonWork {
                relaxation_start: tyres.iter().map(|t| t.relaxation).collect(),
                ..NewtonWork::new(nq)
            },
            tyres,
            tyre_of_force,
            tyre_results,
            road: RoadSurface(Arc::from(road)),
            step_dt: None,
            tyre_work: TyreWork {
                path: Vec::with_capacity(nq),
            },
        })
    }

    pub fn nq(&self) -> usize {
        self.forces.len()
    }
}

/// The spin axis of a revolute joint in its parent's frame.
pub(crate) fn spin_axis(model: &Model, element: &TyreElement) -> Option<Vector3<f64>> {
    match &model.joints.get(element.spin_joint)?.kind {
        JointKind::Revolute { axis, .. } => Some(*axis),
        _ => None,
    }
}

fn invalid(msg: String) -> SolverError {
    SolverError::InvalidModel(msg)
}

fn check_table(
    table: &Table,
    what: &str,
    variables: usize,
    outputs: usize,
) -> Result<(), SolverError> {
    if table.axes().len() != variables || table.outputs().len() != outputs {
        return Err(invalid(format!(
            "{what}: the table has {} variable(s) and {} output(s), expected {variables} and {outputs}",
            table.axes().len(),
            table.outputs().len()
        )));
    }
    Ok(())
}

fn check_unit(v: &Vector3<f64>, what: &str) -> Result<(), SolverError> {
    if !(v.norm() - 1.0).abs().is_finite() || (v.norm() - 1.0).abs() > 1e-9 {
        return Err(invalid(format!("{what}: axis {v:?} is not a unit vector")));
    }
    Ok(())
}

fn validate(model: &Model) -> Result<(), SolverError> {
    let nq = model.nq();
    for joint in &model.joints {
        match &joint.kind {
            JointKind::Free => {}
            JointKind::Revolute { axis, .. } | JointKind::Prismatic { axis, .. } => {
                check_unit(axis, &format!("joint `{}`", joint.name))?;
            }
            JointKind::Macro(m) => {
                let what = format!("macro joint `{}`", joint.name);
                if m.dofs == 0 || m.dofs > 2 {
                    return Err(invalid(format!(
                        "{what}: {} coordinates, expected 1 or 2",
                        m.dofs
                    )));
                }
                let vars = m.dofs + usize::from(m.rheonomic.is_some());
                if vars > 2 {
                    return Err(invalid(format!(
                        "{what}: two coordinates and a rheonomic signal need a 3-variable table; tables have at most 2"
                    )));
                }
                if let Some(s) = m.rheonomic {
                    if s >= model.signals.len() {
                        return Err(invalid(format!("{what}: signal index {s} out of range")));
                    }
                }
                check_table(&m.table, &what, vars, MACRO_TABLE_OUTPUTS.len())?;
                if m.table
                    .outputs()
                    .iter()
                    .zip(MACRO_TABLE_OUTPUTS)
                    .any(|(a, b)| a != b)
                {
                    return Err(invalid(format!(
                        "{what}: table outputs {:?}, expected {:?}",
                        m.table.outputs(),
                        MACRO_TABLE_OUTPUTS
                    )));
                }
            }
        }
    }
    for signal in &model.signals {
        if signal.input >= model.inputs.len() {
            return Err(invalid(format!(
                "signal `{}`: input index {} out of range",
                signal.name, signal.input
            )));
        }
        if let SignalMap::Table(t) = &signal.map {
            check_table(t, &format!("signal `{}`", signal.name), 1, 1)?;
        }
    }
    let check_body = |b: Option<usize>, what: &str| -> Result<(), SolverError> {
        match b {
            Some(b) if b >= model.bodies.len() => {
                Err(invalid(format!("{what}: body index {b} out of range")))
            }
            _ => Ok(()),
        }
    };
    for force in &model.forces {
        let what = format!("force element `{}`", force.name);
        // the kinds that refer to inputs and joints
        match &force.kind {
            ForceKind::WheelTorque { joint, input } => {
                if *input >= model.inputs.len() {
                    return Err(invalid(format!("{what}: input index {input} out of range")));
                }
                match model.joints.get(*joint) {
                    Some(j) if matches!(j.kind, JointKind::Revolute { .. }) => {}
                    _ => {
                        return Err(invalid(format!(
                            "{what}: joint {joint} is not a revolute spin joint"
                        )))
                    }
                }
            }
            ForceKind::Tyre(t) => {
                if t.wheel >= model.bodies.len() {
                    return Err(invalid(format!(
                        "{what}: body index {} out of range",
                        t.wheel
                    )));
                }
                match model.joints.get(t.spin_joint) {
                    Some(j) if j.child == t.wheel && spin_axis(model, t).is_some() => {}
                    _ => {
                        return Err(invalid(format!(
                            "{what}: joint {} is not the revolute spin joint of its wheel",
                            t.spin_joint
                        )))
                    }
                }
            }
            _ => {}
        }
        // what every kind reads (its formulation file's `dependencies`) must exist (after the
        // joints checked above: a wheel torque's coordinates are its joint's)
        let reads = force.kind.dependencies(model);
        for &coordinate in &reads.coordinates {
            if coordinate >= nq {
                return Err(invalid(format!(
                    "{what}: coordinate index {coordinate} out of range"
                )));
            }
        }
        match reads.points {
            Points::None => {}
            Points::On { body, .. } => check_body(Some(body), &what)?,
            Points::Between(a, b) => {
                check_body(a, &what)?;
                check_body(b, &what)?;
            }
        }
        if let Some(t) = force.kind.law_table() {
            check_table(t, &what, 1, 1)?;
        }
    }
    Ok(())
}

/// The velocity Jacobian of a point fixed in `body` (at global position `r`): column `k` is the
/// point's velocity for `q̇_k = 1`, all other rates and signal rates zero (seed eq. 20;
/// `kinematics::point_jacobian`, the one the force elements use). Only the coordinates on the
/// body's path are non-zero. `out` is 3 × nq. Needs a forward pass. Allocates (a checking
/// and output function, not on the step path).
pub fn point_velocity_jacobian(
    model: &Model,
    data: &Data,
    body: Option<BodyId>,
    r: &Vector3<f64>,
    out: &mut DMatrix<f64>,
) {
    let mut columns = vec![Vec3::zeros(); model.nq()];
    point_jacobian(
        model,
        &data.joint_kinematics,
        body,
        &Vec3::from_f64(r),
        &mut columns,
    );
    for (c, v) in columns.iter().enumerate() {
        out.fixed_view_mut::<3, 1>(0, c).copy_from(&v.to_nalgebra());
    }
}

/// Body-coordinate accelerations `Ż = [s̈; ω̇] = Σ_path b q̈ + D` of `body` for accelerations `qdd`
/// (`kinematics::body_acceleration` on the forward pass kept in `data`).
pub fn body_acceleration(model: &Model, data: &Data, body: BodyId, qdd: &[f64]) -> Vector6<f64> {
    kinematics::body_acceleration(
        model,
        &data.body_kinematics,
        &data.joint_kinematics,
        body,
        qdd,
    )
    .to_nalgebra()
}

/// Acceleration of a point given in the frame of `body`:
/// `a_P = s̈ + ω̇ × r_P + ω × v_P` (`kinematics::point_acceleration`).
pub fn point_acceleration(
    model: &Model,
    data: &Data,
    body: BodyId,
    local: &Vector3<f64>,
    qdd: &[f64],
) -> Vector3<f64> {
    let bodies = &data.body_kinematics;
    let r = bodies[body].point_position(&Vec3::from_f64(local));
    kinematics::point_acceleration(model, bodies, &data.joint_kinematics, body, &r, qdd)
        .to_nalgebra()
}
