//! The energy ledger (DESIGN §3, "Energy ledger"): the mechanical energy `E = T + V` of a
//! model at an evaluated state, the power of every non-conservative element and of the
//! prescribed (rheonomic) motion, and their work integrated over accepted steps, so that
//! `E(t) − E(0) − ∫ ΣP dt` (the residual) measures what the time integration alone lost or
//! gained.
//!
//! **The power identity.** With the body velocities `Z_i = Σ_path (b q̇ + e δ̇)` and the exact
//! accelerations `M q̈ = Q` at the state, the body-level Newton–Euler residual
//! `w_i = M̄_i Ż_i − Q̄_i` (`Q̄`: gravity and velocity terms, mass_matrix.rs) satisfies
//! `Σ_i Z_iᵀ w_i = d(T + V_gravity)/dt` (rigid bodies), and its projection on the coordinates is
//! `b_jᵀ Ŵ_c(j) = (M q̈ − Q_bodies)_j = Σ_e Q_e,j` (seed eqs. 5–8: `Ŵ` the composite over the
//! subtree). So, exactly at every state,
//! ```text
//!   d(T + V_g)/dt = Σ_e q̇ᵀ Q_e + Σ_J δ̇_J τ'_J,     τ'_J = e_Jᵀ Ŵ_c(J)
//! ```
//! (`J` the rheonomic joints, `δ_J` their signals, `τ'_J` the unreduced equation row of the
//! prescribed coordinate without its actuator). Each element's generalised force along `δ_J`,
//! `Q_δ,e`, is the element's own generalised force for a joint whose only motion column is
//! `e_J` (the element's force law run by [`force_element`] / [`project_tyre`] on a copy of the
//! joint kinematics with every `b` zero but `b_J := e_J`). The actuator of joint `J` applies
//! `τ_J = τ'_J − Σ_e Q_δ,e` (the reaction that imposes `δ_J(t)`), and with each element's
//! power on the actual motion `P_e = q̇ᵀ Q_e + Σ_J δ̇_J Q_δ,e`:
//! ```text
//!   d(T + V)/dt = Σ_{e non-conservative} P_e + Σ_J δ̇_J τ_J
//! ```
//! where `V` holds gravity and every spring ([`potential_energy`]; a spring's `P_e = −dV_e/dt`).
//!
//! **Channels.** Dampers (coordinate dampers; the damping part of point spring-dampers and
//! anti-roll bars, the element evaluated with its `stiffness` zero, `forces::STIFFNESS`),
//! tyres (the whole tyre force and moment on the wheel: the Magic Formula's vertical stiffness
//! has no separate potential, and its carcass and slip states are internal to it, so all of
//! its power is non-conservative), aero, inputs (wheel torques: drive and brake), actuators
//! (the rheonomic joints). Each channel holds an extended generalised force `f = (Q, Q_δ)`
//! paired with the extended velocity `v = (q̇, δ̇)`.
//!
//! **Quadrature.** Over an accepted step `n → n+1` a channel's work is
//! `ΔW = dt/4 (f_n + f_{n+1})ᵀ (v_n + v_{n+1})`, i.e. the mean force times the trapezoidal
//! displacement `Δq = dt/2 (q̇_n + q̇_{n+1})`: the trapezoidal rule's own discrete work, for which
//! its discrete energy identity holds exactly when `M` is constant and the forces linear (a
//! linear spring's `½(Q_n + Q_{n+1}) Δq = −ΔV` exactly), so that on a linear damped model the
//! residual is round-off and on a nonlinear one the integrator's own `O(dt²)` energy error.

use crate::context::{Context, ForceConstant, ModelValues};
use crate::data::Data;
use crate::error::{NonFiniteQuantity, SolverError};
use crate::forces::{
    anti_roll_bar_potential, force_element, law_potential, point_spring_potential, project_tyre,
    Accumulator, ForceWork, STIFFNESS,
};
use crate::joint::MAX_JOINT_DOFS;
use crate::kinematics::{body_acceleration, JointKinematics};
use crate::mass_matrix::body_mass_and_forces;
use crate::model::{ForceKind, JointKind, Model};
use crate::signal::InputSample;
use crate::spatial::{Mat6, Vec6};
use crate::table::TableValue;

