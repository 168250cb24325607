//! From a project to the data actually interpolated: normalisation, sign alignment, estimation
//! of missing derivative data and Algorithm 1.
//!
//! The pipeline, in order:
//! 1. **Normalise** each `Q_i` to unit length; its given derivative data `U_i, U_i^[2], U_i^[3]`
//!    are divided by the same norm (the data of `s Q(t)` for a constant `s`, so the rotation and
//!    its geometric derivatives are unchanged).
//! 2. **Align signs**: if `<Q_{i-1}, Q_i> < 0`, keyframe `i`'s quaternion data are negated
//!    (Section 3 requires non-negative scalar products). Every flip is recorded.
//! 3. **Data parameter**: the keyframe times when given, otherwise the centripetal
//!    parameterisation ([`crate::estimate::centripetal`]). Playback times are the given times, or
//!    the data parameter scaled to one second per segment on average.
//! 4. **Estimate** what is missing, by the project's estimator: the log map ([`crate::logmap`],
//!    the default) or the paper's local polynomials ([`crate::estimate`]); `U_i, U_i^[2], U_i^[3]`
//!    and `f_i, f_i^[2], f_i^[3]`; the spline estimator comes to rest at rests of the whole body
//!    (`p' = p'' = 0`, its jerk free: [`crate::spline_estimator`]), and the runs next to rests of
//!    the orientation alone are fitted clamped to a planar jet there, with knots inside their
//!    intervals ([`crate::orientation_rests`]). Then the data next to the
//!    other rests are made to fit them (`project_next_to_rests`: onto the plane of the rotating
//!    neighbour, and the knot after it onto the 3-space that plane leaves), and the jerks at the
//!    rests the spline does not cover are set (`start_from_rest_with_jerk`, `solve_jerks`).
//! 5. **Algorithm 1** (when on): `U_i^[3]` for every keyframe whose `u3` is not given, and the
//!    modification of `U_i^[2]` where (37) fails.

use crate::algorithm1::{
    Algorithm1Error, Algorithm1Options, Algorithm1Result, Frames, StepOrder, U3Rule, algorithm1_cached,
};
use crate::estimate;
use crate::logmap;
use crate::project::{Estimator, InputError, Project};
use crate::segment::RootChoice;
use crate::special::{SegmentKind, classify, equal_orientations, plane_basis, project};
use crate::spline_estimator;
use glam::{DVec3, DVec4};
use serde::Serialize;

/// Where a field's value comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Source {
    /// Given in the project (pinned).
    Given,
    /// Estimated from neighbouring keyframes.
    Estimated,
    /// Computed by Algorithm 1.
    Algorithm1,
    /// Given, then modified by Algorithm 1 (Line 7).
    Modified,
}

/// The sources of a keyframe's derivative fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Sources {
    /// Of `U_i`.
    pub u: Source,
    /// Of `U_i^[2]`.
    pub u2: Source,
    /// Of `U_i^[3]`.
    pub u3: Source,
    /// Of `f_i`.
    pub f: Source,
    /// Of `f_i^[2]`.
    pub f2: Source,
    /// Of `f_i^[3]`.
    pub f3: Source,
}

