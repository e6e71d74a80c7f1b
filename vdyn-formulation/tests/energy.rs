//! The energy ledger (DESIGN §3, `energy.rs`): the complete potential (table-law springs,
//! anti-roll bar, point springs, gravity) against closed forms, numeric integration and the
//! forces (`−∂V/∂q = Q`), and the balance `E − E0 − W` over runs: round-off on a linear damped
//! model, the trapezoidal rule's `O(dt²)` energy error without drift on a nonlinear
//! conservative one, and the dampers' work equal to the energy lost.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{table_1d, v3, Builder};
use vdyn_formulation::dynamics::{Dynamics, GenericSimulation};
use vdyn_formulation::energy::{potential_energy, EnergyLedger, EnergySample};
use vdyn_formulation::forces::{law_potential, table_integral};
use vdyn_formulation::model::{AntiRollBar, ForceKind, IntegratorSettings, Law, Model};
use vdyn_formulation::outputs::OutputStage;
use vdyn_formulation::table::{Extrapolation, Table};
use vdyn_formulation::{evaluate, evaluate_force_element, Data, InputSample};

fn tight(b: &mut Builder, dt: f64) {
    b.integrator = IntegratorSettings {
        dt,
        max_iterations: 30,
        tolerance: 1e-12,
        ..IntegratorSettings::default()
    };
}

/// A progressive spring law `F(x) = 3000 + 20000 x + 4e6 x³` (N) tabulated on
/// [−0.1, 0.1] m: a run leaves the range, where the table continues linearly.
fn progressive_law() -> Table {
    table_1d("x", -0.1, 0.01, 21, &["f"], |x| {
        vec![3000.0 + 20000.0 * x + 4.0e6 * x * x * x]
    })
}

/// Two carts on vertical slides (coordinates z1, z2), a table-law spring under cart 1, a
/// linear spring under cart 2, an anti-roll bar between them, a pendulum on cart 2 (angle
/// theta) tied to the ground by a point spring. `damped`: dampers on both slides, the bar's
/// and the point spring's damping. `pendulum`: without it (and its point spring) every
/// coordinate is a translation, `M` is constant and every force linear but the table's.
fn carts(dt: f64, damped: bool, pendulum: bool, table_spring: bool) -> Model {
    let mut b = Builder::new();
    tight(&mut b, dt);
    let c = if damped { 1.0 } else { 0.0 };
    let cart1 = b.body(
        "cart1",
        300.0,
        [0.0, 0.0, 0.0],
        [5.0, 5.0, 5.0, 0.0, 0.0, 0.0],
    );
    let cart2 = b.body(
        "cart2",
        200.0,
        [0.0, 0.0, 0.0],
        [4.0, 4.0, 4.0, 0.0, 0.0, 0.0],
    );
    b.prismatic("z1", None, cart1, v3(0.0, 0.5, 0.0), v3(0.0, 0.0, 1.0));
    b.prismatic("z2", None, cart2, v3(0.0, -0.5, 0.0), v3(0.0, 0.0, 1.0));
    if table_spring {
        b.force(
            "spring1",
            ForceKind::CoordinateSpring {
                coordinate: 0,
                motion_ratio: 0.9,
                law: Law::Table(progressive_law()),
            },
        );
    } else {
        b.coordinate_spring("spring1", 0, 0.9, 30000.0, 3000.0);
    }
    b.coordinate_spring("spring2", 1, 1.0, 25000.0, 2000.0);
    b.force(
        "bar",
        ForceKind::AntiRollBar(AntiRollBar {
            coordinates: [0, 1],
            stiffness: 4000.0,
            damping: 150.0 * c,
            lever_arms: [0.25, 0.3],
            motion_ratios: [0.8, 0.7],
        }),
    );
    if damped {
        b.coordinate_damper("damper1", 0, 0.9, 800.0);
        b.coordinate_damper("damper2", 1, 1.0, 600.0);
    }
    if pendulum {
        let bob = b.body(
            "bob",
            20.0,
            [0.0, 0.0, -0.6],
            [0.5, 0.5, 0.1, 0.0, 0.0, 0.0],
        );
        b.revolute(
            "theta",
            Some(cart2),
            bob,
            v3(0.0, 0.0, 0.0),
            v3(0.0, 1.0, 0.0),
        );
        b.point_spring(
            "tether",
            None,
            v3(0.8, -0.5, -0.5),
            Some(bob),
            v3(0.0, 0.0, -0.6),
            900.0,
            12.0 * c,
            0.5,
        );
    }
    b.build()
}

