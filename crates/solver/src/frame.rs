//! The local frame `(Q_{l-1}, Q_l, U_{l-1}, U_l)` of assumption (6) and coordinates in it.
//!
//! Equations (7), (8) and (29) of the paper express quaternions in the basis formed by the two
//! orientations and the two velocity quaternions of a segment. This module inverts that 4x4
//! matrix by Gaussian elimination with partial pivoting and returns coordinates together with a
//! componentwise bound on their error.
//!
//! # Error bound
//! Each column of the computed inverse `X` of `M` is the exact inverse of `M + dM` with
//! `|dM| <= gamma_3n P^T |L| |U|` for the computed factors `P M = L U` (Higham, *Accuracy and
//! Stability of Numerical Algorithms*, 2nd ed., Theorems 9.3 and 14.5), so to first order
//! `|X - M^-1| <= c u |X| G |X|` with `G = P^T |L| |U|`, and a coordinate vector `x = X b`
//! carries an error of at most `c u (|X| G |X| |b|)_i + gamma_4 (|X| |b|)_i` in component `i`.
//! `G` and not `|M|`: where `M` has zeros, `|L| |U|` in general has not, and the zeros of `M` do
//! not protect the corresponding entries of `X` from rounding. We take `c = 32` (`3n` for the factorisation and `n` for the substitutions,
//! doubled). The bound is first order: its purpose is to decide whether `f64` is precise enough,
//! and the decision is made with a safety margin of two orders of magnitude on top
//! (see [`crate::segment`]). The bound is invariant under a scaling of the columns, so the different
//! magnitudes of orientations and velocities do not distort it.

use crate::real::{Real, gamma};

/// The inverse of the frame matrix and what is needed to bound errors of coordinates in it.
#[derive(Clone, Copy, Debug)]
pub struct Frame<T> {
    /// `M` split into halves of 26 bits (Veltkamp), for exact products in the residual.
    m_split: [[(f64, f64); 4]; 4],
    inv: [[T; 4]; 4],
    abs_inv: [[f64; 4]; 4],
    abs_lu: [[f64; 4]; 4],
    /// Skeel's condition number `|| |M^-1| |M| ||_inf`: 1 for an orthonormal frame, growing as the
    /// four quaternions approach linear dependence.
    pub condition: f64,
}

/// Why a frame cannot be inverted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Singular {
    /// The Skeel condition number (infinite when a pivot vanished exactly).
    pub condition: f64,
}

impl<T: Real> Frame<T> {
    /// Inverts the matrix whose columns are `cols` (each a quaternion, scalar first).
    ///
    /// # Errors
    /// [`Singular`] when a pivot vanishes exactly, the inverse is not finite, or the condition
    /// number exceeds `1 / (16 u)` for the working precision (the coordinates would carry no
    /// correct digit).
    pub fn new(cols: [[T; 4]; 4]) -> Result<Self, Singular> {
        Self::new_inline(cols)
    }