/// `Σ_bodies ½ m v_G² + ½ ωᵀ J ω` from the body velocities of the last evaluation (the whole
/// motion, the prescribed part `e δ̇` included).
pub fn kinetic_energy(model: &Model, data: &Data) -> f64 {
    model
        .bodies
        .iter()
        .zip(&data.bodies)
        .map(|(body, s)| {
            let v = s.velocity_at(&s.com);
            let w = s.angular_velocity();
            0.5 * body.mass * v.norm_squared() + 0.5 * w.dot(&(s.inertia * w))
        })
        .sum()
}

/// The potential energy at the pose of the last evaluation: gravity `−Σ m g·g_COM` and every
/// spring: coordinate springs `∫₀^{mr q} F` (linear or table law, [`law_potential`]), point
/// springs `½ k (s − s0)²`, anti-roll bars `½ k θ²`. Tyres have none (module comment).
pub fn potential_energy(model: &Model, data: &Data, q: &[f64]) -> f64 {
    let ctx = ModelValues::new(model, &[]);
    let mut v = 0.0;
    for (body, s) in model.bodies.iter().zip(&data.bodies) {
        v -= body.mass * model.gravity.dot(&s.com);
    }
    for (index, force) in model.forces.iter().enumerate() {
        v += match &force.kind {
            ForceKind::CoordinateSpring {
                coordinate,
                motion_ratio,
                law,
            } => law_potential(law, motion_ratio * q[*coordinate]),
            ForceKind::PointSpringDamper { a, b, .. } => {
                point_spring_potential(&ctx, index, a, b, &data.body_kinematics)
            }
            ForceKind::AntiRollBar(bar) => anti_roll_bar_potential(&ctx, index, bar.coordinates, q),
            ForceKind::PointAntiRollBar(bar) => crate::forces::anti_roll_bar::point_potential(
                &ctx,
                index,
                bar,
                &data.body_kinematics,
            ),
            ForceKind::CoordinateDamper { .. }
            | ForceKind::WheelTorque { .. }
            | ForceKind::Aero { .. }
            | ForceKind::Tyre(_) => 0.0,
        };
    }
    v
}

/// Where an element's power goes in the ledger.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Conservative: in `V`.
    Spring,
    /// Dissipative: the dampers' channel.
    Damper,
    /// A spring (in `V`) and a damper (the dampers' channel) in parallel.
    SpringDamper,
    Tyre,
    Aero,
    /// A torque set by an input (drive, brake).
    Input,
}

impl Role {
    pub fn of(kind: &ForceKind) -> Role {
        match kind {
            ForceKind::CoordinateSpring { .. } => Role::Spring,
            ForceKind::CoordinateDamper { .. } => Role::Damper,
            ForceKind::PointSpringDamper { .. }
            | ForceKind::AntiRollBar(_)
            | ForceKind::PointAntiRollBar(_) => Role::SpringDamper,
            ForceKind::Tyre(_) => Role::Tyre,
            ForceKind::Aero { .. } => Role::Aero,
            ForceKind::WheelTorque { .. } => Role::Input,
        }
    }

    /// Whether the element acts through body points (its force has a component along a
    /// rheonomic motion); coordinate elements act on their coordinates only.
    fn acts_on_bodies(kind: &ForceKind) -> bool {
        matches!(
            kind,
            ForceKind::PointSpringDamper { .. } | ForceKind::Aero { .. } | ForceKind::Tyre(_)
        )
    }
}

/// Work done on the system since the first accepted state, J, by channel (module comment).
/// Dissipation is negative work.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Work {
    pub dampers: f64,
    pub tyres: f64,
    pub aero: f64,
    /// Wheel torques (drive and brake inputs).
    pub inputs: f64,
    /// The actuators of the rheonomic joints (steering).
    pub actuators: f64,
}

