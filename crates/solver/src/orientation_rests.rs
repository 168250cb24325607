//! Runs of keyframes next to a rest of the orientation alone (equal orientations while the
//! centre moves on): the spline estimator clamped to a planar jet there.
//!
//! At such a rest `R–R'` the constant segment needs `phi_{j,1} > 0` on its side (the centre
//! moves, (4)), so the rotating neighbour `R'–K` has `q' = q'' = q''' = 0` at `R'` up to the
//! `lambda` multiples of `Q_R`: its control points `B_0 .. B_3` lie on the line of `Q_R`, and
//! the segment is a turn in the plane `P = span(Q_R, Q_K)`. The planar construction
//! ([`crate::special`]) solves it from any data at `K` in `P`. What it cannot leave free is the
//! next segment: a quartic from `K` with `K`'s planar data must reach `L` off `P`, which the
//! 3-space solve of [`crate::subspace`] often does only with `phi -> 0`.
//!
//! Here the run that starts at `K` (up to the next rest or the end) is fitted by the spline
//! estimator's quartic spline, **clamped at `K` to a planar jet** `p(t_K) = Q_K`,
//! `p^(k)(t_K) = D_k` ([`QuarticSpline::fit_with_jets`]), with a knot at the midpoint of every
//! interval of the run (interpolation at the keyframes alone leaves three free coefficients,
//! and a jet takes three). The jet is that of a planar quartic from the rest, at the pace of
//! the spline's own jet through the whole run (`R'` included) projected onto `P`. Every segment after `K` is then the spline's own
//! quartic (the linear construction with `lambda = 0`), `K` is G^3 because its data are shared,
//! and the planar segment takes the jet as its data ([`planar_jet`]: that of
//! `Q_R + s^4 (Q_K - Q_R)`, whose `|q|^2 >= 0.5`, at the pace the spline's own jet suggests). A run that ends
//! at such a rest is the mirror image, and a run between two such rests gets a jet at each end.
//! Where no keyframe lies between the two rests (a keyframe `K` between two pauses would need
//! data in two planes), the run starts instead at a point `X` inside the interval from the rest
//! (its middle; a third where a single interval joins the two rests), `X` the unit value of
//! the run's spline there: `R'–X` is the planar segment, `X` an inner knot with the planar jet.
//! Where that fit comes near the origin, whips round or strays from its reference, the run
//! takes more knots per interval (up to 4). Measured on `hand_typed_turns_with_pauses_measured`:
//! 157 of the 245 cases with a pause of the orientation alone had a failing segment or
//! `|q|^2 < 0.25`, 3 with the fewest knots, now none.

use crate::quartic_spline::QuarticSpline;
use crate::special::{plane_basis, project};
use crate::spline_estimator::InnerKnot;
use glam::{DVec3, DVec4};

/// Whether a run next to a rest of the orientation alone starts at a point `X` inside the
/// interval from the rest (the planar segment `R'–X` is then a part of that interval) rather
/// than at the keyframe `K` after it. Always where no keyframe lies between two such rests;
/// at every rest it was measured worse (`hand_typed_turns_with_pauses_measured`: 48 of the 245
/// cases with a pause of the orientation alone bad instead of 4, with the jets of an earlier
/// [`planar_jet`]).
const SPLIT_EVERY_REST_INTERVAL: bool = false;

/// The distance `|p / |p| - r|` between a clamped run's spline and its reference (about half
/// the angle, in radians) beyond which [`clamped_runs`] tries more knots per interval.
const WILD_DISTANCE: f64 = 0.05;

/// The largest `|p'|` of a clamped run's spline, over the pace its data set (the largest chord
/// rate between its nodes, or the speed of its end jets), beyond which [`clamped_runs`] tries
/// more knots per interval: a run keyed at 0.5 rad/s that starts at 2.7 rad/s whips round to
/// meet the jet at its other end.
const WHIP: f64 = 3.0;

/// A parameter the fit of [`clamped_runs`] interpolates: its keyframe (`None` for a point `X`
/// inside an interval from a rest), its value and, at an end next to a rest, its planar jet.
type Node = (f64, Option<usize>, DVec4, Option<[DVec4; 3]>);

