//! The simulation around a generated module's kernels, written once for every model (DESIGN
//! §5): settings, state, [`Simulation::new`] (`q̈₀` from `M q̈ = Q`), the trapezoidal step (the
//! one Newton driver with step recovery, [`recovering_step`], over the kernels as a [`NewtonSystem`]) and
//! [`Dynamics`]. A generated module implements [`CompiledModel`] and [`CompiledKernels`] (and
//! [`CompiledRoad`] when it has a road) for its marker type `Model` in a few lines that forward
//! to its kernels, and names the types here by aliases:
//!
//! ```text
//! pub type Settings = vdyn_runtime::compiled::Settings<Model>;
//! pub type State = vdyn_runtime::compiled::State<NQ, NR>;
//! pub type Simulation = vdyn_runtime::compiled::Simulation<Model, NQ, NI, NR>;
//! ```
//!
//! so that `truck::Simulation::new(truck::Parameters::default(), truck::Settings::default(),
//! t, q, qd, &inputs)` and `sim.state.q` read as if the module had written them.
//!
//! The sizes (`NQ` coordinates, `NI` inputs, `NR` slip-relaxation states) are const generic
//! parameters rather than associated constants because stable Rust cannot write
//! `[f64; M::NQ]`; what needs no size (the parameters, the model file's integrator settings) is
//! in [`CompiledModel`], so that `Settings::default()` can be the model file's.
//!
//! No allocation and no panics on the step path (fixed-size arrays on the stack; messages are
//! formatted only on the error path). On error the state is unchanged.

use std::fmt::Debug;
use std::marker::PhantomData;

use crate::dynamics::{copy_matrices, fixed_inputs, Dynamics};
use crate::error::{Name, NonFiniteQuantity, SolverError};
use crate::physical::{first_body_defect, first_non_finite_input};
use crate::road::RoadSurface;
use crate::sample::InputSample;
use crate::step_driver::{
    recovering_step, residual_over_pattern, NewtonBuffers, NewtonSettings, NewtonSystem,
    SolveFailure, StepReport, NEWTON_BUFFERS,
};
use crate::table::Table;
use crate::tyre_force::RelaxationState;

/// What of a generated model needs no state size: its parameters, their parameter-only values
/// and the model file's integrator settings.
pub trait CompiledModel {
    /// The model's numbers (the module's `Parameters`; `Default`: the model file's).
    type Parameters: Debug + Clone;
    /// The parameter-only values of `evaluate` (the module's `Precomputed`).
    type Precomputed: Debug + Clone;
    /// Time step of the model file (s).
    const DT: f64;
    /// Newton iteration bound of the model file.
    const MAX_ITERATIONS: usize;
    /// Newton tolerance on `‖Δq‖∞` of the model file.
    const TOLERANCE: f64;
    /// Step recovery: halvings of a failed step of the model file (DESIGN §5).
    const MAX_HALVINGS: usize;
    /// The model file's body names, body order (errors name a body by them).
    const BODY_NAMES: &'static [&'static str] = &[];
    /// The model file's input names, input order (errors name an input by them).
    const INPUT_NAMES: &'static [&'static str] = &[];
    /// `precompute(parameters)` into a new value.
    fn precomputed(parameters: &Self::Parameters) -> Self::Precomputed;
    /// The bodies' masses (kg) and inertias about their COMs (row-major, kg m²) in
    /// `parameters`, body order: what [`Simulation::new`] and [`Simulation::set_parameters`]
    /// check ([`crate::physical::body_defect`]). None by default.
    fn bodies(_parameters: &Self::Parameters) -> (&[f64], &[[f64; 9]]) {
        (&[], &[])
    }
    /// Evaluations of the parameters' tables that clamped their arguments so far (DESIGN §3:
    /// clamp, count, report); 0 without tables.
    fn table_clamps(_parameters: &Self::Parameters) -> u64 {
        0
    }
    /// Visits every table of the parameters with the name of its element (model order:
    /// macro-joints, forces, signals); nothing without tables.
    fn for_each_table(
        _parameters: &Self::Parameters,
        _visit: &mut dyn FnMut(&'static str, &Table),
    ) {
    }
}

