//! Time integration (DESIGN §3, seed eqs. 9–16): the implicit trapezoidal rule with a fixed step
//! and Newton–Raphson on the tangent `T = M + dt/2 C + dt²/4 K`; and `settle`, the static
//! equilibrium search.

use nalgebra::DVector;

use crate::data::{Data, NewtonWork};
use crate::error::SolverError;
use crate::evaluate::evaluate;
use crate::linear_solve::{lu_factor, lu_solve};
use crate::model::Model;
use crate::signal::InputSample;

/// The integrator state at time `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub t: f64,
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
}

impl State {
    /// The state at `t, q, q̇` with `q̈₀` from `M q̈ = Q` (DESIGN §3).
    pub fn initial(
        model: &Model,
        data: &mut Data,
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<State, SolverError> {
        evaluate(model, data, t, q, qd, inputs)?;
        let work = &mut data.newton;
        work.tangent.copy_from(&data.mass);
        lu_factor(&mut work.tangent, &mut work.pivots).map_err(|k| SolverError::Diverged {
            t,
            iteration: 0,
            reason: format!(
                "the mass matrix is singular (no pivot in the column of `{}`)",
                model.coordinates[k].name
            ),
        })?;
        let mut qdd = data.forces.clone();
        lu_solve(&work.tangent, &work.pivots, &mut qdd);
        if let Some(k) = qdd.iter().position(|x| !x.is_finite()) {
            return Err(SolverError::NonFinite {
                what: format!("initial acceleration of `{}`", model.coordinates[k].name),
                t,
                iteration: None,
            });
        }
        Ok(State {
            t,
            q: DVector::from_column_slice(q),
            qd: DVector::from_column_slice(qd),
            qdd,
        })
    }
}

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
}

/// A Newton correction larger than this (m or rad) that also grew over the previous one by
/// [`DIVERGENCE_GROWTH`] means the iteration is running away.
const DIVERGENCE_ABSOLUTE: f64 = 1.0e3;
const DIVERGENCE_GROWTH: f64 = 10.0;
/// A Newton correction larger than this (m or rad) is a runaway whatever came before.
const DIVERGENCE_HUGE: f64 = 1.0e8;

