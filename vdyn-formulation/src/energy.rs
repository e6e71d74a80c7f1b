//! Mechanical energy of a model, for conservation checks (needs an evaluation first).

use crate::data::Data;
use crate::model::{ForceKind, Law, Model};

/// `Σ_bodies ½ m v_G² + ½ ωᵀ J ω` from the body velocities of the last evaluation.
pub fn kinetic_energy(model: &Model, data: &Data) -> f64 {
    model
        .bodies
        .iter()
        .zip(&data.bodies)
        .map(|(body, s)| {
            let v = s.velocity_at(&s.com);
            let w = s.angular_velocity();
            0.5 * body.mass * v.norm_squared() + 0.5 * w.dot(&(s.inertia * w))
        })
        .sum()
}

/// Gravity `−Σ m g·g_COM`, linear coordinate springs `offset x + ½ slope x²` (`x = mr q`, so that
/// `−∂V/∂q = −mr F`), point springs `½ k (s − s0)²`, at the pose of the last evaluation. Springs
/// with a table law are not included (their potential would need the integral of the table).
pub fn potential_energy(model: &Model, data: &Data, q: &[f64]) -> f64 {
    let mut v = 0.0;
    for (body, s) in model.bodies.iter().zip(&data.bodies) {
        v -= body.mass * model.gravity.dot(&s.com);
    }
    for force in &model.forces {
        match &force.kind {
            ForceKind::CoordinateSpring {
                coordinate,
                motion_ratio,
                law: Law::Linear { slope, offset },
            } => {
                let x = motion_ratio * q[*coordinate];
                v += offset * x + 0.5 * slope * x * x;
            }
            ForceKind::PointSpringDamper {
                a,
                b,
                stiffness,
                free_length,
                ..
            } => {
                let pos = |p: &crate::model::BodyPoint| match p.body {
                    Some(b) => data.bodies[b].point_position(&p.point),
                    None => p.point,
                };
                let s = (pos(b) - pos(a)).norm();
                v += 0.5 * stiffness * (s - free_length).powi(2);
            }
            _ => {}
        }
    }
    v
}
