//! The tyre force element (DESIGN §3 tyre bullet, §6; seed §II-C): contact frame and point on
//! the road, slips from the wheel's motion, Magic Formula forces and moments, applied at the
//! contact point on the wheel body, with their tangent contributions.
//!
//! Slips (ISO-W, steady state): `κ = −V_sx / V̂`, `tan α = V_sy / V̂`, where `V_s` is the
//! velocity of the wheel's material point at the contact point (spin included) and
//! `V̂ = smooth_speed(V_x)` replaces `|V_x|` of the wheel centre: `|V_x|` above `2 v_low`,
//! `v_low + V_x²/(4 v_low)` below (C¹, `v_low` = VXLOW of the `.tir`). So at standstill the
//! slip forces are viscous in the slip velocities (no division by zero, no chattering), and
//! the Magic Formula is evaluated at the positive speed `V̂`; reversing comes from the slip
//! signs, and the rolling resistance moment is faded by `V_x / V̂` (zero at standstill, odd in
//! `V_x`). The element evaluates the Magic Formula without its own low-speed reduction (the
//! use mode's limit checks off by default, `UseMode` 211): that reduction would remove the
//! slip damping that holds a vehicle at rest.
//!
//! Normal load from the penetration (`vertical_force`, Fx and Fy influence on the vertical
//! stiffness left out), `ρ̇ = −n·v_P`.
//!
//! Generalised forces: `Q_k += J_k·F + W_k·M` with `J_k = s_k + w_k × r_P` (the contact
//! point's velocity per unit `q̇_k`) and `W_k = w_k` the wheel's angular velocity per unit
//! `q̇_k`; exact for the force and moment computed. Tangents (approximate, DESIGN §3):
//! `K += k_z (n·J)(n·J)ᵀ`, `C += c_z (n·J)(n·J)ᵀ + (∂Fx/∂κ / V̂)(x·J)(x·J)ᵀ
//! − (∂Fy/∂α cos²α / V̂)(y·J)(y·J)ᵀ`.
//!
//! This module is the contact evaluation alone (it knows neither the coordinates nor the
//! solver's workspace): the projection on `Q`, `K`, `C` is `forces::project_tyre`, the
//! generic solver's f64 element `evaluate::add_tyre_element`.

use nalgebra::Vector3;

use crate::contact::{contact_frame, single_point_plane, ContactFrame, ContactMethod};
use crate::enveloping::enveloping_plane;
use crate::tyre::{MagicFormula, TyreInput, UseMode};

/// What the element computed at the last evaluation (all global, SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreContactOutput {
    pub in_contact: bool,
    /// No contact because the road has no surface under the tyre ([`ContactLoss::OffRoad`]).
    pub off_road: bool,
    pub contact_point: Vector3<f64>,
    pub normal: Vector3<f64>,
    /// Penetration ρ (m).
    pub penetration: f64,
    /// Forward speed of the wheel centre V_x and the slip velocities (m/s).
    pub vx: f64,
    pub vsx: f64,
    pub vsy: f64,
    pub kappa: f64,
    pub alpha: f64,
    pub gamma: f64,
    /// Forces and moments in the contact frame (ISO-W), as applied to the wheel.
    pub fx: f64,
    pub fy: f64,
    pub fz: f64,
    pub mx: f64,
    pub my: f64,
    pub mz: f64,
}

/// A tyre element's run-time part: its Magic Formula, and its last output.
#[derive(Debug, Clone)]
pub struct TyreSlot {
    /// Index of the element in `Model::forces`.
    pub force: usize,
    pub tyre: MagicFormula,
    /// The element's side differs from the file's `TYRESIDE` (absent: left): evaluate the
    /// mirror image.
    pub mirror: bool,
    pub output: TyreContactOutput,
    /// Slip relaxation states, when the element has them.
    pub relaxation: Option<RelaxationState>,
}

