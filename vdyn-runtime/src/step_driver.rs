//! The trapezoidal Newton step (DESIGN §3, seed eqs. 9–16), written once for every model: the
//! generic solver (dense `M`, `K`, `C` and LU, `vdyn_formulation::integrator::step`) and every
//! generated module (straight-line kernels and the static-pattern `LDLᵀ`) implement
//! [`NewtonSystem`] and call [`trapezoidal_step`]. The C twin is `c/vdyn_step.c` (`vdyn_step`):
//! the same floating-point operations in the same order, so a generated C model and its
//! generated Rust module step bit for bit alike.
//!
//! No allocation and no panics on the step path: the caller lends the buffers
//! ([`NewtonBuffers`]); messages are formatted only on the error path.

use crate::error::{Name, NonFiniteQuantity, SolverError};

/// What one time step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Newton iterations (tangent solves) used.
    pub iterations: usize,
    /// `‖Δq‖∞ < tolerance` was reached within `max_iterations`.
    pub converged: bool,
    /// `‖f‖∞` at the last evaluated iterate (the one before the last correction: the step does
    /// not evaluate at the accepted `q_{n+1}`).
    pub residual_norm: f64,
    /// `‖Δq‖∞` of the last Newton correction.
    pub delta_norm: f64,
    /// Substeps the step was solved in: 1, or `2^h` when the full step failed and `h`
    /// halvings of `dt` recovered it ([`recovering_step`], DESIGN §5).
    pub substeps: usize,
}

impl StepReport {
    /// The full step failed and was recovered by substeps.
    pub fn recovered(&self) -> bool {
        self.substeps > 1
    }
}

/// The integrator settings a step runs with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Time step (s).
    pub dt: f64,
    /// Newton iteration bound (a real-time bound: running out is reported, not an error).
    pub max_iterations: usize,
    /// Stop when `‖Δq‖∞` falls below it (m or rad).
    pub tolerance: f64,
    /// Step recovery: how many times a failed step may be retried with `dt` halved
    /// ([`recovering_step`]; 0: no recovery).
    pub max_halvings: usize,
}

/// Halvings of a failed step a model file gets unless it says otherwise (`integrator:
/// max_halvings`): down to `dt/16`, at most `1 + 2 + … + 16 = 31` step solves.
pub const DEFAULT_MAX_HALVINGS: usize = 4;

/// More halvings than this are refused by the model reader: `2^h` substeps must count in a
/// `usize` and a C `int`, and `dt/2^16` is far below any physical time scale of a vehicle.
pub const MAX_HALVINGS_LIMIT: usize = 16;

/// A Newton correction larger than this (m or rad) that also grew over the previous one by
/// [`DIVERGENCE_GROWTH`] means the iteration is running away.
pub const DIVERGENCE_ABSOLUTE: f64 = 1.0e3;
/// See [`DIVERGENCE_ABSOLUTE`].
pub const DIVERGENCE_GROWTH: f64 = 10.0;
/// A Newton correction larger than this (m or rad) is a runaway whatever came before.
pub const DIVERGENCE_HUGE: f64 = 1.0e8;

/// A model as the trapezoidal Newton step sees it: `M`, `Q`, `K`, `C` at a trial state, the
/// residual and the tangent solve. Implemented by the generic solver and by every generated
/// module (over its kernels).
pub trait NewtonSystem {
    /// Evaluates `M`, `Q`, `K`, `C` at the trial `(t, q, q̇)` of Newton iteration `iteration`
    /// (0-based); non-finite positions or forces are errors (named with `iteration`), typed
    /// ([`SolveFailure::NonFinite`]) where the system can, so that a failure step recovery
    /// discards allocates nothing.
    fn evaluate(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        iteration: usize,
    ) -> Result<(), SolveFailure>;

    /// `f = dt²/4 (M q̈ − Q)` (seed eq. 15) of the last evaluation.
    fn residual(&self, dt: f64, qdd: &[f64], f: &mut [f64]);

