//! Measurements of g3motion against the smooth motions it interpolates and against the
//! interpolants users would otherwise pick. Programs in `src/bin/`; this library holds what they
//! share: their command line, reference interpolants, error measures and a log-log plot, and the
//! benchmark comparison's modules.

pub mod args;
pub mod compare;
pub mod interpolants;
pub mod plot;

use glam::DVec4;

/// The rotation angle between two quaternions (any scale, either sign): `2 acos |<a, b>| / (|a| |b|)`,
/// computed as `2 atan2(|a b^-1 vector|, |scalar|)` for accuracy at small angles.
pub fn rotation_angle(a: DVec4, b: DVec4) -> f64 {
    let (a, b) = (a.normalize(), b.normalize());
    // b^-1 a for unit quaternions: conj(b) a.
    let p = g3motion_solver::quat::mul(g3motion_solver::quat::conj(b), a);
    let v = glam::DVec3::new(p.y, p.z, p.w).length();
    2.0 * v.atan2(p.x.abs())
}
