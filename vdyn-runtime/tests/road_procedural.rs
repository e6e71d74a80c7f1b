//! Flat, procedural and height-grid roads against their analytic formulas; normals against
//! finite differences of the height; the analytic triangulation against brute force.

use std::collections::BTreeSet;
use std::f64::consts::PI;
use std::path::PathBuf;

use nalgebra::Vector3;
use vdyn_runtime::road::triangle::triangle_overlaps_box;
use vdyn_runtime::road::{
    build, FrictionRegion, GridInterpolation, Road, RoadConfig, RoadError, TriangleBuffer,
    DEFAULT_TRIANGLE_SIZE,
};

struct Rng(u64);

impl Rng {
    fn range(&mut self, a: f64, b: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a + (b - a) * ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-road-proc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Checks heights against `z`, and normals against central differences of the road's own
/// height, at random points away from the kinks `kinks` (x positions). Returns the worst
/// height and normal errors.
fn check(
    road: &dyn Road,
    z: impl Fn(f64, f64) -> f64,
    kinks: &[f64],
    (x0, x1): (f64, f64),
) -> (f64, f64) {
    let mut rng = Rng(17);
    let e = 1e-6;
    let (mut dz, mut dn) = (0.0f64, 0.0f64);
    for _ in 0..3000 {
        let (x, y) = (rng.range(x0, x1), rng.range(-2.0, 2.0));
        let s = road.surface(x, y).unwrap();
        dz = dz.max((s.height - z(x, y)).abs());
        assert_eq!(road.height(x, y), Some(s.height));
        assert!((s.normal.norm() - 1.0).abs() < 1e-14 && s.normal.z > 0.0);
        if kinks.iter().any(|k| (x - k).abs() < 2.0 * e) {
            continue;
        }
        let gx = (road.height(x + e, y).unwrap() - road.height(x - e, y).unwrap()) / (2.0 * e);
        let gy = (road.height(x, y + e).unwrap() - road.height(x, y - e).unwrap()) / (2.0 * e);
        let n = Vector3::new(-gx, -gy, 1.0).normalize();
        dn = dn.max((n - s.normal).norm());
    }
    (dz, dn)
}

#[test]
fn flat_road_plane_with_slope_and_bank() {
    let (h0, slope, bank): (f64, f64, f64) = (0.4, 0.05, 0.08);
    let road = build(&RoadConfig::Flat {
        height0: h0,
        slope,
        bank,
        mu: 0.9,
        regions: vec![],
        triangle_size: 0.1,
    })
    .unwrap();
    let (dz, dn) = check(
        road.as_ref(),
        |x, y| h0 + x * slope.tan() + y * bank.tan(),
        &[],
        (-50.0, 50.0),
    );
    assert!(dz < 1e-13 && dn < 1e-8, "{dz} {dn}");
    // Conventions: positive slope climbs in +x; positive bank (rotation about +x) lifts +y.
    assert!(road.height(1.0, 0.0).unwrap() > h0 && road.height(0.0, 1.0).unwrap() > h0);
    let n = road.surface(3.0, -1.0).unwrap().normal;
    let expect = Vector3::new(-slope.tan(), -bank.tan(), 1.0).normalize();
    assert!((n - expect).norm() < 1e-15);
    // A level road: the normal is exactly +z.
    let level = build(&RoadConfig::flat(1.0)).unwrap();
    assert_eq!(
        level.surface(12.0, -3.0).unwrap().normal,
        Vector3::new(0.0, 0.0, 1.0)
    );
    assert!(build(&RoadConfig::Flat {
        height0: 0.0,
        slope: 2.0,
        bank: 0.0,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.1
    })
    .is_err());
}

#[test]
fn ramp_bump_cleat_and_sine_follow_their_formulas() {
    let (x0, l, h) = (2.0, 1.5, 0.12);
    let ramp = build(&RoadConfig::Ramp {
        height0: 0.1,
        x0,
        length: l,
        height: h,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01,
    })
    .unwrap();
    let (dz, dn) = check(
        ramp.as_ref(),
        |x, _| 0.1 + h * ((x - x0) / l).clamp(0.0, 1.0),
        &[x0, x0 + l],
        (0.0, 5.0),
    );
    eprintln!("ramp: |Δz| ≤ {dz:.1e}, |Δn| vs finite differences ≤ {dn:.1e}");
    assert!(dz < 1e-15 && dn < 1e-8, "ramp {dz} {dn}");

    let bump = build(&RoadConfig::Bump {
        height0: 0.0,
        x0,
        length: l,
        height: h,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01,
    })
    .unwrap();
    let bump_z = |x: f64, _| {
        if (x0..=x0 + l).contains(&x) {
            0.5 * h * (1.0 - (2.0 * PI * (x - x0) / l).cos())
        } else {
            0.0
        }
    };
    let (dz, dn) = check(bump.as_ref(), bump_z, &[], (0.0, 5.0));
    eprintln!("bump: |Δz| ≤ {dz:.1e}, |Δn| vs finite differences ≤ {dn:.1e}");
    assert!(dz < 1e-15 && dn < 1e-8, "bump {dz} {dn}");
    assert!((bump.height(x0 + 0.5 * l, 0.7).unwrap() - h).abs() < 1e-15);

    // The 20 mm cleat of the enveloping test: 50 mm long, 5 mm rounded flanks.
    let (cx, cl, ch, ce) = (10.0, 0.05, 0.02, 0.005);
    let cleat = build(&RoadConfig::Cleat {
        height0: 0.0,
        x0: cx,
        length: cl,
        height: ch,
        edge: ce,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.002,
    })
    .unwrap();
    let cleat_z = |x: f64, _| {
        let s = x - cx;
        if !(0.0..=cl).contains(&s) {
            0.0
        } else if s < ce {
            0.5 * ch * (1.0 - (PI * s / ce).cos())
        } else if s <= cl - ce {
            ch
        } else {
            0.5 * ch * (1.0 - (PI * (cl - s) / ce).cos())
        }
    };
    let (dz, dn) = check(cleat.as_ref(), cleat_z, &[], (9.98, 10.07));
    eprintln!("cleat: |Δz| ≤ {dz:.1e}, |Δn| vs finite differences ≤ {dn:.1e}");
    assert!(dz < 1e-15 && dn < 1e-7, "cleat {dz} {dn}");
    // C¹ at the flank/plateau joints; steepest slope π h / (2 e) mid-flank.
    for xj in [cx + ce, cx + cl - ce, cx, cx + cl] {
        let a = cleat.surface(xj - 1e-12, 0.0).unwrap().gradient[0];
        let b = cleat.surface(xj + 1e-12, 0.0).unwrap().gradient[0];
        assert!((a - b).abs() < 1e-6, "gradient jumps at {xj}: {a} {b}");
    }
    let steep = cleat.surface(cx + 0.5 * ce, 0.0).unwrap().gradient[0];
    assert!((steep - PI * ch / (2.0 * ce)).abs() < 1e-12);
    assert!(build(&RoadConfig::Cleat {
        height0: 0.0,
        x0: 0.0,
        length: 0.01,
        height: 0.02,
        edge: 0.006,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01
    })
    .is_err());

    let sine = build(&RoadConfig::Sine {
        height0: 0.02,
        x0: 1.0,
        amplitude: 0.03,
        wavelength: 2.5,
        amplitude_y: 0.01,
        wavelength_y: 1.2,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01,
    })
    .unwrap();
    let sine_z = |x: f64, y: f64| {
        0.02 + 0.03 * (2.0 * PI * (x - 1.0) / 2.5).sin() + 0.01 * (2.0 * PI * y / 1.2).sin()
    };
    let (dz, dn) = check(sine.as_ref(), sine_z, &[], (-10.0, 10.0));
    eprintln!("sine: |Δz| ≤ {dz:.1e}, |Δn| vs finite differences ≤ {dn:.1e}");
    assert!(dz < 1e-15 && dn < 1e-8, "sine {dz} {dn}");
}

fn key(v: &[Vector3<f64>; 3]) -> [u64; 9] {
    let mut k = [0u64; 9];
    for (n, p) in v.iter().enumerate() {
        for c in 0..3 {
            k[3 * n + c] = p[c].to_bits();
        }
    }
    k
}

#[test]
fn analytic_triangulation_equals_brute_force_and_lies_on_the_surface() {
    let h = 0.01;
    let regions = vec![FrictionRegion::x_interval(10.02, 10.2, 0.4)];
    let road = build(&RoadConfig::Cleat {
        height0: 0.0,
        x0: 10.0,
        length: 0.05,
        height: 0.02,
        edge: 0.005,
        mu: 1.0,
        regions,
        triangle_size: h,
    })
    .unwrap();
    let mut out = TriangleBuffer::with_capacity(20_000);
    let mut rng = Rng(3);
    for _ in 0..30 {
        // Wheel-sized boxes around the cleat.
        let c = Vector3::new(
            rng.range(9.8, 10.25),
            rng.range(-1.0, 1.0),
            rng.range(-0.05, 0.05),
        );
        let half = Vector3::new(
            rng.range(0.02, 0.35),
            rng.range(0.02, 0.15),
            rng.range(0.005, 0.05),
        );
        let (lo, hi) = (c - half, c + half);
        let n = road.triangles_in_box(lo, hi, &mut out);
        assert!(!out.is_truncated() && n == out.len());
        let got: BTreeSet<[u64; 9]> = out.as_slice().iter().map(|t| key(&t.vertices)).collect();
        assert_eq!(got.len(), n, "duplicates");
        // Brute force over every grid triangle in a margin around the box.
        let z = |x: f64, y: f64| road.height(x, y).unwrap();
        let mut brute = BTreeSet::new();
        let (i0, i1) = (
            ((lo.x / h).floor() as i64) - 3,
            ((hi.x / h).floor() as i64) + 3,
        );
        let (j0, j1) = (
            ((lo.y / h).floor() as i64) - 3,
            ((hi.y / h).floor() as i64) + 3,
        );
        for j in j0..=j1 {
            for i in i0..=i1 {
                let p = |a: i64, b: i64| {
                    Vector3::new(a as f64 * h, b as f64 * h, z(a as f64 * h, b as f64 * h))
                };
                for tri in [
                    [p(i, j), p(i + 1, j), p(i + 1, j + 1)],
                    [p(i, j), p(i + 1, j + 1), p(i, j + 1)],
                ] {
                    if triangle_overlaps_box(&tri, &lo, &hi) {
                        brute.insert(key(&tri));
                    }
                }
            }
        }
        assert_eq!(got, brute);
        for t in out.as_slice() {
            for v in &t.vertices {
                assert_eq!(road.height(v.x, v.y), Some(v.z));
            }
            let cx = (t.vertices[0].x + t.vertices[1].x + t.vertices[2].x) / 3.0;
            assert_eq!(
                t.mu,
                if (10.02..=10.2).contains(&cx) {
                    0.4
                } else {
                    1.0
                }
            );
            assert!(t.normal.z > 0.0 && (t.normal.norm() - 1.0).abs() < 1e-14);
        }
    }
    // A wheel-sized box (0.7 m × 0.3 m) fits the documented default buffer estimate.
    let road = build(&RoadConfig::Bump {
        height0: 0.0,
        x0: 0.0,
        length: 1.0,
        height: 0.05,
        mu: 1.0,
        regions: vec![],
        triangle_size: DEFAULT_TRIANGLE_SIZE,
    })
    .unwrap();
    let n = road.triangles_in_box(
        Vector3::new(-0.35, -0.15, -0.1),
        Vector3::new(0.35, 0.15, 0.1),
        &mut out,
    );
    assert!(n > 4000 && n < 4700, "{n}");
    // Overflow is reported, not a panic.
    let mut small = TriangleBuffer::with_capacity(10);
    assert_eq!(
        road.triangles_in_box(
            Vector3::new(-0.35, -0.15, -0.1),
            Vector3::new(0.35, 0.15, 0.1),
            &mut small
        ),
        10
    );
    assert!(small.is_truncated());
    // Unbounded or absurd boxes and points are refused, not walked.
    let inf = Vector3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    assert_eq!(road.triangles_in_box(-inf, inf, &mut out), 0);
    assert!(out.is_truncated());
    assert!(road.surface(f64::NAN, 0.0).is_none() && road.height(0.0, f64::INFINITY).is_none());
    // Above the road: nothing.
    assert_eq!(
        road.triangles_in_box(
            Vector3::new(-0.35, -0.15, 0.2),
            Vector3::new(0.35, 0.15, 0.3),
            &mut out
        ),
        0
    );
}

#[test]
fn shorthand_constructors_build() {
    let cleat = build(&RoadConfig::cleat(5.0, 0.05, 0.02)).unwrap();
    assert_eq!(cleat.height(5.025, 3.0), Some(0.02));
    assert_eq!(cleat.height(4.9, 0.0), Some(0.0));
    let bump = build(&RoadConfig::bump(1.0, 2.0, 0.1)).unwrap();
    assert!((bump.height(2.0, 0.0).unwrap() - 0.1).abs() < 1e-15);
    let ramp = build(&RoadConfig::ramp(0.0, 10.0, 1.0)).unwrap();
    assert!((ramp.height(5.0, 0.0).unwrap() - 0.5).abs() < 1e-15);
    let sine = build(&RoadConfig::sine(0.01, 4.0)).unwrap();
    assert!((sine.height(1.0, 0.0).unwrap() - 0.01).abs() < 1e-15);
    assert_eq!(
        build(&RoadConfig::default()).unwrap().height(3.0, 4.0),
        Some(0.0)
    );
}

#[test]
fn friction_regions_on_every_kind() {
    let regions = vec![
        FrictionRegion::rectangle(0.0, 5.0, 0.0, 2.0, 0.3),
        FrictionRegion::rectangle(2.0, 3.0, -10.0, 10.0, 0.15),
    ];
    let configs = [
        RoadConfig::Flat {
            height0: 0.0,
            slope: 0.0,
            bank: 0.0,
            mu: 0.95,
            regions: regions.clone(),
            triangle_size: 0.1,
        },
        RoadConfig::Ramp {
            height0: 0.0,
            x0: 1.0,
            length: 3.0,
            height: 0.2,
            mu: 0.95,
            regions: regions.clone(),
            triangle_size: 0.01,
        },
        RoadConfig::Bump {
            height0: 0.0,
            x0: 1.0,
            length: 3.0,
            height: 0.2,
            mu: 0.95,
            regions: regions.clone(),
            triangle_size: 0.01,
        },
        RoadConfig::Cleat {
            height0: 0.0,
            x0: 1.0,
            length: 3.0,
            height: 0.2,
            edge: 0.1,
            mu: 0.95,
            regions: regions.clone(),
            triangle_size: 0.01,
        },
        RoadConfig::Sine {
            height0: 0.0,
            x0: 0.0,
            amplitude: 0.01,
            wavelength: 1.0,
            amplitude_y: 0.0,
            wavelength_y: 0.0,
            mu: 0.95,
            regions: regions.clone(),
            triangle_size: 0.01,
        },
    ];
    for config in &configs {
        let road = build(config).unwrap();
        assert_eq!(road.mu(1.0, 1.0), Some(0.3), "{config:?}");
        assert_eq!(road.mu(2.5, 1.0), Some(0.15));
        assert_eq!(road.mu(2.5, -5.0), Some(0.15));
        assert_eq!(road.mu(1.0, -1.0), Some(0.95));
        assert_eq!(road.surface(4.0, 0.5).unwrap().mu, 0.3);
    }
    let bad = RoadConfig::Flat {
        height0: 0.0,
        slope: 0.0,
        bank: 0.0,
        mu: 1.0,
        regions: vec![FrictionRegion::rectangle(0.0, 1.0, 0.0, 1.0, f64::NAN)],
        triangle_size: 0.1,
    };
    assert!(matches!(build(&bad), Err(RoadError::Config(_))));
}

fn grid_csv(xs: &[f64], ys: &[f64], z: impl Fn(f64, f64) -> f64) -> String {
    let mut text = String::from("# heights [m]\nx\\y");
    for y in ys {
        text += &format!(",{y:e}");
    }
    text.push('\n');
    for &x in xs {
        text += &format!("{x:e}");
        for &y in ys {
            text += &format!(",{:e}", z(x, y));
        }
        text.push('\n');
    }
    text
}

#[test]
fn height_grid_from_csv() {
    let xs: Vec<f64> = (0..21).map(|i| -2.0 + 0.25 * i as f64).collect();
    let ys: Vec<f64> = (0..9).map(|j| -1.0 + 0.25 * j as f64).collect();
    // Bilinear reproduces a bilinear field exactly; the bicubic (Catmull-Rom) a quadratic one.
    let bilinear = |x: f64, y: f64| 0.1 + 0.02 * x - 0.03 * y + 0.01 * x * y;
    let path = temp_file("bilinear.csv", &grid_csv(&xs, &ys, bilinear));
    let road = build(&RoadConfig::HeightGrid {
        path,
        interpolation: GridInterpolation::Bilinear,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01,
    })
    .unwrap();
    let mut rng = Rng(8);
    for _ in 0..1000 {
        let (x, y) = (rng.range(-2.0, 3.0), rng.range(-1.0, 1.0));
        let s = road.surface(x, y).unwrap();
        assert!((s.height - bilinear(x, y)).abs() < 1e-15);
        assert!(
            (s.gradient[0] - (0.02 + 0.01 * y)).abs() < 1e-14
                && (s.gradient[1] - (-0.03 + 0.01 * x)).abs() < 1e-14
        );
    }
    assert!(road.height(3.01, 0.0).is_none() && road.height(0.0, -1.01).is_none());

    let quadratic = |x: f64, y: f64| 0.05 * x * x - 0.02 * x * y + 0.03 * y * y + 0.01 * x;
    let path = temp_file("quadratic.csv", &grid_csv(&xs, &ys, quadratic));
    let road = build(&RoadConfig::HeightGrid {
        path,
        interpolation: GridInterpolation::Bicubic,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01,
    })
    .unwrap();
    let (mut dz, mut dg) = (0.0f64, 0.0f64);
    for _ in 0..1000 {
        // Interior cells: Catmull-Rom is exact for quadratics there.
        let (x, y) = (rng.range(-1.75, 2.75), rng.range(-0.75, 0.75));
        let s = road.surface(x, y).unwrap();
        dz = dz.max((s.height - quadratic(x, y)).abs());
        let g = [0.1 * x - 0.02 * y + 0.01, -0.02 * x + 0.06 * y];
        dg = dg.max(
            (s.gradient[0] - g[0])
                .abs()
                .max((s.gradient[1] - g[1]).abs()),
        );
    }
    assert!(dz < 1e-14 && dg < 1e-13, "bicubic: {dz} {dg}");
}

#[test]
fn height_grid_errors_name_file_and_line() {
    let err = |name: &str, text: &str, interp: GridInterpolation| -> String {
        let path = temp_file(name, text);
        build(&RoadConfig::HeightGrid {
            path,
            interpolation: interp,
            mu: 1.0,
            regions: vec![],
            triangle_size: 0.01,
        })
        .err()
        .expect("an error")
        .to_string()
    };
    let bilinear = GridInterpolation::Bilinear;
    let e = err("number.csv", "x\\y,0,1\n0,0.0,0.1\n1,0.0,O.1\n", bilinear);
    assert!(e.contains("number.csv:3:") && e.contains("O.1"), "{e}");
    let e = err(
        "order.csv",
        "x\\y,0,1\n0,0.0,0.1\n1,0.0,0.1\n0.5,0,0\n",
        bilinear,
    );
    assert!(e.contains("order.csv:4:"), "{e}");
    let e = err("ragged.csv", "x\\y,0,1\n0,0.0,0.1\n1,0.0\n", bilinear);
    assert!(e.contains("ragged.csv:3:"), "{e}");
    let e = err(
        "yorder.csv",
        "# c\nx\\y,0,0\n0,0.0,0.1\n1,0.0,0.1\n",
        bilinear,
    );
    assert!(e.contains("yorder.csv:2:"), "{e}");
    let e = err(
        "nonuniform.csv",
        "x\\y,0,1,3\n0,0,0,0\n1,0,0,0\n",
        GridInterpolation::Bicubic,
    );
    assert!(e.contains("nonuniform.csv") && e.contains("uniform"), "{e}");
    let e = build(&RoadConfig::HeightGrid {
        path: "/nonexistent/grid.csv".into(),
        interpolation: bilinear,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01,
    })
    .err()
    .unwrap();
    assert!(matches!(e, RoadError::Io { .. }) && e.to_string().contains("/nonexistent/grid.csv"));
    // NaN nodes: the cells around them are off the road.
    let path = temp_file(
        "hole.csv",
        "x\\y,0,1,2\n0,0,0,0\n1,0,nan,0\n2,0,0,0\n3,0.2,0.2,0.2\n",
    );
    let road = build(&RoadConfig::HeightGrid {
        path,
        interpolation: bilinear,
        mu: 1.0,
        regions: vec![],
        triangle_size: 0.01,
    })
    .unwrap();
    assert!(road.height(0.5, 0.5).is_none());
    assert_eq!(road.height(0.5, 0.0), None);
    assert_eq!(road.height(0.0, 0.0), None, "the cell touches the NaN node");
    assert!((road.height(2.5, 0.5).unwrap() - 0.1).abs() < 1e-15);
}