    /// Solves `T Δ = rhs`, `T = M + dt/2 C + dt²/4 K` (seed eq. 16) of the last evaluation;
    /// `Err(k)`: no usable pivot in column `k` (singular).
    fn tangent_solve(&mut self, dt: f64, rhs: &[f64], delta: &mut [f64]) -> Result<(), usize>;

    /// Coordinate `k` as error messages name it (`` `phi` ``, `` `coordinate::PHI` ``).
    fn coordinate_label(&self, k: usize) -> String;

    /// Coordinate `k`'s plain name for a typed error ([`SolverError::NonFinite`]); a generated
    /// module lends its `&'static str` (no allocation).
    fn coordinate(&self, k: usize) -> Name {
        Name::Owned(coordinate_name(&self.coordinate_label(k)))
    }

    /// A (sub)step of `dt` starts from the committed internal states (slip relaxation): their
    /// trial values advance over this `dt`. Called by [`recovering_step`] before each solve.
    fn begin_step(&mut self, _dt: f64) {}

    /// The (sub)step just solved is accepted: commit the internal states' trial values.
    fn accept_step(&mut self) {}

    /// A recovery attempt failed part way: return the committed internal states to those at
    /// the start of the whole step.
    fn restore_step(&mut self) {}
}

/// The step's working vectors, `nq` each, lent by the caller. On success `q`, `qd`, `qdd`
/// hold the accepted state; `substep_q`, `substep_qd`, `substep_qdd` hold the state at the
/// start of a substep ([`recovering_step`]).
#[derive(Debug)]
pub struct NewtonBuffers<'a> {
    pub q: &'a mut [f64],
    pub qd: &'a mut [f64],
    pub qdd: &'a mut [f64],
    pub qd_star: &'a mut [f64],
    pub qdd_star: &'a mut [f64],
    pub residual: &'a mut [f64],
    pub rhs: &'a mut [f64],
    pub delta: &'a mut [f64],
    pub substep_q: &'a mut [f64],
    pub substep_qd: &'a mut [f64],
    pub substep_qdd: &'a mut [f64],
}

impl<'a> NewtonBuffers<'a> {
    /// The buffers in [`NEWTON_BUFFERS`] fixed-size arrays (a generated module's stack
    /// workspace), in the order of the fields.
    pub fn from_arrays<const N: usize>(
        work: &'a mut [[f64; N]; NEWTON_BUFFERS],
    ) -> NewtonBuffers<'a> {
        let [q, qd, qdd, qd_star, qdd_star, residual, rhs, delta, substep_q, substep_qd, substep_qdd] =
            work;
        NewtonBuffers {
            q,
            qd,
            qdd,
            qd_star,
            qdd_star,
            residual,
            rhs,
            delta,
            substep_q,
            substep_qd,
            substep_qdd,
        }
    }

    /// The same buffers, reborrowed (one solve of [`recovering_step`]).
    fn reborrow(&mut self) -> NewtonBuffers<'_> {
        NewtonBuffers {
            q: &mut *self.q,
            qd: &mut *self.qd,
            qdd: &mut *self.qdd,
            qd_star: &mut *self.qd_star,
            qdd_star: &mut *self.qdd_star,
            residual: &mut *self.residual,
            rhs: &mut *self.rhs,
            delta: &mut *self.delta,
            substep_q: &mut *self.substep_q,
            substep_qd: &mut *self.substep_qd,
            substep_qdd: &mut *self.substep_qdd,
        }
    }

    /// The lengths of the one-step buffers (`substep_*` excluded: [`trapezoidal_step`] does
    /// not use them).
    fn lengths(&self) -> [usize; 8] {
        [
            self.q.len(),
            self.qd.len(),
            self.qdd.len(),
            self.qd_star.len(),
            self.qdd_star.len(),
            self.residual.len(),
            self.rhs.len(),
            self.delta.len(),
        ]
    }
}

/// The number of `nq`-vectors in [`NewtonBuffers`].
pub const NEWTON_BUFFERS: usize = 11;

