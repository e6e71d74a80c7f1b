//! The brute-force evaluation of `M` and `Q` (DESIGN §8). It shares no code with the recursion:
//! only the pose function `forward_positions` is used; every Jacobian, velocity and bias
//! acceleration comes from 6th-order central differences of poses.

use vdyn_formulation::kinematics::{forward_positions, BodyPose};
use vdyn_formulation::math::vee;
use vdyn_formulation::model::Model;
use vdyn_formulation::nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use vdyn_formulation::InputSample;

/// 6th-order central weights for the first derivative at offsets −3..3 (times 1/h).
const FIRST: [f64; 7] = [
    -1.0 / 60.0,
    3.0 / 20.0,
    -3.0 / 4.0,
    0.0,
    3.0 / 4.0,
    -3.0 / 20.0,
    1.0 / 60.0,
];
/// 6th-order central weights for the second derivative (times 1/h²).
const SECOND: [f64; 7] = [
    1.0 / 90.0,
    -3.0 / 20.0,
    3.0 / 2.0,
    -49.0 / 18.0,
    3.0 / 2.0,
    -3.0 / 20.0,
    1.0 / 90.0,
];

/// COM positions and rotations of every body.
fn com_poses(model: &Model, q: &[f64], signals: &[f64]) -> Vec<(Vector3<f64>, Matrix3<f64>)> {
    let mut poses = vec![BodyPose::default(); model.bodies.len()];
    forward_positions(model, q, signals, &mut poses).expect("poses");
    poses
        .iter()
        .zip(&model.bodies)
        .map(|(p, b)| (p.position + p.rotation * b.com, p.rotation))
        .collect()
}

/// Weighted sums of poses along `x(s)` for a stencil.
fn derivative(
    weights: &[f64; 7],
    scale: f64,
    pose_at: &dyn Fn(f64) -> Vec<(Vector3<f64>, Matrix3<f64>)>,
    h: f64,
) -> Vec<(Vector3<f64>, Matrix3<f64>)> {
    let mut acc: Option<Vec<(Vector3<f64>, Matrix3<f64>)>> = None;
    for (i, w) in weights.iter().enumerate() {
        if *w == 0.0 {
            continue;
        }
        let p = pose_at((i as f64 - 3.0) * h);
        let acc = acc.get_or_insert_with(|| vec![(Vector3::zeros(), Matrix3::zeros()); p.len()]);
        for (a, (x, r)) in acc.iter_mut().zip(p) {
            a.0 += x * (w * scale);
            a.1 += r * (w * scale);
        }
    }
    acc.unwrap_or_default()
}

/// `M = Σ J_vᵀ m J_v + J_ωᵀ J J_ω` and `Q = Σ J_vᵀ (m g − m a_bias) + J_ωᵀ (−ω × Jω − J α_bias)`
/// (gravity only; no force elements) at `q, q̇` and signal samples `δ, δ̇, δ̈`.
pub fn brute_force(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    signals: &[InputSample],
) -> (DMatrix<f64>, DVector<f64>) {
    let nq = model.nq();
    let nb = model.bodies.len();
    let delta: Vec<f64> = signals.iter().map(|s| s.value).collect();
    let base = com_poses(model, q, &delta);
    // Jacobians per coordinate.
    let h = 1e-3;
    let mut jv = vec![DMatrix::<f64>::zeros(3, nq); nb];
    let mut jw = vec![DMatrix::<f64>::zeros(3, nq); nb];
    for k in 0..nq {
        let at = |s: f64| {
            let mut qs = q.to_vec();
            qs[k] += s;
            com_poses(model, &qs, &delta)
        };
        let d = derivative(&FIRST, 1.0 / h, &at, h);
        for b in 0..nb {
            jv[b].set_column(k, &d[b].0);
            jw[b].set_column(k, &vee(&(d[b].1 * base[b].1.transpose())));
        }
    }
    // Motion with q̈ = 0: q(τ) = q + q̇ τ, δ(τ) = δ + δ̇ τ + ½ δ̈ τ².
    let along = |tau: f64| {
        let qs: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + b * tau).collect();
        let ds: Vec<f64> = signals
            .iter()
            .map(|s| s.value + s.rate * tau + 0.5 * s.accel * tau * tau)
            .collect();
        com_poses(model, &qs, &ds)
    };
    let ht = 5e-3;
    let vel = derivative(&FIRST, 1.0 / ht, &along, ht);
    let acc = derivative(&SECOND, 1.0 / (ht * ht), &along, ht);
    let mut m = DMatrix::zeros(nq, nq);
    let mut qv = DVector::zeros(nq);
    for (b, body) in model.bodies.iter().enumerate() {
        let a = base[b].1;
        let j = a * body.inertia * a.transpose();
        let omega = vee(&(vel[b].1 * a.transpose()));
        // ω̇ with q̈ = 0: vee of the skew part of Ä Aᵀ (Ȧ Ȧᵀ is symmetric).
        let alpha = vee(&(acc[b].1 * a.transpose()));
        m += jv[b].transpose() * &jv[b] * body.mass + jw[b].transpose() * j * &jw[b];
        let f = model.gravity * body.mass - acc[b].0 * body.mass;
        let n = -omega.cross(&(j * omega)) - j * alpha;
        qv += jv[b].transpose() * f + jw[b].transpose() * n;
    }
    (m, qv)
}
