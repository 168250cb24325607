//! The spherical spline: every segment solved, a candidate chosen, and the quaternion curve
//! `q : [0, N] -> H` evaluated with its derivatives.

use crate::algorithm1::{AlphaEnd, Frames};
use crate::frame::Frame;
use crate::prepare::Prepared;
use crate::segment::{Candidate, Precision, RootChoice, SegmentAnalysis, SegmentFailure, solve_segment_framed};
use crate::special::{SegmentKind, classify, solve_special};

/// One solved (or failed) segment `l`.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalSegment {
    /// `l`, 1-based: the segment joins keyframes `l - 1` and `l`.
    pub segment: usize,
    /// Which construction solved it ([`crate::special`]).
    pub kind: SegmentKind,
    /// How far its derivative data leave the plane of its orientations
    /// ([`crate::special::out_of_plane`]; 0 for a constant segment).
    pub out_of_plane: f64,
    /// The analysis of Section 4, or the degeneracy that prevents it. For a planar or constant
    /// segment, the single candidate of [`crate::special`] (its `alpha`, `beta` and quartic are
    /// zero: they do not exist for such data).
    pub analysis: Result<SegmentAnalysis, SegmentFailure>,
    /// The root choice applied.
    pub choice: RootChoice,
    /// The chosen candidate's index, or why there is none.
    pub chosen: Result<usize, SegmentFailure>,
    /// Solved by the linear construction on the spline estimator's data
    /// ([`crate::special::solve_linear`]): `analysis` then holds that candidate alone, and
    /// [`SphericalSegment::reported`] computes the rest of Section 4's analysis on demand.
    pub linear: bool,
}

impl SphericalSegment {
    /// Solves segment `l` of `data` with `choice`.
    pub fn solve(data: &Prepared, l: usize, choice: RootChoice) -> Self {
        Self::solve_framed(data, l, choice, None)
    }

    /// [`SphericalSegment::solve`] with the segment's `f64` frame (6) when the caller has it
    /// (Algorithm 1's, [`crate::algorithm1::Frames`]): the same result, without building it again.
    pub(crate) fn solve_framed(data: &Prepared, l: usize, choice: RootChoice, frame: Option<&Frame<f64>>) -> Self {
        Self::solve_cached(data, l, choice, frame, None)
    }

    /// [`SphericalSegment::solve_framed`] with Algorithm 1's alpha (7) of the segment on that frame
    /// ([`crate::algorithm1::Frames::alpha_of`]): the same result (the solve takes them only where
    /// both ends' `U^[2]` are the ones they were computed from).
    pub(crate) fn solve_cached(
        data: &Prepared,
        l: usize,
        choice: RootChoice,
        frame: Option<&Frame<f64>>,
        alpha: Option<&[AlphaEnd; 2]>,
    ) -> Self {
        let d = data.segment_data(l);
        let (kind, out_of_plane) = classify(&d);
        let h = data.param[l] - data.param[l - 1];
        // On the spline's own segments, the linear construction gives the spline itself: the
        // root u = h^2 of (21), which the quartic may have lost to rounding in a root cluster.
        let linear = if kind != SegmentKind::General {
            None
        } else if let Some(phi) = data.phi.get(l - 1).copied().flatten() {
            // The near-planar construction's data, with its reparameterisation.
            crate::special::solve_linear_with(&d, phi).ok()
        } else if data.spline[l - 1] && data.spline[l] {
            crate::special::solve_linear(&d, h).ok()
        } else {
            None
        };
        let solved_linear = linear.is_some();
        let mut kind = kind;
        let mut analysis = match (kind, linear) {
            // The quartic's other roots are only reported, computed on demand
            // ([`SphericalSegment::reported`]).
            (SegmentKind::General, Some(c)) => Ok(single(c)),
            (SegmentKind::General, None) => solve_segment_framed(&d, frame, alpha),
            _ => solve_special(&d, kind, h).map(single),
        };
        let mut chosen = match &analysis {
            Ok(_) if kind != SegmentKind::General => Ok(0),
            Ok(a) => a.choose(choice),
            Err(e) => Err(e.clone()),
        };
        // Where Section 4 has no candidate because the data span only a 3-space (next to a
        // rest: frame (6) singular, or (28) failing), (3) solved in that 3-space
        // ([`crate::subspace`]). Only then: no verdict of the paper's construction changes.
        let rest_end = (0..2).any(|j| d.u[j] == glam::DVec4::ZERO);
        if kind == SegmentKind::General && solved_linear && chosen.is_ok() && rest_end {
            // Into or out of a rest of the whole body: the spline's own segment there, or one
            // solved with the jerk free in [`crate::prepare`].
            kind = SegmentKind::RestEnd;
        } else if kind == SegmentKind::General
            && chosen.is_err()
            && let Some(basis) = crate::subspace::basis_of(&d)
        {
            match crate::subspace::solve_subspace(&d, h, &basis) {
                Ok(c) => (kind, analysis, chosen) = (SegmentKind::Subspace, Ok(single(c)), Ok(0)),
                Err(_) => chosen = Err(SegmentFailure::NoSubspaceSolution { limit: crate::subspace::STRETCH_LIMIT }),
            }
        }
        SphericalSegment { segment: l, kind, out_of_plane, analysis, choice, chosen, linear: solved_linear }
    }

