//! The report's check of the targets at 10,000 keyframes, with the reasons where one is
//! missed.

use super::Run;
use super::physical::eval_bounds;
use crate::compare::format::*;
use crate::compare::results::{Round, eval_median};
use crate::compare::settings::*;
use g3motion_solver::motion::MotionSegment;
use std::fmt::Write as _;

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
    let pct = |x: f64| 100.0 * x / b.total.median;
    let _ = writeln!(
        md,
        "**The full solve ≥ {TARGET_SOLVE:.0}× faster than `RotationSpline`'s build at {} keyframes: {}.** \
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
            "Why. The target allows {} per segment; g3motion spends {}. Of `Motion::new` ({} when timed \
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
        "**`Motion::new` from poses alone (the default pipeline) no slower than `RotationSpline`'s build at {} \
         keyframes: {}.** The same keyframes with only `q`, `c` and the time, every setting at its default; \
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
    let rs = s.rotation_spline();
    let rse = |random: bool| move |r: &Round| eval_median(r.scipy.rotation_spline.as_ref(), random);
    let rows = [
        (
            "`poses`, equally spaced parameters",
            eval_median(rs, false),
            s.poses_uniform.median,
            q.rs_poses[0],
            s.round_ratios(rse(false), |r| r.poses_uniform.median),
        ),
        (
            "`poses`, random parameters",
            eval_median(rs, true),
            s.poses_random.median,
            q.rs_poses[1],
            s.round_ratios(rse(true), |r| r.poses_random.median),
        ),
        (
            "`poses_at_times`, equally spaced times",
            eval_median(rs, false),
            s.by_time_uniform.median,
            q.rs_by_time[0],
            s.round_ratios(rse(false), |r| r.by_time_uniform.median),
        ),
        (
            "`poses_at_times`, random times",
            eval_median(rs, true),
            s.by_time_random.median,
            q.rs_by_time[1],
            s.round_ratios(rse(true), |r| r.by_time_random.median),
        ),
    ];
    let met = rows.iter().filter(|r| r.3 >= TARGET_EVAL).count();
    let _ = writeln!(
        md,
        "**Evaluation ≥ {TARGET_EVAL:.0}× faster than scipy's RotationSpline at {} keyframes: {}.**\n",
        thousands(TARGET_SIZE),
        match met {
            4 => "met".to_string(),
            0 => "missed".to_string(),
            k => format!("met in {k} of the 4 ways measured, missed in the others"),
        }
    );
    push_line(
        md,
        "| g3motion | RotationSpline | g3motion | ratio | the rounds' ratios | target |\n|---|---:|---:|---:|---:|---|",
    );
    for (name, r, g, x, rounds) in &rows {
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {rounds} | {} |",
            duration(*r),
            duration(*g),
            ratio(*x),
            verdict_bold(*x, TARGET_EVAL)
        );
    }
    if met < 4 {
        let (r0, g0, x0) = (rows[0].1, rows[0].2, rows[0].3);
        let _ = writeln!(
            md,
            "\nThe quotient of the medians for equally spaced parameters is {}; the verdict uses the median of the \
             rounds' ratios, {}, as everywhere in this document (on this shared machine the two differ by the \
             noise between rounds).",
            ratio(r0 / g0),
            ratio(x0)
        );
        let per = eval_median(rs, false) / run.evals as f64;
        let bound = eval_bounds(run.lim, run.mix.as_ref())
            .into_iter()
            .fold(("", String::new(), 0.0), |a, b| if b.2 > a.2 { b } else { a });
        let _ = writeln!(
            md,
            "\nWhy. {TARGET_EVAL:.0}× RotationSpline's {} per evaluation is {} per pose; g3motion's batch \
             evaluation takes {} per pose, and the largest lower bound of the physical-limit section for this \
             code is {} per pose ({}). {} The pose includes the translation, which scipy does not compute. By \
             time, `poses_at_times` first inverts the segment's time map (a degree-7 polynomial: a table of 8 \
             panels gives a bracket and a Hermite first guess, then one to three safeguarded Newton steps): {} \
             per pose — the spline-parameter path is the fast one; a player that asks by time pays the \
             inversion.\n",
            duration(per),
            duration(per / TARGET_EVAL),
            duration(s.poses_uniform.median / run.evals as f64),
            duration(bound.2 * 1e-9),
            bound.0,
            if per / TARGET_EVAL < bound.2 * 1e-9 {
                "The target lies below that floor: no implementation of these operations reaches it on this \
                 machine; a smaller `Pose` (`f32` output, or rotation without translation as scipy computes) \
                 would be needed."
            } else {
                "The target lies above that floor: what remains is latency (a pose is a dependent chain from `s` \
                 to the segment's coefficients, the FMAs, the division and the square root), which only \
                 evaluating several poses in the lanes of one register (a structure-of-arrays kernel) would \
                 hide further."
            },
            duration(s.by_time_uniform.median / run.evals as f64),
        );
        let seg_bytes = s.segments * std::mem::size_of::<MotionSegment>();
        if let Some(l2) = run.id.l2_bytes().filter(|&l2| seg_bytes > l2) {
            let _ = writeln!(
                md,
                "With random parameters the {} segments ({} MiB of `MotionSegment`s) no longer fit the L2 cache \
                 ({}): each pose then waits for its segment's coefficients from farther away, {} per pose.\n",
                thousands(s.segments),
                seg_bytes >> 20,
                binary_size(l2),
                duration(s.poses_random.median / run.evals as f64),
            );
        }
    }
}
