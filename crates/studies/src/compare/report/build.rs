//! The report's build section: g3motion's full solve against the others' construction, where
//! the solve goes, and the solve in the other modes.

use super::Run;
use crate::compare::format::*;
use g3motion_solver::spline::PARALLEL_FROM;
use std::fmt::Write as _;

pub(super) fn build(md: &mut String, run: &Run) {
    let sizes = run.sizes;
    push_line(md, "## Build: g3motion's full solve against the others' construction\n");
    push_line(
        md,
        "| keyframes | g3motion `Motion::new` (timed data) | g3motion `Motion::new`, poses alone (default) | RotationSpline build | ratio to timed data | ratio to poses alone | Slerp build | ratio | splines Catmull-Rom | splines Hermite | double-double segments | admissible segments |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in sizes {
        let rs = s.rotation_spline_build();
        let sl = s.slerp_build();
        let q = s.ratios();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} of {} | {} of {} |",
            thousands(s.keyframes),
            duration(s.solve.median),
            duration(s.solve_poses.median),
            duration(rs),
            ratio(q.rs_build),
            ratio(q.rs_build_poses),
            duration(sl),
            ratio(q.slerp_build),
            duration(s.splines[0].build.median),
            duration(s.splines[1].build.median),
            thousands(s.g3[0].dd),
            thousands(s.segments),
            thousands(s.g3[0].admissible),
            thousands(s.segments),
        );
    }
    if let Some(s) = sizes.last() {
        let rs = s.rotation_spline();
        let _ = writeln!(
            md,
            "\nAt {} keyframes: g3motion {} per segment ({} from poses alone), RotationSpline {} per keyframe, \
             Slerp {} per keyframe; `Rotation.from_quat` of the keyframes (not in the builds) {}. Spread of the \
             samples (min–max): g3motion {}–{} ({}–{} from poses alone), RotationSpline {}–{}.\n",
            thousands(s.keyframes),
            duration(s.solve.median / s.segments as f64),
            duration(s.solve_poses.median / s.segments as f64),
            duration(s.rotation_spline_build() / s.keyframes as f64),
            duration(s.slerp_build() / s.keyframes as f64),
            duration(s.scipy.from_quat.map_or(0.0, |x| x.median)),
            duration(s.solve.min),
            duration(s.solve.max),
            duration(s.solve_poses.min),
            duration(s.solve_poses.max),
            duration(rs.map_or(0.0, |x| x.build.min)),
            duration(rs.map_or(0.0, |x| x.build.max)),
        );
    }
    push_line(md, "![build time against keyframes](benchmarks-build.png)\n");
    all_cores(md, run);
    push_line(md, "### Where g3motion's solve goes\n");
    push_line(
        md,
        "Each part timed on its own through the solver's public API: `Project::validate`; `Prepared::new` \
         (normalisation, sign alignment and, in this mode, Algorithm 1; it validates too); \
         `Prepared::apply_algorithm1` on a copy; `SphericalSpline::solve`, and `solve_segment` over the \
         `f64`-certified and over the double-double segments separately; `Motion::from_parts` (translation and \
         time maps) on copies made outside the clock. The parts overlap as stated, so they need not add up \
         exactly to `Motion::new`, which is timed again here, alongside its parts.\n",
    );
    push_line(
        md,
        "| keyframes | `Motion::new` | validate | `Prepared::new` | of which Algorithm 1 | spherical solve | `f64` segments | double-double segments (count) | translation + time maps | per segment |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in sizes {
        let b = &s.breakdown;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} ({}) | {} | {} |",
            thousands(s.keyframes),
            duration(b.total.median),
            duration(b.validate.median),
            duration(b.prepare.median),
            duration(b.algorithm1.median),
            duration(b.spherical.median),
            duration(b.spherical_f64.median),
            if s.g3[0].dd > 0 { duration(b.spherical_dd.median) } else { "–".into() },
            thousands(s.g3[0].dd),
            duration(b.assemble.median),
            duration(b.total.median / s.segments as f64),
        );
    }
    push_line(
        md,
        "\nThe same keyframes with `U^[3]` from elsewhere (`Motion::new`, timed with the parts above; the modes \
         are described above):\n",
    );
    push_line(
        md,
        "| keyframes | Algorithm 1 (the timed data) | double-double | repair mode | double-double | admissible | exact U^[3] | double-double | admissible | poses alone (default estimator) | double-double | admissible |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in sizes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} of {} | {} | {} | {} of {} | {} | {} | {} of {} |",
            thousands(s.keyframes),
            duration(s.breakdown.total.median),
            thousands(s.g3[0].dd),
            duration(s.mode_solves[0].median),
            thousands(s.g3[1].dd),
            thousands(s.g3[1].admissible),
            thousands(s.segments),
            duration(s.mode_solves[1].median),
            thousands(s.g3[2].dd),
            thousands(s.g3[2].admissible),
            thousands(s.segments),
            duration(s.mode_solves[2].median),
            thousands(s.g3[3].dd),
            thousands(s.g3[3].admissible),
            thousands(s.segments),
        );
    }
    push_line(md, "");
}

/// The two solves of the build table again, on all cores: the only g3motion figures of the report
/// that are not on one thread.
fn all_cores(md: &mut String, run: &Run) {
    push_line(md, "### The same solves on all cores\n");
    let _ = writeln!(
        md,
        "Not part of the targets, which are single-thread: `Motion::new` of the timed data and of the poses alone, \
         timed in every round beside the one-thread figures above, inside a rayon pool of all the machine's cores \
         (`std::thread::available_parallelism()`; the solver hands its per-segment work to the pool from {} \
         segments on). Every other g3motion figure in this document is on one thread. The speed-up is the \
         one-thread time over the all-core time, and like the ratios to RotationSpline's build (which stays on \
         one thread) the median of the rounds' ratios.\n",
        thousands(PARALLEL_FROM),
    );
    push_line(
        md,
        "| keyframes | threads | `Motion::new` (timed data), all cores | speed-up over one thread | ratio to RotationSpline build | `Motion::new`, poses alone, all cores | speed-up over one thread | ratio to RotationSpline build |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in run.sizes {
        let q = s.ratios();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            thousands(s.keyframes),
            s.threads,
            duration(s.solve_all.median),
            ratio(q.all_core_speedup),
            ratio(q.rs_build_all),
            duration(s.solve_poses_all.median),
            ratio(q.all_core_speedup_poses),
            ratio(q.rs_build_poses_all),
        );
    }
    push_line(md, "");
}
