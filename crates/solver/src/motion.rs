//! The whole rigid-body motion: spherical part, translational part, time.
//!
//! [`Motion::new`] runs the pipeline of [`crate::prepare`], solves every segment
//! ([`crate::spline`]), builds `w` from (4) ([`crate::translation`]) and the time maps
//! ([`crate::timing`]). A segment without an admissible solution is replaced, for display and
//! playback only, by a *fallback*: cubic Hermite curves through its end orientations and centres
//! with the data's first derivatives (the quaternion renormalised); it is flagged, so that every
//! consumer can draw it distinctly, and its error stays available.
//!
//! Poses are evaluated at the spline parameter `s` in `[0, N]` ([`Motion::pose`],
//! [`Motion::poses`] for many at once) or at a time in seconds ([`Motion::pose_at_time`]).

use crate::bezier::{self, TwoSidedPower};
use crate::pose_kernel::{PoseKernel, has_avx2_fma, locate_half};
use crate::prepare::{Prepared, U3Mode};
use crate::project::{InputError, Project};
use crate::quat::{angular_velocity, to_dquat};
use crate::segment::SegmentFailure;
use crate::spline::{SphericalSpline, locate};
use crate::timing::TimeMap;
use crate::trajectory::RationalBezier8;
use crate::translation::translation_control_points;
use glam::{DQuat, DVec3, DVec4};

/// A rigid pose: the unit rotation and the position of the body's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The rotation (glam's `DQuat`, unit).
    pub rotation: DQuat,
    /// The translation, `c`.
    pub translation: DVec3,
}

impl Default for Pose {
    fn default() -> Self {
        Pose { rotation: DQuat::IDENTITY, translation: DVec3::ZERO }
    }
}

/// A pose with its velocities with respect to the spline parameter or to time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseVelocity {
    /// The pose.
    pub pose: Pose,
    /// `dc/dx`.
    pub linear: DVec3,
    /// The world-frame angular velocity.
    pub angular: DVec3,
}

/// The curves of one segment, in power form for evaluation.
// The exact variant is the common one; boxing it would cost an indirection on every pose.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SegmentCurve {
    /// The G^3 interpolant: `q` quartic, `w` of degree 7 (power coefficients).
    Exact {
        /// `q`.
        q: TwoSidedPower<DVec4, 5>,
        /// `w`.
        w: TwoSidedPower<DVec3, 8>,
    },
    /// The display fallback of a failing segment: cubic `q` (renormalised) and cubic `c`.
    Fallback {
        /// The cubic quaternion.
        q: TwoSidedPower<DVec4, 4>,
        /// The cubic centre.
        c: TwoSidedPower<DVec3, 4>,
    },
}

/// One segment of the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSegment {
    /// `l`, 1-based.
    pub segment: usize,
    /// The curves evaluated.
    pub curve: SegmentCurve,
    /// The quaternion control points `B_0..B_4` (of the fallback, elevated, when failing).
    pub q_bezier: [DVec4; 5],
    /// The translation control points `W_0..W_7` of (4), for solved segments.
    pub w_bezier: Option<[DVec3; 8]>,
    /// Why the segment has no admissible solution, if it has none.
    pub failure: Option<SegmentFailure>,
    /// The data-parameter map of the segment.
    pub time_map: TimeMap,
}

impl MotionSegment {
    /// Whether this segment is the display fallback of a failing segment.
    pub fn is_fallback(&self) -> bool {
        matches!(self.curve, SegmentCurve::Fallback { .. })
    }

    /// Pose at local parameter `t` in `[0, 1]`.
    #[inline]
    pub fn pose(&self, t: f64) -> Pose {
        match &self.curve {
            SegmentCurve::Exact { q, w } => {
                // One division and one square root: the centre is w / r and the unit quaternion
                // q / sqrt(r), with r = |q|^2.
                let qv = q.eval(t);
                let inv = 1.0 / qv.length_squared();
                let s = inv.sqrt();
                Pose {
                    rotation: DQuat::from_xyzw(qv.y * s, qv.z * s, qv.w * s, qv.x * s),
                    translation: w.eval(t) * inv,
                }
            }
            SegmentCurve::Fallback { q, c } => Pose { rotation: to_dquat(q.eval(t)), translation: c.eval(t) },
        }
    }