/// Makes the data next to a rest fit a rotating neighbour (see [`crate::special`]): a segment
/// with a rest at one knot (zero rotation data, equal orientations on the other side) can only be
/// planar, so the estimated rotation data at its other knot `K` are projected onto the plane
/// `P = span(Q_R, Q_K)`. A knot between two such segments whose planes differ gets zero rotation
/// data (it would have to lie in both planes). Pinned data are never changed: a segment whose
/// pinned data leave the plane fails (6) and says so.
///
/// Two consequences are taken care of here:
/// - **The speed at `K`.** Where the motion turns to another axis at `K`, the projection of an
///   estimated velocity onto `P` can nearly vanish (a rest, 30° about z, 180° about x: the log
///   map's `U_K` is almost normal to `P`), and the planar segment `R–K` then turns between two
///   vanishing velocities: `|q|^2` down to 0.015. The projected `U_K` is kept where its speed
///   along the geodesic from `Q_R` is at least the chord's, `theta / h` (`theta` the half-angle
///   between `Q_R` and `Q_K`, `h` the segment's length); otherwise it is that chord speed along
///   the geodesic, away from the rest (towards it where the turn ends there).
/// - **The knot after it.** The next segment `K–L` starts with `B_0 .. B_3` in `P` (from `K`'s
///   planar data, whatever its `phi`, `lambda`), so (3) at `L` can hold only with `L`'s data in
///   the 3-space `P + span(Q_L)`: they are projected onto it ([`crate::subspace`] solves `K–L`),
///   unless `L` is itself next to a rest or is constrained by two such 3-spaces that differ.
fn project_next_to_rests(
    t: &[f64],
    q: &[DVec4],
    c: &[DVec3],
    (u, u2, u3): (&mut [DVec4], &mut [DVec4], &mut [DVec4]),
    keep: &[[bool; 3]],
    spline: &[bool],
) -> Vec<usize> {
    let n1 = q.len();
    let rest = logmap::rests(n1, |j| equal_orientations(q[j - 1], q[j]));
    let body_rests = body_rests(q, c);
    // The knots whose data are the spline's and change here (after a planar knot, below):
    // returned, so that they are no longer taken for the spline's.
    let mut changed = Vec::new();
    // The spline's knots keep their data, except where a planar knot forces them (the last
    // step below, which only pinned data resist).
    let pinned: Vec<[bool; 3]> = (0..n1).map(|i| if spline[i] { [false; 3] } else { keep[i] }).collect();
    // For each knot, the planes it must lie in, with the rest keyframe of each; and the rest
    // keyframes next to it where the whole body rests (their jerk is free: `solve_jerks`).
    let mut planes: Vec<Vec<([DVec4; 2], usize)>> = vec![Vec::new(); n1];
    let mut body: Vec<Vec<usize>> = vec![Vec::new(); n1];
    for l in 1..n1 {
        let (a, b) = (l - 1, l);
        // Equal orientations make both knots rests, so this also skips the rest itself.
        if rest[a] == rest[b] {
            continue;
        }
        let (moving, still) = if rest[a] { (b, a) } else { (a, b) };
        if spline[moving] || spline[still] {
            // The spline came to rest there: the segment is the spline's own.
            continue;
        }
        let Some(basis) = plane_basis(q[a], q[b]) else { continue };
        let plane_only = (0..3).all(|k| keep[moving][k]) || keep[still][2];
        if body_rests[still] && !plane_only {
            body[moving].push(still);
        } else {
            planes[moving].push((basis, still));
        }
    }
    // A knot next to body rests only: its data in the 3-space the rests leave (their jerk
    // free), span(Q_R, Q_K, U_K) for one, span(Q_R, Q_K, Q_R') for two; in the plane where
    // that 3-space degenerates.
    for i in 0..n1 {
        if !planes[i].is_empty() || body[i].is_empty() {
            continue;
        }
        let third = if let [_, r2] = body[i][..] { q[r2] } else { u[i] };
        let Some(p) = plane_basis(q[body[i][0]], q[i]) else { continue };
        let mut w = third - project(&p, third);
        w -= project(&p, w);
        if w.length() > 1e-9 * third.length() {
            let space = [p[0], p[1], w / w.length()];
            let onto = |x: DVec4| space.iter().fold(DVec4::ZERO, |acc, e| acc + *e * e.dot(x));
            let from = if body[i].len() == 2 { 0 } else { 1 };
            for (k, x) in [&mut u[i], &mut u2[i], &mut u3[i]].into_iter().enumerate().skip(from) {
                if !keep[i][k] {
                    *x = onto(*x);
                }
            }
        } else {
            let still = body[i][0];
            planes[i].push((p, still));
        }
    }
    let mut planar_knot = vec![None; n1];
    for i in 0..n1 {
        let Some(&(first, still)) = planes[i].first() else { continue };
        let same = planes[i].iter().all(|(p, _)| (project(&first, p[1]) - p[1]).length() < 1e-12);
        for (k, x) in [&mut u[i], &mut u2[i], &mut u3[i]].into_iter().enumerate() {
            if keep[i][k] {
                continue;
            }
            *x = if same { project(&first, *x) } else { DVec4::ZERO };
        }
        if same && planes[i].len() == 1 && !keep[i][0] {
            // The speed along the geodesic from the rest (module documentation above).
            let cos = q[i].dot(q[still]).clamp(-1.0, 1.0);
            let away = q[i] * cos - q[still];
            let sin = away.length();
            if sin > 0.0 {
                let sign = if still < i { 1.0 } else { -1.0 };
                let dir = away * (sign / sin);
                let chord = cos.acos() / (t[i] - t[still]).abs();
                if !(u[i].dot(dir) >= chord) {
                    u[i] = dir * chord;
                }
            }
        }
        if same {
            planar_knot[i] = Some(first);
        }
    }
    // The knots after a planar knot: their data in P + span(Q_L).
    let mut spaces: Vec<Vec<[DVec4; 3]>> = vec![Vec::new(); n1];
    for k in 0..n1 {
        let Some(p) = planar_knot[k] else { continue };
        for l in [k.wrapping_sub(1), k + 1] {
            if l >= n1 || rest[l] || !planes[l].is_empty() {
                continue;
            }
            let mut w = q[l] - project(&p, q[l]);
            w -= project(&p, w);
            let n = w.length();
            if n > 1e-9 {
                spaces[l].push([p[0], p[1], w / n]);
            }
        }
    }
    for l in 0..n1 {
        let Some(first) = spaces[l].first().copied() else { continue };
        let onto = |b: &[DVec4; 3], x: DVec4| b.iter().fold(DVec4::ZERO, |acc, e| acc + *e * e.dot(x));
        if !spaces[l].iter().all(|b| b.iter().all(|e| (onto(&first, *e) - *e).length() < 1e-12)) {
            continue;
        }
        for (k, x) in [&mut u[l], &mut u2[l], &mut u3[l]].into_iter().enumerate() {
            if !pinned[l][k] {
                *x = onto(&first, *x);
            }
        }
        if spline[l] {
            changed.push(l);
        }
    }
    changed
}

/// The runs next to rests of the orientation alone that the spline estimator fitted clamped to
/// a planar jet ([`crate::orientation_rests`]): where no keyframe of such a run has a pinned
/// rotation datum, its keyframes take the spline's data (and count as the spline's), its
/// segments no fixed reparameterisation, and its intervals the inner knots at their midpoints.
fn take_clamped_runs(
    runs: crate::orientation_rests::ClampedRuns,
    given: &[&[Option<DVec4>]; 3],
    rot: &mut [[DVec4; 3]],
    spline: &mut [bool],
    fixed_phi: &mut [Option<[[f64; 3]; 2]>],
    inner_knots: &mut Vec<spline_estimator::InnerKnot>,
) {
    for &((k0, m0), (first, last)) in &runs.runs {
        if (k0..=m0).any(|k| given.iter().any(|g| g[k].is_some())) {
            continue;
        }
        for k in k0..=m0 {
            rot[k] = runs.data[k].unwrap_or_default();
            spline[k] = true;
        }
        for l in first..=last {
            fixed_phi[l - 1] = None;
        }
        inner_knots.retain(|k| k.interval < first || k.interval > last);
        inner_knots.extend(runs.inner.iter().filter(|k| k.interval >= first && k.interval <= last).copied());
    }
    inner_knots.sort_by(|a, b| a.param.total_cmp(&b.param));
}

/// For each keyframe, whether the whole body rests on one of its segments: equal orientations
/// and equal centres (to `1e-12` of the largest coordinate) there.
fn body_rests(q: &[DVec4], c: &[DVec3]) -> Vec<bool> {
    let n1 = q.len();
    let rests = resting_segments(q, c);
    (0..n1).map(|i| rests[i] || (i + 1 < n1 && rests[i + 1])).collect()
}

