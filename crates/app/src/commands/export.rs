//! `g3motion export PROJECT -o out.glb|out.gltf`: a glTF animation of the cuboid. The editor's
//! File > Export runs the same [`export_file`] on a worker thread.
//!
//! # Samples for the way back ([`Rate::Tolerance`])
//! The adaptive sampler of `g3motion_gltf` places samples until glTF's own interpolation (slerp,
//! lerp) is within the tolerance. `g3motion import` reads them back as poses alone, and the G^3
//! motion through them (the spline estimator's C^3 quartic spline with `p(t_i) = Q_i`) needs more
//! than that where the samples are spaced unevenly. Interpolation at the knots leaves that
//! spline with a mode that alternates in sign from interval to interval and does not decay (on
//! even spacing it is the null vector `c_j = (−1)^j` of the interpolation conditions, the root
//! −1 of `1 + 11 z + 11 z^2 + z^3`): a defect of the data excites it, and it travels the whole
//! motion with an error `a h_l^2` in the middle of interval `l`. On Example 3, whose time map
//! spins the body up at every keyframe, `a` jumps at the keyframes and stays between 1 and 4.2
//! rad/s^2 between them (measured); the sampler's samples, 1 ms apart at the spikes and up to
//! 62.5 ms apart between, then leave the re-import 4.8e-3 rad off in the wide intervals, where
//! slerp is within 1e-4.
//!
//! So the export checks the re-import too (`check_reimport`): the motion `Motion::new` makes of
//! every sample (times and poses as written, `f32`; every setting at `Project::default()`, as
//! `g3motion import` has) is compared with the exact pose at [`REIMPORT_FRACTIONS`] of every
//! sample interval, and each interval out of [`REIMPORT_MARGIN`] × the tolerance gets its
//! midpoint as an extra sample (`ExportOptions::extra_sample_times`, never closer than the fps
//! hint's spacing), and the motion is sampled again. The rounds end when no interval that can be
//! halved fails: the file has those samples, which both glTF's interpolation and the G^3
//! re-import follow within the tolerance (Example 3: 1,191 samples instead of 461, 8 rounds;
//! Example 2: 424 instead of 389; Example 1: none added). They give up after
//! [`REIMPORT_PATIENCE`] rounds without a lower error, beyond [`REIMPORT_BUDGET`] times the
//! sampler's samples, or after [`REIMPORT_ROUNDS`]; the file then has the sampler's own samples
//! (Example 4, whose re-import through its near poles is off by more than 1e6 times the
//! tolerance). [`Reimport`] reports what was measured on the file written.

use crate::pose_source::MotionSource;
use anyhow::{Result, anyhow};
use g3motion_gltf::{ExportOptions, ExportStats, PoseSource, Sampling, TimelineSpan, Tolerance, Trajectory};
use g3motion_solver::motion::Pose;
use g3motion_solver::samples::PoseSamples;
use g3motion_solver::thinning::rotation_error;
use g3motion_solver::{Motion, Project};
use glam::{DQuat, DVec3};
use std::path::Path;
use std::process::ExitCode;

/// The test points of the re-import check, as fractions of a sample interval. The re-import
/// interpolates the samples, and its error between them is the spline's alternating mode (module
/// documentation), zero at the samples and largest near the middle of each interval: on Example
/// 3 the largest error over 200,001 times was within 0.2 % of the largest at these points
/// (9.503e-5 rad against 9.491e-5 on the file written; 4.849e-3 both on the sampler's samples).
pub const REIMPORT_FRACTIONS: [f64; 3] = [0.25, 0.5, 0.75];

/// An interval passes the re-import check when its errors are within this fraction of the
/// tolerance (the sampler's own margin for the error between its test points).
pub const REIMPORT_MARGIN: f64 = 0.95;

/// At most this many rounds of extra samples. Each round halves the intervals that fail.
pub const REIMPORT_ROUNDS: usize = 12;

/// The refinement gives up after this many rounds in a row that did not lower the largest
/// normalised error. Halving the failing intervals changes the spacing the spline's mode
/// travels through, so the largest error need not fall every round: on Example 3 it went 48.5,
/// 38.5, 5.4, 2.1, 1.75, 1.01, 1.10, 1.05 and then below the margin.
pub const REIMPORT_PATIENCE: usize = 3;

/// The refinement gives up when a round's sampling has more than this many times the sampler's
/// own samples (Example 3 needs 2.6 times). Where the samples cannot resolve what excites the
/// mode (Example 4's near poles, where the re-import through the sampler's samples is more than
/// 1e6 times the tolerance off), its error falls with the spacing everywhere, and meeting the
/// tolerance would take millions of samples.
pub const REIMPORT_BUDGET: f64 = 4.0;

