//! Derivative data from poses alone: local polynomials as in the paper's Example 4.
//!
//! For every keyframe `i` a window of five consecutive keyframes is taken — centred on `i`
//! (`i-2 ..= i+2`), or the first or last five at the ends (and all of them when there are fewer
//! than five), so that the rule is symmetric in the interior and one-sided only where it must be.
//! Over the window's parameters `t_j`:
//!
//! - **velocities** (`U_i`, `f_i`) where not given: the derivative at `t_i` of the Lagrange
//!   polynomial of degree 4 through the window's orientations (centres); for orientations of the
//!   normalised polynomial `p / ||p||`, so that `U_i` is tangent to the unit sphere at `Q_i`;
//! - **curvature data** (`U_i^[2]`, `U_i^[3]`, `f_i^[2]`, `f_i^[3]`) where not given: derivatives
//!   at `t_i` of the Hermite polynomial of degree 9 through the window's orientations and
//!   velocities (`p(t_j) = Q_j`, `p'(t_j) = U_j`), normalised — "normalised local polynomials of
//!   degree nine, passing through five consecutive orientations and velocity quaternions" — and
//!   for centres the plain Hermite polynomial through `C_j`, `f_j`.
//!
//! The parameters `t_j` are the data parameter of the project (see [`crate::prepare`]): the
//! keyframe times when given, otherwise the centripetal parameterisation of Example 4.
//! Polynomials are built in Newton form on repeated nodes (Hermite divided differences) over the
//! window's parameters shifted to `t_i` and scaled by the window's length, which keeps the
//! confluent Vandermonde problem well conditioned.

use crate::bezier::Point;
use crate::quat::normalized_derivatives;
use glam::{DVec3, DVec4};

/// The window of keyframes used for keyframe `i` among `n` keyframes.
pub fn window(i: usize, n: usize) -> core::ops::Range<usize> {
    if n <= 5 {
        return 0..n;
    }
    let start = i.saturating_sub(2).min(n - 5);
    start..start + 5
}

/// Taylor coefficients `[p(t0), p'(t0), p''(t0)/2, p'''(t0)/6, ..]` (the first `M`; zeros
/// above the degree) of the polynomial interpolating `values` at the nodes `z` (repeated nodes
/// carry derivatives, given in `values` as the divided differences' data), in Newton form.
///
/// `z` and the data are already shifted and scaled; `data[k]` is `f(z_k)` for the first
/// occurrence of a node and `f'(z_k)` for its repetition (Hermite with multiplicity at most 2).
///
/// Up to [`TAYLOR_STACK`] nodes (the windows of this module have at most 10) the tables live on
/// the stack: the estimators call this once or twice per keyframe, and the heap's allocations
/// were most of its cost. Only the `M` lowest powers of the Newton basis are expanded: the lower
/// powers do not depend on the higher ones, so the result is the same to the bit.
pub(crate) fn taylor_at_zero<P: Point, const M: usize>(z: &[f64], data: &[P]) -> [P; M] {
    taylor_at_zero_inline(z, data)
}

/// [`taylor_at_zero`], inlined (into [`curvature_quaternions`]'s AVX2 build).
#[inline(always)]
fn taylor_at_zero_inline<P: Point, const M: usize>(z: &[f64], data: &[P]) -> [P; M] {
    let n = z.len();
    let zero = data[0] * 0.0;
    if n <= TAYLOR_STACK {
        let mut coef = [zero; TAYLOR_STACK];
        newton_coefficients(z, data, &mut [zero; TAYLOR_STACK][..n], &mut coef[..n]);
        expand_at_zero(z, &coef[..n], zero)
    } else {
        let mut coef = vec![zero; n];
        newton_coefficients(z, data, &mut vec![zero; n], &mut coef);
        expand_at_zero(z, &coef, zero)
    }
}

/// The node count up to which [`taylor_at_zero`] keeps its tables on the stack.
const TAYLOR_STACK: usize = 16;

/// The Newton coefficients `f[z_0], f[z_0, z_1], ..` into `coef`, by the divided difference
/// table computed column by column in `col` (in place: entry `k` of the next column needs
/// entries `k` and `k + 1` of this one). Both slices have the length of `z`.
#[inline(always)]
fn newton_coefficients<P: Point>(z: &[f64], data: &[P], col: &mut [P], coef: &mut [P]) {
    let n = z.len();
    // First column: f[z_k]; for a repeated node the value is the previous entry's value.
    for k in 0..n {
        col[k] = if k > 0 && z[k] == z[k - 1] { col[k - 1] } else { data[k] };
    }
    coef[0] = col[0];
    for order in 1..n {
        for k in 0..n - order {
            let (a, b) = (z[k], z[k + order]);
            col[k] = if a == b {
                // Only order 1 on a doubled node: the derivative.
                data[k + 1]
            } else {
                (col[k + 1] - col[k]) * (1.0 / (b - a))
            };
        }
        coef[order] = col[0];
    }
}

