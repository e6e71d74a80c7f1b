//! A generated step allocates nothing (DESIGN §5: no heap in the step): a counting global
//! allocator, counting per thread so that parallel tests do not disturb each other.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|a| a.get())
}

#[test]
fn floating_tree_step_does_not_allocate() {
    use vdyn_generated::floating_tree as g;
    let q0 = [0.0, 0.0, 1.0, 0.1, -0.2, 0.3, 0.05, 0.3, -0.2];
    let qd0 = [1.0, 0.0, 0.5, 0.2, 0.1, -0.3, 0.0, 4.0, 0.5];
    let mut sim = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        q0,
        qd0,
        &[],
    )
    .expect("initial");
    // The counter itself works.
    let before = allocations();
    let boxed = std::hint::black_box(Box::new(1.0_f64));
    assert_eq!(allocations(), before + 1);
    drop(boxed);
    let before = allocations();
    let mut iterations = 0;
    for _ in 0..200 {
        iterations += sim.step(&[]).expect("step").iterations;
    }
    assert_eq!(allocations(), before, "a generated step allocated");
    assert!(iterations >= 200);
}

/// Step recovery (substeps after a full step that did not converge) does not allocate either.
#[test]
fn recovered_steps_do_not_allocate() {
    use vdyn_generated::floating_tree as g;
    let q0 = [0.0, 0.0, 1.0, 0.1, -0.2, 0.3, 0.05, 0.3, -0.2];
    let qd0 = [1.0, 0.0, 0.5, 0.2, 0.1, -0.3, 0.0, 4.0, 0.5];
    let mut settings = g::Settings::default();
    // a long step and a tight iteration bound: many full steps fail, their substeps converge
    settings.dt *= 8.0;
    settings.max_iterations = 3;
    let mut sim =
        g::Simulation::new(g::Parameters::default(), settings, 0.0, q0, qd0, &[]).expect("initial");
    let before = allocations();
    let mut recovered = 0;
    for _ in 0..200 {
        recovered += usize::from(sim.step(&[]).expect("step").recovered());
    }
    assert_eq!(allocations(), before, "a recovered step allocated");
    assert!(recovered > 0, "no step was recovered");
}

#[test]
fn quarter_car_step_does_not_allocate() {
    use vdyn_generated::quarter_car as g;
    let mut sim = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        [0.02, -0.01],
        [0.0, 0.0],
        &[],
    )
    .expect("initial");
    let before = allocations();
    for _ in 0..200 {
        sim.step(&[]).expect("step");
    }
    assert_eq!(allocations(), before, "a generated step allocated");
}

/// Table calls (macro-joint, signal map, force laws) do not allocate either.
#[test]
fn steered_knuckle_step_with_tables_does_not_allocate() {
    use vdyn_generated::steered_knuckle as g;
    let inputs = [
        vdyn_formulation::InputSample {
            value: 2.0,
            rate: 1.0,
            accel: 0.0,
        },
        vdyn_formulation::InputSample {
            value: 10.0,
            rate: 0.0,
            accel: 0.0,
        },
    ];
    let mut sim = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        [0.0, 0.02, 0.0],
        [0.0, 0.0, 5.0],
        &inputs,
    )
    .expect("initial");
    let before = allocations();
    for _ in 0..200 {
        sim.step(&inputs).expect("step");
    }
    assert_eq!(allocations(), before, "a generated step allocated");
}

#[test]
fn truck_step_with_tyres_does_not_allocate() {
    use vdyn_generated::truck as g;
    use vdyn_generated::truck::coordinate as c;
    let inputs = [vdyn_formulation::InputSample::default(); g::NI];
    let mut qd = [0.0; g::NQ];
    qd[c::X] = 22.22;
    for k in [c::PHI_FL, c::PHI_FR, c::PHI_RL, c::PHI_RR] {
        qd[k] = 22.22 / 0.335;
    }
    let mut sim = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        [0.0; g::NQ],
        qd,
        &inputs,
    )
    .expect("initial");
    let before = allocations();
    for _ in 0..200 {
        sim.step(&inputs).expect("step");
    }
    assert_eq!(allocations(), before, "a generated step allocated");
}

/// Enveloping contact, slip relaxation states and the cleat road: 200 steps across the cleat.
#[test]
fn tyre_rig_step_does_not_allocate() {
    use vdyn_generated::tyre_rig as g;
    let speed = 40.0 / 3.6;
    let mut sim = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        [1.9, 0.0, 0.0],
        [speed, 0.0, speed / 0.3361],
        &[],
    )
    .expect("initial");
    let before = allocations();
    for _ in 0..200 {
        sim.step(&[]).expect("step");
    }
    assert_eq!(allocations(), before, "a generated step allocated");
    assert!(sim.state.q[g::coordinate::X] > 2.1, "crossed the cleat");
}
