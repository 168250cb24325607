//! The open project and everything derived from it: the solved motion, each segment's status
//! and kind, the Theorem 2 regions of every knot and the static part of the viewport's scene.
//!
//! Segment kinds ([`SegmentKind`]): a *planar* segment (a turn about one axis) or a *constant*
//! one (a rest) is solved without the quartic (21); its `alpha`, `beta` and roots do not exist,
//! and neither do the Fig. 1 regions of the knots it touches. [`Document::knot_notes`] say so
//! for such a knot, and [`knot_regions_by_knot`] gives the regions of the other knots.
//!
//! The project held here is always one that can be interpolated: [`Document::set_project`]
//! solves first and refuses (keeping the current state) what [`Motion::new`] rejects.

use crate::scene::{SceneOptions, StaticScene};
use g3motion_solver::frame::Frame;
use g3motion_solver::prepare::Source;
use g3motion_solver::regions::{KnotKind, KnotRegion, KnotTransfer, first_knot, interior_knot, last_knot};
use g3motion_solver::solution::Solution;
use g3motion_solver::special::SegmentKind;
use g3motion_solver::{InputError, Motion, Project};
use std::time::{Duration, Instant};

/// A segment's status in words.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentStatus {
    /// `l`, 1-based: the motion's segment, between knots `l - 1` and `l`.
    pub segment: usize,
    /// The keyframe interval it lies in, 1-based: `segment` itself unless an inner knot of the
    /// spline estimator comes before it (`g3motion_solver::inner_knots`).
    pub interval: usize,
    /// Its name in the segment list and the status bar: the interval, "3", or its piece where
    /// the interval has inner knots, "3a", "3b" (and "3c", ... where it has several).
    pub label: String,
    /// Which construction solved it: the general one of Section 4, planar or constant.
    pub kind: SegmentKind,
    /// The failure text (`segment l: ...`) when there is no admissible interpolant.
    pub error: Option<String>,
    /// The paper's condition that fails (`"(21)"`, ...: [`SegmentFailure::condition`]).
    ///
    /// [`SegmentFailure::condition`]: g3motion_solver::SegmentFailure::condition
    pub condition: Option<&'static str>,
    /// The smallest `|q|^2` on the segment and where, `(t, value)` (solved segments).
    pub norm_minimum: Option<(f64, f64)>,
    /// Theorem 2's sufficient conditions that do not hold, e.g. `["(26)", "(27)"]`.
    pub theorem2_violated: Vec<&'static str>,
    /// Admissible candidates `(u, length)` in increasing `u`.
    pub candidates: Vec<(f64, f64)>,
    /// The chosen candidate.
    pub chosen: Option<usize>,
}

impl SegmentStatus {
    /// The kind's name in the segment list and the status bar, `None` for a general segment:
    /// "planar", "constant (rest)", "3-space" or "into/out of a rest".
    pub fn kind_name(&self) -> Option<&'static str> {
        kind_name(self.kind)
    }
}

/// The name of a non-general segment kind: "planar", "constant (rest)", "3-space" or "into/out
/// of a rest".
pub fn kind_name(kind: SegmentKind) -> Option<&'static str> {
    match kind {
        SegmentKind::General => None,
        SegmentKind::Planar => Some("planar"),
        SegmentKind::Constant => Some("constant (rest)"),
        SegmentKind::Subspace => Some("3-space"),
        SegmentKind::RestEnd => Some("into/out of a rest"),
    }
}

/// What a non-general segment kind means, in a few words.
pub fn kind_meaning(kind: SegmentKind) -> Option<&'static str> {
    match kind {
        SegmentKind::General => None,
        SegmentKind::Planar => Some("a turn about one axis"),
        SegmentKind::Constant => Some("a rest, no rotation"),
        SegmentKind::Subspace => Some("after a rest of the orientation, the frame (6) is singular"),
        SegmentKind::RestEnd => Some("the frame (6) is singular at the rest"),
    }
}

