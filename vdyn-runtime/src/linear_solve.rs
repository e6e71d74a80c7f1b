//! In-place dense LU factorisation with partial pivoting, for the Newton tangent `T` and the
//! initial `M q̈ = Q` (no allocation: the factors overwrite the matrix).

use nalgebra::{DMatrix, DVector};

/// Factorises `a` in place into `P a = L U` (unit lower `L` below the diagonal, `U` on and above
/// it); `pivots[k]` is the row swapped with row `k` at step `k`. Returns `Err(k)` when column `k`
/// has no usable pivot (|pivot| ≤ n ε max|a|): the matrix is singular to working precision.
pub fn lu_factor(a: &mut DMatrix<f64>, pivots: &mut [usize]) -> Result<(), usize> {
    let n = a.nrows();
    debug_assert_eq!(a.ncols(), n);
    debug_assert!(pivots.len() >= n);
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let threshold = scale * (n as f64) * f64::EPSILON;
    for k in 0..n {
        let mut p = k;
        let mut best = a[(k, k)].abs();
        for r in k + 1..n {
            let v = a[(r, k)].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best.is_nan() || best <= threshold {
            return Err(k);
        }
        pivots[k] = p;
        if p != k {
            a.swap_rows(k, p);
        }
        let pivot = a[(k, k)];
        for r in k + 1..n {
            let l = a[(r, k)] / pivot;
            a[(r, k)] = l;
            if l != 0.0 {
                for c in k + 1..n {
                    let u = a[(k, c)];
                    a[(r, c)] -= l * u;
                }
            }
        }
    }
    Ok(())
}

/// Solves `a x = b` in place (`b` becomes `x`) with the factors of [`lu_factor`].
pub fn lu_solve(a: &DMatrix<f64>, pivots: &[usize], b: &mut DVector<f64>) {
    lu_solve_slice(a, pivots, b.as_mut_slice());
}

/// [`lu_solve`] over a slice of `a.nrows()` numbers (the step driver's buffers).
pub fn lu_solve_slice(a: &DMatrix<f64>, pivots: &[usize], b: &mut [f64]) {
    let n = a.nrows();
    for (k, &p) in pivots.iter().enumerate().take(n) {
        b.swap(k, p);
    }
    for r in 0..n {
        let mut s = b[r];
        for c in 0..r {
            s -= a[(r, c)] * b[c];
        }
        b[r] = s;
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[(r, c)] * b[c];
        }
        b[r] = s / a[(r, r)];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0]);
        let x = DVector::from_column_slice(&[1.0, -2.0, 0.5]);
        let mut b = &a * &x;
        let mut f = a.clone();
        let mut piv = [0; 3];
        lu_factor(&mut f, &mut piv).expect("regular");
        lu_solve(&f, &piv, &mut b);
        assert!((b - x).amax() < 1e-14);
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        let mut piv = [0; 2];
        assert_eq!(lu_factor(&mut a, &mut piv), Err(1));
    }
}