/// First-order slip relaxation (Pacejka 2006 §7.2, MF-Tyre's linear transient model): the
/// contact's longitudinal and lateral deflections `u`, `v` obey
/// `u̇ = −V_sx − (V̂/σ_κ) u`, `v̇ = V_sy − (V̂/σ_α) v`, and the Magic Formula sees
/// `κ' = u/σ_κ`, `tan α' = v/σ_α` (at constant speed and slip they relax to the steady-state
/// slips over the relaxation lengths; at standstill `u`, `v` are the carcass deflections, a
/// spring that holds the vehicle). Integrated by the trapezoidal rule inside the implicit
/// step: for each Newton iterate `q_{n+1}` the linear update
/// `u_{n+1} = (u_n + dt/2 u̇_n − dt/2 V_sx) / (1 + dt/2 V̂/σ_κ)` (all of `V_sx, V̂, σ` at the
/// iterate) is exact, so when Newton converges `(q, u, v)` satisfy the trapezoidal rule of
/// the augmented system; the states are committed only when a step is accepted. Outside a
/// step (settle, a plain evaluation) the committed states are used as they are.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RelaxationState {
    /// Committed deflections (m) and their rates at the start of the step.
    pub u: f64,
    pub v: f64,
    pub u_rate: f64,
    pub v_rate: f64,
    /// The values at the last evaluated iterate of the current step.
    pub(crate) trial: [f64; 4],
}

impl RelaxationState {
    /// Accepts the last iterate (called by the integrator, generic or generated, after a
    /// step converged).
    pub fn commit(&mut self) {
        [self.u, self.v, self.u_rate, self.v_rate] = self.trial;
    }
}

/// The side a tyre is mounted on. The `.tir` describes a left tyre; a right tyre evaluates the
/// Magic Formula at (−α, −γ, −φ_t) and flips Fy, Mx, Mz (a mirror image in the x-z plane).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TyreSide {
    #[default]
    Left,
    Right,
}

/// The side a property file describes: its `TYRESIDE` (`LEFT`/`RIGHT`, any case; absent or
/// other text: left).
pub fn file_side(params: &crate::tyre::TyreParams) -> TyreSide {
    let side = params
        .text
        .iter()
        .find(|(k, _)| k.eq_ignore_ascii_case("TYRESIDE"))
        .map(|(_, v)| {
            v.trim_matches(|c| c == '\'' || c == ' ')
                .to_ascii_uppercase()
        });
    match side.as_deref() {
        Some("RIGHT") => TyreSide::Right,
        _ => TyreSide::Left,
    }
}

/// `|v|` made smooth and positive: `|v|` for `|v| ≥ 2 v_low`, `v_low + v²/(4 v_low)` below
/// (value and slope continuous at `2 v_low`).
pub fn smooth_speed(v: f64, v_low: f64) -> f64 {
    if v.abs() >= 2.0 * v_low {
        v.abs()
    } else {
        v_low + v * v / (4.0 * v_low)
    }
}

/// What the generated code and the generic solver hand to [`evaluate_tyre`] besides the
/// wheel's motion: the element's fixed set-up (topology and geometry of the model file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreSetup {
    /// Evaluate the mirror image of the property file's tyre (element side ≠ `TYRESIDE`).
    pub mirror: bool,
    pub use_mode: UseMode,
    pub contact: ContactMethod,
    /// Offset of the tyre's centre from the wheel frame origin, wheel frame (m).
    pub offset: Vector3<f64>,
    /// The spin joint's axis as the generic solver uses it: rotated by the wheel's rotation
    /// to the global spin axis.
    pub spin_axis: Vector3<f64>,
}

/// The wheel body's kinematic quantities (all global, the semi-recursive body state of
/// `Data::bodies`): frame origin and rotation, `ṡ` (velocity of the body point at the global
/// origin) and `ω`, and the spin joint's rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelKinematics {
    pub position: Vector3<f64>,
    pub rotation: nalgebra::Matrix3<f64>,
    pub velocity: Vector3<f64>,
    pub angular_velocity: Vector3<f64>,
    pub spin_rate: f64,
}

/// One tyre element evaluated: force and moment (global) applied at the contact point on the
/// wheel, the contact frame, and the tangent coefficients for `K`, `C` (module comment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreEvaluation {
    pub output: TyreContactOutput,
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
    /// Contact point, longitudinal, lateral and normal axes (global).
    pub point: Vector3<f64>,
    pub x: Vector3<f64>,
    pub y: Vector3<f64>,
    pub normal: Vector3<f64>,
    pub tangents: TyreTangents,
}

