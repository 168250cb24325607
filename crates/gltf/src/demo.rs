//! A synthetic analytic motion, for tests, demos and the consumer checks.
//!
//! [`DemoMotion`] tumbles about an axis that itself wanders, at a varying rate, through more than
//! one full turn (so the quaternion changes sign and slerp's shortest path matters), while its
//! origin climbs a wobbling helix. Its keyframes sit at uneven times.

use glam::{DQuat, DVec3};

use crate::{Pose, PoseSource, Trajectory};

/// The synthetic motion; see the [module documentation](self).
#[derive(Clone, Debug, PartialEq)]
pub struct DemoMotion {
    scene_size: f64,
}

impl Default for DemoMotion {
    fn default() -> Self {
        DemoMotion::new()
    }
}

impl DemoMotion {
    /// Start and end, seconds.
    pub const TIME_RANGE: (f64, f64) = (0.0, 6.0);
    /// Keyframe times, seconds (uneven on purpose).
    pub const KEYFRAMES: [f64; 8] = [0.0, 0.35, 1.2, 1.9, 3.05, 4.4, 4.75, 6.0];

    /// The motion, with its scene size (the bounding-box diagonal of the trajectory) computed by
    /// dense sampling.
    pub fn new() -> DemoMotion {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for p in Self::path(4001) {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        DemoMotion { scene_size: (hi - lo).length() }
    }

    /// The exact rotation at `t`: angle `1.4 t + 0.5 sin 1.7t` about the unit axis
    /// `(sin 0.9t, cos 0.6t, 0.6 + 0.3 sin 1.3t)`, normalised.
    pub fn rotation(t: f64) -> DQuat {
        let axis = DVec3::new((0.9 * t).sin(), (0.6 * t).cos(), 0.6 + 0.3 * (1.3 * t).sin()).normalize();
        let angle = 1.4 * t + 0.5 * (1.7 * t).sin();
        DQuat::from_axis_angle(axis, angle)
    }

    /// The exact position at `t`, metres: a helix of radius 0.8 m rising 0.2 m/s, with a wobble.
    pub fn translation(t: f64) -> DVec3 {
        DVec3::new(0.8 * (1.1 * t).cos(), 0.8 * (1.1 * t).sin(), 0.2 * t + 0.05 * (3.0 * t).sin())
    }

    /// `n ≥ 2` positions evenly spaced in time over the whole range.
    pub fn path(n: usize) -> impl Iterator<Item = DVec3> {
        let (t0, t1) = Self::TIME_RANGE;
        let last = n.max(2) - 1;
        (0..=last).map(move |i| Self::translation(t0 + (t1 - t0) * i as f64 / last as f64))
    }

    /// The path of the body origin as a trajectory of `n` points.
    pub fn trajectory(n: usize) -> Trajectory {
        Trajectory {
            name: "demo path".to_owned(),
            points: Self::path(n).map(|p| p.to_array()).collect(),
            colour: [0.1, 0.8, 0.3, 1.0],
        }
    }
}

impl PoseSource for DemoMotion {
    fn time_range(&self) -> (f64, f64) {
        Self::TIME_RANGE
    }

    fn keyframe_times(&self) -> Vec<f64> {
        Self::KEYFRAMES.to_vec()
    }

    fn pose(&self, t: f64) -> Pose {
        Pose { rotation: Self::rotation(t), translation: Self::translation(t) }
    }

    fn scene_size(&self) -> f64 {
        self.scene_size
    }
}
