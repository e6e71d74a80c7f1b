//! Static equilibrium (DESIGN §3 "settle"): Newton on `Q(q) = 0` over the free coordinates at
//! held velocities, with `K = −∂Q/∂q` as Jacobian and a backtracking line search; where `K` is
//! singular or gives no descent (gravity's stiffness is neglected in `K`), the iteration falls
//! back to a central finite-difference Jacobian of `Q` for that iteration. Start-up code: it
//! allocates its small reduced matrices.

use nalgebra::{DMatrix, DVector};

use crate::data::Data;
use crate::error::SolverError;
use crate::evaluate::evaluate;
use crate::linear_solve::{lu_factor, lu_solve};
use crate::model::Model;
use crate::signal::InputSample;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleOptions {
    /// Converged when `max |Q_free| ≤ tolerance · W`, `W = max(Σ m |g|, 1 N)` the model's
    /// weight (so the bound is relative and reachable in floating point for a truck as for a
    /// toy model).
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Time passed to the evaluations.
    pub t: f64,
}

impl Default for SettleOptions {
    fn default() -> Self {
        SettleOptions {
            tolerance: 1.0e-10,
            max_iterations: 100,
            t: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// The equilibrium coordinates (held ones unchanged).
    pub q: DVector<f64>,
    pub iterations: usize,
    /// `max |Q_free|` at `q`.
    pub residual_norm: f64,
}

/// Brings the coordinates with `free[k]` to static equilibrium `Q_k = 0` at velocities `qd`
/// (held) and fixed inputs, starting from `q0`. Afterwards `data` holds the evaluation at the
/// equilibrium.
pub fn settle(
    model: &Model,
    data: &mut Data,
    q0: &[f64],
    qd: &[f64],
    inputs: &[InputSample],
    free: &[bool],
    options: &SettleOptions,
) -> Result<Settled, SolverError> {
    let nq = model.nq();
    if free.len() != nq {
        return Err(SolverError::Dimension {
            what: "free",
            expected: nq,
            found: free.len(),
        });
    }
    let index: Vec<usize> = (0..nq).filter(|&k| free[k]).collect();
    let nf = index.len();
    let t = options.t;
    let weight: f64 = model.bodies.iter().map(|b| b.mass).sum::<f64>() * model.gravity.norm();
    let tolerance = options.tolerance * weight.max(1.0);
    let mut q = DVector::from_column_slice(q0);
    // Q over the free coordinates, its max norm and the 2-norm merit.
    let reduced = |data: &Data| DVector::from_iterator(nf, index.iter().map(|&k| data.forces[k]));
    let worst = |r: &DVector<f64>| {
        let mut w = (0.0_f64, 0usize);
        for (i, x) in r.iter().enumerate() {
            if x.abs() >= w.0 {
                w = (x.abs(), i);
            }
        }
        w
    };
    let fail = |iterations: usize, r: &DVector<f64>, reason: String| {
        let (residual, i) = worst(r);
        SolverError::SettleFailed {
            iterations,
            residual,
            coordinate: index
                .get(i)
                .map(|&k| model.coordinates[k].name.clone())
                .unwrap_or_default(),
            tolerance,
            reason,
        }
    };
    evaluate(model, data, t, q.as_slice(), qd, inputs)?;
    let mut r = reduced(data);
    let mut pivots = vec![0; nf];
    for iteration in 0..options.max_iterations {
        if worst(&r).0 <= tolerance {
            return Ok(Settled {
                q,
                iterations: iteration,
                residual_norm: worst(&r).0,
            });
        }
        let merit = r.norm();
        let stiffness = DMatrix::from_fn(nf, nf, |a, b| data.stiffness[(index[a], index[b])]);
        let mut accepted = false;
        for use_fd in [false, true] {
            let mut jac = if use_fd {
                finite_difference_stiffness(model, data, &q, qd, inputs, &index, t)?
            } else {
                stiffness.clone()
            };
            if lu_factor(&mut jac, &mut pivots).is_err() {
                continue;
            }
            // K Δ = Q (Newton on Q = 0 with ∂Q/∂q = −K)
            let mut delta = r.clone();
            lu_solve(&jac, &pivots, &mut delta);
            if delta.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let mut alpha = 1.0;
            for _ in 0..30 {
                let mut trial = q.clone();
                for (a, &k) in index.iter().enumerate() {
                    trial[k] += alpha * delta[a];
                }
                if evaluate(model, data, t, trial.as_slice(), qd, inputs).is_ok() {
                    let rt = reduced(data);
                    if rt.norm() < (1.0 - 1e-4 * alpha) * merit {
                        q = trial;
                        r = rt;
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if accepted {
                break;
            }
        }
        if !accepted {
            evaluate(model, data, t, q.as_slice(), qd, inputs)?;
            return Err(fail(
                iteration,
                &r,
                "no descent direction: the line search failed with both K and a finite-difference Jacobian".into(),
            ));
        }
    }
    if worst(&r).0 <= tolerance {
        return Ok(Settled {
            q,
            iterations: options.max_iterations,
            residual_norm: worst(&r).0,
        });
    }
    Err(fail(options.max_iterations, &r, String::new()))
}

/// `−∂Q_free/∂q_free` by central differences (the fallback Jacobian); leaves `data` evaluated
/// at `q`.
fn finite_difference_stiffness(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qd: &[f64],
    inputs: &[InputSample],
    index: &[usize],
    t: f64,
) -> Result<DMatrix<f64>, SolverError> {
    let nf = index.len();
    let mut jac = DMatrix::zeros(nf, nf);
    let mut trial = q.clone();
    for (b, &k) in index.iter().enumerate() {
        let h = 1e-6 * (1.0 + q[k].abs());
        trial[k] = q[k] + h;
        evaluate(model, data, t, trial.as_slice(), qd, inputs)?;
        let plus: Vec<f64> = index.iter().map(|&i| data.forces[i]).collect();
        trial[k] = q[k] - h;
        evaluate(model, data, t, trial.as_slice(), qd, inputs)?;
        for (a, &i) in index.iter().enumerate() {
            jac[(a, b)] = -(plus[a] - data.forces[i]) / (2.0 * h);
        }
        trial[k] = q[k];
    }
    evaluate(model, data, t, q.as_slice(), qd, inputs)?;
    Ok(jac)
}
