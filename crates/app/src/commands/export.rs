//! `g3motion export PROJECT -o out.glb|out.gltf`: a glTF animation of the cuboid. The editor's
//! File > Export runs the same [`export_file`] on a worker thread.

use crate::pose_source::MotionSource;
use anyhow::{Result, anyhow};
use g3motion_gltf::{ExportOptions, ExportStats, Sampling, TimelineSpan, Trajectory};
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

/// When to sample: the rate, and the frame rate a Blender import will use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Fixed rate or adaptive tolerance.
    pub rate: Rate,
    /// Blender's scene rate: sample times stay [`g3motion_gltf::min_sample_spacing`] apart at
    /// it (`None`: no spacing).
    pub fps_hint: Option<f64>,
}

/// What to put in the file besides the animated cuboid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extras {
    /// The keyframe cuboids as static nodes.
    pub keyframes: bool,
    /// The cuboid centre's trajectory as a LINE_STRIP mesh.
    pub trajectories: bool,
}

/// What an export measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// Sample count and errors.
    pub stats: ExportStats,
    /// Where the motion changes too fast for the fps hint's sample spacing.
    pub spans: Vec<TimelineSpan>,
    /// The fps hint used (`None`: no spacing).
    pub fps_hint: Option<f64>,
}

impl Exported {
    /// One warning per [`TimelineSpan`] (empty when there is none): the time span and the
    /// largest error a Blender import at the fps hint will show there, measured by the exporter
    /// (Blender's per-component quaternion lerp between the spaced samples against the exact
    /// motion, at the cuboid's corners, with the node's rotation and position errors).
    pub fn warnings(&self) -> Vec<String> {
        let fps = self.fps_hint.unwrap_or(0.0);
        self.spans
            .iter()
            .map(|s| {
                let b = &s.blender;
                format!(
                    "warning: t = {:.6} .. {:.6} s: the motion changes too fast for Blender's timeline at {fps} fps \
                     (samples kept {:.3} ms apart, Blender merges keys 0.01 frame apart); a Blender import is up \
                     to {:.3} m off there at the cuboid's corners (at t = {:.6} s; rotation {:.3} rad, position \
                     {:.3} m; scene size {:.3} m)",
                    s.start,
                    s.end,
                    1e3 * self.stats.min_spacing,
                    b.vertex,
                    b.vertex_time,
                    b.rotation_rad,
                    b.position,
                    self.stats.scene_size,
                )
            })
            .collect()
    }
}

/// Exports `motion` of `project` to `out` (.glb or .gltf), reporting progress in `[0, 1]` to
/// `progress`, which returns `false` to cancel; optionally writes the exact poses at check times
/// to `expected` (for the consumer tests). [`Timing::fps_hint`] keeps sample times far enough
/// apart for Blender's timeline.
///
/// # Errors
/// Invalid options, a cancelled export, or a file that cannot be written (named).
pub fn export_file(
    project: &Project,
    motion: &Motion,
    out: &Path,
    timing: Timing,
    extras: Extras,
    expected: Option<&Path>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Exported> {
    let source = MotionSource::new(project, motion);
    let Timing { rate, fps_hint } = timing;
    let sampling = match rate {
        Rate::Fps(fps) => Sampling::FixedRate { fps },
        Rate::Tolerance(tol) => Sampling::Adaptive { rotation_tol_rad: tol, position_tol_rel: 1e-4 },
    };
    let mut opts = ExportOptions {
        sampling,
        cuboid_half_extents: project.cuboid_half_extents,
        keyframe_cuboids: extras.keyframes,
        name: if project.name.is_empty() { "g3motion".into() } else { project.name.clone() },
        fps_hint,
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
    Ok(Exported { stats: export.stats(), spans: export.timeline_spans().to_vec(), fps_hint })
}

/// Parses `--fps-hint`: a finite frame rate `>= 0` (0: no spacing).
///
/// # Errors
/// Not a number, negative or not finite.
pub fn parse_fps_hint(s: &str) -> std::result::Result<f64, String> {
    let fps: f64 = s.trim().parse().map_err(|e| format!("`{s}` is not a number: {e}"))?;
    if fps.is_finite() && fps >= 0.0 {
        Ok(fps)
    } else {
        Err(format!("`{s}` is not a frame rate (a finite number >= 0; 0 turns the spacing off)"))
    }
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

/// Runs the subcommand; the warnings of [`Exported::warnings`] go to stderr after the summary.
pub fn run(path: &Path, out: &Path, timing: Timing, extras: Extras, expected: Option<&Path>) -> Result<ExitCode> {
    let (project, motion) = super::motion(path)?;
    let done = export_file(&project, &motion, out, timing, extras, expected, &mut |_| true)
        .map_err(|e| anyhow!("{}: {e:#}", path.display()))?;
    eprintln!("{}", summary(out, &done.stats, motion.all_admissible()));
    for w in done.warnings() {
        eprintln!("{w}");
    }
    Ok(ExitCode::SUCCESS)
}
