//! Point trajectories as exact rational Bézier curves of degree 8, and the differential geometry
//! used to check G^3 continuity.
//!
//! A body point `p^` moves along `p(t) = c(t) + R(t) p^ = (w(t) + vec(q p^ conj(q))) / r(t)`
//! (`R = chi(q)` of Section 2, `r = ||q||^2`, `p^` taken as the pure quaternion `(0, p^)`):
//! numerator and denominator are polynomials of degree 8. Their Bernstein coefficients follow from
//! the product rule `(f g)_k = sum_{i+j=k} binom(4,i) binom(4,j) / binom(8,k) f_i g_j` on the
//! quartic `q` and from degree elevation of `w` (7 to 8).

use crate::bezier::{binomial, elevate};
use crate::quat::{conj, mul, vector_part};
use glam::{DVec3, DVec4};
use serde::Serialize;

/// A rational Bézier curve of degree 8 on `[0, 1]`: `p(t) = sum_k w_k P_k b_k^8(t) / sum_k w_k b_k^8(t)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RationalBezier8 {
    /// The weights `w_k`: Bernstein coefficients of `r = ||q||^2`.
    pub weights: [f64; 9],
    /// The control points `P_k`: the numerator's coefficients divided by the weights. Where a
    /// weight vanishes (a Bernstein coefficient of the positive `||q||^2` can), the control point
    /// is at infinity and, by the homogeneous convention `(w_k P_k, w_k)`, the numerator's
    /// coefficient itself (its direction) stands here.
    pub points: [DVec3; 9],
    /// The numerator's Bernstein coefficients `w_k P_k` (the curve is evaluated from these and
    /// the weights, never from `points`, so that a vanishing weight does no harm).
    pub numerators: [DVec3; 9],
}

/// The Bernstein coefficients (degree 8) of `r = ||q||^2` for a quartic with control points
/// `b`: `r_k = sum_{i+j=k} C(4,i) C(4,j) / C(8,k) <B_i, B_j>`. They are the weights of every
/// point trajectory, and by the convex hull property their minimum bounds `r` from below on
/// `[0, 1]`.
pub fn norm_squared_bernstein(b: &[DVec4; 5]) -> [f64; 9] {
    // C(4,i) C(4,j) / C(8,i+j), formed as the sum below used to form it at run time.
    const COEF: [[f64; 5]; 5] = {
        let p = crate::bezier::PASCAL;
        let mut c = [[0.0; 5]; 5];
        let mut i = 0;
        while i < 5 {
            let mut j = 0;
            while j < 5 {
                c[i][j] = p[4][i] * p[4][j] / p[8][i + j];
                j += 1;
            }
            i += 1;
        }
        c
    };
    // <B_i, B_j> once per pair (the products commute, so either order gives the same value).
    let mut dot = [[0.0; 5]; 5];
    for i in 0..5 {
        for j in i..5 {
            dot[i][j] = b[i].dot(b[j]);
            dot[j][i] = dot[i][j];
        }
    }
    let mut r = [0.0; 9];
    for i in 0..5 {
        for j in 0..5 {
            r[i + j] += COEF[i][j] * dot[i][j];
        }
    }
    r
}

impl RationalBezier8 {
    /// The trajectory of body point `p_hat` for quaternion control points `b` (degree 4) and
    /// translation control points `w` (degree 7).
    pub fn body_point(b: &[DVec4; 5], w: &[DVec3; 8], p_hat: DVec3) -> Self {
        let p = DVec4::new(0.0, p_hat.x, p_hat.y, p_hat.z);
        let we: [DVec3; 9] = elevate(w).try_into().unwrap_or([DVec3::ZERO; 9]);
        let weights = norm_squared_bernstein(b);
        let mut num = we;
        for i in 0..5 {
            for j in 0..5 {
                let k = i + j;
                let c = binomial(4, i) * binomial(4, j) / binomial(8, k);
                num[k] += vector_part(mul(mul(b[i], p), conj(b[j]))) * c;
            }
        }
        let points = core::array::from_fn(|k| if weights[k] != 0.0 { num[k] / weights[k] } else { num[k] });
        RationalBezier8 { weights, points, numerators: num }
    }

    /// The homogeneous coefficients `(w_k P_k, w_k)`.
    pub fn homogeneous(&self) -> [DVec4; 9] {
        core::array::from_fn(|k| self.numerators[k].extend(self.weights[k]))
    }

    /// Derivatives 0..=3 at `t`: numerator and denominator in power form about the nearer end, then
    /// `p = N / r`, `p' = (N' - p r') / r`, `p'' = (N'' - 2 p' r' - p r'') / r`,
    /// `p''' = (N''' - 3 p'' r' - 3 p' r'' - p r''') / r`.
    pub fn derivatives(&self, t: f64) -> [DVec3; 4] {
        let h = crate::bezier::TwoSidedPower::from_bezier(&self.homogeneous());
        let d: [DVec4; 4] = [0, 1, 2, 3].map(|k| h.derivative(k, t));
        let n = d.map(|v| v.truncate());
        let r = d.map(|v| v.w);
        let p0 = n[0] / r[0];
        let p1 = (n[1] - p0 * r[1]) / r[0];
        let p2 = (n[2] - p1 * (2.0 * r[1]) - p0 * r[2]) / r[0];
        let p3 = (n[3] - p2 * (3.0 * r[1]) - p1 * (3.0 * r[2]) - p0 * r[3]) / r[0];
        [p0, p1, p2, p3]
    }

    /// The point at `t`.
    pub fn eval(&self, t: f64) -> DVec3 {
        self.derivatives(t)[0]
    }
}

/// Frenet quantities of a space curve at a point, from its first three derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CurveGeometry {
    /// `|p'|`.
    pub speed: f64,
    /// The unit tangent `p' / |p'|`.
    pub tangent: DVec3,
    /// `kappa = |p' x p''| / |p'|^3`.
    pub curvature: f64,
    /// `tau = (p' x p'') . p''' / |p' x p''|^2`.
    pub torsion: f64,
    /// `d kappa / d s = (1 / |p'|) d kappa / dt`, with
    /// `d kappa / dt = (b . b') / (|b| |p'|^3) - 3 |b| (p' . p'') / |p'|^5`, `b = p' x p''`,
    /// `b' = p' x p'''`.
    pub dkappa_ds: f64,
}

impl CurveGeometry {
    /// From `[p, p', p'', p''']` (the point itself is not used).
    pub fn new(d: &[DVec3; 4]) -> Self {
        let (p1, p2, p3) = (d[1], d[2], d[3]);
        let v = p1.length();
        let b = p1.cross(p2);
        let bl = b.length();
        let curvature = bl / (v * v * v);
        let torsion = if bl > 0.0 { b.dot(p3) / (bl * bl) } else { 0.0 };
        let db = p1.cross(p3);
        let dk_dt = if bl > 0.0 { b.dot(db) / (bl * v * v * v) } else { 0.0 } - 3.0 * bl * p1.dot(p2) / v.powi(5);
        CurveGeometry { speed: v, tangent: p1 / v, curvature, torsion, dkappa_ds: dk_dt / v }
    }
}