/// What [`clamped_runs`] fitted.
#[derive(Clone, Debug, Default)]
pub struct ClampedRuns {
    /// The rotation data `[U, U^[2], U^[3]]` of the runs' keyframes (`None` elsewhere).
    pub data: Vec<Option<[DVec4; 3]>>,
    /// The knots inside the runs' intervals, in increasing order.
    pub inner: Vec<InnerKnot>,
    /// Per run: its keyframes `K..=M` (`K > M` where it has none) and the keyframe intervals
    /// it covers, `first..=last` (1-based, by their second keyframe).
    pub runs: Vec<((usize, usize), (usize, usize))>,
}

/// The rotation data of the keyframes of the runs next to rests of the orientation alone
/// (module documentation; `None` elsewhere) and the knots inside their intervals (their centre
/// parts from `centre`: `[c, c', c'', c''']` at a parameter inside interval `l`).
pub fn clamped_runs(
    t: &[f64],
    q: &[DVec4],
    body_rest: &[bool],
    centre: impl Fn(usize, f64) -> [DVec3; 4],
) -> ClampedRuns {
    let n1 = q.len();
    let mut out = vec![None; n1];
    let mut ranges = Vec::new();
    let mut inner = Vec::new();
    for run in crate::spline_estimator::rotation_runs(q) {
        let (a, b) = run;
        let open = [a > 0 && !body_rest[a], b + 1 < n1 && !body_rest[b]];
        if !open[0] && !open[1] {
            continue;
        }
        // The run's keyframes that are not rests of the orientation alone.
        let (k0, m0) = (a + usize::from(open[0]), b - usize::from(open[1]));
        let split = SPLIT_EVERY_REST_INTERVAL || m0 <= k0;
        let inside = [open[0] && split, open[1] && split];
        let Some(whole) = crate::spline_estimator::rotation_spline(t, q, run, body_rest) else { continue };
        // The nodes: the parameters the fit interpolates, with their keyframe (None for the
        // points X, Y inside the intervals from the rests), values and jets.
        let w = if b == a + 1 { 1.0 / 3.0 } else { 0.5 };
        let mut nodes: Vec<Node> = Vec::new();
        // The planar jet at a node `x` next to the rest keyframe `still`, from the whole run's
        // spline at `x` (its segment `l`) projected onto span(Q_R, x).
        let jet_at = |x: f64, value: DVec4, still: usize, l: usize| -> Option<[DVec4; 3]> {
            let basis = plane_basis(q[still], value)?;
            let j = whole.jet_on(l, x);
            let projected = [1, 2, 3].map(|k| project(&basis, DVec4::from_array(j[k])));
            Some(planar_jet(q[still], value, x - t[still], projected))
        };
        if inside[0] {
            let x = t[a] + (t[a + 1] - t[a]) * w;
            let v = DVec4::from_array(whole.jet_on(1, x)[0]).normalize();
            nodes.push((x, None, v, jet_at(x, v, a, 1)));
        }
        for i in k0..=m0 {
            let jet = if i == k0 && open[0] && !inside[0] {
                jet_at(t[i], q[i], a, i - a)
            } else if i == m0 && open[1] && !inside[1] {
                jet_at(t[i], q[i], b, i - a)
            } else {
                None
            };
            nodes.push((t[i], Some(i), q[i], jet));
        }
        if inside[1] {
            let x = t[b] - (t[b] - t[b - 1]) * w;
            let v = DVec4::from_array(whole.jet_on(b - a, x)[0]).normalize();
            nodes.push((x, None, v, jet_at(x, v, b, b - a)));
        }
        let (Some(first), Some(last)) = (nodes.first(), nodes.last()) else { continue };
        if nodes.len() < 2 || (open[0] && first.3.is_none()) || (open[1] && last.3.is_none()) {
            continue;
        }
        let mut clamp = crate::spline_estimator::clamps(run, n1, body_rest);
        for j in 0..2 {
            if open[j] {
                clamp[j] = 0;
            }
        }
        let n = nodes.len() - 1;
        // Knots per interval: the fewest that leave the reference at least one coefficient
        // (interpolation leaves `n per + 3`, a jet takes 3, a body rest 2).
        let conditions = clamp[0] + clamp[1] + 3 * usize::from(open[0]) + 3 * usize::from(open[1]);
        let Some(fewest) = (1..=4).find(|p| n * p + 3 > conditions) else { continue };
        // The keyframe interval (1-based) a parameter strictly inside one lies in.
        let interval = |x: f64| t.partition_point(|&s| s <= x).clamp(1, n1 - 1);
        let reference = crate::spline_estimator::rotation_reference_at(t, q, run);
        // The fit with `per` knots inside each interval between nodes, and its breakpoints.
        let fit_with = |per: usize| -> Option<(Vec<f64>, QuarticSpline<4>)> {
            let fine: Vec<f64> = (0..=n * (per + 1))
                .map(|f| {
                    let (j, r) = (f / (per + 1), f % (per + 1));
                    if r == 0 {
                        nodes[j].0
                    } else {
                        nodes[j].0 + (nodes[j + 1].0 - nodes[j].0) * r as f64 / (per + 1) as f64
                    }
                })
                .collect();
            let spline = QuarticSpline::<4>::fit_with_jets(
                &fine,
                |f| (f.is_multiple_of(per + 1)).then(|| nodes[f / (per + 1)].2.to_array()),
                |f| {
                    let (x0, x1) = (fine[f - 1], fine[f]);
                    let l = interval(0.5 * (x0 + x1));
                    reference(l - a, crate::quartic_spline::GAUSS_NODES.map(|g| x0 + (x1 - x0) * g))
                },
                clamp,
                [first.3.map(|j| j.map(|x| x.to_array())), last.3.map(|j| j.map(|x| x.to_array()))],
            )
            .ok()?;
            Some((fine, spline))
        };
        // More knots where the fit with the fewest comes near the origin (|p|^2 < WILD_NORM),
        // whips round (|p'| above WHIP times the pace the run's data set: the largest chord rate
        // between its nodes, or the speed of the planar jets at its ends) or strays from its
        // reference by more than WILD_DISTANCE (a reversal or a half turn between keyframes,
        // where interpolation and the jets leave the spline few free coefficients): the first
        // fit that does none of these, or the best (near the origin counts first, whipping
        // next, then the distance).
        let pace = nodes
            .windows(2)
            .map(|w| (w[1].2 - w[0].2).length() / (w[1].0 - w[0].0))
            .chain([first.3, last.3].iter().flatten().map(|j| j[0].length()))
            .fold(0.0, f64::max);
        let mut best: Option<(f64, usize, Vec<f64>, QuarticSpline<4>)> = None;
        for per in fewest..=fewest.max(4) {
            let Some((fine, spline)) = fit_with(per) else { continue };
            let dips = (1..=spline.segments())
                .any(|k| !(crate::spline_estimator::smallest_norm(&spline, k) >= crate::spline_estimator::WILD_NORM));
            let distance = largest_distance(&spline, &fine, |f, nodes| {
                let (x0, x1) = (fine[f - 1], fine[f]);
                reference(interval(0.5 * (x0 + x1)) - a, nodes)
            });
            let whips = largest_speed(&spline) > WHIP * pace;
            // The distance is at most 2 (unit quaternions): coming near the origin ranks first,
            // whipping round next.
            let rank = distance + if dips { 8.0 } else { 0.0 } + if whips { 4.0 } else { 0.0 };
            if best.as_ref().is_none_or(|b| rank < b.0) {
                best = Some((rank, per, fine, spline));
            }
            if !dips && !whips && distance <= WILD_DISTANCE {
                break;
            }
        }
        let Some((_, per, fine, spline)) = best else { continue };
        for (f, &x) in fine.iter().enumerate() {
            let node = (f.is_multiple_of(per + 1)).then(|| nodes[f / (per + 1)]);
            let data = match node.and_then(|n| n.3) {
                Some(jet) => jet,
                None => spline.derivatives_at_break(f).map(DVec4::from_array),
            };
            match node {
                Some((_, Some(i), _, _)) => out[i] = Some(data),
                Some((_, None, v, _)) => {
                    inner.push(InnerKnot {
                        interval: interval(x),
                        param: x,
                        q: [v, data[0], data[1], data[2]],
                        c: centre(interval(x), x),
                        forced: true,
                    });
                }
                None => {
                    let jet = spline.jet_at_break(f);
                    inner.push(InnerKnot {
                        interval: interval(x),
                        param: x,
                        q: jet.map(DVec4::from_array),
                        c: centre(interval(x), x),
                        forced: true,
                    });
                }
            }
        }
        let intervals = (a + 1, b);
        ranges.push(((k0, m0), intervals));
    }
    ClampedRuns { data: out, inner, runs: ranges }
}