impl Work {
    pub fn total(&self) -> f64 {
        self.dampers + self.tyres + self.aero + self.inputs + self.actuators
    }

    fn channel(&mut self, k: usize) -> &mut f64 {
        match k {
            DAMPERS => &mut self.dampers,
            TYRES => &mut self.tyres,
            AERO => &mut self.aero,
            INPUTS => &mut self.inputs,
            _ => &mut self.actuators,
        }
    }
}

const DAMPERS: usize = 0;
const TYRES: usize = 1;
const AERO: usize = 2;
const INPUTS: usize = 3;
const ACTUATORS: usize = 4;
const N_CHANNELS: usize = 5;

/// The ledger at one accepted state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergySample {
    pub t: f64,
    pub kinetic: f64,
    pub potential: f64,
    pub work: Work,
    /// `E(t) − E(0) − W(t)`.
    pub residual: f64,
}

impl EnergySample {
    /// `E = T + V`.
    pub fn energy(&self) -> f64 {
        self.kinetic + self.potential
    }

    /// The values of [`ENERGY_CHANNELS`], in order.
    pub fn values(&self) -> [f64; 8] {
        let w = &self.work;
        [
            self.kinetic,
            self.potential,
            w.dampers,
            w.tyres,
            w.aero,
            w.inputs,
            w.actuators,
            self.residual,
        ]
    }
}

/// The ledger's output channels (name, unit), the order of [`EnergySample::values`].
pub const ENERGY_CHANNELS: [(&str, &str); 8] = [
    ("E_kin", "J"),
    ("E_pot", "J"),
    ("W_dampers", "J"),
    ("W_tyres", "J"),
    ("W_aero", "J"),
    ("W_inputs", "J"),
    ("W_actuators", "J"),
    ("energy_residual", "J"),
];

/// Integrates the energy balance over the accepted states of a run (module comment). Feed it
/// every accepted state in order ([`EnergyLedger::accept`], after `evaluate` and the exact
/// `q̈` there, as `outputs::OutputStage` has them). Allocates in [`EnergyLedger::new`] only.
#[derive(Debug, Clone)]
pub struct EnergyLedger {
    nq: usize,
    /// The rheonomic joints and their signals.
    rheonomic: Vec<(usize, usize)>,
    /// Per channel, the extended generalised force `(Q, Q_δ)` at this and the last state.
    forces: [Vec<f64>; N_CHANNELS],
    previous_forces: [Vec<f64>; N_CHANNELS],
    /// `(q̇, δ̇)` at this and the last state.
    velocity: Vec<f64>,
    previous_velocity: Vec<f64>,
    initial_energy: Option<f64>,
    t_previous: f64,
    work: Work,
    max_abs_residual: f64,
    last: EnergySample,
    // scratch
    element_force: Vec<f64>,
    force_work: ForceWork<f64>,
    tyre_path: Vec<(usize, f64, f64, f64)>,
    motion_columns: Vec<JointKinematics<f64>>,
    body_mass: Vec<Mat6<f64>>,
    body_force: Vec<Vec6<f64>>,
    body_residual: Vec<Vec6<f64>>,
}

impl EnergyLedger {
    pub fn new(model: &Model) -> Result<EnergyLedger, SolverError> {
        let nq = model.nq();
        let mut rheonomic = Vec::new();
        for (j, joint) in model.joints.iter().enumerate() {
            if let JointKind::Macro(m) = &joint.kind {
                if let Some(signal) = m.rheonomic {
                    if joint.dofs() == 0 {
                        return Err(SolverError::InvalidModel(format!(
                            "joint `{}`: a rheonomic joint without coordinates",
                            joint.name
                        )));
                    }
                    rheonomic.push((j, signal));
                }
            }
        }
        let n = nq + rheonomic.len();
        let zeros = || std::array::from_fn(|_| vec![0.0; n]);
        Ok(EnergyLedger {
            nq,
            rheonomic,
            forces: zeros(),
            previous_forces: zeros(),
            velocity: vec![0.0; n],
            previous_velocity: vec![0.0; n],
            initial_energy: None,
            t_previous: 0.0,
            work: Work::default(),
            max_abs_residual: 0.0,
            last: EnergySample::default(),
            element_force: vec![0.0; nq],
            force_work: ForceWork::new(nq),
            tyre_path: Vec::with_capacity(nq),
            motion_columns: vec![JointKinematics::new(); model.joints.len()],
            body_mass: vec![Mat6::zeros(); model.bodies.len()],
            body_force: vec![Vec6::zeros(); model.bodies.len()],
            body_residual: vec![Vec6::zeros(); model.bodies.len()],
        })
    }