/// The ledger at every accepted state of a free run from `(q0, q̇0)`, generic solver.
fn ledger_run(model: &Model, q0: &[f64], qd0: &[f64], duration: f64) -> Vec<EnergySample> {
    let inputs: Vec<InputSample> = vec![InputSample::default(); model.inputs.len()];
    let mut sim = GenericSimulation::new(model.clone(), 0.0, q0, qd0, &inputs).unwrap();
    let mut stage = OutputStage::new(model).unwrap();
    let mut ledger = EnergyLedger::new(model).unwrap();
    let mut samples = Vec::new();
    let steps = (duration / model.integrator.dt).round() as usize;
    for n in 0..=steps {
        if n > 0 {
            let report = sim.step(&inputs).unwrap();
            assert!(report.converged, "{report:?}");
        }
        stage.evaluate(model, &sim, &inputs).unwrap();
        samples.push(
            ledger
                .accept(model, stage.data(), sim.q(), sim.qd(), stage.qdd(), &inputs)
                .unwrap(),
        );
    }
    samples
}

fn max_abs(samples: &[EnergySample], f: impl Fn(&EnergySample) -> f64) -> f64 {
    samples.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
}

#[test]
fn table_spring_potential_is_the_integral_of_its_law() {
    // Exact integral of the spline against composite Simpson's rule on the table's own
    // evaluation (error ≤ (b−a) h⁴ max|f⁗|/180 per cell; f is cubic per cell, so Simpson is
    // exact to round-off within a cell and the points are placed on the cell edges), inside,
    // across and beyond both ends of the range, for `linear` and `clamp` extrapolation.
    for extrapolation in [Extrapolation::Linear, Extrapolation::Clamp] {
        let table = progressive_law().with_extrapolation(extrapolation);
        let f = |x: f64| table.eval_output(0, &[x]).value;
        for (a, b) in [
            (0.0_f64, 0.037_f64),
            (-0.083, 0.061),
            (0.0, 0.25),
            (-0.31, 0.0),
            (0.0, -0.1),
        ] {
            // 2000 Simpson panels per 0.01 m: well below round-off for a cubic per cell,
            // and for the piecewise linear continuation beyond the range.
            let n = ((b - a).abs() / 0.01 * 2000.0).ceil() as usize * 2;
            let h = (b - a) / n as f64;
            let mut simpson = f(a) + f(b);
            for k in 1..n {
                simpson += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            simpson *= h / 3.0;
            let exact = table_integral(&table, 0, a, b);
            let scale = 3000.0 * (b - a).abs() + 1.0;
            assert!(
                (exact - simpson).abs() < 1e-9 * scale,
                "{extrapolation:?} ∫[{a}, {b}]: exact {exact} Simpson {simpson}"
            );
        }
        // dV/dx = F by central differences, inside and beyond the range: with `linear` V is C²
        // (the difference's error h² F''/6); with `clamp` F has a kink at the edges, where
        // the difference is off by up to h |F'|/4.
        let law = Law::Table(table.clone());
        for x in [-0.35, -0.1, -0.042, 0.0, 0.013, 0.0999, 0.1, 0.17] {
            let h = 1e-6;
            let dv = (law_potential(&law, x + h) - law_potential(&law, x - h)) / (2.0 * h);
            let kink = if extrapolation == Extrapolation::Clamp && (x.abs() - 0.1).abs() < 1e-12 {
                h * table.eval_output(0, &[x]).d[0].abs() / 4.0 * 1.01
            } else {
                0.0
            };
            assert!(
                (dv - f(x)).abs() < 1e-5 * f(x).abs().max(1.0) + kink,
                "{extrapolation:?} x = {x}: dV/dx {dv}, F {}",
                f(x)
            );
        }
        assert_eq!(law_potential(&law, 0.0), 0.0);
    }
    // A linear law: offset x + ½ slope x² exactly.
    let linear = Law::Linear {
        slope: 2.0e4,
        offset: 300.0,
    };
    assert_eq!(
        law_potential(&linear, 0.1),
        300.0 * 0.1 + 0.5 * 2.0e4 * 0.01
    );
}

/// `V` of the model minus its gravity and the given spring's potential, at `q`.
fn potential(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    let qd = vec![0.0; q.len()];
    evaluate(model, data, 0.0, q, &qd, &[]).unwrap();
    potential_energy(model, data, q)
}

#[test]
fn potential_gradient_is_the_spring_forces() {
    // −∂V/∂q against the generalised forces of the springs and gravity (the model without
    // damping, at rest: Q minus nothing else), central differences on every coordinate,
    // with the pendulum's point spring, the bar and the table spring all stretched.
    let model = carts(1e-3, false, true, true);
    let mut data = Data::new(&model).unwrap();
    let q = [0.12, -0.05, 0.4];
    let qd = [0.0; 3];
    evaluate(&model, &mut data, 0.0, &q, &qd, &[]).unwrap();
    let force = data.forces.clone();
    for k in 0..3 {
        let h = 1e-6;
        let (mut qp, mut qm) = (q, q);
        qp[k] += h;
        qm[k] -= h;
        let dv =
            (potential(&model, &mut data, &qp) - potential(&model, &mut data, &qm)) / (2.0 * h);
        assert!(
            (-dv - force[k]).abs() < 1e-5 * force[k].abs().max(1.0),
            "coordinate {k}: −dV/dq {} Q {}",
            -dv,
            force[k]
        );
    }
}

#[test]
fn anti_roll_bar_potential_is_half_k_theta_squared() {
    let model = carts(1e-3, false, false, false);
    let bar = 2;
    let mut data = Data::new(&model).unwrap();
    let (ql, qr) = (0.03, -0.02);
    let theta = 0.8 / 0.25 * ql - 0.7 / 0.3 * qr;
    let q = [ql, qr];
    let with_bar = potential(&model, &mut data, &q);
    let mut without = model.clone();
    if let ForceKind::AntiRollBar(b) = &mut without.forces[bar].kind {
        b.stiffness = 0.0;
    }
    let mut data0 = Data::new(&without).unwrap();
    let v_bar = with_bar - potential(&without, &mut data0, &q);
    let closed = 0.5 * 4000.0 * theta * theta;
    assert!(
        (v_bar - closed).abs() < 1e-12 * closed,
        "{v_bar} vs {closed}"
    );
    // −∂V_bar/∂q = the bar's Q (its force law), by central differences.
    evaluate_force_element(&model, &mut data, 0.0, &q, &[0.0, 0.0], &[], bar).unwrap();
    let q_bar = data.forces.clone();
    for k in 0..2 {
        let h = 1e-7;
        let (mut qp, mut qm) = (q, q);
        qp[k] += h;
        qm[k] -= h;
        let diff = |model: &Model, data: &mut Data, x: &[f64; 2]| potential(model, data, x);
        let dv = (diff(&model, &mut data, &qp)
            - diff(&without, &mut data0, &qp)
            - diff(&model, &mut data, &qm)
            + diff(&without, &mut data0, &qm))
            / (2.0 * h);
        assert!(
            (-dv - q_bar[k]).abs() < 1e-6 * q_bar[k].abs(),
            "bar side {k}: −dV/dq {} Q {}",
            -dv,
            q_bar[k]
        );
    }
}

#[test]
fn linear_damped_model_balances_to_round_off() {
    // Constant M, linear springs, bar and dampers: the trapezoidal rule's discrete energy
    // identity holds exactly and the ledger's work is that identity's, so the residual is
    // round-off of the sums (≤ 1e-9 of the energy dissipated), and the dampers' work is the
    // energy lost.
    let model = carts(1e-3, true, false, false);
    let samples = ledger_run(&model, &[0.05, -0.03], &[0.4, 0.0], 5.0);
    let last = samples.last().unwrap();
    let lost = samples[0].energy() - last.energy();
    let residual = max_abs(&samples, |s| s.residual);
    println!(
        "linear damped carts, 5 s: energy lost {lost:.6e} J, W_dampers {:.6e} J, max |residual| {residual:.3e} J",
        last.work.dampers
    );
    assert!(lost > 10.0, "the run must dissipate: {lost}");
    assert!(residual < 1e-9 * lost, "residual {residual:e} J");
    assert!((last.work.dampers + lost).abs() < 1e-9 * lost);
    assert_eq!(last.work.tyres + last.work.aero + last.work.inputs, 0.0);
}

#[test]
fn conservative_model_residual_is_the_trapezoidal_energy_error_without_drift() {
    // No damping, nonlinear (the pendulum's M(q), the point spring, the table spring leaving
    // its range): the residual is E − E0, the trapezoidal rule's energy error, O(dt²) and
    // bounded (a symmetric method on a reversible system: no secular drift).
    let q0 = [0.08, -0.06, 0.7];
    let qd0 = [0.0, 0.5, 0.0];
    let run = |dt| ledger_run(&carts(dt, false, true, true), &q0, &qd0, 20.0);
    let coarse = run(2e-3);
    let fine = run(1e-3);
    let exchanged = max_abs(&fine, |s| s.kinetic);
    let (r_coarse, r_fine) = (
        max_abs(&coarse, |s| s.residual),
        max_abs(&fine, |s| s.residual),
    );
    let quarter = fine.len() / 4;
    let (first, last) = (
        max_abs(&fine[..quarter], |s| s.residual),
        max_abs(&fine[3 * quarter..], |s| s.residual),
    );
    println!(
        "conservative carts + pendulum, 20 s: max kinetic {exchanged:.3} J; max |residual| dt 2 ms {r_coarse:.3e} J, dt 1 ms {r_fine:.3e} J (ratio {:.2}); first quarter {first:.3e}, last quarter {last:.3e}",
        r_coarse / r_fine
    );
    assert!(r_fine < 1e-4 * exchanged, "residual {r_fine:e} J");
    assert!((3.0..5.0).contains(&(r_coarse / r_fine)), "not O(dt²)");
    assert!(
        last < 2.0 * first,
        "the residual drifts: {first:e} → {last:e}"
    );
    for s in &fine {
        assert_eq!(s.work.total(), 0.0);
    }
}

#[test]
fn damped_nonlinear_model_dampers_explain_the_loss() {
    // The same nonlinear model with dampers on the slides, the bar and the point spring: the
    // dampers' work is the energy lost up to the integrator's energy error (the conservative
    // run's bound above, 1e-4 of the kinetic energy exchanged).
    let model = carts(1e-3, true, true, true);
    let samples = ledger_run(&model, &[0.08, -0.06, 0.7], &[0.0, 0.5, 0.0], 10.0);
    let last = samples.last().unwrap();
    let lost = samples[0].energy() - last.energy();
    let residual = max_abs(&samples, |s| s.residual);
    let exchanged = max_abs(&samples, |s| s.kinetic);
    println!(
        "damped carts + pendulum, 10 s: lost {lost:.6e} J, W_dampers {:.6e} J, max |residual| {residual:.3e} J",
        last.work.dampers
    );
    assert!(lost > 0.5 * exchanged);
    assert!(residual < 1e-4 * exchanged, "residual {residual:e}");
    assert!((last.work.dampers + lost).abs() < 1e-4 * exchanged);
}