/// The first `M` power coefficients at 0 of the Newton form `p(x) = sum_k coef_k prod_{m<k}
/// (x - z_m)`, by expanding the products (`n <= 10` in this crate, exact enough on scaled nodes).
#[inline(always)]
fn expand_at_zero<P: Point, const M: usize>(z: &[f64], coef: &[P], zero: P) -> [P; M] {
    let n = z.len();
    let m = M.min(n);
    let mut poly = [zero; M]; // power coefficients
    let mut basis = [0.0; M]; // coefficients of prod_{m<k} (x - z_m), the lowest M
    if m == 0 {
        return poly;
    }
    basis[0] = 1.0;
    for k in 0..n {
        for j in 0..=k.min(m - 1) {
            poly[j] = poly[j] + coef[k] * basis[j];
        }
        if k + 1 < n {
            // basis *= (x - z_k)
            for j in (0..=(k + 1).min(m - 1)).rev() {
                let lower = if j > 0 { basis[j - 1] } else { 0.0 };
                basis[j] = lower - z[k] * basis[j];
            }
        }
    }
    poly
}

/// Derivatives 0..=3 at `t[i]` of the Lagrange polynomial through `(t_j, x_j)`, `j` in the
/// window of `i`.
fn lagrange_derivatives<P: Point>(t: &[f64], x: &[P], i: usize) -> [P; 4] {
    let w = window(i, t.len());
    let h = (t[w.end - 1] - t[w.start]).abs().max(f64::MIN_POSITIVE);
    // At most five nodes (`window`), on the stack.
    let len = w.len();
    let mut z = [0.0; 5];
    let mut d = [x[w.start]; 5];
    for (k, j) in w.enumerate() {
        z[k] = (t[j] - t[i]) / h;
        d[k] = x[j];
    }
    let c: [P; 4] = taylor_at_zero(&z[..len], &d[..len]);
    [c[0], c[1] * (1.0 / h), c[2] * (2.0 / (h * h)), c[3] * (6.0 / (h * h * h))]
}

/// Derivatives 0..=3 at `t[i]` of the Hermite polynomial through `(t_j, x_j, v_j)`, `j` in the
/// window of `i` (degree 9 for five keyframes).
#[inline(always)]
fn hermite_derivatives<P: Point>(t: &[f64], x: &[P], v: &[P], i: usize) -> [P; 4] {
    let w = window(i, t.len());
    let h = (t[w.end - 1] - t[w.start]).abs().max(f64::MIN_POSITIVE);
    // At most ten nodes (five doubled, `window`), on the stack.
    let len = 2 * w.len();
    let mut z = [0.0; 10];
    let mut d = [x[w.start]; 10];
    for (k, j) in w.enumerate() {
        let s = (t[j] - t[i]) / h;
        z[2 * k] = s;
        d[2 * k] = x[j];
        z[2 * k + 1] = s;
        d[2 * k + 1] = v[j] * h; // derivative with respect to the scaled parameter
    }
    let c: [P; 4] = taylor_at_zero_inline(&z[..len], &d[..len]);
    [c[0], c[1] * (1.0 / h), c[2] * (2.0 / (h * h)), c[3] * (6.0 / (h * h * h))]
}

/// The velocity quaternion at keyframe `i` from the orientations alone: `(p / ||p||)'(t_i)` for
/// the Lagrange polynomial `p` through the window's orientations.
pub fn velocity_quaternion(t: &[f64], q: &[DVec4], i: usize) -> DVec4 {
    normalized_derivatives(lagrange_derivatives(t, q, i))[1]
}

/// `U_i^[2]` and `U_i^[3]`: derivatives of the normalised Hermite polynomial of degree 9.
///
/// On x86_64 CPUs with AVX2 the same code runs compiled for it (a quaternion's four lanes in one
/// register where the portable build has two; no fused multiply-add, so the same results bit for
/// bit).
pub fn curvature_quaternions(t: &[f64], q: &[DVec4], u: &[DVec4], i: usize) -> (DVec4, DVec4) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        fn avx2(t: &[f64], q: &[DVec4], u: &[DVec4], i: usize) -> (DVec4, DVec4) {
            curvature_quaternions_portable(t, q, u, i)
        }
        // SAFETY: the CPU has AVX2 (checked on the line above).
        return unsafe { avx2(t, q, u, i) };
    }
    curvature_quaternions_portable(t, q, u, i)
}