    /// Takes the next accepted state: `data` evaluated (`evaluate`) at `(data.t, q, q̇)` with
    /// `inputs`, and `qdd` the exact accelerations there (`M q̈ = Q`). The first call sets
    /// `E(0)`; each later one adds the step's work. Returns the ledger at the state.
    pub fn accept(
        &mut self,
        model: &Model,
        data: &Data,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        inputs: &[InputSample],
    ) -> Result<EnergySample, SolverError> {
        let nq = self.nq;
        if q.len() != nq || qd.len() != nq || qdd.len() != nq {
            return Err(SolverError::Dimension {
                what: "energy ledger state",
                expected: nq,
                found: q.len().min(qd.len()).min(qdd.len()),
            });
        }
        self.element_forces(model, data, q, qd, inputs)?;
        self.actuators(model, data, qdd);
        self.velocity[..nq].copy_from_slice(qd);
        for (r, &(_, signal)) in self.rheonomic.iter().enumerate() {
            self.velocity[nq + r] = data.signals[signal].rate;
        }
        let kinetic = kinetic_energy(model, data);
        let potential = potential_energy(model, data, q);
        let energy = kinetic + potential;
        let t = data.t;
        let e0 = match self.initial_energy {
            None => {
                self.initial_energy = Some(energy);
                energy
            }
            Some(e0) => {
                // ΔW = dt/4 (f_n + f_{n+1})ᵀ (v_n + v_{n+1}) (module comment)
                let dt = t - self.t_previous;
                for k in 0..N_CHANNELS {
                    let (f, fp) = (&self.forces[k], &self.previous_forces[k]);
                    let dot: f64 = (0..f.len())
                        .map(|i| (f[i] + fp[i]) * (self.velocity[i] + self.previous_velocity[i]))
                        .sum();
                    *self.work.channel(k) += 0.25 * dt * dot;
                }
                e0
            }
        };
        let residual = energy - e0 - self.work.total();
        if !residual.is_finite() {
            return Err(SolverError::NonFinite {
                quantity: NonFiniteQuantity::EnergyBalance,
                coordinate: None,
                element: None,
                t,
                iteration: None,
            });
        }
        self.max_abs_residual = self.max_abs_residual.max(residual.abs());
        std::mem::swap(&mut self.forces, &mut self.previous_forces);
        std::mem::swap(&mut self.velocity, &mut self.previous_velocity);
        self.t_previous = t;
        self.last = EnergySample {
            t,
            kinetic,
            potential,
            work: self.work,
            residual,
        };
        Ok(self.last)
    }

    /// The ledger at the last accepted state.
    pub fn last(&self) -> EnergySample {
        self.last
    }

    /// `E(0)` (`None` before the first state).
    pub fn initial_energy(&self) -> Option<f64> {
        self.initial_energy
    }

    /// The largest `|residual|` so far.
    pub fn max_abs_residual(&self) -> f64 {
        self.max_abs_residual
    }

