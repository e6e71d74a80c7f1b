//! Coast-down road-load fit: `F(v) = A + B v + C v²` such that `m_eff dv/dt = −F(v)`
//! reproduces the measured speed of a run (SAE J2263 / ISO 10521 style road-load
//! coefficients).
//!
//! The fit is on the speed itself, not on a differentiated (noise-amplifying) deceleration:
//! the model `v̇ = −(A + B v + C v²) / m_eff` is integrated with RK4 over the sample times
//! (sub-steps of at most [`MAX_STEP`]) together with its sensitivities to `A, B, C` and the
//! initial speed `v₀`, and Levenberg–Marquardt minimises `Σ (v_model − v)²` over those four
//! parameters. The starting guess is the linear regression of `−m_eff dv/dt` (central
//! differences) on `1, v, v²`. Only the samples from the start up to the first one below
//! [`MIN_SPEED`] are used: near standstill the road load is no longer a polynomial in speed
//! (static friction, the vehicle stops).

use nalgebra::{DMatrix, Matrix3, Matrix4, Vector3, Vector4};
use serde::Serialize;

use super::signal::{require_positive, require_signal, require_time};
use super::MetricsError;

const METRIC: &str = "coast down";
/// Samples below this speed end the fitted part of the run, m/s.
pub const MIN_SPEED: f64 = 1.0;
/// Largest RK4 step of the model integration, s.
pub const MAX_STEP: f64 = 0.1;
const MAX_ITERATIONS: usize = 100;

/// Fitted road-load coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoastDown {
    /// Constant road load, N.
    pub a: f64,
    /// Linear coefficient, N/(m/s).
    pub b: f64,
    /// Quadratic (aerodynamic) coefficient, N/(m/s)².
    pub c: f64,
    /// Standard errors of `a, b, c` from the linearised covariance `σ² (JᵀJ)⁻¹`, with `σ²`
    /// the residual variance (independent, equal-variance speed errors assumed), same units.
    pub standard_error: [f64; 3],
    /// Fitted initial speed, m/s.
    pub v0: f64,
    /// RMS difference between the fitted model's speed and the measured speed, m/s.
    pub rmse: f64,
    /// Samples used (the run down to [`MIN_SPEED`]).
    pub samples: usize,
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
}

