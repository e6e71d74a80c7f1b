//! The generic solver as a [`Dynamics`] (DESIGN §5). The trait and the buffer helpers are the
//! runtime's (`vdyn_runtime::dynamics`), re-exported here so both are named through one path.

pub use vdyn_runtime::dynamics::*;

use crate::data::Data;
use crate::error::SolverError;
use crate::integrator::{body_error, check_body, step, State, StepReport};
use crate::model::Model;
use crate::signal::InputSample;
use crate::tyre_force::RelaxationState;

/// The generic (reference) solver as a [`Dynamics`]: model, workspace and state.
#[derive(Debug, Clone)]
pub struct GenericSimulation {
    pub model: Model,
    pub data: Data,
    pub state: State,
}

impl GenericSimulation {
    /// The model at `t, q, q̇` with `q̈₀` from `M q̈ = Q`. Refuses bodies whose mass or inertia
    /// is not a rigid body's ([`SolverError::InvalidParameter`]), non-finite inputs and states.
    pub fn new(
        model: Model,
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<GenericSimulation, SolverError> {
        body_error(&model)?;
        let mut data = Data::new(&model)?;
        let state = State::initial(&model, &mut data, t, q, qd, inputs)?;
        Ok(GenericSimulation { model, data, state })
    }

    /// Sets body `body`'s mass (kg) and inertia about its COM (body axes, kg m²), refusing
    /// numbers that are not a rigid body's ([`crate::physical::body_defect`]: mass not
    /// positive, inertia not symmetric, not positive definite or breaking the triangle
    /// inequality) with [`SolverError::InvalidParameter`]; the body is then left as it was.
    /// The state is kept (as `Simulation::set_parameters` of a generated module). A body
    /// changed through the public `model` instead is checked at the next step.
    pub fn set_body(
        &mut self,
        body: usize,
        mass: f64,
        inertia: nalgebra::Matrix3<f64>,
    ) -> Result<(), SolverError> {
        let Some(b) = self.model.bodies.get(body) else {
            return Err(SolverError::Dimension {
                what: "body index",
                expected: self.model.bodies.len(),
                found: body,
            });
        };
        let trial = crate::model::Body {
            name: b.name.clone(),
            mass,
            com: b.com,
            inertia,
        };
        check_body(body, &trial, crate::physical::body_defect)?;
        self.model.bodies[body] = trial;
        Ok(())
    }
}

impl Dynamics for GenericSimulation {
    fn nq(&self) -> usize {
        self.model.nq()
    }

    fn ni(&self) -> usize {
        self.model.inputs.len()
    }

    fn time(&self) -> f64 {
        self.state.t
    }

    fn q(&self) -> &[f64] {
        self.state.q.as_slice()
    }

    fn qd(&self) -> &[f64] {
        self.state.qd.as_slice()
    }

    fn qdd(&self) -> &[f64] {
        self.state.qdd.as_slice()
    }

    fn step(&mut self, inputs: &[InputSample]) -> Result<StepReport, SolverError> {
        step(&self.model, &mut self.data, &mut self.state, inputs)
    }

    fn table_clamps(&self) -> u64 {
        self.data.table_clamps
    }

    fn table_range_exits(&self) -> Vec<(String, u64)> {
        let mut exits = Vec::new();
        self.model
            .for_each_table(|name, table| exits.push((name.to_string(), table.range_exits())));
        exits
    }

    fn table_excursions(&self) -> Vec<crate::table::TableExcursion> {
        let mut out = Vec::new();
        self.model
            .for_each_table(|name, table| out.extend(table.excursions(name)));
        out
    }

    fn evaluate(&mut self, inputs: &[InputSample]) -> Result<(), SolverError> {
        crate::evaluate::evaluate(
            &self.model,
            &mut self.data,
            self.state.t,
            self.state.q.as_slice(),
            self.state.qd.as_slice(),
            inputs,
        )
    }

    fn matrices(
        &self,
        mass: &mut [f64],
        forces: &mut [f64],
        stiffness: &mut [f64],
        damping: &mut [f64],
    ) -> Result<(), SolverError> {
        let nq = self.nq();
        check_matrix_buffers(nq, mass, forces, stiffness, damping)?;
        for r in 0..nq {
            forces[r] = self.data.forces[r];
            for c in 0..nq {
                mass[r * nq + c] = self.data.mass[(r, c)];
                stiffness[r * nq + c] = self.data.stiffness[(r, c)];
                damping[r * nq + c] = self.data.damping[(r, c)];
            }
        }
        Ok(())
    }

    fn relaxation_state(&self, tyre: usize) -> Option<RelaxationState> {
        self.data.tyres.get(tyre)?.relaxation
    }
}
