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
use crate::timing::{Inversion, TimeMap};
use crate::trajectory::RationalBezier8;
use crate::translation::translation_control_points;
use glam::{DQuat, DVec3, DVec4};

/// The body of [`Motion::poses_at_times_fma`] and [`Motion::poses_at_times_avx512`]: one source,
/// compiled for two sets of target features, each with its module of the four-lane inversion.
#[cfg(target_arch = "x86_64")]
macro_rules! poses_at_times_body {
    ($this:ident, $times:ident, $out:ident, $lanes:path) => {{
        use $lanes as lanes;
        let (times, out): (&[f64], &mut [Pose]) = ($times, $out);
        use std::arch::x86_64::*;
        let m = times.len().min(out.len());
        let (times, out) = (&times[..m], &mut out[..m]);
        let p = &$this.data.param;
        let inv_scale = 1.0 / $this.time_scale;
        let (offset, scale) = (_mm256_set1_pd($this.time_offset), _mm256_set1_pd(inv_scale));
        let mut l = 1;
        let mut seg = [0usize; BLOCK];
        let mut side = [0usize; BLOCK];
        let mut xs = [0.0f64; BLOCK];
        for (tb, ob) in times.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            let mut groups = tb.chunks_exact(4);
            let mut k = 0;
            for t4 in &mut groups {
                // SAFETY: `t4` holds four readable `f64`.
                let sv = _mm256_mul_pd(_mm256_sub_pd(unsafe { _mm256_loadu_pd(t4.as_ptr()) }, offset), scale);
                // The four data parameters one by one, for the scalar paths (rare).
                let lanes_of = |sv| {
                    let mut s = [0.0; 4];
                    // SAFETY: `s` is four writable `f64`.
                    unsafe { _mm256_storeu_pd(s.as_mut_ptr(), sv) };
                    s
                };
                let inside = _mm256_and_pd(
                    _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_set1_pd(p[l - 1]), sv),
                    _mm256_cmp_pd::<_CMP_LT_OQ>(sv, _mm256_set1_pd(p[l])),
                );
                if _mm256_movemask_pd(inside) == 0b1111 {
                    let map = &$this.segments[l - 1].time_map;
                    let (sides, xv, certified) = lanes::locate4(map, sv);
                    // Through a small array lane by lane: measured faster than one vector store
                    // into `xs` (which the poses read back 8 bytes at a time).
                    let mut x = [0.0; 4];
                    // SAFETY: `x` is four writable `f64`.
                    unsafe { _mm256_storeu_pd(x.as_mut_ptr(), xv) };
                    for j in 0..4 {
                        (seg[k + j], side[k + j], xs[k + j]) = (l - 1, (sides >> j & 1) as usize, x[j]);
                    }
                    // Rare (one lane in a few hundred): tested once per group, as a branch taken
                    // seldom is predicted well.
                    if certified != 0b1111 {
                        let s = lanes_of(sv);
                        for j in (0..4).filter(|j| certified >> j & 1 == 0) {
                            let inv = map.locate_with::<true>(s[j]);
                            (side[k + j], xs[k + j]) = (inv.side, inv.x);
                        }
                    }
                } else {
                    $this.locate_group_slowly(
                        lanes_of(sv),
                        &mut l,
                        &mut seg[k..k + 4],
                        &mut side[k..k + 4],
                        &mut xs[k..k + 4],
                    );
                }
                k += 4;
            }
            for time in groups.remainder() {
                let (i, inv) = $this.locate_param::<true>($this.data_param(*time, inv_scale), &mut l);
                (seg[k], side[k], xs[k]) = (i, inv.side, inv.x);
                k += 1;
            }
            for (j, o) in ob.iter_mut().enumerate() {
                let inv = Inversion { side: side[j], x: xs[j], steps: 0, certified: true };
                $this.write_at_inversion_fma(seg[j], inv, o);
            }
        }
    }};
}

