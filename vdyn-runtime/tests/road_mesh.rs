//! Mesh roads from Wavefront OBJ: a planar mesh equals the flat road, box queries equal a
//! brute-force search, point queries visit a bounded number of triangles.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::PathBuf;

use nalgebra::Vector3;
use vdyn_runtime::road::friction::FrictionMap;
use vdyn_runtime::road::mesh::MeshRoad;
use vdyn_runtime::road::triangle::triangle_overlaps_box;
use vdyn_runtime::road::{build, FrictionRegion, Road, RoadConfig, RoadError, TriangleBuffer};

struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-road-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// An OBJ grid of `nx × ny` vertices over `[x0, x1] × [y0, y1]`, interior vertices jittered
/// by up to `jitter` of a cell, heights `z(x, y)`, each quad split along a random diagonal.
#[allow(clippy::too_many_arguments)]
fn grid_obj(
    nx: usize,
    ny: usize,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    jitter: f64,
    seed: u64,
    z: impl Fn(f64, f64) -> f64,
    material: impl Fn(usize, usize) -> Option<&'static str>,
) -> String {
    let mut rng = Rng(seed);
    let (hx, hy) = ((x1 - x0) / (nx - 1) as f64, (y1 - y0) / (ny - 1) as f64);
    let mut text = String::from("# test grid\nmtllib missing.mtl\no road\n");
    for j in 0..ny {
        for i in 0..nx {
            let interior = i > 0 && j > 0 && i + 1 < nx && j + 1 < ny;
            let (dx, dy) = if interior {
                (
                    rng.range(-jitter, jitter) * hx,
                    rng.range(-jitter, jitter) * hy,
                )
            } else {
                (0.0, 0.0)
            };
            let (x, y) = (x0 + i as f64 * hx + dx, y0 + j as f64 * hy + dy);
            writeln!(text, "v {x:e} {y:e} {:e}", z(x, y)).unwrap();
        }
    }
    let id = |i: usize, j: usize| j * nx + i + 1;
    let mut current: Option<&str> = None;
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let m = material(i, j);
            if m != current {
                if let Some(m) = m {
                    writeln!(text, "usemtl {m}").unwrap();
                }
                current = m;
            }
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if rng.uniform() < 0.5 {
                writeln!(text, "f {a} {b} {c}\nf {a} {c} {d}").unwrap();
            } else {
                writeln!(text, "f {a} {b} {d}\nf {b} {c} {d}").unwrap();
            }
        }
    }
    text
}

fn regions() -> Vec<FrictionRegion> {
    vec![
        FrictionRegion::rectangle(2.0, 6.0, -1.0, 1.5, 0.35),
        FrictionRegion::x_interval(9.0, 10.0, 0.2),
    ]
}

#[test]
fn planar_mesh_equals_the_flat_road() {
    let (h0, slope, bank): (f64, f64, f64) = (0.25, 0.03, -0.02);
    let (gx, gy) = (slope.tan(), bank.tan());
    let obj = grid_obj(
        41,
        17,
        (-5.0, 15.0),
        (-4.0, 4.0),
        0.3,
        7,
        |x, y| h0 + x * gx + y * gy,
        |_, _| None,
    );
    let path = temp_file("tilted_plane.obj", &obj);
    let mesh = build(&RoadConfig::Mesh {
        obj: path,
        mu: 0.8,
        materials: vec![],
        regions: regions(),
        cell_size: None,
    })
    .unwrap();
    let flat = build(&RoadConfig::Flat {
        height0: h0,
        slope,
        bank,
        mu: 0.8,
        regions: regions(),
        triangle_size: 0.1,
    })
    .unwrap();
    let mut rng = Rng(99);
    let (mut dh, mut dn) = (0.0f64, 0.0f64);
    for _ in 0..5000 {
        let (x, y) = (rng.range(-5.0, 15.0), rng.range(-4.0, 4.0));
        let a = mesh
            .surface(x, y)
            .unwrap_or_else(|| panic!("no mesh at {x} {y}"));
        let b = flat.surface(x, y).unwrap();
        dh = dh.max((a.height - b.height).abs());
        dn = dn.max((a.normal - b.normal).norm());
        assert_eq!(a.mu, b.mu, "mu at {x} {y}");
        assert!((a.gradient[0] - gx).abs() < 1e-12 && (a.gradient[1] - gy).abs() < 1e-12);
    }
    eprintln!("planar mesh vs flat over 5000 points: |Δz| ≤ {dh:.2e} m, |Δn| ≤ {dn:.2e}");
    assert!(dh < 1e-12 && dn < 1e-12, "height {dh}, normal {dn}");
    assert!(mesh.height(-5.01, 0.0).is_none() && mesh.height(0.0, 4.01).is_none());
    assert_eq!(mesh.mu(3.0, 0.0), Some(0.35));
    assert_eq!(mesh.mu(9.5, 3.9), Some(0.2));
    assert_eq!(mesh.mu(0.0, 0.0), Some(0.8));
}

