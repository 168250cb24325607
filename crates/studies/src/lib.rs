//! Measurements of g3motion against the smooth motions it interpolates and against the
//! interpolants users would otherwise pick. Programs in `src/bin/`; this library holds what they
//! share: reference interpolants, error measures and a log-log plot.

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

/// The exact velocities of a [`g3motion_solver::examples::TorqueFreeBody`] at its samples: `q' =
/// q (0, w) / 2` (scalar first, with respect to time) with `w` the body angular velocity of
/// Euler's equations. The body does not keep `w`, so its integration is repeated here with the
/// same constants (inertia `(1, 2, 3.2)`, `w(0) = (1.5, 0.3, 1.1)`) and the same steps, and the
/// orientations are checked against the body's.
///
/// # Errors
/// When the repeated integration's orientations differ from the body's by more than `1e-13` (the
/// body's constants changed).
pub fn torque_free_velocities(body: &g3motion_solver::examples::TorqueFreeBody) -> anyhow::Result<Vec<DVec4>> {
    use g3motion_solver::quat::mul;
    use glam::DVec3;
    let inertia = DVec3::new(1.0, 2.0, 3.2);
    let f = |w: DVec3, q: DVec4| -> (DVec3, DVec4) {
        ((inertia * w).cross(w) / inertia, mul(q, DVec4::new(0.0, w.x, w.y, w.z)) * 0.5)
    };
    let (mut w, mut q) = (DVec3::new(1.5, 0.3, 1.1), DVec4::new(1.0, 0.0, 0.0, 0.0));
    let dt = body.dt;
    let steps = (dt / 1e-4).ceil().max(1.0) as usize;
    let h = dt / steps as f64;
    let velocity = |q: DVec4, w: DVec3| mul(q, DVec4::new(0.0, w.x, w.y, w.z)) * 0.5;
    let mut out = Vec::with_capacity(body.q.len());
    for (i, qb) in body.q.iter().enumerate() {
        if i > 0 {
            for _ in 0..steps {
                let (k1w, k1q) = f(w, q);
                let (k2w, k2q) = f(w + k1w * (h / 2.0), q + k1q * (h / 2.0));
                let (k3w, k3q) = f(w + k2w * (h / 2.0), q + k2q * (h / 2.0));
                let (k4w, k4q) = f(w + k3w * h, q + k3q * h);
                w += (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (h / 6.0);
                q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
            }
        }
        let qn = q / q.length();
        let d = (qn - *qb).length();
        if d > 1e-13 {
            anyhow::bail!("sample {i}: the repeated integration is {d:e} from the body's orientation");
        }
        out.push(velocity(qn, w));
    }
    Ok(out)
}
