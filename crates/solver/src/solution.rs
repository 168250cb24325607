//! The solution document printed by `g3motion solve` (see `docs/file-formats.md`).
//!
//! Quaternions are scalar first, `[q0, q1, q2, q3]`; control points are in the Bernstein basis
//! on `[0, 1]`. The fields named in the format documentation are stable; others may be added.

use crate::algorithm1::{Algorithm1Result, U2Modification};
use crate::frame::Frame;
use crate::motion::Motion;
use crate::prepare::Sources;
use crate::regions::KnotTransfer;
use crate::regions::{KnotKind, KnotRegion, TheoremChecks, first_knot, interior_knot, last_knot};
use crate::segment::{Candidate, Precision, SegmentAnalysis, SegmentFailure};
use crate::special::SegmentKind;
use crate::timing::TimeMapKind;
use serde::Serialize;

/// One knot's interpolated data: a keyframe's, or an inner knot's ([`crate::inner_knots`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KeyframeOut {
    /// The project's keyframe at this knot (0-based), `None` for an inner knot, which the
    /// spline estimator put at the middle of a keyframe interval (its `q` is then the spline's
    /// value, not a unit quaternion).
    pub keyframe: Option<usize>,
    /// Playback time in seconds.
    pub time: f64,
    /// The data parameter.
    pub param: f64,
    /// `Q_i` (unit, sign-aligned).
    pub q: [f64; 4],
    /// `U_i`.
    pub u: [f64; 4],
    /// `U_i^[2]`.
    pub u2: [f64; 4],
    /// `U_i^[3]`.
    pub u3: [f64; 4],
    /// `C_i`.
    pub c: [f64; 3],
    /// `f_i`.
    pub f: [f64; 3],
    /// `f_i^[2]`.
    pub f2: [f64; 3],
    /// `f_i^[3]`.
    pub f3: [f64; 3],
    /// Whether Algorithm 1 modified `U_i^[2]`.
    pub u2_modified: bool,
    /// Whether the input quaternion data were negated for `<Q_{i-1}, Q_i> >= 0`.
    pub flipped: bool,
    /// Where each field comes from.
    pub sources: Sources,
}

/// `"admissible"` or `"error"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// An admissible interpolant exists and was chosen.
    Admissible,
    /// It does not (see `error`).
    Error,
}

/// One segment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentOut {
    /// `l`, 1-based: the segment joins knots `l - 1` and `l` of `keyframes`.
    pub segment: usize,
    /// The keyframe interval it lies in, 1-based (between the project's keyframes
    /// `interval - 1` and `interval`): `segment` itself unless inner knots come before it.
    pub interval: usize,
    /// Which construction solved it: `"general"` (Section 4), `"planar"` (a turn about one axis)
    /// or `"constant"` (no rotation), see [`crate::special`].
    pub kind: SegmentKind,
    /// How far the segment's rotation data leave the plane of its two orientations, relative
    /// ([`crate::special::out_of_plane`]); planar at most [`crate::special::PLANAR_TOLERANCE`].
    pub out_of_plane: f64,
    /// Admissible or not.
    pub status: Status,
    /// The failure, in words.
    pub error: Option<String>,
    /// The failure, typed.
    pub failure: Option<SegmentFailure>,
    /// Every real root of (21).
    pub roots: Vec<f64>,
    /// `V(u)` at each root.
    pub root_v: Vec<f64>,
    /// The chosen `u`.
    pub u: Option<f64>,
    /// The chosen `v`.
    pub v: Option<f64>,
    /// `[[phi01, phi02, phi03], [phi11, phi12, phi13]]`.
    pub phi: Option<[[f64; 3]; 2]>,
    /// `[[lambda01, lambda02, lambda03], [lambda11, lambda12, lambda13]]`.
    pub lambda: Option<[[f64; 3]; 2]>,
    /// `B_0..B_4`, scalar first.
    pub quaternion_control_points: Option<[[f64; 4]; 5]>,
    /// `W_0..W_7` of `w` (degree 7).
    pub translation_control_points: Option<[[f64; 3]; 8]>,
    /// The smallest `|q(t)|^2` on `[0, 1]` and where (`MotionSegment::norm_minimum`): the centre
    /// and the point trajectories are amplified by its inverse there.
    pub norm_minimum: Option<NormMinimum>,
    /// All admissible candidates, increasing in `u`, each with its length.
    pub candidates: Vec<CandidateReport>,
    /// The index of the chosen candidate.
    pub chosen: Option<usize>,
    /// `alpha[j][i]` of (7).
    pub alpha: Option<[[f64; 4]; 2]>,
    /// `beta[j][i]` of (8).
    pub beta: Option<[[f64; 4]; 2]>,
    /// Coefficients of (21), increasing powers of `u`.
    pub quartic: Option<[f64; 5]>,
    /// Theorems 1 and 2.
    pub theorems: Option<TheoremChecks>,
    /// Arithmetic of the accepted result.
    pub precision: Option<Precision>,
    /// Whether it was certified.
    pub certified: Option<bool>,
    /// Condition number of the frame (6).
    pub frame_condition: Option<f64>,
    /// Solved by the linear construction on the spline estimator's data
    /// ([`crate::special::solve_linear`]); `precision` and `certified` then describe the
    /// report-only `f64` analysis of (21).
    pub linear_construction: bool,
    /// The time map used.
    pub time_map: TimeMapKind,
}

