//! vdyn-model: the YAML model file (DESIGN §2): reading it ([`schema`]), checking it and
//! building the runtime model ([`build`]), and its errors with file:line:column ([`error`]).
//! [`load_model`] is what `vdyn eval`, `vdyn sim` and the compiler (`vdyn-gen`) call to read
//! a model; it needs only `vdyn-formulation`, so reading YAML does not link the compiler.

pub mod build;
pub mod error;
pub mod inertia;
pub mod lint;
pub mod reference;
pub mod schema;
mod topology;

use std::path::Path;

use vdyn_formulation::model::Model;
use vdyn_formulation::road::RoadConfig;

pub use error::{ModelFileError, Place};

/// Reads, checks and builds a model. Relative paths in the file (tables, `.tir` files) are
/// relative to the file's folder.
pub fn load_model(path: &Path) -> Result<Model, ModelFileError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        ModelFileError::new(
            path,
            Place::key_path(""),
            format!("cannot read the model file: {e}"),
        )
        .with_cause(e)
    })?;
    let base_dir = path.parent().unwrap_or(Path::new("."));
    load_model_str(&text, path, base_dir)
}

/// Checks and builds a model from YAML text. `path_for_messages` names the file in errors;
/// `base_dir` is where relative table and `.tir` paths start.
pub fn load_model_str(
    text: &str,
    path_for_messages: &Path,
    base_dir: &Path,
) -> Result<Model, ModelFileError> {
    let options = serde_saphyr::options! { with_snippet: false };
    let file: schema::ModelFile = serde_saphyr::from_str_with_options(text, options)
        .map_err(|e| ModelFileError::from_yaml(path_for_messages, &e))?;
    let builder = build::Builder {
        file: path_for_messages,
        base_dir,
    };
    build::build(&builder, file)
}

/// Reads a road file: the keys of a model's `road:` block at its top level (`type: mesh`,
/// `file: curb.obj`, `regions: [...]`), checked as the model loader checks them, errors with
/// file:line:column. Relative paths in it (a mesh, a height grid, an OpenCRG file) are
/// relative to the road file's folder. `vdyn sim --road` runs a model on it: the road belongs
/// to the test run, not to the vehicle.
pub fn load_road(path: &Path) -> Result<RoadConfig, ModelFileError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        ModelFileError::new(
            path,
            Place::key_path(""),
            format!("cannot read the road file: {e}"),
        )
        .with_cause(e)
    })?;
    let base_dir = path.parent().unwrap_or(Path::new("."));
    load_road_str(&text, path, base_dir)
}

/// [`load_road`] from YAML text. `path_for_messages` names the file in errors; `base_dir` is
/// where relative paths start.
pub fn load_road_str(
    text: &str,
    path_for_messages: &Path,
    base_dir: &Path,
) -> Result<RoadConfig, ModelFileError> {
    let options = serde_saphyr::options! { with_snippet: false };
    let file: schema::Spanned<schema::RoadFile> =
        serde_saphyr::from_str_with_options(text, options)
            .map_err(|e| ModelFileError::from_yaml(path_for_messages, &e))?;
    let builder = build::Builder {
        file: path_for_messages,
        base_dir,
    };
    build::road(&builder, &Some(file))
}

#[cfg(test)]
mod road_file_tests {
    use super::*;