/// The largest `|p'|` of `spline` at 9 points of each of its segments.
fn largest_speed(spline: &QuarticSpline<4>) -> f64 {
    let mut worst: f64 = 0.0;
    for f in 1..=spline.segments() {
        let (x0, x1) = spline.segment_span(f);
        for i in 0..=8 {
            let v = DVec4::from_array(spline.jet_on(f, x0 + (x1 - x0) * i as f64 / 8.0)[1]).length();
            worst = if v.is_nan() { f64::INFINITY } else { worst.max(v) };
        }
    }
    worst
}

/// The largest `|p / |p| - r|` over the Gauss nodes of every segment `f` of `spline` (breakpoints
/// `fine`), `r = reference(f, nodes)` the unit reference there (infinite where `p` is not
/// finite).
fn largest_distance(
    spline: &QuarticSpline<4>,
    fine: &[f64],
    reference: impl Fn(usize, [f64; 5]) -> [[f64; 4]; 5],
) -> f64 {
    let mut worst: f64 = 0.0;
    for f in 1..fine.len() {
        let (x0, x1) = (fine[f - 1], fine[f]);
        let nodes = crate::quartic_spline::GAUSS_NODES.map(|g| x0 + (x1 - x0) * g);
        for (x, r) in nodes.iter().zip(reference(f, nodes)) {
            let p = DVec4::from_array(spline.jet_on(f, *x)[0]);
            let d = (p / p.length() - DVec4::from_array(r)).length();
            worst = if d.is_nan() { f64::INFINITY } else { worst.max(d) };
        }
    }
    worst
}

