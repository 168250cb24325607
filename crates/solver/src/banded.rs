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
        // Zeros written rather than allocated zeroed: the entries are read before they are
        // written (sums), and a zeroed allocation of fresh pages maps the shared zero page on the
        // first read and faults again on the first write.
        let mut rows = Vec::with_capacity(n * (2 * kl + ku + 1));
        rows.resize(n * (2 * kl + ku + 1), 0.0);
        Banded { n, kl, ku, rows, pivots: Vec::new() }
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

    /// Where entry `(i, j)` is stored: `row_offset(i) + j` in [`Banded::values_mut`] (for a
    /// caller that adds many entries of one row; the band is not checked).
    pub(crate) fn row_offset(&self, i: usize) -> usize {
        i * self.width() + self.kl - i
    }

    /// The storage of the entries (see [`Banded::row_offset`]).
    pub(crate) fn values_mut(&mut self) -> &mut [f64] {
        &mut self.rows
    }

    /// Factors the matrix in place (`P A = L U`).
    ///
    /// On x86_64 CPUs with AVX2 the same code runs compiled for it (four lanes where the
    /// portable build has two; no fused multiply-add, so the results are the same bit for bit).
    ///
    /// # Errors
    /// [`Singular`] when a pivot is zero or not finite.
    pub fn factor(&mut self) -> Result<(), Singular> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked on the line above).
            return unsafe { self.factor_avx2() };
        }
        self.factor_portable()
    }

    /// [`Banded::factor`] compiled for AVX2.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn factor_avx2(&mut self) -> Result<(), Singular> {
        self.factor_portable()
    }

    /// [`Banded::factor`] for any CPU (inlined into the AVX2 build).
    #[inline(always)]
    fn factor_portable(&mut self) -> Result<(), Singular> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let w = self.width();
        let mut pivots = Vec::with_capacity(n);
        let rows = &mut self.rows[..];
        // The steps whose rows and columns all lie inside the matrix, at the bandwidths of the
        // quartic spline's systems, with the loop bounds known to the compiler (the same
        // operations as the general step).
        let fixed = if (kl, ku) == (8, 8) { n.saturating_sub(kl + ku) } else { 0 };
        for k in 0..n {
            let p = if k < fixed { step_8_8(rows, k)? } else { step(rows, k, n, kl, ku, w)? };
            pivots.push(p);
        }
        self.pivots = pivots;
        Ok(())
    }

    /// Solves `A x = b` in place for `D` right-hand sides at once, after [`Banded::factor`]
    /// (compiled for AVX2 where the CPU has it, as [`Banded::factor`]: the same results).
    ///
    /// # Panics
    /// If the matrix is not factored or `b` has not `n` rows.
    pub fn solve<const D: usize>(&self, b: &mut [[f64; D]]) {
        assert!(self.pivots.len() == self.n && b.len() == self.n, "solve needs a factored matrix and n rows");
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked on the line above).
            return unsafe { self.solve_avx2(b) };
        }
        self.solve_portable(b)
    }

    /// [`Banded::solve`] compiled for AVX2.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn solve_avx2<const D: usize>(&self, b: &mut [[f64; D]]) {
        self.solve_portable(b)
    }

    /// [`Banded::solve`] for any CPU (inlined into the AVX2 build); the sizes checked there.
    #[inline(always)]
    fn solve_portable<const D: usize>(&self, b: &mut [[f64; D]]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let w = self.width();
        let rows = &self.rows[..];
        // As in `factor`: at kl = ku = 8, the steps away from the last rows with fixed bounds.
        let fixed = (kl, ku) == (8, 8);
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
            }
            let last = (k + kl).min(n - 1);
            let (head, tail) = b.split_at_mut(k + 1);
            let bk = head[k];
            // Column k of L: entry (i, k) at i (w - 1) + k + kl.
            let column = |i: usize| rows[i * (w - 1) + k + kl];
            if fixed && let Some(Ok(below)) = tail.get_mut(..8).map(<&mut [[f64; D]; 8]>::try_from) {
                for (i, bi) in below.iter_mut().enumerate() {
                    let m = column(k + 1 + i);
                    for d in 0..D {
                        bi[d] -= m * bk[d];
                    }
                }
                continue;
            }
            for (i, bi) in (k + 1..=last).zip(tail.iter_mut()) {
                let m = column(i);
                for d in 0..D {
                    bi[d] -= m * bk[d];
                }
            }
        }
        for k in (0..n).rev() {
            let last = (k + ku + kl).min(n - 1);
            let start = k * w + kl;
            let row = &rows[start + 1..start + 1 + (last - k)];
            let (head, tail) = b.split_at_mut(k + 1);
            let mut s = head[k];
            if fixed
                && let (Ok(row), Some(Ok(after))) =
                    (<&[f64; 16]>::try_from(row), tail.get(..16).map(<&[[f64; D]; 16]>::try_from))
            {
                for (a, bj) in row.iter().zip(after) {
                    for d in 0..D {
                        s[d] -= a * bj[d];
                    }
                }
            } else {
                for (a, bj) in row.iter().zip(tail.iter()) {
                    for d in 0..D {
                        s[d] -= a * bj[d];
                    }
                }
            }
            let inv = 1.0 / rows[start];
            head[k] = s.map(|v| v * inv);
        }
    }
}