/// Where `|q|^2` is smallest on a segment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NormMinimum {
    /// The local parameter in `[0, 1]`.
    pub t: f64,
    /// `|q(t)|^2` (1 at both ends).
    pub value: f64,
}

pub use crate::motion::{NORM_CAUTION, NORM_WARNING};

/// An admissible candidate as reported: its fields and its length (the paper's criterion).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CandidateReport {
    /// The candidate.
    #[serde(flatten)]
    pub candidate: Candidate,
    /// [`Candidate::length`].
    pub length: f64,
}

/// What Algorithm 1 did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Algorithm1Out {
    /// Whether it ran.
    pub ran: bool,
    /// Why not, if it did not.
    pub error: Option<String>,
    /// The `U^[2]` it modified.
    pub modifications: Vec<U2Modification>,
}

/// The whole solution.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Solution {
    /// Always `"g3motion-solution"`.
    pub format: &'static str,
    /// 1.
    pub version: u32,
    /// `gamma` used.
    pub gamma: f64,
    /// Whether every segment is admissible.
    pub all_admissible: bool,
    /// Per keyframe.
    pub keyframes: Vec<KeyframeOut>,
    /// Per segment.
    pub segments: Vec<SegmentOut>,
    /// Algorithm 1, when on.
    pub algorithm1: Option<Algorithm1Out>,
    /// The regions of Theorem 2 at every knot for the data interpolated.
    pub regions: Vec<KnotRegion>,
}

fn arr4(v: glam::DVec4) -> [f64; 4] {
    v.to_array()
}
fn arr3(v: glam::DVec3) -> [f64; 3] {
    v.to_array()
}