/// Number of values [`tyre_call`] returns.
pub const TYRE_CALL_OUTPUTS: usize = 22;
/// Number of arguments [`tyre_call`] takes.
pub const TYRE_CALL_ARGUMENTS: usize = 19;

/// Why a tyre has no contact (its forces are all zero either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactLoss {
    /// The road has no surface under the tyre: off a mesh road, outside a CRG road's extent
    /// (the vehicle event `off_road`, `crate::events`).
    OffRoad,
    /// A road under it, but no penetration (the wheel in the air, lying flat, or its centre
    /// below the road plane).
    Separated,
}

/// Evaluates one tyre element from its wheel's motion (the one implementation: the generic
/// solver and the generated code both call it). `None`: no contact (off the road or ρ ≤ 0).
/// Allocation-free.
pub fn evaluate_tyre(
    tyre: &MagicFormula,
    setup: &TyreSetup,
    road: &dyn crate::road::Road,
    wheel: &WheelKinematics,
    relaxation: Option<(&mut RelaxationState, Option<f64>)>,
) -> Option<TyreEvaluation> {
    evaluate_tyre_contact(tyre, setup, road, wheel, relaxation).ok()
}

/// [`evaluate_tyre`], saying why there is no contact ([`ContactLoss`]).
pub fn evaluate_tyre_contact(
    tyre: &MagicFormula,
    setup: &TyreSetup,
    road: &dyn crate::road::Road,
    wheel: &WheelKinematics,
    relaxation: Option<(&mut RelaxationState, Option<f64>)>,
) -> Result<TyreEvaluation, ContactLoss> {
    let axis = wheel.rotation * setup.spin_axis;
    let centre = wheel.position + wheel.rotation * setup.offset;
    let r0 = tyre.params.dimension.unloaded_radius;
    let plane = match setup.contact {
        ContactMethod::SinglePoint => single_point_plane(road, &centre, &axis),
        ContactMethod::Enveloping => enveloping_plane(road, &centre, &axis, &tyre.params),
    };
    let loss = if plane.is_none() {
        ContactLoss::OffRoad
    } else {
        ContactLoss::Separated
    };
    let frame = plane.and_then(|p| contact_frame(&centre, &axis, r0, &p));
    let Some(frame) = frame.filter(|f| f.penetration > 0.0) else {
        if let Some((r, _)) = relaxation {
            // off the road the contact's deflections are released
            r.trial = [0.0; 4];
        }
        return Err(loss);
    };
    // `ṡ + ω × r`, as `BodyState::velocity_at`
    let velocity_at = |r: &Vector3<f64>| wheel.velocity + wheel.angular_velocity.cross(r);
    let (out, tangents) = tyre_forces(
        tyre,
        setup.use_mode,
        setup.mirror,
        relaxation,
        &frame,
        velocity_at(&centre),
        velocity_at(&frame.point),
        wheel.angular_velocity,
        &axis,
        wheel.spin_rate,
    );
    let force = frame.x * out.fx + frame.y * out.fy + frame.normal * out.fz;
    let moment = frame.x * out.mx + frame.y * out.my + frame.normal * out.mz;
    Ok(TyreEvaluation {
        output: out,
        force,
        moment,
        point: frame.point,
        x: frame.x,
        y: frame.y,
        normal: frame.normal,
        tangents,
    })
}

/// [`evaluate_tyre`] over flat arrays, for generated code (steady-state slips only).
/// `wheel`: rotation (row-major, 9), position (3), `ṡ` (3), `ω` (3), spin rate. Returns
/// force (3), moment (3), contact point (3), normal (3), x axis (3), y axis (3), `k_z`,
/// `c_z`, `c_x`, `c_y`; all zero without contact.
pub fn tyre_call(
    tyre: &MagicFormula,
    setup: &TyreSetup,
    road: &dyn crate::road::Road,
    wheel: &[f64; TYRE_CALL_ARGUMENTS],
) -> [f64; TYRE_CALL_OUTPUTS] {
    flat_tyre_call(tyre, setup, road, wheel, None)
}