    /// [`Frame::new`], inlined (into callers compiled for other CPU features: the same operations).
    ///
    /// # Errors
    /// As [`Frame::new`].
    #[inline(always)]
    pub(crate) fn new_inline(cols: [[T; 4]; 4]) -> Result<Self, Singular> {
        let zero = T::from_f64(0.0);
        let one = T::from_f64(1.0);
        // a[r][c]: row r, column c of M; e is the identity, turned into M^-1.
        let mut a = [[zero; 4]; 4];
        let mut abs_m = [[0.0; 4]; 4];
        let mut m = [[0.0; 4]; 4];
        for c in 0..4 {
            for r in 0..4 {
                a[r][c] = cols[c][r];
                m[r][c] = cols[c][r].to_f64();
                abs_m[r][c] = m[r][c].abs();
            }
        }
        let mut e = [[zero; 4]; 4];
        for (i, row) in e.iter_mut().enumerate() {
            row[i] = one;
        }
        // perm[i]: the row of M that is row i of P M; lmul[r][k]: the multipliers of L.
        let mut perm = [0, 1, 2, 3];
        let mut lmul = [[0.0f64; 4]; 4];
        for k in 0..4 {
            let mut p = k;
            for r in k + 1..4 {
                if a[r][k].abs() > a[p][k].abs() {
                    p = r;
                }
            }
            if a[p][k].to_f64() == 0.0 {
                return Err(Singular { condition: f64::INFINITY });
            }
            a.swap(k, p);
            e.swap(k, p);
            perm.swap(k, p);
            lmul.swap(k, p);
            let piv = a[k][k];
            for r in k + 1..4 {
                let f = a[r][k] / piv;
                lmul[r][k] = f.to_f64().abs();
                for c in k..4 {
                    let t = a[k][c];
                    a[r][c] -= f * t;
                }
                for c in 0..4 {
                    let t = e[k][c];
                    e[r][c] -= f * t;
                }
            }
        }
        // Back substitution for all four right-hand sides at once.
        let mut inv = [[zero; 4]; 4];
        for c in 0..4 {
            for r in (0..4).rev() {
                let mut s = e[r][c];
                for j in r + 1..4 {
                    s -= a[r][j] * inv[j][c];
                }
                inv[r][c] = s / a[r][r];
            }
        }
        let mut abs_inv = [[0.0; 4]; 4];
        let mut finite = true;
        for r in 0..4 {
            for c in 0..4 {
                abs_inv[r][c] = inv[r][c].to_f64().abs();
                finite &= abs_inv[r][c].is_finite();
            }
        }
        // G = P^T |L| |U|, with the unit diagonal of L.
        let mut abs_lu = [[0.0; 4]; 4];
        for i in 0..4 {
            for c in 0..4 {
                let mut s = 0.0;
                for k in 0..=i.min(c) {
                    let l = if k == i { 1.0 } else { lmul[i][k] };
                    s += l * a[k][c].to_f64().abs();
                }
                abs_lu[perm[i]][c] = s;
            }
        }
        // || |X| |M| ||_inf = || |X| (|M| e) ||_inf: the row sums of |M| first.
        let row_sums: [f64; 4] = abs_m.map(|r| r.iter().sum());
        let mut condition: f64 = 0.0;
        for row in &abs_inv {
            condition = condition.max((0..4).map(|k| row[k] * row_sums[k]).sum());
        }
        if !finite || !condition.is_finite() {
            return Err(Singular { condition: f64::INFINITY });
        }
        if condition * 16.0 * T::UNIT_ROUNDOFF >= 1.0 {
            return Err(Singular { condition });
        }
        let m_split = m.map(|r| r.map(crate::ddouble::split));
        Ok(Self { m_split, inv, abs_inv, abs_lu, condition })
    }

    /// Coordinates `x` with `M x = b`, and a bound on the absolute error of each coordinate.
    ///
    /// In `f64` the coordinates are improved by one step of iterative refinement whose residual
    /// `b - M x` is computed in twice the working precision (Dot2 of Ogita, Rump and Oishi,
    /// *Accurate sum and dot product*, SIAM J. Sci. Comput. 26 (2005)); the error bound is then
    /// that of the refined coordinates: the rounding of the result, plus `gamma_12 |X| G |X| |r|`
    /// for the correction, plus the residual's own error. It replaces the a-priori bound when
    /// smaller. (For double-double the a-priori bound is already far below what is needed.)
    pub fn coords(&self, b: &[T; 4]) -> ([T; 4], [f64; 4]) {
        let [out] = self.coords_many(&[*b]);
        out
    }

    /// [`Frame::coords`] of each of `bs`: the same values and bounds to the bit, computed in one
    /// pass (in `f64`, one dispatch to the fused multiply-add code for all of them).
    pub fn coords_many<const K: usize>(&self, bs: &[[T; 4]; K]) -> [([T; 4], [f64; 4]); K] {
        if T::UNIT_ROUNDOFF < 1e-20 {
            return bs.map(|b| self.apply(&b));
        }
        // T is f64 here (the only working precision this coarse): the conversions are the identity.
        let f = F64View {
            inv: self.inv.map(|r| r.map(|v| v.to_f64())),
            m_split: &self.m_split,
            abs_inv: &self.abs_inv,
            abs_lu: &self.abs_lu,
        };
        let b64 = bs.map(|b| b.map(|v| v.to_f64()));
        let out = if has_fma() {
            // SAFETY: the CPU supports FMA (checked at run time by `has_fma`).
            #[allow(unsafe_code)]
            unsafe {
                coords_fma(&f, &b64)
            }
        } else {
            coords_dekker(&f, &b64)
        };
        out.map(|(x, e)| (x.map(T::from_f64), e))
    }

    /// `X b` with the a-priori bound of the module documentation.
    fn apply(&self, b: &[T; 4]) -> ([T; 4], [f64; 4]) {
        let zero = T::from_f64(0.0);
        let mut x = [zero; 4];
        let babs = b.map(|v| v.to_f64().abs());
        let mut w = [0.0; 4];
        for r in 0..4 {
            let mut s = zero;
            let mut sw = 0.0;
            for c in 0..4 {
                s += self.inv[r][c] * b[c];
                sw += self.abs_inv[r][c] * babs[c];
            }
            x[r] = s;
            w[r] = sw;
        }
        let mut z = [0.0; 4];
        for (r, zr) in z.iter_mut().enumerate() {
            *zr = (0..4).map(|c| self.abs_lu[r][c] * w[c]).sum();
        }
        let mut err = [0.0; 4];
        let g = gamma::<T>(4);
        let g12 = gamma::<T>(12);
        for r in 0..4 {
            let xz: f64 = (0..4).map(|c| self.abs_inv[r][c] * z[c]).sum();
            err[r] = g12 * xz + g * w[r];
        }
        (x, err)
    }
}

