//! Choosing the sample times and measuring glTF's interpolation error.
//!
//! All times here are *file* times (what the glTF input accessor holds, `f32` values widened to
//! `f64`); the source is evaluated at `file time + offset`.

use glam::{DQuat, DVec3};

use crate::{
    ExportError, ExportOptions, ExportStats, Key, Pose, PoseSource, Sampling, SpanError, TimeOrigin, TimelineSpan,
    Tolerance, blender_lerp, min_sample_spacing,
};

/// Interior test points (fractions of an interval) checked first.
const PRIMARY: [f64; 7] = [1.0 / 8.0, 2.0 / 8.0, 3.0 / 8.0, 4.0 / 8.0, 5.0 / 8.0, 6.0 / 8.0, 7.0 / 8.0];
/// Points between the primary ones, checked once those pass: an interval whose error at the
/// primary points is small only by coincidence (aliasing) fails here and is refined further.
const SECONDARY: [f64; 8] =
    [1.0 / 16.0, 3.0 / 16.0, 5.0 / 16.0, 7.0 / 16.0, 9.0 / 16.0, 11.0 / 16.0, 13.0 / 16.0, 15.0 / 16.0];
/// An interval is accepted when its measured errors are within this fraction of the tolerance:
/// the margin covers the error between test points, which are 1/16 of the interval apart.
const ACCEPT_MARGIN: f64 = 0.95;
/// Bisection depth cap per keyframe interval (2^40 sub-intervals: the `f32` time resolution stops
/// refinement long before this for any sensible duration).
const MAX_DEPTH: u32 = 40;
/// A rotation quaternion whose length is off by more than this is an error, not rounding.
const UNIT_SLACK: f64 = 1e-3;
/// Even test points per sample interval of a [`TimelineSpan`] before refinement.
const SPAN_POINTS: usize = 32;
/// Bisection depth cap of a span's test points (below the even ones).
const SPAN_DEPTH: u32 = 16;
/// Refine a span's test points until the cuboid moves less than this fraction of the largest
/// error found (or the vertex tolerance, if larger) between neighbours.
const SPAN_RESOLUTION: f64 = 0.01;
/// Timeline-limited sample intervals less than this many minimum spacings apart form one span.
const SPAN_GAP: f64 = 10.0;

/// The result of sampling.
pub(crate) struct Sampled {
    /// Keys as written, in time order, sign-continuous.
    pub keys: Vec<Key>,
    /// Measurements.
    pub stats: ExportStats,
    /// Keyframe poses (source time, exact pose), in time order; empty unless keyframe cuboids
    /// were asked for.
    pub keyframes: Vec<(f64, Pose)>,
    /// Where the fps hint's spacing kept the tolerance from being met.
    pub spans: Vec<TimelineSpan>,
}

/// Slerp between unit quaternions along the shorter arc (glTF `LINEAR` for rotations).
pub fn slerp(a: DQuat, b: DQuat, u: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    // Angle between the two unit 4-vectors, stable for small angles.
    let phi = 2.0 * (b - a).length().atan2((b + a).length());
    if phi < 1e-12 {
        return (a * (1.0 - u) + b * u).normalize();
    }
    let s = phi.sin();
    (a * (((1.0 - u) * phi).sin() / s) + b * ((u * phi).sin() / s)).normalize()
}

/// The angle of the rotation taking `a` to `b`, radians, in `[0, π]`; insensitive to sign.
pub fn rotation_angle(a: DQuat, b: DQuat) -> f64 {
    let r = a.conjugate() * b;
    2.0 * r.xyz().length().atan2(r.w.abs())
}

/// A key's rotation and translation, widened to `f64`.
pub(crate) fn key_pose(k: &Key) -> (DQuat, DVec3) {
    let [x, y, z, w] = k.rotation_xyzw.map(f64::from);
    let [tx, ty, tz] = k.translation.map(f64::from);
    (DQuat::from_xyzw(x, y, z, w), DVec3::new(tx, ty, tz))
}

