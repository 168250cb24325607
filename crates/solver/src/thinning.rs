//! Keyframes chosen among pose samples so that the G^3 motion through them stays within a
//! tolerance of every sample.
//!
//! The motion of a set of keyframes is the solver's default pipeline from poses alone
//! ([`Motion::new`] on [`PoseSamples::project`]: times, `q` and `c` only, everything else
//! estimated by the spline estimator of [`crate::spline_estimator`]). Its error at sample `i` is
//! measured at the sample's time `t_i`:
//!
//! * rotation: the angle of `R(t_i)⁻¹ R_i`, `4 atan2(|q − q_i|, |q + q_i|)` with the signs
//!   aligned (accurate for small angles, unlike `acos` of a dot product);
//! * position: `|c(t_i) − c_i|`.
//!
//! A sample is *within tolerance* when both are at most [`Tolerance`]'s bounds, a segment is
//! *acceptable* when its G^3 solution is admissible (not the display fallback).
//!
//! # The search ([`thin`])
//! Finding the fewest keyframes exactly is a search over subsets, and every candidate needs a
//! full solve (the spline estimator couples all keyframes), so [`thin`] is greedy, in two phases:
//!
//! 1. **Refine.** Start from the first and last samples. Solve; in every interval between
//!    consecutive keyframes that holds a sample out of tolerance, or whose segment is not
//!    admissible, insert the sample of largest normalised error `max(rot / tol_rot, pos / tol_pos)`
//!    of that interval. Repeat until no interval needs one. Each pass adds one keyframe per bad
//!    interval, so it ends after at most `n` passes (in practice a few more than `log2` of the
//!    final count).
//! 2. **Prune.** Refinement inserts where the error *was* largest, so some keyframes become
//!    unnecessary once their neighbours arrived. Each interior keyframe, left to right, is
//!    removed tentatively; the removal is kept when the motion of the rest is still within
//!    tolerance at every sample with every segment admissible. This costs one solve per
//!    keyframe. The result is *locally* minimal: no single keyframe can be dropped.
//!
//! Every keyframe set ever accepted was measured at every sample, so the errors reported in
//! [`Fit`] are measured, not estimated.

use crate::motion::{Motion, Pose};
use crate::project::{InputError, Project};
use crate::samples::PoseSamples;
use glam::DQuat;

/// The bounds of a fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Largest rotation error, radians.
    pub rotation_rad: f64,
    /// Largest position error, in the samples' length unit (absolute; callers scale a relative
    /// tolerance by [`PoseSamples::scene_size`]).
    pub position: f64,
}

/// The largest errors of a motion at the sample times.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// Largest rotation error, radians.
    pub rotation_rad: f64,
    /// The time at which it occurs, seconds.
    pub rotation_time: f64,
    /// Largest position error.
    pub position: f64,
    /// The time at which it occurs, seconds.
    pub position_time: f64,
}

/// Keyframes chosen and what their motion measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// Indices of the samples kept as keyframes, increasing (first and last always).
    pub keyframes: Vec<usize>,
    /// The project: `base` with those keyframes.
    pub project: Project,
    /// The motion's largest errors over all samples.
    pub errors: Errors,
    /// Whether every segment has an admissible G^3 solution.
    pub all_admissible: bool,
    /// Whether every sample is within the tolerance (always true for [`every_sample`]'s fit up
    /// to rounding; false from [`thin`] only if an interval without interior samples fails).
    pub within_tolerance: bool,
    /// Number of motions solved.
    pub solves: usize,
}

/// What [`thin`] is doing, for a progress display.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// `"refine"` or `"prune"`.
    pub phase: &'static str,
    /// Keyframes in the current set.
    pub keyframes: usize,
    /// A fraction in `[0, 1]`: in the refine phase 0.7 × the share of samples within
    /// tolerance, in the prune phase 0.7 + 0.3 × the share of keyframes tried.
    pub fraction: f64,
}

/// Why no fit was produced.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ThinError {
    /// The tolerance is not positive and finite.
    #[error("the tolerance must be positive and finite (rotation {rotation_rad} rad, position {position})")]
    BadTolerance {
        /// Rotation bound.
        rotation_rad: f64,
        /// Position bound.
        position: f64,
    },
    /// The keyframes cannot be interpolated (a setting of the base project).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The progress callback asked to stop.
    #[error("cancelled")]
    Cancelled,
}

/// The rotation angle between unit quaternions, radians, accurate near zero.
pub fn rotation_error(a: DQuat, b: DQuat) -> f64 {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    4.0 * (b - a).length().atan2((b + a).length())
}