/// For each `j`, whether the whole body rests on the segment between keyframes `j - 1` and `j`
/// (`false` at `j = 0`): equal orientations, and centres equal to `1e-12` of the largest
/// coordinate.
fn resting_segments(q: &[DVec4], c: &[DVec3]) -> Vec<bool> {
    let scale = c.iter().fold(0.0f64, |m, p| m.max(p.abs().max_element())).max(1.0);
    (0..q.len())
        .map(|j| j > 0 && equal_orientations(q[j - 1], q[j]) && (c[j] - c[j - 1]).abs().max_element() <= 1e-12 * scale)
        .collect()
}

/// Where the whole body rests at keyframe `R` and turns on the segment `R–K` with data off the
/// plane of `Q_R, Q_K` (the 3-space of `project_next_to_rests`), that segment is solved with
/// its jerk free ([`crate::subspace::solve_from_rest`]): the rest keyframe's `U^[3]` becomes the
/// jerk it needs, and the segment keeps the reparameterisation found (`phi`, solved with it
/// again by [`crate::special::solve_linear_with`]). Pinned `U^[3]` are kept.
fn solve_jerks(
    t: &[f64],
    q: &[DVec4],
    c: &[DVec3],
    rot: [&[DVec4]; 2],
    u3: &mut [DVec4],
    pinned: &[[bool; 3]],
    phi: &mut [Option<[[f64; 3]; 2]>],
) {
    let n1 = q.len();
    let body = body_rests(q, c);
    let rest = logmap::rests(n1, |j| equal_orientations(q[j - 1], q[j]));
    for l in 1..n1 {
        let (a, b) = (l - 1, l);
        if rest[a] == rest[b] {
            continue;
        }
        let r = if rest[a] { 0 } else { 1 };
        let still = [a, b][r];
        if !body[still] || pinned[still][2] {
            continue;
        }
        let d = crate::segment::SegmentData {
            q: [q[a], q[b]],
            u: [rot[0][a], rot[0][b]],
            u2: [rot[1][a], rot[1][b]],
            u3: [u3[a], u3[b]],
        };
        if classify(&d).0 != SegmentKind::General {
            continue;
        }
        let Some(basis) = crate::subspace::basis_of(&d) else { continue };
        if let Ok((cand, jerk)) = crate::subspace::solve_from_rest(&d, t[b] - t[a], &basis, r) {
            u3[still] = jerk;
            phi[l - 1] = Some(cand.phi);
        }
    }
}

/// At a keyframe where the whole body rests on one side (equal orientations and equal centres
/// on that segment) and turns on the other, `U^[3]` (if not pinned, and `U = U^[2] = 0` there)
/// is set to `24 sin θ d / h^3`: the third derivative of `q = (1 - t)^3 (1 + 3t) Q_r + t^3 (4 - 3t)
/// Q_m` at the rest end, with `θ` the half-angle to the turning neighbour `Q_m`, `d` the unit
/// tangent at `Q_r` towards it (away from it where the turn ends at the rest) and `h` the
/// segment's length.
///
/// Why: with all rotation data zero at both ends of a turn between two rests, (3) leaves only
/// `q = (1 - t)^4 Q_r + t^4 Q_m`, whose `|q|^2` is `(1 + cos θ) / 128` at `t = 1/2` (1.3e-2 for a
/// quarter turn: a near pole, the centre amplified 75 times). A jerk at the rest gives the turn
/// the smoothstep-like quartic above (`|q|^2 = 0.33` at a quarter turn) and keeps velocity and
/// acceleration zero there: the motion is C^2 in time at the rest, and the constant segment meets
/// (3) with `phi_{j,1} = 0` at that end ([`crate::special`]). Only where the centre rests too:
/// a moving centre needs `phi_{j,1} > 0` for (4).
fn start_from_rest_with_jerk(t: &[f64], q: &[DVec4], c: &[DVec3], u3: &mut [DVec4], pinned: &[[bool; 3]]) {
    let n1 = q.len();
    let body_rests = resting_segments(q, c);
    for i in 0..n1 {
        if pinned[i][2] {
            continue;
        }
        let left_rest = body_rests[i];
        let right_rest = i + 1 < n1 && body_rests[i + 1];
        let left_turn = i > 0 && !equal_orientations(q[i - 1], q[i]);
        let right_turn = i + 1 < n1 && !equal_orientations(q[i], q[i + 1]);
        let (other, sign) = match (left_rest, right_rest, left_turn, right_turn) {
            (true, false, _, true) => (i + 1, 1.0),
            (false, true, true, _) => (i - 1, -1.0),
            _ => continue,
        };
        let cos = q[i].dot(q[other]).clamp(-1.0, 1.0);
        let tangent = q[other] - q[i] * cos;
        let sin = tangent.length();
        if !(sin > 0.0) {
            continue;
        }
        let h = (t[other] - t[i]).abs();
        u3[i] = tangent * (sign * 24.0 / h.powi(3));
    }
}

/// The keyframes whose rotation data the spline estimator gives: every keyframe with no pinned
/// rotation datum that touches no planar or constant segment (as classified with the spline's
/// data `rot`) and is neither at nor next to a rest. The others take the log map's data: exact on
/// constant-speed turns, zero at rests.
fn spline_keyframes(q: &[DVec4], rot: &[[DVec4; 3]], fitted: &[bool], given: &[&[Option<DVec4>]; 3]) -> Vec<bool> {
    let n1 = q.len();
    let mut ok: Vec<bool> = (0..n1).map(|i| given.iter().all(|g| g[i].is_none())).collect();
    // Rests the spline did not come to rest at (`spline_estimator::rotation_data`: rests of the
    // orientation alone, and short runs), and their neighbours: the rotating neighbour's data
    // are projected onto its plane (`project_next_to_rests`), which the spline's are not.
    let rest = logmap::rests(n1, |j| equal_orientations(q[j - 1], q[j]));
    let open: Vec<bool> = (0..n1).map(|i| rest[i] && !fitted[i]).collect();
    for i in 0..n1 {
        ok[i] &= !open[i];
    }
    for l in 1..n1 {
        // A turning segment with an open rest at one end (not the rest segment itself).
        if rest[l - 1] != rest[l] && (open[l - 1] || open[l]) {
            ok[l - 1] = false;
            ok[l] = false;
        }
    }
    for l in 1..n1 {
        if rest[l - 1] && rest[l] {
            // A rest: constant whatever the data at its ends (zero, or a clamped spline's jerk).
            continue;
        }
        let d = crate::segment::SegmentData::from_rotation_data([q[l - 1], q[l]], [rot[l - 1], rot[l]]);
        if !crate::special::is_general(&d) {
            ok[l - 1] = false;
            ok[l] = false;
        }
    }
    ok
}