/// `‖v‖∞`.
pub fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The coordinate's plain name from a [`NewtonSystem::coordinate_label`] (`` `x` `` or
/// `` `coordinate::x` ``), so both solvers name it alike in a failure's diagnostics.
fn coordinate_name(label: &str) -> String {
    let name = label.trim_matches('`');
    name.strip_prefix("coordinate::")
        .unwrap_or(name)
        .to_string()
}

/// The index of the entry of largest magnitude (0 for an empty vector).
fn largest_entry(v: &[f64]) -> usize {
    (0..v.len())
        .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
        .unwrap_or(0)
}

/// `f = dt²/4 (M q̈ − Q)` (seed eq. 15) summed over the structural non-zeros `pattern` of `M`
/// (row, column), in the pattern's order: a generated module's [`NewtonSystem::residual`].
pub fn residual_over_pattern<const N: usize>(
    pattern: &[(usize, usize)],
    mass: &[[f64; N]; N],
    forces: &[f64; N],
    dt: f64,
    qdd: &[f64],
    f: &mut [f64],
) {
    let h = dt * dt / 4.0;
    f.fill(0.0);
    for &(r, c) in pattern {
        let m = mass.get(r).and_then(|row| row.get(c));
        if let (Some(fr), Some(&a), Some(&m)) = (f.get_mut(r), qdd.get(c), m) {
            *fr += h * a * m;
        }
    }
    for (fr, &q) in f.iter_mut().zip(forces.iter()) {
        *fr += -h * q;
    }
}

/// `q̇ = 2/dt q + q̇*`, `q̈ = 4/dt² q + q̈*` (seed eqs. 9, 11) at the trial `q`.
fn trapezoidal_rates(w: &mut NewtonBuffers<'_>, dt: f64) {
    for i in 0..w.q.len() {
        w.qd[i] = 2.0 / dt * w.q[i] + w.qd_star[i];
        w.qdd[i] = 4.0 / (dt * dt) * w.q[i] + w.qdd_star[i];
    }
}

/// Why one trapezoidal solve failed, in typed fields: rendered into a [`SolverError`] (its
/// message formatted, its coordinate named) only when the step fails, so an attempt that step
/// recovery discards allocates nothing ([`recovering_step`]; no allocation on the step path).
/// A [`NewtonSystem::evaluate`] that can say why it failed without allocating (a non-finite
/// position or force of a coordinate) returns [`SolveFailure::NonFinite`]; any other error
/// goes in [`SolveFailure::System`] (`?` converts a [`SolverError`]).
#[derive(Debug, Clone, PartialEq)]
pub enum SolveFailure {
    /// The tangent has no usable pivot in `column`.
    Singular {
        t: f64,
        iteration: usize,
        residual_norm: f64,
        column: usize,
    },
    /// The Newton correction ran away; `column` has its largest entry.
    Runaway {
        t: f64,
        iteration: usize,
        delta_norm: f64,
        previous_delta: f64,
        residual_norm: f64,
        column: usize,
    },
    /// A non-finite `quantity` (Newton correction, position, rate, acceleration, generalised
    /// force) of coordinate `column` at Newton iteration `iteration`.
    NonFinite {
        quantity: NonFiniteQuantity,
        column: usize,
        t: f64,
        iteration: usize,
    },
    /// The system's own error (its evaluation, the buffers' lengths), as it gave it.
    System(SolverError),
}

impl From<SolverError> for SolveFailure {
    fn from(error: SolverError) -> Self {
        SolveFailure::System(error)
    }
}