/// [`curvature_quaternions`] for any CPU (inlined into the AVX2 build).
#[inline(always)]
fn curvature_quaternions_portable(t: &[f64], q: &[DVec4], u: &[DVec4], i: usize) -> (DVec4, DVec4) {
    let d = normalized_derivatives(hermite_derivatives(t, q, u, i));
    (d[2], d[3])
}

/// The tangent vector of the centres at keyframe `i` from the centres alone.
pub fn centre_velocity(t: &[f64], c: &[DVec3], i: usize) -> DVec3 {
    lagrange_derivatives(t, c, i)[1]
}

/// `f_i^[2]` and `f_i^[3]` from the Hermite polynomial through centres and tangents.
pub fn centre_curvature(t: &[f64], c: &[DVec3], f: &[DVec3], i: usize) -> (DVec3, DVec3) {
    let d = hermite_derivatives(t, c, f, i);
    (d[2], d[3])
}

/// The centripetal parameterisation `t_0 = 0`, `t_{j+1} = t_j + d_j^(1/2)`, where `d_j` is the
/// distance between consecutive poses: `sqrt(|Q_{j+1} - Q_j|^2 + (|C_{j+1} - C_j| / L)^2)` with
/// `L` the diagonal of the centres' bounding box (so that rotation and translation count alike;
/// `L = 1` when the centres do not move).
pub fn centripetal(q: &[DVec4], c: &[DVec3]) -> Vec<f64> {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in c {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let diag = (hi - lo).length();
    let l = if diag > 0.0 && diag.is_finite() { diag } else { 1.0 };
    let mut t = Vec::with_capacity(q.len());
    let mut acc = 0.0;
    t.push(0.0);
    for j in 1..q.len() {
        let dq = (q[j] - q[j - 1]).length_squared();
        let dc = c.get(j).zip(c.get(j - 1)).map_or(0.0, |(a, b)| (*a - *b).length() / l);
        acc += (dq + dc * dc).sqrt().sqrt();
        t.push(acc);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_are_centred_and_clamped() {
        assert_eq!(window(0, 8), 0..5);
        assert_eq!(window(1, 8), 0..5);
        assert_eq!(window(2, 8), 0..5);
        assert_eq!(window(3, 8), 1..6);
        assert_eq!(window(7, 8), 3..8);
        assert_eq!(window(2, 3), 0..3);
    }

    #[test]
    fn hermite_reproduces_a_degree_nine_polynomial() {
        // p(t) = sum a_k t^k, degree 9: interpolation on 5 nodes with derivatives is exact.
        let a = [0.3, -1.0, 0.5, 2.0, -0.7, 0.1, 0.05, -0.02, 0.01, -0.003];
        let p = |t: f64| a.iter().rev().fold(0.0, |acc, c| acc * t + c);
        let dp = |t: f64, k: usize| -> f64 {
            (k..10).map(|i| a[i] * (0..k).map(|m| (i - m) as f64).product::<f64>() * t.powi((i - k) as i32)).sum()
        };
        let t = [0.0, 0.7, 1.1, 2.0, 2.4, 3.3];
        let x: Vec<DVec3> = t.iter().map(|&s| DVec3::splat(p(s))).collect();
        let v: Vec<DVec3> = t.iter().map(|&s| DVec3::splat(dp(s, 1))).collect();
        for i in 0..t.len() {
            let d = hermite_derivatives(&t, &x, &v, i);
            for k in 0..4 {
                let want = dp(t[i], k);
                assert!((d[k].x - want).abs() < 1e-9 * (1.0 + want.abs()), "i {i} k {k}: {} vs {want}", d[k].x);
            }
        }
    }

    #[test]
    fn lagrange_reproduces_a_quartic() {
        let p = |t: f64| 1.0 + t - 2.0 * t * t + 0.5 * t.powi(3) + 0.25 * t.powi(4);
        let dp = |t: f64| 1.0 - 4.0 * t + 1.5 * t * t + t.powi(3);
        let t = [0.0, 0.5, 1.5, 2.0, 3.5, 4.0, 5.0];
        let x: Vec<DVec3> = t.iter().map(|&s| DVec3::splat(p(s))).collect();
        for i in 0..t.len() {
            let v = centre_velocity(&t, &x, i).x;
            assert!((v - dp(t[i])).abs() < 1e-10, "{i}: {v} vs {}", dp(t[i]));
        }
    }
}