/// [`tyre_call`] of a tyre with slip relaxation, for generated code: the element's
/// `relaxation` states and `step_dt` exactly as the generic solver hands them to
/// [`evaluate_tyre`] (`Some(dt)` inside a step's Newton iterations: the trial values are
/// advanced from the committed ones, commit them with [`RelaxationState::commit`] when the
/// step is accepted; `None` outside a step: the committed states are used and their rates
/// refreshed).
pub fn tyre_call_relaxed(
    tyre: &MagicFormula,
    setup: &TyreSetup,
    road: &dyn crate::road::Road,
    wheel: &[f64; TYRE_CALL_ARGUMENTS],
    relaxation: &mut RelaxationState,
    step_dt: Option<f64>,
) -> [f64; TYRE_CALL_OUTPUTS] {
    flat_tyre_call(tyre, setup, road, wheel, Some((relaxation, step_dt)))
}

fn flat_tyre_call(
    tyre: &MagicFormula,
    setup: &TyreSetup,
    road: &dyn crate::road::Road,
    wheel: &[f64; TYRE_CALL_ARGUMENTS],
    relaxation: Option<(&mut RelaxationState, Option<f64>)>,
) -> [f64; TYRE_CALL_OUTPUTS] {
    let v3 = |i: usize| Vector3::new(wheel[i], wheel[i + 1], wheel[i + 2]);
    let kinematics = WheelKinematics {
        rotation: nalgebra::Matrix3::from_row_slice(&wheel[..9]),
        position: v3(9),
        velocity: v3(12),
        angular_velocity: v3(15),
        spin_rate: wheel[18],
    };
    let mut out = [0.0; TYRE_CALL_OUTPUTS];
    if let Some(e) = evaluate_tyre(tyre, setup, road, &kinematics, relaxation) {
        for (k, v) in [e.force, e.moment, e.point, e.normal, e.x, e.y]
            .iter()
            .enumerate()
        {
            out[3 * k..3 * k + 3].copy_from_slice(v.as_slice());
        }
        let t = e.tangents;
        out[18..].copy_from_slice(&[t.kz, t.cz, t.cx, t.cy]);
    }
    out
}

/// Tangent coefficients of the element (see the module comment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreTangents {
    pub kz: f64,
    pub cz: f64,
    pub cx: f64,
    pub cy: f64,
}