    /// Every non-conservative element's extended generalised force into its channel, and
    /// the elements' components along the rheonomic motions out of the actuators' (module
    /// comment: `τ_J = τ'_J − Σ_e Q_δ,e`; [`EnergyLedger::actuators`] adds `τ'_J`).
    fn element_forces(
        &mut self,
        model: &Model,
        data: &Data,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<(), SolverError> {
        let nq = self.nq;
        for f in &mut self.forces {
            f.fill(0.0);
        }
        let ctx = ModelValues::new(model, inputs);
        // Along the coordinates: each element's Q (a spring-damper's damping part).
        for index in 0..model.forces.len() {
            let Some((channel, part)) = channel_of(&model.forces[index].kind) else {
                continue;
            };
            self.element(model, data, &ctx, index, part, false, q, qd)?;
            for (f, e) in self.forces[channel].iter_mut().zip(&self.element_force) {
                *f += e;
            }
        }
        // Along each rheonomic motion (its motion columns set once): the channel's part in
        // the channel, the whole element (a spring part included) out of the actuator.
        for r in 0..self.rheonomic.len() {
            let (joint, _) = self.rheonomic[r];
            for (m, k) in self.motion_columns.iter_mut().zip(&data.joint_kinematics) {
                *m = *k;
                m.b = [Vec6::zeros(); MAX_JOINT_DOFS];
            }
            self.motion_columns[joint].b[0] = data.joint_kinematics[joint].e;
            let c = model.joints[joint].first_coordinate;
            for index in 0..model.forces.len() {
                let kind = &model.forces[index].kind;
                let Some((channel, part)) = channel_of(kind) else {
                    continue;
                };
                if !Role::acts_on_bodies(kind) {
                    continue;
                }
                self.element(model, data, &ctx, index, Part::Whole, true, q, qd)?;
                let whole = self.element_force[c];
                self.forces[ACTUATORS][nq + r] -= whole;
                if part == Part::Damping {
                    self.element(model, data, &ctx, index, part, true, q, qd)?;
                    self.forces[channel][nq + r] += self.element_force[c];
                } else {
                    self.forces[channel][nq + r] += whole;
                }
            }
        }
        Ok(())
    }

    /// Force element `index`'s generalised force into `element_force`: with the joints' own
    /// motion columns (`along: None`), or for the motion `e_J` of rheonomic joint `J` alone
    /// (`Some(J)`: every `b` zero but `b_J := e_J`, read at `J`'s first coordinate). A
    /// spring-damper gives its damping part (its `stiffness` zero) as `Role::SpringDamper`
    /// and its spring part (its `damping` zero) as `Role::Spring`.
    #[allow(clippy::too_many_arguments)]
    fn element(
        &mut self,
        model: &Model,
        data: &Data,
        ctx: &ModelValues<'_>,
        index: usize,
        part: Part,
        along_motion: bool,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(), SolverError> {
        self.element_force.fill(0.0);
        let joints: &[JointKinematics<f64>] = if along_motion {
            &self.motion_columns
        } else {
            &data.joint_kinematics
        };
        let mut acc = ForceOnly {
            forces: &mut self.element_force,
            tangent: 0.0,
        };
        match &model.forces[index].kind {
            ForceKind::Tyre(t) => {
                let result = data.tyre_of_force[index].and_then(|slot| data.tyre_results[slot]);
                if let Some(result) = result {
                    project_tyre(
                        model,
                        ctx,
                        &model.forces[index].name,
                        t.wheel,
                        joints,
                        &result,
                        &mut self.tyre_path,
                        &mut acc,
                    );
                }
                Ok(())
            }
            _ => {
                let values = Without {
                    inner: ctx,
                    index,
                    constant: (part == Part::Damping).then_some(STIFFNESS),
                };
                force_element(
                    model,
                    &values,
                    index,
                    &data.body_kinematics,
                    joints,
                    q,
                    qd,
                    &mut self.force_work,
                    &mut acc,
                )
            }
        }
    }

    /// Adds `τ'_J = e_Jᵀ Ŵ_c(J)` to the actuators' channel: the body residuals
    /// `w_i = M̄_i Ż_i − Q̄_i = M̄_i (Ż_i − D_i) − (Q̄_i − M̄_i D_i)` at the exact `q̈`, composited
    /// from the leaves (module comment).
    fn actuators(&mut self, model: &Model, data: &Data, qdd: &[f64]) {
        if self.rheonomic.is_empty() {
            return;
        }
        let ctx = ModelValues::new(model, &[]);
        let bodies = &data.body_kinematics;
        body_mass_and_forces(
            model,
            &ctx,
            bodies,
            &mut self.body_mass,
            &mut self.body_force,
        );
        for i in 0..model.bodies.len() {
            let z_dot = body_acceleration(model, bodies, &data.joint_kinematics, i, qdd);
            let path_part = z_dot.sub(&bodies[i].bias_acceleration);
            self.body_residual[i] = self.body_mass[i]
                .mul_vec(&path_part)
                .sub(&self.body_force[i]);
        }
        for &j in model.order.iter().rev() {
            let joint = &model.joints[j];
            if let Some(parent) = joint.parent {
                self.body_residual[parent] =
                    self.body_residual[parent].add(&self.body_residual[joint.child]);
            }
        }
        let nq = self.nq;
        for (r, &(j, _)) in self.rheonomic.iter().enumerate() {
            let child = model.joints[j].child;
            self.forces[ACTUATORS][nq + r] +=
                data.joint_kinematics[j].e.dot(&self.body_residual[child]);
        }
    }
}

/// The channel of a non-conservative element and the part of it that goes there (`None`: a
/// spring, all in `V`).
fn channel_of(kind: &ForceKind) -> Option<(usize, Part)> {
    match Role::of(kind) {
        Role::Spring => None,
        Role::Damper => Some((DAMPERS, Part::Whole)),
        Role::SpringDamper => Some((DAMPERS, Part::Damping)),
        Role::Tyre => Some((TYRES, Part::Whole)),
        Role::Aero => Some((AERO, Part::Whole)),
        Role::Input => Some((INPUTS, Part::Whole)),
    }
}

/// Which part of an element [`EnergyLedger::element`] evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Part {
    Whole,
    /// A spring-damper with its `stiffness` zero.
    Damping,
}

/// An accumulator keeping only `Q` (the ledger needs no tangents).
struct ForceOnly<'a> {
    forces: &'a mut [f64],
    tangent: f64,
}

