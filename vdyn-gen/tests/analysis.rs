//! Sparsity analysis (DESIGN §4) on the small models, checked against patterns worked out by
//! hand, and the symbolic factor checked against a numeric LDLᵀ.

#![allow(clippy::needless_range_loop)] // matrix code reads best with indices

mod common;

use std::path::Path;

use vdyn_formulation::model::Model;
use vdyn_gen::analysis::{Analysis, Pattern};
use vdyn_gen::{load_model, load_model_str};

fn model(name: &str) -> Model {
    load_model(&common::models_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn model_str(yaml: &str) -> Model {
    load_model_str(yaml, Path::new("inline.yaml"), Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
}

/// A pattern from rows written as strings of `x` and `.`.
fn pattern(rows: &[&str]) -> Pattern {
    Pattern::from_rows(
        &rows
            .iter()
            .map(|r| {
                r.chars()
                    .filter(|c| !c.is_whitespace())
                    .map(|c| c == 'x')
                    .collect()
            })
            .collect::<Vec<_>>(),
    )
}

#[test]
fn quarter_car_patterns_by_hand() {
    let m = model("quarter_car.yaml");
    let a = Analysis::new(&m);
    // z_wheel's joint hangs from z_body's: M is full. Spring and damper on z_wheel; the tyre
    // (ground to wheel) on the whole path {z_body, z_wheel}.
    assert_eq!(a.elements[0].coordinates, vec![1]);
    assert!(a.elements[0].stiffness && !a.elements[0].damping);
    assert_eq!(a.elements[1].coordinates, vec![1]);
    assert!(!a.elements[1].stiffness && a.elements[1].damping);
    assert_eq!(a.elements[2].coordinates, vec![0, 1]);
    let full = pattern(&["xx", "xx"]);
    assert_eq!(a.mass, full);
    assert_eq!(a.stiffness, full);
    assert_eq!(a.damping, full);
    assert_eq!(a.tangent, full);
    assert_eq!(a.elimination_order, vec![1, 0]);
    assert_eq!(a.factor, pattern(&["x.", "xx"]));
    assert_eq!(a.factor_nnz(), 3);
    assert_eq!(a.fill_in, 0);
    assert_eq!(a.body_paths, vec![vec![0], vec![0, 1]]);
}

#[test]
fn quarter_car_without_tyre_spring_has_diagonal_k() {
    let yaml = std::fs::read_to_string(common::models_dir().join("quarter_car.yaml")).unwrap();
    let cut = yaml.find("  - {name: tyre").unwrap();
    let a = Analysis::new(&model_str(&yaml[..cut]));
    assert_eq!(a.stiffness, pattern(&["..", ".x"]));
    assert_eq!(a.damping, pattern(&["..", ".x"]));
    assert_eq!(a.tangent, pattern(&["xx", "xx"]));
}

#[test]
fn floating_tree_mass_pattern_is_the_ancestor_relation() {
    let m = model("floating_tree.yaml");
    let a = Analysis::new(&m);
    // 0..5 base (free), 6 s (slider on base), 7 phi (disc on slider), 8 psi (arm on base).
    let expected = pattern(&[
        "xxxxxxxxx",
        "xxxxxxxxx",
        "xxxxxxxxx",
        "xxxxxxxxx",
        "xxxxxxxxx",
        "xxxxxxxxx",
        "xxxxxxxx.",
        "xxxxxxxx.",
        "xxxxxx..x",
    ]);
    assert_eq!(a.mass, expected);
    assert!(a.mass.is_symmetric());
    assert_eq!(a.mass.nnz(), 77);
    assert_eq!(
        a.body_paths,
        vec![
            vec![0, 1, 2, 3, 4, 5],
            vec![0, 1, 2, 3, 4, 5, 6],
            vec![0, 1, 2, 3, 4, 5, 6, 7],
            vec![0, 1, 2, 3, 4, 5, 8],
        ]
    );
    assert_eq!(a.tree.joint_depth, vec![0, 1, 2, 1]);
    assert_eq!(a.elimination_order, vec![7, 6, 8, 0, 1, 2, 3, 4, 5]);
}

#[test]
fn spring_between_two_branches_does_not_touch_the_base() {
    let a = Analysis::new(&model("floating_tree.yaml"));
    // link: slider to arm; their common ancestor is the base: only s and psi change its length.
    assert_eq!(a.elements[0].coordinates, vec![6, 8]);
    let mut k = Pattern::empty(9);
    k.add_block(&[6, 8]);
    assert_eq!(a.stiffness, k);
    assert_eq!(a.damping, k);
    // T adds the (s, psi) coupling to M; eliminating the leaves first makes no fill.
    assert!(a.tangent.get(6, 8) && a.tangent.get(8, 6) && !a.mass.get(6, 8));
    assert_eq!(a.tangent.nnz(), 79);
    assert_eq!(a.fill_in, 0);
    assert_eq!(a.factor_nnz(), a.tangent.nnz_lower());
}

const TREE_WITH_SPRINGS: &str = "\
vdyn: 1
name: lca
bodies:
  - {name: base, mass: 10, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: slider, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: disc, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: arm, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
joints:
  - {name: float, type: free, parent: ground, child: base, coordinates: [x, y, z, a, b, c]}
  - {name: slide, type: prismatic, parent: base, child: slider, axis: [0, 0, 1], coordinates: [s]}
  - {name: spin, type: revolute, parent: slider, child: disc, axis: [0, 1, 0], coordinates: [phi]}
  - {name: hinge, type: revolute, parent: base, child: arm, axis: [1, 0, 0], coordinates: [psi]}
forces:
  - {name: disc_arm, type: point_spring_damper, a: {body: disc, point: [0, 0, 1]}, b: {body: arm, point: [0, 1, 0]}, stiffness: 1, free_length: 1}
  - {name: slider_disc, type: point_spring_damper, a: {body: slider, point: [0, 0, 1]}, b: {body: disc, point: [0, 1, 0]}, stiffness: 1, free_length: 1}
  - {name: base_disc, type: point_spring_damper, a: {body: base, point: [0, 0, 1]}, b: {body: disc, point: [0, 1, 0]}, stiffness: 1, free_length: 1}
  - {name: ground_disc, type: point_spring_damper, a: {body: ground, point: [0, 0, 1]}, b: {body: disc, point: [0, 1, 0]}, stiffness: 1, free_length: 1}
  - {name: ground_base, type: point_spring_damper, a: {body: ground, point: [0, 0, 1]}, b: {body: base, point: [0, 1, 0]}, stiffness: 1, free_length: 1}
  - {name: aero, type: aero, body: arm, point: [0, 0, 0], cd: 1, area: 1}
";

#[test]
fn lowest_common_ancestor_rule() {
    let m = model_str(TREE_WITH_SPRINGS);
    let a = Analysis::new(&m);
    let (base, slider, disc, arm) = (Some(0), Some(1), Some(2), Some(3));
    assert_eq!(a.tree.lowest_common_ancestor(disc, arm), base);
    assert_eq!(a.tree.lowest_common_ancestor(slider, disc), slider);
    assert_eq!(a.tree.lowest_common_ancestor(disc, disc), disc);
    assert_eq!(a.tree.lowest_common_ancestor(None, disc), None);
    assert_eq!(a.tree.lowest_common_ancestor(arm, None), None);
    let sets: Vec<&[usize]> = a
        .elements
        .iter()
        .map(|e| e.coordinates.as_slice())
        .collect();
    assert_eq!(sets[0], [6, 7, 8]); // disc-arm: below the base on both sides
    assert_eq!(sets[1], [7]); // slider-disc: only the disc's spin
    assert_eq!(sets[2], [6, 7]); // base-disc: slide and spin
    assert_eq!(sets[3], [0, 1, 2, 3, 4, 5, 6, 7]); // ground-disc: the whole path
    assert_eq!(sets[4], [0, 1, 2, 3, 4, 5]); // ground-base: the free joint
    assert_eq!(sets[5], [0, 1, 2, 3, 4, 5, 8]); // aero on the arm: path(arm)
}

#[test]
fn wheel_torque_is_on_the_spin_coordinate_and_has_no_tangent() {
    let a = Analysis::new(&model_str(WHEEL));
    assert_eq!(a.elements[0].coordinates, vec![1]);
    assert!(!a.elements[0].stiffness && !a.elements[0].damping);
    assert_eq!(a.stiffness.nnz(), 0);
    assert_eq!(a.damping.nnz(), 0);
}

/// Three pendulums on the ground; springs join the first to each of the others (a star).
fn star(centre_first: bool) -> String {
    let (c, l, r) = if centre_first {
        ("p0", "p1", "p2")
    } else {
        ("p2", "p0", "p1")
    };
    let mut bodies = ["p0", "p1", "p2"]
        .iter()
        .map(|b| {
            format!("  - {{name: {b}, mass: 1, com: [0, 0, -1], inertia: [1, 1, 1, 0, 0, 0]}}\n")
        })
        .collect::<String>();
    bodies.insert_str(0, "bodies:\n");
    let joints: String = (0..3)
        .map(|i| {
            format!(
                "  - {{name: j{i}, type: revolute, parent: ground, child: p{i}, origin: [{i}, 0, 0], axis: [0, 1, 0], coordinates: [q{i}]}}\n"
            )
        })
        .collect();
    format!(
        "vdyn: 1\nname: star\n{bodies}joints:\n{joints}forces:\n\
         \x20 - {{name: s1, type: point_spring_damper, a: {{body: {c}, point: [0, 0, -1]}}, b: {{body: {l}, point: [0, 0, -1]}}, stiffness: 10, free_length: 1}}\n\
         \x20 - {{name: s2, type: point_spring_damper, a: {{body: {c}, point: [0, 0, -1]}}, b: {{body: {r}, point: [0, 0, -1]}}, stiffness: 10, free_length: 1}}\n"
    )
}

#[test]
fn fill_of_a_star_by_hand() {
    // Centre q0 eliminated first: its neighbours q1, q2 become coupled, one fill entry.
    let a = Analysis::new(&model_str(&star(true)));
    assert_eq!(a.mass, pattern(&["x..", ".x.", "..x"]));
    assert_eq!(a.tangent, pattern(&["xxx", "xx.", "x.x"]));
    assert_eq!(a.elimination_order, vec![0, 1, 2]);
    assert_eq!(a.factor, pattern(&["x..", "xx.", "xxx"]));
    assert_eq!(a.fill_in, 1);
    assert_eq!(a.factor_nnz(), 6);
    assert_eq!(a.tangent.nnz_lower(), 5);
    // Centre last (q2): the leaves q0, q1 go first and nothing fills.
    let b = Analysis::new(&model_str(&star(false)));
    assert_eq!(b.tangent, pattern(&["x.x", ".xx", "xxx"]));
    assert_eq!(b.factor, pattern(&["x..", ".x.", "xxx"]));
    assert_eq!(b.fill_in, 0);
}

/// A numeric LDLᵀ of a matrix with generic values on the pattern of T, eliminated in the
/// analysis' order: its non-zeros must be exactly the symbolic factor (generic values cannot
/// cancel).
fn assert_symbolic_matches_numeric(a: &Analysis) {
    let n = a.nq;
    let order = &a.elimination_order;
    // Deterministic generic values; diagonal dominance keeps the pivots away from zero.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        0.5 + (seed % 1000) as f64 / 1000.0
    };
    let mut t = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..i {
            if a.tangent.get(i, j) {
                let v = next();
                t[i][j] = v;
                t[j][i] = v;
            }
        }
        t[i][i] = 10.0 * n as f64 + next();
    }
    let mut p = vec![vec![0.0; n]; n];
    for (r, &i) in order.iter().enumerate() {
        for (c, &j) in order.iter().enumerate() {
            p[r][c] = t[i][j];
        }
    }
    // Right-looking LDLᵀ on the full matrix: L(i, k) = p(i, k) / p(k, k), then the Schur
    // complement update of the trailing block.
    let mut l = vec![vec![0.0; n]; n];
    for k in 0..n {
        let d = p[k][k];
        for i in (k + 1)..n {
            l[i][k] = p[i][k] / d;
        }
        for i in (k + 1)..n {
            for j in (k + 1)..n {
                p[i][j] -= l[i][k] * p[k][j];
            }
        }
    }
    let p = l;
    for i in 0..n {
        for j in 0..i {
            let numeric = p[i][j].abs() > 1e-14;
            assert_eq!(
                numeric,
                a.factor.get(i, j),
                "L({i}, {j}) = {} but symbolic says {}",
                p[i][j],
                a.factor.get(i, j)
            );
        }
        assert!(a.factor.get(i, i));
    }
}

#[test]
fn symbolic_factor_equals_numeric_factor() {
    assert_symbolic_matches_numeric(&Analysis::new(&model_str(&star(true))));
    assert_symbolic_matches_numeric(&Analysis::new(&model_str(&star(false))));
    assert_symbolic_matches_numeric(&Analysis::new(&model_str(TREE_WITH_SPRINGS)));
    for name in [
        "quarter_car.yaml",
        "floating_tree.yaml",
        "double_pendulum.yaml",
        "spring_pendulum.yaml",
    ] {
        assert_symbolic_matches_numeric(&Analysis::new(&model(name)));
    }
}

#[test]
fn analysis_is_deterministic() {
    let m = model("floating_tree.yaml");
    let (a, b) = (Analysis::new(&m), Analysis::new(&m));
    assert_eq!(a.tangent, b.tangent);
    assert_eq!(a.factor, b.factor);
    assert_eq!(a.elimination_order, b.elimination_order);
    assert_eq!(a.elements, b.elements);
}

#[test]
fn double_pendulum_chain_is_dense_and_eliminated_tip_first() {
    let a = Analysis::new(&model("double_pendulum.yaml"));
    assert_eq!(a.mass, pattern(&["xx", "xx"]));
    assert_eq!(a.elimination_order, vec![1, 0]);
    assert_eq!(a.fill_in, 0);
}

const WHEEL: &str = "\
vdyn: 1
name: wheel
inputs: [{name: torque, unit: N m}]
bodies:
  - {name: hub, mass: 10, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: wheel, mass: 1, com: [0, 0.05, 0], inertia: [0.6, 1.0, 0.6, 0, 0, 0]}
joints:
  - {name: lift, type: prismatic, parent: ground, child: hub, axis: [0, 0, 1], coordinates: [z]}
  - {name: spin, type: revolute, parent: hub, child: wheel, origin: [0, 0.8, 0], axis: [0, 1, 0], coordinates: [phi]}
forces:
  - {name: drive, type: wheel_torque, wheel: wheel, input: torque}
";

#[test]
fn axisymmetric_wheel_spin_is_cyclic() {
    assert_eq!(Analysis::new(&model_str(WHEEL)).cyclic, vec![1]);
    // Each of these makes the spin angle appear in M or Q.
    let breakers = [
        (
            "inertia: [0.6, 1.0, 0.6, 0, 0, 0]",
            "inertia: [0.6, 1.0, 0.6, 0, 0.01, 0]",
        ), // not isotropic
        (
            "inertia: [0.6, 1.0, 0.6, 0, 0, 0]",
            "inertia: [0.6, 1.0, 0.5, 0, 0, 0]",
        ), // unequal moments
        (
            "inertia: [0.6, 1.0, 0.6, 0, 0, 0]",
            "inertia: [0.6, 1.0, 0.6, 0.01, 0, 0]",
        ), // axis not principal
        ("com: [0, 0.05, 0]", "com: [0.01, 0.05, 0]"), // COM off the axis
    ];
    for (from, to) in breakers {
        let yaml = WHEEL.replace(from, to);
        assert_eq!(
            Analysis::new(&model_str(&yaml)).cyclic,
            Vec::<usize>::new(),
            "{to}"
        );
    }
    let spring = format!(
        "{WHEEL}  - {{name: s, type: point_spring_damper, a: {{body: hub, point: [0, 0, 0]}}, b: {{body: wheel, point: [0.3, 0, 0]}}, stiffness: 1, free_length: 1}}\n"
    );
    assert!(Analysis::new(&model_str(&spring)).cyclic.is_empty());
    let torsion =
        format!("{WHEEL}  - {{name: s, type: coordinate_spring, coordinate: phi, stiffness: 1}}\n");
    assert!(Analysis::new(&model_str(&torsion)).cyclic.is_empty());
    // A tyre centred on the axis keeps the spin cyclic; one off the axis does not.
    let scratch = common::Scratch::new("cyclic");
    scratch.write("t.tir", "[MODEL]\n");
    for (offset, cyclic) in [("[0, 0.1, 0]", vec![1]), ("[0.1, 0, 0]", vec![])] {
        let yaml = format!(
            "{WHEEL}  - {{name: t, type: tyre, wheel: wheel, tir: t.tir, offset: {offset}}}\n"
        );
        let path = scratch.write("m.yaml", &yaml);
        let m = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(Analysis::new(&m).cyclic, cyclic, "offset {offset}");
    }
    // The disc of floating_tree has Ixz != 0 about its y spin axis: not cyclic.
    assert!(Analysis::new(&model("floating_tree.yaml"))
        .cyclic
        .is_empty());
}