impl Solution {
    /// The document of a motion.
    pub fn new(motion: &Motion, gamma: f64) -> Self {
        let d = motion.data();
        let modified: Vec<bool> = (0..d.len())
            .map(|i| matches!(&d.algorithm1, Some(Ok(r)) if r.modifications.iter().any(|m| m.keyframe == i)))
            .collect();
        let mut keyframe = vec![None; d.len()];
        for (i, &k) in d.keyframe_knot.iter().enumerate() {
            keyframe[k] = Some(i);
        }
        let keyframes = (0..d.len())
            .map(|i| KeyframeOut {
                keyframe: keyframe[i],
                time: d.times[i],
                param: d.param[i],
                q: arr4(d.q[i]),
                u: arr4(d.u[i]),
                u2: arr4(d.u2[i]),
                u3: arr4(d.u3[i]),
                c: arr3(d.c[i]),
                f: arr3(d.f[i]),
                f2: arr3(d.f2[i]),
                f3: arr3(d.f3[i]),
                u2_modified: modified[i],
                flipped: d.flipped[i],
                sources: d.sources[i],
            })
            .collect();
        let segments = motion
            .spherical()
            .segments
            .iter()
            .zip(motion.segments())
            .map(|(s, m)| {
                // alpha, beta and (21) exist only for the general construction.
                let (reported, chosen) = s.reported(d);
                let a: Option<&SegmentAnalysis> = reported.as_ref().filter(|_| s.kind == SegmentKind::General);
                let cand = s.candidate();
                let failure = s.status().err();
                SegmentOut {
                    segment: s.segment,
                    interval: d.interval_of(s.segment),
                    kind: s.kind,
                    out_of_plane: s.out_of_plane.min(f64::MAX),
                    status: if cand.is_some() { Status::Admissible } else { Status::Error },
                    error: failure.as_ref().map(|f| format!("segment {}: {f}", s.segment)),
                    failure,
                    roots: a.map(|a| a.roots.to_vec()).unwrap_or_default(),
                    root_v: a.map(|a| a.root_v.to_vec()).unwrap_or_default(),
                    u: cand.map(|c| c.u),
                    v: cand.map(|c| c.v),
                    phi: cand.map(|c| c.phi),
                    lambda: cand.map(|c| c.lambda),
                    quaternion_control_points: cand.map(|c| c.control_points.map(arr4)),
                    translation_control_points: m.w_bezier.map(|w| w.map(arr3)),
                    norm_minimum: m.norm_minimum().map(|(t, value)| NormMinimum { t, value }),
                    candidates: reported
                        .as_ref()
                        .map(|a| {
                            a.candidates.iter().map(|&c| CandidateReport { length: c.length(), candidate: c }).collect()
                        })
                        .unwrap_or_default(),
                    chosen,
                    alpha: a.map(|a| a.alpha),
                    beta: a.map(|a| a.beta),
                    quartic: a.map(|a| a.quartic),
                    theorems: a.map(|a| TheoremChecks::new(&a.alpha, &a.beta, cand.is_some())),
                    precision: a.map(|a| a.precision),
                    certified: a.map(|a| a.certified),
                    frame_condition: a.map(|a| a.frame_condition),
                    linear_construction: s.linear,
                    time_map: m.time_map.kind,
                }
            })
            .collect();
        let algorithm1 = d.algorithm1.as_ref().map(|r| match r {
            Ok(Algorithm1Result { modifications, .. }) => {
                Algorithm1Out { ran: true, error: None, modifications: modifications.clone() }
            }
            Err(e) => Algorithm1Out { ran: false, error: Some(e.to_string()), modifications: Vec::new() },
        });
        Solution {
            format: "g3motion-solution",
            version: 1,
            gamma,
            all_admissible: motion.all_admissible(),
            keyframes,
            segments,
            algorithm1,
            regions: knot_regions(motion),
        }
    }
}

/// The region of Theorem 2 at every knot, with the data's current `U^[3]` as the point
/// (empty where a frame is singular).
pub fn knot_regions(motion: &Motion) -> Vec<KnotRegion> {
    let d = motion.data();
    let n = d.len() - 1;
    let frames: Option<Vec<Frame<f64>>> = (1..=n)
        .map(|l| Frame::<f64>::new([d.q[l - 1], d.q[l], d.u[l - 1], d.u[l]].map(|v| v.to_array())).ok())
        .collect();
    let Some(frames) = frames else { return Vec::new() };
    let coords = |l: usize, x: glam::DVec4| frames[l - 1].coords(&x.to_array()).0;
    let alpha = |l: usize| [coords(l, d.u2[l - 1]), coords(l, d.u2[l])];
    // The coordinates of U_k^[3] in knot k's plane.
    let current = |kind: KnotKind, k: usize| {
        let (l, [i, j]) = kind.plane(k);
        let b = coords(l, d.u3[k]);
        [b[i], b[j]]
    };
    let mut out = Vec::with_capacity(n + 1);
    out.push(first_knot(&alpha(1), current(KnotKind::First, 0)));
    for l in 1..n {
        let c = KnotTransfer::new(&frames[l - 1], d.q[l + 1], d.u[l + 1]);
        out.push(interior_knot(l, &alpha(l), &alpha(l + 1), &c, current(KnotKind::Interior, l)));
    }
    out.push(last_knot(n, &alpha(n), current(KnotKind::Last, n)));
    out
}
