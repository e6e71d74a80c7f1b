//! Triangular-mesh road from Wavefront OBJ (read with `tobj`, polygons fan-triangulated),
//! with a uniform x-y grid built once at load: each cell lists the triangles whose x-y
//! bounding box touches it (compressed rows), so a point query tests only one cell's
//! triangles and a box query only the cells under the box — O(1) per wheel for meshes of
//! roughly uniform triangle size (seed §II-C: the wheel gathers the triangles under it).
//!
//! Height = the highest triangle above or below (x, y) on the vertical ray;
//! [`Road::surface_near`] picks the layer nearest below a given z (bridges, tunnels).
//! Normals are the faces' own, turned up. Degenerate faces are dropped; vertical faces are
//! kept for box queries (normal horizontal) but never answer a height.
//! Friction: regions over the face's material μ (`usemtl` name → μ), over the default μ.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::friction::{check_mu, FrictionMap};
use super::triangle::{triangle_overlaps_box, Triangle};
use super::{Road, RoadError, SurfacePoint, TriangleBuffer};

/// x-y bounding box of a triangle: `[x_min, x_max, y_min, y_max, z_min, z_max]`.
type Bounds = [f64; 6];

/// A mesh road as flat arrays, for the C runtime's `vdyn_mesh_road` ([`MeshRoad::c_data`]):
/// per triangle `t`, `vertices[9t..9t+9]` (3 vertices × xyz), `normals[3t..3t+3]` (unit, up),
/// `mu[t]` (its material's μ), `bounds[6t..6t+6]` (x, y, z min/max), `vertical[t]`; the x-y
/// query grid of `nx × ny` cells of size `cell` from `(x0, y0)`, cell `c = j nx + i` listing
/// triangles `cell_items[cell_start[c]..cell_start[c+1]]`; friction regions
/// `[x_min, x_max, y_min, y_max, mu]`, the last containing a point winning.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshRoadData {
    pub vertices: Vec<f64>,
    pub normals: Vec<f64>,
    pub mu: Vec<f64>,
    pub bounds: Vec<f64>,
    pub vertical: Vec<u8>,
    pub x0: f64,
    pub y0: f64,
    pub cell: f64,
    pub nx: usize,
    pub ny: usize,
    pub cell_start: Vec<u32>,
    pub cell_items: Vec<u32>,
    pub regions: Vec<[f64; 5]>,
}

#[derive(Debug, Clone)]
pub struct MeshRoad {
    path: PathBuf,
    /// Faces with μ of their material (regions are applied at query time).
    triangles: Vec<Triangle>,
    bounds: Vec<Bounds>,
    vertical: Vec<bool>,
    grid: CellGrid,
    friction: FrictionMap,
    dropped_degenerate: usize,
}

/// The uniform x-y grid: `cells[start[c]..start[c+1]]` are the triangles of cell `c`.
#[derive(Debug, Clone)]
struct CellGrid {
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl CellGrid {
    #[inline]
    fn column(&self, x: f64) -> usize {
        let c = ((x - self.x0) / self.cell).floor();
        if c <= 0.0 {
            0
        } else {
            (c as usize).min(self.nx - 1)
        }
    }

    #[inline]
    fn row(&self, y: f64) -> usize {
        let c = ((y - self.y0) / self.cell).floor();
        if c <= 0.0 {
            0
        } else {
            (c as usize).min(self.ny - 1)
        }
    }

    #[inline]
    fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0
            && y >= self.y0
            && x <= self.x0 + self.nx as f64 * self.cell
            && y <= self.y0 + self.ny as f64 * self.cell
    }