/// The error of the first table with `extrapolate: error` that was evaluated outside its
/// range (DESIGN §3), if any.
fn table_range_error<M: CompiledModel>(parameters: &M::Parameters, t: f64) -> Option<SolverError> {
    let mut error = None;
    M::for_each_table(parameters, &mut |name, table| {
        if error.is_none() {
            error = table.range_error(name, t);
        }
    });
    error
}

/// The error of the first body of `parameters` whose mass or inertia is not a rigid body's.
fn parameter_error<M: CompiledModel>(parameters: &M::Parameters) -> Result<(), SolverError> {
    let (masses, inertias) = M::bodies(parameters);
    match first_body_defect(masses, inertias) {
        None => Ok(()),
        Some((index, defect)) => Err(SolverError::InvalidParameter {
            index,
            name: Name::Borrowed(M::BODY_NAMES.get(index).copied().unwrap_or("?")),
            defect,
        }),
    }
}

/// The error of the first non-finite input of a step to `t` (no allocation: the names are
/// the module's `&'static str`).
fn input_error<M: CompiledModel>(inputs: &[InputSample], t: f64) -> Result<(), SolverError> {
    match first_non_finite_input(inputs) {
        None => Ok(()),
        Some(index) => {
            let s = inputs.get(index).copied().unwrap_or_default();
            Err(SolverError::NonFiniteInput {
                index,
                name: Name::Borrowed(M::INPUT_NAMES.get(index).copied().unwrap_or("?")),
                value: s.value,
                rate: s.rate,
                accel: s.accel,
                t,
            })
        }
    }
}

/// A generated model's kernels over `NQ` coordinates, `NI` inputs and `NR` slip-relaxation
/// states (tyres that have them).
pub trait CompiledKernels<const NQ: usize, const NI: usize, const NR: usize>:
    CompiledModel
{
    /// The names of the module's `coordinate` constants by index (for error messages).
    const COORDINATE_NAMES: [&'static str; NQ];
    /// Structural non-zeros of `M` (row, column), both triangles.
    const MASS_PATTERN: &'static [(usize, usize)];
    /// For each tyre element (the index of [`Dynamics::relaxation_state`]), where its states
    /// are in [`State::relaxation`] (`None`: steady-state slip).
    const TYRE_RELAXATION: &'static [Option<usize>] = &[];
    /// `M`, `Q`, `K`, `C` at `q, q̇` and the inputs into `out` (structural non-zeros only).
    /// Relaxed tyres advance their trial states in `relaxation` over `step_dt` inside a step
    /// (`Some`) and use them as they are outside one (`None`).
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        parameters: &Self::Parameters,
        precomputed: &Self::Precomputed,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        inputs: &[InputSample; NI],
        out: &mut Matrices<NQ>,
        relaxation: &mut [RelaxationState; NR],
        step_dt: Option<f64>,
    );
    /// Solves `T x = rhs`, `T = M + dt/2 C + dt²/4 K` (seed eq. 16) of `m`.
    fn tangent_solve(m: &Matrices<NQ>, dt: f64, rhs: &[f64; NQ], x: &mut [f64; NQ]);
}

/// A generated model whose parameters carry the road its tyres run on
/// ([`Simulation::set_road`]).
pub trait CompiledRoad: CompiledModel {
    /// The road of `parameters`.
    fn road(parameters: &mut Self::Parameters) -> &mut RoadSurface;
}

/// `M`, `Q`, `K`, `C` of one evaluation. Entries outside the structural pattern are never
/// written: they stay as `Default` made them, zero.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrices<const NQ: usize> {
    pub mass: [[f64; NQ]; NQ],
    pub forces: [f64; NQ],
    pub stiffness: [[f64; NQ]; NQ],
    pub damping: [[f64; NQ]; NQ],
}

// Not derived: `[T; N]: Default` stops at N = 32.
impl<const NQ: usize> Default for Matrices<NQ> {
    fn default() -> Self {
        Matrices {
            mass: [[0.0; NQ]; NQ],
            forces: [0.0; NQ],
            stiffness: [[0.0; NQ]; NQ],
            damping: [[0.0; NQ]; NQ],
        }
    }
}

