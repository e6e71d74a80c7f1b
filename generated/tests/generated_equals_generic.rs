//! Generated == generic (DESIGN §8): `M`, `Q`, `K`, `C` of every generated model against the
//! reference solver at random states, to 1e-12 relative to each matrix's largest entry; and
//! each stage kernel (`mass_matrix`, `generalized_forces`, `tangent_matrices`) against the
//! generated `evaluate` at the same states, bit for bit.

use vdyn_formulation::model::Model;
use vdyn_formulation::{evaluate, Data, InputSample};

/// xorshift64*: deterministic states without a dependency.
struct Random(u64);

impl Random {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        lo + (hi - lo) * (bits as f64 / (1u64 << 53) as f64)
    }
}

/// A random state of a small model: `q` in ±1.2, `q̇` in ±3, inputs ±100 (rates and
/// accelerations ±10).
fn random_state<const NQ: usize, const NI: usize>(
    random: &mut Random,
) -> ([f64; NQ], [f64; NQ], [InputSample; NI]) {
    let q: [f64; NQ] = std::array::from_fn(|_| random.uniform(-1.2, 1.2));
    let qd: [f64; NQ] = std::array::from_fn(|_| random.uniform(-3.0, 3.0));
    let inputs: [InputSample; NI] = std::array::from_fn(|_| InputSample {
        value: random.uniform(-100.0, 100.0),
        rate: random.uniform(-10.0, 10.0),
        accel: random.uniform(-10.0, 10.0),
    });
    (q, qd, inputs)
}

/// A random state of a vehicle near its design pose (which sits on the tyres' static
/// deflection) at 80 km/h ± 2 m/s, wheels (loaded radius `$radius`) rolling with some slip.
macro_rules! vehicle_state {
    ($name:ident, $module:ident, $radius:expr) => {
        fn $name(
            random: &mut Random,
        ) -> (
            [f64; vdyn_generated::$module::NQ],
            [f64; vdyn_generated::$module::NQ],
            [InputSample; vdyn_generated::$module::NI],
        ) {
            use vdyn_generated::$module as g;
            use vdyn_generated::$module::coordinate as c;
            let mut q: [f64; g::NQ] = std::array::from_fn(|_| random.uniform(-0.01, 0.01));
            q[c::X] = random.uniform(-5.0, 5.0);
            q[c::Y] = random.uniform(-1.0, 1.0);
            q[c::GAMMA] = random.uniform(-0.3, 0.3);
            for k in [c::PHI_FL, c::PHI_FR, c::PHI_RL, c::PHI_RR] {
                q[k] = random.uniform(-3.0, 3.0);
            }
            let v = 22.22 + random.uniform(-2.0, 2.0);
            let mut qd: [f64; g::NQ] = std::array::from_fn(|_| random.uniform(-0.1, 0.1));
            // body-fixed forward speed in global axes (yaw γ), some side slip
            qd[c::X] = v * q[c::GAMMA].cos() + random.uniform(-0.5, 0.5);
            qd[c::Y] = v * q[c::GAMMA].sin() + random.uniform(-0.5, 0.5);
            for k in [c::PHI_FL, c::PHI_FR, c::PHI_RL, c::PHI_RR] {
                qd[k] = v / $radius * (1.0 + random.uniform(-0.05, 0.05));
            }
            let inputs: [InputSample; g::NI] = std::array::from_fn(|i| InputSample {
                value: if i == 0 {
                    random.uniform(-1.0, 1.0)
                } else {
                    random.uniform(-200.0, 200.0)
                },
                rate: random.uniform(-1.0, 1.0),
                accel: random.uniform(-1.0, 1.0),
            });
            (q, qd, inputs)
        }
    };
}

vehicle_state!(truck_state, truck, 0.335);
vehicle_state!(car_state, car, 0.30);