fn inf_norm(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn at_iteration(e: SolverError, iteration: usize) -> SolverError {
    match e {
        SolverError::NonFinite { what, t, .. } => SolverError::NonFinite {
            what,
            t,
            iteration: Some(iteration),
        },
        other => other,
    }
}

/// `q̇ = 2/dt q + q̇*`, `q̈ = 4/dt² q + q̈*` (seed eqs. 9, 11) at the trial `work.q`.
fn trapezoidal_rates(work: &mut NewtonWork, dt: f64) {
    let n = work.q.len();
    for i in 0..n {
        work.qd[i] = 2.0 / dt * work.q[i] + work.qd_star[i];
        work.qdd[i] = 4.0 / (dt * dt) * work.q[i] + work.qdd_star[i];
    }
}

/// `f = dt²/4 (M q̈ − Q)` (seed eq. 15) into `work.residual`; returns `‖f‖∞`.
fn residual(data: &Data, work: &mut NewtonWork, dt: f64) -> f64 {
    let h = dt * dt / 4.0;
    work.residual.gemv(h, &data.mass, &work.qdd, 0.0);
    work.residual.axpy(-h, &data.forces, 1.0);
    inf_norm(&work.residual)
}

/// Advances `state` by one step `model.integrator.dt` with the inputs sampled at `t + dt`.
/// On error `state` is unchanged (never a NaN state); `data` then holds the failed iterate.
/// Not converging within `max_iterations` is reported, not an error (a real-time bound).
///
/// Per iteration: evaluate at `q_k`, residual, tangent solve, `q_{k+1} = q_k + Δq`, stop when
/// `‖Δq‖∞ < tol`. There is no evaluation at the accepted `q_{n+1}` (COMMON decided interface
/// 1): after a step `data` (M, Q, K, C, body states, tyre outputs) holds the evaluation at the
/// last iterate `q_k`, one correction (smaller than the tolerance when converged) before the
/// accepted state. Whoever needs them at the accepted state calls
/// [`evaluate`](crate::evaluate()) there (the maneuver outputs do).
pub fn step(
    model: &Model,
    data: &mut Data,
    state: &mut State,
    inputs: &[InputSample],
) -> Result<StepReport, SolverError> {
    // The Newton workspace lives in `data`; take it out so `evaluate` can borrow `data`.
    let mut work = std::mem::take(&mut data.newton);
    data.step_dt = Some(model.integrator.dt);
    let result = step_with(model, data, &mut work, state, inputs);
    data.step_dt = None;
    data.newton = work;
    if result.is_ok() {
        // Slip relaxation states are committed from the last evaluated iterate `q_k` (the
        // accepted `q_{n+1}` differs from it by the last correction, below the Newton
        // tolerance when converged): the linear trapezoidal update of the states was solved
        // at `q_k`, so `(q_k, u, v)` satisfy the augmented trapezoidal rule to the tolerance.
        for slot in &mut data.tyres {
            if let Some(r) = slot.relaxation.as_mut() {
                r.commit();
            }
        }
    }
    result
}

fn step_with(
    model: &Model,
    data: &mut Data,
    work: &mut NewtonWork,
    state: &mut State,
    inputs: &[InputSample],
) -> Result<StepReport, SolverError> {
    let settings = model.integrator;
    let dt = settings.dt;
    let t1 = state.t + dt;
    let nq = model.nq();
    if state.q.len() != nq || state.qd.len() != nq || state.qdd.len() != nq {
        return Err(SolverError::Dimension {
            what: "state",
            expected: nq,
            found: state.q.len(),
        });
    }
    for i in 0..nq {
        let (q, qd, qdd) = (state.q[i], state.qd[i], state.qdd[i]);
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
    while iterations < settings.max_iterations {
        trapezoidal_rates(work, dt);
        evaluate(
            model,
            data,
            t1,
            work.q.as_slice(),
            work.qd.as_slice(),
            inputs,
        )
        .map_err(|e| at_iteration(e, iterations))?;
        residual_norm = residual(data, work, dt);
        // T = M + dt/2 C + dt²/4 K (seed eq. 16)
        work.tangent.copy_from(&data.mass);
        for ((t, c), k) in work
            .tangent
            .iter_mut()
            .zip(data.damping.iter())
            .zip(data.stiffness.iter())
        {
            *t += dt / 2.0 * c + dt * dt / 4.0 * k;
        }
        lu_factor(&mut work.tangent, &mut work.pivots).map_err(|k| SolverError::Diverged {
            t: t1,
            iteration: iterations,
            reason: format!(
                "singular tangent (no pivot in the column of `{}`)",
                model.coordinates[k].name
            ),
        })?;
        work.delta.copy_from(&work.residual);
        work.delta.neg_mut();
        lu_solve(&work.tangent, &work.pivots, &mut work.delta);
        iterations += 1;
        if let Some(k) = work.delta.iter().position(|x| !x.is_finite()) {
            return Err(SolverError::NonFinite {
                what: format!("Newton correction of `{}`", model.coordinates[k].name),
                t: t1,
                iteration: Some(iterations),
            });
        }
        delta_norm = inf_norm(&work.delta);
        let grew = iterations > 1 && delta_norm > DIVERGENCE_GROWTH * previous_delta;
        if (delta_norm > DIVERGENCE_ABSOLUTE && grew) || delta_norm > DIVERGENCE_HUGE {
            return Err(SolverError::Diverged {
                t: t1,
                iteration: iterations,
                reason: if iterations == 1 {
                    format!("the first Newton correction is {delta_norm:.3e}")
                } else {
                    format!(
                        "the Newton correction grew to {delta_norm:.3e} (previous {previous_delta:.3e})"
                    )
                },
            });
        }
        work.q += &work.delta;
        previous_delta = delta_norm;
        if delta_norm < settings.tolerance {
            converged = true;
            break;
        }
    }
    // No evaluation at the accepted state (COMMON decided interface 1): `q̇`, `q̈` there are the
    // trapezoidal ones; `data` holds the last iterate's evaluation.
    trapezoidal_rates(work, dt);
    for (v, label) in [
        (&work.q, "position"),
        (&work.qd, "rate"),
        (&work.qdd, "acceleration"),
    ] {
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(SolverError::NonFinite {
                what: format!("{label} of `{}`", model.coordinates[k].name),
                t: t1,
                iteration: Some(iterations),
            });
        }
    }
    state.t = t1;
    state.q.copy_from(&work.q);
    state.qd.copy_from(&work.qd);
    state.qdd.copy_from(&work.qdd);
    Ok(StepReport {
        iterations,
        converged,
        residual_norm,
        delta_norm,
    })
}
