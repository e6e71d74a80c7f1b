//! OpenCRG road surface: the reference line in x-y, the map (x, y) → (u, v), and
//! `z = z_grid(u, v) + z_ref(u) + bank(u)·v` (as the OpenCRG C-API evaluates it).
//!
//! Reference line (per cross section i, spacing Δu), as the OpenCRG C-API builds it:
//! * no phi channel: straight from `START_X/Y` at `START_PHI`;
//! * phi channel, no `END_X/Y`: `p[i+1] = p[i] + Δu·(cos φ[i+1], sin φ[i+1])`;
//! * phi channel and `END_X/Y`: the same integrated backwards from the end, then forwards
//!   with weight `(i+1)/(n−1)` on the backward result, so the line meets both ends;
//!   [`CrgSurface::closure_error`] is the forward integration's miss of `END_X/Y`;
//! * x and y channels: the given points.
//!
//! `z_ref`: `START_Z` (0 if absent) plus the slope integrated the same way (slope channel,
//! or the constant `START_S`); `bank`: the banking channel, linear in u, or the constant
//! `START_B`; v is clipped to the grid for the bank term. Grid heights are bilinear in
//! (u, v) (the standard's evaluation).
//!
//! (x, y) → (u, v): the reference line is split into chunks whose heading turns less than
//! 45°; in each the cross section is found by bisection on the sign of `(p − pᵢ)·tᵢ` with
//! `tᵢ` the bisector tangent at node i (O(log n), no state), then u, v by projection on
//! that segment (v > 0 left). Outside `[u_start, u_end] × [v_right, v_left]` the road is
//! absent. Valid while |v| is below the reference line's radius of curvature.
//! Gradient: `∇z = ∂z/∂u·t̂ + ∂z/∂v·n̂` with the segment's unit tangent t̂ and left normal n̂.

use super::analytic::HeightField;
use super::config::{CrgPlacement, GridInterpolation};
use super::crg::CrgFile;
use super::grid2d::{Axis, Grid2};

#[derive(Debug, Clone)]
pub struct CrgSurface {
    file: CrgFile,
    grid: Grid2,
    /// Reference line nodes in the file's x-y.
    px: Vec<f64>,
    py: Vec<f64>,
    /// Bisector unit tangents at the nodes.
    tx: Vec<f64>,
    ty: Vec<f64>,
    /// Node ranges `[first, last]` of the chunks.
    chunks: Vec<(usize, usize)>,
    z_ref: Vec<f64>,
    bank: Vec<f64>,
    closure_error: Option<f64>,
    placement: CrgPlacement,
    cos_phi: f64,
    sin_phi: f64,
}

/// Integrates increments `step(i)` (for i = 1..n) from `start`, or — with `end` given — the
/// C-API's backward-then-weighted-forward scheme that meets both ends. Returns the values and
/// the forward scheme's miss of `end`.
fn integrate(
    n: usize,
    start: f64,
    end: Option<f64>,
    step: impl Fn(usize) -> f64,
    weight_shift: usize,
) -> (Vec<f64>, Option<f64>) {
    let mut forward = vec![start; n];
    for i in 1..n {
        forward[i] = forward[i - 1] + step(i);
    }
    let Some(end) = end else {
        return (forward, None);
    };
    let miss = forward[n - 1] - end;
    let mut back = vec![end; n];
    for i in (1..n).rev() {
        back[i - 1] = back[i] - step(i);
    }
    let mut out = vec![start; n];
    for i in 0..n - 1 {
        let f = (i + weight_shift) as f64 / (n - 1) as f64;
        out[i + 1] = (1.0 - f) * (out[i] + step(i + 1)) + f * back[i + 1];
    }
    out[n - 1] = end;
    (out, Some(miss))
}

