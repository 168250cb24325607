//! The repair step of the pipeline `Prepared::new` (normalisation, sign alignment, estimation,
//! Algorithm 1 where asked: [`crate::prepare`]) → `SphericalSpline::solve` → repair →
//! `Motion::from_parts` (translation and time maps), for [`U3Mode::Repair`]: where a segment has
//! no admissible candidate or nears a pole, Algorithm 1 moves the `U^[3]` of its knots into the
//! regions of Theorem 2, and only the segments next to a changed knot are solved again.
//!
//! [`U3Mode::Repair`]: crate::prepare::U3Mode::Repair

use crate::motion::{NORM_WARNING, smallest_norm_squared};
use crate::prepare::Prepared;
use crate::spline::SphericalSpline;
use crate::trajectory::norm_squared_bernstein;

/// Whether a solved segment needs the repair: no admissible candidate, or one that nears a pole.
/// The Bernstein coefficients of `|q|^2` bound it from below, so the search of [`norm_minimum`]
/// runs only where that bound falls under [`NORM_WARNING`].
fn needs_repair(s: &crate::spline::SphericalSegment) -> bool {
    if s.kind != crate::special::SegmentKind::General {
        // Algorithm 1 cannot act on planar and constant segments (their frames are singular).
        return false;
    }
    match s.candidate() {
        None => true,
        Some(c) => {
            let bound = norm_squared_bernstein(&c.control_points).into_iter().fold(f64::INFINITY, f64::min);
            bound < NORM_WARNING && smallest_norm_squared(&c.control_points) < NORM_WARNING
        }
    }
}

/// The repair mode of [`crate::prepare::U3Mode::Repair`]: Algorithm 1 at the knots of failing segments — no
/// admissible candidate, or one whose `|q|^2` dips below [`NORM_WARNING`] (a near pole) — the
/// set of knots growing until no segment fails or no knot is left to add. Only the segments
/// next to a knot whose data changed are solved again.
pub fn repair(
    data: &mut Prepared,
    spherical: &mut SphericalSpline,
    choice: impl Fn(usize) -> crate::segment::RootChoice,
) {
    let n1 = data.len();
    let mut mask = vec![false; n1];
    // Knots of special segments keep their data: Algorithm 1 would move them off the plane.
    let mut frozen = vec![false; n1];
    for s in &spherical.segments {
        if s.kind != crate::special::SegmentKind::General {
            frozen[s.segment - 1] = true;
            frozen[s.segment] = true;
        }
    }
    // The segments' frames (6), built by the first round of Algorithm 1 and shared by the
    // later rounds and the segments solved again (the repair changes only U^[2] and U^[3]).
    let mut frames = None;
    loop {
        let mut grew = false;
        for s in &spherical.segments {
            if needs_repair(s) {
                for i in [s.segment - 1, s.segment] {
                    if frozen[i] {
                        continue;
                    }
                    grew |= !mask[i];
                    mask[i] = true;
                }
            }
        }
        if !grew {
            return;
        }
        let (u2, u3) = (data.u2.clone(), data.u3.clone());
        data.apply_algorithm1_cached(Some(&mask), true, &mut frames);
        if matches!(data.algorithm1, Some(Err(_))) {
            return;
        }
        let changed: Vec<bool> = (0..n1).map(|i| data.u2[i] != u2[i] || data.u3[i] != u3[i]).collect();
        for seg in &mut spherical.segments {
            let l = seg.segment;
            if changed[l - 1] || changed[l] {
                let frame = frames.as_ref().and_then(|f: &crate::algorithm1::Frames| f.frames.get(l - 1));
                *seg = crate::spline::SphericalSegment::solve_framed(data, l, choice(l), frame);
            }
        }
    }
}
