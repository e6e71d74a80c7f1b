//! Enveloping tyre contact (seed §II-C, DESIGN §6), after Schmeitz's ellipse cams (Schmeitz,
//! Besselink & Jansen 2007, MF-Swift's 3D enveloping model): a grid of `ELLIPS_NLENGTH` ×
//! `ELLIPS_NWIDTH` cams spread over the contact region; each cam, of ellipse profile
//! `e(u) = b_e (1 − (1 − |u/a_e|^c)^(1/c))` (`a_e = ELLIPS_LENGTH·R0`, `b_e = ELLIPS_HEIGHT·R0`,
//! `c = ELLIPS_ORDER`) lengthwise and a parabola across its slice, is lowered onto the road;
//! a least-squares plane through the cams' lowest points is the effective road plane
//! (contact point, normal and penetration then follow as for the single-point contact).
//!
//! The road is sampled at points fixed in the ground (a lattice of spacing
//! [`LATTICE_SPACING`] in x and y), so each cam's height, the maximum over those points of
//! `h(p) − E(p − cam)`, is a continuous function of the wheel's position even on a road with
//! steps: a cleat comes in smoothly. Points where the cam profile is higher than
//! `ELLIPS_MAX_STEP` above its lowest point are left out (steps higher than that are not
//! enveloped). Heights are measured along the normal of a reference plane, and the same
//! maximum over the same points on the reference plane itself is subtracted, so a road that
//! is that plane is reproduced exactly: two passes, first against the horizontal plane
//! through the lowest point of the unloaded tyre, then against the first pass's plane. On a
//! level road the result is the single-point contact's plane to rounding.

// `!(x > 0.0)` checks are meant to reject NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::Vector3;

use crate::contact::RoadPlane;
use crate::road::Road;
use crate::tyre::vertical::contact_patch;
use crate::tyre::TyreParams;

/// Spacing of the ground-fixed road samples \[m\].
pub const LATTICE_SPACING: f64 = 0.005;
/// Largest number of cams along and across the contact region.
pub const MAX_CAMS: usize = 24;

/// The enveloping effective road plane under a tyre of centre `centre` and spin axis `axis`;
/// `None` off the road.
pub fn enveloping_plane(
    road: &dyn Road,
    centre: &Vector3<f64>,
    axis: &Vector3<f64>,
    params: &TyreParams,
) -> Option<RoadPlane> {
    let r0 = params.dimension.unloaded_radius;
    let level = RoadPlane {
        point: Vector3::new(centre.x, centre.y, centre.z - r0),
        normal: Vector3::z(),
        mu: 1.0,
    };
    let first = cam_plane(road, centre, axis, params, &level)?;
    cam_plane(road, centre, axis, params, &first)
}

/// Cam geometry from the `.tir` (ELLIPS_* keys, their defaults when absent).
struct Cams {
    a_e: f64,
    b_e: f64,
    order: f64,
    max_step: f64,
    /// Cam positions along (u) and across (v) the contact region, relative to the centre.
    n_length: usize,
    n_width: usize,
    half_length: f64,
    half_width: f64,
    /// Reach of one cam: |u| ≤ reach_u, |v| ≤ reach_v.
    reach_u: f64,
    reach_v: f64,
}

impl Cams {
    fn new(p: &TyreParams) -> Cams {
        let r0 = p.dimension.unloaded_radius;
        let c = &p.contact_patch;
        let a_e = c.ellips_length * r0;
        let b_e = c.ellips_height * r0;
        let order = c.ellips_order.max(1.01);
        let max_step = c.ellips_max_step.max(1e-4);
        let count = |x: f64| (x.round() as usize).clamp(1, MAX_CAMS);
        // contact patch at the nominal load (MF contact length / width)
        let (a, b) = contact_patch(p, p.vertical.fnomin, 0.0);
        let n_width = count(c.ellips_nwidth);
        let half_width = b.max(1e-3);
        let slice = 2.0 * half_width / n_width as f64;
        // the cam profile rises to max_step at |u| = reach_u
        let ratio = 1.0 - max_step / b_e;
        let reach_u = if ratio > 0.0 {
            a_e * (1.0 - ratio.powf(order)).powf(1.0 / order)
        } else {
            a_e
        };
        Cams {
            a_e,
            b_e,
            order,
            max_step,
            n_length: count(c.ellips_nlength),
            n_width,
            half_length: c.ellips_shift * a.max(1e-3),
            half_width,
            reach_u,
            reach_v: slice,
        }
    }

