//! Generated step == generic step (DESIGN §8): whole trajectories of the trapezoidal Newton
//! driver, the generated `Simulation::step` (static-pattern LDLᵀ) against
//! `vdyn_formulation::step` (dense LU with pivoting), to 1e-9 on every coordinate and rate.

use vdyn_formulation::model::Model;
use vdyn_formulation::{step, Data, InputSample, State};

fn load(name: &str) -> Model {
    let path = format!("{}/../models/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    vdyn_gen::load_model(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

macro_rules! trajectory_equals_generic {
    ($test:ident, $module:ident, $seconds:expr, $q0:expr, $qd0:expr) => {
        #[test]
        fn $test() {
            use vdyn_generated::$module as g;
            let model = load(stringify!($module));
            let mut data = Data::new(&model).expect("a valid model");
            let q0: [f64; g::NQ] = $q0;
            let qd0: [f64; g::NQ] = $qd0;
            // A wheel torque (the only input kind of these models) as a slow sine.
            let inputs_at = |t: f64| -> [InputSample; g::NI] {
                std::array::from_fn(|i| InputSample {
                    value: 5.0 * (t * (1.0 + i as f64)).sin(),
                    rate: 5.0 * (1.0 + i as f64) * (t * (1.0 + i as f64)).cos(),
                    accel: 0.0,
                })
            };
            let mut generic = State::initial(&model, &mut data, 0.0, &q0, &qd0, &inputs_at(0.0))
                .expect("initial");
            let mut generated = g::Simulation::new(
                g::Parameters::default(),
                g::Settings::default(),
                0.0,
                q0,
                qd0,
                &inputs_at(0.0),
            )
            .expect("initial");
            let steps = ($seconds / model.integrator.dt).round() as usize;
            let mut worst = 0.0_f64;
            let mut iterations = 0;
            for _ in 0..steps {
                let inputs = inputs_at(generic.t + model.integrator.dt);
                let a = step(&model, &mut data, &mut generic, &inputs).expect("generic step");
                let b = generated.step(&inputs).expect("generated step");
                assert_eq!(a.converged, b.converged);
                iterations += b.iterations;
                for k in 0..g::NQ {
                    let scale = 1.0 + generic.q[k].abs().max(generic.qd[k].abs());
                    let e = (generated.state.q[k] - generic.q[k])
                        .abs()
                        .max((generated.state.qd[k] - generic.qd[k]).abs())
                        / scale;
                    worst = worst.max(e);
                }
            }
            eprintln!(
                "{}: {} steps, {} Newton iterations, max error {:.2e}",
                stringify!($module),
                steps,
                iterations,
                worst
            );
            assert!(worst <= 1e-9, "trajectory error {worst:e}");
            assert!((generated.state.t - generic.t).abs() < 1e-12);
        }
    };
}

trajectory_equals_generic!(pendulum_trajectory, pendulum, 3.0, [0.8], [0.0]);
trajectory_equals_generic!(
    double_pendulum_trajectory,
    double_pendulum,
    2.0,
    [0.6, -0.4],
    [0.0, 1.0]
);
trajectory_equals_generic!(
    floating_tree_trajectory,
    floating_tree,
    2.0,
    [0.0, 0.0, 1.0, 0.1, -0.2, 0.3, 0.05, 0.3, -0.2],
    [1.0, 0.0, 0.5, 0.2, 0.1, -0.3, 0.0, 4.0, 0.5]
);
trajectory_equals_generic!(
    prismatic_line_trajectory,
    prismatic_line,
    3.0,
    [0.05],
    [0.0]
);
trajectory_equals_generic!(
    spring_pendulum_trajectory,
    spring_pendulum,
    3.0,
    [0.5, 0.02],
    [0.0, 0.1]
);
trajectory_equals_generic!(
    quarter_car_trajectory,
    quarter_car,
    3.0,
    [0.02, -0.01],
    [0.0, 0.0]
);
trajectory_equals_generic!(
    driven_cart_trajectory,
    driven_cart,
    3.0,
    [0.1, 0.0],
    [0.5, 0.0]
);
trajectory_equals_generic!(macro_linear_trajectory, macro_linear, 3.0, [0.05], [0.0]);
// Pushed from s = 0.9 at 10 m/s: the block leaves its table's range [-1, 1] (to s ≈ 1.3) and
// both solvers continue the table linearly (DESIGN §3), with the same numbers.
trajectory_equals_generic!(
    macro_linear_beyond_its_table_trajectory,
    macro_linear,
    1.0,
    [0.9],
    [10.0]
);
trajectory_equals_generic!(
    steered_knuckle_trajectory,
    steered_knuckle,
    3.0,
    [0.0, 0.02, 0.0],
    [0.0, 0.0, 5.0]
);

/// Both solvers behind the model trait: a driver written against `Dynamics` runs either.
#[test]
fn generic_and_generated_run_behind_the_model_trait() {
    use vdyn_formulation::{Dynamics, GenericSimulation};
    use vdyn_generated::spring_pendulum as g;
    let (q0, qd0) = ([0.5, 0.02], [0.0, 0.1]);
    let mut solvers: Vec<Box<dyn Dynamics>> = vec![
        Box::new(
            GenericSimulation::new(load("spring_pendulum"), 0.0, &q0, &qd0, &[]).expect("generic"),
        ),
        Box::new(
            g::Simulation::new(
                g::Parameters::default(),
                g::Settings::default(),
                0.0,
                q0,
                qd0,
                &[],
            )
            .expect("generated"),
        ),
    ];
    for solver in solvers.iter_mut() {
        for _ in 0..500 {
            solver.step(&[]).expect("step");
        }
        assert!(
            solver.step(&[InputSample::default()]).is_err(),
            "wrong input count accepted"
        );
    }
    assert!((solvers[0].time() - 0.5).abs() < 1e-12);
    let mut matrices = [[0.0; 4], [0.0; 4]];
    let mut forces = [[0.0; 2], [0.0; 2]];
    for (k, solver) in solvers.iter_mut().enumerate() {
        // a step leaves its last iterate's matrices: evaluate at the accepted state
        solver.evaluate(&[]).expect("evaluate");
        assert!(solver.evaluate(&[InputSample::default()]).is_err());
        let (mut kk, mut cc) = ([0.0; 4], [0.0; 4]);
        solver
            .matrices(&mut matrices[k], &mut forces[k], &mut kk, &mut cc)
            .expect("buffers of the right size");
        assert!(solver
            .matrices(&mut [0.0; 3], &mut forces[k].clone(), &mut kk, &mut cc)
            .is_err());
    }
    for i in 0..2 {
        assert!((solvers[0].q()[i] - solvers[1].q()[i]).abs() < 1e-9);
        assert!((forces[0][i] - forces[1][i]).abs() < 1e-9 * (1.0 + forces[0][i].abs()));
    }
    for i in 0..4 {
        assert!((matrices[0][i] - matrices[1][i]).abs() < 1e-9);
    }
}

/// The truck on its six tyres: 2 s straight at 80 km/h from the design pose (wheels rolling
/// at v / 0.335 m), no inputs; it settles on its suspension while the tyres' slips relax.
#[test]
fn truck_with_tyres_trajectory() {
    use vdyn_generated::truck as g;
    use vdyn_generated::truck::coordinate as c;
    let model = load("truck");
    let mut data = Data::new(&model).expect("a valid model");
    let q0 = [0.0; g::NQ];
    let mut qd0 = [0.0; g::NQ];
    qd0[c::X] = 22.22;
    for k in [c::PHI_FL, c::PHI_FR, c::PHI_RL, c::PHI_RR] {
        qd0[k] = 22.22 / 0.335;
    }
    let inputs = [InputSample::default(); g::NI];
    let mut generic = State::initial(&model, &mut data, 0.0, &q0, &qd0, &inputs).expect("initial");
    let mut generated = g::Simulation::new(
        g::Parameters::default(),
        g::Settings::default(),
        0.0,
        q0,
        qd0,
        &inputs,
    )
    .expect("initial");
    let steps = (2.0 / model.integrator.dt).round() as usize;
    let mut worst = 0.0_f64;
    for _ in 0..steps {
        let a = step(&model, &mut data, &mut generic, &inputs).expect("generic step");
        let b = generated.step(&inputs).expect("generated step");
        assert_eq!(a.converged, b.converged);
        for k in 0..g::NQ {
            let scale = 1.0 + generic.q[k].abs().max(generic.qd[k].abs());
            let e = (generated.state.q[k] - generic.q[k])
                .abs()
                .max((generated.state.qd[k] - generic.qd[k]).abs())
                / scale;
            worst = worst.max(e);
        }
    }
    assert!(
        data.tyres.iter().all(|t| t.output.in_contact),
        "all tyres on the road"
    );
    eprintln!(
        "truck with tyres: {steps} steps, x = {:.3} m, z = {:.4} m, max error {worst:.2e}",
        generic.q[c::X],
        generic.q[c::Z]
    );
    assert!(worst <= 1e-9, "trajectory error {worst:e}");
}
