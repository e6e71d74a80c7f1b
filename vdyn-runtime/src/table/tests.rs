//! Evaluation tests: exactness on linear data, accuracy on smooth data, derivative consistency,
//! continuity, linear extrapolation (C¹) beyond the range, clamping, the `error` mode.

// Index loops over i, j mirror the ∂²/∂x_i∂x_j they check.
#![allow(clippy::needless_range_loop)]

use super::*;

/// A 1-D table of `f` on `n` points from `start` with `step`.
fn table_1d(start: f64, step: f64, n: usize, f: impl Fn(f64) -> f64) -> Table {
    let values = (0..n).map(|k| f(start + k as f64 * step)).collect();
    Table::from_grid(
        vec![Axis {
            name: "x".into(),
            start,
            step,
            len: n,
        }],
        vec!["f".into()],
        vec![values],
    )
    .expect("valid grid")
}

/// A 2-D table of `f` on `n1 × n2` points.
fn table_2d(a1: (f64, f64, usize), a2: (f64, f64, usize), f: impl Fn(f64, f64) -> f64) -> Table {
    let mut values = Vec::new();
    for i in 0..a1.2 {
        for j in 0..a2.2 {
            values.push(f(a1.0 + i as f64 * a1.1, a2.0 + j as f64 * a2.1));
        }
    }
    let axis = |name: &str, a: (f64, f64, usize)| Axis {
        name: name.into(),
        start: a.0,
        step: a.1,
        len: a.2,
    };
    Table::from_grid(
        vec![axis("x", a1), axis("y", a2)],
        vec!["f".into()],
        vec![values],
    )
    .expect("valid grid")
}

/// `n` points spread over `[a, b]`, not aligned with the grid.
fn samples(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| a + (b - a) * (k as f64 + 0.37) / n as f64)
}

#[test]
fn linear_data_1d_is_reproduced_with_exact_derivatives() {
    let f = |x: f64| 0.3 + 2.5 * x;
    let table = table_1d(-0.1, 0.01, 21, f);
    let mut worst = [0.0f64; 3];
    let grid = (0..21).map(|k| -0.1 + k as f64 * 0.01);
    for x in samples(-0.1, 0.1, 997).chain(grid) {
        let v = table.eval_output(0, &[x]);
        worst[0] = worst[0].max((v.value - f(x)).abs());
        worst[1] = worst[1].max((v.d[0] - 2.5).abs());
        worst[2] = worst[2].max(v.dd[0][0].abs());
        assert_eq!(
            (v.d[1], v.dd[0][1], v.dd[1][0], v.dd[1][1]),
            (0.0, 0.0, 0.0, 0.0)
        );
    }
    eprintln!("linear 1-D worst errors: value, d, dd = {worst:?}");
    assert!(
        worst[0] < 1e-14 && worst[1] < 1e-13 && worst[2] == 0.0,
        "{worst:?}"
    );
    assert_eq!(table.clamp_count(), 0);
}

#[test]
fn two_points_give_linear_interpolation() {
    let table = table_1d(1.0, 2.0, 2, |x| 5.0 - 3.0 * x);
    let v = table.eval_output(0, &[2.2]);
    assert!((v.value - (5.0 - 6.6)).abs() < 1e-14);
    assert!((v.d[0] + 3.0).abs() < 1e-15);
    assert_eq!(v.dd[0][0], 0.0);
}

#[test]
fn sine_is_interpolated_accurately_with_analytic_derivatives() {
    // Natural end conditions (f'' = 0) are wrong at x = 2 where sin'' = -sin 2, so the error
    // is measured away from the ends, where the spline converges at O(h⁴), O(h³), O(h²).
    let table = table_1d(0.0, 0.01, 201, f64::sin);
    let mut worst = [0.0f64; 3];
    for x in samples(0.2, 1.8, 3001) {
        let v = table.eval_output(0, &[x]);
        worst[0] = worst[0].max((v.value - x.sin()).abs());
        worst[1] = worst[1].max((v.d[0] - x.cos()).abs());
        worst[2] = worst[2].max((v.dd[0][0] + x.sin()).abs());
    }
    eprintln!("sin 1-D interior worst errors: value, d, dd = {worst:?}");
    assert!(
        worst[0] < 1e-10 && worst[1] < 3e-8 && worst[2] < 3e-5,
        "{worst:?}"
    );
    // Over the whole range, including the end cells.
    let mut worst_value = 0.0f64;
    for x in samples(0.0, 2.0, 3001) {
        worst_value = worst_value.max((table.eval_output(0, &[x]).value - x.sin()).abs());
    }
    // About h² |sin''(2)| / 20 from the natural end condition at x = 2.
    eprintln!("sin 1-D full-range worst value error = {worst_value:e}");
    assert!(worst_value < 1e-5, "{worst_value}");
    // On [0, π], where sin'' vanishes at both ends, the natural spline is right everywhere.
    let table = table_1d(0.0, std::f64::consts::PI / 300.0, 301, f64::sin);
    let mut worst_value = 0.0f64;
    for x in samples(0.0, std::f64::consts::PI, 3001) {
        worst_value = worst_value.max((table.eval_output(0, &[x]).value - x.sin()).abs());
    }
    eprintln!("sin on [0, π] full-range worst value error = {worst_value:e}");
    assert!(worst_value < 1e-9, "{worst_value}");
}

