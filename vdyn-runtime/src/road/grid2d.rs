//! A 2-D table of heights on a rectilinear grid, interpolated bilinearly (any increasing
//! axes) or bicubically (uniform axes; Catmull-Rom, C¹, through the nodes; one row of nodes
//! linearly extrapolated beyond each border), with the exact gradient of the interpolant.

use super::config::GridInterpolation;

/// An increasing grid axis; uniform axes are located in O(1), others by bisection.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    values: Vec<f64>,
    uniform_step: Option<f64>,
}

impl Axis {
    /// `Err(index)` names the first value that is not finite or not above its predecessor.
    pub fn new(values: Vec<f64>) -> Result<Axis, usize> {
        if values.len() < 2 {
            return Err(values.len());
        }
        for (k, w) in values.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
                return Err(k + 1);
            }
        }
        let n = values.len();
        let step = (values[n - 1] - values[0]) / (n - 1) as f64;
        let uniform = values
            .iter()
            .enumerate()
            .all(|(k, v)| (v - (values[0] + k as f64 * step)).abs() <= 1.0e-9 * step.max(1.0e-300));
        Ok(Axis {
            uniform_step: uniform.then_some(step),
            values,
        })
    }

    pub fn uniform(first: f64, step: f64, len: usize) -> Result<Axis, usize> {
        Axis::new((0..len).map(|k| first + k as f64 * step).collect())
    }

    pub fn values(&self) -> &[f64] {
        &self.values
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    pub fn first(&self) -> f64 {
        self.values[0]
    }

    pub fn last(&self) -> f64 {
        self.values[self.values.len() - 1]
    }

    pub fn uniform_step(&self) -> Option<f64> {
        self.uniform_step
    }

    /// Cell index `i` (0 ≤ i ≤ len − 2) and fraction in `[0, 1]` of `t`; `None` outside the
    /// axis (a relative 1e-12 of the span tolerated at the ends).
    #[inline]
    pub fn locate(&self, t: f64) -> Option<(usize, f64)> {
        let n = self.values.len();
        let (first, last) = (self.values[0], self.values[n - 1]);
        let tol = 1.0e-12 * (last - first);
        if !(t >= first - tol && t <= last + tol) {
            return None;
        }
        let t = t.clamp(first, last);
        let i = match self.uniform_step {
            Some(step) => (((t - first) / step).floor() as usize).min(n - 2),
            None => self
                .values
                .partition_point(|&v| v <= t)
                .saturating_sub(1)
                .min(n - 2),
        };
        let width = self.values[i + 1] - self.values[i];
        Some((i, ((t - self.values[i]) / width).clamp(0.0, 1.0)))
    }

    fn width(&self, i: usize) -> f64 {
        self.values[i + 1] - self.values[i]
    }
}

/// Heights `z[i][j]` at `(x_i, y_j)`, stored row-major (`i·ny + j`).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid2 {
    x: Axis,
    y: Axis,
    z: Vec<f64>,
    interpolation: GridInterpolation,
}

impl Grid2 {
    /// `Err` says why the grid cannot be built (bicubic needs uniform axes; sizes must match).
    pub fn new(
        x: Axis,
        y: Axis,
        z: Vec<f64>,
        interpolation: GridInterpolation,
    ) -> Result<Grid2, String> {
        if z.len() != x.len() * y.len() {
            return Err(format!(
                "{} heights for a {} × {} grid",
                z.len(),
                x.len(),
                y.len()
            ));
        }
        if interpolation == GridInterpolation::Bicubic
            && (x.uniform_step.is_none() || y.uniform_step.is_none())
        {
            return Err("bicubic interpolation needs uniformly spaced grid axes".into());
        }
        Ok(Grid2 {
            x,
            y,
            z,
            interpolation,
        })
    }

    pub fn x(&self) -> &Axis {
        &self.x
    }

    pub fn y(&self) -> &Axis {
        &self.y
    }

    pub fn node(&self, i: usize, j: usize) -> f64 {
        self.z[i * self.y.len() + j]
    }

    pub fn values(&self) -> &[f64] {
        &self.z
    }

    /// `(z, [∂z/∂x, ∂z/∂y])`; `None` outside the grid or next to a NaN node.
    #[inline]
    pub fn evaluate(&self, x: f64, y: f64) -> Option<(f64, [f64; 2])> {
        let (i, s) = self.x.locate(x)?;
        let (j, t) = self.y.locate(y)?;
        let r = match self.interpolation {
            GridInterpolation::Bilinear => self.bilinear(i, s, j, t),
            GridInterpolation::Bicubic => self.bicubic(i, s, j, t),
        };
        (r.0.is_finite() && r.1[0].is_finite() && r.1[1].is_finite()).then_some(r)
    }

    fn bilinear(&self, i: usize, s: f64, j: usize, t: f64) -> (f64, [f64; 2]) {
        let z00 = self.node(i, j);
        let z10 = self.node(i + 1, j);
        let z01 = self.node(i, j + 1);
        let z11 = self.node(i + 1, j + 1);
        let z =
            z00 * (1.0 - s) * (1.0 - t) + z10 * s * (1.0 - t) + z01 * (1.0 - s) * t + z11 * s * t;
        let dzds = (z10 - z00) * (1.0 - t) + (z11 - z01) * t;
        let dzdt = (z01 - z00) * (1.0 - s) + (z11 - z10) * s;
        (z, [dzds / self.x.width(i), dzdt / self.y.width(j)])
    }