/// Step `k` of [`Banded::factor`] on the storage `rows` of a matrix of order `n` (width `w`):
/// the pivot row chosen.
#[inline(always)]
fn step(rows: &mut [f64], k: usize, n: usize, kl: usize, ku: usize, w: usize) -> Result<usize, Singular> {
    // Entry (i, j) is at i w + j + kl - i: column k of row i at i (w - 1) + k + kl.
    let last_row = (k + kl).min(n - 1);
    let last_col = (k + ku + kl).min(n - 1);
    let mut p = k;
    let mut best = rows[k * w + kl].abs();
    for i in k + 1..=last_row {
        let v = rows[i * (w - 1) + k + kl].abs();
        if v > best {
            best = v;
            p = i;
        }
    }
    if best == 0.0 || !best.is_finite() {
        return Err(Singular { row: k });
    }
    if p != k {
        // Columns k ..= last_col of rows k and p (p > k: row k lies before row p).
        let len = last_col - k + 1;
        let (head, tail) = rows.split_at_mut(p * w);
        let a = k * w + kl;
        let b = k + kl - p;
        head[a..a + len].swap_with_slice(&mut tail[b..b + len]);
    }
    // The multipliers as products with the pivot's reciprocal (one division per step).
    let inv = 1.0 / rows[k * w + kl];
    // Columns k + 1 ..= last_col are contiguous in every row's storage.
    let len = last_col - k;
    let (head, tail) = rows.split_at_mut((k + 1) * w);
    let src = &head[k * w + kl + 1..k * w + kl + 1 + len];
    for i in k + 1..=last_row {
        // Column k of row i, relative to the start of row k + 1.
        let ik = (i - k - 1) * w + k + kl - i;
        let m = tail[ik] * inv;
        tail[ik] = m;
        if m != 0.0 {
            subtract_multiple(&mut tail[ik + 1..ik + 1 + len], src, m);
        }
    }
    Ok(p)
}

/// [`step`] with `kl = ku = 8` where rows `k ..= k + 8` and columns `k ..= k + 16` lie inside
/// the matrix.
#[inline(always)]
fn step_8_8(rows: &mut [f64], k: usize) -> Result<usize, Singular> {
    const KL: usize = 8;
    const KU: usize = 8;
    const W: usize = 2 * KL + KU + 1;
    const LEN: usize = KL + KU;
    let mut p = k;
    let mut best = rows[k * W + KL].abs();
    for i in k + 1..=k + KL {
        let v = rows[i * (W - 1) + k + KL].abs();
        if v > best {
            best = v;
            p = i;
        }
    }
    if best == 0.0 || !best.is_finite() {
        return Err(Singular { row: k });
    }
    if p != k {
        let (head, tail) = rows.split_at_mut(p * W);
        let a = k * W + KL;
        let b = k + KL - p;
        head[a..a + LEN + 1].swap_with_slice(&mut tail[b..b + LEN + 1]);
    }
    let (head, tail) = rows.split_at_mut((k + 1) * W);
    let inv = 1.0 / head[k * W + KL];
    let Ok(src) = <&[f64; LEN]>::try_from(&head[k * W + KL + 1..k * W + KL + 1 + LEN]) else {
        return Err(Singular { row: k });
    };
    let Some(below) = tail.get_mut(..KL * W) else { return Err(Singular { row: k }) };
    for i in 1..=KL {
        // Column k of row k + i, relative to the start of row k + 1.
        let ik = (i - 1) * W + KL - i;
        let m = below[ik] * inv;
        below[ik] = m;
        if m != 0.0
            && let Ok(dst) = <&mut [f64; LEN]>::try_from(&mut below[ik + 1..ik + 1 + LEN])
        {
            for j in 0..LEN {
                dst[j] -= m * src[j];
            }
        }
    }
    Ok(p)
}

/// `dst -= m src` (equal lengths), unrolled at the width of the quartic spline's systems
/// (`kl + ku = 16`: [`crate::quartic_spline`], [`crate::near_planar`]), where the row being
/// eliminated stays in registers across the rows below it.
#[inline(always)]
fn subtract_multiple(dst: &mut [f64], src: &[f64], m: f64) {
    const W: usize = 16;
    if let (Ok(d), Ok(s)) = (<&mut [f64; W]>::try_from(&mut *dst), <&[f64; W]>::try_from(src)) {
        for j in 0..W {
            d[j] -= m * s[j];
        }
        return;
    }
    for (d, s) in dst.iter_mut().zip(src) {
        *d -= m * s;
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