/// The jet `[D_1, D_2, D_3]` at the keyframe `K` next to a rest `R` of the orientation alone
/// (`h = t_K - t_R`, negative where the rest comes after `K`), from the `target` (the spline's
/// own jet projected onto `P = span(Q_R, Q_K)`). With `s` from the rest (0) to `K` (1), the
/// planar quartics the rest allows are
/// `q(s) = Q_R (b_0 + beta_1 b_1 + beta_2 b_2 + beta_3 b_3)(s) + s^4 Q_K` (Bernstein `b_i`;
/// `B_0 .. B_3` on the line of `Q_R`, which (3) needs at the rest with zero data), and the jet
/// at `K` with `phi_{K,1} = sigma |h|`, `phi_{K,2} = phi_{K,3} = 0` and `lambda = 0` is
/// `D_k = (±1 / (sigma |h|))^k q^(k)(1)`, with `q^(1)(1) = 4 (Q_K - beta_3 Q_R)`,
/// `q^(2)(1) = 12 (Q_K - (2 beta_3 - beta_2) Q_R)` and
/// `q^(3)(1) = 24 (Q_K - (3 beta_3 - 3 beta_2 + beta_1) Q_R)`: every jet in `P` is one of them.
/// Taken: `beta = 1`, `q = Q_R + s^4 (Q_K - Q_R)`, whose `|q|^2 >= (1 + <Q_R, Q_K>) / 2 >= 0.5`
/// (sign-aligned keyframes), and `sigma` from the coefficient `a_1` of `Q_K` in `target_1 =
/// a_1 Q_K + b_1 Q_R` (`4 / (sigma |h|) = ±a_1`; 4 where `±a_1 <= 0`), on the planar
/// construction's grid `4^(j/12)`, `|j| <= 12`, so that it finds this very quartic.
/// (Measured on `hand_typed_turns_with_pauses_measured`, against 3 of 245 bad cases, 20 with a
/// G^3 jump above 1e-8 and 53.1 rad/s at most: `sigma = 1`, 33 bad and 260 rad/s; the `beta`
/// too fitted to `b_1 .. b_3`, drawn towards 1 until `|q|^2 >= 0.5`, 4 bad, 39 and 45.5 rad/s.)
pub fn planar_jet(qr: DVec4, qk: DVec4, h: f64, target: [DVec4; 3]) -> [DVec4; 3] {
    let sign = h.signum();
    let h = h.abs();
    let c = qk.dot(qr);
    // The coefficient of Q_K in target_1 (Q_R, Q_K independent: a plane exists).
    let a1 = (target[0].dot(qk) - c * target[0].dot(qr)) / (1.0 - c * c);
    let raw = if sign * a1 > 0.0 { 4.0 / (h * sign * a1) } else { 4.0 };
    let step = (12.0 * raw.clamp(0.25, 4.0).ln() / 4f64.ln()).round();
    let sigma = 4f64.powf(step / 12.0);
    let d = qk - qr;
    let f = sign / (sigma * h);
    [d * (4.0 * f), d * (12.0 * f * f), d * (24.0 * f * f * f)]
}