    /// The analysis of Section 4 to report, with the chosen candidate's index in it. For a
    /// segment solved by the linear construction ([`SphericalSegment::linear`]) it is computed
    /// here: the `f64` analysis of (21) (certified or not; the double-double pass that
    /// certification would need on dense data is not run), with the linear candidate in place of
    /// the root it is. Otherwise the stored analysis.
    pub fn reported(&self, data: &Prepared) -> (Option<SegmentAnalysis>, Option<usize>) {
        let stored = self.analysis.as_ref().ok();
        if !self.linear {
            return (stored.cloned(), self.chosen.as_ref().ok().copied());
        }
        let Some(&c) = self.candidate() else { return (stored.cloned(), None) };
        match crate::segment::solve_segment_in::<f64>(&data.segment_data(self.segment)) {
            Ok(mut a) => {
                insert_candidate(&mut a, c);
                let k = a.candidates.iter().position(|x| *x == c);
                (Some(a), k)
            }
            Err(_) => (stored.cloned(), Some(0)),
        }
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

/// Adds `c` to the admissible candidates in order of `u`, in place of any within a relative
/// `1e-6` of its `u` (the same root, as (21) found it).
fn insert_candidate(a: &mut SegmentAnalysis, c: Candidate) {
    a.candidates.retain(|x| (x.u - c.u).abs() > 1e-6 * c.u);
    if a.candidates.len() >= crate::segment::MAX_CANDIDATES {
        // Four candidates and none equal to c: c replaces the farthest in u (cannot happen for
        // four distinct roots of (21) of which c is one; kept total for rounding).
        if let Some(k) = (0..a.candidates.len())
            .max_by(|&i, &j| (a.candidates[i].u - c.u).abs().total_cmp(&(a.candidates[j].u - c.u).abs()))
        {
            a.candidates.remove(k);
        }
    }
    let at = a.candidates.iter().position(|x| x.u > c.u).unwrap_or(a.candidates.len());
    a.candidates.insert(at, c);
}

/// The analysis of a planar or constant segment (or of one solved by the linear construction):
/// its one candidate.
fn single(c: Candidate) -> SegmentAnalysis {
    SegmentAnalysis {
        alpha: [[0.0; 4]; 2],
        beta: [[0.0; 4]; 2],
        quartic: [0.0; 5],
        roots: core::iter::once(c.u).collect(),
        root_v: core::iter::once(c.v).collect(),
        candidates: crate::segment::Candidates::from_buf([c]),
        unreliable: Vec::new(),
        precision: Precision::F64,
        certified: true,
        uncertain: None,
        frame_condition: f64::INFINITY,
    }
}

/// From this many segments on, [`SphericalSpline::solve`] and [`crate::motion::Motion::from_parts`]
/// spread the segments over the threads of rayon's pool (below it the threads' start-up costs
/// more than it saves).
pub const PARALLEL_FROM: usize = 256;

/// Whether `n` independent items go to rayon's pool: [`PARALLEL_FROM`] or more, and more than one
/// thread in the pool (with one, the pool only adds the hand-over to its worker; the results do
/// not depend on it).
pub fn parallel(n: usize) -> bool {
    n >= PARALLEL_FROM && rayon::current_num_threads() > 1
}

/// All segments of the spherical part.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalSpline {
    /// Segments `1..=N`, in order.
    pub segments: Vec<SphericalSegment>,
}

impl SphericalSpline {
    /// Solves every segment; `choice(l)` gives the root choice of segment `l`.
    ///
    /// The segments are independent (Section 3: the construction is local once the data are
    /// given), so long splines are solved on all cores ([`PARALLEL_FROM`] segments and more);
    /// the result does not depend on the number of threads.
    pub fn solve(data: &Prepared, choice: impl Fn(usize) -> RootChoice + Sync) -> Self {
        Self::solve_framed(data, choice, None)
    }