/// Rotation and position errors of `motion` at every sample.
pub fn sample_errors(motion: &Motion, samples: &PoseSamples) -> (Vec<f64>, Vec<f64>) {
    let mut out = vec![Pose::default(); samples.len()];
    motion.poses_at_times(samples.times(), &mut out);
    out.iter()
        .zip(samples.poses())
        .map(|(m, s)| (rotation_error(m.rotation, s.rotation), (m.translation - s.translation).length()))
        .unzip()
}

fn largest(samples: &PoseSamples, rot: &[f64], pos: &[f64]) -> Errors {
    let mut e = Errors::default();
    for (i, &t) in samples.times().iter().enumerate() {
        if rot[i] > e.rotation_rad {
            (e.rotation_rad, e.rotation_time) = (rot[i], t);
        }
        if pos[i] > e.position {
            (e.position, e.position_time) = (pos[i], t);
        }
    }
    e
}

/// A solved keyframe set with its measurements.
struct Trial {
    motion: Motion,
    /// Per sample `max(rot / tol_rot, pos / tol_pos)`.
    normalised: Vec<f64>,
    rot: Vec<f64>,
    pos: Vec<f64>,
}

fn trial(samples: &PoseSamples, base: &Project, keys: &[usize], tol: &Tolerance) -> Result<Trial, InputError> {
    let motion = Motion::new(&samples.project(base, keys))?;
    let (rot, pos) = sample_errors(&motion, samples);
    let normalised = rot.iter().zip(&pos).map(|(r, p)| (r / tol.rotation_rad).max(p / tol.position)).collect();
    Ok(Trial { motion, normalised, rot, pos })
}

impl Trial {
    /// Whether every sample is within tolerance and every segment admissible.
    fn acceptable(&self) -> bool {
        self.normalised.iter().all(|&e| e <= 1.0) && self.motion.segments().iter().all(|s| !s.is_fallback())
    }
}

fn fit(samples: &PoseSamples, base: &Project, keys: Vec<usize>, t: &Trial, solves: usize) -> Fit {
    Fit {
        project: samples.project(base, &keys),
        keyframes: keys,
        errors: largest(samples, &t.rot, &t.pos),
        all_admissible: t.motion.segments().iter().all(|s| !s.is_fallback()),
        within_tolerance: t.normalised.iter().all(|&e| e <= 1.0),
        solves,
    }
}

/// Every sample a keyframe, with the motion's errors measured at the samples (rounding only,
/// since the motion interpolates its keyframes).
///
/// # Errors
/// [`ThinError::Input`] when `base`'s settings cannot be interpolated.
pub fn every_sample(samples: &PoseSamples, base: &Project) -> Result<Fit, ThinError> {
    let keys: Vec<usize> = (0..samples.len()).collect();
    let tol = Tolerance { rotation_rad: f64::INFINITY, position: f64::INFINITY };
    let t = trial(samples, base, &keys, &tol)?;
    Ok(fit(samples, base, keys, &t, 1))
}

