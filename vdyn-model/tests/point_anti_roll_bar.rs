//! The point form of `anti_roll_bar` (drop-link points on the suspension bodies, the motion
//! ratio from the geometry) equals the coordinate form where the geometry gives the same
//! motion ratio: `models/roll_bar_axle.yaml`'s wheels travel on vertical prismatic joints of
//! the chassis, so a drop-link point on a wheel lifts 1:1 with its coordinate over the
//! chassis; the coordinate form's bar (lever arm 0.25 m, motion ratio 0.9, r = 3.6 rad/m) is
//! the point form's on lever arms of 0.25/0.9 m. M, Q, K and C agree at random states; and the
//! loader's messages for mixed or misplaced sides name the cause.

use std::path::{Path, PathBuf};

use vdyn_formulation::model::{ForceKind, Model};
use vdyn_formulation::{evaluate, Data, InputSample};

fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models")
}

const COORDINATE_BAR: &str =
    "  - {name: bar, type: anti_roll_bar, stiffness: 12000.0, damping: 40.0,
     left: {coordinate: z_l, lever_arm: 0.25, motion_ratio: 0.9},
     right: {coordinate: z_r, lever_arm: 0.25, motion_ratio: 0.9}}";

fn with_bar(bar: &str) -> Result<Model, String> {
    let text = std::fs::read_to_string(models_dir().join("roll_bar_axle.yaml")).unwrap();
    assert!(
        text.contains(COORDINATE_BAR),
        "roll_bar_axle.yaml's bar changed"
    );
    let text = text.replace(COORDINATE_BAR, bar);
    vdyn_model::load_model_str(&text, Path::new("roll_bar_axle_point.yaml"), &models_dir())
        .map_err(|e| e.to_string())
}

fn point_bar(lever: f64) -> String {
    format!(
        "  - {{name: bar, type: anti_roll_bar, stiffness: 12000.0, damping: 40.0, body: chassis,
     left: {{body: wheel_l, point: [0.05, 0.02, -0.01], lever_arm: {lever}}},
     right: {{body: wheel_r, point: [0.05, -0.02, -0.01], lever_arm: {lever}}}}}"
    )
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
fn point_form_equals_coordinate_form_when_the_geometry_gives_the_same_motion_ratio() {
    let coordinate = with_bar(COORDINATE_BAR).unwrap();
    let point = with_bar(&point_bar(0.25 / 0.9)).unwrap();
    assert!(matches!(
        point.forces.last().unwrap().kind,
        ForceKind::PointAntiRollBar(_)
    ));
    let nq = coordinate.nq();
    let mut a = Data::new(&coordinate).unwrap();
    let mut b = Data::new(&point).unwrap();
    let mut rng = Rng(0xba5e_ba11);
    let mut worst = 0.0_f64;
    let mut bar_force = 0.0_f64;
    for _ in 0..50 {
        let q: Vec<f64> = (0..nq)
            .map(|k| [0.3, 0.05, 0.05][k] * rng.uniform())
            .collect();
        let qd: Vec<f64> = (0..nq).map(|_| rng.uniform()).collect();
        evaluate(&coordinate, &mut a, 0.0, &q, &qd, &[] as &[InputSample]).unwrap();
        evaluate(&point, &mut b, 0.0, &q, &qd, &[]).unwrap();
        for (x, y) in [
            (a.mass.as_slice(), b.mass.as_slice()),
            (a.forces.as_slice(), b.forces.as_slice()),
            (a.stiffness.as_slice(), b.stiffness.as_slice()),
            (a.damping.as_slice(), b.damping.as_slice()),
        ] {
            let scale = x.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            for (u, v) in x.iter().zip(y) {
                worst = worst.max((u - v).abs() / scale);
            }
        }
        // the bar is loaded: 2 k r² (z_l − z_r) is large against the springs' k z
        bar_force = bar_force.max(12000.0 * 3.6 * 3.6 * (q[1] - q[2]).abs());
    }
    println!("point form vs coordinate form: max relative difference {worst:.2e}");
    assert!(bar_force > 1.0e4, "{bar_force}");
    assert!(worst < 1e-12, "{worst:e}");
    // and a different lever arm is a different bar: the comparison can fail
    let softer = with_bar(&point_bar(0.25)).unwrap();
    let mut c = Data::new(&softer).unwrap();
    let q = [0.0, 0.02, -0.02];
    evaluate(&coordinate, &mut a, 0.0, &q, &[0.0; 3], &[]).unwrap();
    evaluate(&softer, &mut c, 0.0, &q, &[0.0; 3], &[]).unwrap();
    assert!((a.forces[1] - c.forces[1]).abs() > 100.0);
}

#[test]
fn point_form_mistakes_name_their_cause() {
    let mixed = "  - {name: bar, type: anti_roll_bar, stiffness: 1.0, body: chassis,
     left: {body: wheel_l, point: [0, 0, 0], lever_arm: 0.2},
     right: {coordinate: z_r, lever_arm: 0.2}}";
    let e = with_bar(mixed).unwrap_err();
    assert!(e.contains("same form"), "{e}");
    let not_below = "  - {name: bar, type: anti_roll_bar, stiffness: 1.0, body: wheel_l,
     left: {body: chassis, point: [0, 0, 0], lever_arm: 0.2},
     right: {body: wheel_r, point: [0, 0, 0], lever_arm: 0.2}}";
    let e = with_bar(not_below).unwrap_err();
    assert!(e.contains("not below the bar's mount"), "{e}");
    let ratio = "  - {name: bar, type: anti_roll_bar, stiffness: 1.0, body: chassis,
     left: {body: wheel_l, point: [0, 0, 0], lever_arm: 0.2, motion_ratio: 0.9},
     right: {body: wheel_r, point: [0, 0, 0], lever_arm: 0.2}}";
    let e = with_bar(ratio).unwrap_err();
    assert!(e.contains("from the geometry"), "{e}");
    // the mount with coordinate sides: the point form's key, named as such
    let mount = COORDINATE_BAR.replace("damping: 40.0,", "damping: 40.0, body: chassis,");
    let e = with_bar(&mount).unwrap_err();
    assert!(e.contains("belongs to the point form"), "{e}");
}
