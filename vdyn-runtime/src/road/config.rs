//! The road a model drives on, as plain data ([`RoadConfig`]); [`super::build`] turns it into a
//! [`super::Road`]. Angles in radians, lengths in metres, μ dimensionless.

use std::path::PathBuf;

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

/// The file of a road configuration (`None`: a procedural kind).
pub fn road_file(config: &RoadConfig) -> Option<&std::path::Path> {
    match config {
        RoadConfig::HeightGrid { path, .. } | RoadConfig::Crg { path, .. } => Some(path),
        RoadConfig::Mesh { obj, .. } => Some(obj),
        _ => None,
    }
}