/// Which data a planar or near-planar run of keyframes takes: the planar construction's (the log
/// map's data, exact on constant-speed turns; near the plane the near-planar construction of
/// [`crate::near_planar`]) or the spline estimator's (the jets of one C^3 quartic, which follows
/// turns at varying speed far better: on 100 random turns about one axis at varying speed the
/// planar construction was up to 0.14 rad from the motion sampled, the spline 0.04, and one
/// turn neared a pole: `tests/poses_alone.rs`).
///
/// On every run of keyframes with no rest and no pinned rotation datum whose keyframes lie within
/// [`crate::near_planar::NEAR_PLANAR`] of one plane (relative to their spread in it), both are
/// solved segment by segment, and the run takes the one closer to the spline estimator's reference
/// rotation (the polynomial through the logarithms of the window's keyframes,
/// [`spline_estimator::reference_rotations`]): the largest angle, at the five Gauss nodes of every
/// segment, between the pose at that time and the reference. Ties (within `1e-12` rad) go to the
/// planar construction. The spline's data are `spline_rot` (`None` where not fitted).
fn choose_planar_runs(
    t: &[f64],
    q: &[DVec4],
    given: &[&[Option<DVec4>]; 3],
    fit: &SplineFit,
    rot: &mut [[DVec4; 3]],
    spline: &mut [bool],
    phi: &mut [Option<[[f64; 3]; 2]>],
) {
    let n1 = q.len();
    let spline_rot = fit.data;
    let rest = logmap::rests(n1, |j| equal_orientations(q[j - 1], q[j]));
    // A rest the spline came to rest at belongs to the run beside it: the run takes the
    // spline's data there too, or the planar construction's (zero, with the jerk rule after).
    let clamped = |i: usize| rest[i] && spline_rot[i].is_some();
    let free = |i: usize| (!rest[i] || clamped(i)) && given.iter().all(|g| g[i].is_none());
    let mut a = 0;
    while a < n1 {
        if !free(a) {
            a += 1;
            continue;
        }
        let mut b = a;
        while b + 1 < n1 && free(b + 1) {
            b += 1;
        }
        if b > a {
            choose_run(t, q, (a, b), fit, rot, spline, phi);
        }
        a = b + 1;
    }
}

/// The spline estimator's rotation fit as [`choose_planar_runs`] weighs it: its data at the
/// keyframes (`None` where not fitted) and the inner knot of each keyframe interval `l` (at
/// `inner[l]`, by its second keyframe), if any.
struct SplineFit<'a> {
    data: &'a [Option<[DVec4; 3]>],
    inner: Vec<Option<&'a spline_estimator::InnerKnot>>,
}

impl<'a> SplineFit<'a> {
    fn new(data: &'a [Option<[DVec4; 3]>], inner: &'a [spline_estimator::InnerKnot]) -> Self {
        let mut by_interval = vec![None; data.len()];
        for k in inner {
            by_interval[k.interval] = Some(k);
        }
        SplineFit { data, inner: by_interval }
    }
}

