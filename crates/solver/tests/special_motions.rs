//! Motions with constant and planar segments ([`g3motion_solver::special`]) built from poses and
//! times alone: a turntable, a door that turns while it slides, a pure translation, a pause, a
//! half turn in one segment; each against the exact motion it was sampled from. Then (3) checked
//! from the control points alone on every special segment, G^3 of body-point trajectories at every
//! interior knot, a sweep of keyframes leaving a turntable's plane by `eps`, and three keyframes
//! of a non-planar rotation.
//!
//! Run with `--nocapture` to see the numbers quoted in `docs/special-motions.md`.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

mod verify_common;

use g3motion_solver::quat::{mul, to_dquat};
use g3motion_solver::special::SegmentKind;
use g3motion_solver::{Candidate, Keyframe, Motion, Project, SegmentData};
use glam::{DQuat, DVec3, DVec4};
use std::f64::consts::PI;
use verify_common::{
    derivative_noise, end_derivatives, g3_jumps, jet_with_errors, knot_jumps, lstsq, trajectory_size, verify_candidate,
};

/// An exact motion: orientation (scalar-first, unit) and centre as functions of time.
type Exact = Box<dyn Fn(f64) -> (DVec4, DVec3)>;

/// The unit quaternion of a rotation by `angle` about the unit axis `n`.
fn axis_quat(n: DVec3, angle: f64) -> DVec4 {
    let (s, c) = (0.5 * angle).sin_cos();
    DVec4::new(c, s * n.x, s * n.y, s * n.z)
}

/// A project of poses sampled from `exact` at `times` (no derivative data), default settings.
fn project_from(times: &[f64], exact: &dyn Fn(f64) -> (DVec4, DVec3)) -> Project {
    let keyframes = times
        .iter()
        .map(|&t| {
            let (q, c) = exact(t);
            Keyframe { time: Some(t), ..Keyframe::pose(q.to_array(), c.to_array()) }
        })
        .collect();
    Project { keyframes, ..Project::default() }
}

/// The rotation angle between two unit quaternions (of either sign): `4 asin(|a -+ b| / 2)`,
/// accurate for tiny angles (unlike `2 acos |<a, b>|`).
fn rotation_distance(a: DQuat, b: DQuat) -> f64 {
    let chord = (a - b).length().min((a + b).length());
    4.0 * (0.5 * chord).min(1.0).asin()
}

/// Equally spaced times over the motion's time range.
fn sample_times(m: &Motion, samples: usize) -> Vec<f64> {
    let (t0, t1) = m.time_range();
    (0..=samples).map(|i| t0 + (t1 - t0) * i as f64 / samples as f64).collect()
}

/// The largest rotation angle and centre distance between the motion and `exact` at equal times.
fn errors_vs_exact(m: &Motion, exact: &dyn Fn(f64) -> (DVec4, DVec3), samples: usize) -> (f64, f64) {
    let (mut rot, mut pos): (f64, f64) = (0.0, 0.0);
    for t in sample_times(m, samples) {
        let pose = m.pose_at_time(t);
        let (q, c) = exact(t);
        rot = rot.max(rotation_distance(pose.rotation, to_dquat(q)));
        pos = pos.max((pose.translation - c).length());
    }
    (rot, pos)
}

/// The smallest `|q|^2` over the solved segments (`+inf` if none is solved).
fn min_norm(m: &Motion) -> f64 {
    m.segments().iter().filter_map(|s| s.norm_minimum()).map(|(_, r)| r).fold(f64::INFINITY, f64::min)
}

fn kinds(m: &Motion) -> Vec<SegmentKind> {
    m.spherical().segments.iter().map(|s| s.kind).collect()
}

fn assert_admissible(m: &Motion, name: &str) {
    for (s, ms) in m.spherical().segments.iter().zip(m.segments()) {
        assert!(s.candidate().is_some(), "{name}, segment {}: {:?}", s.segment, s.status().err());
        assert!(!ms.is_fallback() && ms.failure.is_none(), "{name}, segment {}: fallback", ms.segment);
    }
    assert!(m.all_admissible(), "{name}");
}

// ---------------------------------------------------------------------------------------------
// The motions.

/// 90° a second about z, centre fixed at the origin.
fn turntable() -> (Project, Exact) {
    let exact = |t: f64| (axis_quat(DVec3::Z, 0.5 * PI * t), DVec3::ZERO);
    (project_from(&[0.0, 1.0, 2.0, 3.0, 4.0], &exact), Box::new(exact))
}

/// 22.5° a second about x while sliding along x at 0.5 units a second.
fn door_and_slide() -> (Project, Exact) {
    let exact = |t: f64| (axis_quat(DVec3::X, 22.5f64.to_radians() * t), DVec3::new(0.5 * t, 0.0, 0.0));
    (project_from(&[0.0, 1.0, 2.0, 3.0, 4.0], &exact), Box::new(exact))
}

/// A constant tilted orientation, the centre on a cubic path; uneven keyframe times.
fn slide() -> (Project, Exact) {
    let q = DVec4::new(0.9, 0.1, -0.3, 0.2).normalize();
    let exact = move |t: f64| (q, DVec3::new(t, 0.5 * t * t - 0.1 * t * t * t, 0.2 * t * t * t));
    (project_from(&[0.0, 0.8, 2.0, 2.5, 4.0], &exact), Box::new(exact))
}

/// The axis of the pause.
fn pause_axis() -> DVec3 {
    DVec3::new(1.0, 1.0, 2.0).normalize()
}

/// 45° a second about a tilted axis for two seconds (the centre moving along x), a rest from
/// t = 2 to t = 3, then 45° a second on (the centre moving along y). The "exact" motion is this
/// piecewise constant-speed motion; the interpolant slows down into and out of the rest (zero
/// data at the rest's knots), so only the keyframes and the rest itself are reproduced.
fn pause() -> (Project, Exact) {
    let n = pause_axis();
    let w = 45f64.to_radians();
    let exact = move |t: f64| {
        let (angle, c) = if t <= 2.0 {
            (w * t, DVec3::new(0.5 * t, 0.0, 0.0))
        } else if t <= 3.0 {
            (2.0 * w, DVec3::new(1.0, 0.0, 0.0))
        } else {
            (w * (t - 1.0), DVec3::new(1.0, 0.5 * (t - 3.0), 0.0))
        };
        (axis_quat(n, angle), c)
    };
    (project_from(&[0.0, 1.0, 2.0, 3.0, 4.0, 5.0], &exact), Box::new(exact))
}

/// A half turn in one segment about a tilted axis, the centre moving.
fn half_turn() -> (Project, Exact) {
    let n = DVec3::new(0.3, -0.5, 0.8).normalize();
    let exact = move |t: f64| (axis_quat(n, PI * t), DVec3::new(t, 0.0, -0.5 * t));
    (project_from(&[0.0, 1.0], &exact), Box::new(exact))
}