/// The pose as glTF stores it (`f32`, `xyzw`).
pub(crate) fn quantize(time: f64, pose: &Pose) -> Key {
    let q = pose.rotation;
    let t = pose.translation;
    Key {
        time: time as f32,
        rotation_xyzw: [q.x as f32, q.y as f32, q.z as f32, q.w as f32],
        translation: [t.x as f32, t.y as f32, t.z as f32],
    }
}

/// Largest errors over a set of test points.
#[derive(Clone, Copy, Debug, Default)]
struct Measure {
    rot: f64,
    rot_time: f64,
    pos: f64,
    pos_time: f64,
}

impl Measure {
    fn merge(&mut self, other: &Measure) {
        if other.rot > self.rot {
            self.rot = other.rot;
            self.rot_time = other.rot_time;
        }
        if other.pos > self.pos {
            self.pos = other.pos;
            self.pos_time = other.pos_time;
        }
    }

    fn within(&self, tol: &Tolerance) -> bool {
        self.rot <= ACCEPT_MARGIN * tol.rotation_rad && self.pos <= ACCEPT_MARGIN * tol.position
    }
}

/// Evaluates the source with validation, counting, and periodic progress reports.
struct Evaluator<'a> {
    source: &'a dyn PoseSource,
    offset: f64,
    /// The source's time range: evaluation times are clamped into it (against rounding).
    range: (f64, f64),
    evaluations: usize,
    /// Fraction of the work done, in `[0, 1]`.
    done: f64,
    last_reported: f64,
    progress: &'a mut dyn FnMut(f64) -> bool,
}

impl Evaluator<'_> {
    /// The exact pose at file time `t`, normalised.
    fn pose(&mut self, t: f64) -> Result<Pose, ExportError> {
        let source_time = (t + self.offset).clamp(self.range.0, self.range.1);
        let pose = checked_pose(self.source, source_time)?;
        self.evaluations += 1;
        if self.evaluations.is_multiple_of(4096) {
            self.report()?;
        }
        Ok(pose)
    }

    fn advance(&mut self, fraction: f64) -> Result<(), ExportError> {
        self.done = (self.done + fraction).min(1.0);
        if self.done - self.last_reported >= 0.002 { self.report() } else { Ok(()) }
    }

    fn report(&mut self) -> Result<(), ExportError> {
        self.last_reported = self.done;
        if (self.progress)(self.done) { Ok(()) } else { Err(ExportError::Cancelled) }
    }

    /// glTF's interpolation between `ka` (at `ta`) and `kb` (at `tb`) against the exact pose at
    /// the given fractions of the interval.
    fn measure(&mut self, ta: f64, ka: &Key, tb: f64, kb: &Key, fractions: &[f64]) -> Result<Measure, ExportError> {
        let (qa, pa) = key_pose(ka);
        let (qb, pb) = key_pose(kb);
        let mut m = Measure { rot_time: ta, pos_time: ta, ..Measure::default() };
        for &u in fractions {
            let t = ta + u * (tb - ta);
            let exact = self.pose(t)?;
            let rot = rotation_angle(slerp(qa, qb, u), exact.rotation)
                .max(rotation_angle(blender_lerp(qa, qb, u), exact.rotation));
            let pos = pa.lerp(pb, u).distance(exact.translation);
            m.merge(&Measure { rot, rot_time: t, pos, pos_time: t });
        }
        Ok(m)
    }
}

/// `source.pose(t)`, checked for finiteness and unit length, normalised.
pub(crate) fn checked_pose(source: &dyn PoseSource, t: f64) -> Result<Pose, ExportError> {
    let pose = source.pose(t);
    let q = pose.rotation;
    let p = pose.translation;
    if !(q.is_finite() && p.is_finite()) {
        return Err(ExportError::NonFinitePose {
            time: t,
            rotation: [q.x, q.y, q.z, q.w],
            translation: [p.x, p.y, p.z],
        });
    }
    let length = q.length();
    if (length - 1.0).abs() > UNIT_SLACK {
        return Err(ExportError::NonUnitRotation { time: t, length });
    }
    Ok(Pose { rotation: q / length, translation: p })
}

/// The `f32` time grid: maps source times to file times and keeps them inside `[lo, hi]`.
struct TimeGrid {
    offset: f64,
    lo: f64,
    hi: f64,
}

