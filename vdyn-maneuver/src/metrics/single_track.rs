//! The linear single-track (bicycle) model in steady turning and the classical terms of its
//! understeer gradient (Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 6).
//!
//! Signs: ISO 8855, a left turn (`a_y > 0`). Slip angles `α_f`, `α_r` are taken positive when
//! they produce a lateral force towards the turn centre; steer angles positive to the left;
//! yaw moments positive about `+z` (into a left turn).
//!
//! Steady state at small `a_y` (`a`, `b` the CoG's distances to the front and rear axle,
//! `L = a + b`, `R = v²/a_y`):
//!
//! ```text
//! kinematics   α_f − α_r = δ + δ_f − δ_r − L/R          (δ_f, δ_r: roll / bump steer)
//! lateral      F_f + F_r = m a_y
//! yaw          a F_f − b F_r + M_f + M_r + N = 0
//! tyres        F_i = C_i α_i + G_i a_y,   M_i = −p_i C_i α_i + H_i a_y
//! ```
//!
//! with `C_i` the axle cornering stiffness (N/rad), `p_i` the pneumatic trail of the slip
//! force, `G_i` the lateral force at zero slip angle per `a_y` (camber thrust, tyre offsets
//! under load transfer), `H_i` the yaw moment at zero slip per `a_y` (camber and residual
//! aligning moments) and `N` any other yaw moment per `a_y` (the longitudinal forces'). It is
//! linear; with `L' = L + p_r − p_f`, `S = m − G_f − G_r`,
//! `T = −(a G_f − b G_r + H_f + H_r + N)`:
//!
//! ```text
//! C_f α_f = ((b + p_r) S + T) / L' · a_y,    C_r α_r = ((a − p_f) S − T) / L' · a_y
//! δ = L/R + K a_y,    K = (α_f − α_r)/a_y − (δ_f − δ_r)/a_y        (rad per m/s²)
//! r/δ = v / (L + K v²)
//! ```
//!
//! With nothing but the tyres (`p = G = H = N = δ_i = 0`) this is the textbook
//! `K g = W_f/C_f − W_r/C_r` with the static axle loads `W_f = m g b/L`, `W_r = m g a/L`.
//! [`SingleTrack::understeer`] splits `K` into terms that add up exactly: the tyre term, the
//! aligning-torque term (`p` alone; with `p_f = p_r = p` it is Gillespie's
//! `W p (C_f + C_r)/(L C_f C_r)` exactly), the change of cornering stiffness at the operating
//! point (lateral load transfer on the curved `C(F_z)`, combined slip), the roll steer of each
//! axle (Gillespie's `(ε_f − ε_r) dφ/da_y`), and each axle's zero-slip force and moment
//! (camber thrust: Gillespie's `(C_γf/C_f) dγ_f/da_y − (C_γr/C_r) dγ_r/da_y`), each taken at
//! the model's `p` and operating-point stiffness so that the terms are additive.
//!
//! Understeer gradients are returned in rad per g (`g` the model's gravity): multiply by
//! `180/π` for the usual °/g.

use super::MetricsError;

/// The single-track model: mass, CoG position and axle cornering stiffnesses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleTrack {
    /// Vehicle mass, kg.
    pub mass: f64,
    /// CoG to front axle `a` and CoG to rear axle `b` (along x), m.
    pub cog_to_front: f64,
    pub cog_to_rear: f64,
    /// Axle cornering stiffnesses at the static loads (sum over the axle's tyres), N/rad, > 0.
    pub front_cornering_stiffness: f64,
    pub rear_cornering_stiffness: f64,
    /// Gravity, m/s² (the unit "g" of the understeer gradients).
    pub gravity: f64,
}

