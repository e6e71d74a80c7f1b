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
//! 45°; in each the slab between two cross sections is found by bisection on the sign of
//! `(p − pᵢ)·tᵢ`, `tᵢ` the bisector tangent at node i and `nᵢ` its left normal (O(log n), no
//! state). In the slab, `p = pᵢ + t·(pᵢ₊₁ − pᵢ) + v·n̂(t)` with `n̂(t)` the normalised blend
//! of `nᵢ` and `nᵢ₊₁` (a quadratic in t), u = u_i + t·Δu: u and v are continuous across
//! slabs, v is the distance along the blended normal (v > 0 left). Outside
//! `[u_start, u_end] × [v_right, v_left]` the road is absent. Valid while |v| is below the
//! reference line's radius of curvature. Gradient: `∇z = J⁻ᵀ (Δu·∂z/∂u, ∂z/∂v)` with
//! `J = ∂p/∂(t, v)`, exact for this map.

use super::analytic::HeightField;
use super::config::{CrgPlacement, GridInterpolation};
use super::crg::CrgFile;
use super::grid2d::{Axis, Grid2};

/// A point located in a cross-section slab: (u, v) and the columns of ∂p/∂(t, v).
struct Local {
    u: f64,
    v: f64,
    pt: (f64, f64),
    pv: (f64, f64),
}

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

    /// (u, v) of a point given in the file's frame; `None` off the reference line's reach.
    pub fn uv(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        self.locate(x, y).map(|l| (l.u, l.v))
    }

    /// The cross-section slab of (x, y) and the point's (u, v) in it, with the Jacobian that
    /// turns (∂/∂u, ∂/∂v) into (∂/∂x, ∂/∂y).
    fn locate(&self, x: f64, y: f64) -> Option<Local> {
        let n = self.px.len();
        let last_chunk = self.chunks.len() - 1;
        let g = |i: usize| (x - self.px[i]) * self.tx[i] + (y - self.py[i]) * self.ty[i];
        let mut best: Option<Local> = None;
        for (c, &(a, b)) in self.chunks.iter().enumerate() {
            let (ga, gb) = (g(a), g(b));
            if (ga < 0.0 && c != 0) || (gb >= 0.0 && c != last_chunk) {
                continue;
            }
            // Last node i in [a, b − 1] with g(i) ≥ 0: the slab between nodes i and i + 1.
            let (mut lo, mut hi) = (a, b);
            if ga >= 0.0 {
                while hi - lo > 1 {
                    let mid = (lo + hi) / 2;
                    if g(mid) >= 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
            }
            let local = self.in_slab(lo.min(n - 2), x, y);
            if best.as_ref().is_none_or(|b| local.v.abs() < b.v.abs()) {
                best = Some(local);
            }
        }
        best
    }

    /// Solves `p = P_i + t·d + v·N̂(t)` with `N̂(t)` the normalised blend of the two nodes'
    /// normals, so that u and v are continuous from one slab to the next.
    fn in_slab(&self, i: usize, x: f64, y: f64) -> Local {
        let cross = |a: (f64, f64), b: (f64, f64)| a.0 * b.1 - a.1 * b.0;
        let d = (self.px[i + 1] - self.px[i], self.py[i + 1] - self.py[i]);
        let r = (x - self.px[i], y - self.py[i]);
        let na = (-self.ty[i], self.tx[i]);
        let nb = (-self.ty[i + 1], self.tx[i + 1]);
        let bl = (nb.0 - na.0, nb.1 - na.1);
        // (r − t·d) × (A + t·B) = 0.
        let qa = -cross(d, bl);
        let qb = cross(r, bl) - cross(d, na);
        let qc = cross(r, na);
        let t_lin = -qc / qb;
        let t = if qa.abs() <= 1.0e-12 * qb.abs() {
            t_lin
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                t_lin
            } else {
                let q = -0.5 * (qb + disc.sqrt().copysign(qb));
                let (r1, r2) = (q / qa, qc / q);
                if (r1 - t_lin).abs() < (r2 - t_lin).abs() {
                    r1
                } else {
                    r2
                }
            }
        };
        let nt = (na.0 + t * bl.0, na.1 + t * bl.1);
        let nlen = nt.0.hypot(nt.1);
        let nh = (nt.0 / nlen, nt.1 / nlen);
        let w = (r.0 - t * d.0, r.1 - t * d.1);
        let v = w.0 * nh.0 + w.1 * nh.1;
        // ∂p/∂t = d + v·N̂′(t), N̂′ = (B − N̂ (N̂·B)) / |N|; ∂p/∂v = N̂.
        let nb_dot = nh.0 * bl.0 + nh.1 * bl.1;
        let dn = ((bl.0 - nh.0 * nb_dot) / nlen, (bl.1 - nh.1 * nb_dot) / nlen);
        let pt = (d.0 + v * dn.0, d.1 + v * dn.1);
        Local {
            u: self.file.u_start + (i as f64 + t) * self.file.u_increment,
            v,
            pt,
            pv: nh,
        }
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
        let local = self.locate(fx, fy)?;
        let (z, [zu, zv]) = self.evaluate_uv(local.u, local.v)?;
        // ∇_p z = J⁻ᵀ (∂z/∂t, ∂z/∂v), J = [∂p/∂t ∂p/∂v], ∂z/∂t = Δu·∂z/∂u.
        let zt = zu * self.file.u_increment;
        let (pt, pv) = (local.pt, local.pv);
        let det = pt.0 * pv.1 - pt.1 * pv.0;
        let gx = (pv.1 * zt - pt.1 * zv) / det;
        let gy = (-pv.0 * zt + pt.0 * zv) / det;
        Some((z + self.placement.dz, [c * gx - s * gy, s * gx + c * gy]))
    }
}
