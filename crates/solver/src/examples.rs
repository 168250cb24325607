//! The smooth motion of the paper's Example 1, with exact derivatives.

use crate::quat::normalized_derivatives;
use glam::DVec4;
use std::f64::consts::PI;

/// Curve (38), `q(s) = (s^2 + 1, 3 sin(pi s / 4), 2 cos(pi s / 4), sqrt(s^2 + 1) / 2)`, and its
/// derivatives of orders 1 to 3 (not normalised).
pub fn curve38_raw(s: f64) -> [DVec4; 4] {
    let w = PI / 4.0;
    let (sn, cs) = (w * s).sin_cos();
    let r = (s * s + 1.0).sqrt();
    // d/ds sqrt(s^2+1) = s / r; second: 1 / r^3; third: -3 s / r^5.
    let r1 = s / r;
    let r2 = 1.0 / (r * r * r);
    let r3 = -3.0 * s / (r * r * r * r * r);
    [
        DVec4::new(s * s + 1.0, 3.0 * sn, 2.0 * cs, 0.5 * r),
        DVec4::new(2.0 * s, 3.0 * w * cs, -2.0 * w * sn, 0.5 * r1),
        DVec4::new(2.0, -3.0 * w * w * sn, -2.0 * w * w * cs, 0.5 * r2),
        DVec4::new(0.0, -3.0 * w * w * w * cs, 2.0 * w * w * w * sn, 0.5 * r3),
    ]
}

/// The normalised curve `q / ||q||` of (38) and its derivatives: the data (39) of Example 1,
/// `[Q, U, U^[2], U^[3]]` at parameter `s`.
pub fn curve38(s: f64) -> [DVec4; 4] {
    normalized_derivatives(curve38_raw(s))
}

/// A smooth test motion for benchmarks and tests: `q(s) = (2 + cos 0.3s, sin 0.5s,
/// 0.8 cos 0.7s, 0.5 sin 0.2s)` normalised, the centre on a helix
/// `c(s) = (3 cos 0.1s, 3 sin 0.1s, 0.2 s)`, with exact derivatives of orders 1–3.
pub fn smooth_motion_raw(s: f64) -> ([DVec4; 4], [glam::DVec3; 4]) {
    use glam::DVec3;
    let (a, b, c, d) = (0.3, 0.5, 0.7, 0.2);
    let q = [
        DVec4::new(2.0 + (a * s).cos(), (b * s).sin(), 0.8 * (c * s).cos(), 0.5 * (d * s).sin()),
        DVec4::new(-a * (a * s).sin(), b * (b * s).cos(), -0.8 * c * (c * s).sin(), 0.5 * d * (d * s).cos()),
        DVec4::new(
            -a * a * (a * s).cos(),
            -b * b * (b * s).sin(),
            -0.8 * c * c * (c * s).cos(),
            -0.5 * d * d * (d * s).sin(),
        ),
        DVec4::new(
            a * a * a * (a * s).sin(),
            -b * b * b * (b * s).cos(),
            0.8 * c * c * c * (c * s).sin(),
            -0.5 * d * d * d * (d * s).cos(),
        ),
    ];
    let w = 0.1;
    let (sn, cs) = (w * s).sin_cos();
    let cen = [
        DVec3::new(3.0 * cs, 3.0 * sn, 0.2 * s),
        DVec3::new(-3.0 * w * sn, 3.0 * w * cs, 0.2),
        DVec3::new(-3.0 * w * w * cs, -3.0 * w * w * sn, 0.0),
        DVec3::new(3.0 * w * w * w * sn, -3.0 * w * w * w * cs, 0.0),
    ];
    (normalized_derivatives(q), cen)
}

/// `n + 1` keyframes of [`smooth_motion_raw`] at spacing `h` with exact `Q, U, U^[2]` and centre
/// data, `U^[3]` left to Algorithm 1 (the paper's bisector rule, `gamma`).
pub fn smooth_motion_project(n: usize, h: f64, gamma: f64) -> crate::Project {
    let keyframes = (0..=n)
        .map(|i| {
            let s = i as f64 * h;
            let (q, c) = smooth_motion_raw(s);
            crate::Keyframe {
                time: Some(s),
                q: q[0].to_array(),
                u: Some(q[1].to_array()),
                u2: Some(q[2].to_array()),
                u3: None,
                c: c[0].to_array(),
                f: Some(c[1].to_array()),
                f2: Some(c[2].to_array()),
                f3: Some(c[3].to_array()),
            }
        })
        .collect();
    crate::Project { gamma, u3_rule: crate::prepare::U3Mode::Bisector, keyframes, ..crate::Project::default() }
}
