//! `g3motion check PROJECT`: a readable report per segment (a planar or constant segment by its
//! kind, a general one by its root of (21)).

use anyhow::Result;
use g3motion_solver::Solution;
use g3motion_solver::solution::{SegmentOut, Status};
use g3motion_solver::special::SegmentKind;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// How the report names segment `s`: "segment 5", and where the spline estimator gave its
/// keyframe interval inner knots, which piece: "segment 5 (interval 3, first half)", "segment 7
/// (interval 3, piece 2 of 3)".
fn name(solution: &Solution, s: &SegmentOut) -> String {
    let pieces: Vec<usize> = solution.segments.iter().filter(|x| x.interval == s.interval).map(|x| x.segment).collect();
    match pieces[..] {
        [_] | [] => format!("segment {}", s.segment),
        [first, _] => format!(
            "segment {} (interval {}, {} half)",
            s.segment,
            s.interval,
            if s.segment == first { "first" } else { "second" }
        ),
        [first, ..] => {
            format!(
                "segment {} (interval {}, piece {} of {})",
                s.segment,
                s.interval,
                s.segment - first + 1,
                pieces.len()
            )
        }
    }
}

/// The report of a solution, one block per segment.
pub fn report(solution: &Solution) -> String {
    let mut out = String::new();
    let n = solution.segments.len();
    let keyframes = solution.keyframes.iter().filter(|k| k.keyframe.is_some()).count();
    let inner = solution.keyframes.len() - keyframes;
    let inner = if inner > 0 { format!(" ({inner} inner knots of the spline estimator)") } else { String::new() };
    let _ = writeln!(out, "{keyframes} keyframes, {n} segments{inner}, gamma = {}", solution.gamma);
    for i in solution.keyframes.iter().filter(|k| k.flipped).filter_map(|k| k.keyframe) {
        let _ = writeln!(out, "  keyframe {i}: quaternion negated so that <Q_i-1, Q_i> >= 0");
    }
    if let Some(a) = &solution.algorithm1 {
        match &a.error {
            Some(e) => {
                let _ = writeln!(out, "  Algorithm 1 could not run: {e}");
            }
            None => {
                for m in &a.modifications {
                    let _ = writeln!(
                        out,
                        "  Algorithm 1: (37) failed at knot {}; U^[2]_{} modified by {:.3} (relative)",
                        m.keyframe, m.keyframe, m.relative_change
                    );
                }
            }
        }
    }
    for s in &solution.segments {
        let roots: Vec<String> = s.roots.iter().map(|r| format!("{r:.6e}")).collect();
        // A planar or constant segment has no quartic (21), so no u and no roots to report: its
        // kind and its reparameterisation instead — linear (phi_{j,1} = h at both ends), or
        // stretched at one end to keep |q|^2 up (next to a rest, special::stretched).
        let kind = kind_words(s.kind);
        match s.status {
            Status::Admissible if kind.is_some() => {
                let phi = s.phi.map_or(String::from("?"), |p| {
                    if p[0][0] == p[1][0] {
                        format!("phi linear, h = {}", short(p[0][0]))
                    } else {
                        format!("phi_0,1 = {}, phi_1,1 = {}", short(p[0][0]), short(p[1][0]))
                    }
                });
                let _ = writeln!(out, "{}: {}, admissible; {phi}", name(solution, s), kind.unwrap_or_default());
            }
            Status::Admissible => {
                let _ = writeln!(
                    out,
                    "{}: admissible; u = {:.9e}, v = {:.9e} ({} of {} admissible candidates; real roots of (21): [{}]; {})",
                    name(solution, s),
                    s.u.unwrap_or(f64::NAN),
                    s.v.unwrap_or(f64::NAN),
                    s.chosen.map_or(0, |c| c + 1),
                    s.candidates.len(),
                    roots.join(", "),
                    match s.precision {
                        Some(g3motion_solver::Precision::DoubleDouble) => "double-double",
                        _ => "f64",
                    }
                );
            }
            Status::Error => {
                // The condition that fails as a badge, then the failure in words (without the
                // "segment l:" prefix the solution's error text carries).
                let kind = kind.map_or(String::new(), |k| format!(" {k},"));
                let _ = match &s.failure {
                    Some(f) => writeln!(out, "{}:{kind} FAILS {}: {f}", name(solution, s), f.condition()),
                    None => {
                        writeln!(out, "{}:{kind} FAILS: {}", name(solution, s), s.error.as_deref().unwrap_or("unknown"))
                    }
                };
            }
        }
        if let Some(m) = s.norm_minimum
            && m.value < g3motion_solver::solution::NORM_CAUTION
            && m.value >= g3motion_solver::solution::NORM_WARNING
        {
            let _ = writeln!(
                out,
                "  warning: |q|^2 dips to {:.2e} at t = {:.3}: the centre w/|q|^2 and the point trajectories are \
                 amplified {:.1} times there",
                m.value,
                m.t,
                1.0 / m.value
            );
        }
        if let Some(m) = s.norm_minimum
            && m.value < g3motion_solver::solution::NORM_WARNING
        {
            let _ = writeln!(
                out,
                "  warning: |q|^2 dips to {:.2e} at t = {:.3}: the centre w/|q|^2 and the point trajectories are \
                 amplified {:.1e} times there (near a pole of the rational motion)",
                m.value,
                m.t,
                1.0 / m.value
            );
        }
        if let Some(t) = &s.theorems
            && !t.theorem_2
        {
            let _ =
                writeln!(out, "  Theorem 2's sufficient conditions do not hold: {} violated", t.violated().join(", "));
        }
    }
    let bad = solution.segments.iter().filter(|s| s.status == Status::Error).count();
    let _ = writeln!(
        out,
        "{}",
        if bad == 0 { "all segments admissible".to_string() } else { format!("{bad} of {n} segments fail") }
    );
    out
}

/// The kind of a planar, constant or subspace segment in words; `None` for a general one.
fn kind_words(kind: SegmentKind) -> Option<&'static str> {
    match kind {
        SegmentKind::General => None,
        SegmentKind::Planar => Some("planar (turn about one axis)"),
        SegmentKind::Constant => Some("constant (rest)"),
        SegmentKind::Subspace => Some("subspace (data in a 3-space after a rest, frame (6) singular)"),
        SegmentKind::RestEnd => Some("rest end (into or out of a rest, frame (6) singular)"),
    }
}

/// `x` with at most six decimals and no trailing zeros: `1`, `0.5`, `0.333333`.
fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// Runs the subcommand.
pub fn run(path: &Path) -> Result<ExitCode> {
    let (project, motion) = super::motion(path)?;
    let solution = Solution::new(&motion, project.gamma);
    std::io::stdout().lock().write_all(report(&solution).as_bytes())?;
    Ok(if solution.all_admissible { ExitCode::SUCCESS } else { ExitCode::from(2) })
}