#[test]
fn cubic_data_is_reproduced_in_the_interior() {
    // The natural end condition's error decays by 2 - √3 ≈ 0.27 per node, so 20 nodes in it
    // is at round-off level.
    let f = |x: f64| 0.5 * x * x * x - x * x + 0.2;
    let table = table_1d(-2.0, 0.05, 81, f);
    let mut worst = [0.0f64; 3];
    for x in samples(-1.0, 1.0, 501) {
        let v = table.eval_output(0, &[x]);
        worst[0] = worst[0].max((v.value - f(x)).abs());
        worst[1] = worst[1].max((v.d[0] - (1.5 * x * x - 2.0 * x)).abs());
        worst[2] = worst[2].max((v.dd[0][0] - (3.0 * x - 2.0)).abs());
    }
    eprintln!("cubic 1-D interior worst errors: value, d, dd = {worst:?}");
    assert!(
        worst[0] < 1e-13 && worst[1] < 1e-11 && worst[2] < 1e-9,
        "{worst:?}"
    );
}

#[test]
fn second_derivative_1d_matches_differences_of_the_first() {
    let table = table_1d(-1.0, 0.1, 21, |x| (2.0 * x).sin() + x * x);
    let h = 1e-6;
    for x in samples(-0.999, 0.999, 199) {
        let dd = table.eval_output(0, &[x]).dd[0][0];
        let fd =
            (table.eval_output(0, &[x + h]).d[0] - table.eval_output(0, &[x - h]).d[0]) / (2.0 * h);
        assert!(
            (dd - fd).abs() < 1e-6 * (1.0 + dd.abs()),
            "x {x}: {dd} vs {fd}"
        );
        let d = table.eval_output(0, &[x]).d[0];
        let fd = (table.eval_output(0, &[x + h]).value - table.eval_output(0, &[x - h]).value)
            / (2.0 * h);
        assert!(
            (d - fd).abs() < 1e-6 * (1.0 + d.abs()),
            "x {x}: {d} vs {fd}"
        );
    }
}

#[test]
fn value_slope_and_curvature_are_continuous_across_cells_1d() {
    // Either side of each interior node, extrapolated to the node by one Taylor term, the two
    // cells agree on value and slope (error δ² f'') and on curvature (error δ f''').
    let table = table_1d(0.0, 0.25, 9, |x| (3.0 * x).cos() * x);
    let delta = 1e-7;
    for k in 1..8 {
        let node = k as f64 * 0.25;
        let l = table.eval_output(0, &[node - delta]);
        let r = table.eval_output(0, &[node + delta]);
        let value_jump = (l.value + delta * l.d[0]) - (r.value - delta * r.d[0]);
        let slope_jump = (l.d[0] + delta * l.dd[0][0]) - (r.d[0] - delta * r.dd[0][0]);
        let curvature_jump = l.dd[0][0] - r.dd[0][0];
        assert!(
            value_jump.abs() < 1e-12,
            "node {k}: value jump {value_jump}"
        );
        assert!(
            slope_jump.abs() < 1e-11,
            "node {k}: slope jump {slope_jump}"
        );
        assert!(
            curvature_jump.abs() < 1e-5,
            "node {k}: curvature jump {curvature_jump}"
        );
    }
}

