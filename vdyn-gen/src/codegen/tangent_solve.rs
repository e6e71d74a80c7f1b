//! The Newton correction's linear algebra (DESIGN §3–4): the tangent
//! `T = M + dt/2 C + dt²/4 K` (seed eq. 16) over its structural pattern, its `LDLᵀ`
//! factorisation in the static leaves-first elimination order (no pivoting: `T` is symmetric
//! positive definite for a well-posed model; a zero pivot shows as a non-finite solution), and
//! the forward, diagonal and backward solves. Traced like the rest, so only the structural
//! non-zeros of `L` (the symbolic fill of the analysis) are computed.

use std::collections::BTreeMap;

use super::lower::compact;
use super::plan::{Kernel, KernelKind, Load, MatrixName, Store};
use super::tracer::{trace, Sym};
use super::CodegenError;
use crate::analysis::Analysis;

/// `evaluate` is the kernel whose stores are the matrices' structural non-zeros. The loops
/// index `L`, `D` and `y` by elimination position, as the equations do.
#[allow(clippy::needless_range_loop)]
pub fn tangent_solve_kernel(
    analysis: &Analysis,
    evaluate: &Kernel,
) -> Result<Kernel, CodegenError> {
    let n = analysis.nq;
    let written: std::collections::BTreeSet<(MatrixName, usize, usize)> = evaluate
        .stores
        .iter()
        .filter_map(|(s, _)| match *s {
            Store::Mass(r, c) => Some((MatrixName::Mass, r, c)),
            Store::Stiffness(r, c) => Some((MatrixName::Stiffness, r, c)),
            Store::Damping(r, c) => Some((MatrixName::Damping, r, c)),
            _ => None,
        })
        .collect();
    let order = &analysis.elimination_order;
    let (instructions, (stores, factor)) = trace(|| {
        let dt = Sym::load(Load::TimeStep);
        let half_dt = dt * Sym::constant(0.5);
        let quarter_dt2 = dt * dt * Sym::constant(0.25);
        let entry = |matrix, r: usize, c: usize| {
            if written.contains(&(matrix, r, c)) {
                Sym::load(Load::Matrix {
                    matrix,
                    row: r,
                    column: c,
                })
            } else {
                Sym::zero()
            }
        };
        // A = P T Pᵀ: row i of A is coordinate order[i].
        let a = |i: usize, j: usize| {
            let (r, c) = (order[i], order[j]);
            let m = entry(MatrixName::Mass, r, c);
            let cc = entry(MatrixName::Damping, r, c);
            let k = entry(MatrixName::Stiffness, r, c);
            m + (half_dt * cc + quarter_dt2 * k)
        };
        let mut l: BTreeMap<(usize, usize), Sym> = BTreeMap::new();
        let mut d = vec![Sym::zero(); n];
        // One division per pivot; the columns of L and the diagonal solve multiply by it.
        let mut d_inv = vec![Sym::zero(); n];
        let lget = |l: &BTreeMap<(usize, usize), Sym>, i: usize, j: usize| {
            l.get(&(i, j)).copied().unwrap_or_else(Sym::zero)
        };
        for j in 0..n {
            let mut djj = a(j, j);
            for k in 0..j {
                let ljk = lget(&l, j, k);
                djj -= ljk * ljk * d[k];
            }
            d[j] = djj;
            d_inv[j] = Sym::one() / djj;
            for i in j + 1..n {
                let mut s = a(i, j);
                for k in 0..j {
                    s -= lget(&l, i, k) * lget(&l, j, k) * d[k];
                }
                let lij = s * d_inv[j];
                if !lij.is_zero() {
                    l.insert((i, j), lij);
                }
            }
        }
        // Solve P T Pᵀ (P x) = P b.
        let mut y: Vec<Sym> = (0..n)
            .map(|i| Sym::load(Load::RightHandSide(order[i])))
            .collect();
        for i in 0..n {
            for k in 0..i {
                let t = lget(&l, i, k) * y[k];
                y[i] -= t;
            }
        }
        for i in 0..n {
            y[i] *= d_inv[i];
        }
        for i in (0..n).rev() {
            for k in i + 1..n {
                let t = lget(&l, k, i) * y[k];
                y[i] -= t;
            }
        }
        let stores: Vec<(Store, Sym)> = (0..n).map(|i| (Store::Solution(order[i]), y[i])).collect();
        (stores, l.keys().copied().collect::<Vec<_>>())
    });
    for &(i, j) in &factor {
        if !analysis.factor.get(i, j) {
            return Err(CodegenError::Print(format!(
                "the traced factor has an entry ({i}, {j}) outside the symbolic fill"
            )));
        }
    }
    Ok(compact(
        "tangent_solve",
        KernelKind::TangentSolve,
        "Solves `(M + dt/2 C + dt²/4 K) x = b` by the static-pattern `LDLᵀ` (leaves-first \
         elimination order, no pivoting, fill known at generation time). `dt = 0` solves \
         `M x = b`.",
        instructions,
        stores,
    ))
}