impl TimeGrid {
    fn new(start: f64, end: f64, origin: TimeOrigin) -> Result<TimeGrid, ExportError> {
        if !(start.is_finite() && end.is_finite()) {
            return Err(ExportError::NonFiniteTimeRange { start, end });
        }
        if end <= start {
            return Err(ExportError::EmptyTimeRange { start, end });
        }
        let offset = match origin {
            TimeOrigin::Source => 0.0,
            TimeOrigin::Zero => start,
        };
        let (file_start, file_end) = (start - offset, end - offset);
        if file_start < 0.0 {
            return Err(ExportError::NegativeStartTime { start });
        }
        // Round the ends inwards so that the source is never evaluated outside its range.
        let lo = f32_at_least(file_start);
        let hi = f32_at_most(file_end);
        if hi <= lo {
            return Err(ExportError::EmptyTimeRange { start, end });
        }
        Ok(TimeGrid { offset, lo, hi })
    }

    /// The nearest `f32` file time for source time `t`, clamped into the range.
    fn file_time(&self, t: f64) -> f64 {
        f64::from((t - self.offset) as f32).clamp(self.lo, self.hi)
    }
}

fn f32_at_least(x: f64) -> f64 {
    let f = x as f32;
    if f64::from(f) < x { f64::from(f.next_up()) } else { f64::from(f) }
}

fn f32_at_most(x: f64) -> f64 {
    let f = x as f32;
    if f64::from(f) > x { f64::from(f.next_down()) } else { f64::from(f) }
}

/// Sorted, de-duplicated file times of the keyframes and the `extra` sample times, always
/// including both ends; with a
/// minimum spacing `min_dt > 0`, a knot closer than that to the previous one is dropped (the end
/// is kept, dropping its predecessor instead; the start always stays).
fn knot_times(
    source: &dyn PoseSource,
    extra: &[f64],
    grid: &TimeGrid,
    start: f64,
    end: f64,
    min_dt: f64,
) -> Result<Vec<f64>, ExportError> {
    let slack = 1e-9 * (start.abs() + end.abs() + (end - start));
    let inside = |t: f64| t.is_finite() && t >= start - slack && t <= end + slack;
    let mut knots = vec![grid.lo, grid.hi];
    for t in source.keyframe_times() {
        if !inside(t) {
            return Err(ExportError::KeyframeOutsideRange { time: t, start, end });
        }
        knots.push(grid.file_time(t));
    }
    for &t in extra {
        if !inside(t) {
            return Err(ExportError::SampleTimeOutsideRange { time: t, start, end });
        }
        knots.push(grid.file_time(t));
    }
    knots.sort_by(f64::total_cmp);
    knots.dedup();
    if min_dt > 0.0 {
        let mut spaced: Vec<f64> = Vec::with_capacity(knots.len());
        for &t in &knots {
            match spaced.last() {
                Some(&last) if t - last < min_dt => {
                    if t == grid.hi && spaced.len() > 1 {
                        spaced.pop();
                        spaced.push(t);
                    }
                }
                _ => spaced.push(t),
            }
        }
        if spaced.last() != Some(&grid.hi) {
            spaced.push(grid.hi);
        }
        knots = spaced;
    }
    Ok(knots)
}

/// The effective scene size: the source's, or the cuboid's diagonal when the source says 0.
fn scene_size(source: &dyn PoseSource, opts: &ExportOptions) -> Result<f64, ExportError> {
    let size = source.scene_size();
    if !size.is_finite() || size < 0.0 {
        return Err(ExportError::InvalidSceneSize { size });
    }
    if size > 0.0 {
        Ok(size)
    } else {
        let [x, y, z] = opts.cuboid_half_extents;
        Ok(2.0 * (x * x + y * y + z * z).sqrt())
    }
}

