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
