//! Structural sparsity patterns (DESIGN §4): which entries of an `nq × nq` matrix can be
//! non-zero for some state and some parameter values.

use vdyn_formulation::model::CoordinateId;

/// A boolean `n × n` pattern, row-major.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pattern {
    n: usize,
    entries: Vec<bool>,
}

impl Pattern {
    pub fn empty(n: usize) -> Pattern {
        Pattern {
            n,
            entries: vec![false; n * n],
        }
    }

    pub fn from_rows(rows: &[Vec<bool>]) -> Pattern {
        let n = rows.len();
        let mut p = Pattern::empty(n);
        for (i, row) in rows.iter().enumerate() {
            for (j, &v) in row.iter().enumerate().take(n) {
                p.entries[i * n + j] = v;
            }
        }
        p
    }

    pub fn size(&self) -> usize {
        self.n
    }

    pub fn get(&self, i: usize, j: usize) -> bool {
        self.entries[i * self.n + j]
    }

    pub fn set(&mut self, i: usize, j: usize) {
        self.entries[i * self.n + j] = true;
    }

    /// Marks every entry of `set × set` (an element coupling all its coordinates).
    pub fn add_block(&mut self, set: &[CoordinateId]) {
        for &i in set {
            for &j in set {
                self.set(i, j);
            }
        }
    }

    pub fn union(&self, other: &Pattern) -> Pattern {
        Pattern {
            n: self.n,
            entries: self
                .entries
                .iter()
                .zip(&other.entries)
                .map(|(a, b)| *a || *b)
                .collect(),
        }
    }

    /// The pattern with rows and columns reordered: entry `(p, q)` of the result is entry
    /// `(order[p], order[q])` of `self`.
    pub fn permuted(&self, order: &[usize]) -> Pattern {
        let mut p = Pattern::empty(self.n);
        for (a, &i) in order.iter().enumerate() {
            for (b, &j) in order.iter().enumerate() {
                if self.get(i, j) {
                    p.set(a, b);
                }
            }
        }
        p
    }

    /// Number of structural non-zeros.
    pub fn nnz(&self) -> usize {
        self.entries.iter().filter(|&&v| v).count()
    }

    /// Non-zeros on and below the diagonal.
    pub fn nnz_lower(&self) -> usize {
        (0..self.n)
            .map(|i| (0..=i).filter(|&j| self.get(i, j)).count())
            .sum()
    }

    pub fn is_symmetric(&self) -> bool {
        (0..self.n).all(|i| (0..self.n).all(|j| self.get(i, j) == self.get(j, i)))
    }

    pub fn rows(&self) -> Vec<Vec<bool>> {
        self.entries
            .chunks(self.n.max(1))
            .take(self.n)
            .map(<[bool]>::to_vec)
            .collect()
    }
}
