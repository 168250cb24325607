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

/// Taylor coefficients `[p(t0), p'(t0), p''(t0)/2, p'''(t0)/6]` (up to the degree) of the
/// polynomial interpolating `values` at the nodes `z` (repeated nodes carry derivatives, given
/// in `values` as the divided differences' data), in Newton form.
///
/// `z` and the data are already shifted and scaled; `data[k]` is `f(z_k)` for the first
/// occurrence of a node and `f'(z_k)` for its repetition (Hermite with multiplicity at most 2).
pub(crate) fn taylor_at_zero<P: Point>(z: &[f64], data: &[P], out_len: usize) -> Vec<P> {
    let n = z.len();
    // Divided difference table, in place.
    let mut dd: Vec<P> = data.to_vec();
    // First column: f[z_k]; for a repeated node the value is the previous entry's value.
    let mut vals: Vec<P> = Vec::with_capacity(n);
    for k in 0..n {
        if k > 0 && z[k] == z[k - 1] {
            vals.push(vals[k - 1]);
        } else {
            vals.push(data[k]);
        }
    }
    let mut coef: Vec<P> = Vec::with_capacity(n);
    let mut col = vals.clone();
    coef.push(col[0]);
    for order in 1..n {
        let mut next = Vec::with_capacity(n - order);
        for k in 0..n - order {
            let (a, b) = (z[k], z[k + order]);
            if a == b {
                // Only order 1 on a doubled node: the derivative.
                next.push(dd[k + 1]);
            } else {
                next.push((col[k + 1] - col[k]) * (1.0 / (b - a)));
            }
        }
        coef.push(next[0]);
        col = next;
    }
    dd.clear();
    // Newton form p(x) = sum_k coef_k prod_{m<k} (x - z_m): Taylor coefficients at 0 by
    // expanding the products (n <= 10, exact enough on scaled nodes).
    let zero = data[0] * 0.0;
    let mut poly = vec![zero; n]; // power coefficients
    let mut basis = vec![0.0; n]; // coefficients of prod_{m<k} (x - z_m)
    basis[0] = 1.0;
    for k in 0..n {
        for (j, b) in basis.iter().enumerate().take(k + 1) {
            poly[j] = poly[j] + coef[k] * *b;
        }
        if k + 1 < n {
            // basis *= (x - z_k)
            for j in (0..=k + 1).rev() {
                let lower = if j > 0 { basis[j - 1] } else { 0.0 };
                basis[j] = lower - z[k] * basis[j];
            }
        }
    }
    poly.truncate(out_len.min(n));
    while poly.len() < out_len {
        poly.push(zero);
    }
    poly
}

/// Derivatives 0..=3 at `t[i]` of the Lagrange polynomial through `(t_j, x_j)`, `j` in the
/// window of `i`.
fn lagrange_derivatives<P: Point>(t: &[f64], x: &[P], i: usize) -> [P; 4] {
    let w = window(i, t.len());
    let h = (t[w.end - 1] - t[w.start]).abs().max(f64::MIN_POSITIVE);
    let z: Vec<f64> = w.clone().map(|j| (t[j] - t[i]) / h).collect();
    let d: Vec<P> = w.map(|j| x[j]).collect();
    let c = taylor_at_zero(&z, &d, 4);
    [c[0], c[1] * (1.0 / h), c[2] * (2.0 / (h * h)), c[3] * (6.0 / (h * h * h))]
}

/// Derivatives 0..=3 at `t[i]` of the Hermite polynomial through `(t_j, x_j, v_j)`, `j` in the
/// window of `i` (degree 9 for five keyframes).
fn hermite_derivatives<P: Point>(t: &[f64], x: &[P], v: &[P], i: usize) -> [P; 4] {
    let w = window(i, t.len());
    let h = (t[w.end - 1] - t[w.start]).abs().max(f64::MIN_POSITIVE);
    let mut z = Vec::with_capacity(2 * w.len());
    let mut d = Vec::with_capacity(2 * w.len());
    for j in w {
        let s = (t[j] - t[i]) / h;
        z.push(s);
        d.push(x[j]);
        z.push(s);
        d.push(v[j] * h); // derivative with respect to the scaled parameter
    }
    let c = taylor_at_zero(&z, &d, 4);
    [c[0], c[1] * (1.0 / h), c[2] * (2.0 / (h * h)), c[3] * (6.0 / (h * h * h))]
}

/// The velocity quaternion at keyframe `i` from the orientations alone: `(p / ||p||)'(t_i)` for
/// the Lagrange polynomial `p` through the window's orientations.
pub fn velocity_quaternion(t: &[f64], q: &[DVec4], i: usize) -> DVec4 {
    normalized_derivatives(lagrange_derivatives(t, q, i))[1]
}

/// `U_i^[2]` and `U_i^[3]`: derivatives of the normalised Hermite polynomial of degree 9.
pub fn curvature_quaternions(t: &[f64], q: &[DVec4], u: &[DVec4], i: usize) -> (DVec4, DVec4) {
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
