//! Natural cubic splines on a uniform grid, and their tensor product on a regular 2-D grid,
//! converted to per-cell power-basis coefficients so that evaluation is O(1).
//!
//! Everything here works in grid-index units: on cell `i` the local coordinate is
//! `u = (x - x_i) / h ∈ [0, 1]`, and `m_i` is the second derivative with respect to `u`
//! (`h² f''(x_i)`). The caller rescales derivatives by `1/h`.
//!
//! On one cell the natural spline is (de Boor, *A Practical Guide to Splines*, ch. IV)
//! `s(u) = (1-u) y_i + u y_{i+1} + C(u) m_i + D(u) m_{i+1}` with
//! `C(u) = ((1-u)³ - (1-u))/6` and `D(u) = (u³ - u)/6`. The tensor-product (bicubic) spline
//! applies the same 1-D operator along each axis, so on a cell its 16 coefficients come from the
//! corner values `f`, the axis-wise second derivatives `m₁ = ∂²f/∂u₁²`, `m₂ = ∂²f/∂u₂²` and the
//! cross term `m₁₂ = ∂⁴f/∂u₁²∂u₂²` (the spline along axis 2 of `m₁`).

/// Power-basis coefficients (in `u`, lowest power first) of the four cardinal functions of a
/// cell: `1-u`, `u`, `C(u)`, `D(u)` (see the module comment).
const CARDINAL: [[f64; 4]; 4] = [
    [1.0, -1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, -1.0 / 3.0, 0.5, -1.0 / 6.0],
    [0.0, -1.0 / 6.0, 0.0, 1.0 / 6.0],
];

/// A second difference `y_{i+1} - 2 y_i + y_{i-1}` no larger than this many ulps of
/// `|y_{i+1}| + 2 |y_i| + |y_{i-1}|` is the data's own round-off (a linear function tabulated in
/// floating point), not curvature, and is taken as zero. Without this floor a linear table has
/// curvature of order `ε |y| / h²` (2.6e-12 for |y| ≈ 0.5, h = 0.01); with it, linear data give
/// exactly zero second derivatives, while any real curvature changes by less than `4 ε |y|`.
const ROUND_OFF_ULPS: f64 = 4.0;

/// Second derivatives (w.r.t. the grid index) of the natural cubic spline through `y`, written
/// into `m` (`m.len() == y.len() >= 2`): `m_0 = m_{n-1} = 0` and, for the interior,
/// `m_{i-1} + 4 m_i + m_{i+1} = 6 (y_{i+1} - 2 y_i + y_{i-1})`, solved by the Thomas algorithm
/// (the system is strictly diagonally dominant, so no pivoting is needed).
pub(super) fn natural_second_derivatives(y: &[f64], m: &mut [f64]) {
    let n = y.len();
    debug_assert_eq!(m.len(), n);
    m.iter_mut().for_each(|v| *v = 0.0);
    if n < 3 {
        return;
    }
    // Forward elimination over the interior unknowns 1..n-1; `m` holds the modified
    // right-hand side, `upper` the modified super-diagonal.
    let mut upper = vec![0.0; n];
    let mut previous_upper = 0.0;
    let mut previous_rhs = 0.0;
    for i in 1..n - 1 {
        let second_difference = y[i + 1] - 2.0 * y[i] + y[i - 1];
        let round_off =
            ROUND_OFF_ULPS * f64::EPSILON * (y[i + 1].abs() + 2.0 * y[i].abs() + y[i - 1].abs());
        let rhs = if second_difference.abs() <= round_off {
            0.0
        } else {
            6.0 * second_difference
        };
        let pivot = 4.0 - previous_upper;
        upper[i] = 1.0 / pivot;
        m[i] = (rhs - previous_rhs) / pivot;
        previous_upper = upper[i];
        previous_rhs = m[i];
    }
    // Back substitution.
    for i in (1..n - 2).rev() {
        m[i] -= upper[i] * m[i + 1];
    }
}

/// The 4 power-basis coefficients (of `u^p`) of every cell of the 1-D natural spline through
/// `y` (`y.len() >= 2`), as `[cell][4]`.
pub(super) fn cells_1d(y: &[f64]) -> Vec<[f64; 4]> {
    let mut m = vec![0.0; y.len()];
    natural_second_derivatives(y, &mut m);
    (0..y.len() - 1)
        .map(|i| {
            let nodal = [y[i], y[i + 1], m[i], m[i + 1]];
            let mut c = [0.0; 4];
            for (a, weight) in nodal.iter().enumerate() {
                for (p, cp) in c.iter_mut().enumerate() {
                    *cp += CARDINAL[a][p] * weight;
                }
            }
            c
        })
        .collect()
}