/// [`choose_planar_runs`] on the run `a..=b`.
fn choose_run(
    t: &[f64],
    q: &[DVec4],
    (a, b): (usize, usize),
    fit: &SplineFit,
    rot: &mut [[DVec4; 3]],
    spline: &mut [bool],
    phi: &mut [Option<[[f64; 3]; 2]>],
) {
    let (spline_rot, inner) = (fit.data, &fit.inner);
    let (tr, qr) = (&t[a..=b], &q[a..=b]);
    let Some((_, _, distance)) = crate::near_planar::plane_of(qr) else { return };

    if !(distance <= crate::near_planar::NEAR_PLANAR) {
        return;
    }
    // The log map of the run's keyframes; where the run starts or ends at a rest (one the
    // spline came to rest at, `choose_planar_runs`), of all the keyframes, which knows it.
    let at_rest = |i: usize| {
        (i > 0 && equal_orientations(q[i - 1], q[i])) || (i + 1 < q.len() && equal_orientations(q[i], q[i + 1]))
    };
    let log = if at_rest(a) || at_rest(b) {
        logmap::rotation_data(t, q, &vec![None; q.len()])[a..=b].to_vec()
    } else {
        logmap::rotation_data(tr, qr, &vec![None; b - a + 1])
    };
    // The planar construction's data and reparameterisations (None: the planar solve picks its
    // own), or the near-planar construction's.
    // On exactly planar keyframes the near-planar construction is the planar one (its
    // out-of-plane parts are rounding, and the segments classify as planar).
    let planar_data = crate::near_planar::construct(tr, qr, &log).map(|np| (np.data, np.phi));
    let reference = spline_estimator::reference_rotations(t, q, (a, b));
    // The largest deviation, or None when a segment fails or the deviation exceeds `bound` (the
    // evaluation stops there: the planar construction's stretched search is costly where it
    // fails, on noisy dense data).
    let deviation = |data: &[[DVec4; 3]], fixed: Option<&[[[f64; 3]; 2]]>, bound: f64| -> Option<f64> {
        let mut worst: f64 = 0.0;
        for k in 1..=b - a {
            let l = a + k;
            // The segment's pieces `(t_0, t_1, Q and data at both ends)`: two where the
            // spline's fit has an inner knot that the motion keeps (the spline's data, general:
            // `Prepared::insert_inner_knots`).
            let ends = [(t[l - 1], q[l - 1], data[k - 1]), (t[l], q[l], data[k])];
            let whole = crate::segment::SegmentData::from_rotation_data([q[l - 1], q[l]], [data[k - 1], data[k]]);
            let split = inner[l].filter(|_| fixed.is_none() && crate::special::is_general(&whole));
            let pieces: arrayvec::ArrayVec<_, 2> = match split {
                Some(m) => {
                    let mid = (m.param, m.q[0], [m.q[1], m.q[2], m.q[3]]);
                    [[ends[0], mid], [mid, ends[1]]].into_iter().collect()
                }
                None => core::iter::once(ends).collect(),
            };
            for [(t0, q0, d0), (t1, q1, d1)] in pieces {
                let d = crate::segment::SegmentData::from_rotation_data([q0, q1], [d0, d1]);
                let h = t1 - t0;
                let (kind, _) = classify(&d);
                let c = match (kind, fixed) {
                    (SegmentKind::General, Some(f)) => crate::special::solve_linear_with(&d, f[k - 1]).ok()?,
                    (SegmentKind::General, None) => crate::special::solve_linear(&d, h).ok()?,
                    _ => crate::special::solve_special(&d, kind, h).ok()?,
                };
                // A near pole disqualifies (the planar construction can dip where the estimated
                // speeds disagree with the spacing).
                let low = crate::motion::smallest_norm_squared(&c.control_points);
                if !(low >= crate::motion::NORM_CAUTION) {
                    return None;
                }
                let map = crate::timing::TimeMap::new(t0, t1, &c.phi);
                for (g, s) in crate::quartic_spline::GAUSS_NODES.iter().enumerate() {
                    let x = t[l - 1] + (t[l] - t[l - 1]) * s;
                    if x < t0 || x > t1 {
                        continue;
                    }
                    let p = crate::bezier::eval(&c.control_points, map.invert(x)).normalize();
                    let r = reference[k - 1][g];
                    let cos = p.dot(r).abs().min(1.0);
                    worst = worst.max(2.0 * cos.acos());
                }
            }
            if worst > bound {
                return None;
            }
        }
        Some(worst)
    };
    let spline_data: Option<Vec<[DVec4; 3]>> = spline_rot[a..=b].iter().copied().collect();
    let spline_dev = spline_data.as_ref().and_then(|d| deviation(d, None, f64::INFINITY));
    // The planar candidate only needs to be evaluated as far as it can still win.
    let bound = spline_dev.map_or(f64::INFINITY, |s| s + 1e-12);
    let planar_dev = planar_data.as_ref().and_then(|(d, f)| deviation(d, Some(f), bound));
    let take_spline = match (planar_dev, spline_dev) {
        (Some(p), Some(s)) => s < p - 1e-12,
        (None, Some(_)) => true,
        _ => false,
    };
    if take_spline {
        if let Some(d) = spline_data {
            for (k, x) in d.into_iter().enumerate() {
                rot[a + k] = x;
                spline[a + k] = true;
            }
        }
        return;
    }
    let Some((data, fixed)) = planar_data else { return };
    for (k, x) in data.into_iter().enumerate() {
        rot[a + k] = x;
        spline[a + k] = false;
    }
    for (k, x) in fixed.into_iter().enumerate() {
        phi[a + k] = Some(x);
    }
}

/// The complete data of every knot, as interpolated: the keyframes', and those of any inner knots
/// ([`crate::inner_knots`]) between them. Every vector holds one entry per knot (`phi` one per
/// segment); [`Prepared::keyframe_knot`] maps the project's keyframes to their knots.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Prepared {
    /// Playback times in seconds.
    pub times: Vec<f64>,
    /// The data parameter that derivative data refer to.
    pub param: Vec<f64>,
    /// Unit orientations, sign-aligned (at an inner knot the spline's value, near unit).
    pub q: Vec<DVec4>,
    /// `U_i`.
    pub u: Vec<DVec4>,
    /// `U_i^[2]`.
    pub u2: Vec<DVec4>,
    /// `U_i^[3]`.
    pub u3: Vec<DVec4>,
    /// Centres `C_i`.
    pub c: Vec<DVec3>,
    /// `f_i`.
    pub f: Vec<DVec3>,
    /// `f_i^[2]`.
    pub f2: Vec<DVec3>,
    /// `f_i^[3]`.
    pub f3: Vec<DVec3>,
    /// Whether knot `i`'s quaternion data were negated (step 2; never at an inner knot).
    pub flipped: Vec<bool>,
    /// The norm of the given `q` (step 1).
    pub input_norm: Vec<f64>,
    /// Where each field comes from.
    pub sources: Vec<Sources>,
    /// What Algorithm 1 did, or why it could not run (then `U^[3]` is estimated where not
    /// given), `None` when off.
    pub algorithm1: Option<Result<Algorithm1Result, Algorithm1Error>>,
    /// `U_i^[2]` before Algorithm 1 (given or estimated).
    pub u2_input: Vec<DVec4>,
    /// `U_i^[3]` before Algorithm 1 (given or estimated).
    pub u3_input: Vec<DVec4>,
    /// The sources before Algorithm 1.
    pub sources_input: Vec<Sources>,
    /// Whether `U_i^[3]` was given (Algorithm 1 keeps it).
    pub u3_given: Vec<bool>,
    /// Whether keyframe `i`'s rotation data are the jets of the C^3 quartic spline of
    /// [`crate::spline_estimator`] (then a segment with such data at both ends has the spline
    /// itself as the candidate with `u = h^2`, which [`Prepared::root_choice`] picks).
    pub spline: Vec<bool>,
    /// The reparameterisation `[[phi_{0,1..3}], [phi_{1,1..3}]]` fixed for segment `l` at
    /// `phi[l - 1]` by the near-planar construction ([`crate::near_planar`]), whose data are
    /// solved by the linear construction with it; `None` elsewhere.
    pub phi: Vec<Option<[[f64; 3]; 2]>>,
    /// Algorithm 1's options, `None` when it is off.
    pub options: Option<Algorithm1Options>,
    /// The knot of each of the project's keyframes: `i` itself unless inner knots come before
    /// it ([`crate::inner_knots`]).
    pub keyframe_knot: Vec<usize>,
    /// Whether knot `i` is an inner knot ([`crate::inner_knots`]), not one of the project's
    /// keyframes.
    pub inner: Vec<bool>,
}

