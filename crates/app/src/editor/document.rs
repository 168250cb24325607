//! The open project and everything derived from it: the solved motion, each segment's status
//! and kind, the Theorem 2 regions of every knot and the static part of the viewport's scene.
//!
//! Segment kinds ([`SegmentKind`]): a *planar* segment (a turn about one axis) or a *constant*
//! one (a rest) is solved without the quartic (21); its `alpha`, `beta` and roots do not exist,
//! and neither do the Fig. 1 regions of the knots it touches. [`Document::knot_notes`] say so
//! for such a knot, and [`g3motion_solver::solution::knot_regions`] gives the regions of the
//! other knots.
//!
//! The project held here is always one that can be interpolated: [`Document::set_project`]
//! solves first and refuses (keeping the current state) what [`Motion::new`] rejects.

use crate::scene::{SceneOptions, StaticScene};
use g3motion_solver::RootChoice;
use g3motion_solver::prepare::Source;
use g3motion_solver::regions::KnotRegion;
use g3motion_solver::solution::{SegmentOut, knot_regions_where};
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
    /// The Theorem 2 region of every knot where it exists
    /// ([`g3motion_solver::solution::knot_regions`]), in knot order.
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
    /// Each segment's report and what it was computed from (see `Document::derive`).
    reports: Vec<(ReportKey, SegmentReport)>,
    /// The region of each knot, `None` where it does not exist (`regions` holds the others).
    knot_regions: Vec<Option<KnotRegion>>,
    /// How many segment reports the last solve computed again (the others were kept).
    recomputed: usize,
}

/// What a segment's report ([`SegmentOut::new`], rotation part) depends on, bit for bit: the
/// segment's index (its error text names it), its rotation data, fixed `phi`, spline flags,
/// parameter span and root choice.
#[derive(Clone, Debug, PartialEq)]
struct ReportKey {
    segment: usize,
    /// The 32 components of the data, the six of `phi` (zeros without), its presence, the two
    /// spline flags, the two parameters and the choice (tag and value), as bits.
    bits: [u64; 45],
}

impl ReportKey {
    fn of(motion: &Motion, l: usize) -> Self {
        let d = motion.data();
        let s = d.segment_data(l);
        let mut bits = [0u64; 45];
        for (b, v) in bits.iter_mut().zip([s.q, s.u, s.u2, s.u3].iter().flatten().flat_map(|v| v.to_array())) {
            *b = v.to_bits();
        }
        let phi = d.phi.get(l - 1).copied().flatten();
        for (b, v) in bits[32..38].iter_mut().zip(phi.into_iter().flatten().flatten()) {
            *b = v.to_bits();
        }
        let choice = motion.spherical().segments.get(l - 1).map(|s| s.choice);
        let (tag, value) = match choice {
            Some(RootChoice::MinimalLength) | None => (0, 0),
            Some(RootChoice::Index(k)) => (1, k as u64),
            Some(RootChoice::NearestU(u)) => (2, u.to_bits()),
        };
        bits[38..].copy_from_slice(&[
            u64::from(phi.is_some()),
            u64::from(d.spline[l - 1]),
            u64::from(d.spline[l]),
            d.param[l - 1].to_bits(),
            d.param[l].to_bits(),
            tag,
            value,
        ]);
        ReportKey { segment: l, bits }
    }
}

/// The part of a segment's report the editor shows ([`SegmentStatus`] less its name).
#[derive(Clone, Debug, PartialEq)]
struct SegmentReport {
    kind: SegmentKind,
    error: Option<String>,
    condition: Option<&'static str>,
    norm_minimum: Option<(f64, f64)>,
    theorem2_violated: Vec<&'static str>,
    candidates: Vec<(f64, f64)>,
    chosen: Option<usize>,
}

