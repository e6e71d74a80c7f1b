//! Errors of the generic solver (evaluation, time step, settle).

use std::borrow::Cow;

pub use crate::physical::BodyDefect;

/// A coordinate, input, body or element name in an error: borrowed from a generated module's
/// `&'static str` tables (no allocation on the step path), owned for the generic solver's
/// model names.
pub type Name = Cow<'static, str>;

/// What turned non-finite ([`SolverError::NonFinite`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NonFiniteQuantity {
    Time,
    /// A position `q` (a trial iterate inside a step, or the state given).
    Position,
    /// A rate `q̇`.
    Rate,
    /// An acceleration `q̈`.
    Acceleration,
    /// `q̈₀` from `M q̈ = Q` at the initial state (or at an output evaluation).
    InitialAcceleration,
    /// A generalised force `Q`.
    GeneralisedForce,
    /// An entry of `M` (its row's coordinate named).
    MassMatrix,
    /// An entry of `K`.
    Stiffness,
    /// An entry of `C`.
    Damping,
    /// A Newton correction `Δq`.
    NewtonCorrection,
    /// The forces and moments of a tyre element.
    TyreForce,
    /// The energy ledger's balance (`vdyn_formulation::energy`).
    EnergyBalance,
}

impl NonFiniteQuantity {
    /// The quantity as diagnostics name it (`position`, `generalised force`).
    pub fn label(self) -> &'static str {
        match self {
            NonFiniteQuantity::Time => "time",
            NonFiniteQuantity::Position => "position",
            NonFiniteQuantity::Rate => "rate",
            NonFiniteQuantity::Acceleration => "acceleration",
            NonFiniteQuantity::InitialAcceleration => "initial acceleration",
            NonFiniteQuantity::GeneralisedForce => "generalised force",
            NonFiniteQuantity::MassMatrix => "entry of M",
            NonFiniteQuantity::Stiffness => "entry of K",
            NonFiniteQuantity::Damping => "entry of C",
            NonFiniteQuantity::NewtonCorrection => "Newton correction",
            NonFiniteQuantity::TyreForce => "tyre force",
            NonFiniteQuantity::EnergyBalance => "energy balance",
        }
    }
}

impl std::fmt::Display for NonFiniteQuantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

/// Everything that can go wrong when evaluating or stepping a model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// A model feature the generic solver does not implement yet.
    #[error("unsupported model feature: {0}")]
    Unsupported(&'static str),
    /// The model is inconsistent in a way `Model::new` does not check.
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// A vector passed by the caller has the wrong length.
    #[error("{what} has {found} entries, the model needs {expected}")]
    Dimension {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// A NaN or infinity in a state or a computed quantity. Typed, so that a failure's
    /// diagnostics name what and where without parsing a message, and cheap to make on the
    /// step path: the generated modules' names are `&'static str` (no allocation), the message
    /// is formatted only when the error is rendered.
    #[error("non-finite {quantity}{}{} at t = {t}{}",
        coordinate.as_ref().map(|c| format!(" of `{c}`")).unwrap_or_default(),
        element.as_ref().map(|e| format!(" of element `{e}`")).unwrap_or_default(),
        iteration.map(|i| format!(" (Newton iteration {i})")).unwrap_or_default())]
    NonFinite {
        /// Which quantity turned non-finite.
        quantity: NonFiniteQuantity,
        /// The coordinate it belongs to (the row of a matrix entry), as the solver names it:
        /// the model's name (generic solver) or the `coordinate::` constant (generated).
        coordinate: Option<Name>,
        /// The force element it belongs to (a tyre's forces), when it is an element's.
        element: Option<Name>,
        t: f64,
        /// The Newton iteration, when it happened inside a step.
        iteration: Option<usize>,
    },
    /// A step's input is NaN or infinite (its value, rate or second derivative): the step is
    /// refused before anything is evaluated, the state stays as it was.
    #[error("input `{name}` (input {index}) is not finite at t = {t}: value {value}, rate {rate}, acceleration {accel}")]
    NonFiniteInput {
        /// The input's index in the model's inputs.
        index: usize,
        /// Its name (the model's, or the generated `input::` constant).
        name: Name,
        value: f64,
        rate: f64,
        accel: f64,
        t: f64,
    },
    /// A body's mass or inertia set through the API (or the FMU) is not physical: refused,
    /// the parameters in use stay as they were ([`crate::physical::body_defect`]).
    #[error("body `{name}` (body {index}): {defect}")]
    InvalidParameter {
        /// The body's index in the model's bodies.
        index: usize,
        /// Its name.
        name: Name,
        defect: BodyDefect,
    },
    /// The Newton iteration of a time step ran away or met a singular tangent (or the mass
    /// matrix of an initial or output evaluation is singular). The typed diagnostics are what
    /// a run's metrics report about its failing step (`vdyn sim --metrics`).
    #[error("Newton diverged at t = {t}, iteration {iteration}: {reason}")]
    Diverged {
        t: f64,
        iteration: usize,
        reason: String,
        /// `‖f‖∞` of the last residual evaluated, N or N m (none when the failure came before
        /// any residual, e.g. a singular mass matrix outside a step).
        residual_norm: Option<f64>,
        /// The coordinate named by the failure: the column without a pivot, or the one with
        /// the largest Newton correction when the iteration ran away.
        coordinate: Option<String>,
    },
    /// A geometric degeneracy in a force element (e.g. the two points of a spring coincide).
    #[error("force element `{element}`: {reason}")]
    Degenerate { element: String, reason: String },
    /// A table whose model option is `extrapolate: error` was evaluated outside its range
    /// (DESIGN §3): `table` names its element, `variable` the coordinate or signal.
    #[error("table of `{table}` evaluated outside its range at t = {t}: {variable} = {value} (range {min} .. {max}; the model asks `extrapolate: error`)")]
    TableRange {
        table: String,
        variable: String,
        value: f64,
        min: f64,
        max: f64,
        t: f64,
    },
    /// The static equilibrium search did not converge.
    #[error("settle did not converge after {iterations} iterations: largest residual force {residual:.3e} on coordinate `{coordinate}` (tolerance {tolerance:.1e} N or N m){}", if reason.is_empty() { String::new() } else { format!("; {reason}") })]
    SettleFailed {
        iterations: usize,
        residual: f64,
        coordinate: String,
        tolerance: f64,
        reason: String,
    },
}