/// Whether this CPU has AVX-512F and AVX-512VL (checked once, then a cached load).
#[cfg(target_arch = "x86_64")]
#[inline]
fn has_avx512() -> bool {
    std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx512vl")
}

/// Times per block of [`Motion::poses_at_times`] on AVX2/FMA CPUs (located first, then posed).
const BLOCK: usize = 32;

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
    /// The G^3 interpolant: `q` quartic and `w` of degree 7, their power coefficients from either
    /// end in the SIMD layout of the pose kernel — the one copy of them, evaluated by
    /// [`PoseKernel::pose_fma_half`] on CPUs with AVX2 and FMA and by [`PoseKernel::eval_q`] and
    /// [`PoseKernel::eval_w`] elsewhere; [`PoseKernel::q`] and [`PoseKernel::w`] give them as
    /// [`TwoSidedPower`].
    Exact(PoseKernel),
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
            SegmentCurve::Exact(k) => {
                // One division and one square root: the centre is w / r and the unit quaternion
                // q / sqrt(r), with r = |q|^2.
                let qv = k.eval_q(t);
                let inv = 1.0 / qv.length_squared();
                let s = inv.sqrt();
                Pose {
                    rotation: DQuat::from_xyzw(qv.y * s, qv.z * s, qv.w * s, qv.x * s),
                    translation: k.eval_w(t) * inv,
                }
            }
            SegmentCurve::Fallback { q, c } => Pose { rotation: to_dquat(q.eval(t)), translation: c.eval(t) },
        }
    }

    /// Pose and velocities with respect to `t`.
    pub fn pose_velocity(&self, t: f64) -> PoseVelocity {
        match &self.curve {
            SegmentCurve::Exact(k) => {
                let (qv, dq) = k.eval_q_d1(t);
                let r = qv.length_squared();
                let dr = 2.0 * qv.dot(dq);
                let (wv, dw) = k.eval_w_d1(t);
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
        let SegmentCurve::Exact(k) = &self.curve else { return None };
        Some(norm_minimum(&k.q()))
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
    /// The segments' curves (read through [`Motion::segments`]).
    segments: Vec<MotionSegment>,
    /// Playback time `= time_scale * s_data + time_offset`.
    time_scale: f64,
    /// See `time_scale`.
    time_offset: f64,
}

impl Motion {
    /// Builds the motion of a project.
    ///
    /// # Errors
    /// [`InputError`] when the project cannot be interpolated at all (see
    /// [`Project::validate`]). Segments without an admissible solution are not errors: they are
    /// reported per segment (`MotionSegment::failure`) and shown with a fallback.
    pub fn new(project: &Project) -> Result<Self, InputError> {
        // Algorithm 1's frames (6), shared with the solve (the same Q and U).
        let (mut data, frames) = Prepared::new_sharing(project)?;
        // The project names root choices by keyframe interval; an interval with an inner knot
        // has two segments, each the spline's own ([`crate::inner_knots`]).
        let explicit = |l: usize| {
            let iv = data.interval_of(l);
            (data.segments_of(iv).count() == 1).then(|| project.explicit_root_choice(iv)).flatten()
        };
        let choices: Vec<_> = (1..data.len()).map(|l| explicit(l).unwrap_or_else(|| data.root_choice(l))).collect();
        let choice = |l: usize| choices[l - 1];
        let mut spherical = SphericalSpline::solve_framed(&data, choice, frames.as_ref());
        drop(frames);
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
                        curve: SegmentCurve::Exact(PoseKernel::from_bezier(&cand.control_points, &w)),
                        q_bezier: cand.control_points,
                        w_bezier: Some(w),
                        failure: None,
                        time_map: TimeMap::new(s0, s1, &cand.phi),
                    }
                }
                None => fallback(&data, l, seg.status().err()),
            }
        };
        // Independent per segment: on all cores for long motions (see spline::PARALLEL_FROM).
        let segments: Vec<MotionSegment> = if crate::spline::parallel(n) {
            use rayon::prelude::*;
            spherical.segments.par_iter().map(one).collect()
        } else {
            let mut segments = Vec::with_capacity(n);
            segments.extend(spherical.segments.iter().map(one));
            segments
        };
        Motion { data, spherical, segments, time_scale, time_offset }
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

    /// The pose at the project's keyframe `i` (at its knot, [`Prepared::keyframe_knot`]).
    ///
    /// # Panics
    /// If `i` is not a keyframe of the project.
    pub fn keyframe_pose(&self, i: usize) -> Pose {
        self.pose(self.data.keyframe_knot[i] as f64)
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
        let seg = &self.segments[i];
        match &seg.curve {
            SegmentCurve::Exact(k) => k.pose_fma_half(side, x),
            SegmentCurve::Fallback { .. } => seg.pose(if side == 0 { x } else { 1.0 - x }),
        }
    }

    /// [`Motion::pose_fma`] into `out`: each arm stores its pose directly (in a loop, a shared
    /// temporary costs a copy, 10–20% of a batch).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn write_pose_fma(&self, s: f64, out: &mut Pose) {
        let (i, side, x) = locate_half(s, self.segments.len());
        let seg = &self.segments[i];
        match &seg.curve {
            SegmentCurve::Exact(k) => *out = k.pose_fma_half(side, x),
            SegmentCurve::Fallback { .. } => *out = seg.pose(if side == 0 { x } else { 1.0 - x }),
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

    /// The data parameter of a time: `(time - time_offset) * (1 / time_scale)`, the one formula of
    /// every time path (so that a single pose and a batch agree bit for bit).
    #[inline(always)]
    fn data_param(&self, time: f64, inv_scale: f64) -> f64 {
        (time - self.time_offset) * inv_scale
    }

    /// The segment index `i` (segment `i + 1`) of data parameter `s` and the inversion of its time
    /// map there ([`TimeMap::locate`]), searched from `hint` (a segment `l`, updated); `s` before
    /// the first keyframe (or NaN) gives the start, from the last keyframe on the end.
    #[inline(always)]
    fn locate_param<const FMA: bool>(&self, s: f64, hint: &mut usize) -> (usize, Inversion) {
        let p = &self.data.param;
        let n = self.segments.len();
        let end = |side| Inversion { side, x: 0.0, steps: 0, certified: true };
        if !(s >= p[0]) {
            return (0, end(0));
        }
        if !(s < p[n]) {
            return (n - 1, end(1));
        }
        let mut l = *hint;
        // Times in order stay in one segment for many poses: that test is inlined, the search is
        // not.
        if !(p[l - 1] <= s && s < p[l]) {
            l = self.segment_of(s, l);
            *hint = l;
        }
        (l - 1, self.segments[l - 1].time_map.locate_with::<FMA>(s))
    }

    /// The pose of segment index `i` at an inversion's half and `x`, portable.
    #[inline(always)]
    fn pose_at_inversion(&self, i: usize, inv: Inversion) -> Pose {
        self.segments[i].pose(inv.t())
    }

    /// [`Motion::pose_at_inversion`] with the AVX2/FMA kernel for solved segments, into `out`: each
    /// arm stores its pose directly (a shared temporary is copied by overlapping moves that defeat
    /// store forwarding: a third of a batch's time).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn write_at_inversion_fma(&self, i: usize, inv: Inversion, out: &mut Pose) {
        let seg = &self.segments[i];
        match &seg.curve {
            SegmentCurve::Exact(k) => *out = k.pose_fma_half(inv.side, inv.x),
            SegmentCurve::Fallback { .. } => *out = seg.pose(inv.t()),
        }
    }

    /// The spline parameter at time `time` (clamped to the time range): the segment's time map
    /// inverted to [`crate::timing::INVERSE_BOUND`] in its local parameter (see
    /// [`TimeMap::locate`]), then `l - 1 + t` (which rounds to an ulp of `l`).
    pub fn param_at_time(&self, time: f64) -> f64 {
        let s = self.data_param(time, 1.0 / self.time_scale);
        let mut hint = 1;
        #[cfg(target_arch = "x86_64")]
        if has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked at run time).
            let (i, inv) = unsafe { self.locate_param_fma(s, &mut hint) };
            return i as f64 + inv.t();
        }
        let (i, inv) = self.locate_param::<false>(s, &mut hint);
        i as f64 + inv.t()
    }

    /// [`Motion::locate_param`] compiled with FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn locate_param_fma(&self, s: f64, hint: &mut usize) -> (usize, Inversion) {
        self.locate_param::<true>(s, hint)
    }

    /// Poses at many times (seconds) into `out` (`out.len()` must equal `times.len()`; extra
    /// entries of the longer one are ignored). Times in increasing order are served fastest (the
    /// segment is searched from the previous one); any order is correct. Each pose equals
    /// [`Motion::pose_at_time`] of its time bit for bit.
    pub fn poses_at_times(&self, times: &[f64], out: &mut [Pose]) {
        #[cfg(target_arch = "x86_64")]
        if has_avx2_fma() {
            if has_avx512() {
                // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL (checked at run time).
                return unsafe { self.poses_at_times_avx512(times, out) };
            }
            // SAFETY: the CPU has AVX2 and FMA (checked at run time).
            return unsafe { self.poses_at_times_fma(times, out) };
        }
        let inv_scale = 1.0 / self.time_scale;
        let mut l = 1;
        for (time, o) in times.iter().zip(out.iter_mut()) {
            let (i, inv) = self.locate_param::<false>(self.data_param(*time, inv_scale), &mut l);
            *o = self.pose_at_inversion(i, inv);
        }
    }

    /// [`Motion::poses_at_times`] with AVX2 and FMA, in blocks of [`BLOCK`] times: first every time
    /// of the block is located (segment, half, `x`), four at a time — when the four fall in the
    /// current segment, [`TimeMap::locate4_fma`] inverts its map in the lanes of one register (a
    /// lane it does not certify is located again by the scalar path), otherwise each takes the
    /// scalar path — then the block's poses are evaluated by the kernels. The two passes keep the
    /// inversion's long chain of dependent operations apart from the kernel's, so that the
    /// processor overlaps many of each (interleaved per pose they would fill its reorder window).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn poses_at_times_fma(&self, times: &[f64], out: &mut [Pose]) {
        poses_at_times_body!(self, times, out, crate::timing::lanes_avx2)
    }

    /// [`Motion::poses_at_times_fma`] compiled with AVX-512 (F and VL) as well, for CPUs that have
    /// it: the same 256-bit operations, with AVX-512's 32 vector registers and embedded broadcasts
    /// (a coefficient's load folds into its multiply-add) — the same results, bit for bit, in fewer
    /// instructions.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
    fn poses_at_times_avx512(&self, times: &[f64], out: &mut [Pose]) {
        poses_at_times_body!(self, times, out, crate::timing::lanes_avx512)
    }

    /// The batch path's group of four data parameters that are not all in segment `l`: when times
    /// in order cross a knot (the first lanes in `l`, the others in `l + 1`), each segment's lanes
    /// are located four at a time by its map (the lanes of the other discarded), and `l` moves on;
    /// otherwise each lane takes the scalar path. The same results as the scalar path, bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline(never)]
    fn locate_group_slowly(&self, s: [f64; 4], l: &mut usize, seg: &mut [usize], side: &mut [usize], xs: &mut [f64]) {
        use std::arch::x86_64::*;
        let p = &self.data.param;
        let n = self.segments.len();
        let lanes_in = |l: usize| (0..4).fold(0u32, |m, j| m | u32::from(p[l - 1] <= s[j] && s[j] < p[l]) << j);
        let here = lanes_in(*l);
        if here != 0 && *l < n && here | lanes_in(*l + 1) == 0b1111 {
            // SAFETY: `s` is four readable `f64`.
            let sv = unsafe { _mm256_loadu_pd(s.as_ptr()) };
            for (l, mask) in [(*l, here), (*l + 1, 0b1111 & !here)] {
                let map = &self.segments[l - 1].time_map;
                let (sides, xv, certified) = crate::timing::lanes_avx2::locate4(map, sv);
                let mut x = [0.0; 4];
                // SAFETY: `x` is four writable `f64`.
                unsafe { _mm256_storeu_pd(x.as_mut_ptr(), xv) };
                for j in (0..4).filter(|j| mask >> j & 1 == 1) {
                    let inv = if certified >> j & 1 == 1 {
                        Inversion { side: (sides >> j & 1) as usize, x: x[j], steps: 0, certified: true }
                    } else {
                        map.locate_with::<true>(s[j])
                    };
                    (seg[j], side[j], xs[j]) = (l - 1, inv.side, inv.x);
                }
            }
            *l += 1;
            return;
        }
        for j in 0..4 {
            let (i, inv) = self.locate_param::<true>(s[j], l);
            (seg[j], side[j], xs[j]) = (i, inv.side, inv.x);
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

    /// The pose at a time in seconds: the pose at the local parameter of
    /// [`Motion::param_at_time`], evaluated at the segment's half and `x` directly (as
    /// [`Motion::poses_at_times`] does, bit for bit).
    pub fn pose_at_time(&self, time: f64) -> Pose {
        let s = self.data_param(time, 1.0 / self.time_scale);
        let mut hint = 1;
        #[cfg(target_arch = "x86_64")]
        if has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA (checked at run time).
            return unsafe { self.pose_at_time_fma(s, &mut hint) };
        }
        let (i, inv) = self.locate_param::<false>(s, &mut hint);
        self.pose_at_inversion(i, inv)
    }

    /// [`Motion::pose_at_time`] compiled for AVX2 and FMA, from the data parameter.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn pose_at_time_fma(&self, s: f64, hint: &mut usize) -> Pose {
        let (i, inv) = self.locate_param::<true>(s, hint);
        let mut out = Pose::default();
        self.write_at_inversion_fma(i, inv, &mut out);
        out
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

#[cfg(test)]
mod time_tests {
    use super::*;

    /// Both SIMD builds of `poses_at_times` (whichever this CPU does not dispatch to is tested here)
    /// give the single pose by time bit for bit, on a motion with strongly curved time maps and on
    /// one of affine maps, in order and scrambled (segments change within groups of four).
    #[test]
    #[allow(clippy::unwrap_used)]
    fn every_batch_build_equals_the_single_pose() {
        #[cfg(target_arch = "x86_64")]
        {
            if !has_avx2_fma() {
                return;
            }
            let p = crate::examples::smooth_motion_project(80, 0.5, 50.0);
            let alone = Project {
                keyframes: p
                    .keyframes
                    .iter()
                    .map(|k| crate::project::Keyframe { time: k.time, ..crate::project::Keyframe::pose(k.q, k.c) })
                    .collect(),
                ..Project::default()
            };
            for m in [Motion::new(&p).unwrap(), Motion::new(&alone).unwrap()] {
                let (t0, t1) = m.time_range();
                let mut times: Vec<f64> = (0..=4003).map(|i| t0 - 0.3 + (t1 - t0 + 0.6) * i as f64 / 4003.0).collect();
                for pass in 0..2 {
                    let single: Vec<Pose> = times.iter().map(|t| m.pose_at_time(*t)).collect();
                    let mut out = vec![Pose::default(); times.len()];
                    // SAFETY: AVX2 and FMA checked above.
                    unsafe { m.poses_at_times_fma(&times, &mut out) };
                    assert_eq!(out, single, "AVX2 build, pass {pass}");
                    if has_avx512() {
                        // SAFETY: AVX-512F and AVX-512VL checked on the line above.
                        unsafe { m.poses_at_times_avx512(&times, &mut out) };
                        assert_eq!(out, single, "AVX-512 build, pass {pass}");
                    }
                    times.sort_by(|a, b| (a * 7.3).sin().total_cmp(&(b * 7.3).sin()));
                }
            }
        }
    }
}
