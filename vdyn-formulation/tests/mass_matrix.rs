//! `M` symmetric positive definite, and `M`, `Q` against the brute force (DESIGN §8).

mod common;

use common::brute_force::brute_force;
use common::{double_pendulum, floating_tree, quarter_car_bodies, relative_error, Rng};
use vdyn_formulation::model::Model;
use vdyn_formulation::nalgebra::DMatrix;
use vdyn_formulation::{evaluate, Data, InputSample};

fn random_state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let nq = model.nq();
    (rng.vector(nq, 1.2), rng.vector(nq, 2.0))
}

fn check_spd(m: &DMatrix<f64>) {
    let scale = m.amax();
    let asym = (m - m.transpose()).amax() / scale;
    assert!(asym < 1e-13, "M not symmetric: {asym:e}");
    let eig = m.clone().symmetric_eigen();
    let min = eig.eigenvalues.min();
    assert!(
        min > 1e-9 * scale,
        "M not positive definite: smallest eigenvalue {min:e}"
    );
}

fn spd_and_brute_force(builder: common::Builder, seed: u64, label: &str) {
    // The brute force covers gravity and inertia; force elements are checked in forces.rs.
    let model = builder.build();
    let mut data = Data::new(&model).expect("data");
    let mut rng = Rng::new(seed);
    let inputs = vec![InputSample::default(); model.inputs.len()];
    let (mut worst_m, mut worst_q) = (0.0_f64, 0.0_f64);
    for _ in 0..20 {
        let (q, qd) = random_state(&model, &mut rng);
        evaluate(&model, &mut data, 0.0, &q, &qd, &inputs).expect("evaluate");
        check_spd(&data.mass);
        let (m_bf, q_bf) = brute_force(&model, &q, &qd, &[]);
        worst_m = worst_m.max(relative_error(data.mass.as_slice(), m_bf.as_slice()));
        worst_q = worst_q.max(relative_error(data.forces.as_slice(), q_bf.as_slice()));
    }
    println!("{label}: brute-force max relative error M {worst_m:.2e}, Q {worst_q:.2e}");
    assert!(
        worst_m < 1e-7,
        "{label}: M differs from the brute force by {worst_m:e}"
    );
    assert!(
        worst_q < 1e-7,
        "{label}: Q differs from the brute force by {worst_q:e}"
    );
}

#[test]
fn double_pendulum_mass_matrix_and_forces() {
    spd_and_brute_force(double_pendulum(), 11, "double pendulum");
}

#[test]
fn floating_tree_mass_matrix_and_forces() {
    spd_and_brute_force(floating_tree(), 23, "floating tree");
}

#[test]
fn quarter_car_mass_matrix_and_forces() {
    spd_and_brute_force(quarter_car_bodies(), 37, "quarter car");
}