/// Fits `A, B, C` to a coast-down run: time `t` (s), speed `v` (m/s), effective mass
/// `mass_eff` (kg, vehicle mass plus the rotating inertias reduced to the wheels).
pub fn coast_down(t: &[f64], v: &[f64], mass_eff: f64) -> Result<CoastDown, MetricsError> {
    require_time("t", t, 8)?;
    require_signal("v", v, "t", t.len())?;
    require_positive("mass_eff", mass_eff)?;
    let n = v.iter().position(|&s| s < MIN_SPEED).unwrap_or(v.len());
    if n < 8 {
        return Err(MetricsError::NotMeasurable {
            metric: METRIC,
            reason: format!("{n} samples above {MIN_SPEED} m/s at the start, at least 8 needed"),
        });
    }
    let (t, v) = (&t[..n], &v[..n]);
    if v[n - 1] >= v[0] {
        return Err(MetricsError::NotMeasurable {
            metric: METRIC,
            reason: "the speed does not decrease over the run".into(),
        });
    }

    let [a, b, c] = initial_guess(t, v, mass_eff).unwrap_or([0.0; 3]);
    let mut p = Vector4::new(a, b, c, v[0]);
    let mut fit = simulate(t, &p, mass_eff);
    let mut cost = sum_of_squares(&fit.speed, v);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let residual = DMatrix::from_fn(n, 1, |k, _| v[k] - fit.speed[k]);
        let jtj: Matrix4<f64> = (fit.jacobian.transpose() * &fit.jacobian)
            .fixed_view::<4, 4>(0, 0)
            .into_owned();
        let jtr: Vector4<f64> = (fit.jacobian.transpose() * &residual)
            .fixed_view::<4, 1>(0, 0)
            .into_owned();
        let mut improved = false;
        while lambda < 1e12 {
            let mut damped = jtj;
            for i in 0..4 {
                damped[(i, i)] += lambda * jtj[(i, i)].max(f64::MIN_POSITIVE);
            }
            let Some(step) = damped.cholesky().map(|ch| ch.solve(&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let candidate = p + step;
            let trial = simulate(t, &candidate, mass_eff);
            let trial_cost = sum_of_squares(&trial.speed, v);
            if trial_cost.is_finite() && trial_cost <= cost {
                let converged = cost - trial_cost <= 1e-15 * cost
                    || step
                        .iter()
                        .zip(candidate.iter())
                        .all(|(s, q)| s.abs() <= 1e-12 * q.abs().max(1e-12));
                p = candidate;
                fit = trial;
                cost = trial_cost;
                lambda = (lambda * 0.1).max(1e-12);
                improved = !converged;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    if !cost.is_finite() {
        return Err(MetricsError::NotMeasurable {
            metric: METRIC,
            reason: "the road-load fit diverged".into(),
        });
    }
    let variance = cost / (n - 4) as f64;
    let jtj: Matrix4<f64> = (fit.jacobian.transpose() * &fit.jacobian)
        .fixed_view::<4, 4>(0, 0)
        .into_owned();
    let standard_error = match jtj.try_inverse() {
        Some(covariance) => std::array::from_fn(|i| (variance * covariance[(i, i)]).sqrt()),
        None => [f64::INFINITY; 3],
    };
    Ok(CoastDown {
        a: p[0],
        b: p[1],
        c: p[2],
        standard_error,
        v0: p[3],
        rmse: (cost / n as f64).sqrt(),
        samples: n,
        iterations,
    })
}

/// Regression of `−m dv/dt` (central differences) on `1, v, v²`; `None` if singular.
fn initial_guess(t: &[f64], v: &[f64], mass_eff: f64) -> Option<[f64; 3]> {
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for k in 1..v.len() - 1 {
        let force = -mass_eff * (v[k + 1] - v[k - 1]) / (t[k + 1] - t[k - 1]);
        let basis = Vector3::new(1.0, v[k], v[k] * v[k]);
        normal += basis * basis.transpose();
        rhs += basis * force;
    }
    let solution = normal.cholesky()?.solve(&rhs);
    Some([solution[0], solution[1], solution[2]])
}

/// The model's speed at the sample times and its Jacobian `∂v/∂(A, B, C, v₀)` (n × 4).
struct ModelRun {
    speed: Vec<f64>,
    jacobian: DMatrix<f64>,
}

/// RK4 on the speed and its four sensitivities `s_p = ∂v/∂p`:
/// `ṡ_p = (∂f/∂v) s_p + ∂f/∂p`, `f = −(A + B v + C v²)/m`.
fn simulate(t: &[f64], p: &Vector4<f64>, mass: f64) -> ModelRun {
    let (a, b, c) = (p[0], p[1], p[2]);
    let rate = |y: &[f64; 5]| -> [f64; 5] {
        let v = y[0];
        let dfdv = -(b + 2.0 * c * v) / mass;
        [
            -(a + b * v + c * v * v) / mass,
            dfdv * y[1] - 1.0 / mass,
            dfdv * y[2] - v / mass,
            dfdv * y[3] - v * v / mass,
            dfdv * y[4],
        ]
    };
    let n = t.len();
    let mut y = [p[3], 0.0, 0.0, 0.0, 1.0];
    let mut speed = Vec::with_capacity(n);
    let mut jacobian = DMatrix::zeros(n, 4);
    for k in 0..n {
        if k > 0 {
            let interval = t[k] - t[k - 1];
            let substeps = (interval / MAX_STEP).ceil().max(1.0) as usize;
            let h = interval / substeps as f64;
            for _ in 0..substeps {
                let k1 = rate(&y);
                let k2 = rate(&std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
                let k3 = rate(&std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
                let k4 = rate(&std::array::from_fn(|i| y[i] + h * k3[i]));
                for i in 0..5 {
                    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
        speed.push(y[0]);
        for i in 0..4 {
            jacobian[(k, i)] = y[i + 1];
        }
    }
    ModelRun { speed, jacobian }
}

fn sum_of_squares(model: &[f64], measured: &[f64]) -> f64 {
    model
        .iter()
        .zip(measured)
        .map(|(m, v)| (m - v).powi(2))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 180.0;
    const B: f64 = 6.0;
    const C: f64 = 0.42;
    const MASS: f64 = 1650.0 * 1.04;
    const V0: f64 = 30.0;

    /// The closed-form coast-down for `4 A C > B²`:
    /// `v(t) = (√D tan(θ₀ − √D t / (2 m)) − B) / (2 C)`, `θ₀ = atan((2 C v₀ + B)/√D)`,
    /// `D = 4 A C − B²`, sampled at `dt` down to 0.5 m/s.
    fn run(dt: f64) -> (Vec<f64>, Vec<f64>) {
        let d = (4.0 * A * C - B * B).sqrt();
        let theta0 = ((2.0 * C * V0 + B) / d).atan();
        let speed = |t: f64| (d * (theta0 - d * t / (2.0 * MASS)).tan() - B) / (2.0 * C);
        let (mut t, mut v) = (vec![], vec![]);
        let mut k = 0;
        loop {
            let tk = k as f64 * dt;
            let vk = speed(tk);
            if vk < 0.5 {
                break;
            }
            t.push(tk);
            v.push(vk);
            k += 1;
        }
        (t, v)
    }

    #[test]
    fn recovers_the_road_load_of_an_exact_run() {
        let (t, v) = run(0.1);
        let fit = coast_down(&t, &v, MASS).expect("fit");
        // RK4 at 0.1 s against the closed form: measured 1.3e-14, 8.5e-14, 4.0e-14 relative;
        // tolerance 1e-9.
        assert!((fit.a / A - 1.0).abs() < 1e-9);
        assert!((fit.b / B - 1.0).abs() < 1e-9);
        assert!((fit.c / C - 1.0).abs() < 1e-9);
        assert!((fit.v0 - V0).abs() < 1e-8);
        assert!(fit.rmse < 1e-8);
        assert_eq!(fit.samples, v.iter().filter(|&&s| s >= MIN_SPEED).count());
    }

    #[test]
    fn noisy_run_is_within_its_standard_errors() {
        // Speed-sensor noise: uniform ±0.05 m/s from a fixed linear congruential sequence.
        let (t, v) = run(0.1);
        let mut state: u64 = 12345;
        let noisy: Vec<f64> = v
            .iter()
            .map(|s| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                s + 0.1 * ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            })
            .collect();
        let fit = coast_down(&t, &noisy, MASS).expect("fit");
        let [sa, sb, sc] = fit.standard_error;
        println!(
            "noisy: A {:.2e}, B {:.2e}, C {:.2e} relative error; standard errors {:.2e}, \
             {:.2e}, {:.2e} relative; rmse {:.4} m/s",
            fit.a / A - 1.0,
            fit.b / B - 1.0,
            fit.c / C - 1.0,
            sa / A,
            sb / B,
            sc / C,
            fit.rmse
        );
        // One run with ±0.05 m/s noise: standard errors 0.15 %, 0.8 %, 0.45 % of A, B, C (B is
        // the weakest, nearly collinear with A and C over 1–30 m/s); measured errors 0.23 %,
        // 1.4 %, 0.7 %. Checked: errors within three standard errors, and those below 1 % for
        // A and C, 3 % for B.
        assert!((fit.a - A).abs() < 3.0 * sa && (fit.b - B).abs() < 3.0 * sb);
        assert!((fit.c - C).abs() < 3.0 * sc);
        assert!(sa / A < 1e-2 && sc / C < 1e-2 && sb / B < 3e-2);
        // The residual is the noise: its RMS is 0.1/√12 = 0.0289 m/s.
        assert!((fit.rmse - 0.1 / 12f64.sqrt()).abs() < 2e-3);
    }

    #[test]
    fn coarse_sampling_is_sub_stepped() {
        let (t, v) = run(2.0);
        let fit = coast_down(&t, &v, MASS).expect("fit");
        assert!((fit.a / A - 1.0).abs() < 1e-6 && (fit.c / C - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_runs_are_errors() {
        let (t, v) = run(0.1);
        assert!(matches!(
            coast_down(&t, &v, 0.0),
            Err(MetricsError::InvalidParameter { .. })
        ));
        assert!(matches!(
            coast_down(&t, &v[1..], MASS),
            Err(MetricsError::LengthMismatch { .. })
        ));
        let rising: Vec<f64> = v.iter().rev().copied().collect();
        assert!(matches!(
            coast_down(&t, &rising, MASS),
            Err(MetricsError::NotMeasurable { .. })
        ));
        let flat = vec![20.0; t.len()];
        assert!(matches!(
            coast_down(&t, &flat, MASS),
            Err(MetricsError::NotMeasurable { .. })
        ));
    }
}