/// The parts of an `f64` frame that [`Frame::coords`] reads.
struct F64View<'a> {
    inv: [[f64; 4]; 4],
    m_split: &'a [[(f64, f64); 4]; 4],
    abs_inv: &'a [[f64; 4]; 4],
    abs_lu: &'a [[f64; 4]; 4],
}

/// [`Frame::coords`] in `f64` for one right-hand side, with the residual of row `i` from
/// `residual(b_i, m_split[i], x)`; the operations of `Frame::product`, `Frame::apply` and the
/// refinement in their order.
#[inline(always)]
fn coords_f64(
    f: &F64View<'_>,
    b: &[f64; 4],
    residual: impl Fn(f64, &[(f64, f64); 4], &[f64; 4]) -> (f64, f64),
) -> ([f64; 4], [f64; 4]) {
    let u = f64::UNIT_ROUNDOFF;
    // X b (`Frame::product`).
    let mut x = [0.0; 4];
    for (r, xr) in x.iter_mut().enumerate() {
        let row = &f.inv[r];
        *xr = row[0] * b[0] + row[1] * b[1] + row[2] * b[2] + row[3] * b[3];
    }
    let mut res = [0.0; 4];
    let mut rho = [0.0; 4];
    for i in 0..4 {
        (res[i], rho[i]) = residual(b[i], &f.m_split[i], &x);
    }
    // X r with its a-priori bound (`Frame::apply`).
    let mut dx = [0.0; 4];
    let babs = res.map(f64::abs);
    let mut w = [0.0; 4];
    for r in 0..4 {
        let mut s = 0.0;
        let mut sw = 0.0;
        for c in 0..4 {
            s += f.inv[r][c] * res[c];
            sw += f.abs_inv[r][c] * babs[c];
        }
        dx[r] = s;
        w[r] = sw;
    }
    let mut z = [0.0; 4];
    for (r, zr) in z.iter_mut().enumerate() {
        *zr = (0..4).map(|c| f.abs_lu[r][c] * w[c]).sum();
    }
    let mut dx_err = [0.0; 4];
    let g = gamma::<f64>(4);
    let g12 = gamma::<f64>(12);
    for r in 0..4 {
        let xz: f64 = (0..4).map(|c| f.abs_inv[r][c] * z[c]).sum();
        dx_err[r] = g12 * xz + g * w[r];
    }
    let mut out = x;
    let mut out_err = [0.0; 4];
    for i in 0..4 {
        out[i] = x[i] + dx[i];
        let xr: f64 = (0..4).map(|c| f.abs_inv[i][c] * rho[c]).sum();
        out_err[i] = dx_err[i] + xr + 2.0 * u * out[i].abs();
    }
    (out, out_err)
}

/// [`coords_f64`] of each right-hand side with Dekker's exact products.
fn coords_dekker<const K: usize>(f: &F64View<'_>, bs: &[[f64; 4]; K]) -> [([f64; 4], [f64; 4]); K] {
    let mut out = [([0.0; 4], [0.0; 4]); K];
    for k in 0..K {
        out[k] = coords_f64(f, &bs[k], residual);
    }
    out
}

/// [`coords_f64`] of each right-hand side with the exact products of fused multiply-adds.
///
/// # Safety
/// The CPU must support FMA (on x86_64): the `target_feature` attribute makes the call
/// undefined otherwise.
#[cfg_attr(target_arch = "x86_64", target_feature(enable = "fma"))]
#[allow(unsafe_code)]
unsafe fn coords_fma<const K: usize>(f: &F64View<'_>, bs: &[[f64; 4]; K]) -> [([f64; 4], [f64; 4]); K] {
    let mut out = [([0.0; 4], [0.0; 4]); K];
    for k in 0..K {
        // SAFETY: this function runs with FMA enabled, as `residual_fma` requires.
        #[allow(unsafe_code)]
        let one = coords_f64(f, &bs[k], |b, m, x| unsafe { residual_fma(b, m, x) });
        out[k] = one;
    }
    out
}

