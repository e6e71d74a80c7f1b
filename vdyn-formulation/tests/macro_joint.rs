//! Table-driven macro-joints (seed §II-D): a linear table equals a prismatic joint, a screw table
//! and nonlinear 2-coordinate and rheonomic (steered) tables match the brute force.

mod common;

use common::brute_force::brute_force;
use common::{relative_error, table_1d, table_2d, unit, v3, Builder, Rng};
use vdyn_formulation::model::{JointKind, MacroJoint, Model, SignalMap, MACRO_TABLE_OUTPUTS};
use vdyn_formulation::signal::signal_sample;
use vdyn_formulation::{evaluate, Data, InputSample};

/// Chassis on a free joint, a knuckle on `knuckle_joint`, a wheel spinning on the knuckle.
fn vehicle_corner(knuckle_joint: JointKind, steer: Option<SignalMap>) -> Model {
    let mut b = Builder::new();
    let chassis = b.body(
        "chassis",
        1200.0,
        [-1.0, 0.0, 0.4],
        [400.0, 1800.0, 1900.0, 5.0, -30.0, 3.0],
    );
    let knuckle = b.body(
        "knuckle",
        30.0,
        [0.02, -0.05, 0.01],
        [0.8, 0.6, 0.7, 0.05, -0.02, 0.03],
    );
    let wheel = b.body(
        "wheel",
        20.0,
        [0.0, 0.01, 0.0],
        [0.8, 1.4, 0.8, 0.0, 0.0, 0.0],
    );
    if let Some(map) = steer {
        let input = b.input("steering_wheel_angle");
        b.signal("steer", input, map);
    }
    b.joint("root", None, chassis, JointKind::Free);
    b.joint("suspension", Some(chassis), knuckle, knuckle_joint);
    b.revolute(
        "spin",
        Some(knuckle),
        wheel,
        v3(0.0, 0.1, 0.0),
        unit(0.0, 1.0, 0.02),
    );
    b.build()
}

fn macro_kind(dofs: usize, rheonomic: bool, table: vdyn_formulation::table::Table) -> JointKind {
    JointKind::Macro(MacroJoint {
        dofs,
        rheonomic: rheonomic.then_some(0),
        table,
    })
}

#[test]
fn linear_table_equals_prismatic_joint() {
    let origin = v3(0.3, 0.7, -0.2);
    let axis = unit(0.1, -0.2, 1.0);
    let table = table_1d("zbar", -0.5, 0.1, 11, &MACRO_TABLE_OUTPUTS, |q| {
        let p = origin + axis * q;
        vec![p.x, p.y, p.z, 0.0, 0.0, 0.0]
    });
    let tabled = vehicle_corner(macro_kind(1, false, table), None);
    let prismatic = vehicle_corner(JointKind::Prismatic { origin, axis }, None);
    let mut da = Data::new(&tabled).unwrap();
    let mut db = Data::new(&prismatic).unwrap();
    let mut rng = Rng::new(99);
    let (mut em, mut eq) = (0.0_f64, 0.0_f64);
    for _ in 0..20 {
        let mut q = rng.vector(8, 0.4);
        q[6] = rng.uniform(-0.45, 0.45);
        let qd = rng.vector(8, 2.0);
        evaluate(&tabled, &mut da, 0.0, &q, &qd, &[]).unwrap();
        evaluate(&prismatic, &mut db, 0.0, &q, &qd, &[]).unwrap();
        em = em.max(relative_error(da.mass.as_slice(), db.mass.as_slice()));
        eq = eq.max(relative_error(da.forces.as_slice(), db.forces.as_slice()));
    }
    println!("linear macro vs prismatic: M {em:.2e}, Q {eq:.2e}");
    assert!(em < 1e-12 && eq < 1e-12, "M {em:e}, Q {eq:e}");
}