/// The 16 power-basis coefficients `c[4 p + q]` (of `u₁^p u₂^q`) of every cell of the bicubic
/// natural spline through `f` (row-major `n1 × n2`, axis 2 fastest), as `[cell][16]` with
/// cells row-major too.
pub(super) fn cells_2d(f: &[f64], n1: usize, n2: usize) -> Vec<[f64; 16]> {
    debug_assert_eq!(f.len(), n1 * n2);
    let at = |i: usize, j: usize| i * n2 + j;
    // m1: along axis 1 for every column j.
    let mut m1 = vec![0.0; n1 * n2];
    let mut column = vec![0.0; n1];
    let mut column_m = vec![0.0; n1];
    for j in 0..n2 {
        for i in 0..n1 {
            column[i] = f[at(i, j)];
        }
        natural_second_derivatives(&column, &mut column_m);
        for i in 0..n1 {
            m1[at(i, j)] = column_m[i];
        }
    }
    // m2: along axis 2 for every row i; m12: along axis 2 of m1.
    let mut m2 = vec![0.0; n1 * n2];
    let mut m12 = vec![0.0; n1 * n2];
    for i in 0..n1 {
        let row = at(i, 0)..at(i, 0) + n2;
        natural_second_derivatives(&f[row.clone()], &mut m2[row.clone()]);
        natural_second_derivatives(&m1[row.clone()], &mut m12[row]);
    }
    let mut cells = Vec::with_capacity((n1 - 1) * (n2 - 1));
    for i in 0..n1 - 1 {
        for j in 0..n2 - 1 {
            // nodal[a][b]: a, b ∈ {value at node 0, value at node 1, m at node 0, m at node 1}
            // along axis 1 and axis 2 respectively.
            let mut nodal = [[0.0; 4]; 4];
            for (a, nodal_a) in nodal.iter_mut().enumerate() {
                for (b, entry) in nodal_a.iter_mut().enumerate() {
                    let k = at(i + a % 2, j + b % 2);
                    *entry = match (a < 2, b < 2) {
                        (true, true) => f[k],
                        (true, false) => m2[k],
                        (false, true) => m1[k],
                        (false, false) => m12[k],
                    };
                }
            }
            let mut c = [0.0; 16];
            for (a, nodal_a) in nodal.iter().enumerate() {
                for (b, weight) in nodal_a.iter().enumerate() {
                    for p in 0..4 {
                        for q in 0..4 {
                            c[4 * p + q] += CARDINAL[a][p] * CARDINAL[b][q] * weight;
                        }
                    }
                }
            }
            cells.push(c);
        }
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn natural_spline_second_derivatives_solve_the_tridiagonal_system() {
        let y = [0.3, -1.2, 2.5, 0.7, 4.1, -0.4];
        let mut m = [0.0; 6];
        natural_second_derivatives(&y, &mut m);
        assert_eq!(m[0], 0.0);
        assert_eq!(m[5], 0.0);
        for i in 1..5 {
            let lhs = m[i - 1] + 4.0 * m[i] + m[i + 1];
            let second_difference = y[i + 1] - 2.0 * y[i] + y[i - 1];
            let round_off = ROUND_OFF_ULPS
                * f64::EPSILON
                * (y[i + 1].abs() + 2.0 * y[i].abs() + y[i - 1].abs());
            let rhs = if second_difference.abs() <= round_off {
                0.0
            } else {
                6.0 * second_difference
            };
            assert!((lhs - rhs).abs() < 1e-13, "row {i}: {lhs} vs {rhs}");
        }
    }

    #[test]
    fn cell_polynomials_interpolate_and_join_with_continuous_slope_and_curvature() {
        let y = [0.3, -1.2, 2.5, 0.7, 4.1];
        let cells = cells_1d(&y);
        let value = |c: &[f64; 4], u: f64| c[0] + u * (c[1] + u * (c[2] + u * c[3]));
        let slope = |c: &[f64; 4], u: f64| c[1] + u * (2.0 * c[2] + 3.0 * u * c[3]);
        let curvature = |c: &[f64; 4], u: f64| 2.0 * c[2] + 6.0 * u * c[3];
        for (i, c) in cells.iter().enumerate() {
            assert!((value(c, 0.0) - y[i]).abs() < 1e-14);
            assert!((value(c, 1.0) - y[i + 1]).abs() < 1e-14);
        }
        for w in cells.windows(2) {
            assert!((slope(&w[0], 1.0) - slope(&w[1], 0.0)).abs() < 1e-13);
            assert!((curvature(&w[0], 1.0) - curvature(&w[1], 0.0)).abs() < 1e-13);
        }
        assert_eq!(curvature(&cells[0], 0.0), 0.0);
        assert!(curvature(&cells[3], 1.0).abs() < 1e-13);
    }
}