    /// Pose and velocities with respect to `t`.
    pub fn pose_velocity(&self, t: f64) -> PoseVelocity {
        match &self.curve {
            SegmentCurve::Exact { q, w } => {
                let (qv, dq) = q.eval_d1(t);
                let r = qv.length_squared();
                let dr = 2.0 * qv.dot(dq);
                let (wv, dw) = w.eval_d1(t);
                let c = wv / r;
                PoseVelocity {
                    pose: Pose { rotation: to_dquat(qv), translation: c },
                    linear: (dw - c * dr) / r,
                    angular: angular_velocity(qv, dq),
                }
            }
            SegmentCurve::Fallback { q, c } => {
                let (qv, dq) = q.eval_d1(t);
                let (cv, dc) = c.eval_d1(t);
                PoseVelocity {
                    pose: Pose { rotation: to_dquat(qv), translation: cv },
                    linear: dc,
                    angular: angular_velocity(qv, dq),
                }
            }
        }
    }

    /// The smallest `r = |q|^2` of a solved segment on `[0, 1]`, and where: `(t, r)`; `None`
    /// for a fallback (whose quaternion is renormalised and whose centre is not divided by `r`).
    ///
    /// The centre `c = w / r` of (4) and every point trajectory carry the factor `1 / r`: where
    /// `r` dips far below the ends' 1, the rational motion nears a pole — the centre rushes away
    /// and back, the rotation turns fast. Algorithm 1's bisector rule makes such dips on smooth
    /// data (down to `1e-8` on the benchmark motions). `r` is a polynomial of degree 8; its
    /// minimum is the smallest of 65 equally spaced samples, refined by golden-section search on
    /// the two intervals beside it to `1e-9` in `t` (a dip narrower than the sample spacing
    /// can be missed: this is a diagnostic, not a certificate).
    pub fn norm_minimum(&self) -> Option<(f64, f64)> {
        let SegmentCurve::Exact { q, .. } = &self.curve else { return None };
        Some(norm_minimum(q))
    }

    /// The exact trajectory of body point `p_hat` over this segment (solved segments only).
    pub fn trajectory(&self, p_hat: DVec3) -> Option<RationalBezier8> {
        self.w_bezier.map(|w| RationalBezier8::body_point(&self.q_bezier, &w, p_hat))
    }
}

/// The rigid-body motion of a project.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// The data interpolated ([`Motion::data`]).
    data: Prepared,
    /// The spherical solve, segment by segment ([`Motion::spherical`]).
    spherical: SphericalSpline,
    /// The segments' curves (read through [`Motion::segments`]: the SIMD layout `kernels` is
    /// derived from them).
    segments: Vec<MotionSegment>,
    /// Playback time `= time_scale * s_data + time_offset`.
    time_scale: f64,
    /// See `time_scale`.
    time_offset: f64,
    /// `segments[l - 1]`'s curves in the SIMD layout, for solved segments (derived from
    /// `segments` in [`Motion::from_parts`]).
    kernels: Vec<Option<PoseKernel>>,
}

impl Motion {
    /// Builds the motion of a project.
    ///
    /// # Errors
    /// [`InputError`] when the project cannot be interpolated at all (see
    /// [`Project::validate`]). Segments without an admissible solution are not errors: they are
    /// reported per segment (`MotionSegment::failure`) and shown with a fallback.
    pub fn new(project: &Project) -> Result<Self, InputError> {
        let mut data = Prepared::new(project)?;
        let choices: Vec<_> =
            (1..data.len()).map(|l| project.explicit_root_choice(l).unwrap_or_else(|| data.root_choice(l))).collect();
        let choice = |l: usize| choices[l - 1];
        let mut spherical = SphericalSpline::solve(&data, choice);
        if project.algorithm1 && project.u3_rule == U3Mode::Repair {
            crate::repair::repair(&mut data, &mut spherical, choice);
        }
        Ok(Self::from_parts(data, spherical))
    }