impl SolveFailure {
    /// The error the caller sees (the messages [`trapezoidal_step`] has always given), the
    /// coordinate named by `system`'s [`NewtonSystem::coordinate_label`].
    pub fn render<S: NewtonSystem + ?Sized>(self, system: &S) -> SolverError {
        match self {
            SolveFailure::Singular {
                t,
                iteration,
                residual_norm,
                column,
            } => {
                let label = system.coordinate_label(column);
                SolverError::Diverged {
                    t,
                    iteration,
                    reason: format!("singular tangent (no pivot in the column of {label})"),
                    residual_norm: Some(residual_norm),
                    coordinate: Some(coordinate_name(&label)),
                }
            }
            SolveFailure::Runaway {
                t,
                iteration,
                delta_norm,
                previous_delta,
                residual_norm,
                column,
            } => SolverError::Diverged {
                t,
                iteration,
                reason: if iteration == 1 {
                    format!("the first Newton correction is {delta_norm:.3e}")
                } else {
                    format!(
                        "the Newton correction grew to {delta_norm:.3e} (previous {previous_delta:.3e})"
                    )
                },
                residual_norm: Some(residual_norm),
                coordinate: Some(coordinate_name(&system.coordinate_label(column))),
            },
            SolveFailure::NonFinite {
                quantity,
                column,
                t,
                iteration,
            } => SolverError::NonFinite {
                quantity,
                coordinate: Some(system.coordinate(column)),
                element: None,
                t,
                iteration: Some(iteration),
            },
            SolveFailure::System(error) => error,
        }
    }
}

/// One trapezoidal step of `settings.dt` from the state `(t, q_n, q̇_n, q̈_n)`, the system's
/// inputs sampled at `t + dt` (seed eqs. 9–16). On success the accepted state (at `t + dt`)
/// is in `work.q`, `work.qd`, `work.qdd`; on error the caller keeps its state (never a NaN
/// state). Not converging within `max_iterations` is reported, not an error.
///
/// Per iteration: evaluate at `q_k`, residual, tangent solve, `q_{k+1} = q_k + Δq`, stop when
/// `‖Δq‖∞ < tol`. There is no evaluation at the accepted `q_{n+1}` (COMMON decided interface
/// 1): afterwards the system holds the evaluation at the last iterate `q_k`, one correction
/// (smaller than the tolerance when converged) before the accepted state.
pub fn trapezoidal_step<S: NewtonSystem + ?Sized>(
    system: &mut S,
    settings: NewtonSettings,
    t: f64,
    q_n: &[f64],
    qd_n: &[f64],
    qdd_n: &[f64],
    work: NewtonBuffers<'_>,
) -> Result<StepReport, SolverError> {
    solve(system, settings, t, q_n, qd_n, qdd_n, work).map_err(|f| f.render(system))
}