/// The project and its solution.
#[derive(Clone, Debug)]
pub struct Document {
    /// The project (always valid).
    pub project: Project,
    /// Its motion.
    pub motion: Motion,
    /// Per segment.
    pub segments: Vec<SegmentStatus>,
    /// The Theorem 2 region at every knot (empty where a frame is singular).
    pub regions: Vec<KnotRegion>,
    /// What Algorithm 1 reported (error text), if it could not run.
    pub algorithm1_error: Option<String>,
    /// The static part of the viewport's scene.
    pub scene: StaticScene,
    /// Incremented on every change of anything above.
    pub revision: u64,
    /// How long the last solve took (motion, statuses, regions) and the scene rebuild.
    pub solve_time: Duration,
    /// The scene options used for `scene`.
    pub scene_options: SceneOptions,
}

impl Document {
    /// Solves a project.
    ///
    /// # Errors
    /// The solver's [`InputError`] when the project cannot be interpolated.
    pub fn new(project: Project) -> Result<Self, InputError> {
        let opts = SceneOptions { selected: Some(0), ..SceneOptions::default() };
        let start = Instant::now();
        let motion = Motion::new(&project)?;
        let mut doc = Document {
            segments: Vec::new(),
            regions: Vec::new(),
            algorithm1_error: None,
            scene: StaticScene::default(),
            revision: 0,
            solve_time: Duration::ZERO,
            scene_options: opts,
            project,
            motion,
        };
        doc.derive();
        doc.solve_time = start.elapsed();
        Ok(doc)
    }

    /// Replaces the project if it can be interpolated.
    ///
    /// # Errors
    /// The solver's [`InputError`]; the document is unchanged.
    pub fn set_project(&mut self, project: Project) -> Result<(), InputError> {
        if project == self.project {
            return Ok(());
        }
        let start = Instant::now();
        let motion = Motion::new(&project)?;
        self.project = project;
        self.motion = motion;
        self.derive();
        self.solve_time = start.elapsed();
        Ok(())
    }

    /// Highlights keyframe `selected` in the scene.
    pub fn set_selected(&mut self, selected: usize) {
        if self.scene_options.selected != Some(selected) {
            self.scene_options.selected = Some(selected);
            self.scene = StaticScene::new(&self.project, &self.motion, &self.scene_options);
            self.revision += 1;
        }
    }

    /// Shows or hides the corner trajectories.
    pub fn set_corner_trajectories(&mut self, on: bool) {
        if self.scene_options.corner_trajectories != on {
            self.scene_options.corner_trajectories = on;
            self.scene = StaticScene::new(&self.project, &self.motion, &self.scene_options);
            self.revision += 1;
        }
    }

    fn derive(&mut self) {
        let solution = Solution::new(&self.motion, self.project.gamma);
        let pieces = |l: usize| self.motion.data().segments_of(l);
        self.segments = solution
            .segments
            .iter()
            .map(|s| {
                let violated = s.theorems.map(|t| t.violated()).unwrap_or_default();
                let iv = pieces(s.interval);
                // The pieces of an interval with inner knots: a, b, c, ... in order.
                let label = if iv.start() == iv.end() {
                    s.interval.to_string()
                } else {
                    let piece = s.segment.saturating_sub(*iv.start()).min(25) as u8;
                    format!("{}{}", s.interval, char::from(b'a' + piece))
                };
                SegmentStatus {
                    segment: s.segment,
                    interval: s.interval,
                    label,
                    kind: s.kind,
                    error: s.error.clone(),
                    condition: s.failure.as_ref().map(|f| f.condition()),
                    norm_minimum: s.norm_minimum.map(|m| (m.t, m.value)),
                    theorem2_violated: violated,
                    candidates: s.candidates.iter().map(|c| (c.candidate.u, c.length)).collect(),
                    chosen: s.chosen,
                }
            })
            .collect();
        self.regions = knot_regions_by_knot(&self.motion);
        self.algorithm1_error = solution.algorithm1.and_then(|a| a.error);
        let n = self.keyframe_count();
        if let Some(sel) = self.scene_options.selected
            && sel >= n
        {
            self.scene_options.selected = Some(n - 1);
        }
        self.scene = StaticScene::new(&self.project, &self.motion, &self.scene_options);
        self.revision += 1;
    }

    /// The number of keyframes.
    pub fn keyframe_count(&self) -> usize {
        self.project.keyframes.len()
    }

    /// Keyframe `i`'s knot in the motion's data (`i` unless inner knots come before it).
    pub fn knot(&self, i: usize) -> usize {
        self.motion.data().keyframe_knot.get(i).copied().unwrap_or(i)
    }

