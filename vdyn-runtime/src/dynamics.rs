//! The model trait (DESIGN §5): what every simulated model offers, the generic solver over a
//! `Model` (`vdyn_formulation::GenericSimulation`) and every generated model
//! (`vdyn-generated`'s `Simulation`) alike, so drivers, maneuvers and tests run either.

use crate::error::SolverError;
use crate::sample::InputSample;
use crate::step_driver::StepReport;
use crate::tyre_force::RelaxationState;

pub trait Dynamics {
    /// Number of generalised coordinates.
    fn nq(&self) -> usize;
    /// Number of inputs a step takes.
    fn ni(&self) -> usize;
    /// Time of the current state.
    fn time(&self) -> f64;
    fn q(&self) -> &[f64];
    fn qd(&self) -> &[f64];
    fn qdd(&self) -> &[f64];
    /// One trapezoidal step with the inputs sampled at `t + dt`; on error the state is
    /// unchanged.
    fn step(&mut self, inputs: &[InputSample]) -> Result<StepReport, SolverError>;
    /// Table evaluations outside their range so far, all tables (DESIGN §3: count, report).
    fn table_clamps(&self) -> u64;
    /// Per table, named by its element (macro-joint, force or signal; model order: joints,
    /// forces, signals), the evaluations outside its range so far. For reports, not the step.
    fn table_range_exits(&self) -> Vec<(String, u64)>;
    /// Per table that was left, by element, the variable and the values it reached outside
    /// the range (`Table::excursions`), for the `table_range` lint. For reports, not the step;
    /// a solver that does not record them returns none.
    fn table_excursions(&self) -> Vec<crate::table::TableExcursion> {
        Vec::new()
    }
    /// Evaluates `M`, `Q`, `K`, `C` (and the tyre outputs) at the current state with `inputs`
    /// sampled at [`Dynamics::time`]. A step does not leave its matrices at the accepted state
    /// (COMMON decided interface 1): call this before [`Dynamics::matrices`] when they are
    /// needed there.
    fn evaluate(&mut self, inputs: &[InputSample]) -> Result<(), SolverError>;
    /// `M`, `K`, `C` (row-major, nq × nq) and `Q` of the last evaluation into caller buffers.
    /// After [`Dynamics::step`] that is the last Newton iterate (one correction, below the
    /// tolerance, before the accepted state); after [`Dynamics::evaluate`] the current state.
    fn matrices(
        &self,
        mass: &mut [f64],
        forces: &mut [f64],
        stiffness: &mut [f64],
        damping: &mut [f64],
    ) -> Result<(), SolverError>;
    /// The committed slip-relaxation states of tyre element `tyre` (an index into
    /// `Data::tyres`) at the current state, for whoever evaluates the reference model there
    /// (the maneuver outputs). `None`: the element has none (generated models keep them in
    /// their `State::relaxation`, by the same tyre index).
    fn relaxation_state(&self, _tyre: usize) -> Option<RelaxationState> {
        None
    }
}

/// Checks the lengths of the buffers of [`Dynamics::matrices`].
pub fn check_matrix_buffers(
    nq: usize,
    mass: &[f64],
    forces: &[f64],
    stiffness: &[f64],
    damping: &[f64],
) -> Result<(), SolverError> {
    for (what, len, expected) in [
        ("mass buffer", mass.len(), nq * nq),
        ("forces buffer", forces.len(), nq),
        ("stiffness buffer", stiffness.len(), nq * nq),
        ("damping buffer", damping.len(), nq * nq),
    ] {
        if len != expected {
            return Err(SolverError::Dimension {
                what,
                expected,
                found: len,
            });
        }
    }
    Ok(())
}

/// A generated module's `M`, `K`, `C` (`from`, in that order) and `Q` into the row-major
/// buffers of [`Dynamics::matrices`], their lengths checked.
pub fn copy_matrices<const N: usize>(
    from: [&[[f64; N]; N]; 3],
    forces_from: &[f64; N],
    mass: &mut [f64],
    forces: &mut [f64],
    stiffness: &mut [f64],
    damping: &mut [f64],
) -> Result<(), SolverError> {
    check_matrix_buffers(N, mass, forces, stiffness, damping)?;
    forces.copy_from_slice(forces_from);
    for (to, from) in [mass, stiffness, damping].into_iter().zip(from) {
        for (row, from) in to.chunks_exact_mut(N.max(1)).zip(from) {
            row.copy_from_slice(from);
        }
    }
    Ok(())
}

/// The inputs of [`Dynamics::step`] as a generated module's fixed-size array.
pub fn fixed_inputs<const N: usize>(
    inputs: &[InputSample],
) -> Result<&[InputSample; N], SolverError> {
    inputs.try_into().map_err(|_| SolverError::Dimension {
        what: "inputs",
        expected: N,
        found: inputs.len(),
    })
}