/// [`trapezoidal_step`] with its failure typed, not yet rendered.
fn solve<S: NewtonSystem + ?Sized>(
    system: &mut S,
    settings: NewtonSettings,
    t: f64,
    q_n: &[f64],
    qd_n: &[f64],
    qdd_n: &[f64],
    mut work: NewtonBuffers<'_>,
) -> Result<StepReport, SolveFailure> {
    let nq = q_n.len();
    let lengths = work.lengths();
    if qd_n.len() != nq || qdd_n.len() != nq || lengths.iter().any(|&n| n != nq) {
        return Err(SolveFailure::System(SolverError::Dimension {
            what: "state",
            expected: nq,
            found: [qd_n.len(), qdd_n.len()]
                .into_iter()
                .chain(lengths)
                .find(|&n| n != nq)
                .unwrap_or(nq),
        }));
    }
    let NewtonSettings {
        dt,
        max_iterations,
        tolerance,
        ..
    } = settings;
    let t1 = t + dt;
    for i in 0..nq {
        let (q, qd, qdd) = (q_n[i], qd_n[i], qdd_n[i]);
        // q̇* = −(2/dt q_n + q̇_n), q̈* = −(4/dt² q_n + 4/dt q̇_n + q̈_n) (seed eqs. 10, 12)
        work.qd_star[i] = -(2.0 / dt * q + qd);
        work.qdd_star[i] = -(4.0 / (dt * dt) * q + 4.0 / dt * qd + qdd);
        // Predictor: a constant-acceleration extrapolation.
        work.q[i] = q + dt * qd + 0.5 * dt * dt * qdd;
    }
    let mut iterations = 0;
    let mut converged = false;
    let mut residual_norm = f64::INFINITY;
    let mut delta_norm = f64::INFINITY;
    let mut previous_delta = f64::INFINITY;
    while iterations < max_iterations {
        trapezoidal_rates(&mut work, dt);
        system.evaluate(t1, work.q, work.qd, iterations)?;
        system.residual(dt, work.qdd, work.residual);
        residual_norm = inf_norm(work.residual);
        for (r, f) in work.rhs.iter_mut().zip(work.residual.iter()) {
            *r = -f;
        }
        // T Δq = −f (seed eq. 16)
        system
            .tangent_solve(dt, work.rhs, work.delta)
            .map_err(|column| SolveFailure::Singular {
                t: t1,
                iteration: iterations,
                residual_norm,
                column,
            })?;
        iterations += 1;
        if let Some(column) = work.delta.iter().position(|x| !x.is_finite()) {
            return Err(SolveFailure::NonFinite {
                quantity: NonFiniteQuantity::NewtonCorrection,
                column,
                t: t1,
                iteration: iterations,
            });
        }
        delta_norm = inf_norm(work.delta);
        let grew = iterations > 1 && delta_norm > DIVERGENCE_GROWTH * previous_delta;
        if (delta_norm > DIVERGENCE_ABSOLUTE && grew) || delta_norm > DIVERGENCE_HUGE {
            return Err(SolveFailure::Runaway {
                t: t1,
                iteration: iterations,
                delta_norm,
                previous_delta,
                residual_norm,
                column: largest_entry(work.delta),
            });
        }
        for (q, d) in work.q.iter_mut().zip(work.delta.iter()) {
            *q += d;
        }
        previous_delta = delta_norm;
        if delta_norm < tolerance {
            converged = true;
            break;
        }
    }
    // No evaluation at the accepted state: its q̇, q̈ are the trapezoidal ones.
    trapezoidal_rates(&mut work, dt);
    for (v, quantity) in [
        (&*work.q, NonFiniteQuantity::Position),
        (&*work.qd, NonFiniteQuantity::Rate),
        (&*work.qdd, NonFiniteQuantity::Acceleration),
    ] {
        if let Some(column) = v.iter().position(|x| !x.is_finite()) {
            return Err(SolveFailure::NonFinite {
                quantity,
                column,
                t: t1,
                iteration: iterations,
            });
        }
    }
    Ok(StepReport {
        iterations,
        converged,
        residual_norm,
        delta_norm,
        substeps: 1,
    })
}

