//! The YAML `road` key: every road kind of the road module, file paths relative to the model
//! file, and mistakes reported at their file:line:column.

mod common;

use common::{position_of, Scratch};
use vdyn_formulation::model::Model;
use vdyn_formulation::road::{CrgPlacement, FrictionRegion, GridInterpolation, RoadConfig};
use vdyn_formulation::Data;
use vdyn_gen::load_model;

const MODEL: &str = "\
vdyn: 1
name: road_test
bodies:
  - {name: cart, mass: 10.0, inertia: [1, 1, 1, 0, 0, 0]}
joints:
  - {name: slide, type: prismatic, parent: ground, child: cart, axis: [1, 0, 0], coordinates: [x]}
";

const PLANE_OBJ: &str = "v -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nf 1 2 3\nf 1 3 4\n";

fn load(road: &str, files: &[(&str, &str)]) -> (Result<Model, String>, String, Scratch) {
    let scratch = Scratch::new("road");
    for (name, text) in files {
        scratch.write(name, text);
    }
    let yaml = format!("{MODEL}road: {road}\n");
    let path = scratch.write("model.yaml", &yaml);
    (load_model(&path).map_err(|e| e.to_string()), yaml, scratch)
}

fn road(text: &str) -> RoadConfig {
    let (model, _, _scratch) = load(text, &[]);
    model.unwrap_or_else(|e| panic!("{e}")).road
}

/// The load fails at the place of `needle` with a message naming every one of `names`.
fn fails_at(text: &str, files: &[(&str, &str)], needle: &str, names: &[&str]) {
    let (model, yaml, _scratch) = load(text, files);
    let message = match model {
        Ok(_) => panic!("road {text} loaded but should not have"),
        Err(e) => e,
    };
    let (line, column) = position_of(&yaml, needle);
    assert!(
        message.contains(&format!("model.yaml:{line}:{column}: ")),
        "expected model.yaml:{line}:{column} (`{needle}`): {message}"
    );
    for name in names {
        assert!(
            message.contains(name),
            "message does not name `{name}`: {message}"
        );
    }
}

#[test]
fn flat_road_with_slope_bank_and_friction_regions() {
    let r = road(
        "{type: flat, mu: 0.9, height0: 0.1, slope: 0.02, bank: -0.01, \
         regions: [{x_min: 10, x_max: 20, mu: 0.3}, {y_min: 0, mu: 0.5}]}",
    );
    assert_eq!(
        r,
        RoadConfig::Flat {
            height0: 0.1,
            slope: 0.02,
            bank: -0.01,
            mu: 0.9,
            regions: vec![
                FrictionRegion::rectangle(10.0, 20.0, f64::NEG_INFINITY, f64::INFINITY, 0.3),
                FrictionRegion::rectangle(
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    0.0,
                    f64::INFINITY,
                    0.5
                ),
            ],
            triangle_size: vdyn_formulation::road::FLAT_TRIANGLE_SIZE,
        }
    );
    assert_eq!(road("{type: flat}"), RoadConfig::flat(1.0));
}

#[test]
fn procedural_roads() {
    assert_eq!(
        road("{type: ramp, x0: 5, length: 10, height: 0.5}"),
        RoadConfig::ramp(5.0, 10.0, 0.5)
    );
    assert_eq!(
        road("{type: bump, x0: 5, length: 0.5, height: 0.05}"),
        RoadConfig::bump(5.0, 0.5, 0.05)
    );
    assert_eq!(
        road("{type: cleat, x0: 2, length: 0.1, height: 0.02}"),
        RoadConfig::cleat(2.0, 0.1, 0.02)
    );
    match road("{type: cleat, x0: 2, length: 0.1, height: 0.02, edge: 0.01}") {
        RoadConfig::Cleat {
            edge,
            triangle_size,
            ..
        } => {
            assert_eq!(edge, 0.01);
            assert_eq!(triangle_size, 0.005);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        road("{type: sine, amplitude: 0.01, wavelength: 2}"),
        RoadConfig::sine(0.01, 2.0)
    );
}

#[test]
fn file_roads_are_relative_to_the_model_file() {
    let (model, _, scratch) = load(
        "{type: mesh, file: roads/plane.obj, mu: 0.8}",
        &[("roads/plane.obj", PLANE_OBJ)],
    );
    let model = model.unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        model.road,
        RoadConfig::mesh(scratch.dir.join("roads/plane.obj"), 0.8)
    );
    // and the solver builds it
    Data::new(&model).unwrap_or_else(|e| panic!("{e}"));
    let (model, _, scratch) = load(
        "{type: height_grid, file: grid.csv, interpolation: bicubic}",
        &[("grid.csv", "0,0\n")],
    );
    match model.unwrap_or_else(|e| panic!("{e}")).road {
        RoadConfig::HeightGrid {
            path,
            interpolation,
            ..
        } => {
            assert_eq!(path, scratch.dir.join("grid.csv"));
            assert_eq!(interpolation, GridInterpolation::Bicubic);
        }
        other => panic!("{other:?}"),
    }
    let (model, _, _scratch) = load(
        "{type: crg, file: road.crg, placement: [1, 2, 0.5, 0.1]}",
        &[("road.crg", "placeholder")],
    );
    match model.unwrap_or_else(|e| panic!("{e}")).road {
        RoadConfig::Crg { placement, .. } => assert_eq!(
            placement,
            CrgPlacement {
                dx: 1.0,
                dy: 2.0,
                dz: 0.5,
                dphi: 0.1
            }
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn road_mistakes_are_located() {
    fails_at(
        "{type: flat, x0: 3}",
        &[],
        "3}",
        &["road.x0", "flat", "slope"],
    );
    fails_at(
        "{type: cleat, x0: 2, length: 0.1}",
        &[],
        "{type: cleat",
        &["height"],
    );
    fails_at(
        "{type: bump, x0: 2, length: -0.5, height: 0.1}",
        &[],
        "-0.5",
        &["road.length", "positive"],
    );
    fails_at(
        "{type: cleat, x0: 2, length: 0.01, height: 0.02, edge: 0.008}",
        &[],
        "0.008",
        &["road.edge", "flanks"],
    );
    fails_at(
        "{type: sine, amplitude: 0.01, wavelength: 0}",
        &[],
        "0}",
        &["road.wavelength"],
    );
    fails_at("{type: flat, mu: 0}", &[], "0}", &["road.mu"]);
    fails_at(
        "{type: mesh, file: missing.obj}",
        &[],
        "missing.obj",
        &["road.file", "missing.obj", "not found"],
    );
    fails_at("{type: mesh}", &[], "{type: mesh", &["file"]);
    fails_at(
        "{type: height_grid, file: g.csv, interpolation: spline}",
        &[("g.csv", "0\n")],
        "spline",
        &["road.interpolation", "bilinear", "bicubic"],
    );
    fails_at(
        "{type: flat, regions: [{x_min: 5, x_max: 1, mu: 0.5}]}",
        &[],
        "{x_min",
        &["road.regions[0]", "empty"],
    );
    fails_at(
        "{type: flat, regions: [{x_min: 0, mu: -1}]}",
        &[],
        "-1",
        &["road.regions[0].mu"],
    );
    fails_at(
        "{type: gravel}",
        &[],
        "gravel",
        &["road.type", "cleat", "mesh", "crg"],
    );
}
