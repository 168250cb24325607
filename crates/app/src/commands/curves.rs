//! `g3motion export-curves PROJECT -o curves.json`: exact rational Bézier trajectories.

use anyhow::{Context, Result};
use g3motion_solver::trajectory::RationalBezier8;
use glam::DVec3;
use serde::Serialize;
use std::path::Path;
use std::process::ExitCode;

#[derive(Serialize)]
struct SegmentCurve {
    segment: usize,
    /// `None` for a segment without an admissible solution.
    curve: Option<RationalBezier8>,
    error: Option<String>,
}

#[derive(Serialize)]
struct PointCurves {
    body_point: [f64; 3],
    segments: Vec<SegmentCurve>,
}

#[derive(Serialize)]
struct Document {
    format: &'static str,
    version: u32,
    description: &'static str,
    points: Vec<PointCurves>,
}

/// Runs the subcommand: the cuboid centre, the project's body points and `extra`.
pub fn run(path: &Path, out: &Path, extra: &[[f64; 3]]) -> Result<ExitCode> {
    let (project, motion) = super::motion(path)?;
    let mut body: Vec<[f64; 3]> = vec![project.cuboid_offset];
    body.extend(project.body_points.iter().copied());
    body.extend(extra.iter().copied());
    let points = body
        .iter()
        .map(|p| PointCurves {
            body_point: *p,
            segments: motion
                .segments()
                .iter()
                .map(|s| SegmentCurve {
                    segment: s.segment,
                    curve: s.trajectory(DVec3::from_array(*p)),
                    error: s.failure.as_ref().map(|f| format!("segment {}: {f}", s.segment)),
                })
                .collect(),
        })
        .collect();
    let doc = Document {
        format: "g3motion-curves",
        version: 1,
        description: "per segment l (parameter t in [0, 1], spline parameter l - 1 + t): p(t) = sum_k w_k P_k b_k^8(t) / sum_k w_k b_k^8(t)",
        points,
    };
    let text = g3motion_solver::json::to_string(&doc)?;
    std::fs::write(out, text).with_context(|| format!("{}: cannot write", out.display()))?;
    eprintln!("wrote {} ({} body points, {} segments)", out.display(), body.len(), motion.segment_count());
    Ok(if motion.all_admissible() { ExitCode::SUCCESS } else { ExitCode::from(2) })
}

/// Parses `x,y,z`.
pub fn parse_point(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<&str> = s.split(',').collect();
    if v.len() != 3 {
        return Err(format!("`{s}` is not x,y,z"));
    }
    let mut p = [0.0f64; 3];
    for (i, x) in v.iter().enumerate() {
        p[i] = x.trim().parse().map_err(|_| format!("`{x}` is not a number"))?;
        if !p[i].is_finite() {
            return Err(format!("`{x}` is not finite"));
        }
    }
    Ok(p)
}