/// Integrator settings (`Default`: the model file's, `M`'s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings<M> {
    /// Time step (s).
    pub dt: f64,
    /// Newton iteration bound (a real-time bound: running out is reported, not an error).
    pub max_iterations: usize,
    /// Stop when `‖Δq‖∞` falls below it (m or rad).
    pub tolerance: f64,
    /// Step recovery: how many times a failed step is retried with `dt` halved (0: never;
    /// [`recovering_step`]).
    pub max_halvings: usize,
    /// Whose model file `Default` reads.
    model: PhantomData<fn() -> M>,
}

impl<M: CompiledModel> Default for Settings<M> {
    fn default() -> Self {
        Settings {
            dt: M::DT,
            max_iterations: M::MAX_ITERATIONS,
            tolerance: M::TOLERANCE,
            max_halvings: M::MAX_HALVINGS,
            model: PhantomData,
        }
    }
}

impl<M: CompiledModel> Settings<M> {
    /// The settings of a model file (`vdyn sim` runs a checked-in module with the settings of
    /// the model it runs: they are numbers, not structure).
    pub fn from_model_file(
        dt: f64,
        max_iterations: usize,
        tolerance: f64,
        max_halvings: usize,
    ) -> Self {
        Settings {
            dt,
            max_iterations,
            tolerance,
            max_halvings,
            model: PhantomData,
        }
    }
}

/// The integrator settings of a model file, not tied to a module (the registry of
/// `vdyn-generated` takes them with a parameter set).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    pub dt: f64,
    pub max_iterations: usize,
    pub tolerance: f64,
    pub max_halvings: usize,
}

/// The integrator state at time `t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const NQ: usize, const NR: usize> {
    pub t: f64,
    pub q: [f64; NQ],
    pub qd: [f64; NQ],
    pub qdd: [f64; NQ],
    /// Committed slip-relaxation states of the relaxed tyres (`Plan` order; empty without).
    pub relaxation: [RelaxationState; NR],
}

/// A generated model ready to step: parameters, settings, state and workspace.
#[derive(Debug, Clone)]
pub struct Simulation<M: CompiledModel, const NQ: usize, const NI: usize, const NR: usize> {
    /// Private: `set_parameters` keeps `precomputed` in step with them.
    parameters: M::Parameters,
    /// `precompute(parameters)`.
    precomputed: M::Precomputed,
    pub settings: Settings<M>,
    pub state: State<NQ, NR>,
    /// The matrices of the last evaluation: after a step the last Newton iterate's (one
    /// correction before the accepted state), after `Dynamics::evaluate` the state's.
    pub matrices: Matrices<NQ>,
}

