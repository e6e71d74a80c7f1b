//! The road a model drives on, as plain data ([`RoadConfig`]), and [`build`], which turns it
//! into a [`Road`]. Angles in radians, lengths in metres, μ dimensionless.

use std::path::PathBuf;

use super::analytic::AnalyticRoad;
use super::crg::{parse_crg, read_crg};
use super::crg_road::CrgSurface;
use super::flat::FlatSurface;
use super::friction::FrictionMap;
use super::height_grid::{parse_height_grid, read_height_grid};
use super::mesh::MeshRoad;
use super::procedural::{BumpSurface, CleatSurface, RampSurface, SineSurface};
use super::{Road, RoadError};

/// Triangulation spacing of analytic roads for `triangles_in_box` \[m\].
pub const DEFAULT_TRIANGLE_SIZE: f64 = 0.01;
/// Triangulation spacing of the flat road (exact at any spacing) \[m\].
pub const FLAT_TRIANGLE_SIZE: f64 = 0.1;

/// A rectangle `[x_min, x_max] × [y_min, y_max]` (edges included) with its own μ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionRegion {
    pub x_min: f64,
    pub x_max: f64,
    pub y_min: f64,
    pub y_max: f64,
    pub mu: f64,
}

impl FrictionRegion {
    pub fn rectangle(x_min: f64, x_max: f64, y_min: f64, y_max: f64, mu: f64) -> FrictionRegion {
        FrictionRegion {
            x_min,
            x_max,
            y_min,
            y_max,
            mu,
        }
    }

    /// The whole road width between `x_min` and `x_max` (a split-μ strip across the road).
    pub fn x_interval(x_min: f64, x_max: f64, mu: f64) -> FrictionRegion {
        FrictionRegion::rectangle(x_min, x_max, f64::NEG_INFINITY, f64::INFINITY, mu)
    }
}

/// How a height grid is interpolated between nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GridInterpolation {
    /// C⁰, normals jump at cell edges; what OpenCRG's reference evaluator does.
    #[default]
    Bilinear,
    /// Catmull-Rom bicubic, C¹ (uniform grids only).
    Bicubic,
}

/// What replaces `*missing*` / NaN cells of an OpenCRG file.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CrgNanFill {
    /// OpenCRG's default (C-API `grid_nan_mode` 2, "keep last"): within each cross section a
    /// NaN takes the value of its nearest valid neighbour to the right (lower v); NaNs at the
    /// right border take the nearest valid value to their left.
    #[default]
    KeepLast,
    /// The given height (OpenCRG `grid_nan_mode` 1 with `grid_nan_offset`).
    Value(f64),
}

/// Rigid placement of an OpenCRG road in the ground frame: the file's (x, y, z) are turned
/// by `dphi` about z, then shifted by `(dx, dy, dz)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrgPlacement {
    pub dx: f64,
    pub dy: f64,
    pub dz: f64,
    pub dphi: f64,
}

/// The road surface description (DESIGN §6). Every kind has a default `mu` and friction
/// `regions` (the last region containing a point wins); meshes also map material names to μ.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadConfig {
    /// `z = height0 + x·tan(slope) + y·tan(bank)` ([`super::flat`]).
    Flat {
        height0: f64,
        slope: f64,
        bank: f64,
        mu: f64,
        regions: Vec<FrictionRegion>,
        triangle_size: f64,
    },
    /// Linear rise of `height` over `[x0, x0 + length]` ([`super::procedural`]).
    Ramp {
        height0: f64,
        x0: f64,
        length: f64,
        height: f64,
        mu: f64,
        regions: Vec<FrictionRegion>,
        triangle_size: f64,
    },
    /// (1 − cos) bump of `height` over `[x0, x0 + length]`.
    Bump {
        height0: f64,
        x0: f64,
        length: f64,
        height: f64,
        mu: f64,
        regions: Vec<FrictionRegion>,
        triangle_size: f64,
    },
    /// Cleat across the road over `[x0, x0 + length]`, flanks of horizontal width `edge`.
    Cleat {
        height0: f64,
        x0: f64,
        length: f64,
        height: f64,
        edge: f64,
        mu: f64,
        regions: Vec<FrictionRegion>,
        triangle_size: f64,
    },
    /// `amplitude·sin(2π(x − x0)/wavelength) + amplitude_y·sin(2π y/wavelength_y)`;
    /// `wavelength_y = 0` for no lateral wave.
    Sine {
        height0: f64,
        x0: f64,
        amplitude: f64,
        wavelength: f64,
        amplitude_y: f64,
        wavelength_y: f64,
        mu: f64,
        regions: Vec<FrictionRegion>,
        triangle_size: f64,
    },
    /// Heights on an x-y grid from CSV ([`super::height_grid`]).
    HeightGrid {
        path: PathBuf,
        interpolation: GridInterpolation,
        mu: f64,
        regions: Vec<FrictionRegion>,
        triangle_size: f64,
    },
    /// Triangular mesh from Wavefront OBJ ([`super::mesh`]). `materials` maps OBJ `usemtl`
    /// names to μ (faces of other materials get `mu`); `cell_size` of the x-y query grid
    /// (`None`: the mean x-y extent of a triangle).
    Mesh {
        obj: PathBuf,
        mu: f64,
        materials: Vec<(String, f64)>,
        regions: Vec<FrictionRegion>,
        cell_size: Option<f64>,
    },
    /// ASAM OpenCRG file, ASCII or binary ([`super::crg`], [`super::crg_road`]).
    Crg {
        path: PathBuf,
        placement: CrgPlacement,
        nan_fill: CrgNanFill,
        mu: f64,
        regions: Vec<FrictionRegion>,
        triangle_size: f64,
    },
}