/// Every motion of the tests above, by name.
fn special_motions() -> Vec<(&'static str, Project, Exact)> {
    let mut v = Vec::new();
    for (name, f) in [
        ("turntable", turntable as fn() -> (Project, Exact)),
        ("door and slide", door_and_slide),
        ("slide", slide),
        ("pause", pause),
        ("half turn", half_turn),
    ] {
        let (p, e) = f();
        v.push((name, p, e));
    }
    v
}

// ---------------------------------------------------------------------------------------------
// 1.–5.: the motions against their exact motions.

#[test]
fn turntable_is_planar_and_reproduced() {
    let (p, exact) = turntable();
    let m = Motion::new(&p).unwrap();
    assert_admissible(&m, "turntable");
    assert_eq!(kinds(&m), vec![SegmentKind::Planar; 4]);
    let (rot, pos) = errors_vs_exact(&m, &exact, 400);
    let r = min_norm(&m);
    println!(
        "turntable: {} segments planar; rotation error {rot:.3e} rad, centre error {pos:.3e}, min |q|^2 {r:.6}",
        4
    );
    assert!(rot <= 1e-4, "rotation error {rot:e}");
    assert!(pos <= 1e-12, "the centre stays at the origin: {pos:e}");
    assert!(r >= 0.25, "min |q|^2 {r}");
    // The time maps are linear: the keyframes are passed at their times.
    for (i, k) in p.keyframes.iter().enumerate() {
        let s = m.param_at_time(k.time.unwrap());
        assert!((s - i as f64).abs() < 1e-12, "keyframe {i}: {s}");
    }
}

#[test]
fn door_and_slide_is_planar_and_reproduced() {
    let (p, exact) = door_and_slide();
    let m = Motion::new(&p).unwrap();
    assert_admissible(&m, "door and slide");
    assert_eq!(kinds(&m), vec![SegmentKind::Planar; 4]);
    let (rot, pos) = errors_vs_exact(&m, &exact, 400);
    let r = min_norm(&m);
    println!("door and slide: rotation error {rot:.3e} rad, centre error {pos:.3e}, min |q|^2 {r:.6}");
    assert!(rot <= 1e-4, "rotation error {rot:e}");
    assert!(pos <= 1e-4, "centre error {pos:e}");
    assert!(r >= 0.25, "min |q|^2 {r}");
}

#[test]
fn slide_is_constant_and_reproduced() {
    let (p, exact) = slide();
    let m = Motion::new(&p).unwrap();
    assert_admissible(&m, "slide");
    assert_eq!(kinds(&m), vec![SegmentKind::Constant; 4]);
    let q0 = to_dquat(exact(0.0).0);
    let mut turn: f64 = 0.0;
    for t in sample_times(&m, 400) {
        turn = turn.max(rotation_distance(m.pose_at_time(t).rotation, q0));
    }
    let (rot, pos) = errors_vs_exact(&m, &exact, 400);
    println!("slide: orientation moves by {turn:.3e} rad; rotation error {rot:.3e} rad, centre error {pos:.3e}");
    assert!(turn <= 1e-12, "orientation not constant: {turn:e}");
    // The centre is a cubic, its estimated data exact: the degree-7 w of (4) reproduces it.
    assert!(pos <= 1e-9, "centre error {pos:e}");
}

#[test]
fn pause_is_a_constant_segment_between_planar_ones() {
    let (p, exact) = pause();
    let m = Motion::new(&p).unwrap();
    assert_admissible(&m, "pause");
    use SegmentKind::{Constant, Planar};
    assert_eq!(kinds(&m), vec![Planar, Planar, Constant, Planar, Planar]);
    // During the rest: the orientation and the centre of keyframe 2.
    let (q2, c2) = exact(2.0);
    let (mut turn, mut drift): (f64, f64) = (0.0, 0.0);
    for i in 0..=200 {
        let t = 2.0 + i as f64 / 200.0;
        let pose = m.pose_at_time(t);
        turn = turn.max(rotation_distance(pose.rotation, to_dquat(q2)));
        drift = drift.max((pose.translation - c2).length());
    }
    // At the keyframes, and against the piecewise constant-speed motion (which the interpolant
    // leaves near the rest, where it slows down).
    let mut at_keys: f64 = 0.0;
    for k in &p.keyframes {
        let t = k.time.unwrap();
        at_keys = at_keys.max(rotation_distance(m.pose_at_time(t).rotation, to_dquat(exact(t).0)));
    }
    let (rot, pos) = errors_vs_exact(&m, &exact, 500);
    let r = min_norm(&m);
    // The angular speed at the rest's knots (zero) and in the middle of the turns.
    let speed = |t: f64| m.pose_velocity_at_time(t).angular.length();
    println!(
        "pause: kinds {:?}; during the rest the orientation moves {turn:.3e} rad and the centre {drift:.3e}; \
         at the keyframes {at_keys:.3e} rad; against the piecewise constant-speed motion {rot:.3e} rad, {pos:.3e}; \
         angular speed at t = 0.5, 2, 3, 4.5: {:.4} {:.3e} {:.3e} {:.4} (exact {:.4}); min |q|^2 {r:.6}",
        kinds(&m).iter().map(|k| k.label()).collect::<Vec<_>>(),
        speed(0.5),
        speed(2.0),
        speed(3.0),
        speed(4.5),
        45f64.to_radians()
    );
    assert!(turn <= 1e-9, "orientation moves during the rest: {turn:e}");
    assert!(drift <= 1e-9, "centre moves during the rest: {drift:e}");
    assert!(at_keys <= 1e-12, "{at_keys:e}");
    assert!(speed(2.0) <= 1e-9 && speed(3.0) <= 1e-9, "the body comes to rest");
    // The segments next to the rest dip (see docs/special-motions.md); the solver's own warning level.
    assert!(r >= g3motion_solver::solution::NORM_WARNING, "min |q|^2 {r}");
}

#[test]
fn half_turn_in_one_segment_is_planar() {
    let (p, exact) = half_turn();
    let m = Motion::new(&p).unwrap();
    assert_admissible(&m, "half turn");
    assert_eq!(kinds(&m), vec![SegmentKind::Planar]);
    let (rot, pos) = errors_vs_exact(&m, &exact, 400);
    let r = min_norm(&m);
    println!("half turn (180° in one segment): rotation error {rot:.3e} rad, centre error {pos:.3e}, min |q|^2 {r:.6}");
    assert!(rot <= 1e-5, "rotation error {rot:e}");
    assert!(pos <= 1e-5, "centre error {pos:e}");
    assert!(r >= 0.25, "min |q|^2 {r}");
}

// ---------------------------------------------------------------------------------------------
// 6.: (3) from the control points alone.

/// `|U_j|` at most this (relative to `|Q_j| = 1`) counts as zero: the end of a rest, or a
/// keyframe where the estimated motion starts from rest.
const ZERO_VELOCITY: f64 = 1e-12;