    /// Position of cam `k` of `n` over `[−half, half]` (cell centres).
    fn position(k: usize, n: usize, half: f64) -> f64 {
        if n == 1 {
            0.0
        } else {
            -half + 2.0 * half * (k as f64 + 0.5) / n as f64
        }
    }

    /// Height of the cam profile above its lowest point at offset (u, v): the ellipse along,
    /// a parabola rising to `max_step` at the slice's reach across.
    fn profile(&self, u: f64, v: f64) -> f64 {
        let x = (u.abs() / self.a_e).min(1.0);
        let along = self.b_e * (1.0 - (1.0 - x.powf(self.order)).powf(1.0 / self.order));
        along + self.max_step * (v / self.reach_v).powi(2)
    }
}

/// One pass: cams lowered onto the road, heights along `reference.normal`, least-squares
/// plane through their lowest points.
fn cam_plane(
    road: &dyn Road,
    centre: &Vector3<f64>,
    axis: &Vector3<f64>,
    params: &TyreParams,
    reference: &RoadPlane,
) -> Option<RoadPlane> {
    let cams = Cams::new(params);
    let n = reference.normal;
    let heading = axis.cross(&n);
    if !(heading.norm() > 1e-6) {
        return None;
    }
    let ex = heading.normalize();
    let ey = n.cross(&ex);
    // the tyre centre projected on the reference plane
    let origin = centre - n * n.dot(&(centre - reference.point));
    let mut best = [[f64::NEG_INFINITY; MAX_CAMS]; MAX_CAMS];
    let mut best_flat = [[f64::NEG_INFINITY; MAX_CAMS]; MAX_CAMS];
    let (nl, nw) = (cams.n_length, cams.n_width);
    // ground-fixed lattice over the cams' reach (an x-y box around the region)
    let extent_u = cams.half_length + cams.reach_u;
    let extent_v = cams.half_width + cams.reach_v;
    let half_x = (ex.x * extent_u).abs() + (ey.x * extent_v).abs();
    let half_y = (ex.y * extent_u).abs() + (ey.y * extent_v).abs();
    let h = LATTICE_SPACING;
    let (i0, i1) = (
        ((origin.x - half_x) / h).floor() as i64,
        ((origin.x + half_x) / h).ceil() as i64,
    );
    let (j0, j1) = (
        ((origin.y - half_y) / h).floor() as i64,
        ((origin.y + half_y) / h).ceil() as i64,
    );
    let mut any = false;
    for i in i0..=i1 {
        for j in j0..=j1 {
            let (x, y) = (i as f64 * h, j as f64 * h);
            let Some(z) = road.surface_near(x, y, centre.z).map(|s| s.height) else {
                continue;
            };
            let p = Vector3::new(x, y, z);
            let d = p - origin;
            let height = n.dot(&d);
            // the point's foot on the reference plane, in the (u, v) frame
            let flat = d - n * height;
            let (u, v) = (flat.dot(&ex), flat.dot(&ey));
            for k in 0..nl {
                let du = u - Cams::position(k, nl, cams.half_length);
                if du.abs() > cams.reach_u {
                    continue;
                }
                for w in 0..nw {
                    let dv = v - Cams::position(w, nw, cams.half_width);
                    if dv.abs() > cams.reach_v {
                        continue;
                    }
                    let e = cams.profile(du, dv);
                    best[k][w] = best[k][w].max(height - e);
                    best_flat[k][w] = best_flat[k][w].max(-e);
                    any = true;
                }
            }
        }
    }
    if !any {
        return None;
    }
    // least squares z' = A + B u + C v over the cams (normal equations, 3 × 3)
    let mut ata = nalgebra::Matrix3::<f64>::zeros();
    let mut atb = Vector3::zeros();
    for k in 0..nl {
        for w in 0..nw {
            if !best[k][w].is_finite() {
                continue;
            }
            let row = Vector3::new(
                1.0,
                Cams::position(k, nl, cams.half_length),
                Cams::position(w, nw, cams.half_width),
            );
            ata += row * row.transpose();
            atb += row * (best[k][w] - best_flat[k][w]);
        }
    }
    let coefficients = ata.lu().solve(&atb)?;
    let (a, b, c) = (coefficients[0], coefficients[1], coefficients[2]);
    let normal = (n - ex * b - ey * c).normalize();
    let point = origin + n * a;
    let mu = road.mu(point.x, point.y).unwrap_or(reference.mu);
    Some(RoadPlane { point, normal, mu })
}