/// How `U^[3]` is chosen when Algorithm 1 is on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum U3Mode {
    /// Algorithm 1 at every knot with the paper's bisector rule and `gamma`.
    Bisector,
    /// Algorithm 1 at every knot, moving the estimated `U^[3]` as little as possible into the
    /// regions ([`crate::algorithm1::U3Rule::Nearest`]).
    Nearest,
    /// The estimated `U^[3]` where the segments are admissible with it; Algorithm 1 (nearest
    /// rule) only at the knots of segments that are not, repeated until every segment is
    /// admissible or every knot is treated (then Theorem 2 holds everywhere). The default:
    /// it keeps the estimated data, and with them the motion's shape, wherever it can.
    #[default]
    Repair,
}

fn v4(a: [f64; 4]) -> DVec4 {
    DVec4::from_array(a)
}
fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

impl Prepared {
    /// Knot `i`'s quaternion datum `v` (of `q`, `U`, `U^[2]` or `U^[3]`, as interpolated:
    /// normalised and sign-aligned) in the project's scale and sign, the inverse of steps 1–2:
    /// `v |Q_i| (-1 if flipped)`. What the project must hold to reproduce `v` when pinned.
    pub fn to_project_scale(&self, i: usize, v: DVec4) -> DVec4 {
        let sign = if self.flipped[i] { -1.0 } else { 1.0 };
        v * (self.input_norm[i] * sign)
    }

    /// Runs the pipeline of the module documentation.
    ///
    /// # Errors
    /// [`InputError`] from [`Project::validate`]: the data cannot be interpolated at all.
    /// (Failures of Algorithm 1 are not errors here: they are recorded in `algorithm1`.)
    pub fn new(project: &Project) -> Result<Self, InputError> {
        Self::new_sharing(project).map(|(p, _)| p)
    }