/// `b - m . x` by Dot2 (compensated: as if computed in twice the precision, then rounded), and a
/// bound on its error: `u |res| + gamma_5^2 (|b| + |m| |x|)` (Ogita, Rump, Oishi, Prop. 5.5).
/// `exact_neg_product(k)` returns `(h, e)` with `h + e = -(m_k x_k)` exactly.
#[inline(always)]
fn dot2_residual(b: f64, exact_neg_product: impl Fn(usize) -> (f64, f64)) -> (f64, f64) {
    let mut p = b;
    let mut s = 0.0;
    let mut mag = b.abs();
    for k in 0..4 {
        let (h, e) = exact_neg_product(k);
        let (np, q) = two_sum(p, h);
        p = np;
        s += q + e;
        mag += h.abs();
    }
    let res = p + s;
    let g5 = gamma::<f64>(5);
    (res, f64::EPSILON * 0.5 * res.abs() + g5 * g5 * mag * 2.0)
}

/// [`dot2_residual`] with Dekker's exact product: `m` comes split by
/// [`crate::ddouble::split`], `x` is split here (7 flops a product).
#[inline]
fn residual(b: f64, m: &[(f64, f64); 4], x: &[f64; 4]) -> (f64, f64) {
    let xs = x.map(crate::ddouble::split);
    dot2_residual(b, |k| {
        let ((mh, ml), (xh, xl)) = (m[k], xs[k]);
        let h = -((mh + ml) * x[k]);
        (h, -((((mh * xh + h) + mh * xl) + ml * xh) + ml * xl))
    })
}

/// Whether the CPU has fused multiply-add (detected once; cached by the standard library).
#[inline]
fn has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// [`dot2_residual`] with the exact products of a fused multiply-add: `e = fma(-a, x, -h)`.
///
/// # Safety
/// The CPU must support FMA (on x86_64): the `target_feature` attribute makes the call
/// undefined otherwise.
#[cfg_attr(target_arch = "x86_64", target_feature(enable = "fma"))]
#[allow(unsafe_code)]
#[inline]
unsafe fn residual_fma(b: f64, m: &[(f64, f64); 4], x: &[f64; 4]) -> (f64, f64) {
    dot2_residual(b, |k| {
        let a = m[k].0 + m[k].1;
        let h = -(a * x[k]);
        (h, (-a).mul_add(x[k], -h))
    })
}

#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_frame_is_perfectly_conditioned() {
        let mut cols = [[0.0; 4]; 4];
        for (i, c) in cols.iter_mut().enumerate() {
            c[i] = 1.0;
        }
        let f = Frame::<f64>::new(cols).unwrap();
        assert_eq!(f.condition, 1.0);
        let (x, e) = f.coords(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(x, [1.0, 2.0, 3.0, 4.0]);
        assert!(e.iter().all(|&v| v < 1e-13));
    }

    #[test]
    fn coordinates_reproduce_the_vector() {
        let cols = [[1.0, 2.0, 0.5, -1.0], [0.3, -0.2, 1.0, 0.0], [2.0, 0.1, 0.1, 0.7], [0.0, 1.0, -1.0, 3.0]];
        let f = Frame::<f64>::new(cols).unwrap();
        let b = [0.25, -1.5, 2.0, 0.125];
        let (x, err) = f.coords(&b);
        for r in 0..4 {
            let s: f64 = (0..4).map(|c| cols[c][r] * x[c]).sum();
            assert!((s - b[r]).abs() < 1e-14);
            assert!(err[r] > 0.0 && err[r] < 1e-12);
        }
    }

    #[test]
    fn dekker_and_fma_residuals_are_identical() {
        // Both compute the products exactly, so Dot2 must return the same bits.
        let m = [[0.3, -1.7, 2.0e-3, 5.5], [1.0 / 3.0, 2.0 / 7.0, -1e8, 3e-9]];
        let x = [[1.1, 0.7, -3.3, 2.0 / 3.0], [1e-8, 3.0, 1.0 / 9.0, -4.4e7]];
        for (row, xs) in m.iter().zip(&x) {
            let split = row.map(crate::ddouble::split);
            let a = residual(0.25, &split, xs);
            if has_fma() {
                // SAFETY: FMA checked just above.
                #[allow(unsafe_code)]
                let b = unsafe { residual_fma(0.25, &split, xs) };
                assert_eq!(a, b);
            }
            // And against a double-double evaluation.
            let dd = |v: f64| crate::ddouble::DoubleDouble::from_f64(v);
            let mut r = dd(0.25);
            for k in 0..4 {
                r -= crate::ddouble::DoubleDouble::product(row[k], xs[k]);
            }
            assert!((a.0 - r.to_f64()).abs() <= 1e-15 * r.to_f64().abs().max(1e-300));
        }
    }

    #[test]
    fn dependent_columns_are_singular() {
        let cols = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        assert!(Frame::<f64>::new(cols).is_err());
    }
}