#[test]
fn clamping_1d_holds_the_end_value_zeroes_derivatives_and_counts() {
    let f = |x: f64| 1.0 + x + x * x;
    let table = table_1d(-1.0, 0.5, 5, f).with_extrapolation(Extrapolation::Clamp);
    let inside = table.eval_output(0, &[0.3]);
    assert_eq!(table.clamp_count(), 0);
    assert!(inside.d[0] != 0.0);

    let mut out = [TableValue::default()];
    assert!(table.eval(&[-1.5], &mut out));
    assert!((out[0].value - f(-1.0)).abs() < 1e-14);
    assert_eq!((out[0].d[0], out[0].dd[0][0]), (0.0, 0.0));
    assert!(table.eval(&[7.0], &mut out));
    assert!((out[0].value - f(1.0)).abs() < 1e-14);
    assert_eq!((out[0].d[0], out[0].dd[0][0]), (0.0, 0.0));
    assert!(table.eval(&[f64::INFINITY], &mut out));
    assert!(table.eval(&[f64::NEG_INFINITY], &mut out));
    assert_eq!(table.clamp_count(), 4);

    // The ends themselves, and round-off beyond them, are in range.
    assert!(!table.eval(&[1.0], &mut out));
    assert!(out[0].d[0] != 0.0);
    assert!(!table.eval(&[1.0 + 1e-14], &mut out));
    assert!(!table.eval(&[-1.0 - 1e-14], &mut out));
    assert_eq!(table.clamp_count(), 4);

    // NaN is not clamped: it propagates for the solver to catch.
    assert!(!table.eval(&[f64::NAN], &mut out));
    assert!(out[0].value.is_nan() && out[0].d[0].is_nan());
    // So does a missing coordinate; a missing output is NaN too.
    assert!(!table.eval(&[], &mut out));
    assert!(out[0].value.is_nan());
    assert!(table.eval_output(3, &[0.0]).value.is_nan());

    let copy = table.clone();
    assert_eq!(copy.clamp_count(), 4);
    table.reset_clamp_count();
    assert_eq!((table.clamp_count(), copy.clamp_count()), (0, 4));
    assert_eq!(table.range(0), (-1.0, 1.0));
    assert!(table.range(1).0.is_nan());
}

#[test]
fn plane_2d_is_reproduced_with_exact_derivatives_and_no_curvature() {
    let f = |x: f64, y: f64| 0.2 + 1.5 * x - 0.7 * y;
    let table = table_2d((-0.1, 0.02, 11), (-0.5, 0.1, 11), f);
    let mut worst = [0.0f64; 4];
    for x in samples(-0.1, 0.1, 41) {
        for y in samples(-0.5, 0.5, 43) {
            let v = table.eval_output(0, &[x, y]);
            worst[0] = worst[0].max((v.value - f(x, y)).abs());
            worst[1] = worst[1].max((v.d[0] - 1.5).abs().max((v.d[1] + 0.7).abs()));
            worst[2] = worst[2].max(v.dd[0][0].abs().max(v.dd[1][1].abs()));
            worst[3] = worst[3].max(v.dd[0][1].abs());
            assert_eq!(v.dd[0][1], v.dd[1][0]);
        }
    }
    eprintln!("plane 2-D worst errors: value, d, dd (pure), dd (mixed) = {worst:?}");
    assert!(worst[0] < 1e-14 && worst[1] < 1e-13, "{worst:?}");
    assert!(worst[2] == 0.0 && worst[3] < 1e-12, "{worst:?}");
}

#[test]
fn product_xy_2d_has_the_right_mixed_derivative() {
    let table = table_2d((-1.0, 0.25, 9), (0.5, 0.1, 6), |x, y| x * y);
    let mut worst = [0.0f64; 3];
    for x in samples(-1.0, 1.0, 37) {
        for y in samples(0.5, 1.0, 23) {
            let v = table.eval_output(0, &[x, y]);
            worst[0] = worst[0].max((v.value - x * y).abs());
            worst[1] = worst[1].max((v.d[0] - y).abs().max((v.d[1] - x).abs()));
            worst[2] = worst[2].max(
                v.dd[0][0]
                    .abs()
                    .max(v.dd[1][1].abs())
                    .max((v.dd[0][1] - 1.0).abs())
                    .max((v.dd[1][0] - 1.0).abs()),
            );
        }
    }
    eprintln!("x*y 2-D worst errors: value, d, dd = {worst:?}");
    assert!(
        worst[0] < 1e-14 && worst[1] < 1e-13 && worst[2] < 1e-12,
        "{worst:?}"
    );
}

#[test]
fn smooth_2d_data_is_interpolated_accurately_with_analytic_derivatives() {
    // sin x cos y on [0, π] × [-π/2, π/2]: the second derivative across each axis vanishes at
    // its ends, so the natural end conditions are right and the error is the spline's O(h⁴).
    use std::f64::consts::PI;
    let (n1, n2) = (101, 101);
    let (h1, h2) = (PI / 100.0, PI / 100.0);
    let f = |x: f64, y: f64| x.sin() * y.cos();
    let table = table_2d((0.0, h1, n1), (-PI / 2.0, h2, n2), f);
    let mut worst = [0.0f64; 3];
    for x in samples(0.0, PI, 53) {
        for y in samples(-PI / 2.0, PI / 2.0, 47) {
            let v = table.eval_output(0, &[x, y]);
            let (s, c, sy, cy) = (x.sin(), x.cos(), y.sin(), y.cos());
            worst[0] = worst[0].max((v.value - s * cy).abs());
            let d = [c * cy, -s * sy];
            let dd = [[-s * cy, -c * sy], [-c * sy, -s * cy]];
            for i in 0..2 {
                worst[1] = worst[1].max((v.d[i] - d[i]).abs());
                for j in 0..2 {
                    worst[2] = worst[2].max((v.dd[i][j] - dd[i][j]).abs());
                }
            }
        }
    }
    eprintln!("sin x cos y 2-D worst errors (h = π/100): value, d, dd = {worst:?}");
    assert!(
        worst[0] < 1.5e-8 && worst[1] < 7e-7 && worst[2] < 2e-4,
        "{worst:?}"
    );
}

