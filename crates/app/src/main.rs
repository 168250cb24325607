//! `g3motion`: the editor and command line of G^3 rational motions of degree eight.
//!
//! With no arguments the editor opens on a built-in example. Subcommands work without a
//! display; every one has `--help`.

use g3motion::{commands, editor};

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Design rigid-body motions whose points travel on G^3 rational splines of degree eight.
#[derive(Parser, Debug)]
#[command(name = "g3motion", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// With no subcommand: the project to open in the editor (default: a built-in example).
    project: Option<PathBuf>,
    /// With no subcommand: save a screenshot of the window to this PNG and quit.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Frames to draw before the screenshot.
    #[arg(long, default_value_t = 10)]
    frames: u32,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Solve a project and print the solution as JSON on stdout.
    ///
    /// Exit status: 0 when every segment is admissible, 2 when some is not (the JSON is still
    /// printed, failing segments carry their error), 1 when the project cannot be read.
    Solve {
        /// The project file (JSON).
        project: PathBuf,
    },
    /// Draw the scene (cuboid, keyframes, trajectories) to a PNG, with no window.
    Render {
        /// The project file (JSON).
        project: PathBuf,
        /// The PNG to write.
        #[arg(short, long)]
        output: PathBuf,
        /// Time in seconds of the moving cuboid (default: the middle of the motion).
        #[arg(long)]
        time: Option<f64>,
        /// Image size.
        #[arg(long, default_value = "1280x800", value_parser = commands::render::parse_size)]
        size: (u32, u32),
        /// Also draw the trajectories of the cuboid's corners.
        #[arg(long)]
        corners: bool,
    },
    /// Export the motion as a glTF animation (.glb or .gltf by the extension).
    ///
    /// Sampling is adaptive by default: samples are added until glTF's LINEAR interpolation
    /// (slerp, lerp) stays within the tolerance of the exact motion.
    Export {
        /// The project file (JSON).
        project: PathBuf,
        /// The .glb or .gltf to write.
        #[arg(short, long)]
        output: PathBuf,
        /// Sample at a fixed rate instead (frames per second).
        #[arg(long, conflicts_with = "tolerance")]
        fps: Option<f64>,
        /// Rotation tolerance of adaptive sampling, radians (positions: 1e-4 of the scene).
        #[arg(long, default_value_t = 1e-4)]
        tolerance: f64,
        /// Add the keyframe cuboids as static nodes.
        #[arg(long)]
        keyframes: bool,
        /// Add the cuboid centre's trajectory as a LINE_STRIP mesh.
        #[arg(long)]
        trajectories: bool,
        /// Also write the exact poses at check times (for the consumer tests).
        #[arg(long)]
        expected: Option<PathBuf>,
        /// The frame rate a Blender import will use: sample times stay at least 0.0125 frame
        /// apart at this rate (Blender merges keys 0.01 frame apart). 0 turns the spacing off.
        #[arg(long, default_value_t = g3motion_gltf::DEFAULT_FPS_HINT, value_parser = commands::export::parse_fps_hint)]
        fps_hint: f64,
    },
    /// Write the exact rational Bézier curves (degree 8) of body points' trajectories as JSON.
    ///
    /// The cuboid centre and the project's body points are always included.
    ExportCurves {
        /// The project file (JSON).
        project: PathBuf,
        /// The JSON to write.
        #[arg(short, long)]
        output: PathBuf,
        /// More body points, `x,y,z` in body coordinates (repeatable).
        #[arg(long = "point", value_parser = commands::curves::parse_point)]
        points: Vec<[f64; 3]>,
    },
    /// Import pose samples as a project: one node's motion from a glTF animation, or a CSV.
    ///
    /// glTF (.glb, .gltf): the node's world pose at every key time of its (and its parents')
    /// translation and rotation channels (LINEAR, STEP, CUBICSPLINE), in g3motion's z-up frame.
    /// CSV: a header naming `time, x, y, z, qw, qx, qy, qz` (any order; `t`, `q0`... accepted).
    /// Every sample becomes a keyframe, or with --tolerance the fewest found whose G^3 motion
    /// stays within it at every sample. The report (stderr) gives the keyframes kept and the
    /// largest errors measured. Nothing is written on error.
    ///
    /// Exit status: 0; 2 when written but some segment is not admissible or some sample is
    /// outside the tolerance; 1 on error.
    Import {
        /// The animation (.glb, .gltf) or the CSV file.
        input: PathBuf,
        /// The project file to write (JSON).
        #[arg(short, long)]
        output: PathBuf,
        /// glTF: the node to import (default: the one node the animation moves).
        #[arg(long)]
        node: Option<String>,
        /// glTF: the animation (default: the first that moves the node).
        #[arg(long)]
        animation: Option<String>,
        /// Thin the keyframes to this rotation tolerance, radians (positions: this × the scene
        /// size); default: a keyframe at every sample.
        #[arg(long)]
        tolerance: Option<f64>,
    },
    /// Print a readable report per segment: admissible, or which condition of the paper fails.
    ///
    /// Exit status: 0 when every segment is admissible, 2 otherwise, 1 for unreadable input.
    Check {
        /// The project file (JSON).
        project: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => {
            editor::run(editor::EditorArgs { project: cli.project, screenshot: cli.screenshot, frames: cli.frames })
                .map(|()| ExitCode::SUCCESS)
        }
        Some(Command::Solve { project }) => commands::solve::run(&project),
        Some(Command::Check { project }) => commands::check::run(&project),
        Some(Command::Render { project, output, time, size, corners }) => {
            commands::render::run(&project, &output, time, size, corners)
        }
        Some(Command::Export { project, output, fps, tolerance, keyframes, trajectories, expected, fps_hint }) => {
            let rate = fps.map_or(commands::export::Rate::Tolerance(tolerance), commands::export::Rate::Fps);
            let extras = commands::export::Extras { keyframes, trajectories };
            let timing = commands::export::Timing { rate, fps_hint: (fps_hint > 0.0).then_some(fps_hint) };
            commands::export::run(&project, &output, timing, extras, expected.as_deref())
        }
        Some(Command::Import { input, output, node, animation, tolerance }) => {
            let settings = commands::import::ImportSettings { node, animation, tolerance };
            commands::import::run(&input, &settings, &output)
        }
        Some(Command::ExportCurves { project, output, points }) => commands::curves::run(&project, &output, &points),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