/// Samples the motion as `opts.sampling` says. `progress` receives the fraction of sampling done.
pub(crate) fn sample(
    source: &dyn PoseSource,
    opts: &ExportOptions,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Sampled, ExportError> {
    let (start, end) = source.time_range();
    let grid = TimeGrid::new(start, end, opts.time_origin)?;
    let min_dt = opts.fps_hint.map_or(0.0, |fps| min_sample_spacing(fps, grid.hi));
    let knots = knot_times(source, &opts.extra_sample_times, &grid, start, end, min_dt)?;
    let size = scene_size(source, opts)?;
    if !progress(0.0) {
        return Err(ExportError::Cancelled);
    }
    let mut eval = Evaluator {
        source,
        offset: grid.offset,
        range: (start, end),
        evaluations: 0,
        done: 0.0,
        last_reported: 0.0,
        progress,
    };

    let (mut keys, measure, tolerance, unconverged, limited) = match opts.sampling {
        Sampling::Adaptive { rotation_tol_rad, position_tol_rel } => {
            let tol = Tolerance { rotation_rad: rotation_tol_rad, position: position_tol_rel * size };
            let (keys, m, unconverged, limited) = adaptive(&mut eval, &knots, &tol, opts.max_samples, min_dt)?;
            (keys, m, Some(tol), unconverged, limited)
        }
        Sampling::FixedRate { fps } => {
            let (keys, m) = fixed_rate(&mut eval, &grid, &knots, fps, opts.max_samples, min_dt)?;
            (keys, m, None, 0, Vec::new())
        }
    };
    // After the spacing: consecutive written keys are sign-consistent, so neither slerp nor
    // Blender's per-component lerp (whose length stays >= sqrt(1/2) for a non-negative dot
    // product) passes near the zero quaternion.
    make_sign_continuous(&mut keys);
    let spans = match tolerance {
        Some(tol) if !limited.is_empty() => timeline_spans(&mut eval, &limited, &tol, opts, min_dt)?,
        _ => Vec::new(),
    };

    let mut keyframes = Vec::new();
    if opts.keyframe_cuboids {
        let mut times: Vec<f64> = source.keyframe_times().into_iter().map(|t| t.clamp(start, end)).collect();
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| grid.file_time(*a) == grid.file_time(*b));
        for t in times {
            keyframes.push((t, checked_pose(source, t)?));
            eval.evaluations += 1;
        }
    }

    let stats = ExportStats {
        sample_count: keys.len(),
        max_rotation_error_rad: measure.rot,
        max_rotation_error_time: measure.rot_time,
        max_position_error: measure.pos,
        max_position_error_time: measure.pos_time,
        tolerance,
        converged: unconverged == 0 && limited.is_empty(),
        unconverged_intervals: unconverged,
        timeline_limited_intervals: limited.len(),
        min_spacing: min_dt,
        pose_evaluations: eval.evaluations,
        scene_size: size,
        time_offset: grid.offset,
    };
    eval.done = 1.0;
    eval.report()?;
    Ok(Sampled { keys, stats, keyframes, spans })
}

/// An interval waiting to be checked.
struct Pending {
    ta: f64,
    ka: Key,
    tb: f64,
    kb: Key,
    depth: u32,
}

/// An accepted sample interval that is out of tolerance because splitting it would put samples
/// closer than the minimum spacing.
struct Limited {
    ta: f64,
    ka: Key,
    tb: f64,
    kb: Key,
}

