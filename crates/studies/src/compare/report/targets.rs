//! The report's check of the targets (its four bars, one thread, at 10,000 keyframes), with
//! the reasons where one is missed; the bars themselves ([`bars`]), which the summary quotes too.

use super::Run;
use super::physical::eval_bounds;
use crate::compare::format::*;
use crate::compare::results::{Round, SizeResult, eval_median};
use crate::compare::settings::*;
use g3motion_solver::motion::MotionSegment;
use std::fmt::Write as _;

/// One of the bars at [`TARGET_SIZE`] keyframes, one thread.
pub(super) struct Bar {
    /// What it measures, as a sentence names it ("the paper-mode solve").
    pub name: &'static str,
    /// The bar: "≥ 10×" or "≤ 10 ns per pose".
    pub target: String,
    /// The figure measured, written as the bar is.
    pub measured: String,
    /// Whether the figure meets the bar (not when it is missing).
    pub met: bool,
}

/// The four bars for the size `s` (`evals` poses per batch): the solve in paper mode and
/// from poses alone against `RotationSpline`'s build, the evaluation by time against
/// `RotationSpline`'s, and the evaluation by parameter in nanoseconds per pose.
pub(super) fn bars(s: &SizeResult, evals: usize) -> [Bar; 4] {
    let q = s.ratios();
    let at_least = |name, r: f64, target: f64| Bar {
        name,
        target: format!("≥ {target:.0}×"),
        measured: ratio(r),
        met: r >= target,
    };
    let ns = pose_ns(s, evals);
    [
        at_least("the paper-mode solve", q.rs_build, TARGET_SOLVE),
        at_least("the default-mode solve from poses alone", q.rs_build_poses, TARGET_POSES),
        at_least("the evaluation by time", q.rs_by_time[0], TARGET_BY_TIME),
        Bar {
            name: "the evaluation by parameter",
            target: format!("≤ {TARGET_POSE_NS:.0} ns per pose"),
            measured: if ns.is_finite() { format!("{} per pose", duration(ns * 1e-9)) } else { "–".into() },
            met: ns <= TARGET_POSE_NS,
        },
    ]
}

/// `poses` at equally spaced parameters, nanoseconds per pose (the median of the rounds' medians).
pub(super) fn pose_ns(s: &SizeResult, evals: usize) -> f64 {
    s.poses_uniform.median / evals as f64 * 1e9
}

/// Which of `bars` are met, as a clause: "all four of the issue's bars are met", "2 of the issue's
/// four bars are met (a and b); c and d are not".
pub(super) fn met_clause(bars: &[Bar]) -> String {
    let list = |met: bool| {
        let v: Vec<&str> = bars.iter().filter(|b| b.met == met).map(|b| b.name).collect();
        match v.split_last() {
            None => String::new(),
            Some((last, [])) => (*last).to_string(),
            Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        }
    };
    let k = bars.iter().filter(|b| b.met).count();
    match k {
        _ if k == bars.len() => format!("all {} of the issue's bars are met", bars.len()),
        0 => format!("none of the issue's {} bars is met", bars.len()),
        1 => format!("1 of the issue's {} bars is met ({}); {} are not", bars.len(), list(true), list(false)),
        _ => format!(
            "{k} of the issue's {} bars are met ({}); {} {} not",
            bars.len(),
            list(true),
            list(false),
            if bars.len() - k == 1 { "is" } else { "are" }
        ),
    }
}

