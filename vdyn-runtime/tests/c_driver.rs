//! The C runtime's fixed algorithms (`c/vdyn_model.h`: `vdyn_step.c`, `vdyn_settle.c`,
//! `vdyn_init.c`) on their own, over a hand-written model descriptor (`tests/c/oscillator_model.c`:
//! one mass on a spring with a cubic hardening term, a damper and a constant force, with
//! analytic kernels), compiled under `-std=c99 -Wall -Wextra -Werror -pedantic -O2` and loaded
//! with dlopen: the step against the closed-form trapezoidal recursion, the settle against the
//! analytic equilibrium (with `K` and with the finite-difference fallback), the LU against
//! `vdyn_runtime::linear_solve` bit for bit, and every status the step and settle report.

#[path = "support/c_library.rs"]
mod c_library;

use std::ffi::{c_int, c_ulong};
use std::path::Path;
use std::sync::OnceLock;

use c_library::CLibrary;

/// `oscillator_params` of oscillator_model.c.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
struct Params {
    mass: f64,
    damping: f64,
    stiffness: f64,
    cubic: f64,
    force: f64,
    nan_beyond: f64,
    stiffness_scale: f64,
}

/// A linear oscillator: m = 2 kg, c = 3 N s/m, k = 800 N/m, F = 10 N.
fn linear() -> Params {
    Params {
        mass: 2.0,
        damping: 3.0,
        stiffness: 800.0,
        cubic: 0.0,
        force: 10.0,
        nan_beyond: f64::INFINITY,
        stiffness_scale: 1.0,
    }
}

/// `vdyn_status` of vdyn_model.h.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
struct Status {
    code: c_int,
    iterations: c_int,
    delta_norm: f64,
    substeps: c_int,
    /// The input, body, coordinate or table (VDYN_TABLE_RANGE) the code names (-1: none).
    index: c_int,
}

const CONVERGED: c_int = 0;
const NOT_CONVERGED: c_int = 1;
const NON_FINITE: c_int = 2;
const DIVERGED: c_int = 3;
const SETTLE_FAILED: c_int = 4;
const RECOVERED: c_int = 5;

type Step = unsafe extern "C" fn(
    *const Params,
    f64,
    c_int,
    f64,
    c_int,
    *mut [f64; 4],
    *mut c_ulong,
    *mut f64,
) -> Status;
type StepRecovering = unsafe extern "C" fn(
    *const Params,
    f64,
    c_int,
    f64,
    c_int,
    c_int,
    *mut [f64; 4],
    *mut c_ulong,
) -> Status;
type InitAtRest = unsafe extern "C" fn(*const Params, *mut [f64; 4], *mut c_ulong) -> c_int;
type Settle = unsafe extern "C" fn(*const Params, *mut f64, f64, f64, c_int, *mut f64) -> c_int;
type LuFactor = unsafe extern "C" fn(c_int, *mut f64, *mut c_int) -> c_int;
type LuSolve = unsafe extern "C" fn(c_int, *const f64, *const c_int, *mut f64);

fn library() -> &'static CLibrary {
    static LIBRARY: OnceLock<CLibrary> = OnceLock::new();
    LIBRARY.get_or_init(|| {
        let mut sources = c_library::runtime_sources();
        sources.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/oscillator_model.c"));
        CLibrary::build("vdyn_c_driver", &sources, &[]).unwrap_or_else(|e| panic!("{e}"))
    })
}

/// One C step of the oscillator: the status, the state `{t, q, q̇, q̈}` updated in place.
fn step(
    p: &Params,
    dt: f64,
    max_iterations: i32,
    tolerance: f64,
    runaway: bool,
    state: &mut [f64; 4],
    y: Option<&mut [f64; 3]>,
) -> Status {
    let f: Step = unsafe { library().symbol("oscillator_step") };
    let mut clamps: c_ulong = 0;
    let y = y.map_or(std::ptr::null_mut(), |y| y.as_mut_ptr());
    // SAFETY: pointers to live values of the declared layouts; y holds 3 doubles or is NULL.
    unsafe {
        f(
            p,
            dt,
            max_iterations,
            tolerance,
            c_int::from(runaway),
            state,
            &mut clamps,
            y,
        )
    }
}

