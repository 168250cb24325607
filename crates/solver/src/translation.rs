//! The translational part of a segment: `w` of degree 7 from (4), so that the centre follows
//! `c = w / r` with `r = ||q||^2`.
//!
//! With the spherical solution fixed, (4) prescribes `w` and its first three derivatives at both
//! ends of `[0, 1]`, eight conditions that determine a polynomial of degree 7 uniquely (the
//! paper, end of Section 3). The reparameterisation `phi_{j,k}` is the rotational solve's: the
//! whole body moves with one parameterisation. In Bernstein form (`W_0 .. W_7`):
//!
//! `w'(0) = 7 dW_0`, `w''(0) = 42 d^2 W_0`, `w'''(0) = 210 d^3 W_0`, and symmetrically at 1, so
//! `W_1 = W_0 + w'(0)/7`, `W_2 = 2 W_1 - W_0 + w''(0)/42`, `W_3 = 3 W_2 - 3 W_1 + W_0 + w'''(0)/210`,
//! `W_6 = W_7 - w'(1)/7`, `W_5 = 2 W_6 - W_7 + w''(1)/42`, `W_4 = 3 W_5 - 3 W_6 + W_7 - w'''(1)/210`.

use crate::segment::Candidate;
use glam::{DVec3, DVec4};

/// `[r, r', r'', r''']` of `r = q . q` from `[q, q', q'', q''']`.
pub fn weight_derivatives(q: &[DVec4; 4]) -> [f64; 4] {
    let [q0, q1, q2, q3] = q;
    [q0.dot(*q0), 2.0 * q0.dot(*q1), 2.0 * (q1.dot(*q1) + q0.dot(*q2)), 2.0 * (3.0 * q1.dot(*q2) + q0.dot(*q3))]
}

/// Derivatives of `q` at `t = 0` and `t = 1` from its Bézier control points.
pub fn end_derivatives(b: &[DVec4; 5]) -> [[DVec4; 4]; 2] {
    [
        [b[0], (b[1] - b[0]) * 4.0, (b[2] - b[1] * 2.0 + b[0]) * 12.0, (b[3] - b[2] * 3.0 + b[1] * 3.0 - b[0]) * 24.0],
        [b[4], (b[4] - b[3]) * 4.0, (b[4] - b[3] * 2.0 + b[2]) * 12.0, (b[4] - b[3] * 3.0 + b[2] * 3.0 - b[1]) * 24.0],
    ]
}

/// The right-hand sides of (4) at one end: `[w, w', w'', w''']` from `r`'s derivatives, the
/// reparameterisation `phi = [phi_1, phi_2, phi_3]` and the data `[C, f, f^[2], f^[3]]`.
pub fn w_derivatives(r: &[f64; 4], phi: &[f64; 3], d: &[DVec3; 4]) -> [DVec3; 4] {
    let [p1, p2, p3] = *phi;
    let [c, f, f2, f3] = *d;
    [
        c * r[0],
        c * r[1] + f * (r[0] * p1),
        c * r[2] + f * (2.0 * r[1] * p1 + r[0] * p2) + f2 * (r[0] * p1 * p1),
        c * r[3]
            + f * (3.0 * r[2] * p1 + 3.0 * r[1] * p2 + r[0] * p3)
            + f2 * (3.0 * (r[1] * p1 * p1 + r[0] * p1 * p2))
            + f3 * (r[0] * p1 * p1 * p1),
    ]
}

/// The Bézier control points `W_0 .. W_7` of `w` for a solved segment: `data[j]` is
/// `[C, f, f^[2], f^[3]]` of keyframe `l - 1 + j`.
pub fn translation_control_points(cand: &Candidate, data: &[[DVec3; 4]; 2]) -> [DVec3; 8] {
    let ends = end_derivatives(&cand.control_points);
    let r0 = weight_derivatives(&ends[0]);
    let r1 = weight_derivatives(&ends[1]);
    let w0 = w_derivatives(&r0, &cand.phi[0], &data[0]);
    let w1 = w_derivatives(&r1, &cand.phi[1], &data[1]);
    let mut w = [DVec3::ZERO; 8];
    w[0] = w0[0];
    w[1] = w[0] + w0[1] / 7.0;
    w[2] = w[1] * 2.0 - w[0] + w0[2] / 42.0;
    w[3] = (w[2] - w[1]) * 3.0 + w[0] + w0[3] / 210.0;
    w[7] = w1[0];
    w[6] = w[7] - w1[1] / 7.0;
    w[5] = w[6] * 2.0 - w[7] + w1[2] / 42.0;
    w[4] = (w[5] - w[6]) * 3.0 + w[7] - w1[3] / 210.0;
    w
}