pub(super) fn targets(md: &mut String, run: &Run) {
    push_line(md, "## The targets\n");
    let Some(s) = run.sizes.iter().find(|s| s.keyframes == TARGET_SIZE) else {
        let _ = writeln!(md, "Not evaluated: the run did not include {} keyframes.\n", thousands(TARGET_SIZE));
        return;
    };
    let rsb = s.rotation_spline_build();
    let q = s.ratios();
    let solve_ratio = q.rs_build;
    let b = &s.breakdown;
    let bars = bars(s, run.evals);
    let _ = writeln!(
        md,
        "The issue's bars, all at {} keyframes on one thread: {}. Each is checked below with its measured figure.\n",
        thousands(TARGET_SIZE),
        met_clause(&bars),
    );
    let pct = |x: f64| 100.0 * x / b.total.median;
    let _ = writeln!(
        md,
        "**The full solve in paper mode (the timed data, `U^[3]` by Algorithm 1) ≥ {TARGET_SOLVE:.0}× faster \
         than `RotationSpline`'s build at {} keyframes: {}.** \
         Measured: {}, the median of the rounds' ratios {} (medians over the rounds: g3motion {}, \
         RotationSpline {}).\n",
        thousands(TARGET_SIZE),
        verdict(solve_ratio, TARGET_SOLVE),
        ratio(solve_ratio),
        s.round_ratios(|r| r.scipy.rotation_spline.as_ref().map_or(f64::NAN, |x| x.build.median), |r| r.solve.median),
        duration(s.solve.median),
        duration(rsb),
    );
    if solve_ratio < TARGET_SOLVE {
        let _ = writeln!(
            md,
            "Why. The bar allows {} per segment; g3motion spends {}. Of `Motion::new` ({} when timed \
             alongside its parts): `Prepared::new` \
             {} ({:.0}%; Algorithm 1 alone {}, validation {}), the spherical solve {} ({:.0}%: the {} \
             `f64`-certified segments {}, the {} double-double segments {}), translation and time maps {} \
             ({:.0}%). The spherical solve alone is {} the whole budget. The two tools do different work: \
             RotationSpline fits a C^2 cubic in rotation vectors, solving a tridiagonal system for the angular \
             rates in a few vectorised numpy passes ({} per keyframe here); g3motion solves a quartic per \
             segment in closed form, certifies the `f64` result with error bounds (or redoes it in \
             double-double), checks each candidate against the interpolation conditions, chooses the root of \
             minimal arc length by adaptive quadrature, and adds the translational part and a C^3 time map — \
             G^3 point trajectories, third-order data, the centre interpolated, none of which RotationSpline \
             gives. {}× would need about {} per segment: another algorithm, not a tuning of this one.\n",
            duration(rsb / TARGET_SOLVE / s.segments as f64),
            duration(s.solve.median / s.segments as f64),
            duration(b.total.median),
            duration(b.prepare.median),
            pct(b.prepare.median),
            duration(b.algorithm1.median),
            duration(b.validate.median),
            duration(b.spherical.median),
            pct(b.spherical.median),
            thousands(s.segments - s.g3[0].dd),
            duration(b.spherical_f64.median),
            thousands(s.g3[0].dd),
            if s.g3[0].dd > 0 { duration(b.spherical_dd.median) } else { "–".into() },
            duration(b.assemble.median),
            pct(b.assemble.median),
            quotient(b.spherical.median, rsb / TARGET_SOLVE),
            duration(rsb / s.keyframes as f64),
            TARGET_SOLVE,
            duration(rsb / TARGET_SOLVE / s.segments as f64),
        );
    }
    let _ = writeln!(
        md,
        "**`Motion::new` from poses alone (the default mode) ≥ {TARGET_POSES:.0}× faster than `RotationSpline`'s \
         build at {} keyframes: {}.** The same keyframes with only `q`, `c` and the time, every setting at its default; \
         timed in the same rounds as RotationSpline's build. Measured: {}, the median of the rounds' ratios {} \
         (medians over the rounds: g3motion {}, {} per segment; RotationSpline {}). {} of {} segments are \
         admissible, {} of them solved again in double-double.\n",
        thousands(TARGET_SIZE),
        verdict(q.rs_build_poses, TARGET_POSES),
        ratio(q.rs_build_poses),
        s.round_ratios(
            |r| r.scipy.rotation_spline.as_ref().map_or(f64::NAN, |x| x.build.median),
            |r| r.solve_poses.median
        ),
        duration(s.solve_poses.median),
        duration(s.solve_poses.median / s.segments as f64),
        duration(rsb),
        thousands(s.g3[3].admissible),
        thousands(s.segments),
        thousands(s.g3[3].dd),
    );
    if q.rs_build_poses < TARGET_POSES {
        let _ = writeln!(
            md,
            "Why. The bar allows {} per segment; from poses alone g3motion spends {} (the parts of the paper-mode \
             solve are above; here the derivative data come from the spline estimator instead).\n",
            duration(rsb / TARGET_POSES / s.segments as f64),
            duration(s.solve_poses.median / s.segments as f64),
        );
    }
    let rs = s.rotation_spline();
    let rse = |random: bool| move |r: &Round| eval_median(r.scipy.rotation_spline.as_ref(), random);
    let ns_rounds = s
        .rounds
        .iter()
        .map(|r| format!("{} ns", three_digits(r.poses_uniform.median / run.evals as f64 * 1e9)))
        .collect::<Vec<_>>()
        .join(", ");
    let (by_param, by_time) = (&bars[3], &bars[2]);
    // Name, RotationSpline, g3motion, ratio, the rounds' ratios, the bar's cell.
    let rows = [
        (
            "`poses`, equally spaced parameters",
            eval_median(rs, false),
            s.poses_uniform.median,
            q.rs_poses[0],
            s.round_ratios(rse(false), |r| r.poses_uniform.median),
            format!("{}: {}", by_param.target, if by_param.met { "**met**" } else { "**missed**" }),
        ),
        (
            "`poses`, random parameters",
            eval_median(rs, true),
            s.poses_random.median,
            q.rs_poses[1],
            s.round_ratios(rse(true), |r| r.poses_random.median),
            "no bar".to_string(),
        ),
        (
            "`poses_at_times`, equally spaced times",
            eval_median(rs, false),
            s.by_time_uniform.median,
            q.rs_by_time[0],
            s.round_ratios(rse(false), |r| r.by_time_uniform.median),
            format!("{}: {}", by_time.target, verdict_bold(q.rs_by_time[0], TARGET_BY_TIME)),
        ),
        (
            "`poses_at_times`, random times",
            eval_median(rs, true),
            s.by_time_random.median,
            q.rs_by_time[1],
            s.round_ratios(rse(true), |r| r.by_time_random.median),
            "no bar".to_string(),
        ),
    ];
    let _ = writeln!(
        md,
        "**{} poses by time (`poses_at_times`, equally spaced times) ≥ {TARGET_BY_TIME:.0}× faster than \
         `RotationSpline`'s evaluation at the same times, at {} keyframes: {}.** Measured: {}, the median of the \
         rounds' ratios {}.\n",
        thousands(run.evals),
        thousands(TARGET_SIZE),
        verdict(q.rs_by_time[0], TARGET_BY_TIME),
        ratio(q.rs_by_time[0]),
        rows[2].4,
    );
    let _ = writeln!(
        md,
        "**{} poses by parameter (`poses`, equally spaced parameters) ≤ {TARGET_POSE_NS:.0} ns per pose at {} \
         keyframes: {}.** Measured: {} (the median of the rounds' medians; the rounds: {ns_rounds}).\n",
        thousands(run.evals),
        thousands(TARGET_SIZE),
        if by_param.met { "met" } else { "missed" },
        by_param.measured,
    );
    push_line(
        md,
        "| g3motion | RotationSpline | g3motion | per pose | ratio | the rounds' ratios | bar |\n|---|---:|---:|---:|---:|---:|---|",
    );
    for (name, r, g, x, rounds, bar) in &rows {
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {} | {rounds} | {bar} |",
            duration(*r),
            duration(*g),
            duration(*g / run.evals as f64),
            ratio(*x),
        );
    }
    push_line(md, "");
    let bound = eval_bounds(run.lim, run.mix.as_ref())
        .into_iter()
        .fold(("", String::new(), 0.0), |a, b| if b.2 > a.2 { b } else { a });
    if !by_param.met {
        let _ = writeln!(
            md,
            "Why (by parameter). The bar is {} per pose; g3motion's batch evaluation takes {} per pose, and the \
             largest lower bound of the physical-limit section for this code is {} per pose ({}). {} The pose \
             includes the translation, which scipy does not compute.\n",
            duration(TARGET_POSE_NS * 1e-9),
            duration(s.poses_uniform.median / run.evals as f64),
            duration(bound.2 * 1e-9),
            bound.0,
            if TARGET_POSE_NS < bound.2 {
                "The bar lies below that floor: no implementation of these operations reaches it on this \
                 machine; a smaller `Pose` (`f32` output, or rotation without translation as scipy computes) \
                 would be needed."
            } else {
                "The bar lies above that floor: what remains is latency (a pose is a dependent chain from `s` \
                 to the segment's coefficients, the FMAs, the division and the square root), which only \
                 evaluating several poses in the lanes of one register (a structure-of-arrays kernel) would \
                 hide further."
            },
        );
    }
    if q.rs_by_time[0] < TARGET_BY_TIME {
        let per = eval_median(rs, false) / run.evals as f64;
        let (r2, g2) = (rows[2].1, rows[2].2);
        let _ = writeln!(
            md,
            "Why (by time). {TARGET_BY_TIME:.0}× RotationSpline's {} per evaluation is {} per pose; \
             `poses_at_times` takes {} per pose, against {} per pose by parameter: it first inverts the \
             segment's time map (a degree-7 polynomial: a table of 8 panels gives a bracket and a Hermite first \
             guess, then one to three safeguarded Newton steps) — the spline-parameter path is the fast one; a \
             player that asks by time pays the inversion.{}\n",
            duration(per),
            duration(per / TARGET_BY_TIME),
            duration(g2 / run.evals as f64),
            duration(s.poses_uniform.median / run.evals as f64),
            if run.rounds > 1 {
                format!(
                    " The quotient of the medians is {}; the verdict uses the median of the rounds' ratios, {}, as \
                     everywhere in this document (on this shared machine the two differ by the noise between \
                     rounds).",
                    ratio(r2 / g2),
                    ratio(q.rs_by_time[0])
                )
            } else {
                String::new()
            },
        );
    }
    let seg_bytes = s.segments * std::mem::size_of::<MotionSegment>();
    if let Some(l2) = run.id.l2_bytes().filter(|&l2| seg_bytes > l2) {
        let _ = writeln!(
            md,
            "With random parameters (no bar) the {} segments ({} MiB of `MotionSegment`s) no longer fit the L2 \
             cache ({}): each pose then waits for its segment's coefficients from farther away, {} per pose.\n",
            thousands(s.segments),
            seg_bytes >> 20,
            binary_size(l2),
            duration(s.poses_random.median / run.evals as f64),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bar(name: &'static str, met: bool) -> Bar {
        Bar { name, target: String::new(), measured: String::new(), met }
    }

    #[test]
    fn says_which_bars_are_met() {
        let v = |m: [bool; 4]| met_clause(&[bar("a", m[0]), bar("b", m[1]), bar("c", m[2]), bar("d", m[3])]);
        assert_eq!(v([true; 4]), "all 4 of the issue's bars are met");
        assert_eq!(v([false; 4]), "none of the issue's 4 bars is met");
        assert_eq!(v([false, true, false, false]), "1 of the issue's 4 bars is met (b); a, c and d are not");
        assert_eq!(v([true, false, true, false]), "2 of the issue's 4 bars are met (a and c); b and d are not");
        assert_eq!(v([true, true, false, true]), "3 of the issue's 4 bars are met (a, b and d); c is not");
    }
}
