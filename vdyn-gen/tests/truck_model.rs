//! models/truck.yaml through the loader: the seed's 14-dof truck (seed §II-A, Table 1) keeps
//! its structure, its Table 1 numbers and its static balance (models/README.md).

use std::path::PathBuf;

use nalgebra::{Matrix3, Rotation3, Vector3};
use vdyn_formulation::model::{ForceKind, JointKind, Law, Model, SignalMap};
use vdyn_formulation::table::{Table, TableValue};
use vdyn_gen::{load_model, Analysis};

const G: f64 = 9.81;
const TEST_MASS: f64 = 3267.0;
const WHEELBASE: f64 = 3.725;
const FRONT_AXLE_TO_COG: f64 = 1.162;
const COG_HEIGHT: f64 = 0.716;

fn truck() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/truck.yaml");
    load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `R = Rx(a) Ry(b) Rz(c)` (DESIGN §3).
fn cardan(a: f64, b: f64, c: f64) -> Matrix3<f64> {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), a);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), b);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), c);
    (rx * ry * rz).into_inner()
}

fn macro_table(model: &Model, joint: &str) -> Table {
    let j = model.joints.iter().find(|j| j.name == joint).unwrap();
    match &j.kind {
        JointKind::Macro(m) => m.table.clone(),
        other => panic!("{joint} is {other:?}"),
    }
}

fn eval6(table: &Table, x: &[f64]) -> [TableValue; 6] {
    let mut out = [TableValue::default(); 6];
    table.eval(x, &mut out);
    out
}

fn force_law(model: &Model, name: &str) -> (f64, Law) {
    let f = model.forces.iter().find(|f| f.name == name).unwrap();
    match &f.kind {
        ForceKind::CoordinateSpring {
            motion_ratio, law, ..
        }
        | ForceKind::CoordinateDamper {
            motion_ratio, law, ..
        } => (*motion_ratio, law.clone()),
        other => panic!("{name} is {other:?}"),
    }
}

fn law_at(law: &Law, x: f64) -> f64 {
    match law {
        Law::Linear { slope, offset } => offset + slope * x,
        Law::Table(t) => t.eval_output(0, &[x]).value,
    }
}

#[test]
fn fourteen_coordinates_in_joint_order() {
    let model = truck();
    let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "x", "y", "z", "alpha", "beta", "gamma", "zbar_fl", "zbar_fr", "zbar_ra", "alpha_ra",
            "phi_fl", "phi_fr", "phi_rl", "phi_rr"
        ]
    );
    let analysis = Analysis::new(&model);
    assert_eq!(analysis.nq, 14);
    assert_eq!(analysis.fill_in, 0);
}

#[test]
fn masses_sum_to_the_test_mass_and_the_cog_is_table_1s() {
    let model = truck();
    let total: f64 = model.bodies.iter().map(|b| b.mass).sum();
    assert!((total - TEST_MASS).abs() < 1e-9, "total mass {total}");
    // Every body placed at the design position: free joint at 0, tables at zero travel and
    // the steer the signals give at zero steering-wheel angle.
    let mut poses: Vec<Option<(Vector3<f64>, Matrix3<f64>)>> = vec![None; model.bodies.len()];
    for &j in &model.order {
        let joint = &model.joints[j];
        let (r_p, a_p) = match joint.parent {
            None => (Vector3::zeros(), Matrix3::identity()),
            Some(p) => poses[p].unwrap(),
        };
        let pose = match &joint.kind {
            JointKind::Free => (Vector3::zeros(), Matrix3::identity()),
            JointKind::Revolute { origin, .. } => (r_p + a_p * origin, a_p),
            JointKind::Macro(m) => {
                let mut x = vec![0.0; m.dofs];
                if let Some(s) = m.rheonomic {
                    match &model.signals[s].map {
                        SignalMap::Table(t) => x.push(t.eval_output(0, &[0.0]).value),
                        SignalMap::Gain(_) => x.push(0.0),
                    }
                }
                let v = eval6(&m.table, &x);
                let r = Vector3::new(v[0].value, v[1].value, v[2].value);
                (
                    r_p + a_p * r,
                    a_p * cardan(v[3].value, v[4].value, v[5].value),
                )
            }
            JointKind::Prismatic { .. } => panic!("the truck has no prismatic joint"),
        };
        poses[joint.child] = Some(pose);
    }
    let mut moment = Vector3::zeros();
    for (b, body) in model.bodies.iter().enumerate() {
        let (r, a) = poses[b].unwrap();
        moment += body.mass * (r + a * body.com);
    }
    let cog = moment / total;
    assert!((cog.x + FRONT_AXLE_TO_COG).abs() < 1e-4, "CoG {cog}");
    assert!(cog.y.abs() < 1e-12, "CoG {cog}");
    assert!((cog.z - COG_HEIGHT).abs() < 1e-4, "CoG {cog}");
}