/// Adaptive bisection between consecutive knots, never splitting an interval into halves shorter
/// than `min_dt`. Returns the keys, the largest errors measured on the accepted intervals, the
/// number of intervals that hit the refinement cap, and the intervals the spacing kept out of
/// tolerance (in time order).
fn adaptive(
    eval: &mut Evaluator<'_>,
    knots: &[f64],
    tol: &Tolerance,
    max_samples: usize,
    min_dt: f64,
) -> Result<(Vec<Key>, Measure, usize, Vec<Limited>), ExportError> {
    let span = knots[knots.len() - 1] - knots[0];
    let first = quantize(knots[0], &eval.pose(knots[0])?);
    let mut keys = vec![first];
    let mut total = Measure { rot_time: knots[0], pos_time: knots[0], ..Measure::default() };
    let mut unconverged = 0;
    let mut limited = Vec::new();
    let mut stack: Vec<Pending> = Vec::new();
    for pair in knots.windows(2) {
        let (ta, tb) = (pair[0], pair[1]);
        let ka = keys[keys.len() - 1];
        let kb = quantize(tb, &eval.pose(tb)?);
        stack.push(Pending { ta, ka, tb, kb, depth: 0 });
        while let Some(p) = stack.pop() {
            let mid = f64::from((p.ta + 0.5 * (p.tb - p.ta)) as f32);
            let resolvable = p.depth < MAX_DEPTH && mid > p.ta && mid < p.tb;
            let spaced = mid - p.ta >= min_dt && p.tb - mid >= min_dt;
            let can_split = resolvable && spaced;
            let mut m = eval.measure(p.ta, &p.ka, p.tb, &p.kb, &PRIMARY)?;
            if m.within(tol) || !can_split {
                m.merge(&eval.measure(p.ta, &p.ka, p.tb, &p.kb, &SECONDARY)?);
            }
            if !m.within(tol) && can_split {
                if keys.len() + stack.len() + 2 > max_samples {
                    return Err(ExportError::TooManySamples { limit: max_samples });
                }
                let km = quantize(mid, &eval.pose(mid)?);
                // Right half first: the left one is popped (and so emitted) first.
                stack.push(Pending { ta: mid, ka: km, tb: p.tb, kb: p.kb, depth: p.depth + 1 });
                stack.push(Pending { ta: p.ta, ka: p.ka, tb: mid, kb: km, depth: p.depth + 1 });
                continue;
            }
            if !m.within(tol) {
                if resolvable {
                    limited.push(Limited { ta: p.ta, ka: p.ka, tb: p.tb, kb: p.kb });
                } else {
                    unconverged += 1;
                }
            }
            total.merge(&m);
            keys.push(p.kb);
            eval.advance((p.tb - p.ta) / span)?;
        }
    }
    Ok((keys, total, unconverged, limited))
}

/// Fixed-rate samples merged with the knots; the errors are measured for the stats.
fn fixed_rate(
    eval: &mut Evaluator<'_>,
    grid: &TimeGrid,
    knots: &[f64],
    fps: f64,
    max_samples: usize,
    min_dt: f64,
) -> Result<(Vec<Key>, Measure), ExportError> {
    let span = grid.hi - grid.lo;
    let frames = (span * fps + 1e-9).floor();
    if frames + 1.0 > max_samples as f64 {
        return Err(ExportError::TooManySamples { limit: max_samples });
    }
    let frames = frames as usize;
    let mut tagged: Vec<(f64, bool)> = (0..=frames)
        .map(|k| (f64::from((grid.lo + k as f64 / fps) as f32).clamp(grid.lo, grid.hi), false))
        .chain(knots.iter().map(|&t| (t, true)))
        .collect();
    tagged.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
    // Knots always stay; a frame closer than `min_dt` to a kept neighbour (or equal to it) is
    // dropped.
    let apart = |a: f64, b: f64| b > a && b - a >= min_dt;
    let mut kept: Vec<(f64, bool)> = Vec::with_capacity(tagged.len());
    for (t, knot) in tagged {
        if knot {
            while kept.last().is_some_and(|&(last, last_knot)| !last_knot && !apart(last, t)) {
                kept.pop();
            }
            if kept.last().is_none_or(|&(last, _)| last < t) {
                kept.push((t, true));
            }
        } else if kept.last().is_none_or(|&(last, _)| apart(last, t)) {
            kept.push((t, false));
        }
    }
    let times: Vec<f64> = kept.into_iter().map(|(t, _)| t).collect();
    if times.len() > max_samples {
        return Err(ExportError::TooManySamples { limit: max_samples });
    }
    let mut keys = Vec::with_capacity(times.len());
    for &t in &times {
        keys.push(quantize(t, &eval.pose(t)?));
    }
    let mut total = Measure { rot_time: times[0], pos_time: times[0], ..Measure::default() };
    for (i, pair) in keys.windows(2).enumerate() {
        let (ta, tb) = (times[i], times[i + 1]);
        total.merge(&eval.measure(ta, &pair[0], tb, &pair[1], &PRIMARY)?);
        total.merge(&eval.measure(ta, &pair[0], tb, &pair[1], &SECONDARY)?);
        eval.advance((tb - ta) / span)?;
    }
    Ok((keys, total))
}