fn key(t: &[Vector3<f64>; 3]) -> [u64; 9] {
    let mut k = [0u64; 9];
    for (n, v) in t.iter().enumerate() {
        for c in 0..3 {
            k[3 * n + c] = v[c].to_bits();
        }
    }
    k
}

#[test]
fn triangles_in_box_equal_brute_force() {
    let obj = grid_obj(
        60,
        25,
        (0.0, 30.0),
        (-3.0, 3.0),
        0.35,
        3,
        |x, y| 0.05 * (1.3 * x).sin() + 0.02 * y,
        |_, _| None,
    );
    let path = temp_file("bumpy.obj", &obj);
    let road =
        MeshRoad::load(&path, FrictionMap::new(1.0, &regions()).unwrap(), &[], None).unwrap();
    let mut out = TriangleBuffer::with_capacity(4096);
    let mut rng = Rng(5);
    let mut total = 0;
    for k in 0..400 {
        let c = Vector3::new(
            rng.range(-1.0, 31.0),
            rng.range(-4.0, 4.0),
            rng.range(-0.1, 0.2),
        );
        let h = if k % 10 == 0 {
            Vector3::new(
                rng.range(0.5, 4.0),
                rng.range(0.5, 3.0),
                rng.range(0.05, 0.5),
            )
        } else {
            Vector3::new(
                rng.range(0.01, 0.5),
                rng.range(0.01, 0.3),
                rng.range(0.005, 0.1),
            )
        };
        let (lo, hi) = (c - h, c + h);
        let n = road.triangles_in_box(lo, hi, &mut out);
        assert_eq!(n, out.len());
        assert!(!out.is_truncated());
        let found: Vec<[u64; 9]> = out.as_slice().iter().map(|t| key(&t.vertices)).collect();
        let unique: BTreeSet<[u64; 9]> = found.iter().copied().collect();
        assert_eq!(unique.len(), found.len(), "a triangle reported twice");
        let brute: BTreeSet<[u64; 9]> = road
            .triangles()
            .iter()
            .filter(|t| triangle_overlaps_box(&t.vertices, &lo, &hi))
            .map(|t| key(&t.vertices))
            .collect();
        assert_eq!(unique, brute, "box {lo:?} {hi:?}");
        for t in out.as_slice() {
            let c = (t.vertices[0] + t.vertices[1] + t.vertices[2]) / 3.0;
            assert_eq!(
                t.mu,
                FrictionMap::new(1.0, &regions()).unwrap().mu(c.x, c.y)
            );
            assert!(t.normal.z > 0.0 && (t.normal.norm() - 1.0).abs() < 1e-14);
        }
        total += n;
    }
    assert!(total > 2000, "boxes should hit triangles: {total}");
    // Overflow: a full buffer stops the query and says so.
    let mut small = TriangleBuffer::with_capacity(5);
    let n = road.triangles_in_box(
        Vector3::new(0.0, -3.0, -1.0),
        Vector3::new(30.0, 3.0, 1.0),
        &mut small,
    );
    assert_eq!(n, 5);
    assert!(small.is_truncated());
    let n = road.triangles_in_box(
        Vector3::new(100.0, 0.0, -1.0),
        Vector3::new(101.0, 1.0, 1.0),
        &mut small,
    );
    assert_eq!(n, 0);
    assert!(!small.is_truncated());
}

#[test]
fn point_queries_test_a_bounded_number_of_triangles() {
    let mut occupancy = Vec::new();
    for (n, name) in [(21usize, "small.obj"), (301, "big.obj")] {
        let obj = grid_obj(
            n,
            n,
            (0.0, 150.0),
            (0.0, 150.0),
            0.3,
            11,
            |x, y| 0.01 * (x + y).sin(),
            |_, _| None,
        );
        let road = MeshRoad::load(
            &temp_file(name, &obj),
            FrictionMap::new(1.0, &[]).unwrap(),
            &[],
            None,
        )
        .unwrap();
        assert_eq!(road.triangles().len(), 2 * (n - 1) * (n - 1));
        let mut rng = Rng(1);
        let mut worst = 0;
        for _ in 0..2000 {
            let (x, y) = (rng.range(0.0, 150.0), rng.range(0.0, 150.0));
            worst = worst.max(road.candidates_at(x, y));
            assert!(road.height(x, y).is_some());
        }
        assert!(worst <= road.max_cell_occupancy());
        occupancy.push((road.triangles().len(), road.max_cell_occupancy()));
    }
    eprintln!("(triangles, worst cell occupancy): {occupancy:?}");
    // 180 000 triangles, and still no cell lists more than a handful.
    assert!(occupancy[1].0 == 180_000);
    assert!(occupancy.iter().all(|&(_, m)| m <= 24), "{occupancy:?}");
}

