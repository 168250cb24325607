//! Gaussian elimination with partial pivoting for banded matrices (LAPACK's `gbtrf`/`gbtrs`
//! scheme, unblocked): the linear algebra of [`crate::quartic_spline`], whose systems have a
//! few tens of nonzero entries per row and up to tens of thousands of rows.

/// A square matrix with `kl` sub- and `ku` superdiagonals, stored by rows with room for the
/// `kl` extra superdiagonals that row interchanges create, factored in place.
#[derive(Clone, Debug)]
pub struct Banded {
    n: usize,
    kl: usize,
    ku: usize,
    /// Row `i` holds columns `i - kl ..= i + ku + kl` at offsets `0 ..= 2 kl + ku`.
    rows: Vec<f64>,
    pivots: Vec<usize>,
}

/// Why a banded system cannot be solved.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the banded system is singular at row {row}")]
pub struct Singular {
    /// The elimination step whose pivot vanished (or is not finite).
    pub row: usize,
}

impl Banded {
    /// The zero matrix of order `n`.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        Banded { n, kl, ku, rows: vec![0.0; n * (2 * kl + ku + 1)], pivots: Vec::new() }
    }

    fn width(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    fn index(&self, i: usize, j: usize) -> usize {
        debug_assert!(j + self.kl >= i && j <= i + self.ku + self.kl);
        i * self.width() + (j + self.kl - i)
    }

    /// Adds `v` to entry `(i, j)`.
    ///
    /// # Panics
    /// If `(i, j)` is outside the band (`j < i - kl` or `j > i + ku`) or the matrix.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        assert!(i < self.n && j < self.n && j + self.kl >= i && j <= i + self.ku, "entry ({i}, {j}) outside the band");
        let k = self.index(i, j);
        self.rows[k] += v;
    }

    /// Factors the matrix in place (`P A = L U`).
    ///
    /// # Errors
    /// [`Singular`] when a pivot is zero or not finite.
    pub fn factor(&mut self) -> Result<(), Singular> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        self.pivots = Vec::with_capacity(n);
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let last_col = (k + ku + kl).min(n - 1);
            let mut p = k;
            let mut best = self.rows[self.index(k, k)].abs();
            for i in k + 1..=last_row {
                let v = self.rows[self.index(i, k)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return Err(Singular { row: k });
            }
            if p != k {
                for j in k..=last_col {
                    let (a, b) = (self.index(k, j), self.index(p, j));
                    self.rows.swap(a, b);
                }
            }
            self.pivots.push(p);
            let pivot = self.rows[self.index(k, k)];
            let w = self.width();
            // Columns k + 1 ..= last_col are contiguous in every row's storage.
            let len = last_col - k;
            let start_k = self.index(k, k) + 1;
            for i in k + 1..=last_row {
                let ik = self.index(i, k);
                let m = self.rows[ik] / pivot;
                self.rows[ik] = m;
                if m != 0.0 {
                    let start_i = ik + 1;
                    // Row k lies before row i in the storage.
                    let (head, tail) = self.rows.split_at_mut(i * w);
                    let src = &head[start_k..start_k + len];
                    let dst = &mut tail[start_i - i * w..start_i - i * w + len];
                    for (d, s) in dst.iter_mut().zip(src) {
                        *d -= m * s;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves `A x = b` in place for `D` right-hand sides at once, after [`Banded::factor`].
    ///
    /// # Panics
    /// If the matrix is not factored or `b` has not `n` rows.
    pub fn solve<const D: usize>(&self, b: &mut [[f64; D]]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        assert!(self.pivots.len() == n && b.len() == n, "solve needs a factored matrix and n rows");
        for k in 0..n {
            b.swap(k, self.pivots[k]);
            let bk = b[k];
            for i in k + 1..=(k + kl).min(n - 1) {
                let m = self.rows[self.index(i, k)];
                for d in 0..D {
                    b[i][d] -= m * bk[d];
                }
            }
        }
        for k in (0..n).rev() {
            let mut s = b[k];
            let last = (k + ku + kl).min(n - 1);
            let start = self.index(k, k);
            let row = &self.rows[start + 1..start + 1 + (last - k)];
            for (a, bj) in row.iter().zip(&b[k + 1..=last]) {
                for d in 0..D {
                    s[d] -= a * bj[d];
                }
            }
            let pivot = self.rows[start];
            b[k] = s.map(|v| v / pivot);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random banded matrix (with a zero diagonal, so that pivoting is needed) against a dense
    /// product.
    #[test]
    fn solves_a_banded_system_that_needs_pivoting() {
        let (n, kl, ku) = (40, 3, 5);
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut dense = vec![vec![0.0; n]; n];
        let mut m = Banded::zeros(n, kl, ku);
        for (i, row) in dense.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                if j + kl >= i && j <= i + ku && i != j {
                    *e = rnd();
                    m.add(i, j, *e);
                }
            }
        }
        let x: Vec<[f64; 2]> = (0..n).map(|i| [i as f64, 1.0 - i as f64 * 0.5]).collect();
        let mut b: Vec<[f64; 2]> =
            (0..n).map(|i| core::array::from_fn(|d| (0..n).map(|j| dense[i][j] * x[j][d]).sum())).collect();
        m.factor().unwrap();
        m.solve(&mut b);
        for (got, want) in b.iter().zip(&x) {
            for d in 0..2 {
                assert!((got[d] - want[d]).abs() < 1e-9, "{got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut m = Banded::zeros(3, 1, 1);
        m.add(0, 0, 1.0);
        m.add(1, 0, 1.0);
        assert_eq!(m.factor(), Err(Singular { row: 1 }));
    }
}