#[test]
fn bicubic_is_the_tensor_product_of_natural_splines() {
    // For separable data the tensor-product spline is the product of the 1-D splines, and for
    // data depending on x only it is the 1-D spline of x.
    let g = |x: f64| (2.0 * x).sin() + 0.3 * x * x;
    let h = |y: f64| (y - 0.2).exp();
    let (ax, ay) = ((-1.0, 0.2, 11), (0.0, 0.125, 9));
    let gx = table_1d(ax.0, ax.1, ax.2, g);
    let hy = table_1d(ay.0, ay.1, ay.2, h);
    let product = table_2d(ax, ay, |x, y| g(x) * h(y));
    let x_only = table_2d(ax, ay, |x, _| g(x));
    for x in samples(-1.0, 1.0, 31) {
        for y in samples(0.0, 1.0, 29) {
            let (a, b) = (gx.eval_output(0, &[x]), hy.eval_output(0, &[y]));
            let p = product.eval_output(0, &[x, y]);
            let scale = 1e-12 * (1.0 + a.value.abs() * b.value.abs());
            assert!((p.value - a.value * b.value).abs() < scale);
            assert!((p.d[0] - a.d[0] * b.value).abs() < 10.0 * scale);
            assert!((p.d[1] - a.value * b.d[0]).abs() < 10.0 * scale);
            assert!((p.dd[0][0] - a.dd[0][0] * b.value).abs() < 100.0 * scale);
            assert!((p.dd[1][1] - a.value * b.dd[0][0]).abs() < 100.0 * scale);
            assert!((p.dd[0][1] - a.d[0] * b.d[0]).abs() < 100.0 * scale);
            let q = x_only.eval_output(0, &[x, y]);
            assert!((q.value - a.value).abs() < 1e-14);
            assert!((q.d[0] - a.d[0]).abs() < 1e-13);
            assert!((q.dd[0][0] - a.dd[0][0]).abs() < 1e-12);
            assert_eq!((q.d[1], q.dd[0][1], q.dd[1][1]), (0.0, 0.0, 0.0));
        }
    }
}

#[test]
fn second_derivatives_2d_match_differences_of_the_first() {
    let table = table_2d((-1.0, 0.2, 11), (-0.5, 0.1, 11), |x, y| {
        (1.3 * x + 0.4).sin() * (2.0 * y).cos() + x * y * y
    });
    let eps = 1e-6;
    for x in samples(-0.99, 0.99, 17) {
        for y in samples(-0.49, 0.49, 19) {
            let v = table.eval_output(0, &[x, y]);
            let at = |dx: f64, dy: f64| table.eval_output(0, &[x + dx, y + dy]);
            let (xp, xm, yp, ym) = (at(eps, 0.0), at(-eps, 0.0), at(0.0, eps), at(0.0, -eps));
            let fd = [
                [
                    (xp.d[0] - xm.d[0]) / (2.0 * eps),
                    (xp.d[1] - xm.d[1]) / (2.0 * eps),
                ],
                [
                    (yp.d[0] - ym.d[0]) / (2.0 * eps),
                    (yp.d[1] - ym.d[1]) / (2.0 * eps),
                ],
            ];
            let fd_first = [
                (xp.value - xm.value) / (2.0 * eps),
                (yp.value - ym.value) / (2.0 * eps),
            ];
            for i in 0..2 {
                let tol = 1e-6 * (1.0 + v.d[i].abs());
                assert!((v.d[i] - fd_first[i]).abs() < tol, "d{i} at ({x}, {y})");
                for j in 0..2 {
                    let tol = 1e-6 * (1.0 + v.dd[i][j].abs());
                    assert!(
                        (v.dd[i][j] - fd[i][j]).abs() < tol,
                        "dd{i}{j} at ({x}, {y}): {} vs {}",
                        v.dd[i][j],
                        fd[i][j]
                    );
                }
            }
        }
    }
}