/// One axle's effects besides its static cornering stiffness (module comment: `p_i`, `G_i`,
/// `H_i`, `δ_i`), all per unit lateral acceleration where they scale with it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AxleEffects {
    /// Pneumatic trail of the slip force, m: the aligning moment is `−p C α`.
    pub pneumatic_trail: f64,
    /// Operating-point cornering stiffness minus the static one, N/rad.
    pub cornering_stiffness_change: f64,
    /// Steer of the axle's wheels per m/s² (roll steer, bump steer, compliance), rad s²/m,
    /// positive to the left.
    pub steer: f64,
    /// Lateral force at zero slip angle per m/s², N s²/m (positive to the left).
    pub force: f64,
    /// Yaw moment at zero slip angle per m/s², N s² (positive about +z).
    pub moment: f64,
}

/// The effects of both axles and the yaw moment of everything else (per m/s², N s²).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TurnEffects {
    pub front: AxleEffects,
    pub rear: AxleEffects,
    pub yaw_moment: f64,
}

/// The understeer gradient split into additive terms (rad per g; module comment).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct UndersteerTerms {
    /// `W_f/C_f − W_r/C_r` at the static loads and stiffnesses.
    pub tyre: f64,
    /// The pneumatic trails alone.
    pub aligning_torque: f64,
    /// Operating-point cornering stiffnesses instead of the static ones.
    pub cornering_stiffness: f64,
    /// `−δ_f g/a_y` and `+δ_r g/a_y`.
    pub steer_front: f64,
    pub steer_rear: f64,
    /// Zero-slip forces `G_f`, `G_r`.
    pub force_front: f64,
    pub force_rear: f64,
    /// Zero-slip moments `H_f + H_r` and the other yaw moment `N`.
    pub moment: f64,
    pub yaw_moment: f64,
}

impl UndersteerTerms {
    /// The understeer gradient, rad per g.
    pub fn total(&self) -> f64 {
        self.tyre
            + self.aligning_torque
            + self.cornering_stiffness
            + self.steer_front
            + self.steer_rear
            + self.force_front
            + self.force_rear
            + self.moment
            + self.yaw_moment
    }
}

fn check(parameter: &'static str, value: f64, positive: bool) -> Result<(), MetricsError> {
    if value.is_finite() && (!positive || value > 0.0) {
        Ok(())
    } else {
        Err(MetricsError::InvalidParameter {
            parameter,
            value,
            requirement: if positive {
                "must be positive and finite"
            } else {
                "must be finite"
            },
        })
    }
}

impl SingleTrack {
    /// Checks that every parameter is positive and finite.
    pub fn new(
        mass: f64,
        cog_to_front: f64,
        cog_to_rear: f64,
        front_cornering_stiffness: f64,
        rear_cornering_stiffness: f64,
        gravity: f64,
    ) -> Result<SingleTrack, MetricsError> {
        check("mass", mass, true)?;
        check("cog_to_front", cog_to_front, true)?;
        check("cog_to_rear", cog_to_rear, true)?;
        check("front_cornering_stiffness", front_cornering_stiffness, true)?;
        check("rear_cornering_stiffness", rear_cornering_stiffness, true)?;
        check("gravity", gravity, true)?;
        Ok(SingleTrack {
            mass,
            cog_to_front,
            cog_to_rear,
            front_cornering_stiffness,
            rear_cornering_stiffness,
            gravity,
        })
    }

    pub fn wheelbase(&self) -> f64 {
        self.cog_to_front + self.cog_to_rear
    }

    /// Static axle loads `(W_f, W_r) = (m g b/L, m g a/L)`, N.
    pub fn static_axle_loads(&self) -> (f64, f64) {
        let w = self.mass * self.gravity / self.wheelbase();
        (w * self.cog_to_rear, w * self.cog_to_front)
    }

    /// The textbook understeer gradient `W_f/C_f − W_r/C_r`, rad per g.
    pub fn tyre_understeer_gradient(&self) -> f64 {
        let (wf, wr) = self.static_axle_loads();
        wf / self.front_cornering_stiffness - wr / self.rear_cornering_stiffness
    }

    /// Steady yaw-rate gain `r/δ = v / (L (1 + K_us v²/(g L)))` (1/s) for the understeer
    /// gradient `understeer_gradient` (rad per g) at speed `speed` (m/s).
    pub fn yaw_rate_gain(&self, speed: f64, understeer_gradient: f64) -> f64 {
        speed / (self.wheelbase() + understeer_gradient * speed * speed / self.gravity)
    }