impl SegmentReport {
    fn of(s: &SegmentOut) -> Self {
        SegmentReport {
            kind: s.kind,
            error: s.error.clone(),
            condition: s.failure.as_ref().map(|f| f.condition()),
            norm_minimum: s.norm_minimum.map(|m| (m.t, m.value)),
            theorem2_violated: s.theorems.map(|t| t.violated()).unwrap_or_default(),
            candidates: s.candidates.iter().map(|c| (c.candidate.u, c.length)).collect(),
            chosen: s.chosen,
        }
    }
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
            reports: Vec::new(),
            knot_regions: Vec::new(),
            recomputed: 0,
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
        let motion = &self.motion;
        let d = motion.data();
        // Each segment's report from the solver (`SegmentOut::new`), reused while its inputs are
        // unchanged bit for bit (during a drag the data of segments away from the moved keyframe
        // do not change, and the report of (21) and its candidates' lengths are most of a solve's
        // bookkeeping).
        let n = motion.segment_count();
        let same_knots = self.reports.len() == n;
        let mut kept = std::mem::take(&mut self.reports).into_iter();
        // changed[l]: segment l's report was computed again (index 0 and n + 1 unused).
        let mut changed = vec![!same_knots; n + 2];
        self.reports = (1..=n)
            .map(|l| {
                let key = ReportKey::of(motion, l);
                match kept.next() {
                    Some(old) if old.0 == key => old,
                    _ => {
                        changed[l] = true;
                        (key, SegmentReport::of(&SegmentOut::new(motion, l)))
                    }
                }
            })
            .collect();
        // A knot's region reads the data of the segments on either side only: computed again
        // where one of them changed.
        let mut old_regions = std::mem::take(&mut self.knot_regions);
        let fresh = knot_regions_where(motion, |k| !same_knots || changed[k] || changed[k + 1]);
        self.knot_regions = fresh
            .into_iter()
            .enumerate()
            .map(|(k, r)| {
                if same_knots && !changed[k] && !changed[k + 1] {
                    old_regions.get_mut(k).and_then(Option::take)
                } else {
                    r
                }
            })
            .collect();
        self.regions = self.knot_regions.iter().flatten().cloned().collect();
        self.recomputed = changed[1..=n].iter().filter(|&&c| c).count();
        self.segments = self
            .reports
            .iter()
            .enumerate()
            .map(|(i, (_, r))| {
                let segment = i + 1;
                let interval = d.interval_of(segment);
                let iv = d.segments_of(interval);
                // The pieces of an interval with inner knots: a, b, c, ... in order.
                let label = if iv.start() == iv.end() {
                    interval.to_string()
                } else {
                    let piece = segment.saturating_sub(*iv.start()).min(25) as u8;
                    format!("{}{}", interval, char::from(b'a' + piece))
                };
                SegmentStatus {
                    segment,
                    interval,
                    label,
                    kind: r.kind,
                    error: r.error.clone(),
                    condition: r.condition,
                    norm_minimum: r.norm_minimum,
                    theorem2_violated: r.theorem2_violated.clone(),
                    candidates: r.candidates.clone(),
                    chosen: r.chosen,
                }
            })
            .collect();
        self.algorithm1_error = match &d.algorithm1 {
            Some(Err(e)) => Some(e.to_string()),
            _ => None,
        };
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

    /// The statuses and regions kept from the last solve (a drag) are those of a document
    /// solved afresh: moving one keyframe's centre or orientation, in the paper's mode and from
    /// poses alone, on a motion long enough that most segments keep their data (and fewer than
    /// half are computed again).
    #[test]
    fn kept_reports_and_regions_are_those_of_a_fresh_solve() {
        use g3motion_solver::Keyframe;
        use g3motion_solver::examples::smooth_motion_project;
        let paper = smooth_motion_project(120, 0.5, 50.0);
        let poses = Project {
            keyframes: paper.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect(),
            ..Project::default()
        };
        for project in [paper, poses] {
            let mut doc = Document::new(project.clone()).unwrap();
            // From poses alone, the first move gives every interval an inner knot (one moved
            // keyframe's deviation makes the run's deviations alternate): a new structure, all of
            // it solved again; the moves after it keep the structure.
            let mut first = doc.project.clone();
            first.keyframes[30].c[1] += 0.05;
            doc.set_project(first).unwrap();
            for step in 0..4 {
                let mut p = doc.project.clone();
                if step % 2 == 0 {
                    p.keyframes[60].c[0] += 0.05;
                } else {
                    p.keyframes[60].q[1] += 0.02;
                }
                doc.set_project(p.clone()).unwrap();
                let fresh = Document::new(p).unwrap();
                assert_eq!(doc.segments, fresh.segments, "step {step}");
                assert_eq!(doc.regions, fresh.regions, "step {step}");
                assert_eq!(doc.algorithm1_error, fresh.algorithm1_error, "step {step}");
                // A centre leaves every rotation datum as it was: the reports are kept (else this
                // would test nothing); an orientation changes its neighbours' data, and through
                // the spline's global fit, at rounding level, those of most segments.
                let n = doc.motion.segment_count();
                if step % 2 == 0 {
                    assert!(doc.recomputed < n / 2, "step {step}: {} of {n} computed again", doc.recomputed);
                } else {
                    assert!(doc.recomputed > 0, "step {step}: the turned keyframe's segments");
                }
            }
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