/// How to sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rate {
    /// Fixed frames per second.
    Fps(f64),
    /// Adaptive, rotation tolerance in radians (positions: 1e-4 of the scene's size), met by
    /// glTF's interpolation and by `g3motion import`'s G^3 motion through every sample (module
    /// documentation).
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
    /// The re-import check of adaptive sampling (`None` at a fixed rate).
    pub reimport: Option<Reimport>,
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

/// What the re-import check (module documentation) measured on the file written: the G^3
/// motion through every sample against the exact motion at [`REIMPORT_FRACTIONS`] of every
/// sample interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Reimport {
    /// Largest rotation error, radians.
    pub rotation_rad: f64,
    /// Where (source time, seconds).
    pub rotation_time: f64,
    /// Largest position error of the cuboid's centre, metres.
    pub position: f64,
    /// Where (source time, seconds).
    pub position_time: f64,
    /// Sample intervals out of [`REIMPORT_MARGIN`] × the tolerance.
    pub failing: usize,
    /// The sampler's own sample count, before any extra samples (the file's is in
    /// [`ExportStats::sample_count`]).
    pub sampler_samples: usize,
    /// The rounds of extra samples: of the sampling written when the refinement converged, else
    /// 0 (the file has the sampler's own samples).
    pub rounds: usize,
    /// Whether every failing interval of the file is one that cannot be halved (the fps hint's
    /// spacing, `f32` times): the refinement met the tolerance wherever samples can go. When it
    /// gives up ([`REIMPORT_PATIENCE`], [`REIMPORT_BUDGET`], [`REIMPORT_ROUNDS`]), the file
    /// keeps the sampler's own samples and this is false.
    pub converged: bool,
    /// The largest normalised error `max(rotation / tol, position / tol)` of every sampling
    /// measured, the first the sampler's own.
    pub history: Vec<f64>,
}

impl Reimport {
    /// Whether every test point is within [`REIMPORT_MARGIN`] × the tolerance.
    pub fn within_tolerance(&self) -> bool {
        self.failing == 0
    }

    /// One line for the export's report; `stats` are the file's.
    pub fn line(&self, stats: &ExportStats) -> String {
        let mut out = format!(
            "g3motion import of the file (every sample a keyframe): max rotation error {:.2e} rad (t = {:.4} s), \
             max position error {:.2e} (t = {:.4} s; {:.2e} of the scene) at {} points per sample interval; \
             {} of the {} samples added for it in {} round(s)",
            self.rotation_rad,
            self.rotation_time,
            self.position,
            self.position_time,
            self.position / stats.scene_size,
            REIMPORT_FRACTIONS.len(),
            stats.sample_count.saturating_sub(self.sampler_samples),
            stats.sample_count,
            self.rounds,
        );
        if !self.converged {
            out.push_str(&format!(
                "; {} sample interval(s) out of the tolerance, and up to {REIMPORT_BUDGET} times the samples did not \
                 bring it within (largest error per round, in tolerances: {}): the file keeps the sampler's samples",
                self.failing,
                self.history.iter().map(|e| format!("{e:.3}")).collect::<Vec<_>>().join(", ")
            ));
        } else if !self.within_tolerance() {
            out.push_str(&format!(
                "; {} sample interval(s) stay out of the tolerance: the fps hint's spacing keeps samples from coming closer",
                self.failing
            ));
        }
        out
    }
}

/// The result of one re-import check.
struct Check {
    measured: Reimport,
    /// The largest normalised error.
    worst: f64,
    /// Source times of the midpoints of the failing intervals that can be halved.
    split: Vec<f64>,
}