    /// The understeer gradient (rad per g) with `effects` (module comment).
    pub fn understeer_gradient(&self, effects: &TurnEffects) -> Result<f64, MetricsError> {
        let (f, r) = (&effects.front, &effects.rear);
        for (name, v) in [
            ("front pneumatic trail", f.pneumatic_trail),
            ("rear pneumatic trail", r.pneumatic_trail),
            ("front steer", f.steer),
            ("rear steer", r.steer),
            ("front force", f.force),
            ("rear force", r.force),
            ("front moment", f.moment),
            ("rear moment", r.moment),
            ("yaw moment", effects.yaw_moment),
        ] {
            check(name, v, false)?;
        }
        let (a, b) = (self.cog_to_front, self.cog_to_rear);
        let cf = self.front_cornering_stiffness + f.cornering_stiffness_change;
        let cr = self.rear_cornering_stiffness + r.cornering_stiffness_change;
        check("front operating cornering stiffness", cf, true)?;
        check("rear operating cornering stiffness", cr, true)?;
        let lever = self.wheelbase() + r.pneumatic_trail - f.pneumatic_trail;
        check("L + p_r − p_f", lever, true)?;
        let s = self.mass - f.force - r.force;
        let t = -(a * f.force - b * r.force + f.moment + r.moment + effects.yaw_moment);
        let front_slip = ((b + r.pneumatic_trail) * s + t) / lever / cf;
        let rear_slip = ((a - f.pneumatic_trail) * s - t) / lever / cr;
        Ok((front_slip - rear_slip - f.steer + r.steer) * self.gravity)
    }

    /// [`SingleTrack::understeer_gradient`] split into additive terms.
    pub fn understeer(&self, effects: &TurnEffects) -> Result<UndersteerTerms, MetricsError> {
        let k = |e: &TurnEffects| self.understeer_gradient(e);
        let trails = |e: &TurnEffects| {
            let mut only = TurnEffects::default();
            only.front.pneumatic_trail = e.front.pneumatic_trail;
            only.rear.pneumatic_trail = e.rear.pneumatic_trail;
            only
        };
        let aligned = trails(effects);
        let mut operating = aligned;
        operating.front.cornering_stiffness_change = effects.front.cornering_stiffness_change;
        operating.rear.cornering_stiffness_change = effects.rear.cornering_stiffness_change;
        let base = k(&operating)?;
        // one effect at a time on top of the operating point (linear in each: additive)
        let with = |set: &dyn Fn(&mut TurnEffects)| -> Result<f64, MetricsError> {
            let mut e = operating;
            set(&mut e);
            Ok(k(&e)? - base)
        };
        let tyre = self.tyre_understeer_gradient();
        Ok(UndersteerTerms {
            tyre,
            aligning_torque: k(&aligned)? - tyre,
            cornering_stiffness: base - k(&aligned)?,
            steer_front: with(&|e| e.front.steer = effects.front.steer)?,
            steer_rear: with(&|e| e.rear.steer = effects.rear.steer)?,
            force_front: with(&|e| e.front.force = effects.front.force)?,
            force_rear: with(&|e| e.rear.force = effects.rear.force)?,
            moment: with(&|e| {
                e.front.moment = effects.front.moment;
                e.rear.moment = effects.rear.moment;
            })?,
            yaw_moment: with(&|e| e.yaw_moment = effects.yaw_moment)?,
        })
    }

    /// The contribution (rad per g) of zero-slip lateral forces `front`, `rear` (N per m/s²)
    /// on top of `effects` (linear: the contributions of parts of a force add up).
    pub fn force_term(
        &self,
        effects: &TurnEffects,
        front: f64,
        rear: f64,
    ) -> Result<f64, MetricsError> {
        let mut e = *effects;
        e.front.force += front;
        e.rear.force += rear;
        Ok(self.understeer_gradient(&e)? - self.understeer_gradient(effects)?)
    }
}