    /// Assembles a motion from prepared data and a spherical solve of those data.
    pub fn from_parts(data: Prepared, spherical: SphericalSpline) -> Self {
        let n = data.len() - 1;
        let (p0, p1) = (data.param[0], data.param[n]);
        let (t0, t1) = (data.times[0], data.times[n]);
        let time_scale = if p1 > p0 { (t1 - t0) / (p1 - p0) } else { 1.0 };
        let time_offset = t0 - time_scale * p0;
        let one = |seg: &crate::spline::SphericalSegment| -> MotionSegment {
            let l = seg.segment;
            let (s0, s1) = (data.param[l - 1], data.param[l]);
            match seg.candidate() {
                Some(cand) => {
                    let ends = [l - 1, l].map(|i| [data.c[i], data.f[i], data.f2[i], data.f3[i]]);
                    let w = translation_control_points(cand, &ends);
                    MotionSegment {
                        segment: l,
                        curve: SegmentCurve::Exact {
                            q: TwoSidedPower::from_bezier(&cand.control_points),
                            w: TwoSidedPower::from_bezier(&w),
                        },
                        q_bezier: cand.control_points,
                        w_bezier: Some(w),
                        failure: None,
                        time_map: TimeMap::new(s0, s1, &cand.phi),
                    }
                }
                None => fallback(&data, l, seg.status().err()),
            }
        };
        // The SIMD layout of a segment's curves, made with the segment (not in a second pass
        // over them all, which would read them back from memory).
        let with_kernel = |seg: &crate::spline::SphericalSegment| -> (MotionSegment, Option<PoseKernel>) {
            let m = one(seg);
            let k = match &m.curve {
                SegmentCurve::Exact { q, w } => Some(PoseKernel::new(q, w)),
                SegmentCurve::Fallback { .. } => None,
            };
            (m, k)
        };
        // Independent per segment: on all cores for long motions (see spline::PARALLEL_FROM).
        let (segments, kernels): (Vec<MotionSegment>, Vec<Option<PoseKernel>>) = if crate::spline::parallel(n) {
            use rayon::prelude::*;
            spherical.segments.par_iter().map(with_kernel).unzip()
        } else {
            let mut segments = Vec::with_capacity(n);
            let mut kernels = Vec::with_capacity(n);
            for seg in &spherical.segments {
                let (m, k) = with_kernel(seg);
                segments.push(m);
                kernels.push(k);
            }
            (segments, kernels)
        };
        Motion { data, spherical, segments, time_scale, time_offset, kernels }
    }

    /// The data interpolated: keyframes normalised and sign-aligned, with every derivative
    /// datum given or estimated (read-only: the segments are derived from them).
    pub fn data(&self) -> &Prepared {
        &self.data
    }

    /// The spherical solve, segment by segment (the analysis of Section 4 behind each segment).
    pub fn spherical(&self) -> &SphericalSpline {
        &self.spherical
    }

    /// Playback time per unit of the data parameter: time `= time_scale() * s + time_offset()`.
    pub fn time_scale(&self) -> f64 {
        self.time_scale
    }

    /// See [`Motion::time_scale`].
    pub fn time_offset(&self) -> f64 {
        self.time_offset
    }

    /// The segments' curves, `segments()[l - 1]` for segment `l`.
    pub fn segments(&self) -> &[MotionSegment] {
        &self.segments
    }

    /// The number of segments `N`.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// Whether every segment has an admissible G^3 solution.
    pub fn all_admissible(&self) -> bool {
        self.segments.iter().all(|s| s.failure.is_none())
    }