/// One step of `settings.dt` with step recovery (DESIGN §5): the trapezoidal step
/// ([`trapezoidal_step`]); when it fails — Newton not converged within `max_iterations`, a
/// singular tangent, a runaway or non-finite correction — the step is solved again as 2, 4,
/// … `2^max_halvings` equal substeps, each a trapezoidal step of `dt/2^h` from the previous
/// one's accepted state, until every substep of one level converges. The system's inputs are
/// held at the step's (sampled at `t + dt`) for every substep: a step stays a function of the
/// committed state and this step's inputs only (no input history to keep or restore), the
/// zero-order hold of the newest sample a HiL rig's I/O gives. Deterministic: the same state
/// and inputs take the same path.
///
/// A step the halvings do not recover ends as it did without recovery: the full step's error
/// (the caller's state unchanged), or the full step's unconverged result (`converged: false`,
/// solved again from the same state: bit for bit the first attempt). The report's
/// `iterations` are those of the accepted solve(s) (summed over the substeps), its norms the
/// last substep's, `substeps` how many there were.
///
/// [`NewtonSystem::begin_step`] precedes every solve, [`NewtonSystem::accept_step`] follows
/// every accepted one (the last included), [`NewtonSystem::restore_step`] follows a level of
/// substeps that failed. The C twin is `vdyn_step` in `c/vdyn_step.c`.
pub fn recovering_step<S: NewtonSystem + ?Sized>(
    system: &mut S,
    settings: NewtonSettings,
    t: f64,
    q_n: &[f64],
    qd_n: &[f64],
    qdd_n: &[f64],
    mut work: NewtonBuffers<'_>,
) -> Result<StepReport, SolverError> {
    system.begin_step(settings.dt);
    // the full step's failure stays typed (not formatted) until the step fails
    let full = solve(system, settings, t, q_n, qd_n, qdd_n, work.reborrow());
    let done = match &full {
        Ok(report) => report.converged || settings.max_halvings == 0,
        Err(SolveFailure::System(SolverError::Dimension { .. })) => true,
        Err(_) => settings.max_halvings == 0,
    };
    if done {
        return match full {
            Ok(report) => {
                system.accept_step();
                Ok(report)
            }
            Err(failure) => Err(failure.render(system)),
        };
    }
    let nq = q_n.len();
    for (what, n) in [
        ("substep", work.substep_q.len()),
        ("substep", work.substep_qd.len()),
        ("substep", work.substep_qdd.len()),
    ] {
        if n != nq {
            return Err(SolverError::Dimension {
                what,
                expected: nq,
                found: n,
            });
        }
    }
    for halvings in 1..=settings.max_halvings.min(MAX_HALVINGS_LIMIT) {
        if let Some(report) = substeps(system, settings, halvings, t, q_n, qd_n, qdd_n, &mut work) {
            return Ok(report);
        }
        system.restore_step();
    }
    // Not recovered: what the step did without recovery.
    if let Err(failure) = full {
        return Err(failure.render(system));
    }
    system.begin_step(settings.dt);
    let report = trapezoidal_step(system, settings, t, q_n, qd_n, qdd_n, work.reborrow())?;
    system.accept_step();
    Ok(report)
}

/// The step of `settings.dt` as `2^halvings` substeps (see [`recovering_step`]); `None` when
/// one of them fails (the caller's state and `q_n` untouched, the system's committed internal
/// states advanced by the accepted substeps: the caller restores them).
#[allow(clippy::too_many_arguments)]
fn substeps<S: NewtonSystem + ?Sized>(
    system: &mut S,
    settings: NewtonSettings,
    halvings: usize,
    t: f64,
    q_n: &[f64],
    qd_n: &[f64],
    qdd_n: &[f64],
    work: &mut NewtonBuffers<'_>,
) -> Option<StepReport> {
    let count = 1_usize << halvings;
    // dt / 2^h is exact in binary floating point.
    let h = settings.dt / count as f64;
    let sub = NewtonSettings { dt: h, ..settings };
    work.substep_q.copy_from_slice(q_n);
    work.substep_qd.copy_from_slice(qd_n);
    work.substep_qdd.copy_from_slice(qdd_n);
    let mut iterations = 0;
    let mut last = None;
    for k in 0..count {
        let NewtonBuffers {
            q,
            qd,
            qdd,
            qd_star,
            qdd_star,
            residual,
            rhs,
            delta,
            substep_q,
            substep_qd,
            substep_qdd,
        } = &mut *work;
        system.begin_step(h);
        let one = NewtonBuffers {
            q,
            qd,
            qdd,
            qd_star,
            qdd_star,
            residual,
            rhs,
            delta,
            substep_q: &mut [],
            substep_qd: &mut [],
            substep_qdd: &mut [],
        };
        let t_k = t + k as f64 * h;
        // a failed substep's typed failure is dropped unrendered: nothing allocated
        match solve(system, sub, t_k, substep_q, substep_qd, substep_qdd, one) {
            Ok(report) if report.converged => {
                system.accept_step();
                iterations += report.iterations;
                last = Some(report);
                substep_q.copy_from_slice(q);
                substep_qd.copy_from_slice(qd);
                substep_qdd.copy_from_slice(qdd);
            }
            _ => return None,
        }
    }
    last.map(|report| StepReport {
        iterations,
        substeps: count,
        ..report
    })
}