    /// [`Prepared::new`], with the segments' frames (6) that Algorithm 1 built on the final `q`,
    /// `u` (`None` where it did not run or a frame is singular), for the spherical solve to use
    /// instead of building each again ([`crate::spline::SphericalSpline::solve_framed`]).
    ///
    /// # Errors
    /// As [`Prepared::new`].
    pub(crate) fn new_sharing(project: &Project) -> Result<(Self, Option<Frames>), InputError> {
        project.validate()?;
        let kf = &project.keyframes;
        let n1 = kf.len();
        let mut q = Vec::with_capacity(n1);
        let mut flipped = Vec::with_capacity(n1);
        let mut input_norm = Vec::with_capacity(n1);
        let mut given_u = Vec::with_capacity(n1);
        let mut given_u2 = Vec::with_capacity(n1);
        let mut given_u3 = Vec::with_capacity(n1);
        for (i, k) in kf.iter().enumerate() {
            let raw = v4(k.q);
            let norm = raw.length();
            let mut s = 1.0 / norm;
            let qi = raw * s;
            let flip = i > 0 && qi.dot(q[i - 1]) < 0.0;
            if flip {
                s = -s;
            }
            q.push(raw * s);
            flipped.push(flip);
            input_norm.push(norm);
            given_u.push(k.u.map(|x| v4(x) * s));
            given_u2.push(k.u2.map(|x| v4(x) * s));
            given_u3.push(k.u3.map(|x| v4(x) * s));
        }
        let c: Vec<DVec3> = kf.iter().map(|k| v3(k.c)).collect();
        let has_times = kf.iter().all(|k| k.time.is_some());
        let param: Vec<f64> =
            if has_times { kf.iter().map(|k| k.time.unwrap_or(0.0)).collect() } else { estimate::centripetal(&q, &c) };
        let times = if has_times {
            param.clone()
        } else {
            let total = param[n1 - 1];
            let scale = if total > 0.0 { (n1 - 1) as f64 / total } else { 1.0 };
            param.iter().map(|t| t * scale).collect()
        };
        let src = |given: bool| if given { Source::Given } else { Source::Estimated };
        let given_f: Vec<Option<DVec3>> = kf.iter().map(|k| k.f.map(v3)).collect();
        let given_f2: Vec<Option<DVec3>> = kf.iter().map(|k| k.f2.map(v3)).collect();
        let given_f3: Vec<Option<DVec3>> = kf.iter().map(|k| k.f3.map(v3)).collect();
        // Step 4: velocities, then curvature data.
        let mut spline = vec![false; n1];
        let mut fixed_phi = vec![None; n1 - 1];
        let mut inner_knots = Vec::new();
        let (mut u, mut u2, mut u3, f, f2, f3) = match project.estimator {
            Estimator::LogMap | Estimator::Spline => {
                let (rot, cen) = if project.estimator == Estimator::Spline {
                    // Fit only what some keyframe takes: rotations where no rotation datum is
                    // pinned, centres where a centre datum is missing.
                    let need_q =
                        (0..n1).any(|i| given_u[i].is_none() && given_u2[i].is_none() && given_u3[i].is_none());
                    let need_c =
                        (0..n1).any(|i| given_f[i].is_none() || given_f2[i].is_none() || given_f3[i].is_none());
                    let body = body_rests(&q, &c);
                    let rest = logmap::rests(n1, |j| equal_orientations(q[j - 1], q[j]));
                    let mut rest_runs = crate::orientation_rests::ClampedRuns::default();
                    let (fitted, fitted_c) = match (need_q, need_c) {
                        (true, true) => {
                            // Inner knots only where Algorithm 1 does not run on every knot (it
                            // would move the keyframes' U^[3] around the inner knots' spline data,
                            // out of the spline: the paper's mode keeps its knots).
                            let split = !project.algorithm1 || project.u3_rule == U3Mode::Repair;
                            let (r, cd, inner) = spline_estimator::data_with_inner_knots(&param, &q, &c, &body, split);
                            inner_knots = inner;
                            // Only with a rest of the orientation alone (the centre moving):
                            // the centres' jets are a fit of their own.
                            if split && (0..n1).any(|i| rest[i] && !body[i]) {
                                rest_runs = crate::orientation_rests::clamped_runs(
                                    &param,
                                    &q,
                                    &body,
                                    spline_estimator::centre_jets(&param, &c, &body),
                                );
                            }
                            (r, cd)
                        }
                        (true, false) => (spline_estimator::rotation_data(&param, &q, &body), vec![None; n1]),
                        (false, true) => (vec![None; n1], spline_estimator::centre_data(&param, &c, &body)),
                        (false, false) => (vec![None; n1], vec![None; n1]),
                    };
                    let zero_or: Vec<[DVec4; 3]> = fitted.iter().map(|d| d.unwrap_or([DVec4::ZERO; 3])).collect();
                    let clamped: Vec<bool> = fitted.iter().map(Option::is_some).collect();
                    spline = spline_keyframes(&q, &zero_or, &clamped, &[&given_u, &given_u2, &given_u3]);
                    for (s, d) in spline.iter_mut().zip(&fitted) {
                        *s &= d.is_some();
                    }
                    // The log map where the spline's data are not taken (planar segments, rests
                    // and their neighbours, pinned rotation data), except where U is pinned: the
                    // local polynomials below replace all of it there (the planar runs use
                    // keyframes without pinned data only).
                    let log = logmap::rotation_data_where(&param, &q, &given_u, |i| !spline[i] && given_u[i].is_none());
                    let mut rot: Vec<[DVec4; 3]> =
                        (0..n1).map(|i| if spline[i] { zero_or[i] } else { log[i] }).collect();
                    choose_planar_runs(
                        &param,
                        &q,
                        &[&given_u, &given_u2, &given_u3],
                        &SplineFit::new(&fitted, &inner_knots),
                        &mut rot,
                        &mut spline,
                        &mut fixed_phi,
                    );
                    take_clamped_runs(
                        rest_runs,
                        &[&given_u, &given_u2, &given_u3],
                        &mut rot,
                        &mut spline,
                        &mut fixed_phi,
                        &mut inner_knots,
                    );
                    // Where U is pinned, the paper's local polynomials through the given
                    // velocities (Example 4's estimator) give U^[2] and U^[3]: on curve (38) with
                    // exact U they are within 1.5e-3 rad at every spacing, the log map's windows
                    // 2.8 rad at h = 1 and 3e-3 at h = 1/32.
                    let u_all: Vec<DVec4> = (0..n1).map(|i| given_u[i].unwrap_or(rot[i][0])).collect();
                    for i in 0..n1 {
                        if given_u[i].is_some() && !rest[i] && (given_u2[i].is_none() || given_u3[i].is_none()) {
                            let (e2, e3) = estimate::curvature_quaternions(&param, &q, &u_all, i);
                            rot[i][1] = e2;
                            rot[i][2] = e3;
                        }
                    }
                    let cen = if !need_c {
                        // Every centre datum is given: nothing estimated is taken.
                        vec![[DVec3::ZERO; 3]; n1]
                    } else if fitted_c.iter().all(Option::is_some) {
                        fitted_c.into_iter().map(|d| d.unwrap_or([DVec3::ZERO; 3])).collect()
                    } else {
                        let log_c = logmap::centre_data(&param, &c, &given_f);
                        fitted_c.into_iter().zip(log_c).map(|(d, l)| d.unwrap_or(l)).collect()
                    };
                    (rot, cen)
                } else {
                    (logmap::rotation_data(&param, &q, &given_u), logmap::centre_data(&param, &c, &given_f))
                };
                let pick4 = |g: &[Option<DVec4>], k: usize| -> Vec<DVec4> {
                    (0..n1).map(|i| g[i].unwrap_or(rot[i][k])).collect()
                };
                let pick3 = |g: &[Option<DVec3>], k: usize| -> Vec<DVec3> {
                    (0..n1).map(|i| g[i].unwrap_or(cen[i][k])).collect()
                };
                (
                    pick4(&given_u, 0),
                    pick4(&given_u2, 1),
                    pick4(&given_u3, 2),
                    pick3(&given_f, 0),
                    pick3(&given_f2, 1),
                    pick3(&given_f3, 2),
                )
            }
            Estimator::PaperLocal => {
                let u: Vec<DVec4> = (0..n1)
                    .map(|i| given_u[i].unwrap_or_else(|| estimate::velocity_quaternion(&param, &q, i)))
                    .collect();
                let f: Vec<DVec3> =
                    (0..n1).map(|i| given_f[i].unwrap_or_else(|| estimate::centre_velocity(&param, &c, i))).collect();
                let (mut u2, mut u3, mut f2, mut f3) = (vec![], vec![], vec![], vec![]);
                for i in 0..n1 {
                    let need_q = given_u2[i].is_none() || given_u3[i].is_none();
                    let (e2, e3) = if need_q {
                        estimate::curvature_quaternions(&param, &q, &u, i)
                    } else {
                        (DVec4::ZERO, DVec4::ZERO)
                    };
                    u2.push(given_u2[i].unwrap_or(e2));
                    u3.push(given_u3[i].unwrap_or(e3));
                    let need_c = given_f2[i].is_none() || given_f3[i].is_none();
                    let (g2, g3) =
                        if need_c { estimate::centre_curvature(&param, &c, &f, i) } else { (DVec3::ZERO, DVec3::ZERO) };
                    f2.push(given_f2[i].unwrap_or(g2));
                    f3.push(given_f3[i].unwrap_or(g3));
                }
                (u, u2, u3, f, f2, f3)
            }
        };
        let pinned: Vec<[bool; 3]> =
            (0..n1).map(|i| [given_u[i].is_some(), given_u2[i].is_some(), given_u3[i].is_some()]).collect();
        // The spline's own data (at rests it came to rest at, too) are consistent segment by
        // segment: the rest handling leaves them as they are, like pinned data.
        let keep: Vec<[bool; 3]> = (0..n1).map(|i| if spline[i] { [true; 3] } else { pinned[i] }).collect();
        for i in project_next_to_rests(&param, &q, &c, (&mut u, &mut u2, &mut u3), &keep, &spline) {
            spline[i] = false;
        }
        start_from_rest_with_jerk(&param, &q, &c, &mut u3, &keep);
        solve_jerks(&param, &q, &c, [&u, &u2], &mut u3, &keep, &mut fixed_phi);
        let sources: Vec<Sources> = (0..n1)
            .map(|i| Sources {
                u: src(given_u[i].is_some()),
                u2: src(given_u2[i].is_some()),
                u3: src(given_u3[i].is_some()),
                f: src(given_f[i].is_some()),
                f2: src(given_f2[i].is_some()),
                f3: src(given_f3[i].is_some()),
            })
            .collect();
        let mut prepared = Prepared {
            times,
            param,
            q,
            u,
            u2_input: u2.clone(),
            u3_input: u3.clone(),
            u2,
            u3,
            c,
            f,
            f2,
            f3,
            flipped,
            input_norm,
            sources_input: sources.clone(),
            spline,
            phi: fixed_phi,
            sources,
            u3_given: given_u3.iter().map(Option::is_some).collect(),
            algorithm1: None,
            options: project.algorithm1.then_some(Algorithm1Options {
                gamma: project.gamma,
                last_knot_distance: project.last_knot_distance,
                rule: match project.u3_rule {
                    U3Mode::Bisector => U3Rule::Bisector,
                    U3Mode::Nearest | U3Mode::Repair => U3Rule::Nearest,
                },
                margin: project.margin,
            }),
            keyframe_knot: (0..n1).collect(),
            inner: vec![false; n1],
        };
        prepared.insert_inner_knots(&inner_knots);
        // Step 5 (for the repair mode, [`crate::motion::Motion::new`] calls it per round).
        let mut frames = None;
        if project.algorithm1 && project.u3_rule != U3Mode::Repair {
            prepared.apply_algorithm1_cached(None, true, &mut frames);
        }
        Ok((prepared, frames))
    }

