//! The open project and everything derived from it: the solved motion, each segment's status,
//! the Theorem 2 regions of every knot and the static part of the viewport's scene.
//!
//! The project held here is always one that can be interpolated: [`Document::set_project`]
//! solves first and refuses (keeping the current state) what [`Motion::new`] rejects.

use crate::scene::{SceneOptions, StaticScene};
use g3motion_solver::prepare::Source;
use g3motion_solver::regions::KnotRegion;
use g3motion_solver::solution::{Solution, knot_regions};
use g3motion_solver::{Motion, Project};
use std::time::{Duration, Instant};

/// A segment's status in words.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentStatus {
    /// `l`, 1-based.
    pub segment: usize,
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
    /// The solver's message when the project cannot be interpolated.
    pub fn new(project: Project) -> Result<Self, String> {
        let opts = SceneOptions { selected: Some(0), ..SceneOptions::default() };
        let start = Instant::now();
        let motion = Motion::new(&project).map_err(|e| e.to_string())?;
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
    /// The solver's message; the document is unchanged.
    pub fn set_project(&mut self, project: Project) -> Result<(), String> {
        if project == self.project {
            return Ok(());
        }
        let start = Instant::now();
        let motion = Motion::new(&project).map_err(|e| e.to_string())?;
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
        self.segments = solution
            .segments
            .iter()
            .map(|s| {
                let violated = s.theorems.map(|t| t.violated()).unwrap_or_default();
                SegmentStatus {
                    segment: s.segment,
                    error: s.error.clone(),
                    condition: s.failure.as_ref().map(|f| f.condition()),
                    norm_minimum: s.norm_minimum.map(|m| (m.t, m.value)),
                    theorem2_violated: violated,
                    candidates: s.candidates.iter().map(|c| (c.candidate.u, c.length)).collect(),
                    chosen: s.chosen,
                }
            })
            .collect();
        self.regions = knot_regions(&self.motion);
        self.algorithm1_error = solution.algorithm1.and_then(|a| a.error);
        let n = self.motion.data.len();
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

    /// The failing segments' numbers and conditions, e.g. "3 (21), 5 (19)": the first five, then
    /// how many more.
    pub fn failing_summary(&self) -> String {
        const SHOWN: usize = 5;
        let failing: Vec<&SegmentStatus> = self.segments.iter().filter(|s| s.error.is_some()).collect();
        let mut items: Vec<String> = failing
            .iter()
            .take(SHOWN)
            .map(|s| format!("{} {}", s.segment, s.condition.unwrap_or("")).trim_end().to_string())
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

    /// The Theorem 2 region at knot `k`.
    pub fn region(&self, k: usize) -> Option<&KnotRegion> {
        self.regions.iter().find(|r| r.knot == k)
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