/// The fewest keyframes the greedy search of the [module documentation](self) finds whose motion
/// stays within `tol` of every sample. `progress` is called after every solve; returning `false`
/// cancels.
///
/// # Errors
/// [`ThinError::BadTolerance`], [`ThinError::Input`] for a base project that cannot be
/// interpolated, [`ThinError::Cancelled`].
pub fn thin(
    samples: &PoseSamples,
    base: &Project,
    tol: Tolerance,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Fit, ThinError> {
    if !(tol.rotation_rad > 0.0 && tol.rotation_rad.is_finite() && tol.position > 0.0 && tol.position.is_finite()) {
        return Err(ThinError::BadTolerance { rotation_rad: tol.rotation_rad, position: tol.position });
    }
    let n = samples.len();
    let mut keys = vec![0, n - 1];
    let mut solves = 0;
    // Refine.
    let mut current = loop {
        let t = trial(samples, base, &keys, &tol)?;
        solves += 1;
        let within = t.normalised.iter().filter(|&&e| e <= 1.0).count();
        let report = Progress { phase: "refine", keyframes: keys.len(), fraction: 0.7 * within as f64 / n as f64 };
        if !progress(report) {
            return Err(ThinError::Cancelled);
        }
        let mut next = Vec::with_capacity(2 * keys.len());
        let segments = t.motion.segments();
        for (j, w) in keys.windows(2).enumerate() {
            next.push(w[0]);
            if w[1] - w[0] < 2 {
                continue;
            }
            let (k, worst) = (w[0] + 1..w[1])
                .map(|i| (i, t.normalised[i]))
                .fold((w[0] + 1, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
            // Interval j + 1 of the keyframes: one segment of the motion, or two where it has
            // an inner knot (`crate::inner_knots`).
            let d = t.motion.data();
            let fails = j + 1 < d.keyframe_count()
                && d.segments_of(j + 1).any(|l| segments.get(l - 1).is_some_and(|s| s.is_fallback()));
            if worst > 1.0 || fails {
                next.push(k);
            }
        }
        next.push(n - 1);
        if next.len() == keys.len() {
            break t;
        }
        keys = next;
    };
    // Prune.
    let mut i = 1;
    let mut tried = 0;
    let total = keys.len().saturating_sub(2).max(1);
    while i + 1 < keys.len() {
        let mut fewer = keys.clone();
        fewer.remove(i);
        let t = trial(samples, base, &fewer, &tol)?;
        solves += 1;
        tried += 1;
        if t.acceptable() || !current.acceptable() && t.normalised.iter().all(|&e| e <= 1.0) {
            keys = fewer;
            current = t;
        } else {
            i += 1;
        }
        let report = Progress {
            phase: "prune",
            keyframes: keys.len(),
            fraction: 0.7 + 0.3 * (tried as f64 / total as f64).min(1.0),
        };
        if !progress(report) {
            return Err(ThinError::Cancelled);
        }
    }
    Ok(fit(samples, base, keys, &current, solves))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A tumbling, translating body sampled at `n` times over 4 s.
    fn samples(n: usize) -> PoseSamples {
        let (times, poses): (Vec<f64>, Vec<Pose>) = (0..n)
            .map(|i| {
                let t = 4.0 * i as f64 / (n - 1) as f64;
                let axis = DVec3::new(0.3 * t.sin(), 1.0, 0.2 * t).normalize();
                let p = Pose {
                    rotation: DQuat::from_axis_angle(axis, 1.1 * t + 0.2 * (2.0 * t).sin()),
                    translation: DVec3::new(t.cos(), 0.5 * t, (1.5 * t).sin()),
                };
                (t, p)
            })
            .unzip();
        PoseSamples::new(times, poses).unwrap()
    }

    #[test]
    fn thinning_meets_the_tolerance_with_fewer_keyframes_and_no_keyframe_can_go() {
        let s = samples(201);
        let tol = Tolerance { rotation_rad: 1e-4, position: 1e-4 * s.scene_size(1.0) };
        let mut reports = 0;
        let f = thin(&s, &Project::default(), tol, &mut |_| {
            reports += 1;
            true
        })
        .unwrap();
        assert!(f.within_tolerance && f.all_admissible, "{f:?}");
        assert!(f.errors.rotation_rad <= 1e-4 && f.errors.position <= tol.position, "{:?}", f.errors);
        eprintln!("thinned 201 samples to {} keyframes in {} solves: {:?}", f.keyframes.len(), f.solves, f.errors);
        assert!(f.keyframes.len() < 201 / 2, "{} keyframes", f.keyframes.len());
        assert_eq!(reports, f.solves);
        // The errors are those of the returned project, measured again.
        let (rot, pos) = sample_errors(&Motion::new(&f.project).unwrap(), &s);
        assert_eq!(largest(&s, &rot, &pos), f.errors);
        // Locally minimal: dropping any interior keyframe breaks the tolerance.
        for i in 1..f.keyframes.len() - 1 {
            let mut fewer = f.keyframes.clone();
            fewer.remove(i);
            assert!(!trial(&s, &Project::default(), &fewer, &tol).unwrap().acceptable(), "keyframe {i} is superfluous");
        }
    }

    #[test]
    fn every_sample_interpolates_and_a_bad_tolerance_or_cancel_is_an_error() {
        let s = samples(9);
        let f = every_sample(&s, &Project::default()).unwrap();
        assert_eq!(f.keyframes.len(), 9);
        assert!(f.errors.rotation_rad < 1e-12 && f.errors.position < 1e-12, "{:?}", f.errors);
        let bad = Tolerance { rotation_rad: 0.0, position: 1.0 };
        assert!(matches!(thin(&s, &Project::default(), bad, &mut |_| true), Err(ThinError::BadTolerance { .. })));
        let tol = Tolerance { rotation_rad: 1e-3, position: 1e-3 };
        assert_eq!(thin(&s, &Project::default(), tol, &mut |_| false), Err(ThinError::Cancelled));
    }
}