/// (3) at end `j` from the control points alone, as [`verify_candidate`] checks it, for one end
/// (so that a segment whose other end has `U = 0` can be checked too). With `U_j != 0`: the three
/// least-squares problems of `verify_candidate`. With `U_j = 0`, (3) reads
/// `q' = lambda_1 Q`, `q'' = lambda_2 Q + phi_1^2 U^[2]`,
/// `q''' = lambda_3 Q + phi_1^3 U^[3] + 3 (lambda_1 phi_1^2 + phi_1 phi_2) U^[2]`, and `phi_1`,
/// `phi_2` are recovered from the coefficients of `U^[2]` (when it is not zero; otherwise only
/// `lambda` is recovered, with the candidate's `phi_1`).
///
/// Returns the largest relative residual (excess over the control points' rounding noise, over
/// the sum of the norms of the terms), after asserting that the recovered `phi_{j,1..3}` are the
/// linear reparameterisation `(h, 0, 0)` and the recovered `lambda_{j,k}` the candidate's.
fn verify_end(data: &SegmentData, cand: &Candidate, j: usize, h: f64, what: &str) -> f64 {
    verify_end_with(data, cand, j, h, what, true)
}

/// [`verify_end`]; with `linear` false the candidate's reparameterisation may be any (a
/// subspace segment's): the recovered `phi` are compared with the candidate's own, and the
/// bounds on `phi_{j,1}` and the zeros of `phi_{j,2}, phi_{j,3}` are not asked for.
fn verify_end_with(data: &SegmentData, cand: &Candidate, j: usize, h: f64, what: &str, linear: bool) -> f64 {
    let d = end_derivatives(&cand.control_points)[j];
    let noise = derivative_noise(&cand.control_points)[j];
    let (q, u, u2, u3) = (data.q[j], data.u[j], data.u2[j], data.u3[j]);
    let excess = |r: DVec4, k: usize, size: f64| {
        let e = (r.length() - noise[k]).max(0.0);
        if e > 0.0 { e / size } else { 0.0 }
    };
    let moving = u.length() > ZERO_VELOCITY;
    // phi_{j,1} = 0 only at the end of a constant segment where the turn beside it starts from
    // rest with a jerk or a deceleration (U = 0, U^[2] or U^[3] != 0): the segment does not
    // move, so (3) holds there with any reparameterisation.
    let jerk_end = cand.phi[j][0] == 0.0
        && cand.control_points.iter().all(|b| (*b - cand.control_points[0]).length() <= 1e-12)
        && u.length() == 0.0
        && (u2.length() > 0.0 || u3.length() > 0.0);
    let (lambda, phi, residual): ([f64; 3], [Option<f64>; 3], [f64; 3]);
    if jerk_end {
        // q', q'', q''' vanish: (3) with every lambda zero.
        let e = |k: usize| excess(d[k + 1], k, d[k + 1].length());
        (lambda, phi, residual) = ([0.0; 3], [None; 3], [e(0), e(1), e(2)]);
    } else if moving {
        let ([l1, f1], r1) = lstsq([q, u], d[1]);
        let e1 = excess(r1, 0, d[1].length() + (q * l1).length() + (u * f1).length());
        let t2 = u2 * (f1 * f1);
        let ([l2, x], r2) = lstsq([q, u], d[2] - t2);
        let f2 = x - 2.0 * l1 * f1;
        let e2 = excess(r2, 1, d[2].length() + t2.length() + (q * l2).length() + (u * x).length());
        let t3a = u3 * (f1 * f1 * f1);
        let t3b = u2 * (3.0 * (l1 * f1 * f1 + f1 * f2));
        let ([l3, y], r3) = lstsq([q, u], d[3] - t3a - t3b);
        let f3 = y - 3.0 * l2 * f1 - 3.0 * l1 * f2;
        let e3 = excess(r3, 2, d[3].length() + t3a.length() + t3b.length() + (q * l3).length() + (u * y).length());
        (lambda, phi, residual) = ([l1, l2, l3], [Some(f1), Some(f2), Some(f3)], [e1, e2, e3]);
    } else {
        let ([l1], r1) = lstsq([q], d[1]);
        let e1 = excess(r1, 0, d[1].length() + (q * l1).length());
        if u2.length() > ZERO_VELOCITY {
            let ([l2, f1sq], r2) = lstsq([q, u2], d[2]);
            let e2 = excess(r2, 1, d[2].length() + (q * l2).length() + (u2 * f1sq).length());
            let p1 = f1sq.sqrt();
            let t3a = u3 * (p1 * p1 * p1);
            let t3b = u2 * (3.0 * l1 * p1 * p1);
            let ([l3, z], r3) = lstsq([q, u2], d[3] - t3a - t3b);
            let e3 = excess(r3, 2, d[3].length() + t3a.length() + t3b.length() + (q * l3).length() + (u2 * z).length());
            (lambda, phi, residual) = ([l1, l2, l3], [Some(p1), Some(z / (3.0 * p1)), None], [e1, e2, e3]);
        } else {
            // No rotation datum of order 1 or 2: q'' along Q, q''' along Q plus phi_1^3 U^[3].
            let p1 = cand.phi[j][0];
            let t3 = u3 * (p1 * p1 * p1);
            let ([l2], r2) = lstsq([q], d[2]);
            let ([l3], r3) = lstsq([q], d[3] - t3);
            let e2 = excess(r2, 1, d[2].length() + (q * l2).length());
            let e3 = excess(r3, 2, d[3].length() + (q * l3).length() + t3.length());
            (lambda, phi, residual) = ([l1, l2, l3], [None; 3], [e1, e2, e3]);
        }
    }
    // The reparameterisation is linear, except at the moving end of a segment next to a rest,
    // where phi_{j,1} may be stretched (special::rest_adjacent): phi_{j,2} = phi_{j,3} = 0
    // always.
    let want = if linear { [cand.phi[j][0], 0.0, 0.0] } else { cand.phi[j] };
    assert!(
        jerk_end || !linear || (cand.phi[j][0] >= h / 4.0 - 1e-15 && cand.phi[j][0] <= 4.0 * h + 1e-15),
        "{what} end {j}: phi {:?}",
        cand.phi[j]
    );
    let base = if moving { q.length().min(u.length()) } else { q.length() };
    for k in 0..3 {
        // Recovered against reported, relative to verify_candidate's scale of the order-k
        // coefficients (which covers large lambda, i.e. large control points).
        let scale = (d[k + 1].length() + noise[k] / 1e-8) / base;
        if let Some(f) = phi[k] {
            assert!(
                (f - want[k]).abs() <= verify_common::PARAM_TOL * want[k].abs().max(scale),
                "{what} end {j}: recovered phi {phi:?}, want {want:?}"
            );
        }
        assert!(
            (cand.phi[j][k] - want[k]).abs() <= 1e-15 * h,
            "{what} end {j}: the candidate's phi {:?} has phi_2 or phi_3",
            cand.phi[j]
        );
        let rep = cand.lambda[j][k];
        assert!(
            (lambda[k] - rep).abs() <= verify_common::PARAM_TOL * rep.abs().max(scale).max(1e-300),
            "{what} end {j}: recovered lambda {lambda:?} vs the candidate's {:?}",
            cand.lambda[j]
        );
    }
    residual.iter().fold(0.0, |a: f64, &b| a.max(b))
}