/// The re-import check of `export` (module documentation) against `source` with the export's
/// absolute tolerance `tol`; `min_dt` is the fps hint's spacing, which a halved interval keeps.
///
/// # Errors
/// Samples the solver rejects (cannot happen for a file the exporter wrote: finite unit
/// rotations at increasing times), or keyframes it cannot interpolate.
fn check_reimport(export: &g3motion_gltf::Export, source: &MotionSource, tol: Tolerance, min_dt: f64) -> Result<Check> {
    let offset = export.stats().time_offset;
    let times: Vec<f64> = export.samples().to_vec();
    let poses = export
        .keys()
        .iter()
        .map(|k| {
            let [x, y, z, w] = k.rotation_xyzw.map(f64::from);
            Pose {
                rotation: DQuat::from_xyzw(x, y, z, w),
                translation: DVec3::from_array(k.translation.map(f64::from)),
            }
        })
        .collect();
    let samples = PoseSamples::new(times.clone(), poses).map_err(|e| anyhow!("re-import check: {e}"))?;
    let all: Vec<usize> = (0..samples.len()).collect();
    let motion =
        Motion::new(&samples.project(&Project::default(), &all)).map_err(|e| anyhow!("re-import check: {e}"))?;
    let at: Vec<f64> = times.windows(2).flat_map(|w| REIMPORT_FRACTIONS.map(|u| w[0] + u * (w[1] - w[0]))).collect();
    let mut played = vec![Pose::default(); at.len()];
    motion.poses_at_times(&at, &mut played);
    let mut m = Reimport {
        rotation_rad: 0.0,
        rotation_time: times[0] + offset,
        position: 0.0,
        position_time: times[0] + offset,
        failing: 0,
        sampler_samples: times.len(),
        rounds: 0,
        converged: false,
        history: Vec::new(),
    };
    let (mut worst, mut split) = (0.0f64, Vec::new());
    for (i, w) in times.windows(2).enumerate() {
        let mut interval = 0.0f64;
        for (k, t) in (i * REIMPORT_FRACTIONS.len()..(i + 1) * REIMPORT_FRACTIONS.len()).map(|k| (k, at[k] + offset)) {
            let exact = source.pose(t);
            let rot = rotation_error(exact.rotation, played[k].rotation);
            let pos = (exact.translation - played[k].translation).length();
            if rot > m.rotation_rad {
                (m.rotation_rad, m.rotation_time) = (rot, t);
            }
            if pos > m.position {
                (m.position, m.position_time) = (pos, t);
            }
            interval = interval.max(rot / tol.rotation_rad).max(pos / tol.position);
        }
        worst = worst.max(interval);
        if interval > REIMPORT_MARGIN {
            m.failing += 1;
            let mid = f64::from((w[0] + 0.5 * (w[1] - w[0])) as f32);
            if mid > w[0] && mid < w[1] && mid - w[0] >= min_dt && w[1] - mid >= min_dt {
                split.push(mid + offset);
            }
        }
    }
    Ok(Check { measured: m, worst, split })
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
    // Adaptive sampling: round r reports in [1 - 2^-r, 1 - 2^-(r+1)] (the first in [0, 1/2]),
    // the number of rounds not being known beforehand. A fixed rate has one round, in [0, 1].
    let rounds_scale = if matches!(sampling, Sampling::Adaptive { .. }) { 0.5 } else { 1.0 };
    let mut sample = |opts: &ExportOptions, round: usize| {
        let (lo, width) = (1.0 - 0.5f64.powi(round as i32), rounds_scale * 0.5f64.powi(round as i32));
        g3motion_gltf::export(&source, opts, &mut |f| progress(lo + width * f)).map_err(|e| anyhow!("{e}"))
    };
    let mut export = sample(&opts, 0)?;
    let mut reimport = None;
    if let Some(tol) = export.stats().tolerance {
        let min_dt = export.stats().min_spacing;
        let first = export.stats().sample_count;
        let own = check_reimport(&export, &source, tol, min_dt)?;
        let mut history = vec![own.worst];
        let (mut lowest, mut lowest_round) = (own.worst, 0);
        let (mut more, mut split) = (opts.clone(), own.split.clone());
        let mut refined = None;
        let mut round = 0;
        while round < REIMPORT_ROUNDS && round - lowest_round < REIMPORT_PATIENCE && !split.is_empty() {
            round += 1;
            more.extra_sample_times.append(&mut split);
            let next = sample(&more, round)?;
            if next.stats().sample_count as f64 > REIMPORT_BUDGET * first as f64 {
                break;
            }
            let check = check_reimport(&next, &source, tol, min_dt)?;
            history.push(check.worst);
            if check.worst < lowest {
                (lowest, lowest_round) = (check.worst, round);
            }
            split.clone_from(&check.split);
            if split.is_empty() {
                refined = Some((more.clone(), next, check));
            }
        }
        let converged = own.split.is_empty() || refined.is_some();
        let measured = match refined {
            Some((written, next, check)) => {
                (opts, export) = (written, next);
                check.measured
            }
            None => {
                round = 0;
                own.measured
            }
        };
        reimport = Some(Reimport { sampler_samples: first, rounds: round, history, converged, ..measured });
    }
    export.write(out).map_err(|e| anyhow!("{e}"))?;
    if let Some(exp) = expected {
        let doc = g3motion_gltf::expected_poses(&source, &export, &opts);
        std::fs::write(exp, serde_json::to_string_pretty(&doc)?)
            .map_err(|e| anyhow!("{}: cannot write: {e}", exp.display()))?;
    }
    Ok(Exported { stats: export.stats(), spans: export.timeline_spans().to_vec(), fps_hint, reimport })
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
    if let Some(r) = &done.reimport {
        eprintln!("{}", r.line(&done.stats));
    }
    for w in done.warnings() {
        eprintln!("{w}");
    }
    Ok(ExitCode::SUCCESS)
}
