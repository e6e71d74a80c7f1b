//! Time integration of the generic solver (DESIGN §3, seed eqs. 9–16): the implicit trapezoidal
//! rule with a fixed step and Newton–Raphson on the tangent `T = M + dt/2 C + dt²/4 K`, by the
//! one step driver every model shares, with its step recovery
//! ([`crate::step_driver::recovering_step`]), over the dense evaluation and an LU of the tangent.

use nalgebra::{DMatrix, DVector, DVectorView, DVectorViewMut};

use crate::data::{Data, NewtonWork};
use crate::error::{Name, NonFiniteQuantity, SolverError};
use crate::evaluate::{evaluate, input_error};
use crate::linear_solve::{lu_factor, lu_solve, lu_solve_slice};
use crate::model::Model;
use crate::physical::{definiteness_defect, BodyDefect};
use crate::signal::InputSample;
pub use crate::step_driver::StepReport;
use crate::step_driver::{
    recovering_step, NewtonBuffers, NewtonSettings, NewtonSystem, SolveFailure,
};

/// The integrator state at time `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub t: f64,
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
}

/// `q̈` from `M q̈ = Q` at the last evaluation (DESIGN §3): the initial acceleration of a run
/// and the accelerations of the output channels. `qdd` holds `Q` on entry; `factors` and
/// `pivots` are the LU workspace. `quantity` names it in a non-finite error.
pub fn accelerations(
    model: &Model,
    mass: &DMatrix<f64>,
    factors: &mut DMatrix<f64>,
    pivots: &mut [usize],
    t: f64,
    quantity: NonFiniteQuantity,
    qdd: &mut DVector<f64>,
) -> Result<(), SolverError> {
    factors.copy_from(mass);
    lu_factor(factors, pivots).map_err(|k| SolverError::Diverged {
        t,
        iteration: 0,
        reason: format!(
            "the mass matrix is singular (no pivot in the column of `{}`)",
            model.coordinates[k].name
        ),
        residual_norm: None,
        coordinate: Some(model.coordinates[k].name.clone()),
    })?;
    lu_solve(factors, pivots, qdd);
    if let Some(k) = qdd.iter().position(|x| !x.is_finite()) {
        return Err(SolverError::NonFinite {
            quantity,
            coordinate: Some(Name::Owned(model.coordinates[k].name.clone())),
            element: None,
            t,
            iteration: None,
        });
    }
    Ok(())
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
        let mut qdd = data.forces.clone();
        let work = &mut data.newton;
        accelerations(
            model,
            &data.mass,
            &mut work.tangent,
            &mut work.pivots,
            t,
            NonFiniteQuantity::InitialAcceleration,
            &mut qdd,
        )?;
        Ok(State {
            t,
            q: DVector::from_column_slice(q),
            qd: DVector::from_column_slice(qd),
            qdd,
        })
    }
}

fn at_iteration(e: SolverError, iteration: usize) -> SolverError {
    match e {
        SolverError::NonFinite {
            quantity,
            coordinate,
            element,
            t,
            ..
        } => SolverError::NonFinite {
            quantity,
            coordinate,
            element,
            t,
            iteration: Some(iteration),
        },
        other => other,
    }
}

/// The first body of `model` whose mass is not positive or whose inertia is not a rigid
/// body's ([`crate::physical::body_defect`]): the model file's numbers passed the reader's
/// checks, these are for numbers set later through the API (`model.bodies` is public;
/// [`crate::dynamics::GenericSimulation::set_body`]).
pub fn body_error(model: &Model) -> Result<(), SolverError> {
    for (index, body) in model.bodies.iter().enumerate() {
        check_body(index, body, definiteness_defect)?;
    }
    Ok(())
}

/// Body `index` of a model checked by `defect` ([`crate::physical::body_defect`] for a
/// setter, [`definiteness_defect`] for a step).
pub fn check_body(
    index: usize,
    body: &crate::model::Body,
    defect: fn(f64, &[f64; 9]) -> Option<BodyDefect>,
) -> Result<(), SolverError> {
    {
        let i = &body.inertia;
        let inertia = [
            i[(0, 0)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 0)],
            i[(1, 1)],
            i[(1, 2)],
            i[(2, 0)],
            i[(2, 1)],
            i[(2, 2)],
        ];
        if let Some(defect) = defect(body.mass, &inertia) {
            return Err(SolverError::InvalidParameter {
                index,
                name: Name::Owned(body.name.clone()),
                defect,
            });
        }
    }
    Ok(())
}

/// The generic solver as the step driver sees it: dense `M`, `K`, `C` from
/// [`evaluate`](crate::evaluate()), the tangent assembled densely and factorised by LU.
struct GenericNewton<'a> {
    model: &'a Model,
    data: &'a mut Data,
    inputs: &'a [InputSample],
    tangent: &'a mut DMatrix<f64>,
    pivots: &'a mut [usize],
    /// The committed slip-relaxation states at the start of the step (`Data::tyres` order).
    relaxation_start: &'a mut [Option<vdyn_runtime::tyre_force::RelaxationState>],
}