fn load(name: &str) -> Model {
    let path = format!("{}/../models/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    vdyn_gen::load_model(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Largest `|a − b|` over the largest `|b|` (1 when `b` is all zero).
fn relative_error(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    diff / if scale > 0.0 { scale } else { 1.0 }
}

macro_rules! generated_equals_generic {
    ($test:ident, $module:ident) => {
        #[test]
        fn $test() {
            use vdyn_generated::$module as g;
            let model = load(stringify!($module));
            assert_eq!(model.nq(), g::NQ);
            assert_eq!(model.inputs.len(), g::NI);
            let mut data = Data::new(&model).expect("a valid model");
            let p = g::Parameters::default();
            let mut random = Random(0x9E37_79B9_7F4A_7C15 ^ g::NQ as u64);
            let mut worst = [0.0_f64; 4];
            for _ in 0..50 {
                let (q, qd, inputs): ([f64; g::NQ], [f64; g::NQ], [InputSample; g::NI]) =
                    random_state(&mut random);
                evaluate(&model, &mut data, 0.0, &q, &qd, &inputs).expect("generic evaluation");
                let mut out = g::Matrices::default();
                g::evaluate(&p, &g::precomputed(&p), &q, &qd, &inputs, &mut out);
                // nalgebra is column-major; the generated arrays are row-major.
                let rows = |m: &[[f64; g::NQ]; g::NQ]| -> Vec<f64> {
                    (0..g::NQ)
                        .flat_map(|c| (0..g::NQ).map(move |r| m[r][c]))
                        .collect()
                };
                let errors = [
                    relative_error(&rows(&out.mass), data.mass.as_slice()),
                    relative_error(&out.forces, data.forces.as_slice()),
                    relative_error(&rows(&out.stiffness), data.stiffness.as_slice()),
                    relative_error(&rows(&out.damping), data.damping.as_slice()),
                ];
                for (w, e) in worst.iter_mut().zip(errors) {
                    *w = w.max(e);
                }
            }
            eprintln!(
                "{}: max relative error M {:.2e}, Q {:.2e}, K {:.2e}, C {:.2e}",
                stringify!($module),
                worst[0],
                worst[1],
                worst[2],
                worst[3]
            );
            for (what, w) in ["M", "Q", "K", "C"].iter().zip(worst) {
                assert!(w <= 1e-12, "{what}: relative error {w:e}");
            }
        }
    };
}

generated_equals_generic!(pendulum_matrices_equal_generic, pendulum);
generated_equals_generic!(double_pendulum_matrices_equal_generic, double_pendulum);
generated_equals_generic!(floating_tree_matrices_equal_generic, floating_tree);
generated_equals_generic!(prismatic_line_matrices_equal_generic, prismatic_line);
generated_equals_generic!(spring_pendulum_matrices_equal_generic, spring_pendulum);
generated_equals_generic!(quarter_car_matrices_equal_generic, quarter_car);
generated_equals_generic!(roll_bar_axle_matrices_equal_generic, roll_bar_axle);
generated_equals_generic!(roll_bar_point_matrices_equal_generic, roll_bar_point);

/// A parameter changed in the struct changes the generated result like the model's does:
/// a sweep needs no regeneration.
#[test]
fn parameters_are_loads_not_constants() {
    use vdyn_generated::floating_tree as g;
    let mut model = load("floating_tree");
    let mut p = g::Parameters::default();
    p.mass[1] *= 1.7;
    p.inertia[0][1] *= -0.5;
    p.inertia[0][3] *= -0.5;
    model.bodies[1].mass *= 1.7;
    model.bodies[0].inertia[(0, 1)] *= -0.5;
    model.bodies[0].inertia[(1, 0)] *= -0.5;
    let mut data = Data::new(&model).expect("a valid model");
    let q = [0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.05, 0.7, -0.3];
    let qd = [0.5, 0.1, -0.2, 0.3, -0.4, 0.2, 0.1, 2.0, -1.0];
    evaluate(&model, &mut data, 0.0, &q, &qd, &[]).expect("generic evaluation");
    let mut out = g::Matrices::default();
    g::evaluate(&p, &g::precomputed(&p), &q, &qd, &[], &mut out);
    for r in 0..g::NQ {
        for c in 0..g::NQ {
            let (a, b) = (out.mass[r][c], data.mass[(r, c)]);
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "M[{r}][{c}]: {a} vs {b}"
            );
        }
        let (a, b) = (out.forces[r], data.forces[r]);
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "Q[{r}]: {a} vs {b}"
        );
    }
    // The defaults are the unchanged model: they must now disagree.
    let mut unchanged = g::Matrices::default();
    let defaults = g::Parameters::default();
    g::evaluate(
        &defaults,
        &g::precomputed(&defaults),
        &q,
        &qd,
        &[],
        &mut unchanged,
    );
    assert!((unchanged.mass[6][6] - data.mass[(6, 6)]).abs() > 1e-3);
    // `set_parameters` recomputes the parameter-only values: the simulation then evaluates
    // exactly what the kernels give with the new parameters.
    let mut sim =
        g::Simulation::new(defaults, g::Settings::default(), 0.0, q, qd, &[]).expect("initial");
    assert_eq!(sim.matrices, unchanged);
    sim.set_parameters(p.clone()).expect("physical parameters");
    vdyn_formulation::Dynamics::evaluate(&mut sim, &[]).expect("evaluate");
    assert_eq!(sim.matrices, out);
    assert_eq!(sim.parameters().mass, p.mass);
}
generated_equals_generic!(driven_cart_matrices_equal_generic, driven_cart);
generated_equals_generic!(macro_linear_matrices_equal_generic, macro_linear);
generated_equals_generic!(steered_knuckle_matrices_equal_generic, steered_knuckle);