    /// Runs Algorithm 1 from the estimated or given data at the knots `mask` selects (all when
    /// `None`), replacing `u2`, `u3` and their sources. Given `U^[3]` are kept, and the
    /// modification of `U^[2]` where (37) fails (Lines 5–7) applies only at knots whose `U^[3]`
    /// Algorithm 1 computes: it exists to make room for that `U^[3]`. Does nothing when the
    /// project has Algorithm 1 off.
    pub fn apply_algorithm1(&mut self, mask: Option<&[bool]>) {
        self.apply_algorithm1_with(mask, true);
    }

    /// [`Prepared::apply_algorithm1`]; with `modify` false, `U^[2]` is never modified (the
    /// repair mode's first rounds, which move only `U^[3]`).
    pub fn apply_algorithm1_with(&mut self, mask: Option<&[bool]>, modify: bool) {
        self.apply_algorithm1_cached(mask, modify, &mut None);
    }

    /// [`Prepared::apply_algorithm1_with`] with the segments' frames (6) in `frames`: used when
    /// present (they must be those of these `q`, `u`), otherwise built by Algorithm 1 and left
    /// there for the spherical solve or the next round. The same result to the bit.
    pub(crate) fn apply_algorithm1_cached(&mut self, mask: Option<&[bool]>, modify: bool, frames: &mut Option<Frames>) {
        let Some(opts) = self.options else { return };
        // Algorithm 1 acts only at knots whose U^[3] it computes (not given); the others keep
        // their U^[2] and U^[3] as they are.
        let active: Vec<bool> = (0..self.len()).map(|i| !self.u3_given[i] && mask.is_none_or(|m| m[i])).collect();
        let may_modify: Vec<bool> = active.iter().map(|&a| a && modify).collect();
        self.u2.clone_from(&self.u2_input);
        self.u3.clone_from(&self.u3_input);
        self.sources.clone_from(&self.sources_input);
        let r = algorithm1_cached(
            frames,
            &self.q,
            &self.u,
            &self.u2_input,
            Some(&self.u3_input),
            Some(&active),
            Some(&may_modify),
            &opts,
            StepOrder::ModifyFirst,
        );
        if let Ok(res) = &r {
            for m in &res.modifications {
                self.u2[m.keyframe] = m.after;
                self.sources[m.keyframe].u2 = Source::Modified;
            }
            for i in 0..self.len() {
                if active[i] {
                    self.u3[i] = res.u3[i];
                    self.sources[i].u3 = Source::Algorithm1;
                }
            }
        }
        self.algorithm1 = Some(r);
    }

    /// The root to take on segment `l` when the project names none: the spline itself where
    /// both ends have the spline's data ([`Prepared::spline`]), otherwise the paper's minimal
    /// length.
    pub fn root_choice(&self, l: usize) -> RootChoice {
        if self.spline[l - 1] && self.spline[l] {
            let h = self.param[l] - self.param[l - 1];
            RootChoice::NearestU(h * h)
        } else {
            RootChoice::MinimalLength
        }
    }

    /// The number of knots, `N + 1`: the keyframes, and any inner knots
    /// ([`Prepared::keyframe_count`] counts the keyframes alone).
    pub fn len(&self) -> usize {
        self.q.len()
    }

    /// Always false: a prepared project has at least two keyframes.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// The data of segment `l` (1-based) for the spherical solve.
    pub fn segment_data(&self, l: usize) -> crate::segment::SegmentData {
        crate::segment::SegmentData {
            q: [self.q[l - 1], self.q[l]],
            u: [self.u[l - 1], self.u[l]],
            u2: [self.u2[l - 1], self.u2[l]],
            u3: [self.u3[l - 1], self.u3[l]],
        }
    }
}
