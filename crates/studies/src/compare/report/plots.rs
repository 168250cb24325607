//! The report's plots: build time and evaluation time against keyframes, error against spacing.

use super::physical::eval_bounds;
use crate::compare::counts::Disassembly;
use crate::compare::format::thousands;
use crate::compare::machine::Limits;
use crate::compare::results::{FixedRow, SizeResult, eval_median};
use crate::compare::settings::FIXED_T;
use crate::plot::{Series, loglog};
use anyhow::Result;
use plotters::style::RGBColor;
use std::path::Path;

/// Writes `benchmarks-{build,eval,error}.png` to `dir`.
///
/// # Errors
/// When a plot cannot be drawn or written.
pub fn plots(
    dir: &Path,
    sizes: &[SizeResult],
    fixed: &[FixedRow],
    evals: usize,
    lim: &Limits,
    ops: Option<&Disassembly>,
) -> Result<()> {
    let floor = eval_bounds(lim, ops).iter().map(|b| b.2).fold(0.0, f64::max) * 1e-9 * evals as f64;
    let red = RGBColor(200, 30, 60);
    let orange = RGBColor(240, 140, 40);
    let brown = RGBColor(150, 90, 40);
    let blue = RGBColor(30, 110, 200);
    let green = RGBColor(40, 150, 60);
    let purple = RGBColor(120, 60, 170);
    let grey = RGBColor(110, 110, 110);
    let pts = |f: &dyn Fn(&SizeResult) -> f64| sizes.iter().map(|s| (s.keyframes as f64, f(s))).collect::<Vec<_>>();
    let series = |name: &str, colour, points| Series { name: name.into(), colour, points };
    loglog(
        &dir.join("benchmarks-build.png"),
        "Build time (median)",
        "keyframes",
        "seconds",
        &[
            series("g3motion Motion::new (full solve)", red, pts(&|s| s.solve.median)),
            series("g3motion Motion::new, poses alone (default)", brown, pts(&|s| s.solve_poses.median)),
            series("scipy RotationSpline", blue, pts(&SizeResult::rotation_spline_build)),
            series("scipy Slerp", green, pts(&|s| s.slerp_build())),
            series("splines Catmull-Rom", purple, pts(&|s| s.splines[0].build.median)),
            series("splines Hermite", grey, pts(&|s| s.splines[1].build.median)),
        ],
        (900, 600),
    )?;
    loglog(
        &dir.join("benchmarks-eval.png"),
        &format!("{} evaluations, equally spaced (median)", thousands(evals)),
        "keyframes",
        "seconds",
        &[
            series("g3motion poses (spline parameter)", red, pts(&|s| s.poses_uniform.median)),
            series("g3motion pose_at_time", orange, pts(&|s| s.by_time_uniform.median)),
            series("scipy RotationSpline", blue, pts(&|s| eval_median(s.rotation_spline(), false))),
            series("scipy Slerp", green, pts(&|s| eval_median(s.slerp(), false))),
            series("splines Catmull-Rom", purple, pts(&|s| s.splines[0].eval_uniform.median)),
            series("splines Hermite", grey, pts(&|s| s.splines[1].eval_uniform.median)),
            series("physical limit of g3motion's poses (largest bound)", RGBColor(0, 0, 0), pts(&|_| floor)),
        ],
        (900, 600),
    )?;
    let fp = |f: &dyn Fn(&FixedRow) -> f64| fixed.iter().map(|r| (r.h, f(r))).collect::<Vec<_>>();
    loglog(
        &dir.join("benchmarks-error.png"),
        &format!("Largest rotation error on [0, {FIXED_T}] against the spacing"),
        "spacing h",
        "max angle (rad)",
        &[
            series("g3motion, poses alone (default estimator)", RGBColor(0, 0, 0), fp(&|r| r.g3[3].rot)),
            series("g3motion, U^[3] by Algorithm 1", red, fp(&|r| r.g3[0].rot)),
            series("g3motion, repair mode", brown, fp(&|r| r.g3[1].rot)),
            series("g3motion, exact U^[3] (all)", orange, fp(&|r| r.g3[2].rot)),
            series("g3motion, exact U^[3] (admissible segments)", RGBColor(250, 200, 0), fp(&|r| r.g3[2].rot_adm)),
            series("scipy RotationSpline", blue, fp(&|r| r.rs)),
            series("scipy Slerp", green, fp(&|r| r.slerp)),
            series("splines Catmull-Rom", purple, fp(&|r| r.splines[0])),
            series("splines Hermite", grey, fp(&|r| r.splines[1])),
        ],
        (900, 650),
    )?;
    Ok(())
}
