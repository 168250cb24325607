//! `g3motion import ANIM.glb|ANIM.gltf|POSES.csv -o project.json`: pose samples from a glTF
//! animation (one node's world motion, `g3motion_gltf::import`) or a CSV file
//! (`g3motion_solver::csv_poses`) made into a project, with a keyframe at every sample or thinned
//! to a tolerance (`g3motion_solver::thinning`). The editor's File > Import runs the same
//! [`import_file`] on a worker thread.
//!
//! Tolerances: `--tolerance RAD` bounds the rotation error at every sample; positions are held to
//! `RAD × scene size`, the scene size being the diagonal of the samples' bounding box (at least
//! the body's diagonal), so 1e-4 means 1e-4 rad and 1e-4 of the scene.
//!
//! Between the samples: the tolerance is measured at the samples, the only poses the file
//! states. The G^3 motion through unevenly spaced samples can stray further between them (the
//! spline estimator's alternating mode, `commands::export`'s module documentation: 4.8e-3 rad
//! on Example 3's 461 slerp samples with every one a keyframe). The file's own interpolation
//! cannot fill them in: slerp between samples turns at every sample, and those turns excite the
//! same mode (Example 3 with a slerp midpoint added in every interval: 2.5e-2 rad off). What
//! helps is more samples of the motion itself where the mode is large, so `g3motion export`
//! writes them (its re-import check).

use anyhow::{Context, Result, anyhow, bail};
use g3motion_gltf::{ImportOptions, import as gltf_import};
use g3motion_solver::motion::Pose;
use g3motion_solver::samples::PoseSamples;
use g3motion_solver::thinning::{self, Fit, Progress, Tolerance};
use g3motion_solver::{Project, csv_poses};
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// What to import and how.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportSettings {
    /// glTF only: the node (default: the one node the animation moves).
    pub node: Option<String>,
    /// glTF only: the animation (default: the first that moves the node).
    pub animation: Option<String>,
    /// Thin to this rotation tolerance, radians (positions: this × the scene size); `None`:
    /// every sample is a keyframe.
    pub tolerance: Option<f64>,
}

/// An import's result and what it measured.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The project (not yet written).
    pub project: Project,
    /// The keyframes chosen and their motion's errors at the samples.
    pub fit: Fit,
    /// The number of samples read.
    pub samples: usize,
    /// The scene size the position tolerance is relative to.
    pub scene_size: f64,
    /// The absolute tolerances, when thinned.
    pub tolerance: Option<Tolerance>,
    /// Where the samples came from, e.g. `node "Cube" of animation "Action"`.
    pub source: String,
    /// The channels read (glTF), one line each.
    pub channels: Vec<String>,
    /// Wall time of reading, solving and thinning.
    pub elapsed: Duration,
}

/// The file kinds read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Gltf,
    Csv,
}

fn kind(path: &Path) -> Result<Kind> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("glb" | "gltf") => Ok(Kind::Gltf),
        Some("csv" | "txt") => Ok(Kind::Csv),
        _ => bail!("{}: cannot tell the format: the file name must end in .glb, .gltf or .csv", path.display()),
    }
}

/// Reads the samples and the settings of the project to be (name, cuboid from the node's mesh).
fn read(path: &Path, settings: &ImportSettings) -> Result<(PoseSamples, Project, String, Vec<String>)> {
    let file = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    let mut base = Project { name: format!("Imported from {file}"), ..Project::default() };
    match kind(path)? {
        Kind::Csv => {
            if settings.node.is_some() || settings.animation.is_some() {
                bail!("{}: --node and --animation apply to glTF files only", path.display());
            }
            let samples = csv_poses::read(path)?;
            Ok((samples, base, "CSV rows".into(), Vec::new()))
        }
        Kind::Gltf => {
            let opts = ImportOptions { node: settings.node.clone(), animation: settings.animation.clone() };
            let a = gltf_import(path, &opts)?;
            if let Some((lo, hi)) = a.mesh_bounds {
                let half: [f64; 3] = std::array::from_fn(|c| 0.5 * (hi[c] - lo[c]));
                if half.iter().all(|h| *h > 0.0 && h.is_finite()) {
                    base.cuboid_half_extents = half;
                    base.cuboid_offset = std::array::from_fn(|c| 0.5 * (hi[c] + lo[c]));
                }
            }
            let poses = a.poses.iter().map(|p| Pose { rotation: p.rotation, translation: p.translation }).collect();
            let samples = PoseSamples::new(a.times.clone(), poses).map_err(|e| anyhow!("{}: {e}", path.display()))?;
            base.name = format!("{} (node \"{}\")", base.name, a.node);
            Ok((samples, base, format!("node \"{}\" of animation \"{}\"", a.node, a.animation), a.channels))
        }
    }
}

