//! Quaternions as scalar-first `DVec4`: products, the kinematical mapping and conversions.
//!
//! A quaternion `Q = (q0, q1, q2, q3)` is stored in a [`DVec4`] with `x = q0` (the scalar part)
//! and `(y, z, w) = (q1, q2, q3)` (the vector part), as stated in the crate documentation.

use glam::{DMat3, DQuat, DVec3, DVec4};

/// The quaternion product `A B = (a b - a.b, a b + b a + a x b)` of Section 2.
#[inline]
pub fn mul(a: DVec4, b: DVec4) -> DVec4 {
    let (sa, va) = (a.x, DVec3::new(a.y, a.z, a.w));
    let (sb, vb) = (b.x, DVec3::new(b.y, b.z, b.w));
    let v = vb * sa + va * sb + va.cross(vb);
    DVec4::new(sa * sb - va.dot(vb), v.x, v.y, v.z)
}

/// The conjugate `(q0, -q1, -q2, -q3)`.
#[inline]
pub fn conj(q: DVec4) -> DVec4 {
    DVec4::new(q.x, -q.y, -q.z, -q.w)
}

/// The vector part `(q1, q2, q3)`.
#[inline]
pub fn vector_part(q: DVec4) -> DVec3 {
    DVec3::new(q.y, q.z, q.w)
}

/// The kinematical mapping `chi` of Section 2: the rotation matrix of a non-zero quaternion,
/// `chi(lambda Q) = chi(Q)`.
pub fn rotation_matrix(q: DVec4) -> DMat3 {
    let [q0, q1, q2, q3] = q.to_array();
    let r = q.length_squared();
    DMat3::from_cols(
        DVec3::new(q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2.0 * (q1 * q2 + q0 * q3), 2.0 * (q1 * q3 - q0 * q2)),
        DVec3::new(2.0 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2.0 * (q2 * q3 + q0 * q1)),
        DVec3::new(2.0 * (q1 * q3 + q0 * q2), 2.0 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3),
    ) * (1.0 / r)
}

/// The unit `DQuat` (glam's layout, scalar `w`) of a non-zero scalar-first quaternion.
pub fn to_dquat(q: DVec4) -> DQuat {
    let n = q / q.length();
    DQuat::from_xyzw(n.y, n.z, n.w, n.x)
}

/// The scalar-first quaternion of a glam `DQuat`.
pub fn from_dquat(q: DQuat) -> DVec4 {
    DVec4::new(q.w, q.x, q.y, q.z)
}

/// The world-frame angular velocity `omega = 2 vec(q' conj(q)) / ||q||^2` of a quaternion curve
/// with value `q` and derivative `dq` (any non-zero scale: a scalar factor `lambda(t)` cancels).
pub fn angular_velocity(q: DVec4, dq: DVec4) -> DVec3 {
    vector_part(mul(dq, conj(q))) * (2.0 / q.length_squared())
}

/// Derivatives 0..=3 of the normalised curve `q / ||q||` from those of `q`.
///
/// With `g = q.q` and `n = g^(-1/2)`, Leibniz's rule gives `(q n)^(k) = sum_i binom(k, i) q^(i) n^(k-i)`
/// and `n' = -g'/2 g^(-3/2)`, `n'' = 3/4 g'^2 g^(-5/2) - g''/2 g^(-3/2)`,
/// `n''' = -15/8 g'^3 g^(-7/2) + 9/4 g' g'' g^(-5/2) - g'''/2 g^(-3/2)`.
pub fn normalized_derivatives(d: [DVec4; 4]) -> [DVec4; 4] {
    let [q, q1, q2, q3] = d;
    let g = q.dot(q);
    let g1 = 2.0 * q.dot(q1);
    let g2 = 2.0 * (q1.dot(q1) + q.dot(q2));
    let g3 = 2.0 * (3.0 * q1.dot(q2) + q.dot(q3));
    let s = g.sqrt();
    let n0 = 1.0 / s;
    let n1 = -0.5 * g1 / (g * s);
    let n2 = 0.75 * g1 * g1 / (g * g * s) - 0.5 * g2 / (g * s);
    let n3 = -15.0 / 8.0 * g1 * g1 * g1 / (g * g * g * s) + 2.25 * g1 * g2 / (g * g * s) - 0.5 * g3 / (g * s);
    [q * n0, q1 * n0 + q * n1, q2 * n0 + q1 * (2.0 * n1) + q * n2, q3 * n0 + q2 * (3.0 * n1) + q1 * (3.0 * n2) + q * n3]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi_agrees_with_glam() {
        let q = DVec4::new(0.3, -0.5, 0.2, 0.7);
        let m = rotation_matrix(q);
        let g = DMat3::from_quat(to_dquat(q));
        assert!(m.abs_diff_eq(g, 1e-14), "{m} vs {g}");
        assert!(rotation_matrix(q * -2.5).abs_diff_eq(m, 1e-14));
    }

    #[test]
    fn product_agrees_with_glam() {
        let a = DVec4::new(0.3, -0.5, 0.2, 0.7);
        let b = DVec4::new(-0.1, 0.4, 0.9, 0.2);
        let p = mul(a, b);
        let g = from_dquat(DQuat::from_xyzw(a.y, a.z, a.w, a.x) * DQuat::from_xyzw(b.y, b.z, b.w, b.x));
        assert!(p.abs_diff_eq(g, 1e-14));
    }

    #[test]
    fn normalised_derivatives_by_finite_differences() {
        let q = |t: f64| DVec4::new(1.0 + t * t, t.sin(), 2.0 * t.cos(), 0.5 + t * t * t);
        let d = |t: f64| {
            [
                q(t),
                DVec4::new(2.0 * t, t.cos(), -2.0 * t.sin(), 3.0 * t * t),
                DVec4::new(2.0, -t.sin(), -2.0 * t.cos(), 6.0 * t),
                DVec4::new(0.0, -t.cos(), 2.0 * t.sin(), 6.0),
            ]
        };
        let t = 0.4;
        let h = 1e-3;
        let nd = normalized_derivatives(d(t));
        let n = |t: f64| q(t).normalize();
        let fd1 = (n(t + h) - n(t - h)) / (2.0 * h);
        let fd2 = (n(t + h) - 2.0 * n(t) + n(t - h)) / (h * h);
        let fd3 = (n(t + 2.0 * h) - 2.0 * n(t + h) + 2.0 * n(t - h) - n(t - 2.0 * h)) / (2.0 * h * h * h);
        assert!((nd[0] - n(t)).length() < 1e-15);
        assert!((nd[1] - fd1).length() < 1e-5);
        assert!((nd[2] - fd2).length() < 1e-5);
        assert!((nd[3] - fd3).length() < 1e-4);
    }
}