/// A non-finite `quantity` of coordinate `k`, named by its `coordinate::` constant (no
/// allocation).
fn non_finite<const NQ: usize>(
    names: [&'static str; NQ],
    quantity: NonFiniteQuantity,
    k: usize,
    t: f64,
    iteration: Option<usize>,
) -> SolverError {
    SolverError::NonFinite {
        quantity,
        coordinate: Some(Name::Borrowed(names.get(k).copied().unwrap_or("?"))),
        element: None,
        t,
        iteration,
    }
}

/// The first coordinate whose position, rate or acceleration in `state` is not finite.
fn state_error<const NQ: usize, const NR: usize>(
    names: [&'static str; NQ],
    state: &State<NQ, NR>,
) -> Result<(), SolverError> {
    for (v, quantity) in [
        (&state.q, NonFiniteQuantity::Position),
        (&state.qd, NonFiniteQuantity::Rate),
        (&state.qdd, NonFiniteQuantity::Acceleration),
    ] {
        if let Some(k) = first_non_finite(v) {
            return Err(non_finite(names, quantity, k, state.t, None));
        }
    }
    Ok(())
}

fn first_non_finite<const NQ: usize>(v: &[f64; NQ]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

impl<M, const NQ: usize, const NI: usize, const NR: usize> Simulation<M, NQ, NI, NR>
where
    M: CompiledKernels<NQ, NI, NR>,
{
    /// The state at `t, q, q̇` with `q̈₀` from `M q̈ = Q` (DESIGN §3); the relaxation states
    /// start undeflected. Refuses non-finite state entries or inputs and bodies whose mass or
    /// inertia is not physical ([`SolverError::InvalidParameter`]).
    pub fn new(
        parameters: M::Parameters,
        settings: Settings<M>,
        t: f64,
        q: [f64; NQ],
        qd: [f64; NQ],
        inputs: &[InputSample; NI],
    ) -> Result<Self, SolverError> {
        let names = M::COORDINATE_NAMES;
        for (v, quantity) in [
            (&q, NonFiniteQuantity::Position),
            (&qd, NonFiniteQuantity::Rate),
        ] {
            if let Some(k) = first_non_finite(v) {
                return Err(non_finite(names, quantity, k, t, None));
            }
        }
        parameter_error::<M>(&parameters)?;
        input_error::<M>(inputs, t)?;
        let precomputed = M::precomputed(&parameters);
        let mut matrices = Matrices::default();
        let mut relaxation = [RelaxationState::default(); NR];
        M::evaluate(
            &parameters,
            &precomputed,
            &q,
            &qd,
            inputs,
            &mut matrices,
            &mut relaxation,
            None,
        );
        let mut qdd = [0.0; NQ];
        M::tangent_solve(&matrices, 0.0, &matrices.forces, &mut qdd);
        if let Some(k) = first_non_finite(&qdd) {
            return Err(non_finite(
                names,
                NonFiniteQuantity::InitialAcceleration,
                k,
                t,
                None,
            ));
        }
        Ok(Simulation {
            parameters,
            precomputed,
            settings,
            state: State {
                t,
                q,
                qd,
                qdd,
                relaxation,
            },
            matrices,
        })
    }

    /// [`Simulation::new`] with the model file's parameters and settings from slices, boxed
    /// as a [`Dynamics`] (the registry of `vdyn-generated`: one line per model); a slice of
    /// the wrong length is a `Dimension` error.
    pub fn from_slices(
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<Box<dyn Dynamics>, SolverError>
    where
        M: 'static,
        M::Parameters: Default + 'static,
        M::Precomputed: 'static,
    {
        Self::from_slices_with(M::Parameters::default(), t, q, qd, inputs)
    }

    /// [`Simulation::from_slices`] with the given parameters (the registry's run on a road
    /// given at run time: the model file's parameters with another road).
    pub fn from_slices_with(
        parameters: M::Parameters,
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<Box<dyn Dynamics>, SolverError>
    where
        M: 'static,
        M::Parameters: 'static,
        M::Precomputed: 'static,
    {
        Self::from_slices_with_settings(parameters, Settings::default(), t, q, qd, inputs)
    }

    /// [`Simulation::from_slices_with`] with the given settings (a model file's numbers run
    /// on a module of the same structure: `vdyn sim`).
    pub fn from_slices_with_settings(
        parameters: M::Parameters,
        settings: Settings<M>,
        t: f64,
        q: &[f64],
        qd: &[f64],
        inputs: &[InputSample],
    ) -> Result<Box<dyn Dynamics>, SolverError>
    where
        M: 'static,
        M::Parameters: 'static,
        M::Precomputed: 'static,
    {
        let state = |what: &'static str, v: &[f64]| -> Result<[f64; NQ], SolverError> {
            v.try_into().map_err(|_| SolverError::Dimension {
                what,
                expected: NQ,
                found: v.len(),
            })
        };
        let simulation = Self::new(
            parameters,
            settings,
            t,
            state("q", q)?,
            state("qd", qd)?,
            fixed_inputs::<NI>(inputs)?,
        )?;
        Ok(Box::new(simulation))
    }

    /// The parameters the simulation runs with.
    pub fn parameters(&self) -> &M::Parameters {
        &self.parameters
    }

    /// Replaces the parameters (a sweep needs no regeneration) and recomputes their
    /// parameter-only values. The state is kept as it is (`q̈` included: build a new
    /// `Simulation` for a consistent initial acceleration). A body whose mass is not positive
    /// or whose inertia is not a rigid body's (not positive definite, or breaking the triangle
    /// inequality) is refused with [`SolverError::InvalidParameter`]: the parameters in use
    /// stay as they were.
    pub fn set_parameters(&mut self, parameters: M::Parameters) -> Result<(), SolverError> {
        parameter_error::<M>(&parameters)?;
        self.precomputed = M::precomputed(&parameters);
        self.parameters = parameters;
        Ok(())
    }

    /// One trapezoidal step of `settings.dt` with the inputs sampled at `t + dt` (seed eqs.
    /// 9–16), recovered by substeps when it fails ([`recovering_step`]). On error the state is
    /// unchanged. A non-finite input ([`SolverError::NonFiniteInput`]) or a non-finite entry
    /// of the state (set through the public `state`) is refused before anything is evaluated.
    pub fn step(&mut self, inputs: &[InputSample; NI]) -> Result<StepReport, SolverError> {
        let s = self.state;
        input_error::<M>(inputs, s.t + self.settings.dt)?;
        state_error(M::COORDINATE_NAMES, &s)?;
        let Settings {
            dt,
            max_iterations,
            tolerance,
            max_halvings,
            ..
        } = self.settings;
        let mut work = [[0.0; NQ]; NEWTON_BUFFERS];
        // trial states, advanced from the committed ones by every Newton iteration and
        // committed by every accepted (sub)step
        let mut relaxation = s.relaxation;
        let report = recovering_step(
            &mut Newton::<M, NQ, NI, NR> {
                parameters: &self.parameters,
                precomputed: &self.precomputed,
                inputs,
                matrices: &mut self.matrices,
                relaxation: &mut relaxation,
                start: s.relaxation,
                dt,
            },
            NewtonSettings {
                dt,
                max_iterations,
                tolerance,
                max_halvings,
            },
            s.t,
            &s.q,
            &s.qd,
            &s.qdd,
            NewtonBuffers::from_arrays(&mut work),
        );
        // A table asked to stop outside its range stops the step, whatever Newton did.
        if let Some(error) = table_range_error::<M>(&self.parameters, s.t + dt) {
            return Err(error);
        }
        let report = report?;
        // No evaluation at the accepted `q` (the trapezoidal `q̇`, `q̈` are the step's):
        // `matrices` hold the last iterate's; the accepted (sub)steps committed their
        // relaxation states (`Newton::accept_step`).
        let [q, qd, qdd, ..] = work;
        self.state = State {
            t: s.t + dt,
            q,
            qd,
            qdd,
            relaxation,
        };
        Ok(report)
    }
}

impl<M, const NQ: usize, const NI: usize, const NR: usize> Simulation<M, NQ, NI, NR>
where
    M: CompiledKernels<NQ, NI, NR> + CompiledRoad,
{
    /// Replaces the road (a road is data: no regeneration). The state is kept.
    pub fn set_road(&mut self, road: RoadSurface) {
        *M::road(&mut self.parameters) = road;
    }
}

/// The model during one step's Newton iterations, as the step driver sees it: the kernels at
/// the step's inputs.
struct Newton<'a, M: CompiledModel, const NQ: usize, const NI: usize, const NR: usize> {
    parameters: &'a M::Parameters,
    precomputed: &'a M::Precomputed,
    inputs: &'a [InputSample; NI],
    matrices: &'a mut Matrices<NQ>,
    /// Trial slip-relaxation states, advanced from the committed ones over `dt`.
    relaxation: &'a mut [RelaxationState; NR],
    /// The committed states at the start of the step (restored when substeps fail).
    start: [RelaxationState; NR],
    /// The (sub)step being solved.
    dt: f64,
}

impl<M, const NQ: usize, const NI: usize, const NR: usize> NewtonSystem
    for Newton<'_, M, NQ, NI, NR>
where
    M: CompiledKernels<NQ, NI, NR>,
{
    fn evaluate(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        iteration: usize,
    ) -> Result<(), SolveFailure> {
        let (Ok(q), Ok(qd)) = (<&[f64; NQ]>::try_from(q), <&[f64; NQ]>::try_from(qd)) else {
            return Err(SolveFailure::System(SolverError::Dimension {
                what: "state",
                expected: NQ,
                found: q.len(),
            }));
        };
        // typed, the coordinate named only if the step fails (no allocation when step
        // recovery discards it)
        let non_finite = |quantity, column| SolveFailure::NonFinite {
            quantity,
            column,
            t,
            iteration,
        };
        if let Some(k) = first_non_finite(q) {
            return Err(non_finite(NonFiniteQuantity::Position, k));
        }
        M::evaluate(
            self.parameters,
            self.precomputed,
            q,
            qd,
            self.inputs,
            self.matrices,
            self.relaxation,
            Some(self.dt),
        );
        if let Some(k) = first_non_finite(&self.matrices.forces) {
            return Err(non_finite(NonFiniteQuantity::GeneralisedForce, k));
        }
        Ok(())
    }

    fn residual(&self, dt: f64, qdd: &[f64], f: &mut [f64]) {
        residual_over_pattern(
            M::MASS_PATTERN,
            &self.matrices.mass,
            &self.matrices.forces,
            dt,
            qdd,
            f,
        );
    }

    fn tangent_solve(&mut self, dt: f64, rhs: &[f64], delta: &mut [f64]) -> Result<(), usize> {
        // the driver lends buffers of NQ numbers: the conversions do not fail
        let (Ok(rhs), Ok(delta)) = (
            <&[f64; NQ]>::try_from(rhs),
            <&mut [f64; NQ]>::try_from(delta),
        ) else {
            return Err(0);
        };
        M::tangent_solve(self.matrices, dt, rhs, delta);
        Ok(())
    }

    fn coordinate_label(&self, k: usize) -> String {
        format!(
            "`coordinate::{}`",
            M::COORDINATE_NAMES.get(k).copied().unwrap_or_default()
        )
    }

    fn coordinate(&self, k: usize) -> Name {
        Name::Borrowed(M::COORDINATE_NAMES.get(k).copied().unwrap_or("?"))
    }

    fn begin_step(&mut self, dt: f64) {
        self.dt = dt;
    }

    fn accept_step(&mut self) {
        for r in self.relaxation.iter_mut() {
            r.commit();
        }
    }

    fn restore_step(&mut self) {
        *self.relaxation = self.start;
    }
}

impl<M, const NQ: usize, const NI: usize, const NR: usize> Dynamics for Simulation<M, NQ, NI, NR>
where
    M: CompiledKernels<NQ, NI, NR>,
{
    fn nq(&self) -> usize {
        NQ
    }

    fn ni(&self) -> usize {
        NI
    }

    fn time(&self) -> f64 {
        self.state.t
    }

    fn q(&self) -> &[f64] {
        &self.state.q
    }

    fn qd(&self) -> &[f64] {
        &self.state.qd
    }

    fn qdd(&self) -> &[f64] {
        &self.state.qdd
    }

    fn step(&mut self, inputs: &[InputSample]) -> Result<StepReport, SolverError> {
        Simulation::step(self, fixed_inputs::<NI>(inputs)?)
    }

    fn table_clamps(&self) -> u64 {
        M::table_clamps(&self.parameters)
    }

    fn table_range_exits(&self) -> Vec<(String, u64)> {
        let mut exits = Vec::new();
        M::for_each_table(&self.parameters, &mut |name, table| {
            exits.push((name.to_string(), table.range_exits()));
        });
        exits
    }

    fn table_excursions(&self) -> Vec<crate::table::TableExcursion> {
        let mut out = Vec::new();
        M::for_each_table(&self.parameters, &mut |name, table| {
            out.extend(table.excursions(name));
        });
        out
    }

    fn evaluate(&mut self, inputs: &[InputSample]) -> Result<(), SolverError> {
        let inputs = fixed_inputs::<NI>(inputs)?;
        M::evaluate(
            &self.parameters,
            &self.precomputed,
            &self.state.q,
            &self.state.qd,
            inputs,
            &mut self.matrices,
            &mut self.state.relaxation,
            None,
        );
        Ok(())
    }

    fn matrices(
        &self,
        mass: &mut [f64],
        forces: &mut [f64],
        stiffness: &mut [f64],
        damping: &mut [f64],
    ) -> Result<(), SolverError> {
        let m = &self.matrices;
        copy_matrices(
            [&m.mass, &m.stiffness, &m.damping],
            &m.forces,
            mass,
            forces,
            stiffness,
            damping,
        )
    }

    fn relaxation_state(&self, tyre: usize) -> Option<RelaxationState> {
        let k = (*M::TYRE_RELAXATION.get(tyre)?)?;
        self.state.relaxation.get(k).copied()
    }
}