impl Accumulator<f64> for ForceOnly<'_> {
    fn force(&mut self, i: usize) -> &mut f64 {
        &mut self.forces[i]
    }

    fn stiffness(&mut self, _: usize, _: usize) -> &mut f64 {
        &mut self.tangent
    }

    fn damping(&mut self, _: usize, _: usize) -> &mut f64 {
        &mut self.tangent
    }
}

/// The model's values with one constant of one element zero (a spring-damper's spring or
/// damping part: its force is linear in each).
struct Without<'a, 'm> {
    inner: &'a ModelValues<'m>,
    index: usize,
    constant: Option<ForceConstant>,
}

impl Context<f64> for Without<'_, '_> {
    type Table = [TableValue; 6];

    fn input(&self, input: usize, order: u8) -> f64 {
        self.inner.input(input, order)
    }

    fn gravity(&self, k: usize) -> f64 {
        self.inner.gravity(k)
    }

    fn mass(&self, body: usize) -> f64 {
        self.inner.mass(body)
    }

    fn com(&self, body: usize, k: usize) -> f64 {
        self.inner.com(body, k)
    }

    fn inertia(&self, body: usize, r: usize, c: usize) -> f64 {
        self.inner.inertia(body, r, c)
    }

    fn joint_origin(&self, joint: usize, k: usize) -> f64 {
        self.inner.joint_origin(joint, k)
    }

    fn signal_gain(&self, signal: usize) -> f64 {
        self.inner.signal_gain(signal)
    }

    fn force_constant(&self, force: usize, constant: ForceConstant) -> f64 {
        if force == self.index && Some(constant) == self.constant {
            0.0
        } else {
            self.inner.force_constant(force, constant)
        }
    }

    fn joint_table(&self, joint: usize, x: &[f64]) -> [TableValue; 6] {
        self.inner.joint_table(joint, x)
    }

    fn signal_table(&self, signal: usize, x: f64) -> [TableValue; 6] {
        self.inner.signal_table(signal, x)
    }

    fn force_table(&self, force: usize, x: f64) -> [TableValue; 6] {
        self.inner.force_table(force, x)
    }
}