impl NewtonSystem for GenericNewton<'_> {
    fn evaluate(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        iteration: usize,
    ) -> Result<(), SolveFailure> {
        evaluate(self.model, self.data, t, q, qd, self.inputs)
            .map_err(|e| SolveFailure::System(at_iteration(e, iteration)))
    }

    /// `f = dt²/4 (M q̈ − Q)` (seed eq. 15), dense.
    fn residual(&self, dt: f64, qdd: &[f64], f: &mut [f64]) {
        let h = dt * dt / 4.0;
        let n = f.len();
        let qdd = DVectorView::from_slice(qdd, n);
        let mut f = DVectorViewMut::from_slice(f, n);
        f.gemv(h, &self.data.mass, &qdd, 0.0);
        f.axpy(-h, &self.data.forces, 1.0);
    }

    fn tangent_solve(&mut self, dt: f64, rhs: &[f64], delta: &mut [f64]) -> Result<(), usize> {
        // T = M + dt/2 C + dt²/4 K (seed eq. 16)
        self.tangent.copy_from(&self.data.mass);
        for ((t, c), k) in self
            .tangent
            .iter_mut()
            .zip(self.data.damping.iter())
            .zip(self.data.stiffness.iter())
        {
            *t += dt / 2.0 * c + dt * dt / 4.0 * k;
        }
        lu_factor(self.tangent, self.pivots)?;
        delta.copy_from_slice(rhs);
        lu_solve_slice(self.tangent, self.pivots, delta);
        Ok(())
    }

    fn coordinate_label(&self, k: usize) -> String {
        self.model
            .coordinates
            .get(k)
            .map(|c| format!("`{}`", c.name))
            .unwrap_or_default()
    }

    fn coordinate(&self, k: usize) -> Name {
        Name::Owned(
            self.model
                .coordinates
                .get(k)
                .map(|c| c.name.clone())
                .unwrap_or_default(),
        )
    }

    fn begin_step(&mut self, dt: f64) {
        self.data.step_dt = Some(dt);
    }

    fn accept_step(&mut self) {
        // Slip relaxation states are committed from the last evaluated iterate `q_k` (the
        // accepted `q_{n+1}` differs from it by the last correction, below the Newton
        // tolerance when converged): the linear trapezoidal update of the states was solved
        // at `q_k`, so `(q_k, u, v)` satisfy the augmented trapezoidal rule to the tolerance.
        for slot in &mut self.data.tyres {
            if let Some(r) = slot.relaxation.as_mut() {
                r.commit();
            }
        }
    }

    fn restore_step(&mut self) {
        for (slot, start) in self.data.tyres.iter_mut().zip(self.relaxation_start.iter()) {
            slot.relaxation = *start;
        }
    }
}

/// Advances `state` by one step `model.integrator.dt` with the inputs sampled at `t + dt`,
/// recovered by substeps when it fails (`integrator.max_halvings`, DESIGN §5).
/// Refused before anything is evaluated: a non-finite input ([`SolverError::NonFiniteInput`]),
/// a non-finite entry of `state` ([`SolverError::NonFinite`], no iteration) and a body whose
/// mass or inertia is not physical ([`SolverError::InvalidParameter`]).
/// On error `state` and the committed relaxation states are unchanged (never a NaN state);
/// `data` then holds the failed iterate. Not converging within `max_iterations`, also after
/// the halvings, is reported, not an error (a real-time bound).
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
    let result = step_with(model, data, &mut work, state, inputs);
    data.step_dt = None;
    if result.is_err() {
        // the committed relaxation states of the step's start (accepted substeps of a failed
        // recovery may have advanced them)
        for (slot, start) in data.tyres.iter_mut().zip(work.relaxation_start.iter()) {
            slot.relaxation = *start;
        }
    }
    data.newton = work;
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
    let nq = model.nq();
    if state.q.len() != nq || state.qd.len() != nq || state.qdd.len() != nq {
        return Err(SolverError::Dimension {
            what: "state",
            expected: nq,
            found: state.q.len(),
        });
    }
    input_error(model, inputs, state.t + settings.dt)?;
    for (v, quantity) in [
        (&state.q, NonFiniteQuantity::Position),
        (&state.qd, NonFiniteQuantity::Rate),
        (&state.qdd, NonFiniteQuantity::Acceleration),
    ] {
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(SolverError::NonFinite {
                quantity,
                coordinate: Some(Name::Owned(model.coordinates[k].name.clone())),
                element: None,
                t: state.t,
                iteration: None,
            });
        }
    }
    body_error(model)?;
    let NewtonWork {
        tangent,
        pivots,
        residual,
        rhs,
        delta,
        q,
        qd,
        qdd,
        qd_star,
        qdd_star,
        substep_q,
        substep_qd,
        substep_qdd,
        relaxation_start,
    } = work;
    // no allocation: `relaxation_start` has one entry per tyre (`Data::new`)
    for (start, slot) in relaxation_start.iter_mut().zip(data.tyres.iter()) {
        *start = slot.relaxation;
    }
    let mut system = GenericNewton {
        model,
        data,
        inputs,
        tangent,
        pivots,
        relaxation_start,
    };
    let report = recovering_step(
        &mut system,
        NewtonSettings {
            dt: settings.dt,
            max_iterations: settings.max_iterations,
            tolerance: settings.tolerance,
            max_halvings: settings.max_halvings,
        },
        state.t,
        state.q.as_slice(),
        state.qd.as_slice(),
        state.qdd.as_slice(),
        NewtonBuffers {
            q: q.as_mut_slice(),
            qd: qd.as_mut_slice(),
            qdd: qdd.as_mut_slice(),
            qd_star: qd_star.as_mut_slice(),
            qdd_star: qdd_star.as_mut_slice(),
            residual: residual.as_mut_slice(),
            rhs: rhs.as_mut_slice(),
            delta: delta.as_mut_slice(),
            substep_q: substep_q.as_mut_slice(),
            substep_qd: substep_qd.as_mut_slice(),
            substep_qdd: substep_qdd.as_mut_slice(),
        },
    );
    // A table asked to stop outside its range stops the step, whatever Newton did.
    if let Some(error) = model.table_range_error(state.t + settings.dt) {
        return Err(error);
    }
    let report = report?;
    state.t += settings.dt;
    state.q.copy_from(q);
    state.qd.copy_from(qd);
    state.qdd.copy_from(qdd);
    Ok(report)
}