fn init_at_rest(p: &Params) -> ([f64; 4], c_int) {
    let f: InitAtRest = unsafe { library().symbol("oscillator_init_at_rest") };
    let mut state = [f64::NAN; 4];
    let mut clamps: c_ulong = 7;
    // SAFETY: as in `step`.
    let code = unsafe { f(p, &mut state, &mut clamps) };
    assert_eq!(clamps, 0, "init resets the clamp count");
    (state, code)
}

/// The C settle of q from `q0` at q̇ = 0: (code, q, Q at q).
fn settle(p: &Params, q0: f64, tolerance: f64) -> (c_int, f64, f64) {
    let f: Settle = unsafe { library().symbol("oscillator_settle") };
    let (mut q, mut force) = (q0, f64::NAN);
    // SAFETY: as in `step`.
    let code = unsafe { f(p, &mut q, 0.0, tolerance, 100, &mut force) };
    (code, q, force)
}

/// The trapezoidal rule for `m ẍ + c ẋ + k x = F` in closed form (seed eqs. 9–12 solved for
/// `ẍ_{n+1}`): `ẍ₁ = (F − c (ẋ₀ + dt/2 ẍ₀) − k (x₀ + dt ẋ₀ + dt²/4 ẍ₀)) / (m + dt/2 c + dt²/4 k)`.
fn trapezoidal(p: &Params, dt: f64, [x0, v0, a0]: [f64; 3]) -> [f64; 3] {
    let a1 = (p.force
        - p.damping * (v0 + dt / 2.0 * a0)
        - p.stiffness * (x0 + dt * v0 + dt * dt / 4.0 * a0))
        / (p.mass + dt / 2.0 * p.damping + dt * dt / 4.0 * p.stiffness);
    let v1 = v0 + dt / 2.0 * (a0 + a1);
    let x1 = x0 + dt / 2.0 * (v0 + v1);
    [x1, v1, a1]
}

#[test]
fn the_initial_state_at_rest_has_the_acceleration_of_m_qdd_equal_q() {
    let p = linear();
    let (state, code) = init_at_rest(&p);
    assert_eq!(code, CONVERGED);
    assert_eq!(state, [0.0, 0.0, 0.0, p.force / p.mass]);
    let broken = Params {
        nan_beyond: -1.0,
        ..linear()
    };
    assert_eq!(init_at_rest(&broken).1, NON_FINITE);
}