/// The 8 corners of the cuboid, body coordinates.
fn corners(half: [f64; 3]) -> [DVec3; 8] {
    std::array::from_fn(|i| {
        let s = |bit: usize| if i & (1 << bit) == 0 { -1.0 } else { 1.0 };
        DVec3::new(s(0) * half[0], s(1) * half[1], s(2) * half[2])
    })
}

/// Largest distance between the corners placed by two poses.
fn corner_distance(corners: &[DVec3; 8], qa: DQuat, pa: DVec3, qb: DQuat, pb: DVec3) -> f64 {
    corners.iter().map(|&c| (qa * c + pa).distance(qb * c + pb)).fold(0.0, f64::max)
}

/// One test point of a span: the exact pose at file time `t`.
#[derive(Clone, Copy)]
struct SpanPoint {
    u: f64,
    t: f64,
    pose: Pose,
}

/// Both interpolations' errors at a test point, merged into `blender` and `slerp`.
fn span_errors(
    p: &SpanPoint,
    keys: (DQuat, DVec3, DQuat, DVec3),
    corners: &[DVec3; 8],
    blender: &mut SpanError,
    slerped: &mut SpanError,
) {
    let (qa, pa, qb, pb) = keys;
    let x = pa.lerp(pb, p.u);
    let exact = p.pose;
    for (q, e) in [(blender_lerp(qa, qb, p.u), blender), (slerp(qa, qb, p.u), slerped)] {
        e.rotation_rad = e.rotation_rad.max(rotation_angle(q, exact.rotation));
        e.position = e.position.max(x.distance(exact.translation));
        let v = corner_distance(corners, q, x, exact.rotation, exact.translation);
        if v > e.vertex {
            e.vertex = v;
            e.vertex_time = p.t;
        }
    }
}

/// Groups the timeline-limited intervals into spans and measures each densely (see
/// [`TimelineSpan`]).
fn timeline_spans(
    eval: &mut Evaluator<'_>,
    limited: &[Limited],
    tol: &Tolerance,
    opts: &ExportOptions,
    min_dt: f64,
) -> Result<Vec<TimelineSpan>, ExportError> {
    let corners = corners(opts.cuboid_half_extents);
    let radius = corners[0].length();
    let vertex_tol = tol.position + tol.rotation_rad * radius;
    let mut spans: Vec<TimelineSpan> = Vec::new();
    for l in limited {
        let (qa, pa) = key_pose(&l.ka);
        let (qb, pb) = key_pose(&l.kb);
        // How far either interpolation moves a corner over the whole interval (an upper bound:
        // the rotation between the keys times the corner's radius, plus the translation).
        let interp_move = rotation_angle(qa, qb) * radius + pa.distance(pb);
        let mut blender = SpanError { vertex_time: l.ta, ..SpanError::default() };
        let mut slerped = blender;
        let point = |eval: &mut Evaluator<'_>, u: f64| -> Result<SpanPoint, ExportError> {
            let t = l.ta + u * (l.tb - l.ta);
            Ok(SpanPoint { u, t, pose: eval.pose(t)? })
        };
        let mut stack: Vec<(SpanPoint, SpanPoint, u32)> = Vec::new();
        let mut prev = point(eval, 0.0)?;
        span_errors(&prev, (qa, pa, qb, pb), &corners, &mut blender, &mut slerped);
        for i in 1..=SPAN_POINTS {
            let next = point(eval, i as f64 / SPAN_POINTS as f64)?;
            span_errors(&next, (qa, pa, qb, pb), &corners, &mut blender, &mut slerped);
            stack.push((prev, next, 0));
            prev = next;
        }
        while let Some((a, b, depth)) = stack.pop() {
            let moved =
                corner_distance(&corners, a.pose.rotation, a.pose.translation, b.pose.rotation, b.pose.translation)
                    + (b.u - a.u) * interp_move;
            let wanted = vertex_tol.max(SPAN_RESOLUTION * blender.vertex.max(slerped.vertex));
            if moved <= wanted || depth >= SPAN_DEPTH {
                continue;
            }
            let mid = point(eval, 0.5 * (a.u + b.u))?;
            span_errors(&mid, (qa, pa, qb, pb), &corners, &mut blender, &mut slerped);
            stack.push((a, mid, depth + 1));
            stack.push((mid, b, depth + 1));
        }
        match spans.last_mut() {
            Some(s) if l.ta - s.end < SPAN_GAP * min_dt => {
                s.end = l.tb;
                merge_span_error(&mut s.blender, &blender);
                merge_span_error(&mut s.slerp, &slerped);
            }
            _ => spans.push(TimelineSpan { start: l.ta, end: l.tb, blender, slerp: slerped }),
        }
    }
    Ok(spans)
}