#[test]
fn value_slope_and_curvature_are_continuous_across_cells_2d() {
    let table = table_2d((0.0, 0.25, 6), (0.0, 0.5, 5), |x, y| {
        (2.0 * x - y).sin() + x * y * y
    });
    let delta = 1e-7;
    // Across the lines x = node (axis 0) and y = node (axis 1), at off-grid points along them.
    for axis in 0..2 {
        let (step, nodes) = if axis == 0 { (0.25, 1..5) } else { (0.5, 1..4) };
        for k in nodes {
            for along in samples(0.0, 1.0, 7) {
                let node = k as f64 * step;
                let point = |offset: f64| {
                    if axis == 0 {
                        [node + offset, 2.0 * along]
                    } else {
                        [1.25 * along, node + offset]
                    }
                };
                let l = table.eval_output(0, &point(-delta));
                let r = table.eval_output(0, &point(delta));
                let jump = (l.value + delta * l.d[axis]) - (r.value - delta * r.d[axis]);
                assert!(
                    jump.abs() < 1e-12,
                    "axis {axis} node {k}: value jump {jump}"
                );
                for i in 0..2 {
                    let jump = (l.d[i] + delta * l.dd[axis][i]) - (r.d[i] - delta * r.dd[axis][i]);
                    assert!(jump.abs() < 1e-11, "axis {axis} node {k}: d{i} jump {jump}");
                    for j in 0..2 {
                        let jump = l.dd[i][j] - r.dd[i][j];
                        assert!(
                            jump.abs() < 1e-5,
                            "axis {axis} node {k}: dd{i}{j} jump {jump}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn clamping_2d_zeroes_only_the_clamped_variable_and_counts() {
    let f = |x: f64, y: f64| x * x + 3.0 * x * y + y;
    let table =
        table_2d((-1.0, 0.5, 5), (0.0, 0.25, 5), f).with_extrapolation(Extrapolation::Clamp);
    let inside = table.eval_output(0, &[1.0, 0.6]);
    let mut out = [TableValue::default()];
    // x above its range: value at x = 1, ∂/∂x terms zero, ∂/∂y terms those at x = 1.
    assert!(table.eval(&[1.7, 0.6], &mut out));
    let v = out[0];
    assert_eq!(v.value, inside.value);
    assert_eq!(
        (v.d[0], v.dd[0][0], v.dd[0][1], v.dd[1][0]),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!((v.d[1], v.dd[1][1]), (inside.d[1], inside.dd[1][1]));
    assert!((v.d[1] - 4.0).abs() < 1e-12);
    // Both below.
    assert!(table.eval(&[-3.0, -1.0], &mut out));
    assert!((out[0].value - f(-1.0, 0.0)).abs() < 1e-13);
    assert_eq!(out[0].d, [0.0, 0.0]);
    assert_eq!(out[0].dd, [[0.0; 2]; 2]);
    assert_eq!(table.clamp_count(), 2);
    assert!(!table.eval(&[1.0, 1.0], &mut out));
    assert!(!table.eval(&[f64::NAN, 0.5], &mut out));
    assert!(out[0].value.is_nan());
    assert!(table.eval(&[0.0, f64::INFINITY], &mut out));
    assert!(out[0].value.is_finite());
    assert_eq!(table.clamp_count(), 3);
    assert_eq!(table.range(1), (0.0, 1.0));
}

#[test]
fn eval_fills_every_output_and_agrees_with_eval_output() {
    let axes = vec![
        Axis {
            name: "zbar".into(),
            start: -0.1,
            step: 0.05,
            len: 5,
        },
        Axis {
            name: "steer".into(),
            start: -0.4,
            step: 0.2,
            len: 5,
        },
    ];
    let names: Vec<String> = crate::table::MACRO_TABLE_OUTPUTS
        .iter()
        .map(|s| s.to_string())
        .collect();
    let values: Vec<Vec<f64>> = (0..6)
        .map(|k| {
            (0..25)
                .map(|p| ((p / 5) as f64 * 0.3 + (p % 5) as f64 * 0.7 + k as f64).sin())
                .collect()
        })
        .collect();
    let table = Table::from_grid(axes, names, values).expect("valid grid");
    assert_eq!(table.n_vars(), 2);
    assert_eq!(table.output_index("az"), Some(5));
    let x = [0.013, 0.21];
    let mut out = [TableValue::default(); 6];
    assert!(!table.eval(&x, &mut out));
    for (k, v) in out.iter().enumerate() {
        assert_eq!(*v, table.eval_output(k, &x));
    }
    assert!(out[2] != out[3]);
    // A short output slice gets the first outputs only.
    let mut two = [TableValue::default(); 2];
    table.eval(&x, &mut two);
    assert_eq!(two, out[..2]);
}

#[test]
fn from_grid_rejects_inconsistent_shapes() {
    let axis = |len: usize, step: f64| Axis {
        name: "x".into(),
        start: 0.0,
        step,
        len,
    };
    let f = || vec!["f".to_string()];
    let message = |r: Result<Table, TableError>| match r {
        Err(e @ TableError::Shape(_)) => e.to_string(),
        other => panic!("expected a shape error, got {other:?}"),
    };
    assert!(message(Table::from_grid(vec![], f(), vec![vec![]])).contains("1 or 2 axes"));
    let three = vec![axis(2, 1.0), axis(2, 1.0), axis(2, 1.0)];
    assert!(message(Table::from_grid(three, f(), vec![vec![0.0; 8]])).contains("got 3"));
    assert!(
        message(Table::from_grid(vec![axis(1, 1.0)], f(), vec![vec![0.0]])).contains("at least 2")
    );
    assert!(message(Table::from_grid(
        vec![axis(3, 0.0)],
        f(),
        vec![vec![0.0; 3]]
    ))
    .contains("step positive"));
    assert!(message(Table::from_grid(
        vec![axis(3, f64::NAN)],
        f(),
        vec![vec![0.0; 3]]
    ))
    .contains("step positive"));
    assert!(message(Table::from_grid(
        vec![axis(3, 1.0)],
        f(),
        vec![vec![0.0; 4]]
    ))
    .contains("has 4 values, the grid has 3"));
    assert!(
        message(Table::from_grid(vec![axis(3, 1.0)], vec![], vec![])).contains("at least 1 output")
    );
    assert!(message(Table::from_grid(
        vec![axis(3, 1.0)],
        f(),
        vec![vec![0.0; 3]; 2]
    ))
    .contains("1 output name(s) for 2"));
    let nan = vec![vec![0.0, f64::NAN, 1.0]];
    assert!(message(Table::from_grid(vec![axis(3, 1.0)], f(), nan)).contains("not finite"));
    let grid2 = vec![axis(2, 1.0), axis(3, 1.0)];
    assert!(message(Table::from_grid(grid2, f(), vec![vec![0.0; 5]])).contains("grid has 6"));
}

#[test]
fn a_linear_macro_table_behaves_like_a_prismatic_joint() {
    // The solver checks a macro-joint with z = zbar (and az = steer) against a prismatic joint
    // to 1e-12, so the table must give z = zbar, ∂z/∂zbar = 1 and zero second derivatives.
    let (zbar, steer) = ((-0.1, 0.01, 21), (-0.5, 0.05, 21));
    let mut values = vec![Vec::new(); 6];
    for i in 0..zbar.2 {
        for j in 0..steer.2 {
            let z = zbar.0 + i as f64 * zbar.1;
            let s = steer.0 + j as f64 * steer.1;
            for (k, v) in [0.1, 0.75, z, 0.0, 0.0, s].into_iter().enumerate() {
                values[k].push(v);
            }
        }
    }
    let axis = |name: &str, a: (f64, f64, usize)| Axis {
        name: name.into(),
        start: a.0,
        step: a.1,
        len: a.2,
    };
    let names = crate::table::MACRO_TABLE_OUTPUTS.map(String::from).to_vec();
    let table = Table::from_grid(
        vec![axis("zbar_fl", zbar), axis("steer_fl", steer)],
        names,
        values,
    )
    .expect("valid grid");
    let mut out = [TableValue::default(); 6];
    let mut worst = [0.0f64; 3];
    for q in samples(-0.1, 0.1, 61) {
        for s in samples(-0.5, 0.5, 59) {
            assert!(!table.eval(&[q, s], &mut out));
            worst[0] = worst[0]
                .max((out[2].value - q).abs())
                .max((out[5].value - s).abs());
            worst[1] = worst[1]
                .max((out[2].d[0] - 1.0).abs())
                .max((out[5].d[1] - 1.0).abs())
                .max(out[2].d[1].abs())
                .max(out[5].d[0].abs());
            for o in &out {
                for row in &o.dd {
                    worst[2] = worst[2].max(row[0].abs()).max(row[1].abs());
                }
            }
            assert_eq!((out[0].value, out[0].d), (0.1, [0.0, 0.0]));
        }
    }
    eprintln!("linear macro table worst errors: value, d, dd = {worst:?}");
    assert!(
        worst[0] < 1e-15 && worst[1] < 1e-13 && worst[2] == 0.0,
        "{worst:?}"
    );
}

#[test]
fn a_table_rebuilt_from_its_coefficients_evaluates_identically() {
    let axes = vec![
        Axis {
            name: "a".into(),
            start: -1.0,
            step: 0.5,
            len: 5,
        },
        Axis {
            name: "b".into(),
            start: 0.0,
            step: 1.0,
            len: 3,
        },
    ];
    let values: Vec<f64> = (0..15).map(|k| ((k * 7 % 11) as f64).sin()).collect();
    let table =
        Table::from_grid(axes.clone(), vec!["y".into()], vec![values]).expect("a valid grid");
    let copy = Table::from_coefficients(
        axes.clone(),
        vec!["y".into()],
        table.coefficients().to_vec(),
    )
    .expect("valid coefficients");
    for x in [[-0.9, 0.2], [0.3, 1.7], [0.99, 1.99], [5.0, -3.0]] {
        assert_eq!(table.eval_output(0, &x), copy.eval_output(0, &x));
    }
    let short = table.coefficients()[1..].to_vec();
    assert!(Table::from_coefficients(axes, vec!["y".into()], short).is_err());
}

/// Value and first derivatives of the 1-D table just inside and just outside `edge`.
fn across_1d(table: &Table, edge: f64, outward: f64) -> (TableValue, TableValue) {
    let h = 1e-7;
    (
        table.eval_output(0, &[edge - outward * h]),
        table.eval_output(0, &[edge + outward * h]),
    )
}

#[test]
fn linear_extrapolation_1d_continues_value_and_slope_with_zero_curvature() {
    // Curved data: the slope at each end is far from zero and the curvature is not.
    let f = |x: f64| (2.0 * x).sin() + 0.3 * x * x * x + x;
    let table = table_1d(-1.0, 0.1, 21, f);
    assert_eq!(table.extrapolation(), Extrapolation::Linear);
    for (edge, outward) in [(-1.0, -1.0), (1.0, 1.0)] {
        let at_edge = table.eval_output(0, &[edge]);
        assert!(at_edge.d[0].abs() > 0.5, "slope {} at {edge}", at_edge.d[0]);
        // C¹ across the edge: over 2e-7 the value moves by slope × 2e-7 and the slope by
        // at most a round-off (the natural spline's curvature is zero at its ends).
        let (inside, outside) = across_1d(&table, edge, outward);
        let jump = outside.value - inside.value - at_edge.d[0] * 2e-7 * outward;
        assert!(jump.abs() < 1e-12, "value jump {jump} at {edge}");
        assert!(
            (outside.d[0] - inside.d[0]).abs() < 1e-6,
            "slope jump at {edge}: {} vs {}",
            inside.d[0],
            outside.d[0]
        );
        // Beyond: the tangent line at the edge, zero curvature.
        for distance in [0.05, 0.3, 4.0] {
            let x = edge + outward * distance;
            let mut out = [TableValue::default()];
            assert!(table.eval(&[x], &mut out));
            let line = at_edge.value + at_edge.d[0] * (x - edge);
            assert!(
                (out[0].value - line).abs() < 1e-12 * (1.0 + line.abs()),
                "{} vs {line} at {x}",
                out[0].value
            );
            assert!((out[0].d[0] - at_edge.d[0]).abs() < 1e-12);
            assert_eq!(out[0].dd[0][0], 0.0);
        }
    }
    // An infinite point has no tangent line: NaN, not counted (the solver catches it).
    let mut out = [TableValue::default()];
    assert!(!table.eval(&[f64::INFINITY], &mut out));
    assert!(out[0].value.is_nan());
    assert_eq!(table.range_exits(), 6 + 2);
    assert_eq!(table.range_violation(), None);
}

/// Central differences of value → first derivatives and of first → second derivatives.
fn check_derivatives_2d(table: &Table, x: [f64; 2], tolerance: f64) {
    let h = 1e-6;
    let at = table.eval_output(0, &x);
    for i in 0..2 {
        let mut plus = x;
        let mut minus = x;
        plus[i] += h;
        minus[i] -= h;
        let (p, m) = (table.eval_output(0, &plus), table.eval_output(0, &minus));
        let d = (p.value - m.value) / (2.0 * h);
        assert!(
            (d - at.d[i]).abs() < tolerance,
            "∂/∂x{i} at {x:?}: {d} vs {}",
            at.d[i]
        );
        for j in 0..2 {
            let dd = (p.d[j] - m.d[j]) / (2.0 * h);
            assert!(
                (dd - at.dd[i][j]).abs() < tolerance,
                "∂²/∂x{i}∂x{j} at {x:?}: {dd} vs {}",
                at.dd[i][j]
            );
        }
    }
}

#[test]
fn linear_extrapolation_2d_is_c1_across_edges_and_corners_and_linear_beyond() {
    let f = |x: f64, y: f64| (x + 0.5 * y).sin() + x * x * y;
    let table = table_2d((-1.0, 0.25, 9), (0.0, 0.25, 5), f);
    // x beyond its upper end, y inside: linear in x with the edge's slope, which still varies
    // with y; ∂²/∂x² is zero, the mixed and ∂²/∂y² terms are the extrapolant's own.
    let edge = table.eval_output(0, &[1.0, 0.6]);
    let beyond = table.eval_output(0, &[1.5, 0.6]);
    assert!((beyond.value - (edge.value + 0.5 * edge.d[0])).abs() < 1e-12);
    assert!((beyond.d[0] - edge.d[0]).abs() < 1e-12);
    assert!((beyond.d[1] - (edge.d[1] + 0.5 * edge.dd[0][1])).abs() < 1e-12);
    assert_eq!(beyond.dd[0][0], 0.0);
    assert!((beyond.dd[0][1] - edge.dd[0][1]).abs() < 1e-12);
    // Derivatives are those of the extrapolant (finite differences), outside and in corners.
    for x in [
        [1.5, 0.6],
        [-1.7, 0.3],
        [0.2, 1.4],
        [0.2, -0.5],
        [1.3, 1.2],
        [-1.4, -0.3],
    ] {
        check_derivatives_2d(&table, x, 1e-6);
    }
    // Both beyond (a corner): bilinear, so both pure second derivatives vanish.
    let corner = table.eval_output(0, &[1.3, 1.2]);
    assert_eq!((corner.dd[0][0], corner.dd[1][1]), (0.0, 0.0));
    // C¹ across every edge and at a corner: value and first derivatives continuous.
    let h = 1e-8;
    for (inside, outside) in [
        ([1.0 - h, 0.6], [1.0 + h, 0.6]),
        ([-1.0 + h, 0.6], [-1.0 - h, 0.6]),
        ([0.3, 1.0 - h], [0.3, 1.0 + h]),
        ([0.3, h], [0.3, -h]),
        ([1.0 - h, 1.0 - h], [1.0 + h, 1.0 + h]),
        ([1.2, 1.0 - h], [1.2, 1.0 + h]),
    ] {
        let (a, b) = (
            table.eval_output(0, &inside),
            table.eval_output(0, &outside),
        );
        assert!((a.value - b.value).abs() < 1e-7, "{inside:?}");
        for i in 0..2 {
            assert!(
                (a.d[i] - b.d[i]).abs() < 1e-6,
                "∂/∂x{i} jumps across {inside:?} → {outside:?}: {} vs {}",
                a.d[i],
                b.d[i]
            );
        }
    }
}

#[test]
fn error_mode_extrapolates_and_records_the_first_point_outside() {
    let f = |x: f64| x * x;
    let linear = table_1d(-1.0, 0.5, 5, f);
    let table = table_1d(-1.0, 0.5, 5, f).with_extrapolation(Extrapolation::Error);
    assert!(!table.eval(&[0.5], &mut [TableValue::default()]));
    assert_eq!(table.range_violation(), None);
    for x in [1.25, -3.0] {
        assert_eq!(table.eval_output(0, &[x]), linear.eval_output(0, &[x]));
    }
    assert_eq!(
        table.range_violation(),
        Some(RangeViolation {
            variable: 0,
            value: 1.25
        })
    );
    assert_eq!(table.range_exits(), 2);
    let copy = table.clone();
    table.reset_clamp_count();
    assert_eq!((table.range_exits(), table.range_violation()), (0, None));
    assert_eq!(copy.range_violation().map(|v| v.value), Some(1.25));
    // The second variable of a 2-D table is named by its index.
    let t2 = table_2d((0.0, 1.0, 3), (0.0, 1.0, 3), |x, y| x + y)
        .with_extrapolation(Extrapolation::Error);
    t2.eval_output(0, &[1.0, 2.5]);
    assert_eq!(t2.range_violation().map(|v| v.variable), Some(1));
}

#[test]
fn excursions_name_the_variable_and_the_values_reached_outside_the_range() {
    let table = table_1d(-1.0, 0.5, 5, |x| x);
    assert!(table.excursions("spring").is_empty());
    for x in [0.5, 1.25, 3.0, 2.0, -1.5] {
        table.eval_output(0, &[x]);
    }
    let e = table.excursions("spring");
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0].table, "spring");
    assert_eq!(
        (e[0].range, e[0].reached, e[0].exits),
        ((-1.0, 1.0), (-1.5, 3.0), 4)
    );
    // A side never left reports the range's bound; a clone keeps what was reached.
    let above = table_1d(-1.0, 0.5, 5, |x| x);
    above.eval_output(0, &[1.5]);
    assert_eq!(above.clone().excursions("s")[0].reached, (-1.0, 1.5));
    above.reset_clamp_count();
    assert!(above.excursions("s").is_empty());
    // 2-D: the variable outside is named.
    let t2 = table_2d((0.0, 1.0, 3), (0.0, 1.0, 3), |x, y| x + y);
    t2.eval_output(0, &[1.0, -0.5]);
    let e = t2.excursions("axle");
    assert_eq!(e.len(), 1);
    assert_eq!((e[0].reached, e[0].range), ((-0.5, 2.0), (0.0, 2.0)));
}