/// Slips, then the Magic Formula's forces and moments in the contact frame.
#[allow(clippy::too_many_arguments)]
pub(crate) fn tyre_forces(
    tyre: &MagicFormula,
    mode: UseMode,
    mirrored: bool,
    relaxation: Option<(&mut RelaxationState, Option<f64>)>,
    frame: &ContactFrame,
    centre_velocity: Vector3<f64>,
    contact_velocity: Vector3<f64>,
    wheel_angular_velocity: Vector3<f64>,
    axis: &Vector3<f64>,
    spin_rate: f64,
) -> (TyreContactOutput, TyreTangents) {
    let p = &tyre.params;
    let v_low = p.model.vxlow.max(1e-3);
    let vx = centre_velocity.dot(&frame.x);
    let vsx = contact_velocity.dot(&frame.x);
    let vsy = contact_velocity.dot(&frame.y);
    let speed = smooth_speed(vx, v_low);
    let kappa = -vsx / speed;
    let tan_alpha = vsy / speed;
    let alpha = tan_alpha.atan();
    let gamma = frame.gamma;
    // Turn slip φ_t = −(ψ̇ − Ω sin γ)/V̂ with ψ̇ the carrier's yaw rate about the normal.
    let yaw_rate = wheel_angular_velocity.dot(&frame.normal) - spin_rate * axis.dot(&frame.normal);
    let phit = -(yaw_rate - spin_rate * frame.sin_gamma) / speed;
    let rho_dot = -contact_velocity.dot(&frame.normal);
    let vertical = tyre.vertical_force(frame.penetration, rho_dot, spin_rate, gamma, 0.0, 0.0, 0.0);
    let mirror = if mirrored { -1.0 } else { 1.0 };
    let mut input = TyreInput {
        fz: vertical.fz,
        kappa,
        alpha: mirror * alpha,
        gamma: mirror * gamma,
        phit: mirror * phit,
        vx: speed,
        p: 0.0,
        omega: Some(spin_rate),
    };
    // with relaxation: transient slips from the deflection states; the slip damping then
    // reaches Q through the states: ∂u_{n+1}/∂V_sx = −(dt/2)/(1 + dt/2 V̂/σ_κ)
    let (mut x_damping, mut y_damping) = (1.0 / speed, 1.0 / speed);
    let (mut kappa_used, mut alpha_used) = (kappa, alpha);
    if let Some((state, step_dt)) = relaxation {
        let ss = tyre.steady_state(&input, mode);
        let sigma_kappa = ss.sigma_kappa.abs().max(1e-4);
        let sigma_alpha = ss.sigma_alpha.abs().max(1e-4);
        let (u, v) = match step_dt {
            Some(dt) => {
                let h = 0.5 * dt;
                let u = (state.u + h * state.u_rate - h * vsx) / (1.0 + h * speed / sigma_kappa);
                let v = (state.v + h * state.v_rate + h * vsy) / (1.0 + h * speed / sigma_alpha);
                state.trial = [
                    u,
                    v,
                    -vsx - speed / sigma_kappa * u,
                    vsy - speed / sigma_alpha * v,
                ];
                x_damping = h / (1.0 + h * speed / sigma_kappa) / sigma_kappa;
                y_damping = h / (1.0 + h * speed / sigma_alpha) / sigma_alpha;
                (u, v)
            }
            None => {
                // outside a step the rates follow from the committed states (so the first
                // step after `State::initial` starts from consistent rates)
                state.u_rate = -vsx - speed / sigma_kappa * state.u;
                state.v_rate = vsy - speed / sigma_alpha * state.v;
                state.trial = [state.u, state.v, state.u_rate, state.v_rate];
                x_damping = 0.0;
                y_damping = 0.0;
                (state.u, state.v)
            }
        };
        // low-speed damping in parallel with the carcass spring (tyre::relaxation)
        let (damping_x, damping_y) =
            crate::tyre::relaxation::low_speed_damping(p, vx, v_low, ss.cx, ss.cy);
        let kxk = ss.kxk.abs().max(1e-6);
        let kya = ss.kya.abs().max(1e-6);
        x_damping += damping_x / kxk;
        y_damping += damping_y / kya;
        kappa_used = u / sigma_kappa - damping_x / kxk * vsx;
        alpha_used = (v / sigma_alpha + damping_y / kya * vsy).atan();
        input.kappa = kappa_used;
        input.alpha = mirror * alpha_used;
    }
    // the road's friction at the contact (friction regions) scales the tyre's (4.E7)
    let mf = tyre.forces_on_road(&input, mode, frame.mu);
    let out = TyreContactOutput {
        in_contact: true,
        off_road: false,
        contact_point: frame.point,
        normal: frame.normal,
        penetration: frame.penetration,
        vx,
        vsx,
        vsy,
        kappa: kappa_used,
        alpha: alpha_used,
        gamma,
        fx: mf.fx,
        fy: mirror * mf.fy,
        fz: vertical.fz,
        mx: mirror * mf.mx,
        // evaluated at V̂ > 0: fade and sign by V_x / V̂
        my: mf.my * vx / speed,
        mz: mirror * mf.mz,
    };
    // cos²α; with the steady-state slip α = atan(V_sy/V̂) that is 1/(1 + tan²α)
    let cos2_alpha = if alpha_used == alpha {
        1.0 / (1.0 + tan_alpha * tan_alpha)
    } else {
        alpha_used.cos().powi(2)
    };
    let tangents = TyreTangents {
        kz: vertical.dfz_drho,
        cz: vertical.dfz_drho_dot,
        cx: mf.dfx_dkappa * x_damping,
        // dFy/dα of the mirrored tyre equals the file's at (−α, −γ)
        cy: -mf.dfy_dalpha * cos2_alpha * y_damping,
    };
    (out, tangents)
}
