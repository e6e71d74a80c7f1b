//! Every model in models/ loads, with the structure its header describes.

mod common;

use vdyn_formulation::model::{ForceKind, JointKind, Law};
use vdyn_gen::load_model;

#[test]
fn every_model_in_models_loads() {
    let mut loaded = 0;
    for entry in std::fs::read_dir(common::models_dir()).expect("models/ exists") {
        let path = entry.expect("dir entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("yaml") {
            continue;
        }
        let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(model.nq() > 0, "{}", path.display());
        loaded += 1;
    }
    assert!(loaded >= 7, "only {loaded} models found");
}

fn model(name: &str) -> vdyn_formulation::model::Model {
    load_model(&common::models_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn quarter_car_has_its_numbers() {
    let m = model("quarter_car.yaml");
    assert_eq!(m.nq(), 2);
    assert_eq!(m.coordinates[0].name, "z_body");
    assert_eq!(m.coordinates[1].name, "z_wheel");
    assert_eq!(m.bodies[0].mass, 400.0);
    assert_eq!(m.gravity, nalgebra::Vector3::new(0.0, 0.0, -9.81));
    match &m.forces[0].kind {
        ForceKind::CoordinateSpring {
            coordinate,
            motion_ratio,
            law: Law::Linear { slope, offset },
        } => {
            assert_eq!(*coordinate, 1);
            assert_eq!(*motion_ratio, 1.0);
            assert_eq!(*slope, 20000.0);
            assert_eq!(*offset, 3924.0);
        }
        other => panic!("{other:?}"),
    }
    match &m.forces[2].kind {
        ForceKind::PointSpringDamper {
            a, b, free_length, ..
        } => {
            assert_eq!(a.body, None);
            assert_eq!(b.body, Some(1));
            assert_eq!(*free_length, 0.321582);
        }
        other => panic!("{other:?}"),
    }
    // Static equilibrium by construction: preload = m_body g, tyre deflection = (m_b + m_w) g / k_t.
    assert!((3924.0_f64 - 400.0 * 9.81).abs() < 1e-9);
    assert!((0.321582_f64 - 0.3 - 440.0 * 9.81 / 200000.0).abs() < 1e-12);
}

#[test]
fn floating_tree_inertia_keeps_off_diagonal_entries_unsigned() {
    let m = model("floating_tree.yaml");
    let i = m.bodies[0].inertia;
    // [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] = [4, 6, 8, 0.3, -0.2, 0.1], tensor entries (URDF).
    assert_eq!(i[(0, 0)], 4.0);
    assert_eq!(i[(1, 1)], 6.0);
    assert_eq!(i[(2, 2)], 8.0);
    assert_eq!(i[(0, 1)], 0.3);
    assert_eq!(i[(1, 0)], 0.3);
    assert_eq!(i[(0, 2)], -0.2);
    assert_eq!(i[(1, 2)], 0.1);
    match &m.joints[1].kind {
        JointKind::Prismatic { origin, axis } => {
            assert_eq!(*origin, nalgebra::Vector3::new(0.8, 0.4, -0.2));
            let raw: nalgebra::Vector3<f64> = nalgebra::Vector3::new(0.1, 0.2, 1.0);
            assert!((*axis - raw / raw.norm()).norm() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(m.joints[0].coordinates(), 0..6);
    assert_eq!(m.joints[3].coordinates(), 8..9);
    assert_eq!(m.coordinate_index("psi"), Some(8));
}

#[test]
fn macro_linear_table_is_the_prismatic_line() {
    let m = model("macro_linear.yaml");
    let p = model("prismatic_line.yaml");
    let JointKind::Macro(macro_joint) = &m.joints[0].kind else {
        panic!("macro joint expected");
    };
    let JointKind::Prismatic { origin, axis } = &p.joints[0].kind else {
        panic!("prismatic joint expected");
    };
    assert_eq!(macro_joint.dofs, 1);
    assert_eq!(macro_joint.rheonomic, None);
    for s in [-0.93, -0.07848, 0.0, 0.31, 0.999] {
        let mut out = [vdyn_formulation::table::TableValue::default(); 6];
        assert!(!macro_joint.table.eval(&[s], &mut out), "s {s} is in range");
        let expected = origin + axis * s;
        for k in 0..3 {
            assert!((out[k].value - expected[k]).abs() < 1e-12, "s {s} out {k}");
            assert!((out[k].d[0] - axis[k]).abs() < 1e-12);
            assert!((out[3 + k].value).abs() < 1e-15);
        }
    }
}

#[test]
fn defaults_apply() {
    let m = model("double_pendulum.yaml");
    assert_eq!(m.integrator.dt, 0.001);
    assert_eq!(m.integrator.max_iterations, 4);
    assert_eq!(m.integrator.tolerance, 1e-9);
    assert_eq!(m.road, vdyn_formulation::model::RoadSpec::flat(1.0));
    assert!(m.inputs.is_empty() && m.signals.is_empty() && m.forces.is_empty());
}

#[test]
fn roll_bar_axle_bar_adds_the_closed_form_roll_stiffness() {
    let m = model("roll_bar_axle.yaml");
    assert_eq!(m.nq(), 3);
    let bar = m.forces.iter().find(|f| f.name == "bar").expect("bar");
    let ForceKind::AntiRollBar(b) = &bar.kind else {
        panic!("bar is not an anti-roll bar: {:?}", bar.kind)
    };
    let (l, r) = (m.coordinate_index("z_l"), m.coordinate_index("z_r"));
    assert_eq!(b.coordinates, [l.unwrap(), r.unwrap()]);
    assert_eq!((b.stiffness, b.damping), (12000.0, 40.0));
    assert_eq!((b.lever_arms, b.motion_ratios), ([0.25; 2], [0.9; 2]));
    // Roll stiffness at the pivot with the wheel travels in equilibrium (static condensation
    // of K over z_l, z_r at q = 0). Rolling by φ moves each wheel centre by ±t φ (t = 0.8 m
    // from the roll axis), resisted by the tyre k_t in series with the suspension against
    // opposite travel: k_s alone without the bar, k_a = k_s + 2 k_bar r² with it
    // (models/README.md). The bar adds 2 t² (k_t k_a / (k_t + k_a) − k_t k_s / (k_t + k_s));
    // gravity and the tyres' own terms cancel in the difference.
    let condensed = |model: &vdyn_formulation::model::Model| {
        let mut data = vdyn_formulation::Data::new(model).expect("data");
        vdyn_formulation::evaluate(model, &mut data, 0.0, &[0.0; 3], &[0.0; 3], &[])
            .expect("evaluate");
        let k = &data.stiffness;
        let kww = k.view((1, 1), (2, 2)).into_owned();
        let kwp = k.view((1, 0), (2, 1)).into_owned();
        let kpw = k.view((0, 1), (1, 2)).into_owned();
        k[(0, 0)] - (kpw * kww.try_inverse().expect("regular") * kwp)[(0, 0)]
    };
    let with_bar = condensed(&m);
    let mut without = m.clone();
    for f in &mut without.forces {
        if let ForceKind::AntiRollBar(b) = &mut f.kind {
            b.stiffness = 0.0;
        }
    }
    let without_bar = condensed(&without);
    let (k_t, k_s, t) = (250000.0, 30000.0, 0.8);
    let k_a = k_s + 2.0 * 12000.0 * (0.9_f64 / 0.25).powi(2);
    let series = |a: f64, b: f64| a * b / (a + b);
    let expected = 2.0 * t * t * (series(k_t, k_a) - series(k_t, k_s));
    let added = with_bar - without_bar;
    eprintln!(
        "roll stiffness {without_bar:.1} N m/rad, bar adds {added:.1} (closed form {expected:.1})"
    );
    assert!(
        (added - expected).abs() <= 1e-9 * expected,
        "bar adds {added}, closed form {expected}"
    );
}
