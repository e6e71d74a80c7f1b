//! A rounding-level perturbation of the generic solver, for the rounding floor of a
//! trajectory comparison (tests/maneuvers_generated.rs, tests/maneuvers.rs).

use vdyn_formulation::{Dynamics, GenericSimulation, InputSample, SolverError, StepReport};

/// The generic solver with every input value scaled by `1 + ε` at each step: a
/// rounding-level difference injected at every step.
pub struct Perturbed {
    inner: GenericSimulation,
    inputs: Vec<InputSample>,
}

impl Perturbed {
    pub fn new(inner: GenericSimulation) -> Perturbed {
        Perturbed {
            inner,
            inputs: Vec::new(),
        }
    }
}

impl Dynamics for Perturbed {
    fn nq(&self) -> usize {
        self.inner.nq()
    }
    fn ni(&self) -> usize {
        self.inner.ni()
    }
    fn time(&self) -> f64 {
        self.inner.time()
    }
    fn q(&self) -> &[f64] {
        self.inner.q()
    }
    fn qd(&self) -> &[f64] {
        self.inner.qd()
    }
    fn qdd(&self) -> &[f64] {
        self.inner.qdd()
    }
    fn step(&mut self, inputs: &[InputSample]) -> Result<StepReport, SolverError> {
        self.inputs.clear();
        self.inputs.extend(inputs.iter().map(|s| InputSample {
            value: s.value * (1.0 + f64::EPSILON),
            ..*s
        }));
        self.inner.step(&self.inputs)
    }
    fn table_clamps(&self) -> u64 {
        self.inner.table_clamps()
    }

    fn table_range_exits(&self) -> Vec<(String, u64)> {
        self.inner.table_range_exits()
    }
    fn evaluate(&mut self, inputs: &[InputSample]) -> Result<(), SolverError> {
        self.inner.evaluate(inputs)
    }
    fn matrices(
        &self,
        mass: &mut [f64],
        forces: &mut [f64],
        stiffness: &mut [f64],
        damping: &mut [f64],
    ) -> Result<(), SolverError> {
        self.inner.matrices(mass, forces, stiffness, damping)
    }
}
