//! Reference motions: the smooth motion of the paper's Example 1 with exact derivatives, the
//! benchmark motion, and a rigid body integrated from Euler's equations.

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

/// A torque-free asymmetric rigid body: principal moments of inertia `(1, 2, 3.2)`, body angular
/// velocity `(1.5, 0.3, 1.1)` rad/s and the identity orientation at `t = 0`; Euler's equations
/// `I w' = (I w) x w` with `q' = q (0, w) / 2` (body frame, scalar-first quaternions), integrated
/// by the classical Runge–Kutta method with steps of at most `1e-4` s (global error about `1e-14`
/// over 4 s, far below the interpolation errors measured with it). The centre follows the
/// ballistic parabola [`TorqueFreeBody::centre`].
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueFreeBody {
    /// Unit orientations at `t = i dt`.
    pub q: Vec<DVec4>,
    /// The body angular velocities `w` at the same times.
    pub w: Vec<glam::DVec3>,
    /// The sample spacing.
    pub dt: f64,
}

impl TorqueFreeBody {
    /// Integrates the body over `[0, samples * dt]`, recording every `dt`.
    pub fn new(samples: usize, dt: f64) -> Self {
        let inertia = glam::DVec3::new(1.0, 2.0, 3.2);
        let f = |w: glam::DVec3, q: DVec4| -> (glam::DVec3, DVec4) {
            ((inertia * w).cross(w) / inertia, crate::quat::mul(q, DVec4::new(0.0, w.x, w.y, w.z)) * 0.5)
        };
        let (mut w, mut q) = (glam::DVec3::new(1.5, 0.3, 1.1), DVec4::new(1.0, 0.0, 0.0, 0.0));
        let steps = (dt / 1e-4).ceil().max(1.0) as usize;
        let h = dt / steps as f64;
        let mut out = Vec::with_capacity(samples + 1);
        let mut rates = Vec::with_capacity(samples + 1);
        out.push(q);
        rates.push(w);
        for _ in 0..samples {
            for _ in 0..steps {
                let (k1w, k1q) = f(w, q);
                let (k2w, k2q) = f(w + k1w * (h / 2.0), q + k1q * (h / 2.0));
                let (k3w, k3q) = f(w + k2w * (h / 2.0), q + k2q * (h / 2.0));
                let (k4w, k4q) = f(w + k3w * h, q + k3q * h);
                w += (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (h / 6.0);
                q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
            }
            out.push(q / q.length());
            rates.push(w);
        }
        TorqueFreeBody { q: out, w: rates, dt }
    }

    /// The exact time derivatives `q' = q (0, w) / 2` of the unit orientations at the samples.
    pub fn velocities(&self) -> Vec<DVec4> {
        self.q.iter().zip(&self.w).map(|(q, w)| crate::quat::mul(*q, DVec4::new(0.0, w.x, w.y, w.z)) * 0.5).collect()
    }

    /// The centre at time `t`: `(t, t / 2, 4 t - g t^2 / 8)` with `g = 9.81`.
    pub fn centre(t: f64) -> glam::DVec3 {
        glam::DVec3::new(t, 0.5 * t, 4.0 * t - 0.5 * 9.81 * 0.25 * t * t)
    }

    /// Poses and times only, every `stride`-th sample: the project a user with sampled poses
    /// would make.
    pub fn project(&self, stride: usize) -> crate::Project {
        let keyframes = (0..self.q.len())
            .step_by(stride.max(1))
            .map(|i| {
                let t = i as f64 * self.dt;
                crate::Keyframe {
                    time: Some(t),
                    ..crate::Keyframe::pose(self.q[i].to_array(), Self::centre(t).to_array())
                }
            })
            .collect();
        crate::Project { keyframes, ..crate::Project::default() }
    }
}
