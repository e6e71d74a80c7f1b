//! A step that step recovery saves from an error (a singular tangent, a runaway or non-finite
//! Newton correction at the full `dt`; not a mere lack of iterations) allocates nothing
//! (DESIGN §5: no heap on the step path): the discarded failure stays typed and is formatted
//! only when the step fails. A counting global allocator, per thread so that parallel tests do
//! not disturb each other; the system is a linear oscillator whose tangent fails by design
//! above a step size.

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;

use vdyn_runtime::step_driver::{
    recovering_step, NewtonBuffers, NewtonSettings, NewtonSystem, SolveFailure, NEWTON_BUFFERS,
};
use vdyn_runtime::SolverError;

/// How the oscillator's tangent solve fails at a (sub)step longer than `FAILS_ABOVE`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Failure {
    /// No pivot (`Err(0)`): a singular tangent.
    Singular,
    /// A correction of 1e9 (beyond `DIVERGENCE_HUGE`): a runaway.
    Runaway,
    /// A NaN correction.
    NonFinite,
}

/// Full steps of 1 ms fail, their halves (0.5 ms) do not.
const FAILS_ABOVE: f64 = 0.75e-3;

/// m q̈ + k q = 0 with m = 1 kg, k = 100 N/m: M = m, Q = −k q, K = k, C = 0.
struct Oscillator {
    failure: Failure,
    mass: [[f64; 1]; 1],
    forces: [f64; 1],
}

const STIFFNESS: f64 = 100.0;

impl NewtonSystem for Oscillator {
    fn evaluate(
        &mut self,
        _t: f64,
        q: &[f64],
        _qd: &[f64],
        _iteration: usize,
    ) -> Result<(), SolveFailure> {
        self.mass = [[1.0]];
        self.forces = [-STIFFNESS * q[0]];
        Ok(())
    }

    fn residual(&self, dt: f64, qdd: &[f64], f: &mut [f64]) {
        vdyn_runtime::step_driver::residual_over_pattern(
            &[(0, 0)],
            &self.mass,
            &self.forces,
            dt,
            qdd,
            f,
        );
    }

    fn tangent_solve(&mut self, dt: f64, rhs: &[f64], delta: &mut [f64]) -> Result<(), usize> {
        let solved = rhs[0] / (self.mass[0][0] + dt * dt / 4.0 * STIFFNESS);
        delta[0] = match (dt > FAILS_ABOVE, self.failure) {
            (false, _) => solved,
            (true, Failure::Singular) => return Err(0),
            (true, Failure::Runaway) => 1.0e9,
            (true, Failure::NonFinite) => f64::NAN,
        };
        Ok(())
    }

    fn coordinate_label(&self, _k: usize) -> String {
        "`x`".into()
    }
}

/// `steps` recovering steps of 1 ms from x = 0.1 m at rest; the allocations they made and
/// the last step's result.
fn run(
    failure: Failure,
    max_halvings: usize,
    steps: usize,
) -> (
    usize,
    Result<vdyn_runtime::step_driver::StepReport, SolverError>,
) {
    let mut system = Oscillator {
        failure,
        mass: [[1.0]],
        forces: [0.0],
    };
    let settings = NewtonSettings {
        dt: 1e-3,
        max_iterations: 8,
        tolerance: 1e-12,
        max_halvings,
    };
    let (mut t, mut q, mut qd, mut qdd) = (0.0, [0.1], [0.0], [-STIFFNESS * 0.1]);
    let mut work = [[0.0; 1]; NEWTON_BUFFERS];
    let before = allocations();
    let mut last = Err(SolverError::Unsupported("no step"));
    for _ in 0..steps {
        last = recovering_step(
            &mut system,
            settings,
            t,
            &q,
            &qd,
            &qdd,
            NewtonBuffers::from_arrays(&mut work),
        );
        match &last {
            Ok(_) => {
                t += settings.dt;
                (q, qd, qdd) = ([work[0][0]], [work[1][0]], [work[2][0]]);
            }
            Err(_) => break,
        }
    }
    let allocated = allocations() - before;
    // the oscillator moved as x = 0.1 cos(10 t) (trapezoidal rule: phase error O(dt²))
    if last.is_ok() {
        let exact = 0.1 * (10.0 * t).cos();
        assert!((q[0] - exact).abs() < 1e-5, "x {} vs {exact}", q[0]);
    }
    (allocated, last)
}

