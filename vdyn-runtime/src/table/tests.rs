//! Evaluation tests: exactness on linear data, accuracy on smooth data, derivative consistency,
//! continuity, clamping.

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
    let table = table_1d(-1.0, 0.5, 5, f);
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
