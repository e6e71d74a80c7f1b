//! Errors of the generic solver (evaluation, time step, settle).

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
    /// A NaN or infinity in an input or a computed quantity; `what` names it (coordinate,
    /// body, matrix entry), `iteration` is the Newton iteration when it happened in a step.
    #[error("non-finite {what} at t = {t}{}", iteration.map(|i| format!(" (Newton iteration {i})")).unwrap_or_default())]
    NonFinite {
        what: String,
        t: f64,
        iteration: Option<usize>,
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