#[test]
fn macro_table_read_from_csv_equals_prismatic_joint() {
    // The file path the CLI uses: a CSV with the coordinate column, then x, y, z, ax, ay, az.
    let origin = v3(0.1, -0.6, 0.05);
    let axis = unit(0.0, 0.1, 1.0);
    let dir = std::env::temp_dir().join(format!("vdyn-solver-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("knuckle.csv");
    let mut text = String::from("# linear test table\nzbar,x,y,z,ax,ay,az\n");
    for k in 0..9 {
        let q = -0.2 + 0.05 * k as f64;
        let p = origin + axis * q;
        text += &format!("{q},{},{},{},0,0,0\n", p.x, p.y, p.z);
    }
    std::fs::write(&path, text).unwrap();
    let table =
        vdyn_formulation::table::Table::from_csv(&path, &["zbar"], &MACRO_TABLE_OUTPUTS).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let tabled = vehicle_corner(macro_kind(1, false, table), None);
    let prismatic = vehicle_corner(JointKind::Prismatic { origin, axis }, None);
    let (mut da, mut db) = (Data::new(&tabled).unwrap(), Data::new(&prismatic).unwrap());
    let q = [0.1, 0.2, -0.1, 0.05, -0.1, 0.4, 0.07, 1.0];
    let qd = [10.0, 0.5, -0.2, 0.3, 0.1, -0.4, 0.8, 30.0];
    evaluate(&tabled, &mut da, 0.0, &q, &qd, &[]).unwrap();
    evaluate(&prismatic, &mut db, 0.0, &q, &qd, &[]).unwrap();
    assert!(relative_error(da.mass.as_slice(), db.mass.as_slice()) < 1e-12);
    assert!(relative_error(da.forces.as_slice(), db.forces.as_slice()) < 1e-12);
    // Outside the table's range the joint continues the line (DESIGN §3) and the count says so.
    assert_eq!(da.table_clamps, 0);
    let mut q_out = q;
    q_out[6] = 0.5;
    evaluate(&tabled, &mut da, 0.0, &q_out, &qd, &[]).unwrap();
    assert_eq!(da.table_clamps, 1);
}

/// Smallest and largest eigenvalue of the (symmetric) mass matrix at `q`.
fn mass_eigenvalue_range(model: &Model, q: &[f64]) -> (f64, f64) {
    let mut data = Data::new(model).unwrap();
    let qd = vec![0.0; model.nq()];
    evaluate(model, &mut data, 0.0, q, &qd, &[]).unwrap();
    let eigen = data.mass.clone().symmetric_eigen().eigenvalues;
    (eigen.min(), eigen.max())
}

/// A macro-joint driven beyond its table (a curved knuckle path: travel, camber, toe) keeps
/// `M` positive definite with linear extrapolation, its smallest eigenvalue close to the one at
/// the edge; with the clamped table of before issue 11 the joint's column of `M` vanishes and
/// `M` is singular (the truck's "no pivot in the column of `alpha_ra`"), which is why the
/// loader refuses `clamp` on macro-joint tables.
#[test]
fn macro_joint_beyond_its_table_keeps_the_mass_matrix_positive_definite() {
    let curved = || {
        table_1d("zbar", -0.1, 0.01, 21, &MACRO_TABLE_OUTPUTS, |z| {
            vec![
                0.02 + 0.4 * z * z,
                0.7 - 0.1 * z,
                -0.3 + z,
                0.3 * z,
                0.0,
                -0.05 * z,
            ]
        })
    };
    let linear = vehicle_corner(macro_kind(1, false, curved()), None);
    let clamped = vehicle_corner(
        macro_kind(
            1,
            false,
            curved().with_extrapolation(vdyn_formulation::table::Extrapolation::Clamp),
        ),
        None,
    );
    let mut q = [0.0, 0.0, 0.3, 0.02, -0.01, 0.1, 0.0, 0.4];
    q[6] = 0.1;
    let (edge_min, edge_max) = mass_eigenvalue_range(&linear, &q);
    for zbar in [0.105, 0.2, 0.5, -0.3] {
        q[6] = zbar;
        let (min, max) = mass_eigenvalue_range(&linear, &q);
        println!(
            "z̄ = {zbar}: eig(M) in [{min:.4e}, {max:.4e}] (edge [{edge_min:.4e}, {edge_max:.4e}])"
        );
        assert!(
            min > 0.2 * edge_min && min > 1e-6 * max,
            "z̄ = {zbar}: smallest eigenvalue {min:e} (edge {edge_min:e})"
        );
        let (clamped_min, clamped_max) = mass_eigenvalue_range(&clamped, &q);
        assert!(
            clamped_min.abs() < 1e-12 * clamped_max,
            "z̄ = {zbar}: clamped table, smallest eigenvalue {clamped_min:e}"
        );
    }
}

/// Compares the recursion with the brute force at states whose table coordinates stay inside
/// one grid cell over the finite-difference stencils (so the spline is one polynomial there).
fn against_brute_force(model: &Model, label: &str, steer: Option<InputSample>, seed: u64) {
    let mut data = Data::new(model).unwrap();
    let mut rng = Rng::new(seed);
    let inputs: Vec<InputSample> = steer.into_iter().collect();
    let (mut em, mut eq) = (0.0_f64, 0.0_f64);
    for _ in 0..10 {
        let nq = model.nq();
        let mut q = rng.vector(nq, 0.4);
        let qd = rng.vector(nq, 1.5);
        // Mid-cell values of the macro coordinates (grid step 0.1 in these tables).
        let knuckle = &model.joints[1];
        for c in knuckle.coordinates() {
            q[c] = 0.1 * (rng.uniform(-3.0, 3.0)).round() + 0.05;
        }
        evaluate(model, &mut data, 0.0, &q, &qd, &inputs).unwrap();
        let signals: Vec<InputSample> = model
            .signals
            .iter()
            .map(|s| signal_sample(&s.map, &inputs[s.input]).0)
            .collect();
        let (m_bf, q_bf) = brute_force(model, &q, &qd, &signals);
        em = em.max(relative_error(data.mass.as_slice(), m_bf.as_slice()));
        eq = eq.max(relative_error(data.forces.as_slice(), q_bf.as_slice()));
    }
    println!("{label}: brute-force max relative error M {em:.2e}, Q {eq:.2e}");
    assert!(em < 1e-7 && eq < 1e-7, "{label}: M {em:e}, Q {eq:e}");
}

#[test]
fn screw_table_matches_brute_force() {
    // x = p ax, ax = q: a screw of pitch p along the chassis x axis.
    let pitch = 0.05;
    let table = table_1d("q", -1.0, 0.1, 21, &MACRO_TABLE_OUTPUTS, |q| {
        vec![pitch * q, 0.6, 0.1, q, 0.0, 0.0]
    });
    let model = vehicle_corner(macro_kind(1, false, table), None);
    against_brute_force(&model, "screw macro", None, 7);
    // The screw's partials are exact: P̄ = (p, 0, 0), Ω̄ = (1, 0, 0) (G(θ) e_x = e_x).
    let mut data = Data::new(&model).unwrap();
    evaluate(
        &model,
        &mut data,
        0.0,
        &[0.0, 0.0, 0.0, 0.1, 0.2, 0.3, 0.35, 0.0],
        &[0.0; 8],
        &[],
    )
    .unwrap();
    let map = &data.joints[1].map;
    assert!((map.position_partials[0].to_nalgebra() - v3(pitch, 0.0, 0.0)).norm() < 1e-12);
    assert!((map.angular_partials[0].to_nalgebra() - v3(1.0, 0.0, 0.0)).norm() < 1e-12);
}

#[test]
fn two_coordinate_axle_table_matches_brute_force() {
    // A rigid-axle-like table in (zbar, alpha): heave with roll, camber and toe changes.
    let table = table_2d(
        [("zbar", -0.3, 0.1, 7), ("alpha", -0.3, 0.1, 7)],
        &MACRO_TABLE_OUTPUTS,
        |z, a| {
            vec![
                0.02 * z * z - 0.01 * a,
                0.8 + 0.05 * z + 0.1 * a * z,
                z - 0.2 * a * a,
                a + 0.05 * z,
                0.03 * z - 0.02 * a * z,
                0.04 * z * z + 0.02 * a,
            ]
        },
    );
    let model = vehicle_corner(macro_kind(2, false, table), None);
    against_brute_force(&model, "2-coordinate macro", None, 13);
}

#[test]
fn steered_knuckle_matches_brute_force_with_signal_rates() {
    // Knuckle table over (zbar, steer): the steer rate terms e, u_δ, w_δ and δ̈ enter Q.
    let table = table_2d(
        [("zbar", -0.3, 0.1, 7), ("steer", -0.6, 0.1, 13)],
        &MACRO_TABLE_OUTPUTS,
        |z, d| {
            vec![
                0.02 * d * z + 0.01 * z * z,
                0.75 + 0.01 * z - 0.03 * d * d,
                z + 0.02 * d * d,
                0.05 * z + 0.01 * d,
                0.02 * d - 0.03 * z,
                d + 0.1 * z * d,
            ]
        },
    );
    // Steering ratio 1/16; the steering wheel at 40° turning at 500 °/s, accelerating.
    let swa = InputSample {
        value: 0.7,
        rate: 8.7,
        accel: -30.0,
    };
    let gain = vehicle_corner(
        macro_kind(1, true, table.clone()),
        Some(SignalMap::Gain(1.0 / 16.0)),
    );
    against_brute_force(&gain, "steered macro (gain)", Some(swa), 29);
    // A steering-box table (a cubic in the steering wheel angle) for the signal map.
    let steer_map = table_1d("swa", -8.0, 0.5, 33, &["steer"], |u| {
        vec![u / 16.0 + 0.001 * u * u * u]
    });
    let tabled = vehicle_corner(
        macro_kind(1, true, table),
        Some(SignalMap::Table(steer_map)),
    );
    // The signal map's grid step is 0.5: the swa trajectory of the brute force stays in one cell.
    let swa = InputSample {
        value: 0.75,
        rate: 8.7,
        accel: -30.0,
    };
    against_brute_force(&tabled, "steered macro (table map)", Some(swa), 31);
}