    /// The name of the motion's segment `l` ([`SegmentStatus::label`]).
    pub fn segment_label(&self, l: usize) -> String {
        self.segments.get(l.wrapping_sub(1)).map_or_else(|| l.to_string(), |s| s.label.clone())
    }

    /// For each keyframe interval, whether a segment in it fails.
    pub fn failing_intervals(&self) -> Vec<bool> {
        let mut out = vec![false; self.keyframe_count().saturating_sub(1)];
        for s in &self.segments {
            if s.error.is_some()
                && let Some(x) = out.get_mut(s.interval.wrapping_sub(1))
            {
                *x = true;
            }
        }
        out
    }

    /// The failing segments' numbers and conditions, e.g. "3 (21), 5 (19)", a planar or constant
    /// segment with its kind ("2 constant (3)"): the first five, then how many more.
    pub fn failing_summary(&self) -> String {
        const SHOWN: usize = 5;
        let failing: Vec<&SegmentStatus> = self.segments.iter().filter(|s| s.error.is_some()).collect();
        let mut items: Vec<String> = failing
            .iter()
            .take(SHOWN)
            .map(|s| {
                let kind = if s.kind == SegmentKind::General { "" } else { s.kind.label() };
                [s.label.as_str(), kind, s.condition.unwrap_or("")]
                    .into_iter()
                    .filter(|x| !x.is_empty())
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect();
        if failing.len() > SHOWN {
            items.push(format!("… {} more", failing.len() - SHOWN));
        }
        items.join(", ")
    }

    /// The number of failing segments.
    pub fn failing_count(&self) -> usize {
        self.segments.iter().filter(|s| s.error.is_some()).count()
    }

    /// The admissible segments whose `|q|^2` dips below
    /// [`g3motion_solver::solution::NORM_CAUTION`], with that smallest value, in order.
    pub fn low_norm_segments(&self) -> Vec<(usize, f64)> {
        self.segments
            .iter()
            .filter(|s| s.error.is_none())
            .filter_map(|s| s.norm_minimum.map(|(_, v)| (s.segment, v)))
            .filter(|&(_, v)| v < g3motion_solver::solution::NORM_CAUTION)
            .collect()
    }

    /// The status bar's warning for [`Document::low_norm_segments`], `None` when there are none:
    /// "|q|² dips to 5.6e-2 on segments 2, 3 (the centre is amplified 18×)".
    pub fn low_norm_summary(&self) -> Option<String> {
        const SHOWN: usize = 5;
        let low = self.low_norm_segments();
        let worst = low.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
        if low.is_empty() {
            return None;
        }
        let mut list: Vec<String> = low.iter().take(SHOWN).map(|x| self.segment_label(x.0)).collect();
        if low.len() > SHOWN {
            list.push(format!("and {} more", low.len() - SHOWN));
        }
        let which = if low.len() == 1 { "segment" } else { "segments" };
        Some(format!(
            "|q|² dips to {worst:.1e} on {which} {} (the centre is amplified {:.0}×)",
            list.join(", "),
            1.0 / worst.max(f64::MIN_POSITIVE)
        ))
    }

    /// How many segments are of each kind but general, e.g. "3 planar, 1 constant (rest)";
    /// `None` when every segment is general.
    pub fn kinds_summary(&self) -> Option<String> {
        let count = |k: SegmentKind| self.segments.iter().filter(|s| s.kind == k).count();
        let items: Vec<String> =
            [SegmentKind::Planar, SegmentKind::Constant, SegmentKind::RestEnd, SegmentKind::Subspace]
                .into_iter()
                .filter_map(|k| Some((count(k), kind_name(k)?)))
                .filter(|(c, _)| *c > 0)
                .map(|(c, name)| format!("{c} {name}"))
                .collect();
        (!items.is_empty()).then(|| items.join(", "))
    }

    /// The Theorem 2 region at knot `k`.
    pub fn region(&self, k: usize) -> Option<&KnotRegion> {
        self.regions.iter().find(|r| r.knot == k)
    }

    /// The segments that meet at knot `k`: `k` (if `k > 0`) and `k + 1` (if `k < N`), 1-based.
    pub fn knot_segments(&self, k: usize) -> Vec<&SegmentStatus> {
        [k, k + 1].into_iter().filter(|&l| l >= 1).filter_map(|l| self.segments.get(l - 1)).collect()
    }

    /// For a knot that touches a planar or constant segment, why the Fig. 1 panel has no region
    /// there, one sentence per such segment, e.g. "segment 2 is planar (a turn about one axis):
    /// no region of Theorem 2 is needed, it is admissible". Empty when every segment at the knot
    /// is general.
    pub fn knot_notes(&self, k: usize) -> Vec<String> {
        self.knot_segments(k)
            .into_iter()
            .filter_map(|s| {
                let meaning = kind_meaning(s.kind)?;
                let kind = match s.kind {
                    SegmentKind::RestEnd => "a turn out of or into a rest",
                    SegmentKind::Subspace => "in a 3-space",
                    other => other.label(),
                };
                let l = &s.label;
                Some(match &s.error {
                    None => {
                        format!("segment {l} is {kind} ({meaning}): no region of Theorem 2 is needed, it is admissible")
                    }
                    Some(e) => {
                        let e = e.strip_prefix(&format!("segment {}: ", s.segment)).unwrap_or(e);
                        format!("segment {l} is {kind} ({meaning}): Theorem 2 does not apply to it; it fails: {e}")
                    }
                })
            })
            .collect()
    }
}

/// The Theorem 2 region of every knot whose segments are all general with a regular frame (6),
/// in knot order. [`g3motion_solver::solution::knot_regions`] gives every knot's region or none
/// (its frames must all exist), so one planar or constant segment would empty the Fig. 1 panel
/// at every knot; this computes the same regions knot by knot (`crates/app/src/editor/
/// REQUESTS.md`, request 8).
pub fn knot_regions_by_knot(motion: &Motion) -> Vec<KnotRegion> {
    let d = motion.data();
    let n = d.len() - 1;
    let general = |l: usize| motion.spherical().segments.get(l - 1).is_some_and(|s| s.kind == SegmentKind::General);
    let frames: Vec<Option<Frame<f64>>> = (1..=n)
        .map(|l| {
            general(l)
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
    let mut out = Vec::with_capacity(n + 1);
    out.extend(alpha(1).zip(current(KnotKind::First, 0)).map(|(a, c)| first_knot(&a, c)));
    for l in 1..n {
        let (Some(f), Some(a), Some(b), Some(c)) = (frame(l), alpha(l), alpha(l + 1), current(KnotKind::Interior, l))
        else {
            continue;
        };
        let t = KnotTransfer::new(f, d.q[l + 1], d.u[l + 1]);
        out.push(interior_knot(l, &a, &b, &t, c));
    }
    out.extend(alpha(n).zip(current(KnotKind::Last, n)).map(|(a, c)| last_knot(n, &a, c)));
    out
}

/// A short name of a value's source.
pub fn source_name(s: Source) -> &'static str {
    match s {
        Source::Given => "pinned",
        Source::Estimated => "estimated",
        Source::Algorithm1 => "Algorithm 1",
        Source::Modified => "pinned, modified by Alg. 1",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::editor::examples::{EXAMPLES, TURNTABLE};

    #[test]
    fn regions_knot_by_knot_are_the_solvers_for_general_motions() {
        for e in &EXAMPLES[..TURNTABLE] {
            let p = Project::from_json(e.json).unwrap();
            let m = Motion::new(&p).unwrap();
            assert_eq!(knot_regions_by_knot(&m), g3motion_solver::solution::knot_regions(&m), "{}", e.title);
        }
    }

    #[test]
    fn knots_at_planar_segments_have_a_note_instead_of_a_region() {
        let doc = Document::new(Project::from_json(EXAMPLES[TURNTABLE].json).unwrap()).unwrap();
        assert!(doc.segments.iter().all(|s| s.kind == SegmentKind::Planar && s.error.is_none()));
        assert!(doc.regions.is_empty());
        for k in 0..doc.keyframe_count() {
            let notes = doc.knot_notes(k);
            assert_eq!(notes.len(), if k == 0 || k == 4 { 1 } else { 2 }, "{notes:?}");
            for (note, l) in notes.iter().zip([k.max(1), k + 1]) {
                let expected = format!(
                    "segment {l} is planar (a turn about one axis): no region of Theorem 2 is needed, it is admissible"
                );
                assert_eq!(note, &expected);
            }
        }
        assert_eq!(doc.kinds_summary().as_deref(), Some("4 planar"));
    }
}
