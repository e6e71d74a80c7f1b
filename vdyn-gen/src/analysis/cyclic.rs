//! Cyclic coordinates (DESIGN §4): the spin angle of an axisymmetric wheel appears in no
//! expression of `M`, `Q`, `K` or `C` (only its rate does), so generated code need not carry
//! it through the kinematics.
//!
//! A revolute coordinate is cyclic when its child body is a leaf (nothing hangs from it),
//! is axisymmetric about the joint axis (COM on the axis; the axis a principal axis of
//! inertia with equal moments about every perpendicular direction), and no force element
//! reads the pose of that body other than through a point on the axis (a tyre sees only the
//! wheel centre and axis), nor the spin angle itself (a wheel torque is a pure torque about
//! the axis; a damper reads only the rate): what an element reads is its `dependencies`.

use vdyn_formulation::forces::Points;
use vdyn_formulation::model::{CoordinateId, JointKind, Model};

/// Relative tolerance on the symmetry conditions, in units of the body's inertia trace (or
/// of the COM offset's scale, 1 m).
const SYMMETRY_TOLERANCE: f64 = 1e-12;

pub fn cyclic_coordinates(model: &Model) -> Vec<CoordinateId> {
    let mut cyclic = Vec::new();
    for (j, joint) in model.joints.iter().enumerate() {
        let JointKind::Revolute { axis, .. } = &joint.kind else {
            continue;
        };
        let body = joint.child;
        if model.joints.iter().any(|k| k.parent == Some(body)) {
            continue;
        }
        let b = &model.bodies[body];
        // At q = 0 the child axes equal the parent's, and a rotation about `axis` keeps it:
        // the axis has the same components in the child frame.
        let com_on_axis = b.com.cross(axis).norm() <= SYMMETRY_TOLERANCE * (1.0 + b.com.norm());
        let scale = b.inertia.trace().abs().max(f64::MIN_POSITIVE);
        let along = b.inertia * axis;
        let axis_principal = (along - axis * axis.dot(&along)).norm() <= SYMMETRY_TOLERANCE * scale;
        // Isotropic about the axis: J = a ā āᵀ + p (I - ā āᵀ) for some a, p.
        let axial = axis.dot(&along);
        let perpendicular = (b.inertia.trace() - axial) / 2.0;
        let projector = nalgebra::Matrix3::identity() - axis * axis.transpose();
        let model_tensor = axis * axis.transpose() * axial + projector * perpendicular;
        let isotropic = (b.inertia - model_tensor).norm() <= SYMMETRY_TOLERANCE * scale;
        let coordinates = joint.coordinates();
        let read_by_force = model.forces.iter().any(|f| {
            let reads = f.kind.dependencies(model);
            // A coordinate law on the spin angle itself (not only its rate) puts the angle in Q.
            let on_angle = reads.coordinate_values
                && reads.coordinates.iter().any(|c| coordinates.contains(c));
            let on_pose = match reads.points {
                Points::None => false,
                Points::Between(a, b) => a == Some(body) || b == Some(body),
                // A point off the axis (a tyre centre, an aero point) would turn with the wheel.
                Points::On { body: on, point } => {
                    on == body
                        && point.cross(axis).norm() > SYMMETRY_TOLERANCE * (1.0 + point.norm())
                }
            };
            on_angle || on_pose
        });
        if com_on_axis && axis_principal && isotropic && !read_by_force {
            cyclic.extend(model.joints[j].coordinates());
        }
    }
    cyclic
}