#[test]
fn layers_materials_and_vertical_faces() {
    // A road at z = 0 (asphalt, with an ice patch) and a bridge deck at z = 5 over x ∈ [4, 6].
    let mut text = String::from(
        "v 0 -2 0\nv 10 -2 0\nv 10 2 0\nv 0 2 0\nv 4 -2 5\nv 6 -2 5\nv 6 2 5\nv 4 2 5\n",
    );
    text += "v 8 -2 0\nv 8 2 0\nv 8 2 3\n"; // a vertical wall at x = 8
    text +=
        "usemtl asphalt\nf 1 2 3\nf 1 3 4\nusemtl deck\nf 5 6 7\nf 5 7 8\nusemtl wall\nf 9 10 11\n";
    let path = temp_file("layers.obj", &text);
    let materials = vec![("asphalt".to_string(), 0.9), ("deck".to_string(), 0.6)];
    let road = build(&RoadConfig::Mesh {
        obj: path,
        mu: 1.0,
        materials,
        regions: vec![FrictionRegion::rectangle(1.0, 2.0, -2.0, 2.0, 0.1)],
        cell_size: Some(0.7),
    })
    .unwrap();
    assert_eq!(road.height(5.0, 0.0), Some(5.0));
    assert_eq!(road.surface_near(5.0, 0.0, 1.0).unwrap().height, 0.0);
    assert_eq!(road.surface_near(5.0, 0.0, 6.0).unwrap().height, 5.0);
    assert_eq!(road.surface_near(5.0, 0.0, -1.0).unwrap().height, 0.0); // none below: nearest above
    assert_eq!(road.mu(5.0, 0.0), Some(0.6));
    assert_eq!(road.surface_near(5.0, 0.0, 1.0).unwrap().mu, 0.9);
    assert_eq!(road.mu(1.5, 0.0), Some(0.1));
    assert_eq!(road.mu(8.0, 0.0), Some(0.9), "the wall answers no height");
    assert_eq!(road.height(8.0, 0.0), Some(0.0));
    let mut out = TriangleBuffer::with_capacity(16);
    road.triangles_in_box(
        Vector3::new(7.9, -0.1, 1.0),
        Vector3::new(8.1, 0.1, 2.0),
        &mut out,
    );
    assert_eq!(out.len(), 1);
    assert!(out.as_slice()[0].normal.z.abs() < 1e-15);
    assert_eq!(out.as_slice()[0].mu, 1.0, "unlisted material: default μ");
}

fn obj_error(text: &str, name: &str) -> RoadError {
    let path = temp_file(name, text);
    build(&RoadConfig::mesh(path, 1.0)).err().expect("an error")
}

#[test]
fn errors_name_the_file() {
    let e = build(&RoadConfig::mesh("/nonexistent/road.obj", 1.0))
        .err()
        .unwrap();
    assert!(
        matches!(e, RoadError::Io { .. }) && e.to_string().contains("/nonexistent/road.obj"),
        "{e}"
    );

    let e = obj_error("v 0 0 0\nv 1 0 0\nv 1 abc 0\nf 1 2 3\n", "bad_vertex.obj");
    assert!(matches!(e, RoadError::Parse { line: 3, .. }), "{e}");
    assert!(e.to_string().contains("bad_vertex.obj:3:"), "{e}");

    let e = obj_error(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\n# face\nf 1 2 7\n",
        "bad_face.obj",
    );
    assert!(e.to_string().contains("bad_face.obj:5:"), "{e}");

    let e = obj_error("v 0 0 0\nv 1 0 0\nv 1 1 0\n", "no_faces.obj");
    assert!(
        matches!(e, RoadError::File { .. }) && e.to_string().contains("no_faces.obj"),
        "{e}"
    );

    let e = obj_error("v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n", "degenerate.obj");
    assert!(
        e.to_string().contains("degenerate.obj") && e.to_string().contains("degenerate"),
        "{e}"
    );

    let e = build(&RoadConfig::Mesh {
        obj: temp_file("ok.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n"),
        mu: 1.0,
        materials: vec![("ice".into(), -0.1)],
        regions: vec![],
        cell_size: None,
    })
    .err()
    .unwrap();
    assert!(matches!(e, RoadError::Config(_)), "{e}");
}
