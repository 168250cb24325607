//! `g3motion export PROJECT -o out.glb|out.gltf`: a glTF animation of the cuboid.

use crate::pose_source::MotionSource;
use anyhow::{Result, anyhow};
use g3motion_gltf::{ExportOptions, Sampling, Trajectory};
use std::path::Path;
use std::process::ExitCode;

/// How to sample.
#[derive(Clone, Copy, Debug)]
pub enum Rate {
    /// Fixed frames per second.
    Fps(f64),
    /// Adaptive, rotation tolerance in radians.
    Tolerance(f64),
}

/// Runs the subcommand.
pub fn run(
    path: &Path,
    out: &Path,
    rate: Rate,
    keyframes: bool,
    trajectories: bool,
    expected: Option<&Path>,
) -> Result<ExitCode> {
    let (project, motion) = super::motion(path)?;
    let source = MotionSource::new(&project, &motion);
    let sampling = match rate {
        Rate::Fps(fps) => Sampling::FixedRate { fps },
        Rate::Tolerance(tol) => Sampling::Adaptive { rotation_tol_rad: tol, position_tol_rel: 1e-4 },
    };
    let mut opts = ExportOptions {
        sampling,
        cuboid_half_extents: project.cuboid_half_extents,
        keyframe_cuboids: keyframes,
        name: if project.name.is_empty() { "g3motion".into() } else { project.name.clone() },
        ..ExportOptions::default()
    };
    if trajectories {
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
    let export =
        g3motion_gltf::export(&source, &opts, &mut |_| true).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    export.write(out).map_err(|e| anyhow!("{e}"))?;
    if let Some(exp) = expected {
        let doc = g3motion_gltf::expected_poses(&source, &export, &opts);
        std::fs::write(exp, serde_json::to_string_pretty(&doc)?)
            .map_err(|e| anyhow!("{}: cannot write: {e}", exp.display()))?;
    }
    let st = export.stats();
    eprintln!(
        "wrote {}: {} samples, max rotation error {:.2e} rad, max position error {:.2e}{}",
        out.display(),
        st.sample_count,
        st.max_rotation_error_rad,
        st.max_position_error,
        if motion.all_admissible() { "" } else { " (some segments fail: their display fallback was exported)" }
    );
    Ok(ExitCode::SUCCESS)
}
