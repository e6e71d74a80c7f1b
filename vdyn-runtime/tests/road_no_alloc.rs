//! Road queries do not allocate: a counting global allocator watches this thread while every
//! road kind answers point and box queries.

use nalgebra::Vector3;
use vdyn_runtime::road::{build, Road, RoadConfig, TriangleBuffer};

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;
#[path = "support/data.rs"]
mod data;
use data::data_path;

#[test]
fn queries_do_not_allocate() {
    let dir = std::env::temp_dir().join(format!("vdyn-road-alloc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = dir.join("plane.obj");
    let mut text = String::new();
    for j in 0..11 {
        for i in 0..11 {
            text += &format!(
                "v {} {} {}\n",
                i as f64 - 5.0,
                j as f64 - 5.0,
                0.01 * i as f64
            );
        }
    }
    for j in 0..10 {
        for i in 0..10 {
            let a = j * 11 + i + 1;
            text += &format!(
                "f {} {} {}\nf {} {} {}\n",
                a,
                a + 1,
                a + 12,
                a,
                a + 12,
                a + 11
            );
        }
    }
    std::fs::write(&obj, text).unwrap();
    let grid = dir.join("grid.csv");
    std::fs::write(&grid, "x\\y,-5,0,5\n-5,0,0.1,0\n0,0.1,0.2,0.1\n5,0,0.1,0\n").unwrap();
    let data = data_path("roads");
    let configs = [
        RoadConfig::flat(1.0),
        RoadConfig::Cleat {
            height0: 0.0,
            x0: 0.0,
            length: 0.05,
            height: 0.02,
            edge: 0.005,
            mu: 1.0,
            regions: vec![],
            triangle_size: 0.01,
        },
        RoadConfig::HeightGrid {
            path: grid,
            interpolation: vdyn_runtime::road::GridInterpolation::Bicubic,
            mu: 1.0,
            regions: vec![],
            triangle_size: 0.01,
        },
        RoadConfig::mesh(&obj, 1.0),
        RoadConfig::crg(data.join("handmade_curved_banked_sloped.crg"), 1.0),
        RoadConfig::crg(data.join("belgian_block.crg"), 1.0),
    ];
    let built: Vec<(Box<dyn Road>, Vector3<f64>)> = configs
        .iter()
        .map(|c| {
            let road = build(c).unwrap();
            // A point on each road to centre the queries on.
            let centre = match c {
                RoadConfig::Crg { path, .. } if path.ends_with("belgian_block.crg") => {
                    Vector3::new(230.0, 80.5, 2.0)
                }
                RoadConfig::Crg { .. } => Vector3::new(10.0, 0.5, 0.2),
                _ => Vector3::new(0.01, 0.2, 0.0),
            };
            (road, centre)
        })
        .collect();
    let mut buffer = TriangleBuffer::with_capacity(8000);
    let before = allocations();
    let mut answered = 0usize;
    for (road, c) in &built {
        for k in 0..200 {
            let (x, y) = (c.x + 0.003 * k as f64, c.y - 0.002 * k as f64);
            if let Some(s) = road.surface(x, y) {
                answered += 1;
                let _ = road.height(x, y);
                let _ = road.mu(x, y);
                let _ = road.surface_near(x, y, s.height + 0.3);
            }
        }
        let z = road.height(c.x, c.y).unwrap();
        let half = Vector3::new(0.3, 0.12, 0.1);
        let centre = Vector3::new(c.x, c.y, z);
        answered += road.triangles_in_box(centre - half, centre + half, &mut buffer);
    }
    let after = allocations();
    assert!(answered > 1000, "queries answered: {answered}");
    assert_eq!(after - before, 0, "allocations during road queries");
    // The counter does see this thread's allocations.
    let probe: Vec<u8> = std::hint::black_box(Vec::with_capacity(16));
    assert!(allocations() > after);
    drop(probe);
}
