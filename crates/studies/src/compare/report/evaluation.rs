//! The report's evaluation section: the batch evaluations of every tool, equally spaced and
//! random.

use super::Run;
use crate::compare::format::*;
use crate::compare::results::{InterpTimings, eval_median};
use std::fmt::Write as _;

pub(super) fn evaluation(md: &mut String, run: &Run) {
    push_line(md, &format!("## Evaluation: {} poses\n", thousands(run.evals)));
    for (label, random) in [("Equally spaced", false), ("Uniformly random", true)] {
        let _ = writeln!(md, "**{label} parameters / times**\n");
        push_line(
            md,
            "| keyframes | g3motion `poses` (s) | g3motion `poses_at_times` | RotationSpline | ratio to `poses` | ratio to `poses_at_times` | Slerp | ratio to `poses` | splines Catmull-Rom | splines Hermite |",
        );
        push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for s in run.sizes {
            let (g, gt) = if random {
                (s.poses_random.median, s.by_time_random.median)
            } else {
                (s.poses_uniform.median, s.by_time_uniform.median)
            };
            let (rs, sl) = (eval_median(s.rotation_spline(), random), eval_median(s.slerp(), random));
            let (q, i) = (s.ratios(), usize::from(random));
            let alt = |a: &InterpTimings| if random { a.eval_random.median } else { a.eval_uniform.median };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                thousands(s.keyframes),
                duration(g),
                duration(gt),
                duration(rs),
                ratio(q.rs_poses[i]),
                ratio(q.rs_by_time[i]),
                duration(sl),
                ratio(q.slerp_poses[i]),
                duration(alt(&s.splines[0])),
                duration(alt(&s.splines[1])),
            );
        }
        push_line(md, "");
    }
    push_line(md, "![evaluation time against keyframes](benchmarks-eval.png)\n");
}