#[test]
fn the_step_follows_the_closed_form_trapezoidal_recursion() {
    let p = linear();
    let dt = 1e-3;
    let (mut state, _) = init_at_rest(&p);
    let mut exact = [state[1], state[2], state[3]];
    let mut worst: f64 = 0.0;
    for n in 0..2000 {
        let mut y = [f64::NAN; 3];
        let status = step(&p, dt, 10, 1e-9, false, &mut state, Some(&mut y));
        // linear: the first correction is exact (the second, if the first was above the
        // tolerance, is round-off)
        assert_eq!(status.code, CONVERGED, "step {n}");
        assert!((1..=2).contains(&status.iterations), "step {n}");
        assert!(status.delta_norm < 1e-9);
        exact = trapezoidal(&p, dt, exact);
        for k in 0..3 {
            worst = worst.max((state[k + 1] - exact[k]).abs() / [0.03, 1.0, 50.0][k]);
        }
        assert!((state[0] - (n + 1) as f64 * dt).abs() < 1e-12);
        // the outputs: the accepted q, q̇ and q̈ from M q̈ = Q there
        assert_eq!([y[0], y[1]], [state[1], state[2]]);
        let qdd = (p.force - p.stiffness * state[1] - p.damping * state[2]) / p.mass;
        assert!((y[2] - qdd).abs() < 1e-12 * 50.0, "{} {qdd}", y[2]);
    }
    eprintln!("worst relative deviation from the recursion over 2000 steps: {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
    // it oscillates about F/k and the damping brings it in
    assert!((state[1] - p.force / p.stiffness).abs() < 0.5 * p.force / p.stiffness);
}

#[test]
fn a_nonlinear_step_iterates_to_the_tolerance() {
    let p = Params {
        cubic: 1.0e8,
        force: 100.0,
        ..linear()
    };
    let (mut state, _) = init_at_rest(&p);
    let mut iterations = 0;
    for _ in 0..200 {
        let status = step(&p, 5e-3, 10, 1e-12, false, &mut state, None);
        assert_eq!(status.code, CONVERGED);
        assert!(status.delta_norm < 1e-12);
        iterations = iterations.max(status.iterations);
    }
    assert!(
        iterations > 2,
        "the cubic spring needs more than one correction"
    );
    // the step's q̇, q̈ are the trapezoidal ones, and M q̈ = Q holds to the tolerance there
    let (q, qd, qdd) = (state[1], state[2], state[3]);
    let force = p.force - p.stiffness * q - p.cubic * q * q * q - p.damping * qd;
    assert!(
        (p.mass * qdd - force).abs() < 1e-6,
        "{} {force}",
        p.mass * qdd
    );
}

#[test]
fn a_step_that_ran_out_of_iterations_reports_it_and_advances() {
    let p = Params {
        cubic: 4.0e6,
        ..linear()
    };
    let (mut state, _) = init_at_rest(&p);
    let before = state;
    let status = step(&p, 1e-3, 1, 0.0, false, &mut state, None);
    assert_eq!(status.code, NOT_CONVERGED);
    assert_eq!(status.iterations, 1);
    assert!(status.delta_norm > 0.0 && status.delta_norm.is_finite());
    assert_eq!(state[0], before[0] + 1e-3);
    assert_ne!(state[1], before[1]);
}

#[test]
fn non_finite_and_diverged_steps_leave_the_state_unchanged() {
    let dt = 1e-3;
    // Q turns NaN once q passes 1e-4 (the mass moves up from rest under F)
    let p = Params {
        nan_beyond: 1e-4,
        ..linear()
    };
    let (mut state, _) = init_at_rest(&p);
    let mut failed = None;
    for n in 0..100 {
        let before = state;
        let status = step(&p, dt, 10, 1e-9, false, &mut state, None);
        if status.code != CONVERGED {
            assert_eq!(status.code, NON_FINITE, "step {n}");
            assert_eq!(state.map(f64::to_bits), before.map(f64::to_bits));
            failed = Some(n);
            break;
        }
    }
    assert!(failed.is_some_and(|n| n > 0), "{failed:?}");
    // a NaN position
    let mut state = [0.0, f64::NAN, 0.0, 0.0];
    assert_eq!(
        step(&linear(), dt, 10, 1e-9, false, &mut state, None).code,
        NON_FINITE
    );
    // a tangent 1e12 off: the first correction is a runaway
    let (mut state, _) = init_at_rest(&linear());
    let before = state;
    let status = step(&linear(), dt, 10, 1e-9, true, &mut state, None);
    // (the first correction from rest is small even 1e12 too large: the second, grown
    // tenfold beyond 1e3, is the runaway)
    assert_eq!(status.code, DIVERGED);
    assert!((1..=2).contains(&status.iterations));
    assert!(status.delta_norm > 1e3);
    assert_eq!(state, before);
}

#[test]
fn the_settle_finds_the_analytic_equilibrium() {
    // F = k q* + k3 q*³: the equilibrium is q*
    let q_star = 0.03;
    let base = Params {
        cubic: 5.0e4,
        ..linear()
    };
    let p = Params {
        force: base.stiffness * q_star + base.cubic * q_star.powi(3),
        ..base
    };
    let tolerance = 1e-10 * p.mass * 9.81;
    let (code, q, force) = settle(&p, 0.0, tolerance);
    assert_eq!(code, CONVERGED);
    assert!(force.abs() <= tolerance, "{force}");
    assert!((q - q_star).abs() < 1e-12, "{q} vs {q_star}");
    // K reported as zero (singular): the central-difference Jacobian carries the Newton
    let fd = Params {
        stiffness_scale: 0.0,
        ..p
    };
    let (code, q, _) = settle(&fd, 0.0, tolerance);
    assert_eq!(code, CONVERGED);
    assert!((q - q_star).abs() < 1e-9, "{q} vs {q_star}");
    // no equilibrium: a constant force and no spring
    let none = Params {
        stiffness: 0.0,
        cubic: 0.0,
        force: 1.0,
        ..linear()
    };
    assert_eq!(settle(&none, 0.0, tolerance).0, SETTLE_FAILED);
}

#[test]
fn the_c_lu_is_the_rust_lu_bit_for_bit() {
    use vdyn_runtime::linear_solve::{lu_factor, lu_solve};
    use vdyn_runtime::nalgebra::{DMatrix, DVector};
    let factor: LuFactor = unsafe { library().symbol("vdyn_lu_factor") };
    let solve: LuSolve = unsafe { library().symbol("vdyn_lu_solve") };
    let rows = [
        [0.0, 2.0, 1.0, -0.3],
        [1.0, 1.0, 0.0, 2.5],
        [3.0, 0.0, 4.0, 1.0 / 3.0],
        [0.7, -1.1, 0.2, 0.9],
    ];
    let a = DMatrix::from_fn(4, 4, |r, c| rows[r][c]);
    let b = DVector::from_column_slice(&[1.0, -2.0, 0.5, 1.0 / 7.0]);
    let (mut rust_a, mut rust_pivots, mut rust_x) = (a.clone(), [0usize; 4], b.clone());
    lu_factor(&mut rust_a, &mut rust_pivots).expect("regular");
    lu_solve(&rust_a, &rust_pivots, &mut rust_x);
    let mut c_a: Vec<f64> = rows.iter().flatten().copied().collect();
    let mut c_pivots = [0 as c_int; 4];
    let mut c_x: Vec<f64> = b.iter().copied().collect();
    // SAFETY: 4 x 4 doubles, 4 ints, 4 doubles.
    unsafe {
        assert_eq!(factor(4, c_a.as_mut_ptr(), c_pivots.as_mut_ptr()), 0);
        solve(4, c_a.as_ptr(), c_pivots.as_ptr(), c_x.as_mut_ptr());
    }
    for k in 0..4 {
        assert_eq!(c_pivots[k] as usize, rust_pivots[k]);
        assert_eq!(c_x[k].to_bits(), rust_x[k].to_bits(), "x[{k}]");
    }
    let mut singular = [1.0, 2.0, 2.0, 4.0];
    let mut pivots = [0 as c_int; 2];
    // SAFETY: 2 x 2 doubles, 2 ints.
    assert_eq!(
        unsafe { factor(2, singular.as_mut_ptr(), pivots.as_mut_ptr()) },
        1
    );
}

/// The oscillator of oscillator_model.c over the Rust driver, with the same operations.
struct RustOscillator {
    p: Params,
    mass: [[f64; 1]; 1],
    forces: [f64; 1],
    stiffness: f64,
}

impl vdyn_runtime::step_driver::NewtonSystem for RustOscillator {
    fn evaluate(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        iteration: usize,
    ) -> Result<(), vdyn_runtime::step_driver::SolveFailure> {
        let p = &self.p;
        let (q, qd) = (q[0], qd[0]);
        if !q.is_finite() {
            return Err(vdyn_runtime::SolverError::NonFinite {
                quantity: vdyn_runtime::error::NonFiniteQuantity::Position,
                coordinate: Some("x".into()),
                element: None,
                t,
                iteration: Some(iteration),
            }
            .into());
        }
        self.mass[0][0] = p.mass;
        self.forces[0] = if q > p.nan_beyond {
            f64::NAN
        } else {
            p.force - p.stiffness * q - p.cubic * q * q * q - p.damping * qd
        };
        self.stiffness = p.stiffness_scale * (p.stiffness + 3.0 * p.cubic * q * q);
        if !self.forces[0].is_finite() {
            return Err(vdyn_runtime::SolverError::NonFinite {
                quantity: vdyn_runtime::error::NonFiniteQuantity::GeneralisedForce,
                coordinate: Some("x".into()),
                element: None,
                t,
                iteration: Some(iteration),
            }
            .into());
        }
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
        delta[0] =
            rhs[0] / (self.mass[0][0] + dt / 2.0 * self.p.damping + dt * dt / 4.0 * self.stiffness);
        Ok(())
    }

    fn coordinate_label(&self, _k: usize) -> String {
        "`q`".into()
    }
}

#[test]
fn the_c_step_is_the_rust_step_driver_bit_for_bit() {
    use vdyn_runtime::step_driver::{
        trapezoidal_step, NewtonBuffers, NewtonSettings, NEWTON_BUFFERS,
    };
    let p = Params {
        cubic: 1.0e8,
        force: 100.0,
        ..linear()
    };
    // at most 3 corrections: some steps end unconverged (that path too)
    let (dt, max_iterations, tolerance) = (5e-3, 3, 1e-12);
    let (mut c_state, _) = init_at_rest(&p);
    let mut rust = RustOscillator {
        p,
        mass: [[0.0]],
        forces: [0.0],
        stiffness: 0.0,
    };
    let mut rust_state = c_state;
    let (mut iterations, mut unconverged) = (0, 0);
    for n in 0..500 {
        let status = step(
            &p,
            dt,
            max_iterations as i32,
            tolerance,
            false,
            &mut c_state,
            None,
        );
        let mut work = [[0.0; 1]; NEWTON_BUFFERS];
        let report = trapezoidal_step(
            &mut rust,
            NewtonSettings {
                dt,
                max_iterations,
                tolerance,
                max_halvings: 0,
            },
            rust_state[0],
            &[rust_state[1]],
            &[rust_state[2]],
            &[rust_state[3]],
            NewtonBuffers::from_arrays(&mut work),
        )
        .expect("a regular step");
        rust_state = [rust_state[0] + dt, work[0][0], work[1][0], work[2][0]];
        assert_eq!(status.iterations as usize, report.iterations, "step {n}");
        assert_eq!(status.code == CONVERGED, report.converged, "step {n}");
        assert_eq!(status.delta_norm.to_bits(), report.delta_norm.to_bits());
        assert_eq!(
            c_state.map(f64::to_bits),
            rust_state.map(f64::to_bits),
            "step {n}"
        );
        iterations += report.iterations;
        unconverged += usize::from(!report.converged);
    }
    assert!(iterations > 1200, "nonlinear: {iterations} iterations");
    assert!(unconverged > 0, "no step ran out of iterations");
}

/// One C step with step recovery (`oscillator_step_recovering`); `recovered` counts.
fn step_recovering(
    p: &Params,
    (dt, max_iterations, tolerance): (f64, usize, f64),
    max_halvings: usize,
    runaway: bool,
    state: &mut [f64; 4],
    recovered: &mut c_ulong,
) -> Status {
    let f: StepRecovering = unsafe { library().symbol("oscillator_step_recovering") };
    // SAFETY: pointers to live values of the declared layouts.
    unsafe {
        f(
            p,
            dt,
            max_iterations as c_int,
            tolerance,
            max_halvings as c_int,
            c_int::from(runaway),
            state,
            recovered,
        )
    }
}

#[test]
fn the_c_step_recovers_as_the_rust_step_driver_bit_for_bit() {
    use vdyn_runtime::step_driver::{
        recovering_step, NewtonBuffers, NewtonSettings, NEWTON_BUFFERS,
    };
    let p = Params {
        cubic: 1.0e8,
        force: 100.0,
        ..linear()
    };
    // a large step for the stiff cubic spring and few iterations: many steps need substeps
    let (dt, max_iterations, tolerance) = (2e-2, 3, 1e-12);
    let (mut c_state, _) = init_at_rest(&p);
    let mut rust = RustOscillator {
        p,
        mass: [[0.0]],
        forces: [0.0],
        stiffness: 0.0,
    };
    let mut rust_state = c_state;
    let mut recovered: c_ulong = 0;
    let mut by_substeps = [0usize; 5];
    for n in 0..500 {
        let status = step_recovering(
            &p,
            (dt, max_iterations, tolerance),
            4,
            false,
            &mut c_state,
            &mut recovered,
        );
        let mut work = [[0.0; 1]; NEWTON_BUFFERS];
        let report = recovering_step(
            &mut rust,
            NewtonSettings {
                dt,
                max_iterations,
                tolerance,
                max_halvings: 4,
            },
            rust_state[0],
            &[rust_state[1]],
            &[rust_state[2]],
            &[rust_state[3]],
            NewtonBuffers::from_arrays(&mut work),
        )
        .expect("a regular step");
        rust_state = [rust_state[0] + dt, work[0][0], work[1][0], work[2][0]];
        let expected = match (report.converged, report.recovered()) {
            (true, false) => CONVERGED,
            (true, true) => RECOVERED,
            (false, _) => NOT_CONVERGED,
        };
        assert_eq!(status.code, expected, "step {n}: {report:?}");
        assert_eq!(status.substeps as usize, report.substeps, "step {n}");
        assert_eq!(
            status.index, -1,
            "step {n}: no table stops a model without tables"
        );
        assert_eq!(status.iterations as usize, report.iterations, "step {n}");
        assert_eq!(status.delta_norm.to_bits(), report.delta_norm.to_bits());
        assert_eq!(
            c_state.map(f64::to_bits),
            rust_state.map(f64::to_bits),
            "step {n}"
        );
        by_substeps[report.substeps.trailing_zeros() as usize] += 1;
    }
    assert_eq!(
        recovered as usize,
        by_substeps[1..].iter().sum::<usize>(),
        "{by_substeps:?}"
    );
    assert!(by_substeps[0] > 0 && by_substeps[1] > 0, "{by_substeps:?}");
    assert!(
        by_substeps[2..].iter().sum::<usize>() > 0,
        "{by_substeps:?}"
    );
}

#[test]
fn a_step_the_halvings_do_not_recover_fails_as_before_and_keeps_the_state() {
    let p = linear();
    let settings = (1e-3, 20, 1e-12);
    let (state, _) = init_at_rest(&p);
    let state = [state[0], 0.01, 0.2, state[3]];
    // the runaway tangent diverges at every substep: DIVERGED, as without recovery
    let mut recovered: c_ulong = 0;
    let (mut with, mut without) = (state, state);
    let a = step_recovering(&p, settings, 4, true, &mut with, &mut recovered);
    let b = step_recovering(&p, settings, 0, true, &mut without, &mut recovered);
    assert_eq!(a, b);
    assert_eq!(a.code, DIVERGED);
    assert_eq!(
        (with.map(f64::to_bits), recovered),
        (state.map(f64::to_bits), 0)
    );
    // a NaN force beyond q = 0: NON_FINITE at every level
    let nan = Params {
        nan_beyond: 0.0,
        ..linear()
    };
    let (mut with, mut without) = (state, state);
    let a = step_recovering(&nan, settings, 4, false, &mut with, &mut recovered);
    let b = step_recovering(&nan, settings, 0, false, &mut without, &mut recovered);
    assert_eq!((a, a.code), (b, NON_FINITE));
    assert_eq!(
        (with.map(f64::to_bits), recovered),
        (state.map(f64::to_bits), 0)
    );
}