/// Reads `path` and makes the project: every sample a keyframe, or thinned to
/// `settings.tolerance`. `progress` gets the thinning's progress; returning `false` cancels.
///
/// # Errors
/// The file's problem (typed errors of the readers, naming file, node, channel and index or line
/// and column), a bad tolerance, or a cancelled thinning.
pub fn import_file(
    path: &Path,
    settings: &ImportSettings,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Imported> {
    let start = Instant::now();
    let (samples, base, source, channels) = read(path, settings)?;
    let body = 2.0 * glam::DVec3::from_array(base.cuboid_half_extents).length();
    let scene_size = samples.scene_size(body);
    let (fit, tolerance) = match settings.tolerance {
        None => (thinning::every_sample(&samples, &base)?, None),
        Some(rad) => {
            let tol = Tolerance { rotation_rad: rad, position: rad * scene_size };
            let fit = thinning::thin(&samples, &base, tol, progress).map_err(|e| anyhow!("{}: {e}", path.display()))?;
            (fit, Some(tol))
        }
    };
    Ok(Imported {
        project: fit.project.clone(),
        samples: samples.len(),
        fit,
        scene_size,
        tolerance,
        source,
        channels,
        elapsed: start.elapsed(),
    })
}

/// The report of an import: what was read, the keyframes kept, the errors measured.
pub fn report(path: &Path, im: &Imported) -> String {
    let mut out = format!("read {} samples ({}) from {}", im.samples, im.source, path.display());
    for c in &im.channels {
        out.push_str(&format!("\n  {c}"));
    }
    let kept = im.fit.keyframes.len();
    out.push_str(&match im.tolerance {
        Some(t) => format!(
            "\nkept {kept} of {} samples as keyframes (tolerance {:.1e} rad; positions {:.1e} = {:.1e} × scene size {:.3})",
            im.samples,
            t.rotation_rad,
            t.position,
            t.rotation_rad,
            im.scene_size
        ),
        None => format!("\nkept all {kept} samples as keyframes (scene size {:.3})", im.scene_size),
    });
    let e = &im.fit.errors;
    out.push_str(&format!(
        "\nmax rotation error {:.2e} rad (t = {:.4} s), max position error {:.2e} (t = {:.4} s; {:.2e} of the scene), \
         measured at every sample; {}; {} solve(s) in {:.2} s",
        e.rotation_rad,
        e.rotation_time,
        e.position,
        e.position_time,
        e.position / im.scene_size,
        if im.fit.all_admissible { "all segments admissible" } else { "SOME SEGMENTS ARE NOT ADMISSIBLE" },
        im.fit.solves,
        im.elapsed.as_secs_f64()
    ));
    if im.tolerance.is_some() && !im.fit.within_tolerance {
        out.push_str(
            "\nwarning: some samples are outside the tolerance (they lie between adjacent samples' keyframes)",
        );
    }
    out
}

/// Runs the subcommand: the project is written (atomically) only when the import succeeded.
/// Exit status 0; 2 when the project was written but some segment is not admissible or some
/// sample outside the tolerance; 1 on error (nothing written).
pub fn run(input: &Path, settings: &ImportSettings, output: &Path) -> Result<ExitCode> {
    let im = import_file(input, settings, &mut |_| true)?;
    crate::editor::files::save_atomic(output, &im.project)
        .with_context(|| format!("{}: cannot write the project", output.display()))?;
    eprintln!("{}\nwrote {}", report(input, &im), output.display());
    let clean = im.fit.all_admissible && (im.tolerance.is_none() || im.fit.within_tolerance);
    Ok(if clean { ExitCode::SUCCESS } else { ExitCode::from(2) })
}