#[test]
fn springs_carry_the_static_loads_at_zero_travel() {
    let model = truck();
    let mass = |name: &str| model.bodies[model.body_index(name).unwrap()].mass;
    let com = |name: &str| model.bodies[model.body_index(name).unwrap()].com;
    let front_tyre = TEST_MASS * G * (WHEELBASE - FRONT_AXLE_TO_COG) / WHEELBASE / 2.0;
    let rear_axle = TEST_MASS * G * FRONT_AXLE_TO_COG / WHEELBASE;
    // Front: mr F(0) balances the tyre load less the unsprung weight as Q_z̄ sees it; the
    // knuckle COM (inboard, in y) has the lever 1 + com_y d(ax)/dz̄ through the camber rate.
    let (mr, law) = force_law(&model, "spring_fl");
    let camber_rate = eval6(&macro_table(&model, "susp_fl"), &[0.0, 0.0])[3].d[0];
    let lever = 1.0 + com("knuckle_fl").y * camber_rate;
    let unsprung = (mass("wheel_fl") + mass("knuckle_fl") * lever) * G;
    let balance = mr * law_at(&law, 0.0) + unsprung - front_tyre;
    assert!(balance.abs() < 0.5, "front imbalance {balance} N");
    // Rear heave: the axle and wheel COMs move 1:1 with z̄_ra.
    let (mr, law) = force_law(&model, "spring_ra");
    let unsprung = (mass("rear_axle") + mass("wheel_rl") + mass("wheel_rr")) * G;
    let balance = mr * law_at(&law, 0.0) + unsprung - rear_axle;
    assert!(balance.abs() < 1e-3, "rear imbalance {balance} N");
    // No preload in roll, none in the stops, dampers silent at rest.
    for name in [
        "spring_roll_ra",
        "arb_ra",
        "bump_fl",
        "bump_ra",
        "bump_roll_ra",
    ] {
        let (_, law) = force_law(&model, name);
        assert!(law_at(&law, 0.0).abs() < 1e-3, "{name}");
    }
    for name in ["damper_fl", "damper_ra", "damper_roll_ra"] {
        let (_, law) = force_law(&model, name);
        assert_eq!(law_at(&law, 0.0), 0.0, "{name}");
    }
}

#[test]
fn dampers_are_stiffer_in_rebound_and_stops_engage_beyond_70_mm() {
    let model = truck();
    for name in ["damper_fl", "damper_ra"] {
        let (_, law) = force_law(&model, name);
        for v in [0.05, 0.2, 1.0] {
            let (bump, rebound) = (law_at(&law, v), -law_at(&law, -v));
            assert!(bump > 0.0 && rebound > 1.5 * bump, "{name} at {v} m/s");
        }
    }
    let (_, law) = force_law(&model, "bump_fl");
    // the softplus onset: 4 N 20 mm before contact, nothing at design
    assert!(law_at(&law, 0.0).abs() < 1e-4);
    assert!(law_at(&law, 0.05).abs() < 5.0);
    assert!(law_at(&law, 0.10) > 5.0e3);
    assert!(law_at(&law, -0.11) < -5.0e3);
}

#[test]
fn front_tables_steer_exactly_at_zero_travel_and_mirror_each_other() {
    let model = truck();
    let left = macro_table(&model, "susp_fl");
    let right = macro_table(&model, "susp_fr");
    for k in -15..=15 {
        let steer = 0.05 * k as f64; // grid values
        let v = eval6(&left, &[0.0, steer]);
        assert!((v[5].value - steer).abs() < 1e-12, "az at steer {steer}");
        // between grid points too: z̄ = 0 is a grid line, so the spline keeps az = steer
        // up to the steer interpolation error
        let mid = steer + 0.025;
        if mid < 0.75 {
            let v = eval6(&left, &[0.0, mid]);
            assert!((v[5].value - mid).abs() < 1e-6, "az at steer {mid}");
        }
    }
    for (z, steer) in [(0.013, 0.31), (-0.077, -0.52), (0.1, 0.7), (-0.004, 0.0)] {
        let l = eval6(&left, &[z, -steer]);
        let r = eval6(&right, &[z, steer]);
        let mirrored = [
            l[0].value,
            -l[1].value,
            l[2].value,
            -l[3].value,
            l[4].value,
            -l[5].value,
        ];
        for k in 0..6 {
            assert!(
                (mirrored[k] - r[k].value).abs() < 1e-12,
                "output {k} at {z}, {steer}"
            );
        }
    }
    // z̄ is the wheel-centre travel at zero steer
    let v = eval6(&left, &[0.0, 0.0]);
    assert!((v[2].d[0] - 1.0).abs() < 1e-9, "dz/dz̄ = {}", v[2].d[0]);
}

#[test]
fn steering_is_20_to_1_with_ackermann() {
    let model = truck();
    let table = |name: &str| {
        let s = model.signals.iter().find(|s| s.name == name).unwrap();
        match &s.map {
            SignalMap::Table(t) => t.clone(),
            SignalMap::Gain(_) => panic!("{name} is a gain"),
        }
    };
    let (left, right) = (table("steer_fl"), table("steer_fr"));
    for t in [&left, &right] {
        let slope = t.eval_output(0, &[0.0]).d[0];
        assert!((slope - 0.05).abs() < 1e-6, "on-centre slope {slope}");
    }
    for swa in [1.0, 4.0, 10.0] {
        let (l, r) = (
            left.eval_output(0, &[swa]).value,
            right.eval_output(0, &[swa]).value,
        );
        assert!(
            l > r && r > 0.0,
            "left turn: the left (inner) wheel steers more"
        );
        let mirrored = -right.eval_output(0, &[-swa]).value;
        assert!((l - mirrored).abs() < 1e-12);
    }
    // the signals stay inside the front tables' steer range
    let (lo, hi) = macro_table(&model, "susp_fl").range(1);
    let full = left.eval_output(0, &[left.range(0).1]).value;
    assert!(full < hi && -full > lo);
}