    #[test]
    fn a_road_file_is_a_road_block_with_paths_relative_to_it() {
        let road = load_road_str(
            "type: flat\nmu: 0.3\nregions:\n  - {y_min: 0, mu: 0.2}\n",
            Path::new("split.yaml"),
            Path::new("."),
        )
        .expect("a valid road");
        let RoadConfig::Flat { mu, regions, .. } = road else {
            panic!("not flat: {road:?}")
        };
        assert_eq!(mu, 0.3);
        assert_eq!(regions.len(), 1);
        assert_eq!((regions[0].y_min, regions[0].mu), (0.0, 0.2));

        let dir = std::env::temp_dir().join(format!("vdyn-road-file-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("roads")).unwrap();
        std::fs::write(
            dir.join("roads/plane.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        std::fs::write(dir.join("roads/mesh.yaml"), "type: mesh\nfile: plane.obj\n").unwrap();
        let road = load_road(&dir.join("roads/mesh.yaml")).expect("a valid mesh road");
        let RoadConfig::Mesh { obj, .. } = road else {
            panic!("not a mesh: {road:?}")
        };
        assert_eq!(obj, dir.join("roads/plane.obj"));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn road_file_errors_name_the_file_line_and_column() {
        let e = load_road_str(
            "type: bump\nx0: 1\nlength: -2\nheight: 0.1\n",
            Path::new("bump.yaml"),
            Path::new("."),
        )
        .expect_err("a negative length");
        assert!(e.to_string().starts_with("bump.yaml:3:9: "), "{e}");
        let e = load_road_str(
            "type: flat\nslop: 0.1\n",
            Path::new("f.yaml"),
            Path::new("."),
        )
        .expect_err("an unknown key");
        assert!(e.to_string().starts_with("f.yaml:2:"), "{e}");
        let e = load_road_str(
            "type: mesh\nfile: none.obj\n",
            Path::new("m.yaml"),
            Path::new("."),
        )
        .expect_err("no such file");
        assert!(e.to_string().starts_with("m.yaml:2:7: "), "{e}");
        assert!(e.to_string().contains("none.obj"), "{e}");
    }
}

#[cfg(test)]
mod integrator_tests {
    use super::*;

    fn with_integrator(integrator: &str) -> Result<Model, ModelFileError> {
        let text = format!(
            "vdyn: 1\nname: pendulum\nintegrator: {integrator}\n\
             bodies:\n  - {{name: b, mass: 1.0, com: [0, 0, -1], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}}\n\
             joints:\n  - {{name: j, type: revolute, parent: ground, child: b, axis: [0, 1, 0], coordinates: [q]}}\n"
        );
        load_model_str(&text, Path::new("pendulum.yaml"), Path::new("."))
    }

    #[test]
    fn max_halvings_is_read_defaulted_and_bounded() {
        let model = with_integrator("{max_halvings: 2}").expect("a valid model");
        assert_eq!(model.integrator.max_halvings, 2);
        let model = with_integrator("{max_iterations: 5}").expect("a valid model");
        assert_eq!(
            model.integrator.max_halvings,
            vdyn_formulation::step_driver::DEFAULT_MAX_HALVINGS
        );
        assert_eq!(
            with_integrator("{max_halvings: 0}")
                .expect("recovery off")
                .integrator
                .max_halvings,
            0
        );
        let e = with_integrator("{dt: 0.001, max_halvings: 17}").expect_err("too many");
        assert_eq!(
            e.to_string(),
            "pendulum.yaml:3:39: integrator.max_halvings: integrator: max_halvings 17 is more \
             than 16 (dt/2^16 is far below any time scale of a vehicle; 0 turns step recovery off)"
        );
    }
}

#[cfg(test)]
mod events_tests {
    use super::*;

    fn with_events(events: &str) -> Result<Model, ModelFileError> {
        let text = format!(
            "vdyn: 1\nname: pendulum\nevents: {events}\n\
             bodies:\n  - {{name: b, mass: 1.0, com: [0, 0, -1], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}}\n\
             joints:\n  - {{name: j, type: revolute, parent: ground, child: b, axis: [0, 1, 0], coordinates: [q]}}\n"
        );
        load_model_str(&text, Path::new("pendulum.yaml"), Path::new("."))
    }

    #[test]
    fn event_thresholds_are_read_in_degrees_defaulted_and_checked() {
        let model = with_events("{rollover_angle_deg: 30, wheel_lift_time: 0.1}").expect("valid");
        assert!((model.events.rollover_angle - 30f64.to_radians()).abs() < 1e-15);
        assert_eq!(model.events.wheel_lift_time, 0.1);
        assert!((model.events.spin_out_angle - 30f64.to_radians()).abs() < 1e-15);
        let model = with_events("{spin_out_angle_deg: 60}").expect("valid");
        assert!((model.events.rollover_angle - 45f64.to_radians()).abs() < 1e-15);
        let e = with_events("{rollover_angle_deg: 200}").expect_err("too large");
        assert_eq!(
            e.to_string(),
            "pendulum.yaml:3:30: events.rollover_angle_deg: events: an angle in degrees below \
             180, found 200"
        );
        let e = with_events("{spin_out_angle_deg: 30, wheel_lift_time: -1}").expect_err("neg");
        assert!(
            e.to_string().starts_with(
                "pendulum.yaml:3:51: events.wheel_lift_time: events: must be positive"
            ),
            "{e}"
        );
        let e = with_events("{roll: 3}").expect_err("unknown key");
        assert!(e.to_string().starts_with("pendulum.yaml:3:"), "{e}");
    }
}

#[cfg(test)]
mod vehicle_tests;
