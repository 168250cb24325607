//! The keyframes the comparison runs on: the smooth analytic motion of `examples.rs` in the forms
//! each tool takes ([`Data`]), g3motion's variants of the same keyframes ([`Variant`]), the exact
//! motion ([`truth`]) and the sample times.

use super::alternatives::Keys;
use super::npy;
use super::settings::{GAMMA, SEED};
use super::timing::Uniform;
use anyhow::Result;
use g3motion_solver::examples::{smooth_motion_project, smooth_motion_raw};
use g3motion_solver::quat::angular_velocity;
use g3motion_solver::{Keyframe, Project};
use glam::{DVec3, DVec4};
use serde::Serialize;
use std::path::Path;

/// The keyframes of one size in the forms each tool takes.
pub struct Data {
    /// g3motion's input.
    pub project: Project,
    /// The keyframes' times.
    pub times: Vec<f64>,
    /// The unit quaternions, scalar first.
    pub q: Vec<[f64; 4]>,
    /// Their time derivatives.
    pub dq: Vec<[f64; 4]>,
}

impl Data {
    /// The forms of `project`'s keyframes.
    pub fn new(project: Project) -> Self {
        let times = project.keyframes.iter().map(|k| k.time.unwrap_or(0.0)).collect();
        let q = project.keyframes.iter().map(|k| k.q).collect();
        let dq = project.keyframes.iter().map(|k| k.u.unwrap_or([0.0; 4])).collect();
        Data { project, times, q, dq }
    }

    /// The first and the last time.
    pub fn span(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// Writes the keyframes as a `.npy` array, columns `t, x, y, z, w, dx, dy, dz, dw, wx, wy,
    /// wz`: time, unit quaternion scalar last, its time derivative, angular velocity.
    ///
    /// # Errors
    /// When the file cannot be written.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut v = Vec::with_capacity(12 * self.times.len());
        for ((t, q), d) in self.times.iter().zip(&self.q).zip(&self.dq) {
            let w = angular_velocity(DVec4::from_array(*q), DVec4::from_array(*d));
            v.extend_from_slice(&[*t, q[1], q[2], q[3], q[0], d[1], d[2], d[3], d[0], w.x, w.y, w.z]);
        }
        npy::write_f64(path, &[self.times.len(), 12], &v)
    }

    /// The keys of the `splines` crate's interpolants.
    pub fn keys(&self) -> Keys {
        Keys::new(&self.times, &self.q, &self.dq)
    }
}

/// Where g3motion's derivative data come from. In the first three variants `Q, U, U^[2]` and the
/// centre data are exact and only `U^[3]` differs; the fourth has the poses and times alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Variant {
    /// The benchmark's data: Algorithm 1 at every knot, bisector rule, gamma [`GAMMA`]
    /// (`smooth_motion_project`).
    Alg1,
    /// `U3Mode::Repair` (the default `U^[3]` mode): `U^[3]` estimated (by the paper's local
    /// polynomials through the given `U`, which the default estimator uses where `U` is given),
    /// Algorithm 1 (nearest rule)
    /// only at the knots of segments that are not admissible.
    Repair,
    /// `U^[3]` exact too, Algorithm 1 off.
    Exact,
    /// The same keyframes with only `q`, `c` and the time (no derivative data) and every setting
    /// at `Project::default()`: the solver's default pipeline from poses alone, the spline
    /// estimator (`spline_estimator.rs`). What scipy gets, plus the centres.
    Poses,
}

/// Every variant, in the order of the report's columns and of [`crate::compare::results::SizeResult::g3`].
pub const VARIANTS: [Variant; 4] = [Variant::Alg1, Variant::Repair, Variant::Exact, Variant::Poses];

impl Variant {
    /// The project of `n` segments at spacing `h`.
    pub fn project(self, n: usize, h: f64) -> Project {
        let mut p = smooth_motion_project(n, h, GAMMA);
        match self {
            Variant::Alg1 => {}
            Variant::Repair => p.u3_rule = g3motion_solver::prepare::U3Mode::Repair,
            Variant::Exact => {
                p.algorithm1 = false;
                for k in &mut p.keyframes {
                    let s = k.time.unwrap_or(0.0);
                    k.u3 = Some(smooth_motion_raw(s).0[3].to_array());
                }
            }
            Variant::Poses => {
                let keyframes =
                    p.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect();
                return Project { keyframes, ..Project::default() };
            }
        }
        p
    }
}

/// The exact motion at time `t`: its unit quaternion (scalar first) and centre.
pub fn truth(t: f64) -> (DVec4, DVec3) {
    let (q, c) = smooth_motion_raw(t);
    (q[0], c[0])
}

/// `m` equally spaced numbers in `[0, 1]` and `m` random ones in `[0, 1)`.
pub fn unit_samples(m: usize) -> (Vec<f64>, Vec<f64>) {
    let uniform = (0..m).map(|k| k as f64 / (m - 1) as f64).collect();
    let mut rng = Uniform::new(SEED);
    let random = (0..m).map(|_| rng.next_f64()).collect();
    (uniform, random)
}

/// `per_segment` equally spaced times per segment over `[t0, t1]`, both ends included.
pub fn dense_times(t0: f64, t1: f64, segments: usize, per_segment: usize) -> Vec<f64> {
    let m = segments * per_segment;
    (0..=m).map(|j| t0 + (t1 - t0) * j as f64 / m as f64).collect()
}
