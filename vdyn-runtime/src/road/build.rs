//! [`build`]: a road configuration ([`RoadConfig`]) made into the [`Road`] it describes, each
//! kind by its own module (the configuration types stay below the road kinds that read them).

use super::analytic::AnalyticRoad;
use super::config::RoadConfig;
use super::crg::{parse_crg, read_crg};
use super::crg_road::CrgSurface;
use super::flat::FlatSurface;
use super::friction::FrictionMap;
use super::height_grid::{parse_height_grid, read_height_grid};
use super::mesh::MeshRoad;
use super::procedural::{BumpSurface, CleatSurface, RampSurface, SineSurface};
use super::{Road, RoadError};

/// Builds the road a configuration describes (reading its file, if any).
pub fn build(config: &RoadConfig) -> Result<Box<dyn Road>, RoadError> {
    build_with(config, None)
}

/// Builds the road a configuration describes from `contents`, the bytes of its file (height
/// grid CSV, OBJ, OpenCRG), instead of reading it: the configuration's path only names the
/// source in errors. Generated code embeds the file (`include_bytes!`) and builds its road
/// this way, so it reads no file at run time. Kinds without a file ignore `contents`.
pub fn build_embedded(config: &RoadConfig, contents: &[u8]) -> Result<Box<dyn Road>, RoadError> {
    build_with(config, Some(contents))
}

/// Embedded contents of a text format (CSV, OBJ) as UTF-8.
fn embedded_text<'a>(path: &std::path::Path, bytes: &'a [u8]) -> Result<&'a str, RoadError> {
    std::str::from_utf8(bytes)
        .map_err(|e| RoadError::file(path, format!("the embedded file is not UTF-8 text: {e}")))
}

