//! The report's accuracy section: every interpolant against the exact motion at the timed sizes,
//! the centre errors, and the error against the number of keyframes on a fixed interval.

use super::Run;
use crate::compare::format::*;
use crate::compare::settings::*;
use std::fmt::Write as _;

pub(super) fn accuracy(md: &mut String, run: &Run) {
    push_line(md, "## Accuracy\n");
    let _ = writeln!(
        md,
        "The largest rotation angle (radians) between each interpolant and the exact motion over \
         {ACC_PER_SEGMENT} equally spaced *times* per segment (knots included), at equal keyframe counts, \
         h = {H}. g3motion is evaluated at those times through its time map (`param_at_time`, then `pose`, \
         which is `poses_at_times`). *all*: every sample; *adm.*: the samples on segments with an admissible \
         G^3 solution only (the others are drawn by the solver's cubic fallback).\n"
    );
    push_line(
        md,
        "| keyframes | samples | g3motion, poses alone (default estimator) | adm. segments | g3motion, Algorithm 1 (timed) | g3motion, repair mode | g3motion, exact U^[3], all | exact U^[3], adm. | RotationSpline | Slerp | splines Catmull-Rom | splines Hermite |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in run.sizes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} of {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            thousands(s.keyframes),
            thousands(s.acc_samples),
            scientific(s.g3[3].rot),
            thousands(s.g3[3].admissible),
            thousands(s.segments),
            scientific(s.g3[0].rot),
            scientific(s.g3[1].rot),
            scientific(s.g3[2].rot),
            scientific(s.g3[2].rot_adm),
            scientific(s.err_rs),
            scientific(s.err_slerp),
            scientific(s.err_splines[0]),
            scientific(s.err_splines[1]),
        );
    }
    push_line(
        md,
        "\nAt fixed h the maxima may grow with the keyframe count: they are taken over a longer stretch of a \
         motion that never repeats.\n",
    );
    push_line(
        md,
        "g3motion also interpolates the centre; its largest centre error (distance; the helix has radius 3):\n",
    );
    push_line(
        md,
        "| keyframes | poses alone (default estimator) | Algorithm 1 (timed) | repair mode | exact U^[3], all | exact U^[3], adm. |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|");
    for s in run.sizes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            thousands(s.keyframes),
            scientific(s.g3[3].centre),
            scientific(s.g3[0].centre),
            scientific(s.g3[1].centre),
            scientific(s.g3[2].centre),
            scientific(s.g3[2].centre_adm)
        );
    }
    let _ = writeln!(
        md,
        "\nWith Algorithm 1's `U^[3]` the G^3 conditions hold but the third-order data are not the motion's: \
         the bisector rule places `U^[3]` inside the admissible region, not near the true value, and the \
         quartic then bends away from the sampled motion between the keyframes (and its norm dips, which \
         the centre `w / |q|^2` amplifies).\n"
    );
    let _ = writeln!(
        md,
        "### Error against the number of keyframes on a fixed interval\n\n\
         The same motion on `[0, {FIXED_T}]` with N segments (h = {FIXED_T} / N), {FIXED_PER_SEGMENT} samples \
         per segment, and the observed order `log2(e(N) / e(2N))`. The paper conjectures order 8 for the G^3 \
         interpolant of exact data.\n"
    );
    let fixed = run.fixed;
    let g =
        |i: usize, adm: bool| fixed.iter().map(|r| if adm { r.g3[i].rot_adm } else { r.g3[i].rot }).collect::<Vec<_>>();
    let gcols = [g(0, false), g(1, false), g(2, false), g(2, true), g(3, false)];
    let gords: Vec<Vec<String>> = gcols.iter().map(|c| observed_orders(c, 1)).collect();
    push_line(
        md,
        "| N | h | poses alone (default estimator) | order | adm. segments | Algorithm 1 | order | adm. segments | repair mode | order | adm. segments | exact U^[3], all | order | exact U^[3], adm. | order | adm. segments |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, r) in fixed.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.segments,
            r.h,
            scientific(gcols[4][i]),
            gords[4][i],
            r.g3[3].admissible,
            scientific(gcols[0][i]),
            gords[0][i],
            r.g3[0].admissible,
            scientific(gcols[1][i]),
            gords[1][i],
            r.g3[1].admissible,
            scientific(gcols[2][i]),
            gords[2][i],
            scientific(gcols[3][i]),
            gords[3][i],
            r.g3[2].admissible,
        );
    }
    push_line(
        md,
        "\nThe others on the same keyframes; *interior*: the first and the last segment left out (where \
         RotationSpline's end conditions and Catmull-Rom's extrapolated end keys act):\n",
    );
    let ocols = [
        fixed.iter().map(|r| r.rs).collect::<Vec<_>>(),
        fixed.iter().map(|r| r.rs_interior).collect(),
        fixed.iter().map(|r| r.slerp).collect(),
        fixed.iter().map(|r| r.splines[0]).collect(),
        fixed.iter().map(|r| r.cr_interior).collect(),
        fixed.iter().map(|r| r.splines[1]).collect(),
    ];
    let oords: Vec<Vec<String>> = ocols.iter().map(|c| observed_orders(c, 1)).collect();
    push_line(
        md,
        "| N | h | RotationSpline | order | interior | order | Slerp | order | splines Catmull-Rom | order | interior | order | splines Hermite | order |",
    );
    push_line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, r) in fixed.iter().enumerate() {
        let _ = write!(md, "| {} | {} |", r.segments, r.h);
        for (c, o) in ocols.iter().zip(&oords) {
            let _ = write!(md, " {} | {} |", scientific(c[i]), o[i]);
        }
        md.push('\n');
    }
    push_line(md, "\n![error against spacing](benchmarks-error.png)\n");
}