    /// [`SphericalSpline::solve`] with the segments' `f64` frames (6) when Algorithm 1 has built
    /// them on the same `Q`, `U` ([`crate::prepare::Prepared::new_sharing`]): the same result.
    pub(crate) fn solve_framed(
        data: &Prepared,
        choice: impl Fn(usize) -> RootChoice + Sync,
        frames: Option<&Frames>,
    ) -> Self {
        use rayon::prelude::*;
        let n = data.len() - 1;
        let frame = |l: usize| frames.and_then(|f| f.frames.get(l - 1));
        let alpha = |l: usize| frames.and_then(|f| f.alpha_of(l));
        let one = |l: usize| SphericalSegment::solve_cached(data, l, choice(l), frame(l), alpha(l));
        let segments =
            if parallel(n) { (1..=n).into_par_iter().map(one).collect() } else { (1..=n).map(one).collect() };
        SphericalSpline { segments }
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

/// `(1..=n).map(f)` collected, on x86_64 CPUs with AVX2 compiled for AVX2 (with whatever of `f`
/// the compiler inlines into it): the arithmetic in four lanes where the portable build has two,
/// and three-operand instructions. No fused multiply-add is enabled and Rust never contracts or
/// reorders floating-point operations, so the results are those of the portable build bit for
/// bit. The serial path of the spline estimator's reference windows (the spherical solve gained
/// nothing measurable from it: its arithmetic sits in functions not inlined).
pub(crate) fn map_avx2<R>(n: usize, f: impl Fn(usize) -> R) -> Vec<R> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        fn avx2<R>(n: usize, f: impl Fn(usize) -> R) -> Vec<R> {
            (1..=n).map(f).collect()
        }
        // SAFETY: the CPU has AVX2 (checked on the line above).
        return unsafe { avx2(n, f) };
    }
    (1..=n).map(f).collect()
}

/// The segment `l` (1-based) and local parameter in `[0, 1]` of a global parameter in
/// `[0, n]` (clamped; NaN is taken as 0).
#[inline]
pub fn locate(s: f64, n: usize) -> (usize, f64) {
    // `as` saturates: NaN and negative values give 0, values past the end `usize::MAX`.
    let i = (s as usize).min(n.saturating_sub(1));
    // `max` returns the other operand for NaN, so NaN becomes 0 (`clamp` would keep NaN).
    #[allow(clippy::manual_clamp)]
    (i + 1, (s - i as f64).max(0.0).min(1.0))
}

#[cfg(test)]
mod locate_tests {
    use super::locate;

    #[test]
    fn locate_clamps_and_maps_nan_to_the_start() {
        let n = 5;
        let cases = [
            (0.0, (1, 0.0)),
            (0.25, (1, 0.25)),
            (1.0, (2, 0.0)),
            (4.5, (5, 0.5)),
            (5.0, (5, 1.0)),
            (7.0, (5, 1.0)),
            (f64::INFINITY, (5, 1.0)),
            (-2.0, (1, 0.0)),
            (f64::NEG_INFINITY, (1, 0.0)),
            (f64::NAN, (1, 0.0)),
        ];
        for (s, want) in cases {
            assert_eq!(locate(s, n), want, "s = {s}");
        }
        assert_eq!(locate(0.5, 1), (1, 0.5));
    }
}
