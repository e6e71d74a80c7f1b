//! 3-vectors, 3×3 and 6×6 matrices of traced scalars, with the products the formulation needs
//! (the same summation order as the reference solver's, so results agree to round-off).

use super::tracer::Sym;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V3(pub [Sym; 3]);

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct M3(pub [[Sym; 3]; 3]);

/// A body-coordinate vector `[ṡ; ω]` or force `[f; n]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V6(pub [Sym; 6]);

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct M6(pub [[Sym; 6]; 6]);

impl V3 {
    pub fn zeros() -> V3 {
        V3([Sym::zero(); 3])
    }

    pub fn constant(v: [f64; 3]) -> V3 {
        V3(v.map(Sym::constant))
    }

    pub fn add(&self, o: &V3) -> V3 {
        V3([0, 1, 2].map(|i| self.0[i] + o.0[i]))
    }

    pub fn sub(&self, o: &V3) -> V3 {
        V3([0, 1, 2].map(|i| self.0[i] - o.0[i]))
    }

    pub fn scale(&self, s: Sym) -> V3 {
        V3([0, 1, 2].map(|i| self.0[i] * s))
    }

    pub fn neg(&self) -> V3 {
        V3([0, 1, 2].map(|i| -self.0[i]))
    }

    pub fn dot(&self, o: &V3) -> Sym {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    pub fn cross(&self, o: &V3) -> V3 {
        let (a, b) = (self.0, o.0);
        V3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }

    /// `√(v·v)` (nalgebra's `norm`).
    pub fn norm(&self) -> Sym {
        self.dot(self).sqrt()
    }

    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|s| s.is_zero())
    }
}

impl M3 {
    pub fn identity() -> M3 {
        M3::constant([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    }

    pub fn zeros() -> M3 {
        M3([[Sym::zero(); 3]; 3])
    }

    pub fn constant(m: [[f64; 3]; 3]) -> M3 {
        M3(m.map(|r| r.map(Sym::constant)))
    }

    pub fn from_rows(r: [[Sym; 3]; 3]) -> M3 {
        M3(r)
    }

    pub fn mul(&self, o: &M3) -> M3 {
        let mut out = M3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                out.0[i][j] =
                    self.0[i][0] * o.0[0][j] + self.0[i][1] * o.0[1][j] + self.0[i][2] * o.0[2][j];
            }
        }
        out
    }

    pub fn mul_vec(&self, v: &V3) -> V3 {
        V3(
            [0, 1, 2]
                .map(|i| self.0[i][0] * v.0[0] + self.0[i][1] * v.0[1] + self.0[i][2] * v.0[2]),
        )
    }

    pub fn transpose(&self) -> M3 {
        M3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[j][i])))
    }

    pub fn add(&self, o: &M3) -> M3 {
        M3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[i][j] + o.0[i][j])))
    }

    pub fn sub(&self, o: &M3) -> M3 {
        M3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[i][j] - o.0[i][j])))
    }

    pub fn scale(&self, s: Sym) -> M3 {
        M3([0, 1, 2].map(|i| [0, 1, 2].map(|j| self.0[i][j] * s)))
    }

    pub fn neg(&self) -> M3 {
        M3([0, 1, 2].map(|i| [0, 1, 2].map(|j| -self.0[i][j])))
    }

    /// The skew matrix `ã` with `ã b = a × b`.
    pub fn skew(a: &V3) -> M3 {
        let z = Sym::zero();
        let [x, y, w] = a.0;
        M3([[z, -w, y], [w, z, -x], [-y, x, z]])
    }

    /// `A J Aᵀ` of a symmetric `J` (an inertia tensor into another frame): the upper
    /// triangle summed as the full product sums it, `Σ_k (A J)_ik A_jk`, and mirrored, so the
    /// result is exactly symmetric and its lower triangle costs nothing (the full product's
    /// lower triangle `Σ_k (A J)_jk A_ik` equals it to round-off only).
    pub fn congruence_symmetric(a: &M3, j: &M3) -> M3 {
        let aj = a.mul(j);
        let mut out = M3::zeros();
        for r in 0..3 {
            for c in r..3 {
                let v = aj.0[r][0] * a.0[c][0] + aj.0[r][1] * a.0[c][1] + aj.0[r][2] * a.0[c][2];
                out.0[r][c] = v;
                out.0[c][r] = v;
            }
        }
        out
    }

    pub fn column(&self, c: usize) -> V3 {
        V3([self.0[0][c], self.0[1][c], self.0[2][c]])
    }
}

impl V6 {
    pub fn zeros() -> V6 {
        V6([Sym::zero(); 6])
    }

    pub fn from_parts(top: &V3, bottom: &V3) -> V6 {
        V6([
            top.0[0],
            top.0[1],
            top.0[2],
            bottom.0[0],
            bottom.0[1],
            bottom.0[2],
        ])
    }

    pub fn top(&self) -> V3 {
        V3([self.0[0], self.0[1], self.0[2]])
    }

    pub fn bottom(&self) -> V3 {
        V3([self.0[3], self.0[4], self.0[5]])
    }

    pub fn add(&self, o: &V6) -> V6 {
        V6(std::array::from_fn(|i| self.0[i] + o.0[i]))
    }

    pub fn sub(&self, o: &V6) -> V6 {
        V6(std::array::from_fn(|i| self.0[i] - o.0[i]))
    }

    pub fn scale(&self, s: Sym) -> V6 {
        V6(std::array::from_fn(|i| self.0[i] * s))
    }

    pub fn dot(&self, o: &V6) -> Sym {
        let mut acc = Sym::zero();
        for i in 0..6 {
            acc = acc + self.0[i] * o.0[i];
        }
        acc
    }
}

impl M6 {
    /// `[a b; c d]` from 3×3 blocks.
    pub fn from_blocks(a: &M3, b: &M3, c: &M3, d: &M3) -> M6 {
        let mut m = [[Sym::zero(); 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = a.0[i][j];
                m[i][j + 3] = b.0[i][j];
                m[i + 3][j] = c.0[i][j];
                m[i + 3][j + 3] = d.0[i][j];
            }
        }
        M6(m)
    }

    pub fn add(&self, o: &M6) -> M6 {
        M6(std::array::from_fn(|i| {
            std::array::from_fn(|j| self.0[i][j] + o.0[i][j])
        }))
    }

    pub fn mul_vec(&self, v: &V6) -> V6 {
        V6(std::array::from_fn(|i| {
            let mut acc = Sym::zero();
            for k in 0..6 {
                acc = acc + self.0[i][k] * v.0[k];
            }
            acc
        }))
    }
}
