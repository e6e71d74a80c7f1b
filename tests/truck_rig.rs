//! The bundled truck (`models/truck.yaml`) on virtual rigs, on the generic solver: its mass
//! matrix at random states, a four-post rig that checks the spring preloads hold the truck at
//! its design ride height under Table 1's axle loads, and a steering rig for the 20:1 ratio
//! with Ackermann. (Tyre contact is exercised by the tyre and maneuver tests; here the posts
//! replace the tyres so the suspension alone is checked.)

use std::path::PathBuf;

use vdyn_formulation::model::{BodyPoint, Force, ForceKind, Model};
use vdyn_formulation::nalgebra::{DMatrix, Vector3};
use vdyn_formulation::{evaluate, settle, Data, InputSample, SettleOptions};

fn truck() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/truck.yaml");
    vdyn_gen::load_model(&path).expect("models/truck.yaml loads")
}

/// The truck without tyre elements (the rigs below support it otherwise).
fn truck_without_tyres() -> Model {
    let mut model = truck();
    model
        .forces
        .retain(|f| !matches!(f.kind, ForceKind::Tyre(_)));
    model
}

fn coordinate(model: &Model, name: &str) -> usize {
    model
        .coordinate_index(name)
        .unwrap_or_else(|| panic!("truck has coordinate `{name}`"))
}

fn zero_inputs(model: &Model) -> Vec<InputSample> {
    vec![InputSample::constant(0.0); model.inputs.len()]
}

/// Deterministic xorshift64* in [-1, 1).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

#[test]
fn truck_has_fourteen_coordinates_in_joint_order() {
    let model = truck();
    let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "x", "y", "z", "alpha", "beta", "gamma", "zbar_fl", "zbar_fr", "zbar_ra", "alpha_ra",
            "phi_fl", "phi_fr", "phi_rl", "phi_rr"
        ]
    );
    let total: f64 = model.bodies.iter().map(|b| b.mass).sum();
    assert!((total - 3267.0).abs() < 1e-9, "Table 1 test mass: {total}");
}

#[test]
fn truck_mass_matrix_is_symmetric_positive_definite_at_random_states() {
    let model = truck_without_tyres();
    let mut data = Data::new(&model).unwrap();
    let nq = model.nq();
    let mut rng = Rng(0x5eed_7e5c);
    let inputs_base = zero_inputs(&model);
    for _ in 0..50 {
        let mut q = vec![0.0; nq];
        let mut qd = vec![0.0; nq];
        for k in 0..nq {
            let range = match model.coordinates[k].name.as_str() {
                "x" | "y" => 50.0,
                "z" => 0.2,
                "alpha" | "beta" => 0.15,
                "gamma" => 3.0,
                "zbar_fl" | "zbar_fr" | "zbar_ra" => 0.08,
                "alpha_ra" => 0.1,
                _ => 10.0, // spin angles
            };
            q[k] = range * rng.uniform();
            qd[k] = 2.0 * rng.uniform();
        }
        let mut inputs = inputs_base.clone();
        inputs[0] = InputSample {
            value: 8.0 * rng.uniform(),
            rate: 5.0 * rng.uniform(),
            accel: 0.0,
        };
        evaluate(&model, &mut data, 0.0, &q, &qd, &inputs).unwrap();
        let m: &DMatrix<f64> = &data.mass;
        let scale = m.amax();
        for i in 0..nq {
            for j in 0..nq {
                assert!(
                    (m[(i, j)] - m[(j, i)]).abs() <= 1e-12 * scale,
                    "M not symmetric at ({i},{j})"
                );
            }
        }
        assert!(
            m.clone().cholesky().is_some(),
            "M is not positive definite at q = {q:?}"
        );
        assert_eq!(data.table_clamps, 0, "a state inside the tables clamped");
    }
}

