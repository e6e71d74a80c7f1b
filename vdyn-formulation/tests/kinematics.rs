//! Point velocities, accelerations and velocity Jacobians from the forward pass against finite
//! differences of the poses along `q(t) = q + q̇ t + ½ q̈ t²`.

mod common;

use common::{floating_tree, relative_error, v3, Rng};
use vdyn_formulation::data::{point_acceleration, point_velocity_jacobian};
use vdyn_formulation::kinematics::{forward_positions, BodyPose};
use vdyn_formulation::nalgebra::{DMatrix, DVector, Vector3};
use vdyn_formulation::{evaluate, Data};

#[test]
fn point_velocity_acceleration_and_jacobian() {
    let model = floating_tree().build();
    let mut data = Data::new(&model).unwrap();
    let mut rng = Rng::new(41);
    let local = v3(0.3, -0.2, 0.15);
    for _ in 0..5 {
        let q = rng.vector(9, 1.0);
        let qd = rng.vector(9, 2.0);
        let qdd = rng.vector(9, 3.0);
        evaluate(&model, &mut data, 0.0, &q, &qd, &[]).unwrap();
        for body in 0..model.bodies.len() {
            let at = |t: f64| -> Vector3<f64> {
                let x: Vec<f64> = (0..9)
                    .map(|k| q[k] + qd[k] * t + 0.5 * qdd[k] * t * t)
                    .collect();
                let mut poses = vec![BodyPose::default(); model.bodies.len()];
                forward_positions(&model, &x, &[], &mut poses).unwrap();
                poses[body].position + poses[body].rotation * local
            };
            let h = 1e-3;
            // 4th-order central differences.
            let v_fd = (at(-2.0 * h) - at(2.0 * h) + (at(h) - at(-h)) * 8.0) / (12.0 * h);
            let a_fd = (-at(-2.0 * h) - at(2.0 * h) + (at(h) + at(-h)) * 16.0 - at(0.0) * 30.0)
                / (12.0 * h * h);
            let v = data.bodies[body].point_velocity(&local);
            let a = point_acceleration(&model, &data, body, &local, &qdd);
            assert!(
                relative_error(v.as_slice(), v_fd.as_slice()) < 1e-9,
                "velocity of body {body}"
            );
            assert!(
                relative_error(a.as_slice(), a_fd.as_slice()) < 1e-6,
                "acceleration of body {body}"
            );
            let mut jac = DMatrix::zeros(3, 9);
            let r = data.bodies[body].point_position(&local);
            point_velocity_jacobian(&model, &data, Some(body), &r, &mut jac);
            let v_j = &jac * DVector::from_column_slice(&qd);
            assert!(
                relative_error(v_j.as_slice(), v.as_slice()) < 1e-13,
                "Jacobian of body {body}"
            );
        }
    }
}