#[test]
fn special_segments_meet_condition_3_from_their_control_points() {
    let (mut full, mut ends, mut zero_ends) = (0, 0, 0);
    let (mut worst_full, mut worst_end): (f64, f64) = (0.0, 0.0);
    for (name, p, _) in special_motions() {
        let m = Motion::new(&p).unwrap();
        for s in &m.spherical().segments {
            if s.kind == SegmentKind::General {
                continue;
            }
            let l = s.segment;
            let what = format!("{name} segment {l} ({})", s.kind.label());
            let data = m.data().segment_data(l);
            let h = m.data().param[l] - m.data().param[l - 1];
            let cand = s.candidate().unwrap_or_else(|| panic!("{what}: {:?}", s.status().err()));
            // (5): the ends are the data.
            for (j, b) in [cand.control_points[0], cand.control_points[4]].into_iter().enumerate() {
                assert!((b - data.q[j]).length() <= 1e-14, "{what}: (5) at end {j}");
            }
            let moving = [0, 1].map(|j| data.u[j].length() > ZERO_VELOCITY);
            if moving[0] && moving[1] {
                // The shared verification of the other tests, unchanged.
                let v = verify_candidate(&data, cand);
                v.check(cand).unwrap_or_else(|e| panic!("{what}: {e}"));
                worst_full = worst_full.max(v.max_residual());
                full += 1;
            }
            for (j, &moves) in moving.iter().enumerate() {
                let e = verify_end(&data, cand, j, h, &what);
                assert!(e <= verify_common::RESIDUAL_TOL, "{what} end {j}: residual of (3) {e:e}");
                worst_end = worst_end.max(e);
                ends += 1;
                zero_ends += usize::from(!moves);
            }
        }
    }
    println!(
        "(3) from the control points: {full} special segments through verify_candidate (worst residual \
         {worst_full:.2e}); {ends} ends one by one, {zero_ends} of them with U = 0 (worst residual {worst_end:.2e})"
    );
    assert!(full >= 9 && zero_ends >= 8, "{full} {zero_ends}");
}

// ---------------------------------------------------------------------------------------------
// 7.: G^3 of body-point trajectories.

/// Body points: off-axis corners, and for the door one on its axis (a straight trajectory).
fn body_points() -> Vec<DVec3> {
    vec![
        DVec3::new(1.5, 0.0, 0.0),
        DVec3::new(0.5, 0.25, 0.125),
        DVec3::new(-0.3, 0.7, 0.2),
        DVec3::new(0.0, 0.4, -1.0),
    ]
}

#[test]
fn body_point_trajectories_are_g3_at_every_interior_knot() {
    let motions: Vec<(&str, Project)> = special_motions().into_iter().map(|(n, p, _)| (n, p)).collect();
    let mut failures = Vec::new();
    for (name, p) in motions {
        let m = Motion::new(&p).unwrap();
        assert_admissible(&m, name);
        let (w, compared, resting) = g3_jumps(&m, &body_points(), name);
        println!(
            "G^3 {name}: {compared} knots compared ({resting} at rest skipped); jumps: tangent {:.2e}, curvature {:.2e}, \
             torsion {:.2e}, dkappa/ds {:.2e}",
            w[0], w[1], w[2], w[3]
        );
        if m.segment_count() > 1 {
            assert!(compared > 0, "{name}");
        }
        // (The pause's planar segments need lambda up to 3.4e3 and carry their third derivatives
        // to about ten digits: their Frenet torsion and dkappa/ds differed by 2e-6, within the
        // rounding bound of those values, where g3_jumps measures G^3 by its definition.)
        if !w.iter().all(|x| *x <= 1e-8) {
            failures.push(format!("{name}: {w:?}"));
        }
    }
    // The door's axis point travels on a straight line: measured too.
    let m = Motion::new(&door_and_slide().0).unwrap();
    let (w, compared, _) = g3_jumps(&m, &[DVec3::new(0.7, 0.0, 0.0)], "door axis");
    println!(
        "G^3 door axis point (straight): {compared} knots; jumps {:.2e} {:.2e} {:.2e} {:.2e}",
        w[0], w[1], w[2], w[3]
    );
    if !w.iter().all(|x| *x <= 1e-8) {
        failures.push(format!("door axis: {w:?}"));
    }
    assert!(failures.is_empty(), "G^3 jumps above the tolerance: {failures:#?}");
}

/// The G^3 measure can fail: at every interior knot of the special motions (and a general
/// motion from poses), the right-hand jet of each body point's trajectory is changed by
/// `1e-7 |p'''|` in its third derivative, along the binormal (a torsion jump) and along the
/// principal normal (a jump of kappa'), and by `1e-7 |p''|` in its second along the normal (a
/// curvature jump); `knot_jumps` must report more than `1e-8` for each, and at most `1e-8` for
/// the jets as they are.
#[test]
fn g3_measure_detects_a_jump_in_the_third_derivative() {
    let mut motions: Vec<(&str, Project)> = special_motions().into_iter().map(|(n, p, _)| (n, p)).collect();
    let mut rng = verify_common::Rng::new(9);
    let general: Vec<Keyframe> = (0..6)
        .map(|i| {
            let v = DVec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let q = axis_quat(v.normalize(), 0.3 * i as f64 + v.length());
            Keyframe { time: Some(i as f64), ..Keyframe::pose(q.to_array(), (v * 2.0).to_array()) }
        })
        .collect();
    motions.push(("general", Project { keyframes: general, ..Project::default() }));
    let (mut knots, mut missed) = (0, Vec::new());
    for (name, p) in motions {
        let m = Motion::new(&p).unwrap();
        for ph in body_points() {
            let curves: Vec<_> = m.segments().iter().map(|s| s.trajectory(ph).unwrap()).collect();
            let size = trajectory_size(&curves);
            for l in 1..curves.len() {
                let ((dl, el), (dr, er)) = (jet_with_errors(&curves[l - 1], 1), jet_with_errors(&curves[l], 0));
                if dl[1].length().min(dr[1].length()) < 1e-9 * size {
                    continue;
                }
                knots += 1;
                let clean = knot_jumps(&dl, &dr, &el, &er, size);
                assert!(clean.iter().all(|x| *x <= 1e-8), "{name}, knot {l}: {clean:?}");
                let t = dr[1].normalize();
                let n = (dr[2] - t * dr[2].dot(t)).try_normalize().unwrap_or_else(|| t.any_orthonormal_vector());
                let b = t.cross(n);
                for (what, order, dir) in [("binormal", 3, b), ("normal", 3, n), ("normal, p''", 2, n)] {
                    let mut changed = dr;
                    let scale = dr[order].length().max(dr[1].length().powi(order as i32) / size.powi(order as i32 - 1));
                    changed[order] += dir * (1e-7 * scale);
                    let e = knot_jumps(&dl, &changed, &el, &er, size);
                    if !e.iter().any(|x| *x > 1e-8) {
                        missed.push(format!("{name}, p^ {ph}, knot {l}, {what}: {e:?}"));
                    }
                }
            }
        }
    }
    println!("G^3 measure: {knots} knots, a change of 1e-7 in p'' or p''' missed at {} of {}", missed.len(), 3 * knots);
    assert!(knots >= 40, "{knots}");
    assert!(missed.is_empty(), "{missed:#?}");
}