#[test]
fn four_post_rig_holds_the_design_ride_height() {
    // Each wheel centre stands on a vertical post spring from the ground point below it, whose
    // free length is set so it carries the wheel's static load from Table 1 at the design
    // height: front axle m g (L − a)/L, rear axle m g a/L (m = 3267 kg, L = 3.725 m,
    // a = 1.162 m), split equally between the sides. If the suspension's preloads are right
    // (models/README.md), the truck settles on the posts at z̄ = 0, ᾱ_ra = 0, level chassis.
    let mut model = truck_without_tyres();
    let g = 9.81;
    let (m, l, a) = (3267.0, 3.725, 1.162);
    let front_wheel_load = m * g * (l - a) / l / 2.0;
    let rear_wheel_load = m * g * a / l / 2.0;
    let k_post = 320.0e3;
    let mut data = Data::new(&model).unwrap();
    let nq = model.nq();
    let q0 = vec![0.0; nq];
    let inputs = zero_inputs(&model);
    evaluate(&model, &mut data, 0.0, &q0, &vec![0.0; nq], &inputs).unwrap();
    for (wheel, load) in [
        ("wheel_fl", front_wheel_load),
        ("wheel_fr", front_wheel_load),
        ("wheel_rl", rear_wheel_load),
        ("wheel_rr", rear_wheel_load),
    ] {
        let body = model.body_index(wheel).unwrap();
        let centre = data.bodies[body].position;
        model.forces.push(Force {
            name: format!("post_{wheel}"),
            kind: ForceKind::PointSpringDamper {
                a: BodyPoint {
                    body: None,
                    point: Vector3::new(centre.x, centre.y, 0.0),
                },
                b: BodyPoint {
                    body: Some(body),
                    point: Vector3::zeros(),
                },
                stiffness: k_post,
                damping: 0.0,
                free_length: centre.z + load / k_post,
            },
        });
    }
    let mut data = Data::new(&model).unwrap();
    // Posts hold vertical loads only: x, y, yaw and the wheel spins are held.
    let free: Vec<bool> = model
        .coordinates
        .iter()
        .map(|c| {
            matches!(
                c.name.as_str(),
                "z" | "alpha" | "beta" | "zbar_fl" | "zbar_fr" | "zbar_ra" | "alpha_ra"
            )
        })
        .collect();
    let settled = settle(
        &model,
        &mut data,
        &q0,
        &vec![0.0; nq],
        &inputs,
        &free,
        &SettleOptions::default(),
    )
    .unwrap();
    for name in ["z", "zbar_fl", "zbar_fr", "zbar_ra"] {
        let v = settled.q[coordinate(&model, name)];
        assert!(
            v.abs() < 1e-3,
            "{name} = {v} m: more than 1 mm from the design height"
        );
    }
    for name in ["alpha", "beta", "alpha_ra"] {
        let v = settled.q[coordinate(&model, name)];
        assert!(v.abs() < 1e-3, "{name} = {v} rad: not level");
    }
    println!(
        "four-post rig: settled in {} iterations, z = {:.3e} m, beta = {:.3e} rad, \
         zbar_fl = {:.3e} m, zbar_ra = {:.3e} m",
        settled.iterations,
        settled.q[coordinate(&model, "z")],
        settled.q[coordinate(&model, "beta")],
        settled.q[coordinate(&model, "zbar_fl")],
        settled.q[coordinate(&model, "zbar_ra")]
    );
}

#[test]
fn steering_rig_gives_twenty_to_one_with_ackermann() {
    // Chassis fixed at the design pose; the knuckles' yaw relative to the chassis is the wheel
    // steer. A left turn (positive steering-wheel angle, ISO 8855) makes the left wheel the
    // inner one, steered more than the right; on centre the ratio is 20:1.
    let model = truck_without_tyres();
    let mut data = Data::new(&model).unwrap();
    let nq = model.nq();
    let yaw_of = |data: &Data, body: &str| -> f64 {
        let r = &data.bodies[model.body_index(body).unwrap()].rotation;
        r[(1, 0)].atan2(r[(0, 0)])
    };
    let mut inputs = zero_inputs(&model);
    // Small angle: on-centre ratio.
    inputs[0] = InputSample::constant(0.02);
    evaluate(
        &model,
        &mut data,
        0.0,
        &vec![0.0; nq],
        &vec![0.0; nq],
        &inputs,
    )
    .unwrap();
    let (left, right) = (yaw_of(&data, "knuckle_fl"), yaw_of(&data, "knuckle_fr"));
    let mean = 0.5 * (left + right);
    assert!(
        (mean - 0.02 / 20.0).abs() < 0.02 * 0.001,
        "on-centre ratio: mean wheel steer {mean} rad for 0.02 rad at the steering wheel"
    );
    // Large angle: Ackermann.
    inputs[0] = InputSample::constant(6.0);
    evaluate(
        &model,
        &mut data,
        0.0,
        &vec![0.0; nq],
        &vec![0.0; nq],
        &inputs,
    )
    .unwrap();
    let (left, right) = (yaw_of(&data, "knuckle_fl"), yaw_of(&data, "knuckle_fr"));
    assert!(left > right && right > 0.0, "left {left}, right {right}");
    // Mirror: the right turn steers the right wheel by what the left turn steered the left.
    inputs[0] = InputSample::constant(-6.0);
    evaluate(
        &model,
        &mut data,
        0.0,
        &vec![0.0; nq],
        &vec![0.0; nq],
        &inputs,
    )
    .unwrap();
    let (left_m, right_m) = (yaw_of(&data, "knuckle_fl"), yaw_of(&data, "knuckle_fr"));
    assert!((left_m + right).abs() < 1e-9 && (right_m + left).abs() < 1e-9);
    println!("steering rig: SWA 6 rad -> inner {left:.5} rad, outer {right:.5} rad");
}
