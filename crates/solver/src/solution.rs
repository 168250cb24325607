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
        let segments = (1..=motion.segment_count()).map(|l| SegmentOut::new(motion, l)).collect();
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

impl SegmentOut {
    /// The report of the motion's segment `l` (1-based), as [`Solution::new`] gives it. Its
    /// rotation part (kind, failure, roots, candidates and their lengths, `alpha`, `beta`,
    /// theorems, the norm's minimum) is a function of the segment's rotation data alone
    /// ([`crate::prepare::Prepared::segment_data`], the segment's fixed `phi`, the spline flags of
    /// its knots, its parameter span) and its root choice; the translation control points also
    /// depend on the centre data, `interval` on the knots before it. A caller that keeps reports
    /// (the editor, during a drag) can reuse the rotation part while those are unchanged.
    ///
    /// # Panics
    /// If `l` is not a segment of the motion (`1..=motion.segment_count()`).
    pub fn new(motion: &Motion, l: usize) -> Self {
        let d = motion.data();
        let (s, m) = (&motion.spherical().segments[l - 1], &motion.segments()[l - 1]);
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
                .map(|a| a.candidates.iter().map(|&c| CandidateReport { length: c.length(), candidate: c }).collect())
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
    }
}

/// The region of Theorem 2 at every knot where it exists, with the data's current `U^[3]` as the
/// point, in increasing knot order. A knot's region needs the frames (6) of the segments it
/// touches (its plane's segment, and for an interior knot the one before): where a segment is
/// not general ([`SegmentKind::Planar`] or constant: solved without (21), whose `alpha`, `beta`
/// and regions do not exist) or its frame is singular, the knots that need it have no region.
/// In a general motion every knot has one. Each frame is built once, for all the knots that
/// use it (the editor and the solution document read the same list).
pub fn knot_regions(motion: &Motion) -> Vec<KnotRegion> {
    knot_regions_where(motion, |_| true).into_iter().flatten().collect()
}

/// [`knot_regions`] at the knots `wanted` selects only, indexed by knot (`None` where not wanted
/// or where the region does not exist): the frames (6) of the segments those knots touch are
/// built, each once. For a caller that keeps the regions of knots whose segments did not change.
pub fn knot_regions_where(motion: &Motion, wanted: impl Fn(usize) -> bool) -> Vec<Option<KnotRegion>> {
    let d = motion.data();
    let n = d.len() - 1;
    let want: Vec<bool> = (0..=n).map(&wanted).collect();
    let general = |l: usize| motion.spherical().segments.get(l - 1).is_some_and(|s| s.kind == SegmentKind::General);
    // Knot k reads the frames of segments k and k + 1 (those that exist).
    let frames: Vec<Option<Frame<f64>>> = (1..=n)
        .map(|l| (want[l - 1] || want[l]) && general(l))
        .enumerate()
        .map(|(i, needed)| {
            let l = i + 1;
            needed
                .then(|| Frame::<f64>::new([d.q[l - 1], d.q[l], d.u[l - 1], d.u[l]].map(|v| v.to_array())).ok())
                .flatten()
        })
        .collect();
    let frame = |l: usize| frames.get(l.wrapping_sub(1)).and_then(Option::as_ref);
    let coords = |f: &Frame<f64>, x: glam::DVec4| f.coords(&x.to_array()).0;
    let alpha = |l: usize| frame(l).map(|f| [coords(f, d.u2[l - 1]), coords(f, d.u2[l])]);
    // The coordinates of U_k^[3] in knot k's plane.
    let current = |kind: KnotKind, k: usize| {
        let (l, [i, j]) = kind.plane(k);
        frame(l).map(|f| {
            let b = coords(f, d.u3[k]);
            [b[i], b[j]]
        })
    };
    (0..=n)
        .map(|k| {
            if !want[k] {
                None
            } else if k == 0 {
                alpha(1).zip(current(KnotKind::First, 0)).map(|(a, c)| first_knot(&a, c))
            } else if k == n {
                alpha(n).zip(current(KnotKind::Last, n)).map(|(a, c)| last_knot(n, &a, c))
            } else {
                let (f, a, b, c) = (frame(k)?, alpha(k)?, alpha(k + 1)?, current(KnotKind::Interior, k)?);
                let t = KnotTransfer::new(f, d.q[k + 1], d.u[k + 1]);
                Some(interior_knot(k, &a, &b, &t, c))
            }
        })
        .collect()
}