// ---------------------------------------------------------------------------------------------
// 8.: near-planar data.

/// The turntable's motion tilted out of its plane: `exp(eps sin(t) x / 2) Q(t)`.
fn tilted_turntable_motion(eps: f64) -> impl Fn(f64) -> (DVec4, DVec3) {
    move |t: f64| (mul(axis_quat(DVec3::X, eps * t.sin()), axis_quat(DVec3::Z, 0.5 * PI * t)), DVec3::ZERO)
}

/// Its keyframes at t = 0..4, poses only.
fn tilted_turntable(eps: f64) -> Project {
    project_from(&[0.0, 1.0, 2.0, 3.0, 4.0], &tilted_turntable_motion(eps))
}

/// One row of the sweep.
struct SweepRow {
    eps: f64,
    planar: usize,
    admissible: usize,
    /// Largest rotation distance to the unperturbed motion at 201 equal times.
    distance: f64,
    /// The largest angular speed.
    speed: f64,
    /// The smallest `|q|^2`.
    min_norm: f64,
}

/// Prints the sweep's table for projects made by `setup` from the tilted turntable.
fn sweep(setup: impl Fn(&mut Project), title: &str) -> Vec<SweepRow> {
    let mut p0 = tilted_turntable(0.0);
    setup(&mut p0);
    let base = Motion::new(&p0).unwrap();
    assert_eq!(kinds(&base), vec![SegmentKind::Planar; 4], "{title}");
    let times = sample_times(&base, 200);
    println!("\n{title}\n");
    println!(
        "| eps | planar | general | admissible | largest out-of-plane | distance to eps = 0 (rad) | distance to the sampled motion (rad) | max angular speed (exact {:.3}) | min \\|q\\|^2 |",
        0.5 * PI
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for e in 1..=12 {
        let eps = 10f64.powi(-e);
        let mut p = tilted_turntable(eps);
        setup(&mut p);
        let exact = tilted_turntable_motion(eps);
        let m = Motion::new(&p).unwrap();
        let count = |k: SegmentKind| m.spherical().segments.iter().filter(|s| s.kind == k).count();
        let (planar, general) = (count(SegmentKind::Planar), count(SegmentKind::General));
        let admissible = m.spherical().segments.iter().filter(|s| s.candidate().is_some()).count();
        let oop = m.spherical().segments.iter().map(|s| s.out_of_plane).fold(0.0, f64::max);
        let (mut distance, mut to_exact, mut speed): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for &t in &times {
            let pose = m.pose_at_time(t);
            distance = distance.max(rotation_distance(pose.rotation, base.pose_at_time(t).rotation));
            to_exact = to_exact.max(rotation_distance(pose.rotation, to_dquat(exact(t).0)));
        }
        // The angular speed on a finer grid (a near pole spins the body fast and briefly).
        let (t0, t1) = m.time_range();
        for i in 0..=4000 {
            speed = speed.max(m.pose_velocity_at_time(t0 + (t1 - t0) * i as f64 / 4000.0).angular.length());
        }
        let per_segment: Vec<String> = m
            .spherical()
            .segments
            .iter()
            .zip(m.segments())
            .map(|(s, ms)| {
                let r = ms.norm_minimum().map_or("fallback".to_string(), |(_, r)| format!("{r:.1e}"));
                format!("{}:{}:{r}", s.segment, &s.kind.label()[..1])
            })
            .collect();
        println!(
            "| 1e-{e} | {planar} | {general} | {admissible}/4 | {oop:.1e} | {distance:.2e} | {to_exact:.2e} | {speed:.3} | {:.1e} |  <!-- {} -->",
            min_norm(&m),
            per_segment.join(" ")
        );
        rows.push(SweepRow { eps, planar, admissible, distance, speed, min_norm: min_norm(&m) });
    }
    rows
}

#[test]
fn near_planar_sweep() {
    let rows = sweep(|_| {}, "Default settings (Algorithm 1 in the repair mode):");
    // For diagnosis: the same data without Algorithm 1 (the estimated U^[3] everywhere).
    let _ = sweep(|p| p.algorithm1 = false, "Algorithm 1 off:");
    // Every row admissible, no near pole, no spin. Below PLANAR_TOLERANCE every segment is
    // planar. Above it the segments are general, with the near-planar construction's data or the
    // spline's, whichever is closer to the reference (the near-planar from eps = 1e-4 down), and
    // the motion converges to the planar one linearly: within 1.5 eps of it up to eps = 1e-2
    // (0.98 eps measured below 1e-4, 0.93 eps above). Everywhere within 2e-4 (the spline's
    // distance from a constant-speed turn at 90° per segment) plus eps.
    for r in &rows {
        assert!(r.distance.is_finite(), "eps {:e}: {}", r.eps, r.distance);
        assert_eq!(r.admissible, 4, "eps {:e}", r.eps);
        assert!(r.min_norm >= 0.25, "eps {:e}: |q|^2 {}", r.eps, r.min_norm);
        assert!(r.speed <= 1.01 * 0.5 * PI, "eps {:e}: angular speed {}", r.eps, r.speed);
        assert!(r.distance <= 2e-4 + r.eps, "eps {:e}: distance {:e}", r.eps, r.distance);
        if r.eps <= 1e-2 {
            assert!(r.distance <= 1.5 * r.eps, "eps {:e}: distance {:e} (not converging)", r.eps, r.distance);
        }
        if r.eps <= 1e-10 {
            assert_eq!(r.planar, 4, "eps {:e}", r.eps);
        }
    }
}

/// The tilted turntable's general segments (eps from 1e-2 to 1e-9: the spline's data at 1e-2 and
/// 1e-3, the near-planar construction's below) meet (3) from their control points alone (the
/// shared independent verification), and the trajectories of body points are G^3 at every
/// interior knot to 1e-8 relative, as for the other kinds.
#[test]
fn near_planar_segments_meet_condition_3_and_are_g3() {
    let mut worst_g3 = [0.0f64; 4];
    let mut worst_residual: f64 = 0.0;
    for e in 2..=9 {
        let eps = 10f64.powi(-e);
        let m = Motion::new(&tilted_turntable(eps)).unwrap();
        assert_admissible(&m, "tilted turntable");
        for s in &m.spherical().segments {
            assert_eq!(s.kind, SegmentKind::General, "eps {eps:e}");
            let l = s.segment;
            // From 1e-4 on the near-planar construction is closer to the reference than the
            // spline (prepare::choose_planar_runs), and taken.
            if e >= 4 {
                assert!(m.data().phi[l - 1].is_some(), "eps {eps:e}, segment {l}: not the near-planar construction");
            }
            let data = m.data().segment_data(l);
            let cand = s.candidate().unwrap();
            let v = verify_candidate(&data, cand);
            v.check(cand).unwrap_or_else(|err| panic!("eps {eps:e}, segment {l}: {err}"));
            worst_residual = worst_residual.max(v.max_residual());
        }
        let (w, compared, _) = g3_jumps(&m, &body_points(), "tilted turntable");
        assert_eq!(compared, 3 * body_points().len(), "eps {eps:e}");
        for k in 0..4 {
            worst_g3[k] = worst_g3[k].max(w[k]);
        }
        assert!(w.iter().all(|x| *x <= 1e-8), "eps {eps:e}: G^3 jumps {w:?}");
    }
    println!(
        "near-planar: (3) worst residual {worst_residual:.2e}; G^3 jumps: tangent {:.2e}, curvature {:.2e}, torsion {:.2e}, dkappa/ds {:.2e}",
        worst_g3[0], worst_g3[1], worst_g3[2], worst_g3[3]
    );
}

/// Hand-typed keyframes: Euler angles stepped by 30°, 45°, ±90° or 180° about one random axis
/// per keyframe, a pause (the same orientation again) with probability 0.2, centres on a unit
/// grid, with and without times; 400 cases of 2–9 keyframes, with the centre pausing with the
/// orientation (a pause of the whole body) and going on (a pause of the orientation alone).
/// Every case has every segment admissible and `|q|^2 >= 0.25` (the smallest measured: 0.33
/// and 0.50); with pauses of the orientation alone every case is G^3 to 1e-8 at every knot
/// (`g3_jumps`) and turns at most 16.9 rad/s (measured; asserted at 20).
#[test]
fn hand_typed_turns_with_pauses_measured() {
    let (bad_body, _) = hand_typed(true);
    let (bad_orientation, _) = hand_typed(false);
    // Before the spline estimator split runs that come near the origin (7 bad cases with pauses
    // of the whole body, 3 with pauses of the orientation alone): 0 and 0.
    assert_eq!(bad_body, (0, 0), "cases without a rest, with one (pauses of the whole body)");
    assert_eq!(bad_orientation, (0, 0), "cases without a rest, with one (pauses of the orientation alone)");
}

/// The 400 cases of [`hand_typed_turns_with_pauses_measured`]; with `body_pause` the centre
/// stays too where the orientation pauses (a pause of the whole body), otherwise it goes on to
/// its random grid point. Returns the numbers of bad cases (a segment failing or `|q|^2 <
/// 0.25`) without a rest and with one, and the number of cases with a rest. With pauses of the
/// orientation alone every case solved is also checked: the orientation constant during the
/// rests to 1e-9 rad, G^3 of body points to 1e-8 at every knot (`g3_jumps`), the largest
/// angular speed at most 20 rad/s (16.9 measured); and measured: the residual of (3) from the
/// control points (`verify_candidate`: 1.4e-13).
fn hand_typed(body_pause: bool) -> ((usize, usize), usize) {
    let mut rng = verify_common::Rng::new(5);
    let mut bad = 0;
    let (mut bad_rest, mut total_rest) = (0, 0);
    let mut worst_norm = f64::INFINITY;
    // The largest angular speed (rad per second) over the good cases with a rest.
    let mut fastest: f64 = 0.0;
    let mut worst_rest = f64::INFINITY;
    // Over the cases solved with pauses of the orientation alone: the largest residual of (3)
    // from the control points, and the number of cases with a G^3 jump above 1e-8.
    let (mut worst_residual, mut rough): (f64, usize) = (0.0, 0);
    for k in 0..400 {
        let n = 2 + (rng.range(0.0, 8.0) as usize).min(7);
        let mut e = [0.0f64; 3];
        let mut keyframes = Vec::new();
        let mut t = 0.0;
        for i in 0..n {
            if i > 0 {
                let r = rng.range(0.0, 1.0);
                if r < 0.2 {
                    // a pause: same orientation
                } else {
                    let axis = (rng.range(0.0, 3.0) as usize).min(2);
                    let step = [45.0, 90.0, -90.0, 30.0, 180.0][(rng.range(0.0, 5.0) as usize).min(4)];
                    e[axis] += step;
                }
            }
            let q =
                glam::DQuat::from_euler(glam::EulerRot::XYZ, e[0].to_radians(), e[1].to_radians(), e[2].to_radians());
            let mut c = [rng.range(-1.0, 1.0).round(), rng.range(-1.0, 1.0).round(), 0.0];
            if body_pause
                && let Some(last) = keyframes.last().map(|k: &Keyframe| (k.q, k.c))
                && last.0 == [q.w, q.x, q.y, q.z]
            {
                c = last.1;
            }
            let timed = k % 2 == 0;
            keyframes.push(Keyframe { time: timed.then_some(t), ..Keyframe::pose([q.w, q.x, q.y, q.z], c) });
            t += rng.range(0.5, 2.0);
        }
        let p = Project { keyframes, ..Project::default() };
        let m = match Motion::new(&p) {
            Ok(m) => m,
            Err(err) => {
                println!("case {k}: error {err}");
                continue;
            }
        };
        let fails: Vec<_> =
            m.spherical().segments.iter().filter(|s| s.candidate().is_none()).map(|s| (s.segment, s.kind)).collect();
        let norm = m.segments().iter().filter_map(|s| s.norm_minimum()).map(|x| x.1).fold(f64::INFINITY, f64::min);
        worst_norm = worst_norm.min(norm);
        let kq = |j: usize| DVec4::from_array(p.keyframes[j].q);
        let rest = (1..n).any(|j| g3motion_solver::special::equal_orientations(kq(j - 1), kq(j)));
        let lows: Vec<_> = m
            .segments()
            .iter()
            .filter_map(|s| s.norm_minimum().map(|x| (s.segment, x.1)))
            .filter(|x| x.1 < 0.25)
            .map(|(l, v)| (l, m.spherical().segments[l - 1].kind, m.data().spline[l - 1] && m.data().spline[l], v))
            .collect();
        if !body_pause && fails.is_empty() && m.all_admissible() {
            // Every case solved is checked as `rests_inside_general_motions_are_g3_and_admissible`
            // checks its motions: the orientation constant during the rests, (3) from the
            // control points at both ends of every segment that is not general, G^3 of body
            // points at every interior knot.
            let name = format!("hand-typed case {k}");
            let drift = drift_during_rests(&m);
            assert!(drift <= 1e-9, "{name}: the body turns by {drift:e} rad during a rest");
            for s in &m.spherical().segments {
                let v = verify_candidate(&m.data().segment_data(s.segment), s.candidate().unwrap());
                worst_residual = worst_residual.max(v.max_residual());
            }
            let (w, _, _) = g3_jumps(&m, &body_points(), &name);
            let jump = w.iter().fold(0.0f64, |a, &b| a.max(b));
            if jump > 1e-8 {
                rough += 1;
            }
            // The largest angular speed, by differences over 1e-6 of the motion's duration.
            let (t0, t1) = m.time_range();
            let dt = 1e-6 * (t1 - t0);
            for i in 0..400 {
                let t = t0 + (t1 - t0 - dt) * i as f64 / 399.0;
                let w = rotation_distance(m.pose_at_time(t).rotation, m.pose_at_time(t + dt).rotation) / dt;
                if rest && norm >= 0.25 {
                    fastest = fastest.max(w);
                }
            }
        }
        if !fails.is_empty() || norm < 0.25 {
            bad += 1;
            if rest {
                bad_rest += 1
            }
            if bad <= 5 {
                println!("case {k} ({n} keyframes, rest {rest}): failing {fails:?}, |q|^2 < 0.25 on {lows:?}");
            }
        }
        if rest {
            worst_rest = worst_rest.min(norm);
        }
        total_rest += usize::from(rest);
    }
    if !body_pause {
        assert_eq!(rough, 0, "solved cases with a G^3 jump above 1e-8");
        assert!(fastest <= 20.0, "largest angular speed {fastest} rad/s");
    }
    println!(
        "hand-typed, pauses of the {}: {bad} of 400 with a failing segment or |q|^2 < 0.25 ({bad_rest} of the \
         {total_rest} with a rest, {} of the {} without); smallest |q|^2 {worst_norm:.3e} ({worst_rest:.3e} with a rest); largest angular speed \
         of the good cases with a rest {fastest:.2} rad/s; residual of (3) {worst_residual:.1e}; {rough} solved \
         cases with a G^3 jump above 1e-8",
        if body_pause { "whole body" } else { "orientation alone" },
        bad - bad_rest,
        400 - total_rest
    );
    ((bad - bad_rest, bad_rest), total_rest)
}

/// Pause, a quarter turn about z (the centre moving one unit along x), pause: the door opening
/// from rest and staying open. With every rotation datum zero at the rests the one turning
/// segment was forced to `(1 - t)^4 Q_1 + t^4 Q_2`, `|q|^2 = 1.33e-2`; with the jerk at the rests
/// (`prepare::start_from_rest_with_jerk`) it keeps `|q|^2 >= 0.5`, the rests stay exactly at
/// rest, and the keyframes are interpolated.
#[test]
fn pause_turn_pause_has_no_near_pole() {
    let open = axis_quat(DVec3::Z, 0.5 * PI);
    let pose = |t: f64, q: DVec4, x: f64| Keyframe { time: Some(t), ..Keyframe::pose(q.to_array(), [x, 0.0, 0.0]) };
    let keyframes =
        vec![pose(0.0, DVec4::X, 0.0), pose(1.0, DVec4::X, 0.0), pose(2.0, open, 1.0), pose(3.0, open, 1.0)];
    let m = Motion::new(&Project { keyframes, ..Project::default() }).unwrap();
    assert_admissible(&m, "pause, turn, pause");
    assert_eq!(kinds(&m), vec![SegmentKind::Constant, SegmentKind::Planar, SegmentKind::Constant]);
    let norm = min_norm(&m);
    let (mut rest_turn, mut at_keys): (f64, f64) = (0.0, 0.0);
    for i in 0..=100 {
        let f = i as f64 / 100.0;
        rest_turn = rest_turn.max(rotation_distance(m.pose_at_time(f).rotation, DQuat::IDENTITY));
        rest_turn = rest_turn.max(rotation_distance(m.pose_at_time(2.0 + f).rotation, to_dquat(open)));
    }
    for (t, q) in [(0.0, DVec4::X), (1.0, DVec4::X), (2.0, open), (3.0, open)] {
        at_keys = at_keys.max(rotation_distance(m.pose_at_time(t).rotation, to_dquat(q)));
    }
    println!(
        "pause, turn, pause: min |q|^2 {norm:.3}; during the rests {rest_turn:.1e} rad; at the keyframes {at_keys:.1e}"
    );
    assert!(norm >= 0.5, "|q|^2 {norm}");
    assert!(rest_turn <= 1e-9 && at_keys <= 1e-12, "{rest_turn:e} {at_keys:e}");
}

// ---------------------------------------------------------------------------------------------
// Rests inside general motions.

/// Keyframes from a list of turns about the coordinate axes, one second apart: `(axis, degrees,
/// centre)`; `degrees = 0` keeps the orientation (a rest of the orientation; of the whole body
/// when the centre stays too).
fn stepped(steps: &[(char, f64, [f64; 3])]) -> Project {
    let mut q = DQuat::IDENTITY;
    let mut keyframes = vec![Keyframe { time: Some(0.0), ..Keyframe::pose([1.0, 0.0, 0.0, 0.0], [0.0; 3]) }];
    for (i, &(axis, deg, c)) in steps.iter().enumerate() {
        let n = match axis {
            'x' => DVec3::X,
            'y' => DVec3::Y,
            _ => DVec3::Z,
        };
        q = DQuat::from_axis_angle(n, deg.to_radians()) * q;
        keyframes.push(Keyframe { time: Some((i + 1) as f64), ..Keyframe::pose([q.w, q.x, q.y, q.z], c) });
    }
    Project { keyframes, ..Project::default() }
}

/// The torque-free body of `examples::TorqueFreeBody` at `keyframes` keyframes over 4 s, with
/// the whole body held for one second at the middle keyframe (every later keyframe one second
/// later, its pose unchanged).
fn tumble_with_pause(keyframes: usize) -> Project {
    let body = g3motion_solver::examples::TorqueFreeBody::new(keyframes - 1, 4.0 / (keyframes - 1) as f64);
    let mut p = body.project(1);
    let mid = (keyframes - 1) / 2;
    let mut held = p.keyframes[mid].clone();
    held.time = held.time.map(|t| t + 1.0);
    for k in p.keyframes.iter_mut().skip(mid + 1) {
        k.time = k.time.map(|t| t + 1.0);
    }
    p.keyframes.insert(mid + 1, held);
    p
}

/// The largest rotation angle of the body during each rest (equal consecutive orientations),
/// on 101 times per rest.
fn drift_during_rests(m: &Motion) -> f64 {
    let d = m.data();
    let mut worst: f64 = 0.0;
    for l in 1..d.len() {
        if g3motion_solver::special::equal_orientations(d.q[l - 1], d.q[l]) {
            let (t0, t1) = (m.time_at_param((l - 1) as f64), m.time_at_param(l as f64));
            let first = m.pose_at_time(t0).rotation;
            for i in 0..=100 {
                let r = m.pose_at_time(t0 + (t1 - t0) * i as f64 / 100.0).rotation;
                worst = worst.max(rotation_distance(first, r));
            }
        }
    }
    worst
}

/// Rests inside motions that turn about changing axes: the torque-free body with a one-second
/// pause of the whole body, and hand-typed turns about different axes around a pause of the
/// whole body or of the orientation alone (the centre sliding on). Every segment is solved,
/// with no near pole; the orientation is constant during each rest; (3) holds from the control
/// points at both ends of every segment that is not general (one end at a time: at a rest end
/// `U = 0`); the trajectories of body points are G^3 at every interior knot.
///
/// How: a run of keyframes ending at a pause of the whole body is fitted by the spline
/// estimator clamped there (`p' = p'' = 0`, its jerk free), so its segment into the rest is the
/// spline's own; next to a rest of the orientation alone G^3 forces the turning neighbour into
/// the plane of its two orientations, and the run beyond is the spline estimator's clamped to
/// a planar jet there, with knots inside its intervals (`orientation_rests`,
/// docs/special-motions.md).
#[test]
fn rests_inside_general_motions_are_g3_and_admissible() {
    let o = [0.0; 3];
    let x1 = [1.0, 0.0, 0.0];
    let mut motions: Vec<(String, Project)> = vec![
        (
            "z45 x45 rest y45 z45".into(),
            stepped(&[('z', 45.0, o), ('x', 45.0, o), ('z', 0.0, o), ('y', 45.0, o), ('z', 45.0, o)]),
        ),
        (
            "z30 y30 x30 rest x30 y30 z30".into(),
            stepped(&[
                ('z', 30.0, o),
                ('y', 30.0, o),
                ('x', 30.0, o),
                ('x', 0.0, o),
                ('x', 30.0, o),
                ('y', 30.0, o),
                ('z', 30.0, o),
            ]),
        ),
        ("slide, z90, z90".into(), stepped(&[('z', 0.0, x1), ('z', 90.0, x1), ('z', 90.0, x1)])),
        (
            "rest z45 x45 y45 rest".into(),
            stepped(&[('z', 0.0, o), ('z', 45.0, o), ('x', 45.0, o), ('y', 45.0, o), ('y', 0.0, o)]),
        ),
        ("rest z45 x45 rest".into(), stepped(&[('z', 0.0, o), ('z', 45.0, o), ('x', 45.0, o), ('x', 0.0, o)])),
        (
            "x45 z45 rest z45 rest x45".into(),
            stepped(&[('x', 45.0, o), ('z', 45.0, o), ('z', 0.0, o), ('z', 45.0, o), ('z', 0.0, o), ('x', 45.0, o)]),
        ),
    ];
    for n in [9, 17, 33] {
        motions.push((format!("torque-free body, {n} keyframes, a pause"), tumble_with_pause(n)));
    }
    for (name, p) in &motions {
        let m = Motion::new(p).unwrap();
        assert_admissible(&m, name);
        let norm = min_norm(&m);
        let drift = drift_during_rests(&m);
        let mut worst_end: f64 = 0.0;
        for s in &m.spherical().segments {
            if s.kind == SegmentKind::General {
                continue;
            }
            let l = s.segment;
            let data = m.data().segment_data(l);
            let h = m.data().param[l] - m.data().param[l - 1];
            let cand = s.candidate().unwrap();
            for j in 0..2 {
                let what = format!("{name} segment {l} ({}) end {j}", s.kind.label());
                let e = verify_end_with(
                    &data,
                    cand,
                    j,
                    h,
                    &what,
                    !matches!(s.kind, SegmentKind::Subspace | SegmentKind::RestEnd),
                );
                assert!(e <= verify_common::RESIDUAL_TOL, "{what}: residual of (3) {e:e}");
                worst_end = worst_end.max(e);
            }
        }
        let (w, compared, resting) = g3_jumps(&m, &body_points(), name);
        let kinds: Vec<&str> = kinds(&m).iter().map(|k| k.label()).collect();
        println!(
            "{name}: kinds {kinds:?}; smallest |q|^2 {norm:.3}; drift during the rests {drift:.1e} rad; (3) from the \
             control points {worst_end:.1e}; G^3 at {compared} knots ({resting} at rest): {:.1e} {:.1e} {:.1e} {:.1e}",
            w[0], w[1], w[2], w[3]
        );
        assert!(norm >= 0.25, "{name}: |q|^2 {norm}");
        assert!(drift <= 1e-9, "{name}: the body turns by {drift:e} rad during a rest");
        assert!(w.iter().all(|x| *x <= 1e-8), "{name}: G^3 jumps {w:?}");
    }
}

/// A slide (the orientation resting, the centre moving), a quarter turn about z, a quarter turn
/// about x: G^3 holds the turn out of the slide on the z axis to third order at keyframe 2, and
/// no quartic leaves that axis for x within the stretch limit (the 3-space solve of `subspace`
/// found only `phi -> 0`). The run from keyframe 2 is now the spline estimator's, clamped there
/// to a planar jet with a knot inside each interval (`orientation_rests`): every segment is
/// solved, with no near pole, the orientation constant during the slide and the body points G^3.
/// With the centre resting too (a pause of the whole body) the same orientations solve.
#[test]
fn a_turn_onto_another_axis_after_a_slide_is_solved() {
    let x1 = [1.0, 0.0, 0.0];
    let slide = stepped(&[('z', 0.0, x1), ('z', 90.0, x1), ('x', 90.0, x1)]);
    let m = Motion::new(&slide).unwrap();
    assert_admissible(&m, "slide, z90, x90");
    let norm = min_norm(&m);
    let drift = drift_during_rests(&m);
    let (w, _, _) = g3_jumps(&m, &body_points(), "slide, z90, x90");
    println!("slide, z90, x90: kinds {:?}; |q|^2 {norm:.3}; drift {drift:.1e}; G^3 {w:?}", kinds(&m));
    assert!(norm >= 0.25, "|q|^2 {norm}");
    assert!(drift <= 1e-9, "drift {drift:e}");
    assert!(w.iter().all(|x| *x <= 1e-8), "G^3 jumps {w:?}");
    let mut pause = slide.clone();
    pause.keyframes[1].c = pause.keyframes[0].c;
    let m = Motion::new(&pause).unwrap();
    assert_admissible(&m, "the same with a pause of the whole body");
    assert!(min_norm(&m) >= 0.25, "{}", min_norm(&m));
}