fn merge_span_error(into: &mut SpanError, other: &SpanError) {
    into.rotation_rad = into.rotation_rad.max(other.rotation_rad);
    into.position = into.position.max(other.position);
    if other.vertex > into.vertex {
        into.vertex = other.vertex;
        into.vertex_time = other.vertex_time;
    }
}

/// Flips quaternion signs so that consecutive keys have a non-negative dot product.
fn make_sign_continuous(keys: &mut [Key]) {
    for i in 1..keys.len() {
        let prev = keys[i - 1].rotation_xyzw;
        let cur = &mut keys[i].rotation_xyzw;
        let dot: f64 = prev.iter().zip(cur.iter()).map(|(a, b)| f64::from(*a) * f64::from(*b)).sum();
        if dot < 0.0 {
            for c in cur.iter_mut() {
                *c = -*c;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slerp_matches_constant_speed_rotation() {
        let axis = DVec3::new(1.0, 2.0, -0.5).normalize();
        for angle in [1e-9, 1e-4, 0.3, 2.0, 3.1] {
            let a = DQuat::from_axis_angle(axis, 0.2);
            let b = DQuat::from_axis_angle(axis, 0.2 + angle);
            for u in [0.0, 0.25, 0.5, 0.9, 1.0] {
                let expected = DQuat::from_axis_angle(axis, 0.2 + u * angle);
                assert!(rotation_angle(slerp(a, b, u), expected) < 1e-12, "angle {angle} u {u}");
                // The sign of an end does not change the path.
                assert!(rotation_angle(slerp(a, -b, u), expected) < 1e-12, "angle {angle} u {u}");
            }
        }
    }

    #[test]
    fn rotation_angle_is_sign_insensitive_and_accurate_for_small_angles() {
        let a = DQuat::from_rotation_z(0.3);
        let b = DQuat::from_rotation_z(0.3 + 1e-7);
        assert!((rotation_angle(a, b) - 1e-7).abs() < 1e-15);
        assert!((rotation_angle(a, -b) - 1e-7).abs() < 1e-15);
        assert!((rotation_angle(DQuat::IDENTITY, DQuat::from_rotation_x(3.0)) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn file_times_round_inwards_at_the_ends() {
        let grid = TimeGrid::new(0.1, 6.1, TimeOrigin::Source).unwrap();
        assert!(grid.lo >= 0.1 && grid.hi <= 6.1);
        assert_eq!(grid.file_time(7.0), grid.hi);
        let shifted = TimeGrid::new(-2.0, 1.0, TimeOrigin::Zero).unwrap();
        assert_eq!((shifted.lo, shifted.hi, shifted.offset), (0.0, 3.0, -2.0));
        assert!(matches!(
            TimeGrid::new(-2.0, 1.0, TimeOrigin::Source),
            Err(ExportError::NegativeStartTime { start }) if start == -2.0
        ));
    }

    #[test]
    fn sign_continuity_flips_only_what_is_needed() {
        let k = |q: [f32; 4]| Key { time: 0.0, rotation_xyzw: q, translation: [0.0; 3] };
        let mut keys = [k([0.0, 0.0, 0.0, 1.0]), k([0.0, 0.0, 0.1, -0.99]), k([0.0, 0.0, -0.2, 0.98])];
        make_sign_continuous(&mut keys);
        assert_eq!(keys[1].rotation_xyzw, [-0.0, -0.0, -0.1, 0.99]);
        assert_eq!(keys[2].rotation_xyzw, [0.0, 0.0, -0.2, 0.98]);
    }
}
