//! `g3motion export PROJECT -o out.glb|out.gltf`: a glTF animation of the cuboid. The editor's
//! File > Export runs the same [`export_file`] on a worker thread.

use crate::pose_source::MotionSource;
use anyhow::{Result, anyhow};
use g3motion_gltf::{ExportOptions, ExportStats, Sampling, Trajectory};
use g3motion_solver::{Motion, Project};
use std::path::Path;
use std::process::ExitCode;

/// How to sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rate {
    /// Fixed frames per second.
    Fps(f64),
    /// Adaptive, rotation tolerance in radians (positions: 1e-4 of the scene's size).
    Tolerance(f64),
}

/// What to put in the file besides the animated cuboid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extras {
    /// The keyframe cuboids as static nodes.
    pub keyframes: bool,
    /// The cuboid centre's trajectory as a LINE_STRIP mesh.
    pub trajectories: bool,
}

/// Exports `motion` of `project` to `out` (.glb or .gltf), reporting progress in `[0, 1]` to
/// `progress`, which returns `false` to cancel; optionally writes the exact poses at check times
/// to `expected` (for the consumer tests).
///
/// # Errors
/// Invalid options, a cancelled export, or a file that cannot be written (named).
pub fn export_file(
    project: &Project,
    motion: &Motion,
    out: &Path,
    rate: Rate,
    extras: Extras,
    expected: Option<&Path>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<ExportStats> {
    let source = MotionSource::new(project, motion);
    let sampling = match rate {
        Rate::Fps(fps) => Sampling::FixedRate { fps },
        Rate::Tolerance(tol) => Sampling::Adaptive { rotation_tol_rad: tol, position_tol_rel: 1e-4 },
    };
    let mut opts = ExportOptions {
        sampling,
        cuboid_half_extents: project.cuboid_half_extents,
        keyframe_cuboids: extras.keyframes,
        name: if project.name.is_empty() { "g3motion".into() } else { project.name.clone() },
        ..ExportOptions::default()
    };
    if extras.trajectories {
        let (t0, t1) = motion.time_range();
        let m = 64 * motion.segment_count();
        let points = (0..=m)
            .map(|i| {
                let p = motion.pose_at_time(t0 + (t1 - t0) * i as f64 / m as f64);
                (p.translation + p.rotation * source.offset).to_array()
            })
            .collect();
        opts.trajectories.push(Trajectory { name: "cuboid centre".into(), points, colour: [0.78, 0.10, 0.32, 1.0] });
    }
    let export = g3motion_gltf::export(&source, &opts, progress).map_err(|e| anyhow!("{e}"))?;
    export.write(out).map_err(|e| anyhow!("{e}"))?;
    if let Some(exp) = expected {
        let doc = g3motion_gltf::expected_poses(&source, &export, &opts);
        std::fs::write(exp, serde_json::to_string_pretty(&doc)?)
            .map_err(|e| anyhow!("{}: cannot write: {e}", exp.display()))?;
    }
    Ok(export.stats())
}

/// A one-line summary of an export.
pub fn summary(out: &Path, st: &ExportStats, all_admissible: bool) -> String {
    format!(
        "wrote {}: {} samples, max rotation error {:.2e} rad, max position error {:.2e}{}",
        out.display(),
        st.sample_count,
        st.max_rotation_error_rad,
        st.max_position_error,
        if all_admissible { "" } else { " (some segments fail: their display fallback was exported)" }
    )
}

/// Runs the subcommand.
pub fn run(path: &Path, out: &Path, rate: Rate, extras: Extras, expected: Option<&Path>) -> Result<ExitCode> {
    let (project, motion) = super::motion(path)?;
    let st = export_file(&project, &motion, out, rate, extras, expected, &mut |_| true)
        .map_err(|e| anyhow!("{}: {e:#}", path.display()))?;
    eprintln!("{}", summary(out, &st, motion.all_admissible()));
    Ok(ExitCode::SUCCESS)
}