#[test]
fn steps_recovered_from_an_error_do_not_allocate() {
    // The counter itself works.
    let before = allocations();
    let boxed = std::hint::black_box(Box::new(1.0_f64));
    assert_eq!(allocations(), before + 1);
    drop(boxed);
    for failure in [Failure::Singular, Failure::Runaway, Failure::NonFinite] {
        let (allocated, last) = run(failure, 4, 200);
        let report = last.unwrap_or_else(|e| panic!("{failure:?}: {e}"));
        // every step failed at 1 ms and was recovered by two substeps of 0.5 ms
        assert_eq!(report.substeps, 2, "{failure:?}");
        assert!(report.converged, "{failure:?}");
        assert_eq!(allocated, 0, "{failure:?}: a recovered step allocated");
    }
}

/// Without recovery the same failures are the errors they always were, formatted when they
/// are returned.
#[test]
fn unrecovered_failures_render_their_messages() {
    for (failure, expected) in [
        (
            Failure::Singular,
            "singular tangent (no pivot in the column of `x`)",
        ),
        (Failure::Runaway, "the first Newton correction is 1.000e9"),
        (
            Failure::NonFinite,
            "non-finite Newton correction of `x` at t = 0.001 (Newton iteration 1)",
        ),
    ] {
        let (allocated, last) = run(failure, 0, 1);
        let error = last.expect_err("the full step fails without recovery");
        let message = error.to_string();
        assert!(message.contains(expected), "{failure:?}: {message}");
        if let SolverError::Diverged { coordinate, .. } = &error {
            assert_eq!(coordinate.as_deref(), Some("x"), "{failure:?}");
        }
        assert!(
            allocated > 0,
            "{failure:?}: the message is formatted on failure"
        );
    }
}

/// The same through `compiled::Simulation` (what every generated module steps with): a model
/// whose generalised force is NaN over a (sub)step longer than [`FAILS_ABOVE`]. The full step's
/// "non-finite generalised force of `coordinate::X`" is discarded unformatted when its
/// substeps recover it.
mod compiled {
    use super::*;
    use vdyn_runtime::compiled::{CompiledKernels, CompiledModel, Matrices, Settings, Simulation};
    use vdyn_runtime::tyre_force::RelaxationState;
    use vdyn_runtime::InputSample;

    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    struct NanAboveHalfStep;

    impl CompiledModel for NanAboveHalfStep {
        type Parameters = ();
        type Precomputed = ();
        const DT: f64 = 1e-3;
        const MAX_ITERATIONS: usize = 8;
        const TOLERANCE: f64 = 1e-12;
        const MAX_HALVINGS: usize = 4;

        fn precomputed(_: &()) {}
    }

    impl CompiledKernels<1, 0, 0> for NanAboveHalfStep {
        const COORDINATE_NAMES: [&'static str; 1] = ["X"];
        const MASS_PATTERN: &'static [(usize, usize)] = &[(0, 0)];

        fn evaluate(
            _: &(),
            _: &(),
            q: &[f64; 1],
            _: &[f64; 1],
            _: &[InputSample; 0],
            out: &mut Matrices<1>,
            _: &mut [RelaxationState; 0],
            step_dt: Option<f64>,
        ) {
            out.mass[0][0] = 1.0;
            out.stiffness[0][0] = STIFFNESS;
            out.forces[0] = match step_dt {
                Some(dt) if dt > FAILS_ABOVE => f64::NAN,
                _ => -STIFFNESS * q[0],
            };
        }

        fn tangent_solve(m: &Matrices<1>, dt: f64, rhs: &[f64; 1], x: &mut [f64; 1]) {
            x[0] = rhs[0] / (m.mass[0][0] + dt * dt / 4.0 * m.stiffness[0][0]);
        }
    }

    type Sim = Simulation<NanAboveHalfStep, 1, 0, 0>;

    #[test]
    fn a_compiled_step_recovered_from_a_non_finite_force_does_not_allocate() {
        let mut sim = Sim::new((), Settings::default(), 0.0, [0.1], [0.0], &[]).expect("initial");
        let before = allocations();
        for n in 0..200 {
            let report = sim.step(&[]).unwrap_or_else(|e| panic!("step {n}: {e}"));
            assert_eq!(report.substeps, 2, "step {n}");
        }
        assert_eq!(allocations(), before, "a recovered compiled step allocated");
        let exact = 0.1 * (10.0 * sim.state.t).cos();
        assert!((sim.state.q[0] - exact).abs() < 1e-5);
        // without recovery the failure is the error it always was
        sim.settings.max_halvings = 0;
        let state = sim.state;
        let Err(SolverError::NonFinite {
            quantity,
            coordinate,
            iteration,
            ..
        }) = sim.step(&[])
        else {
            panic!("the full step must fail without recovery");
        };
        assert_eq!(
            quantity,
            vdyn_runtime::error::NonFiniteQuantity::GeneralisedForce
        );
        assert_eq!(coordinate.as_deref(), Some("X"));
        assert_eq!(iteration, Some(0));
        assert_eq!(sim.state, state);
    }
}