/// Gillespie's aligning-torque term `W p (C_f + C_r)/(L C_f C_r)` (rad per g) for one trail
/// `p` on both axles; `weight` = m g.
pub fn gillespie_aligning_torque(model: &SingleTrack, trail: f64) -> f64 {
    let (cf, cr) = (
        model.front_cornering_stiffness,
        model.rear_cornering_stiffness,
    );
    model.mass * model.gravity * trail * (cf + cr) / (model.wheelbase() * cf * cr)
}

/// Gillespie's roll-steer term `(ε_f − ε_r) dφ/da_y` (rad per g): `roll_steer_*` the axle
/// steer per unit roll (positive: steers into the turn when the body rolls out of it, i.e.
/// with `φ` taken positive in the turn's roll), `roll_gradient` `dφ/da_y` in rad per g.
/// Steering into the turn is oversteer: the term is `−(ε_f − ε_r) dφ/da_y`.
pub fn gillespie_roll_steer(
    roll_steer_front: f64,
    roll_steer_rear: f64,
    roll_gradient: f64,
) -> f64 {
    -(roll_steer_front - roll_steer_rear) * roll_gradient
}

/// Gillespie's camber term `(C_γf/C_f) dγ_f/dφ − (C_γr/C_r) dγ_r/dφ) dφ/da_y` (rad per g),
/// with `camber_stiffness_*` the axle camber stiffnesses (N/rad, positive for a force towards
/// the side the wheel leans to) and `camber_gradient_*` the inclination per g leaning *out of*
/// the turn (roll camber).
pub fn gillespie_camber(
    model: &SingleTrack,
    camber_stiffness: (f64, f64),
    camber_gradient: (f64, f64),
) -> f64 {
    camber_stiffness.0 / model.front_cornering_stiffness * camber_gradient.0
        - camber_stiffness.1 / model.rear_cornering_stiffness * camber_gradient.1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's truck: 3267 kg, a 1.162 m, b 2.563 m (Table 1), plausible axle stiffnesses.
    fn truck_like() -> SingleTrack {
        SingleTrack::new(3267.0, 1.162, 2.563, 205_000.0, 240_000.0, 9.81).unwrap()
    }

    #[test]
    fn tyre_term_is_the_textbook_understeer_gradient() {
        let m = truck_like();
        let (wf, wr) = m.static_axle_loads();
        assert!((wf + wr - 3267.0 * 9.81).abs() < 1e-9);
        assert!((wf * 1.162 - wr * 2.563).abs() < 1e-9);
        let k = m.tyre_understeer_gradient();
        assert_eq!(k, wf / 205_000.0 - wr / 240_000.0);
        let plain = m.understeer_gradient(&TurnEffects::default()).unwrap();
        assert!((plain - k).abs() < 1e-15, "{plain} vs {k}");
        // neutral steer: r/δ = v/L; with K: v/(L + K v²/g)
        assert!((m.yaw_rate_gain(20.0, 0.0) - 20.0 / 3.725).abs() < 1e-15);
        let g = m.yaw_rate_gain(20.0, k);
        assert!((g * (3.725 + k * 400.0 / 9.81) - 20.0).abs() < 1e-12);
    }

    #[test]
    fn aligning_term_equals_gillespie_for_equal_trails() {
        let m = truck_like();
        let mut e = TurnEffects::default();
        e.front.pneumatic_trail = 0.03;
        e.rear.pneumatic_trail = 0.03;
        let terms = m.understeer(&e).unwrap();
        let gillespie = gillespie_aligning_torque(&m, 0.03);
        assert!(
            (terms.aligning_torque / gillespie - 1.0).abs() < 1e-12,
            "{} vs {gillespie}",
            terms.aligning_torque
        );
        assert!(terms.aligning_torque > 0.0, "trails understeer");
    }

    #[test]
    fn roll_steer_and_camber_terms_equal_gillespie() {
        let m = truck_like();
        let g = m.gravity;
        // the body rolls 5°/g out of a left turn and the rear axle steers to the left (into
        // the turn) by 0.1 per unit roll: rear roll understeer
        let roll_gradient = 5f64.to_radians(); // rad per g
        let mut e = TurnEffects::default();
        e.rear.steer = 0.1 * roll_gradient / g;
        let t = m.understeer(&e).unwrap();
        let gillespie = gillespie_roll_steer(0.0, 0.1, roll_gradient);
        assert!((t.steer_rear - gillespie).abs() < 1e-15);
        assert!(t.steer_rear > 0.0);
        // camber: front wheels lean out of the turn 0.64 per unit roll, camber stiffness
        // 20 kN/rad: a zero-slip force −C_γ γ per a_y
        let camber_stiffness = 20_000.0;
        let camber = 0.64 * roll_gradient;
        let mut e = TurnEffects::default();
        e.front.force = -camber_stiffness * camber / g;
        let t = m.understeer(&e).unwrap();
        let gillespie = gillespie_camber(&m, (camber_stiffness, 0.0), (camber, 0.0));
        // a zero-slip force at the front axle changes only the front slip (the yaw balance
        // keeps F_r = m a_y a/L): exactly Gillespie's term when the trails are zero
        assert!((gillespie - camber_stiffness * camber / 205_000.0).abs() < 1e-15);
        assert!(
            (t.force_front / gillespie - 1.0).abs() < 1e-12,
            "{} vs {gillespie}",
            t.force_front
        );
    }

    #[test]
    fn terms_add_up_to_the_exact_solution_and_force_terms_are_linear() {
        let m = truck_like();
        let e = TurnEffects {
            front: AxleEffects {
                pneumatic_trail: 0.035,
                cornering_stiffness_change: -900.0,
                steer: -2e-4,
                force: -30.0,
                moment: -8.0,
            },
            rear: AxleEffects {
                pneumatic_trail: 0.02,
                cornering_stiffness_change: -2500.0,
                steer: 1.5e-4,
                force: 12.0,
                moment: 3.0,
            },
            yaw_moment: -4.0,
        };
        let terms = m.understeer(&e).unwrap();
        let exact = m.understeer_gradient(&e).unwrap();
        assert!(
            (terms.total() - exact).abs() < 1e-14,
            "{terms:?} vs {exact}"
        );
        let a = m.force_term(&e, -10.0, 4.0).unwrap();
        let b = m.force_term(&e, -20.0, 8.0).unwrap();
        assert!((b - 2.0 * a).abs() < 1e-14);
        // a steady turn satisfies both equilibria: check by substitution
        let (cf, cr): (f64, f64) = (205_000.0 - 900.0, 240_000.0 - 2500.0);
        let lever: f64 = 3.725 + 0.02 - 0.035;
        let s: f64 = 3267.0 - (-30.0) - 12.0;
        let t: f64 = -(1.162 * -30.0 - 2.563 * 12.0 + -8.0 + 3.0 + -4.0);
        let (x, y) = ((2.563 + 0.02) * s + t, (1.162 - 0.035) * s - t);
        let (ff, fr) = (x / lever - 30.0, y / lever + 12.0);
        assert!((ff + fr - 3267.0).abs() < 1e-9);
        let yaw = 1.162 * ff - 2.563 * fr - 0.035 * x / lever - 8.0 - 0.02 * y / lever + 3.0 - 4.0;
        assert!(yaw.abs() < 1e-9, "{yaw}");
        assert!(((x / lever / cf - y / lever / cr + 2e-4 + 1.5e-4) * 9.81 - exact).abs() < 1e-14);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(SingleTrack::new(0.0, 1.0, 1.0, 1.0, 1.0, 9.81).is_err());
        assert!(SingleTrack::new(1.0, f64::NAN, 1.0, 1.0, 1.0, 9.81).is_err());
        let m = truck_like();
        let mut e = TurnEffects::default();
        e.front.cornering_stiffness_change = -1e6;
        assert!(m.understeer_gradient(&e).is_err());
        e.front.cornering_stiffness_change = 0.0;
        e.rear.force = f64::INFINITY;
        assert!(m.understeer_gradient(&e).is_err());
    }
}