/// A vehicle with its tyres in contact at `$draw` states (the truck's six, the car's four).
/// The tyre elements are runtime calls (`tyre_force::tyre_call`) in the generated code, the
/// same implementation as the generic element; the projection is traced.
macro_rules! vehicle_with_tyres_equals_generic {
    ($test:ident, $module:ident, $draw:ident, $tyres:expr) => {
        #[test]
        fn $test() {
            use vdyn_generated::$module as g;
            let model = load(stringify!($module));
            let mut data = Data::new(&model).expect("a valid model");
            let p = g::Parameters::default();
            let mut random = Random(0x5DEE_CE66_D1CE_4E5B);
            let mut worst = [0.0_f64; 4];
            let mut contacts = 0;
            for _ in 0..50 {
                let (q, qd, inputs) = $draw(&mut random);
                evaluate(&model, &mut data, 0.0, &q, &qd, &inputs).expect("generic evaluation");
                contacts += data.tyres.iter().filter(|t| t.output.in_contact).count();
                let mut out = g::Matrices::default();
                g::evaluate(&p, &g::precomputed(&p), &q, &qd, &inputs, &mut out);
                let rows = |m: &[[f64; g::NQ]; g::NQ]| -> Vec<f64> {
                    (0..g::NQ)
                        .flat_map(|c| (0..g::NQ).map(move |r| m[r][c]))
                        .collect()
                };
                let errors = [
                    relative_error(&rows(&out.mass), data.mass.as_slice()),
                    relative_error(&out.forces, data.forces.as_slice()),
                    relative_error(&rows(&out.stiffness), data.stiffness.as_slice()),
                    relative_error(&rows(&out.damping), data.damping.as_slice()),
                ];
                for (w, e) in worst.iter_mut().zip(errors) {
                    *w = w.max(e);
                }
            }
            let total = 50 * $tyres;
            eprintln!(
                "{} with tyres: {contacts} of {total} tyre contacts; max relative error M {:.2e}, \
                 Q {:.2e}, K {:.2e}, C {:.2e}",
                stringify!($module),
                worst[0],
                worst[1],
                worst[2],
                worst[3]
            );
            assert!(
                3 * contacts >= 2 * total,
                "most tyres must be in contact: {contacts}"
            );
            for (what, w) in ["M", "Q", "K", "C"].iter().zip(worst) {
                assert!(w <= 1e-12, "{what}: relative error {w:e}");
            }
        }
    };
}

vehicle_with_tyres_equals_generic!(
    truck_with_tyres_matrices_equal_generic,
    truck,
    truck_state,
    6
);
vehicle_with_tyres_equals_generic!(car_with_tyres_matrices_equal_generic, car, car_state, 4);

