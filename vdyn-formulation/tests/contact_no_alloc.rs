//! A time step with tyre elements (single-point with slip relaxation, enveloping) does not
//! allocate once `Data` exists (a counting global allocator; one test in this file so no
//! other test thread allocates meanwhile).

mod common;

use std::path::PathBuf;

use common::{v3, Builder};
use vdyn_formulation::model::{ContactMethod, ForceKind, TyreElement, TyreSide};
use vdyn_formulation::road::RoadConfig;
use vdyn_formulation::tyre::UseMode;
use vdyn_formulation::{step, Data, State};

#[path = "../../vdyn-runtime/tests/support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;

#[test]
fn step_with_tyres_does_not_allocate() {
    let tir =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/tyres/truck_195_75R16C.tir");
    let mut b = Builder::new();
    let sled = b.body(
        "sled",
        2000.0,
        [0.0; 3],
        [100.0, 100.0, 100.0, 0.0, 0.0, 0.0],
    );
    let hub = b.body("hub", 400.0, [0.0; 3], [10.0, 10.0, 10.0, 0.0, 0.0, 0.0]);
    let wheel = b.body("wheel", 40.0, [0.0; 3], [1.6, 2.4, 1.6, 0.0, 0.0, 0.0]);
    b.prismatic("slide", None, sled, v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    b.prismatic(
        "heave",
        Some(sled),
        hub,
        v3(0.0, 0.0, 0.0),
        v3(0.0, 0.0, 1.0),
    );
    let spin = b.revolute(
        "spin",
        Some(hub),
        wheel,
        v3(0.0, 0.0, 0.0),
        v3(0.0, 1.0, 0.0),
    );
    for (name, y, contact, relaxation, side) in [
        (
            "outer",
            0.12,
            ContactMethod::SinglePoint,
            true,
            TyreSide::Left,
        ),
        (
            "inner",
            -0.12,
            ContactMethod::Enveloping,
            false,
            TyreSide::Right,
        ),
    ] {
        b.force(
            name,
            ForceKind::Tyre(TyreElement {
                wheel,
                spin_joint: spin,
                tir: tir.clone(),
                offset: v3(0.0, y, 0.0),
                side,
                contact,
                use_mode: UseMode::from_code(211).unwrap(),
                relaxation,
            }),
        );
    }
    let mut model = b.build();
    model.road = RoadConfig::bump(1.0, 0.5, 0.02);
    let mut data = Data::new(&model).unwrap();
    let rl = 0.349 - 0.013;
    let q = [0.9, rl, 0.0];
    let qd = [8.0, 0.0, 8.0 * 1.02 / rl];
    let mut state = State::initial(&model, &mut data, 0.0, &q, &qd, &[]).unwrap();
    let before = allocations();
    for _ in 0..50 {
        step(&model, &mut data, &mut state, &[]).unwrap();
    }
    let after = allocations();
    assert!(data
        .tyres
        .iter()
        .all(|t| t.output.in_contact && t.output.fz > 1000.0));
    assert_eq!(
        after - before,
        0,
        "the steps allocated {} times",
        after - before
    );
}
