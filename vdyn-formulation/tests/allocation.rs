//! `evaluate` and a time step do not allocate once `Data` exists (a counting global allocator;
//! this file holds one test so no other test thread allocates meanwhile).

mod common;

use common::{floating_tree, table_2d, v3};
use vdyn_formulation::model::{JointKind, MacroJoint, SignalMap, MACRO_TABLE_OUTPUTS};
use vdyn_formulation::{evaluate, step, Data, InputSample, State};

#[path = "../../vdyn-runtime/tests/support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;

#[test]
fn evaluate_and_step_do_not_allocate() {
    // Every element kind and a steered macro-joint.
    let mut b = floating_tree();
    let swa = b.input("swa");
    let torque = b.input("torque");
    b.signal("steer", swa, SignalMap::Gain(0.0625));
    let knuckle = b.body(
        "knuckle",
        20.0,
        [0.0, 0.05, 0.0],
        [0.5, 0.4, 0.5, 0.01, 0.0, 0.0],
    );
    let table = table_2d(
        [("z", -0.3, 0.1, 7), ("d", -0.5, 0.1, 11)],
        &MACRO_TABLE_OUTPUTS,
        |z, d| vec![0.01 * d, 0.8 + 0.02 * z, z, 0.03 * z, 0.01 * d, d],
    );
    b.joint(
        "suspension",
        Some(0),
        knuckle,
        JointKind::Macro(MacroJoint {
            dofs: 1,
            rheonomic: Some(0),
            table,
        }),
    );
    b.coordinate_spring("spring", 9, 1.0, 3.0e4, 0.0);
    b.coordinate_damper("damper", 9, 1.0, 2.0e3);
    b.point_spring(
        "link",
        Some(0),
        v3(0.3, 0.2, 0.5),
        Some(2),
        v3(0.4, -0.1, 0.2),
        3.0e4,
        1.2e3,
        0.4,
    );
    b.force(
        "drive",
        vdyn_formulation::model::ForceKind::WheelTorque {
            joint: 3,
            input: torque,
        },
    );
    b.force(
        "aero",
        vdyn_formulation::model::ForceKind::Aero {
            body: 0,
            point: v3(-1.5, 0.0, 1.2),
            cd: 0.7,
            area: 3.8,
            air_density: 1.2,
        },
    );
    let model = b.build();
    let mut data = Data::new(&model).unwrap();
    let mut q = vec![0.1; model.nq()];
    q[9] = 0.05;
    let mut qd = vec![0.2; model.nq()];
    qd[0] = 20.0;
    let inputs = [
        InputSample {
            value: 0.5,
            rate: 2.0,
            accel: 1.0,
        },
        InputSample::constant(100.0),
    ];
    let mut state = State::initial(&model, &mut data, 0.0, &q, &qd, &inputs).unwrap();
    let before = allocations();
    evaluate(&model, &mut data, 0.0, &q, &qd, &inputs).unwrap();
    for _ in 0..10 {
        step(&model, &mut data, &mut state, &inputs).unwrap();
    }
    let after = allocations();
    assert_eq!(
        after - before,
        0,
        "evaluate and step allocated {} times",
        after - before
    );
}