    #[inline]
    fn cell_items(&self, i: usize, j: usize) -> &[u32] {
        let c = j * self.nx + i;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Cell range `(i0, i1, j0, j1)` of an x-y box (clamped to the grid).
    #[inline]
    fn range(
        &self,
        x_min: f64,
        x_max: f64,
        y_min: f64,
        y_max: f64,
    ) -> (usize, usize, usize, usize) {
        (
            self.column(x_min),
            self.column(x_max),
            self.row(y_min),
            self.row(y_max),
        )
    }

    fn build(bounds: &[Bounds], cell_size: Option<f64>) -> Result<CellGrid, String> {
        let n = bounds.len();
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut extent = 0.0;
        for b in bounds {
            lo[0] = lo[0].min(b[0]);
            hi[0] = hi[0].max(b[1]);
            lo[1] = lo[1].min(b[2]);
            hi[1] = hi[1].max(b[3]);
            extent += (b[1] - b[0]).max(b[3] - b[2]);
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let mut cell = match cell_size {
            Some(c) if c.is_finite() && c > 0.0 => c,
            Some(c) => return Err(format!("mesh cell_size must be finite and > 0, got {c}")),
            None => extent / n as f64,
        };
        if !(cell > 0.0) {
            cell = if span > 0.0 { span } else { 1.0 };
        }
        // Keep the grid within a few cells per triangle (memory), whatever the cell asked for.
        let max_cells = 4 * n + 16;
        loop {
            // Saturating: triangles near ±1e308 make the span infinite (found by fuzzing; the
            // `+ 1` overflowed); the loop then grows the cell until the grid is one cell.
            let nx = (((hi[0] - lo[0]) / cell).floor() as usize).saturating_add(1);
            let ny = (((hi[1] - lo[1]) / cell).floor() as usize).saturating_add(1);
            if nx.saturating_mul(ny) <= max_cells {
                let mut grid = CellGrid {
                    x0: lo[0],
                    y0: lo[1],
                    cell,
                    nx,
                    ny,
                    start: vec![0; nx * ny + 1],
                    items: Vec::new(),
                };
                for b in bounds {
                    let (i0, i1, j0, j1) = grid.range(b[0], b[1], b[2], b[3]);
                    for j in j0..=j1 {
                        for i in i0..=i1 {
                            grid.start[j * nx + i + 1] += 1;
                        }
                    }
                }
                for c in 0..nx * ny {
                    grid.start[c + 1] += grid.start[c];
                }
                let total = grid.start[nx * ny] as usize;
                if total > u32::MAX as usize {
                    return Err("mesh too large for the query grid".into());
                }
                grid.items = vec![0; total];
                let mut fill = grid.start.clone();
                for (t, b) in bounds.iter().enumerate() {
                    let (i0, i1, j0, j1) = grid.range(b[0], b[1], b[2], b[3]);
                    for j in j0..=j1 {
                        for i in i0..=i1 {
                            let c = j * nx + i;
                            grid.items[fill[c] as usize] = t as u32;
                            fill[c] += 1;
                        }
                    }
                }
                return Ok(grid);
            }
            cell *= 1.5;
        }
    }
}

impl MeshRoad {
    /// Reads an OBJ file. `materials` maps `usemtl` names to μ (no `.mtl` file is read).
    pub fn load(
        path: &Path,
        friction: FrictionMap,
        materials: &[(String, f64)],
        cell_size: Option<f64>,
    ) -> Result<MeshRoad, RoadError> {
        let text = crate::files::read_text(path).map_err(|e| RoadError::io(path, e))?;
        MeshRoad::from_text(path, &text, friction, materials, cell_size)
    }

    /// Builds the mesh from OBJ text (`path` only names the source in errors and is what
    /// [`MeshRoad::path`] returns: generated code embeds the file's text and reads no file).
    pub fn from_text(
        path: &Path,
        text: &str,
        friction: FrictionMap,
        materials: &[(String, f64)],
        cell_size: Option<f64>,
    ) -> Result<MeshRoad, RoadError> {
        for (name, mu) in materials {
            check_mu(*mu, &format!("mesh material `{name}`"))?;
        }
        // Material names are taken from the `usemtl` lines themselves: a synthetic library
        // listing them is handed to tobj, so friction does not depend on `.mtl` files.
        let names: Vec<String> = {
            let mut names: Vec<String> = Vec::new();
            for line in text.lines() {
                if let Some(rest) = line.trim_start().strip_prefix("usemtl") {
                    let name = rest.trim().to_owned();
                    if !name.is_empty() && !names.contains(&name) {
                        names.push(name);
                    }
                }
            }
            names
        };
        let library = || -> tobj::MTLLoadResult {
            let mut mats = Vec::new();
            let mut map = std::collections::HashMap::new();
            for (k, n) in names.iter().enumerate() {
                mats.push(tobj::Material {
                    name: n.clone(),
                    ..Default::default()
                });
                map.insert(n.clone(), k);
            }
            Ok((mats, map))
        };
        let source = format!("mtllib vdyn-road-materials\n{}", face_positions_only(text));
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: false,
            // Points and lines are no surface (tobj would make degenerate triangles of them).
            ignore_points: true,
            ignore_lines: true,
        };
        let (models, mats) = tobj::load_obj_buf(&mut source.as_bytes(), &options, |_| library())
            .map_err(|e| obj_error(path, text, e))?;
        let mats = mats.unwrap_or_default();
        let mut triangles = Vec::new();
        let mut dropped = 0;
        for model in &models {
            let mesh = &model.mesh;
            let mu = mesh
                .material_id
                .and_then(|k| mats.get(k))
                .and_then(|m| materials.iter().find(|(n, _)| *n == m.name))
                .map_or(friction.default_mu(), |(_, mu)| *mu);
            let p = &mesh.positions;
            for face in mesh.indices.chunks_exact(3) {
                let vertex = |k: u32| {
                    let k = k as usize * 3;
                    Vector3::new(p[k], p[k + 1], p[k + 2])
                };
                match Triangle::new([vertex(face[0]), vertex(face[1]), vertex(face[2])], mu) {
                    Some(t) if t.vertices.iter().all(|v| v.iter().all(|c| c.is_finite())) => {
                        triangles.push(t)
                    }
                    _ => dropped += 1,
                }
            }
        }
        if triangles.is_empty() {
            return Err(RoadError::file(
                path,
                format!("no usable triangles ({dropped} degenerate faces dropped)"),
            ));
        }
        let bounds: Vec<Bounds> = triangles
            .iter()
            .map(|t| {
                let v = &t.vertices;
                [
                    v[0].x.min(v[1].x).min(v[2].x),
                    v[0].x.max(v[1].x).max(v[2].x),
                    v[0].y.min(v[1].y).min(v[2].y),
                    v[0].y.max(v[1].y).max(v[2].y),
                    v[0].z.min(v[1].z).min(v[2].z),
                    v[0].z.max(v[1].z).max(v[2].z),
                ]
            })
            .collect();
        let vertical = triangles
            .iter()
            .map(|t| t.normal.z.abs() < 1.0e-12)
            .collect();
        let grid = CellGrid::build(&bounds, cell_size).map_err(|m| RoadError::file(path, m))?;
        Ok(MeshRoad {
            path: path.to_path_buf(),
            triangles,
            bounds,
            vertical,
            grid,
            friction,
            dropped_degenerate: dropped,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// All faces (μ of their material, before friction regions).
    pub fn triangles(&self) -> &[Triangle] {
        &self.triangles
    }

    pub fn dropped_degenerate(&self) -> usize {
        self.dropped_degenerate
    }

    /// Edge length of the x-y query grid's cells \[m\] and the grid size (nx, ny).
    pub fn grid_shape(&self) -> (f64, usize, usize) {
        (self.grid.cell, self.grid.nx, self.grid.ny)
    }

    /// Everything the C runtime's `vdyn_mesh_road` holds (`vdyn-runtime/c/vdyn_road_mesh.c`),
    /// as flat arrays a generated file embeds: the faces, their bounds, the query grid and
    /// the friction regions.
    pub fn c_data(&self) -> MeshRoadData {
        let g = &self.grid;
        MeshRoadData {
            vertices: self
                .triangles
                .iter()
                .flat_map(|t| t.vertices.iter().flat_map(|v| [v.x, v.y, v.z]))
                .collect(),
            normals: self
                .triangles
                .iter()
                .flat_map(|t| [t.normal.x, t.normal.y, t.normal.z])
                .collect(),
            mu: self.triangles.iter().map(|t| t.mu).collect(),
            bounds: self.bounds.iter().flatten().copied().collect(),
            vertical: self.vertical.iter().map(|&v| u8::from(v)).collect(),
            x0: g.x0,
            y0: g.y0,
            cell: g.cell,
            nx: g.nx,
            ny: g.ny,
            cell_start: g.start.clone(),
            cell_items: g.items.clone(),
            regions: self
                .friction
                .regions()
                .iter()
                .map(|r| [r.x_min, r.x_max, r.y_min, r.y_max, r.mu])
                .collect(),
        }
    }

    /// How many triangles a point query at (x, y) tests.
    pub fn candidates_at(&self, x: f64, y: f64) -> usize {
        if !self.grid.contains(x, y) {
            return 0;
        }
        self.grid
            .cell_items(self.grid.column(x), self.grid.row(y))
            .len()
    }

    /// The most triangles any cell lists (the worst case of a point query).
    pub fn max_cell_occupancy(&self) -> usize {
        self.grid
            .start
            .windows(2)
            .map(|w| (w[1] - w[0]) as usize)
            .max()
            .unwrap_or(0)
    }

    fn surface_of(&self, t: usize, x: f64, y: f64) -> Option<SurfacePoint> {
        let tri = &self.triangles[t];
        let z = tri.height_at(x, y)?;
        let n = tri.normal;
        Some(SurfacePoint {
            height: z,
            normal: n,
            gradient: [-n.x / n.z, -n.y / n.z],
            mu: self.friction.mu_over(tri.mu, x, y),
        })
    }

    /// Heights of the faces on the vertical ray at (x, y): calls `f(triangle, z)`.
    #[inline]
    fn for_each_on_ray(&self, x: f64, y: f64, mut f: impl FnMut(usize, f64)) {
        if !self.grid.contains(x, y) {
            return;
        }
        for &t in self.grid.cell_items(self.grid.column(x), self.grid.row(y)) {
            let t = t as usize;
            let b = &self.bounds[t];
            if self.vertical[t] || x < b[0] || x > b[1] || y < b[2] || y > b[3] {
                continue;
            }
            let tri = &self.triangles[t];
            if tri.contains_xy(x, y) {
                if let Some(z) = tri.height_at(x, y) {
                    f(t, z);
                }
            }
        }
    }
}

impl Road for MeshRoad {
    fn surface(&self, x: f64, y: f64) -> Option<SurfacePoint> {
        let mut best: Option<(usize, f64)> = None;
        self.for_each_on_ray(x, y, |t, z| {
            if best.is_none_or(|(_, zb)| z > zb) {
                best = Some((t, z));
            }
        });
        best.and_then(|(t, _)| self.surface_of(t, x, y))
    }

    fn surface_near(&self, x: f64, y: f64, z_ref: f64) -> Option<SurfacePoint> {
        let mut below: Option<(usize, f64)> = None;
        let mut above: Option<(usize, f64)> = None;
        self.for_each_on_ray(x, y, |t, z| {
            if z <= z_ref {
                if below.is_none_or(|(_, zb)| z > zb) {
                    below = Some((t, z));
                }
            } else if above.is_none_or(|(_, za)| z < za) {
                above = Some((t, z));
            }
        });
        below.or(above).and_then(|(t, _)| self.surface_of(t, x, y))
    }

    fn triangles_in_box(
        &self,
        min: Vector3<f64>,
        max: Vector3<f64>,
        out: &mut TriangleBuffer,
    ) -> usize {
        out.clear();
        if !(min.x <= max.x && min.y <= max.y && min.z <= max.z) {
            return 0;
        }
        let g = &self.grid;
        let (gx1, gy1) = (g.x0 + g.nx as f64 * g.cell, g.y0 + g.ny as f64 * g.cell);
        if max.x < g.x0 || max.y < g.y0 || min.x > gx1 || min.y > gy1 {
            return 0;
        }
        let (qi0, qi1, qj0, qj1) = g.range(min.x, max.x, min.y, max.y);
        for j in qj0..=qj1 {
            for i in qi0..=qi1 {
                for &t in g.cell_items(i, j) {
                    let t = t as usize;
                    let b = &self.bounds[t];
                    // Report each triangle once: from the first cell it shares with the query.
                    let (ti0, _, tj0, _) = g.range(b[0], b[1], b[2], b[3]);
                    if ti0.max(qi0) != i || tj0.max(qj0) != j {
                        continue;
                    }
                    if b[0] > max.x
                        || b[1] < min.x
                        || b[2] > max.y
                        || b[3] < min.y
                        || b[4] > max.z
                        || b[5] < min.z
                    {
                        continue;
                    }
                    let tri = &self.triangles[t];
                    if !triangle_overlaps_box(&tri.vertices, &min, &max) {
                        continue;
                    }
                    let c = (tri.vertices[0] + tri.vertices[1] + tri.vertices[2]) / 3.0;
                    let mut face = *tri;
                    face.mu = self.friction.mu_over(tri.mu, c.x, c.y);
                    if !out.push(face) {
                        return out.len();
                    }
                }
            }
        }
        out.len()
    }
}

/// A tobj error with the file and, where a simple scan finds it, the offending line.
/// `text` with each face's vertices reduced to their position index (`f 1/2/3 …` → `f 1 …`),
/// line for line. A road uses no texture coordinates or normals, and tobj 4.0.5 turns a
/// relative (negative) texture or normal index reaching before the first one into a wrapped
/// `usize` that overflows (a panic in a debug build, an arbitrary normal in release): found
/// by fuzzing, kept in tests/fuzz_regressions/obj/.
fn face_positions_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let mut words = line.split_whitespace();
        if words.next() == Some("f") {
            out.push('f');
            for word in words {
                out.push(' ');
                out.push_str(word.split('/').next().unwrap_or(""));
            }
            out.push('\n');
        } else {
            out.push_str(line);
        }
    }
    out
}

fn obj_error(path: &Path, text: &str, error: tobj::LoadError) -> RoadError {
    match first_bad_obj_line(text) {
        Some((line, why)) => RoadError::parse(path, line, 1, format!("{error}: {why}")),
        None => RoadError::file(path, format!("OBJ: {error}")),
    }
}

/// The first `v` line without three numbers or `f` line with a bad vertex index.
fn first_bad_obj_line(text: &str) -> Option<(usize, String)> {
    let mut vertices: i64 = 0;
    for (k, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let ok = (0..3).all(|_| words.next().is_some_and(|w| w.parse::<f64>().is_ok()));
                if !ok {
                    return Some((k + 1, "a vertex needs three numbers".into()));
                }
                vertices += 1;
            }
            Some("f") => {
                let mut count = 0;
                for w in words {
                    count += 1;
                    let index = w.split('/').next().and_then(|s| s.parse::<i64>().ok());
                    let valid = match index {
                        Some(i) if i > 0 => i <= vertices,
                        Some(i) if i < 0 => -i <= vertices,
                        _ => false,
                    };
                    if !valid {
                        return Some((
                            k + 1,
                            format!("bad vertex index `{w}` ({vertices} vertices so far)"),
                        ));
                    }
                }
                if count < 3 {
                    return Some((k + 1, "a face needs at least three vertices".into()));
                }
            }
            _ => {}
        }
    }
    None
}