impl RoadConfig {
    /// A level flat road of friction `mu`.
    pub fn flat(mu: f64) -> RoadConfig {
        RoadConfig::Flat {
            height0: 0.0,
            slope: 0.0,
            bank: 0.0,
            mu,
            regions: Vec::new(),
            triangle_size: FLAT_TRIANGLE_SIZE,
        }
    }

    /// A level ramp of `height` over `[x0, x0 + length]`, μ = 1.
    pub fn ramp(x0: f64, length: f64, height: f64) -> RoadConfig {
        RoadConfig::Ramp {
            height0: 0.0,
            x0,
            length,
            height,
            mu: 1.0,
            regions: Vec::new(),
            triangle_size: DEFAULT_TRIANGLE_SIZE,
        }
    }

    /// A (1 − cos) bump of `height` over `[x0, x0 + length]` on a level road, μ = 1.
    pub fn bump(x0: f64, length: f64, height: f64) -> RoadConfig {
        RoadConfig::Bump {
            height0: 0.0,
            x0,
            length,
            height,
            mu: 1.0,
            regions: Vec::new(),
            triangle_size: DEFAULT_TRIANGLE_SIZE,
        }
    }

    /// A cleat of `height` over `[x0, x0 + length]` on a level road, flanks of
    /// `min(5 mm, length/4)`, μ = 1, triangulated at `min(1 cm, edge/2)`.
    pub fn cleat(x0: f64, length: f64, height: f64) -> RoadConfig {
        let edge = (0.25 * length).min(0.005);
        RoadConfig::Cleat {
            height0: 0.0,
            x0,
            length,
            height,
            edge,
            mu: 1.0,
            regions: Vec::new(),
            triangle_size: DEFAULT_TRIANGLE_SIZE.min(0.5 * edge),
        }
    }

    /// A longitudinal sine wave `amplitude·sin(2π x/wavelength)`, μ = 1.
    pub fn sine(amplitude: f64, wavelength: f64) -> RoadConfig {
        RoadConfig::Sine {
            height0: 0.0,
            x0: 0.0,
            amplitude,
            wavelength,
            amplitude_y: 0.0,
            wavelength_y: 0.0,
            mu: 1.0,
            regions: Vec::new(),
            triangle_size: DEFAULT_TRIANGLE_SIZE,
        }
    }

    /// An OpenCRG road as the file places it, NaNs filled as OpenCRG does.
    pub fn crg(path: impl Into<PathBuf>, mu: f64) -> RoadConfig {
        RoadConfig::Crg {
            path: path.into(),
            placement: CrgPlacement::default(),
            nan_fill: CrgNanFill::default(),
            mu,
            regions: Vec::new(),
            triangle_size: DEFAULT_TRIANGLE_SIZE,
        }
    }

    /// A mesh road with one μ everywhere.
    pub fn mesh(obj: impl Into<PathBuf>, mu: f64) -> RoadConfig {
        RoadConfig::Mesh {
            obj: obj.into(),
            mu,
            materials: Vec::new(),
            regions: Vec::new(),
            cell_size: None,
        }
    }
}

impl Default for RoadConfig {
    fn default() -> Self {
        RoadConfig::flat(1.0)
    }
}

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

/// The file of a road configuration (`None`: a procedural kind).
pub fn road_file(config: &RoadConfig) -> Option<&std::path::Path> {
    match config {
        RoadConfig::HeightGrid { path, .. } | RoadConfig::Crg { path, .. } => Some(path),
        RoadConfig::Mesh { obj, .. } => Some(obj),
        _ => None,
    }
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