    /// The pose at spline parameter `s` in `[0, N]` (clamped).
    ///
    /// On x86_64 CPUs with AVX2 and FMA the solved segments are evaluated by
    /// [`PoseKernel::pose_fma`], elsewhere by [`MotionSegment::pose`]; both agree to rounding.
    #[inline]
    pub fn pose(&self, s: f64) -> Pose {
        #[cfg(target_arch = "x86_64")]
        if has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked at run time).
            return unsafe { self.pose_fma(s) };
        }
        let (l, t) = locate(s, self.segments.len());
        self.segments[l - 1].pose(t)
    }

    /// [`Motion::pose`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn pose_fma(&self, s: f64) -> Pose {
        let (i, side, x) = locate_half(s, self.segments.len());
        match &self.kernels[i] {
            Some(k) => k.pose_fma_half(side, x),
            None => self.segments[i].pose(if side == 0 { x } else { 1.0 - x }),
        }
    }

    /// [`Motion::pose_fma`] into `out`: each arm stores its pose directly (in a loop, a shared
    /// temporary costs a copy, 10–20% of a batch).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn write_pose_fma(&self, s: f64, out: &mut Pose) {
        let (i, side, x) = locate_half(s, self.segments.len());
        match &self.kernels[i] {
            Some(k) => *out = k.pose_fma_half(side, x),
            None => *out = self.segments[i].pose(if side == 0 { x } else { 1.0 - x }),
        }
    }

    /// Poses at many parameters into `out` (`out.len()` must equal `params.len()`; extra
    /// entries of the longer one are ignored).
    pub fn poses(&self, params: &[f64], out: &mut [Pose]) {
        #[cfg(target_arch = "x86_64")]
        if has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked at run time).
            return unsafe { self.poses_fma(params, out) };
        }
        let n = self.segments.len();
        for (s, o) in params.iter().zip(out.iter_mut()) {
            let (l, t) = locate(*s, n);
            *o = self.segments[l - 1].pose(t);
        }
    }

    /// [`Motion::poses`] compiled for AVX2 and FMA (the kernel inlined into the loop).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn poses_fma(&self, params: &[f64], out: &mut [Pose]) {
        for (s, o) in params.iter().zip(out.iter_mut()) {
            self.write_pose_fma(*s, o);
        }
    }

    /// The pose and velocities with respect to the spline parameter.
    pub fn pose_velocity(&self, s: f64) -> PoseVelocity {
        let (l, t) = locate(s, self.segments.len());
        self.segments[l - 1].pose_velocity(t)
    }

    /// The time range `[t_0, t_N]` in seconds.
    pub fn time_range(&self) -> (f64, f64) {
        (self.data.times[0], self.data.times[self.data.len() - 1])
    }

    /// The spline parameter at time `time` (clamped to the time range).
    pub fn param_at_time(&self, time: f64) -> f64 {
        let s = (time - self.time_offset) / self.time_scale;
        let p = &self.data.param;
        let n = self.segments.len();
        if !(s > p[0]) {
            return 0.0;
        }
        if !(s < p[n]) {
            return n as f64;
        }
        let l = self.segment_of(s, 1);
        let map = &self.segments[l - 1].time_map;
        #[cfg(target_arch = "x86_64")]
        if has_avx2_fma() {
            // SAFETY: the CPU has FMA (checked at run time).
            return (l - 1) as f64 + unsafe { map.invert_fma(s) };
        }
        (l - 1) as f64 + map.invert(s)
    }

    /// Poses at many times (seconds) into `out`. Times in increasing order are served fastest
    /// (the segment is searched from the previous one); any order is correct.
    pub fn poses_at_times(&self, times: &[f64], out: &mut [Pose]) {
        #[cfg(target_arch = "x86_64")]
        if has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked at run time).
            return unsafe { self.poses_at_times_fma(times, out) };
        }
        self.poses_at_times_with(times, out, |seg, s| seg.time_map.invert(s), |l, t| self.segments[l - 1].pose(t));
    }

    /// [`Motion::poses_at_times`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn poses_at_times_fma(&self, times: &[f64], out: &mut [Pose]) {
        self.poses_at_times_with(
            times,
            out,
            // Inlined here, where FMA is enabled.
            |seg, s| seg.time_map.invert_fused_inline(s),
            |l, t| match &self.kernels[l - 1] {
                Some(k) => k.pose_fma(t),
                None => self.segments[l - 1].pose(t),
            },
        );
    }

    /// The loop of [`Motion::poses_at_times`] with the inversion and pose evaluation given.
    #[inline(always)]
    fn poses_at_times_with(
        &self,
        times: &[f64],
        out: &mut [Pose],
        invert: impl Fn(&MotionSegment, f64) -> f64,
        pose: impl Fn(usize, f64) -> Pose,
    ) {
        let p = &self.data.param;
        let n = self.segments.len();
        let mut l = 1;
        for (time, o) in times.iter().zip(out.iter_mut()) {
            let s = (time - self.time_offset) / self.time_scale;
            if !(s > p[0]) {
                *o = pose(1, 0.0);
                continue;
            }
            if !(s < p[n]) {
                *o = pose(n, 1.0);
                continue;
            }
            // Times in order stay in one segment for many poses: that test is inlined, the search
            // is not.
            if !(p[l - 1] <= s && s < p[l]) {
                l = self.segment_of(s, l);
            }
            *o = pose(l, invert(&self.segments[l - 1], s));
        }
    }

    /// The segment `l` with `p[l-1] <= s < p[l]` for a data parameter `s` strictly inside
    /// `(p[0], p[N])`: a few steps from `hint` (the previous answer, for times in order), then
    /// a few from the guess of equally spaced keyframes, then a binary search.
    #[inline]
    fn segment_of(&self, s: f64, hint: usize) -> usize {
        let p = &self.data.param;
        let n = self.segments.len();
        let inside = |l: usize| p[l - 1] <= s && s < p[l];
        let walk = |mut l: usize| {
            for _ in 0..4 {
                if inside(l) {
                    break;
                }
                l = if s < p[l - 1] { l - 1 } else { l + 1 };
            }
            l
        };
        let l = walk(hint.clamp(1, n));
        if inside(l) {
            return l;
        }
        let guess = ((s - p[0]) / (p[n] - p[0]) * n as f64) as usize + 1;
        let l = walk(guess.clamp(1, n));
        if inside(l) {
            return l;
        }
        p.partition_point(|&x| x <= s).clamp(1, n)
    }

    /// The time of spline parameter `s`.
    pub fn time_at_param(&self, s: f64) -> f64 {
        let (l, t) = locate(s, self.segments.len());
        self.time_scale * self.segments[l - 1].time_map.eval(t).0 + self.time_offset
    }

    /// The pose at a time in seconds.
    pub fn pose_at_time(&self, time: f64) -> Pose {
        self.pose(self.param_at_time(time))
    }

    /// The pose and velocities with respect to time (seconds).
    pub fn pose_velocity_at_time(&self, time: f64) -> PoseVelocity {
        let s = self.param_at_time(time);
        let (l, t) = locate(s, self.segments.len());
        let seg = &self.segments[l - 1];
        let v = seg.pose_velocity(t);
        // d/dtime = d/dt / (dtime/dt), dtime/dt = time_scale * sigma'(t).
        let rate = self.time_scale * seg.time_map.eval(t).1;
        PoseVelocity { pose: v.pose, linear: v.linear / rate, angular: v.angular / rate }
    }
}

