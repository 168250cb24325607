//! Timed pose samples (from a CSV file, a glTF animation, capture data) and the project whose
//! keyframes are some of them.
//!
//! A sample is a time and a rigid pose `x_world = R x_body + t` in g3motion's frame (z up), the
//! rotation a unit `DQuat`. [`PoseSamples::new`] checks the samples once (finite numbers,
//! strictly increasing times, non-zero rotations), normalises the rotations and makes them
//! sign-continuous (each has a non-negative dot product with its predecessor), so the keyframes
//! taken from them need no further checks.

use crate::motion::Pose;
use crate::project::{Keyframe, Project};
use crate::quat::from_dquat;
use glam::DVec3;

/// Samples that cannot make a motion; indices are 0-based sample numbers.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SampleError {
    /// Times and poses of different lengths.
    #[error("{times} times but {poses} poses")]
    LengthMismatch {
        /// The number of times.
        times: usize,
        /// The number of poses.
        poses: usize,
    },
    /// Fewer than two samples.
    #[error("{count} sample(s); a motion needs at least two")]
    TooFew {
        /// How many there are.
        count: usize,
    },
    /// A NaN or infinite number.
    #[error("sample {index}: {field} is not finite")]
    NonFinite {
        /// The sample.
        index: usize,
        /// `"time"`, `"rotation"` or `"position"`.
        field: &'static str,
    },
    /// Times must increase strictly.
    #[error("sample {index}: time {time} s does not increase over the previous sample's {previous} s")]
    TimeNotIncreasing {
        /// The sample.
        index: usize,
        /// Its time.
        time: f64,
        /// The previous sample's time.
        previous: f64,
    },
    /// A rotation quaternion of (nearly) zero length.
    #[error("sample {index}: the rotation quaternion is zero")]
    ZeroRotation {
        /// The sample.
        index: usize,
    },
}

/// Checked samples: strictly increasing finite times, finite poses, unit sign-continuous rotations.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseSamples {
    times: Vec<f64>,
    poses: Vec<Pose>,
}

impl PoseSamples {
    /// Checks and normalises samples.
    ///
    /// # Errors
    /// [`SampleError`] naming the first bad sample.
    pub fn new(times: Vec<f64>, mut poses: Vec<Pose>) -> Result<Self, SampleError> {
        if times.len() != poses.len() {
            return Err(SampleError::LengthMismatch { times: times.len(), poses: poses.len() });
        }
        if times.len() < 2 {
            return Err(SampleError::TooFew { count: times.len() });
        }
        for i in 0..times.len() {
            if !times[i].is_finite() {
                return Err(SampleError::NonFinite { index: i, field: "time" });
            }
            if !poses[i].rotation.is_finite() {
                return Err(SampleError::NonFinite { index: i, field: "rotation" });
            }
            if !poses[i].translation.is_finite() {
                return Err(SampleError::NonFinite { index: i, field: "position" });
            }
            if i > 0 && !(times[i] > times[i - 1]) {
                return Err(SampleError::TimeNotIncreasing { index: i, time: times[i], previous: times[i - 1] });
            }
            let len = poses[i].rotation.length();
            if !(len > 1e-12) {
                return Err(SampleError::ZeroRotation { index: i });
            }
            let mut q = poses[i].rotation / len;
            if i > 0 && poses[i - 1].rotation.dot(q) < 0.0 {
                q = -q;
            }
            poses[i].rotation = q;
        }
        Ok(PoseSamples { times, poses })
    }

    /// The number of samples (at least two).
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: there are at least two samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The times, seconds.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The poses.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// The diagonal of the positions' bounding box, at least `floor` (the body's own diagonal,
    /// so that a motion that hardly moves still has a length scale). The position tolerances of
    /// [`crate::thinning`] are relative to it.
    pub fn scene_size(&self, floor: f64) -> f64 {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for p in &self.poses {
            lo = lo.min(p.translation);
            hi = hi.max(p.translation);
        }
        (hi - lo).length().max(floor)
    }

    /// `base` (its settings: name, cuboid, estimator...) with the keyframes at the samples
    /// `indices` (increasing): time, `q` scalar first, `c`, every derivative estimated.
    pub fn project(&self, base: &Project, indices: &[usize]) -> Project {
        let keyframes = indices
            .iter()
            .map(|&i| {
                let p = &self.poses[i];
                Keyframe {
                    time: Some(self.times[i]),
                    ..Keyframe::pose(from_dquat(p.rotation).to_array(), p.translation.to_array())
                }
            })
            .collect();
        Project { keyframes, ..base.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DQuat;

    fn pose(q: DQuat) -> Pose {
        Pose { rotation: q, translation: DVec3::ZERO }
    }

    #[test]
    fn rotations_are_normalised_and_sign_continuous() {
        let q = DQuat::from_rotation_z(0.3);
        let s = PoseSamples::new(vec![0.0, 1.0], vec![pose(q * 2.0), pose(-q)]).unwrap();
        assert!((s.poses()[0].rotation.length() - 1.0).abs() < 1e-15);
        assert!(s.poses()[1].rotation.dot(s.poses()[0].rotation) > 0.0);
        let p = s.project(&Project::default(), &[0, 1]);
        assert_eq!(p.keyframes[1].time, Some(1.0));
        assert!((p.keyframes[0].q[0] - (0.15f64).cos()).abs() < 1e-15, "scalar first");
        assert!(p.validate().is_ok());
    }

    #[test]
    fn bad_samples_are_named() {
        let id = pose(DQuat::IDENTITY);
        assert_eq!(
            PoseSamples::new(vec![0.0, 0.0], vec![id, id]),
            Err(SampleError::TimeNotIncreasing { index: 1, time: 0.0, previous: 0.0 })
        );
        assert_eq!(PoseSamples::new(vec![0.0], vec![id]), Err(SampleError::TooFew { count: 1 }));
        let nan = Pose { rotation: DQuat::IDENTITY, translation: DVec3::new(0.0, f64::NAN, 0.0) };
        assert_eq!(
            PoseSamples::new(vec![0.0, 1.0], vec![id, nan]),
            Err(SampleError::NonFinite { index: 1, field: "position" })
        );
        assert_eq!(
            PoseSamples::new(vec![0.0, 1.0], vec![id, pose(DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0))]),
            Err(SampleError::ZeroRotation { index: 1 })
        );
    }
}