fn build_with(config: &RoadConfig, contents: Option<&[u8]>) -> Result<Box<dyn Road>, RoadError> {
    Ok(match config {
        RoadConfig::Flat {
            height0,
            slope,
            bank,
            mu,
            regions,
            triangle_size,
        } => {
            for (v, what) in [(*height0, "height0"), (*slope, "slope"), (*bank, "bank")] {
                if !v.is_finite() {
                    return Err(RoadError::Config(format!(
                        "flat road {what} must be finite, got {v}"
                    )));
                }
            }
            if slope.abs() >= std::f64::consts::FRAC_PI_2
                || bank.abs() >= std::f64::consts::FRAC_PI_2
            {
                return Err(RoadError::Config(
                    "flat road slope and bank must be within ±π/2".into(),
                ));
            }
            Box::new(AnalyticRoad::new(
                FlatSurface::new(*height0, *slope, *bank),
                FrictionMap::new(*mu, regions)?,
                *triangle_size,
            )?)
        }
        RoadConfig::Ramp {
            height0,
            x0,
            length,
            height,
            mu,
            regions,
            triangle_size,
        } => Box::new(AnalyticRoad::new(
            RampSurface::new(*height0, *x0, *length, *height)?,
            FrictionMap::new(*mu, regions)?,
            *triangle_size,
        )?),
        RoadConfig::Bump {
            height0,
            x0,
            length,
            height,
            mu,
            regions,
            triangle_size,
        } => Box::new(AnalyticRoad::new(
            BumpSurface::new(*height0, *x0, *length, *height)?,
            FrictionMap::new(*mu, regions)?,
            *triangle_size,
        )?),
        RoadConfig::Cleat {
            height0,
            x0,
            length,
            height,
            edge,
            mu,
            regions,
            triangle_size,
        } => Box::new(AnalyticRoad::new(
            CleatSurface::new(*height0, *x0, *length, *height, *edge)?,
            FrictionMap::new(*mu, regions)?,
            *triangle_size,
        )?),
        RoadConfig::Sine {
            height0,
            x0,
            amplitude,
            wavelength,
            amplitude_y,
            wavelength_y,
            mu,
            regions,
            triangle_size,
        } => Box::new(AnalyticRoad::new(
            SineSurface::new(
                *height0,
                *x0,
                *amplitude,
                *wavelength,
                *amplitude_y,
                *wavelength_y,
            )?,
            FrictionMap::new(*mu, regions)?,
            *triangle_size,
        )?),
        RoadConfig::HeightGrid {
            path,
            interpolation,
            mu,
            regions,
            triangle_size,
        } => Box::new(AnalyticRoad::new(
            match contents {
                Some(bytes) => {
                    parse_height_grid(path, embedded_text(path, bytes)?, *interpolation)?
                }
                None => read_height_grid(path, *interpolation)?,
            },
            FrictionMap::new(*mu, regions)?,
            *triangle_size,
        )?),
        RoadConfig::Mesh {
            obj,
            mu,
            materials,
            regions,
            cell_size,
        } => Box::new(match contents {
            Some(bytes) => MeshRoad::from_text(
                obj,
                embedded_text(obj, bytes)?,
                FrictionMap::new(*mu, regions)?,
                materials,
                *cell_size,
            )?,
            None => MeshRoad::load(obj, FrictionMap::new(*mu, regions)?, materials, *cell_size)?,
        }),
        RoadConfig::Crg {
            path,
            placement,
            nan_fill,
            mu,
            regions,
            triangle_size,
        } => {
            let file = match contents {
                Some(bytes) => parse_crg(path, bytes, *nan_fill)?,
                None => read_crg(path, *nan_fill)?,
            };
            Box::new(AnalyticRoad::new(
                CrgSurface::new(file, *placement).map_err(|m| RoadError::file(path, m))?,
                FrictionMap::new(*mu, regions)?,
                *triangle_size,
            )?)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{road_file, FrictionRegion, GridInterpolation, DEFAULT_TRIANGLE_SIZE};

    /// A file in the temporary folder with `text`; removed on drop.
    struct TempFile(std::path::PathBuf);

    impl TempFile {
        fn new(name: &str, text: &str) -> TempFile {
            let path =
                std::env::temp_dir().join(format!("vdyn-road-{}-{name}", std::process::id()));
            std::fs::write(&path, text).expect("temporary file");
            TempFile(path)
        }
    }

    impl Drop for TempFile {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    /// The road built from the file and from its embedded bytes answer alike (bit for bit).
    fn assert_same_surface(config: &RoadConfig, contents: &[u8], points: &[(f64, f64)]) {
        let read = build(config).expect("road from the file");
        let embedded = build_embedded(config, contents).expect("road from the bytes");
        for &(x, y) in points {
            assert_eq!(read.surface(x, y), embedded.surface(x, y), "at ({x}, {y})");
            assert!(
                embedded.surface(x, y).is_some(),
                "({x}, {y}) is on the road"
            );
        }
    }

    #[test]
    fn height_grid_from_embedded_text_equals_the_file() {
        let text = "x\\y, -1.0, 0.0, 1.0\n0.0, 0.0, 0.01, 0.0\n0.5, 0.002, 0.012, 0.001\n\
                    1.0, 0.004, 0.02, 0.003\n";
        let file = TempFile::new("grid.csv", text);
        let config = RoadConfig::HeightGrid {
            path: file.0.clone(),
            interpolation: GridInterpolation::Bilinear,
            mu: 0.9,
            regions: vec![FrictionRegion::x_interval(0.2, 0.4, 0.3)],
            triangle_size: DEFAULT_TRIANGLE_SIZE,
        };
        assert_same_surface(
            &config,
            text.as_bytes(),
            &[(0.1, 0.2), (0.3, -0.5), (0.77, 0.9)],
        );
        let embedded = build_embedded(&config, text.as_bytes()).expect("road");
        assert_eq!(embedded.mu(0.3, 0.0), Some(0.3));
        assert_eq!(embedded.mu(0.6, 0.0), Some(0.9));
        // bad text names the source and line
        let bad = build_embedded(&config, b"x\\y, 0.0, 1.0\n0.0, abc, 0.0\n")
            .err()
            .expect("error");
        let message = bad.to_string();
        assert!(message.contains("grid.csv:2:"), "{message}");
        let not_text = build_embedded(&config, &[0xff, 0xfe]).err().expect("error");
        assert!(not_text.to_string().contains("not UTF-8"), "{not_text}");
    }

    #[test]
    fn mesh_from_embedded_text_equals_the_file() {
        let text = "v 0 -2 0\nv 4 -2 0.1\nv 4 2 0.1\nv 0 2 0\nusemtl ice\nf 1 2 3\nusemtl dry\n\
                    f 1 3 4\n";
        let file = TempFile::new("patch.obj", text);
        let config = RoadConfig::Mesh {
            obj: file.0.clone(),
            mu: 1.0,
            materials: vec![("ice".to_string(), 0.2)],
            regions: Vec::new(),
            cell_size: None,
        };
        assert_same_surface(&config, text.as_bytes(), &[(3.0, -1.0), (1.0, 1.0)]);
        let embedded = build_embedded(&config, text.as_bytes()).expect("road");
        assert_eq!(embedded.mu(3.0, -1.0), Some(0.2));
        assert_eq!(embedded.mu(1.0, 1.0), Some(1.0));
    }

    #[test]
    fn procedural_kinds_ignore_contents_and_name_no_file() {
        let cleat = RoadConfig::cleat(1.0, 0.05, 0.02);
        assert_eq!(road_file(&cleat), None);
        let a = build(&cleat).expect("cleat");
        let b = build_embedded(&cleat, &[]).expect("cleat");
        for x in [0.9, 1.002, 1.025, 1.049] {
            assert_eq!(a.surface(x, 0.0), b.surface(x, 0.0));
        }
        assert_eq!(
            road_file(&RoadConfig::mesh("a.obj", 1.0)),
            Some(std::path::Path::new("a.obj"))
        );
    }
}