/// Each stage kernel at 50 random states (`$draw`): the entries it owns are bit-identical to
/// `evaluate`'s, every other entry of the matrices keeps what it held before the call.
macro_rules! stages_equal_evaluate {
    ($test:ident, $module:ident, $draw:ident) => {
        #[test]
        fn $test() {
            use vdyn_generated::$module as g;
            let p = g::Parameters::default();
            let pre = g::precomputed(&p);
            let mut random = Random(0xD1B5_4A32_D192_ED03 ^ g::NQ as u64);
            // A NaN with a payload no kernel computes: an entry holding it was not written.
            let sentinel = f64::from_bits(0x7FF8_0000_DEAD_BEEF);
            let untouched = || g::Matrices {
                mass: [[sentinel; g::NQ]; g::NQ],
                forces: [sentinel; g::NQ],
                stiffness: [[sentinel; g::NQ]; g::NQ],
                damping: [[sentinel; g::NQ]; g::NQ],
            };
            let bits = |m: &g::Matrices| -> Vec<u64> {
                m.mass
                    .iter()
                    .flatten()
                    .chain(&m.forces)
                    .chain(m.stiffness.iter().flatten())
                    .chain(m.damping.iter().flatten())
                    .map(|x| x.to_bits())
                    .collect()
            };
            let mut written = [0_usize; 3];
            for _ in 0..50 {
                let (q, qd, inputs): ([f64; g::NQ], [f64; g::NQ], [InputSample; g::NI]) =
                    $draw(&mut random);
                let mut full = untouched();
                g::evaluate(&p, &pre, &q, &qd, &inputs, &mut full);
                let mut expected = [untouched(), untouched(), untouched()];
                expected[0].mass = full.mass;
                expected[1].forces = full.forces;
                expected[2].stiffness = full.stiffness;
                expected[2].damping = full.damping;
                let mut stages = [untouched(), untouched(), untouched()];
                g::mass_matrix(&p, &pre, &q, &qd, &inputs, &mut stages[0]);
                g::generalized_forces(&p, &pre, &q, &qd, &inputs, &mut stages[1]);
                g::tangent_matrices(&p, &pre, &q, &qd, &inputs, &mut stages[2]);
                let none = bits(&untouched());
                for (k, name) in ["mass_matrix", "generalized_forces", "tangent_matrices"]
                    .iter()
                    .enumerate()
                {
                    let (got, want) = (bits(&stages[k]), bits(&expected[k]));
                    if let Some(i) = (0..got.len()).find(|&i| got[i] != want[i]) {
                        panic!(
                            "{}::{name}: entry {i} (M, Q, K, C flattened) is {:e}, evaluate {:e}",
                            stringify!($module),
                            f64::from_bits(got[i]),
                            f64::from_bits(want[i])
                        );
                    }
                    written[k] += got.iter().zip(&none).filter(|(a, b)| a != b).count();
                }
            }
            eprintln!(
                "{}: stage kernels bit-identical to evaluate at 50 states ({} M, {} Q, {} K+C \
                 entries written in all)",
                stringify!($module),
                written[0],
                written[1],
                written[2]
            );
            // every model has a mass matrix and forces: the comparison is not vacuous
            assert!(written[0] > 0 && written[1] > 0, "{written:?}");
        }
    };
}

stages_equal_evaluate!(pendulum_stages_equal_evaluate, pendulum, random_state);
stages_equal_evaluate!(
    double_pendulum_stages_equal_evaluate,
    double_pendulum,
    random_state
);
stages_equal_evaluate!(
    spring_pendulum_stages_equal_evaluate,
    spring_pendulum,
    random_state
);
stages_equal_evaluate!(
    prismatic_line_stages_equal_evaluate,
    prismatic_line,
    random_state
);
stages_equal_evaluate!(
    macro_linear_stages_equal_evaluate,
    macro_linear,
    random_state
);
stages_equal_evaluate!(driven_cart_stages_equal_evaluate, driven_cart, random_state);
stages_equal_evaluate!(quarter_car_stages_equal_evaluate, quarter_car, random_state);
stages_equal_evaluate!(
    roll_bar_axle_stages_equal_evaluate,
    roll_bar_axle,
    random_state
);
stages_equal_evaluate!(
    roll_bar_point_stages_equal_evaluate,
    roll_bar_point,
    random_state
);
stages_equal_evaluate!(
    floating_tree_stages_equal_evaluate,
    floating_tree,
    random_state
);
stages_equal_evaluate!(
    steered_knuckle_stages_equal_evaluate,
    steered_knuckle,
    random_state
);
stages_equal_evaluate!(truck_stages_equal_evaluate, truck, truck_state);
stages_equal_evaluate!(car_stages_equal_evaluate, car, car_state);
