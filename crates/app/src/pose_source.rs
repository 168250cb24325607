//! The motion as the glTF exporter sees it: the pose of the cuboid (the animated node) by time.

use g3motion_gltf::{Pose as GPose, PoseSource};
use g3motion_solver::{Motion, Project};
use glam::DVec3;

/// A motion with the cuboid's offset in the body frame.
pub struct MotionSource<'a> {
    /// The motion.
    pub motion: &'a Motion,
    /// The cuboid centre in body coordinates.
    pub offset: DVec3,
    size: f64,
}

impl<'a> MotionSource<'a> {
    /// The source of a project's motion.
    pub fn new(project: &Project, motion: &'a Motion) -> Self {
        let offset = DVec3::from_array(project.cuboid_offset);
        let (t0, t1) = motion.time_range();
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for i in 0..=1000 {
            let p = Self::at(motion, offset, t0 + (t1 - t0) * i as f64 / 1000.0);
            lo = lo.min(p.translation);
            hi = hi.max(p.translation);
        }
        let half = DVec3::from_array(project.cuboid_half_extents);
        let size = (hi - lo).length().max(2.0 * half.length());
        MotionSource { motion, offset, size }
    }

    fn at(motion: &Motion, offset: DVec3, t: f64) -> GPose {
        let p = motion.pose_at_time(t);
        GPose { rotation: p.rotation, translation: p.translation + p.rotation * offset }
    }
}

impl PoseSource for MotionSource<'_> {
    fn time_range(&self) -> (f64, f64) {
        self.motion.time_range()
    }
    fn keyframe_times(&self) -> Vec<f64> {
        // The project's keyframes, not the inner knots of the spline estimator.
        self.motion.data().keyframe_times()
    }
    fn pose(&self, t: f64) -> GPose {
        Self::at(self.motion, self.offset, t)
    }
    fn scene_size(&self) -> f64 {
        self.size
    }
}