/// The smallest `|q(t)|^2` on `[0, 1]` and where, `(t, value)`: the smallest of 65 equally
/// spaced samples, refined by golden-section search on the two intervals beside it to `1e-9` in
/// `t` (see [`MotionSegment::norm_minimum`]).
pub fn norm_minimum(q: &TwoSidedPower<DVec4, 5>) -> (f64, f64) {
    let r = |t: f64| q.eval(t).length_squared();
    const SAMPLES: usize = 64;
    let (mut best_t, mut best) = (0.0, r(0.0));
    for i in 1..=SAMPLES {
        let t = i as f64 / SAMPLES as f64;
        let v = r(t);
        if v < best {
            (best_t, best) = (t, v);
        }
    }
    let h = 1.0 / SAMPLES as f64;
    let (mut a, mut b) = ((best_t - h).max(0.0), (best_t + h).min(1.0));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (r(x1), r(x2));
    while b - a > 1e-9 {
        if f1 < f2 {
            (b, x2, f2) = (x2, x1, f1);
            x1 = b - g * (b - a);
            f1 = r(x1);
        } else {
            (a, x1, f1) = (x1, x2, f2);
            x2 = a + g * (b - a);
            f2 = r(x2);
        }
    }
    let (t, v) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
    if v < best { (t, v) } else { (best_t, best) }
}

/// The smallest `|q|^2` over `[0, 1]` of the quartic with control points `b` ([`norm_minimum`]).
pub fn smallest_norm_squared(b: &[DVec4; 5]) -> f64 {
    norm_minimum(&TwoSidedPower::from_bezier(b)).1
}

/// Below this smallest `|q|^2` on a segment the motion nears a pole: the centre and the point
/// trajectories are amplified more than 100 times there. Reports warn about it, and the repair
/// mode treats such a segment like a failing one.
pub const NORM_WARNING: f64 = 1e-2;

/// Below this smallest `|q|^2` on a segment the centre `w / |q|^2` and the point trajectories are
/// amplified more than 4 times there, and the motion bends away from the keyframes: the editor
/// and `g3motion check` warn (never green). The default pipeline from poses keeps every segment
/// above it (`tests/poses_alone.rs`).
pub const NORM_CAUTION: f64 = 0.25;

/// The display fallback of segment `l`: cubic Hermite curves with the data's first derivatives,
/// scaled to the segment's data-parameter length.
fn fallback(data: &Prepared, l: usize, failure: Option<SegmentFailure>) -> MotionSegment {
    let h = data.param[l] - data.param[l - 1];
    let qb = [data.q[l - 1], data.q[l - 1] + data.u[l - 1] * (h / 3.0), data.q[l] - data.u[l] * (h / 3.0), data.q[l]];
    let cb = [data.c[l - 1], data.c[l - 1] + data.f[l - 1] * (h / 3.0), data.c[l] - data.f[l] * (h / 3.0), data.c[l]];
    let q4: [DVec4; 5] = bezier::elevate(&qb).try_into().unwrap_or([data.q[l - 1]; 5]);
    MotionSegment {
        segment: l,
        curve: SegmentCurve::Fallback { q: TwoSidedPower::from_bezier(&qb), c: TwoSidedPower::from_bezier(&cb) },
        q_bezier: q4,
        w_bezier: None,
        failure,
        time_map: TimeMap::linear(data.param[l - 1], data.param[l]),
    }
}