impl CrgSurface {
    pub fn new(file: CrgFile, placement: CrgPlacement) -> Result<CrgSurface, String> {
        let n = file.nu;
        let du = file.u_increment;
        let h = &file.header;
        let (x0, y0) = (h.start_x.unwrap_or(0.0), h.start_y.unwrap_or(0.0));
        let phi0 = h.start_phi.unwrap_or(0.0);
        let (px, py, closure_error) = match (&file.x, &file.y, &file.phi) {
            (Some(x), Some(y), _) => (x.clone(), y.clone(), None),
            (_, _, Some(phi)) => {
                let end = match (h.end_x, h.end_y) {
                    (Some(ex), Some(ey)) => Some((ex, ey)),
                    _ => None,
                };
                let (px, mx) = integrate(n, x0, end.map(|e| e.0), |i| du * phi[i].cos(), 1);
                let (py, my) = integrate(n, y0, end.map(|e| e.1), |i| du * phi[i].sin(), 1);
                let miss = match (mx, my) {
                    (Some(a), Some(b)) => Some(a.hypot(b)),
                    _ => None,
                };
                (px, py, miss)
            }
            _ => {
                let px: Vec<f64> = (0..n).map(|i| x0 + i as f64 * du * phi0.cos()).collect();
                let py: Vec<f64> = (0..n).map(|i| y0 + i as f64 * du * phi0.sin()).collect();
                let miss = match (h.end_x, h.end_y) {
                    (Some(ex), Some(ey)) => Some((px[n - 1] - ex).hypot(py[n - 1] - ey)),
                    _ => None,
                };
                (px, py, miss)
            }
        };
        // Segment directions, node bisector tangents.
        let mut seg = Vec::with_capacity(n - 1);
        for i in 0..n - 1 {
            let (dx, dy) = (px[i + 1] - px[i], py[i + 1] - py[i]);
            let len = dx.hypot(dy);
            if !(len > 1.0e-9) {
                return Err(format!("reference line segment {} has zero length", i + 1));
            }
            seg.push((dx / len, dy / len));
        }
        let mut tx = Vec::with_capacity(n);
        let mut ty = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b) = (seg[i.saturating_sub(1)], seg[i.min(n - 2)]);
            let (sx, sy) = (a.0 + b.0, a.1 + b.1);
            let len = sx.hypot(sy);
            if !(len > 1.0e-9) {
                return Err(format!(
                    "reference line turns back at cross section {}",
                    i + 1
                ));
            }
            tx.push(sx / len);
            ty.push(sy / len);
        }
        let heading = |i: usize| seg[i].1.atan2(seg[i].0);
        let mut chunks = Vec::new();
        let mut first = 0;
        let mut h0 = heading(0);
        for i in 1..n - 1 {
            let mut d = heading(i) - h0;
            d = (d + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            if d.abs() > std::f64::consts::FRAC_PI_4 {
                chunks.push((first, i));
                first = i;
                h0 = heading(i);
            }
        }
        chunks.push((first, n - 1));

        let z0 = h.start_z.unwrap_or(0.0);
        let z_ref = match (&file.slope, h.start_slope) {
            (Some(s), _) => integrate(n, z0, h.end_z, |i| du * s[i], 0).0,
            (None, Some(s0)) if s0 != 0.0 => integrate(n, z0, h.end_z, |_| du * s0, 0).0,
            _ => vec![z0; n],
        };
        let bank = match &file.bank {
            Some(b) => b.clone(),
            None => vec![h.start_bank.unwrap_or(0.0); n],
        };
        let u_axis =
            Axis::uniform(file.u_start, du, n).map_err(|k| format!("bad u axis at {k}"))?;
        let v_axis = Axis::new(file.v.clone())
            .map_err(|k| format!("long section {} is not left of the one before", k + 1))?;
        let grid = Grid2::new(u_axis, v_axis, file.z.clone(), GridInterpolation::Bilinear)?;
        Ok(CrgSurface {
            grid,
            px,
            py,
            tx,
            ty,
            chunks,
            z_ref,
            bank,
            closure_error,
            cos_phi: placement.dphi.cos(),
            sin_phi: placement.dphi.sin(),
            placement,
            file,
        })
    }

    pub fn file(&self) -> &CrgFile {
        &self.file
    }

    /// Reference line nodes (file frame).
    pub fn reference_line(&self) -> (&[f64], &[f64]) {
        (&self.px, &self.py)
    }

    /// The forward integration's distance from `END_X/Y` (when the file gives both).
    pub fn closure_error(&self) -> Option<f64> {
        self.closure_error
    }

    /// Reference line elevation at the nodes.
    pub fn reference_z(&self) -> &[f64] {
        &self.z_ref
    }

    /// (u, v) of a point given in the file's frame, with the segment index; `None` off the road.
    pub fn uv(&self, x: f64, y: f64) -> Option<(f64, f64, usize)> {
        let n = self.px.len();
        let last_chunk = self.chunks.len() - 1;
        let g = |i: usize| (x - self.px[i]) * self.tx[i] + (y - self.py[i]) * self.ty[i];
        let mut best: Option<(f64, f64, usize)> = None;
        for (c, &(a, b)) in self.chunks.iter().enumerate() {
            if g(a) < 0.0 && !(c == 0) {
                continue;
            }
            if g(b) >= 0.0 && c != last_chunk {
                continue;
            }
            // Last node i in [a, b−1] with g(i) ≥ 0 (clamped to the chunk's segments).
            let (mut lo, mut hi) = (a, b);
            if g(a) < 0.0 {
                hi = a;
            }
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if g(mid) >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let i = lo.min(n - 2);
            let (dx, dy) = (self.px[i + 1] - self.px[i], self.py[i + 1] - self.py[i]);
            let len2 = dx * dx + dy * dy;
            let (rx, ry) = (x - self.px[i], y - self.py[i]);
            let t_raw = (rx * dx + ry * dy) / len2;
            let du = self.file.u_increment;
            // Beyond the two ends the raw parameter leaves [0, 1]: u leaves the road.
            let t = if (i == 0 && t_raw < 0.0) || (i == n - 2 && t_raw > 1.0) {
                t_raw
            } else {
                t_raw.clamp(0.0, 1.0)
            };
            let u = self.file.u_start + (i as f64 + t) * du;
            let cross = (dx * ry - dy * rx) / len2.sqrt();
            let v = if t == t_raw {
                cross
            } else {
                let (fx, fy) = (rx - t * dx, ry - t * dy);
                fx.hypot(fy).copysign(cross)
            };
            if best.is_none_or(|(_, bv, _)| v.abs() < bv.abs()) {
                best = Some((u, v, i));
            }
        }
        best
    }

    /// z and (∂z/∂u, ∂z/∂v) at (u, v); `None` off the grid.
    pub fn evaluate_uv(&self, u: f64, v: f64) -> Option<(f64, [f64; 2])> {
        let (zg, dg) = self.grid.evaluate(u, v)?;
        let (i, s) = self.grid.x().locate(u)?;
        let du = self.file.u_increment;
        let z_ref = self.z_ref[i] + s * (self.z_ref[i + 1] - self.z_ref[i]);
        let dz_ref = (self.z_ref[i + 1] - self.z_ref[i]) / du;
        let bank = self.bank[i] + s * (self.bank[i + 1] - self.bank[i]);
        let dbank = (self.bank[i + 1] - self.bank[i]) / du;
        let vc = v.clamp(self.grid.y().first(), self.grid.y().last());
        Some((
            zg + z_ref + bank * vc,
            [dg[0] + dz_ref + dbank * vc, dg[1] + bank],
        ))
    }
}

impl HeightField for CrgSurface {
    fn evaluate(&self, x: f64, y: f64) -> Option<(f64, [f64; 2])> {
        // Ground frame → file frame.
        let (c, s) = (self.cos_phi, self.sin_phi);
        let (wx, wy) = (x - self.placement.dx, y - self.placement.dy);
        let (fx, fy) = (c * wx + s * wy, -s * wx + c * wy);
        let (u, v, i) = self.uv(fx, fy)?;
        let (z, [zu, zv]) = self.evaluate_uv(u, v)?;
        let (dx, dy) = (self.px[i + 1] - self.px[i], self.py[i + 1] - self.py[i]);
        let len = dx.hypot(dy);
        let (ux, uy) = (dx / len, dy / len);
        // File-frame gradient, then turned into the ground frame.
        let (gx, gy) = (zu * ux - zv * uy, zu * uy + zv * ux);
        Some((z + self.placement.dz, [c * gx - s * gy, s * gx + c * gy]))
    }
}
