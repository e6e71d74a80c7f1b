//! Each force element's `Q`, and its `K = −∂Q/∂q`, `C = −∂Q/∂q̇` against central finite
//! differences of that element's `Q` (DESIGN §8).

mod common;

use common::{
    central_jacobian, floating_tree, quarter_car_bodies, relative_error, table_1d, v3, Rng,
};
use vdyn_formulation::kinematics::{forward_positions, BodyPose};
use vdyn_formulation::model::{
    AntiRollBar, ContactMethod, ForceKind, Law, Model, TyreElement, TyreSide,
};
use vdyn_formulation::nalgebra::DMatrix;
use vdyn_formulation::tyre::UseMode;
use vdyn_formulation::{evaluate_force_element, Data, InputSample, SolverError};

struct Element<'a> {
    model: &'a Model,
    index: usize,
    inputs: Vec<InputSample>,
}

impl Element<'_> {
    fn eval(&self, data: &mut Data, q: &[f64], qd: &[f64]) {
        evaluate_force_element(self.model, data, 0.0, q, qd, &self.inputs, self.index)
            .expect("evaluate");
    }
    fn q(&self, data: &mut Data, q: &[f64], qd: &[f64]) -> Vec<f64> {
        self.eval(data, q, qd);
        data.forces.as_slice().to_vec()
    }
    /// Returns (K, C, K_fd, C_fd).
    fn tangents(
        &self,
        q: &[f64],
        qd: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let mut data = Data::new(self.model).expect("data");
        self.eval(&mut data, q, qd);
        let (k, c) = (data.stiffness.clone(), data.damping.clone());
        let k_fd = central_jacobian(q, 1e-6, |x| self.q(&mut data, x, qd));
        let c_fd = central_jacobian(qd, 1e-6, |x| self.q(&mut data, q, x));
        (k, c, k_fd, c_fd)
    }
}

