//! The spherical spline: every segment solved, a candidate chosen, and the quaternion curve
//! `q : [0, N] -> H` evaluated with its derivatives.

use crate::prepare::Prepared;
use crate::segment::{Candidate, RootChoice, SegmentAnalysis, SegmentFailure, solve_segment};

/// One solved (or failed) segment `l`.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalSegment {
    /// `l`, 1-based: the segment joins keyframes `l - 1` and `l`.
    pub segment: usize,
    /// The analysis of Section 4, or the degeneracy that prevents it.
    pub analysis: Result<SegmentAnalysis, SegmentFailure>,
    /// The root choice applied.
    pub choice: RootChoice,
    /// The chosen candidate's index, or why there is none.
    pub chosen: Result<usize, SegmentFailure>,
}

impl SphericalSegment {
    /// Solves segment `l` of `data` with `choice`.
    pub fn solve(data: &Prepared, l: usize, choice: RootChoice) -> Self {
        let analysis = solve_segment(&data.segment_data(l));
        let chosen = match &analysis {
            Ok(a) => a.choose(choice),
            Err(e) => Err(e.clone()),
        };
        SphericalSegment { segment: l, analysis, choice, chosen }
    }

    /// The chosen candidate.
    pub fn candidate(&self) -> Option<&Candidate> {
        match (&self.analysis, &self.chosen) {
            (Ok(a), Ok(k)) => a.candidates.get(*k),
            _ => None,
        }
    }

    /// The chosen candidate, or why there is none.
    ///
    /// # Errors
    /// The segment's [`SegmentFailure`].
    pub fn status(&self) -> Result<&Candidate, SegmentFailure> {
        if let Some(c) = self.candidate() {
            return Ok(c);
        }
        Err(match (&self.analysis, &self.chosen) {
            (_, Err(e)) | (Err(e), _) => e.clone(),
            (Ok(a), Ok(k)) => SegmentFailure::ChoiceOutOfRange { index: *k, count: a.candidates.len() },
        })
    }
}

/// All segments of the spherical part.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalSpline {
    /// Segments `1..=N`, in order.
    pub segments: Vec<SphericalSegment>,
}

impl SphericalSpline {
    /// Solves every segment; `choice(l)` gives the root choice of segment `l`.
    pub fn solve(data: &Prepared, choice: impl Fn(usize) -> RootChoice) -> Self {
        let n = data.len() - 1;
        SphericalSpline { segments: (1..=n).map(|l| SphericalSegment::solve(data, l, choice(l))).collect() }
    }

    /// The number of segments `N`.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// Whether there are no segments.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// Whether every segment has an admissible solution.
    pub fn all_admissible(&self) -> bool {
        self.segments.iter().all(|s| s.candidate().is_some())
    }
}

/// The segment `l` (1-based) and local parameter in `[0, 1]` of a global parameter in
/// `[0, n]` (clamped).
#[inline]
pub fn locate(s: f64, n: usize) -> (usize, f64) {
    let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, n as f64) };
    let l = (s.floor() as usize + 1).min(n).max(1);
    (l, s - (l - 1) as f64)
}
