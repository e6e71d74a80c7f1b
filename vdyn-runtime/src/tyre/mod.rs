//! Magic Formula tyres (DESIGN §6): the TNO/ADAMS `.tir` property file, the typed parameter set,
//! and the steady-state Magic Formula 6.1 / 5.2 (forces, moments, radii, stiffnesses).
//!
//! The reference behaviour is MFeval 4.3.1 (= TNO MF-Tyre 6.1.2): Pacejka, *Tire and Vehicle
//! Dynamics* 3rd ed. (2012) §4.3.2 with the corrections of Besselink, Schmeitz & Pacejka (2010)
//! wherever the book and TNO differ (see `shared/data/tires/README.md`). Equation numbers in the
//! comments: `4.Exx` = book 2012 appendix of §4.3.2, `Axx` = Besselink et al. 2010 appendix.
//!
//! Axes: ISO-W (TYDEX W), SI units, `Fz` a positive load.
//!
//! The evaluation ([`MagicFormula::steady_state`]; the forces and moments alone,
//! [`MagicFormula::forces`]) works on scalars only and never allocates.
//!
//! Layout by physics: `tir` (syntax) -> `units` -> `params` (typed set, defaults, required
//! keys); `inputs` (use-mode conditioning, 4.E1-4.E8), `longitudinal`, `lateral`, `aligning`,
//! `overturning`, `rolling_resistance`, `turn_slip`, `vertical` (+ `vertical_mf62`),
//! `relaxation`; `steady_state` puts them together. MF 5.2 (FITTYP 6/21) shares everything
//! with 6.1 except where the MF-Tyre 5.2 manual differs (SHy and Kyg0 with PHY3, Mz, My,
//! relaxation lengths, contact patch): those are `is_mf52()` branches in the file concerned.
//! FITTYP 62 uses the 6.1 force equations (as MFeval) and the 6.2 vertical law.
//!
//! Deliberate differences from the reference, only where it returns NaN: the turn-slip
//! moment at phit = 0 (0/0 in zeta7) uses its limit, and the turn-slip lateral shift at
//! Vx = 0 is 0.
//!
//! Written once over the scalar (`crate::scalar`): every equation is a function generic over
//! `S: Scalar`, run with `f64` by the generic solver and `vdyn tyre`, and with the compiler's
//! traced scalar to put the Magic Formula into the generated plan. The coefficients are read
//! as `S` values from `TyreParams<S>` ([`TyreParams::map_coefficients`]: `TyreParams` itself
//! is the `f64` set as read). Two kinds of branch:
//! - on *values* (signs, |Vx| against VXLOW, the low-speed fades, clamps to the validity
//!   ranges, max/min): `Scalar` selects (`select_positive`, `select_less`, `max`, `min`,
//!   `abs`), so a traced scalar follows them and both arms are computed. A fade is a factor
//!   that is exactly 1 outside its band, so multiplying by it unconditionally is exact on f64.
//!   The two iterations (rolling radius, MF 6.2 deflection) stop at convergence on f64 and
//!   on a traced scalar run to their cap with selects that keep the converged iterate;
//! - on *structure* (the use mode, MF 5.2 vs 6.x, a coefficient that is exactly zero or one,
//!   whether the wheel speed is given): plain `if`s, on `UseMode`, `TyreParams::version` and
//!   `Scalar::is_zero` / `as_constant` of a coefficient. On f64 that is the coefficient's
//!   value; a tracer gives exact zeros as constants (and the others as run-time parameters),
//!   so these branches fold at trace time and their terms vanish.
//!
//! Partial derivatives: [`MagicFormula::slip_tangent`] (central differences of the full
//! combined-slip model), [`MagicFormula::vertical_force`] (analytic dFz/drho for 6.1/5.2).

pub mod aligning;
pub mod c_fields;
pub mod inputs;
pub mod lateral;
pub mod longitudinal;
pub mod overturning;
pub mod params;
pub mod relaxation;
pub mod rolling_resistance;
pub mod steady_state;
pub mod tir;
pub mod turn_slip;
pub mod units;
pub mod use_mode;
pub mod vertical;
pub mod vertical_mf62;

#[cfg(test)]
mod opaque_scalar_tests;

pub use inputs::TyreInput;
pub use params::{MfVersion, TyreParams, UnknownKey};
pub use steady_state::{MagicFormula, SlipTangent, TyreForces, TyreOutput};
pub use use_mode::UseMode;
pub use vertical::VerticalForce;

use std::path::PathBuf;

/// Everything that can go wrong reading a `.tir` file or choosing a use mode. Messages start
/// with `file:line:` where there is a line to name.
#[derive(Debug, thiserror::Error)]
pub enum TyreError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}:{line}: {message}", path.display())]
    Malformed {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{}:{line}: {key} = {value:?} is not a number", path.display())]
    NonNumeric {
        path: PathBuf,
        line: usize,
        key: String,
        value: String,
    },
    #[error("{}:{line}: missing required key {key} (expected in [{section}])", path.display())]
    MissingKey {
        path: PathBuf,
        line: usize,
        key: &'static str,
        section: &'static str,
    },
    #[error("{}:{line}: FITTYP = {value}: unknown Magic Formula version (known: 6, 21 = MF 5.2; 61 = MF 6.1; 62 = MF 6.2)", path.display())]
    UnknownFittyp {
        path: PathBuf,
        line: usize,
        value: String,
    },
    #[error("{}:{line}: {key} = '{unit}': unknown unit", path.display())]
    UnknownUnit {
        path: PathBuf,
        line: usize,
        key: String,
        unit: String,
    },
    #[error("use mode {0}: expected 3 digits: hundreds 1|2 (limit checks on|off), tens 1|2 (alpha* off|on), units 1|2 (turn slip off|on)")]
    UseMode(i64),
}