fn assert_close(what: &str, a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> f64 {
    let e = relative_error(a.as_slice(), b.as_slice());
    assert!(e < tol, "{what}: relative error {e:e}\n{a}\n{b}");
    e
}

#[test]
fn coordinate_springs_and_dampers_linear_and_table_laws() {
    let mut b = quarter_car_bodies();
    b.coordinate_spring("linear_spring", 1, 0.7, 2.0e4, 150.0);
    b.coordinate_damper("linear_damper", 1, 0.7, 1.8e3);
    // Progressive spring and digressive damper as tables (force vs deflection / rate).
    let spring = table_1d("x", -0.3, 0.01, 61, &["f"], |x| {
        vec![2.0e4 * x + 4.0e5 * x * x * x]
    });
    let damper = table_1d("v", -2.0, 0.05, 81, &["f"], |v| {
        vec![3.0e3 * v.signum() * (1.0 - (-2.0 * v.abs()).exp())]
    });
    b.force(
        "table_spring",
        ForceKind::CoordinateSpring {
            coordinate: 0,
            motion_ratio: 0.8,
            law: Law::Table(spring),
        },
    );
    b.force(
        "table_damper",
        ForceKind::CoordinateDamper {
            coordinate: 0,
            motion_ratio: 0.8,
            law: Law::Table(damper),
        },
    );
    let model = b.build();
    let mut rng = Rng::new(5);
    for index in 0..model.forces.len() {
        let element = Element {
            model: &model,
            index,
            inputs: vec![],
        };
        for _ in 0..5 {
            let q = rng.vector(2, 0.2);
            let qd = rng.vector(2, 1.5);
            let (k, c, k_fd, c_fd) = element.tangents(&q, &qd);
            assert_close("coordinate element K", &k, &k_fd, 1e-6);
            assert_close("coordinate element C", &c, &c_fd, 1e-6);
        }
    }
    // Q of the linear spring: −mr (offset + k mr q).
    let element = Element {
        model: &model,
        index: 0,
        inputs: vec![],
    };
    let mut data = Data::new(&model).unwrap();
    let q = element.q(&mut data, &[0.0, 0.05], &[0.0, 0.0]);
    assert!((q[1] + 0.7 * (150.0 + 2.0e4 * 0.7 * 0.05)).abs() < 1e-9);
    assert_eq!(q[0], 0.0);
}

fn bar(coordinates: [usize; 2], k: f64, c: f64, arms: [f64; 2], ratios: [f64; 2]) -> ForceKind {
    ForceKind::AntiRollBar(AntiRollBar {
        coordinates,
        stiffness: k,
        damping: c,
        lever_arms: arms,
        motion_ratios: ratios,
    })
}

#[test]
fn anti_roll_bar_k_and_c_against_central_differences() {
    // Any two coordinates of any model: the quarter car's two, and a prismatic and a revolute
    // coordinate deep in the floating tree (listed right before left), asymmetric sides.
    let mut quarter = quarter_car_bodies();
    quarter.force("bar", bar([0, 1], 1.2e4, 40.0, [0.25, 0.25], [0.9, 0.9]));
    let mut tree = floating_tree();
    tree.force("bar", bar([8, 6], 3.0e3, 25.0, [0.2, 0.35], [0.8, -1.1]));
    let mut rng = Rng::new(17);
    for model in [quarter.build(), tree.build()] {
        let nq = model.nq();
        let element = Element {
            model: &model,
            index: 0,
            inputs: vec![],
        };
        for _ in 0..5 {
            let q = rng.vector(nq, 0.2);
            let qd = rng.vector(nq, 1.5);
            let (k, c, k_fd, c_fd) = element.tangents(&q, &qd);
            assert_close("anti-roll bar K", &k, &k_fd, 1e-6);
            assert_close("anti-roll bar C", &c, &c_fd, 1e-6);
            // the cross-coupling terms are there, and nothing outside the two coordinates
            let ForceKind::AntiRollBar(b) = &model.forces[0].kind else {
                unreachable!()
            };
            let [l, r] = b.coordinates;
            assert!(k[(l, r)] < 0.0 || b.motion_ratios[0] * b.motion_ratios[1] < 0.0);
            assert!(k[(l, r)] != 0.0 && c[(r, l)] != 0.0);
            let outside = (0..nq)
                .flat_map(|i| (0..nq).map(move |j| (i, j)))
                .filter(|&(i, j)| ![l, r].contains(&i) || ![l, r].contains(&j));
            for (i, j) in outside {
                assert_eq!((k[(i, j)], c[(i, j)]), (0.0, 0.0), "({i}, {j})");
            }
        }
    }
}

#[test]
fn anti_roll_bar_resists_opposite_travel_only() {
    // r = m / L = 0.9 / 0.25 = 3.6 rad/m, k = 12 kN m/rad.
    let (k, r) = (1.2e4, 0.9 / 0.25);
    let mut b = quarter_car_bodies();
    b.force("bar", bar([0, 1], k, 0.0, [0.25, 0.25], [0.9, 0.9]));
    let model = b.build();
    let element = Element {
        model: &model,
        index: 0,
        inputs: vec![],
    };
    let mut data = Data::new(&model).unwrap();
    // an equal lift of both sides does not twist the bar
    let q = element.q(&mut data, &[0.04, 0.04], &[0.3, 0.3]);
    assert_eq!(q, vec![0.0, 0.0]);
    // opposite travel ±x: each side is pushed back by 2 k r² x
    let x = 0.03;
    let q = element.q(&mut data, &[x, -x], &[0.0, 0.0]);
    let expected = 2.0 * k * r * r * x;
    assert!((q[0] + expected).abs() < 1e-9 * expected, "{q:?}");
    assert!((q[1] - expected).abs() < 1e-9 * expected, "{q:?}");
    // one side moved, the other held: k r² x on each, equal and opposite
    let q = element.q(&mut data, &[x, 0.0], &[0.0, 0.0]);
    assert!((q[0] + k * r * r * x).abs() < 1e-9 * expected, "{q:?}");
    assert!((q[1] - k * r * r * x).abs() < 1e-9 * expected, "{q:?}");
    // an unequal motion ratio: equal bar-end turns r_l q_l = r_r q_r do not twist it either
    let mut b = quarter_car_bodies();
    b.force("bar", bar([0, 1], k, 30.0, [0.25, 0.3], [0.9, 0.6]));
    let model = b.build();
    let element = Element {
        model: &model,
        index: 0,
        inputs: vec![],
    };
    let mut data = Data::new(&model).unwrap();
    let (rl, rr) = (0.9 / 0.25, 0.6 / 0.3);
    let q = element.q(&mut data, &[0.02, 0.02 * rl / rr], &[0.1, 0.1 * rl / rr]);
    assert!(q.iter().all(|f| f.abs() < 1e-9), "{q:?}");
}

/// A floating tree with a point spring-damper between the chassis and the arm (grandchild) and
/// one from the ground to the wheel.
fn tree_with_links(s0: [f64; 2]) -> Model {
    let mut b = floating_tree();
    b.point_spring(
        "link",
        Some(0),
        v3(0.3, 0.2, 0.5),
        Some(2),
        v3(0.4, -0.1, 0.2),
        3.0e4,
        1.2e3,
        s0[0],
    );
    b.point_spring(
        "ground_link",
        None,
        v3(1.0, -2.0, -1.0),
        Some(3),
        v3(0.1, 0.2, 0.3),
        8.0e3,
        400.0,
        s0[1],
    );
    b.build()
}

/// Length of a point spring from the poses alone.
fn spring_length(model: &Model, index: usize, q: &[f64]) -> f64 {
    let mut poses = vec![BodyPose::default(); model.bodies.len()];
    forward_positions(model, q, &[], &mut poses).unwrap();
    let ForceKind::PointSpringDamper { a, b, .. } = &model.forces[index].kind else {
        panic!("not a point spring")
    };
    let at = |p: &vdyn_formulation::model::BodyPoint| match p.body {
        Some(k) => poses[k].position + poses[k].rotation * p.point,
        None => p.point,
    };
    (at(b) - at(a)).norm()
}

#[test]
fn point_spring_damper_q_k_and_c() {
    let mut rng = Rng::new(17);
    for _ in 0..5 {
        let q = rng.vector(9, 0.8);
        let qd = rng.vector(9, 1.5);
        let probe = tree_with_links([0.0, 0.0]);
        let s = [spring_length(&probe, 0, &q), spring_length(&probe, 1, &q)];
        // Free lengths off the current ones so both springs carry load.
        let model = tree_with_links([s[0] * 0.8, s[1] * 1.1]);
        for (index, &length) in s.iter().enumerate() {
            let (stiffness, damping, s0) = match &model.forces[index].kind {
                ForceKind::PointSpringDamper {
                    stiffness,
                    damping,
                    free_length,
                    ..
                } => (*stiffness, *damping, *free_length),
                _ => unreachable!(),
            };
            let element = Element {
                model: &model,
                index,
                inputs: vec![],
            };
            // Q = −s_qᵀ F with s_q from finite differences of the length (poses only).
            let h = 1e-6;
            let mut s_q = [0.0; 9];
            for k in 0..9 {
                let mut qp = q.clone();
                qp[k] += h;
                let mut qm = q.clone();
                qm[k] -= h;
                s_q[k] = (spring_length(&model, index, &qp) - spring_length(&model, index, &qm))
                    / (2.0 * h);
            }
            let s_dot: f64 = s_q.iter().zip(&qd).map(|(a, b)| a * b).sum();
            let tension = stiffness * (length - s0) + damping * s_dot;
            let expected: Vec<f64> = s_q.iter().map(|x| -x * tension).collect();
            let mut data = Data::new(&model).unwrap();
            let got = element.q(&mut data, &q, &qd);
            let e = relative_error(&got, &expected);
            assert!(e < 1e-7, "point spring Q: {e:e}");
            // C is exact at any state.
            let (_, c, _, c_fd) = element.tangents(&q, &qd);
            assert_close("point spring C", &c, &c_fd, 1e-6);
        }
        // K is exact where the force vanishes and the velocity is zero: K neglects F ∂²s/∂q²
        // and c ∂ṡ/∂q (seed eq. 19).
        let model = tree_with_links(s);
        let zero = vec![0.0; 9];
        for index in 0..2 {
            let element = Element {
                model: &model,
                index,
                inputs: vec![],
            };
            let (k, _, k_fd, _) = element.tangents(&q, &zero);
            assert_close("point spring K at F = 0", &k, &k_fd, 1e-6);
        }
    }
}

#[test]
fn aero_drag_q_and_c() {
    let mut b = floating_tree();
    let rho_cd_a = 1.206 * 0.7 * 3.8;
    b.force(
        "aero",
        ForceKind::Aero {
            body: 0,
            point: v3(-1.5, 0.1, 1.2),
            cd: 0.7,
            area: 3.8,
            air_density: 1.206,
        },
    );
    let model = b.build();
    let element = Element {
        model: &model,
        index: 0,
        inputs: vec![],
    };
    let mut rng = Rng::new(3);
    for _ in 0..5 {
        let q = rng.vector(9, 0.8);
        let mut qd = rng.vector(9, 2.0);
        qd[0] = 25.0; // driving forward
        let (_, c, _, c_fd) = element.tangents(&q, &qd);
        assert_close("aero C", &c, &c_fd, 1e-6);
        // Q = J_Pᵀ F with the point's velocity Jacobian from finite differences of its position.
        let mut poses = vec![BodyPose::default(); model.bodies.len()];
        let point = |x: &[f64], poses: &mut Vec<BodyPose>| {
            forward_positions(&model, x, &[], poses).unwrap();
            poses[0].position + poses[0].rotation * v3(-1.5, 0.1, 1.2)
        };
        let h = 1e-6;
        let mut jac = DMatrix::zeros(3, 9);
        for k in 0..9 {
            let mut qp = q.clone();
            qp[k] += h;
            let mut qm = q.clone();
            qm[k] -= h;
            jac.set_column(
                k,
                &((point(&qp, &mut poses) - point(&qm, &mut poses)) / (2.0 * h)),
            );
        }
        let v = &jac * vdyn_formulation::nalgebra::DVector::from_column_slice(&qd);
        let f = -&v * (0.5 * rho_cd_a * v.norm());
        let expected = jac.transpose() * f;
        let mut data = Data::new(&model).unwrap();
        let got = element.q(&mut data, &q, &qd);
        let e = relative_error(&got, expected.as_slice());
        assert!(e < 1e-7, "aero Q: {e:e}");
    }
}

#[test]
fn wheel_torque_reaches_only_the_spin_coordinate() {
    let mut b = floating_tree();
    let input = b.input("drive");
    b.force("drive", ForceKind::WheelTorque { joint: 3, input });
    let model = b.build();
    let element = Element {
        model: &model,
        index: 0,
        inputs: vec![InputSample::constant(321.5)],
    };
    let mut data = Data::new(&model).unwrap();
    let q = element.q(&mut data, &[0.1; 9], &[0.2; 9]);
    let mut expected = vec![0.0; 9];
    expected[8] = 321.5;
    assert_eq!(q, expected);
}

#[test]
fn tyre_element_with_a_missing_property_file_is_an_error() {
    let mut b = floating_tree();
    b.force(
        "tyre",
        ForceKind::Tyre(TyreElement {
            wheel: 3,
            spin_joint: 3,
            tir: "tyre.tir".into(),
            offset: v3(0.0, 0.0, 0.0),
            side: TyreSide::Left,
            contact: ContactMethod::SinglePoint,
            use_mode: UseMode::DEFAULT,
            relaxation: false,
        }),
    );
    let model = b.build();
    match Data::new(&model) {
        Err(SolverError::InvalidModel(message)) => {
            assert!(message.contains("tyre.tir"), "{message}")
        }
        other => panic!("expected an invalid-model error, got {other:?}"),
    }
}