    /// Node value with one layer of linear extrapolation beyond each border.
    fn extended(&self, i: isize, j: isize) -> f64 {
        let (nx, ny) = (self.x.len() as isize, self.y.len() as isize);
        if i < 0 {
            return 2.0 * self.extended(0, j) - self.extended(1, j);
        }
        if i >= nx {
            return 2.0 * self.extended(nx - 1, j) - self.extended(nx - 2, j);
        }
        if j < 0 {
            return 2.0 * self.extended(i, 0) - self.extended(i, 1);
        }
        if j >= ny {
            return 2.0 * self.extended(i, ny - 1) - self.extended(i, ny - 2);
        }
        self.node(i as usize, j as usize)
    }

    fn bicubic(&self, i: usize, s: f64, j: usize, t: f64) -> (f64, [f64; 2]) {
        let (ws, dws) = catmull_rom(s);
        let (wt, dwt) = catmull_rom(t);
        let (mut z, mut zs, mut zt) = (0.0, 0.0, 0.0);
        for a in 0..4 {
            for b in 0..4 {
                let v = self.extended(i as isize + a as isize - 1, j as isize + b as isize - 1);
                z += ws[a] * wt[b] * v;
                zs += dws[a] * wt[b] * v;
                zt += ws[a] * dwt[b] * v;
            }
        }
        (z, [zs / self.x.width(i), zt / self.y.width(j)])
    }
}

/// Catmull-Rom weights of nodes −1, 0, 1, 2 at fraction `t` and their derivatives in `t`.
#[inline]
fn catmull_rom(t: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    (
        [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
        [
            0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
            0.5 * (9.0 * t2 - 10.0 * t),
            0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
            0.5 * (3.0 * t2 - 2.0 * t),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(interp: GridInterpolation, f: impl Fn(f64, f64) -> f64) -> Grid2 {
        let x = Axis::uniform(-1.0, 0.25, 9).unwrap();
        let y = Axis::uniform(0.0, 0.5, 5).unwrap();
        let mut z = Vec::new();
        for &xi in x.values() {
            for &yj in y.values() {
                z.push(f(xi, yj));
            }
        }
        Grid2::new(x, y, z, interp).unwrap()
    }

    #[test]
    fn both_interpolations_reproduce_linear_fields_and_nodes() {
        let f = |x: f64, y: f64| 0.3 + 0.2 * x - 0.7 * y;
        for interp in [GridInterpolation::Bilinear, GridInterpolation::Bicubic] {
            let g = grid(interp, f);
            for &(x, y) in &[
                (-1.0, 0.0),
                (-0.3, 0.7),
                (0.99, 1.99),
                (1.0, 2.0),
                (0.125, 1.25),
            ] {
                let (z, d) = g.evaluate(x, y).unwrap();
                assert!((z - f(x, y)).abs() < 1e-14, "{interp:?} {x} {y}");
                assert!((d[0] - 0.2).abs() < 1e-13 && (d[1] + 0.7).abs() < 1e-13);
            }
            assert!(g.evaluate(1.01, 0.0).is_none());
            assert!(g.evaluate(0.0, -0.01).is_none());
        }
        let g = grid(GridInterpolation::Bicubic, |x, y| (x * 3.0).sin() * y);
        assert!((g.evaluate(0.25, 1.5).unwrap().0 - (0.75f64).sin() * 1.5).abs() < 1e-15);
    }

    #[test]
    fn bicubic_gradient_matches_finite_differences_and_is_c1() {
        let g = grid(GridInterpolation::Bicubic, |x, y| {
            (2.0 * x).sin() * (1.0 + y * y)
        });
        let e = 1e-6;
        for &(x, y) in &[(-0.6, 0.3), (0.1, 1.1), (0.5, 1.0), (0.75, 0.5)] {
            let (_, d) = g.evaluate(x, y).unwrap();
            let fx =
                (g.evaluate(x + e, y).unwrap().0 - g.evaluate(x - e, y).unwrap().0) / (2.0 * e);
            let fy =
                (g.evaluate(x, y + e).unwrap().0 - g.evaluate(x, y - e).unwrap().0) / (2.0 * e);
            // Central differences straddle a jump of the second derivative at nodes: O(e).
            assert!(
                (d[0] - fx).abs() < 1e-5 && (d[1] - fy).abs() < 1e-5,
                "{x} {y}"
            );
        }
        // C¹: the gradient is continuous across the node lines x = 0.5 and y = 1.0.
        let (_, l) = g.evaluate(0.5 - 1e-10, 1.0 - 1e-10).unwrap();
        let (_, r) = g.evaluate(0.5 + 1e-10, 1.0 + 1e-10).unwrap();
        assert!((l[0] - r[0]).abs() < 1e-8 && (l[1] - r[1]).abs() < 1e-8);
        // Off the nodes the interpolant is smooth and the gradient matches to O(e²).
        let (_, d) = g.evaluate(0.1, 1.3).unwrap();
        let fx =
            (g.evaluate(0.1 + e, 1.3).unwrap().0 - g.evaluate(0.1 - e, 1.3).unwrap().0) / (2.0 * e);
        assert!((d[0] - fx).abs() < 1e-8);
    }

    #[test]
    fn non_uniform_axis_bisection() {
        let a = Axis::new(vec![-1.5, -1.25, -1.0, 0.0, 1.0, 1.25, 1.5]).unwrap();
        assert!(a.uniform_step().is_none());
        assert_eq!(a.locate(-1.5), Some((0, 0.0)));
        assert_eq!(a.locate(0.5), Some((3, 0.5)));
        assert_eq!(a.locate(1.5), Some((5, 1.0)));
        assert_eq!(a.locate(1.6), None);
        assert_eq!(Axis::new(vec![0.0, 1.0, 1.0]), Err(2));
    }
}
