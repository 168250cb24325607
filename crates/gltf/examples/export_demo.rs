//! Exports the synthetic [`DemoMotion`] and writes the exact poses a viewer should show.
//!
//! ```text
//! cargo run -p g3motion-gltf --example export_demo -- OUT.glb OUT.gltf EXPECTED.json [--fps N]
//! ```
//!
//! Both files hold the same asset (adaptive sampling at the default tolerances, or fixed-rate
//! sampling at N frames per second with `--fps`), with keyframe cuboids and the path as a line
//! strip. EXPECTED.json lists, for at least 20 times (an even grid, the keyframes, and midpoints
//! between samples), the exact pose in glTF conventions: the rotation as an `xyzw` quaternion and
//! the translation, both in the animated node's local frame (the editor's z-up frame, below the
//! root node's z-up → y-up rotation). `tests/gltf-consumers/three-check.mjs` compares three.js's
//! playback against it.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use g3motion_gltf::demo::DemoMotion;
use g3motion_gltf::{ExportOptions, Sampling, expected_poses, export};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("export_demo: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut sampling = Sampling::default();
    if let Some(i) = args.iter().position(|a| a == "--fps") {
        let fps = args.get(i + 1).and_then(|v| v.parse::<f64>().ok()).ok_or("--fps needs a number")?;
        sampling = Sampling::FixedRate { fps };
        args.drain(i..i + 2);
    }
    let [glb, gltf, expected] = <[String; 3]>::try_from(args)
        .map_err(|_| "usage: export_demo OUT.glb OUT.gltf EXPECTED.json [--fps N]".to_owned())?
        .map(PathBuf::from);

    let motion = DemoMotion::new();
    let opts = ExportOptions {
        sampling,
        name: "demo cuboid".to_owned(),
        keyframe_cuboids: true,
        trajectories: vec![DemoMotion::trajectory(400)],
        ..ExportOptions::default()
    };

    let started = Instant::now();
    let exported = export(&motion, &opts, &mut |_| true).map_err(|e| e.to_string())?;
    let elapsed = started.elapsed();
    exported.write(&glb).map_err(|e| e.to_string())?;
    exported.write(&gltf).map_err(|e| e.to_string())?;
    let stats = exported.stats();
    println!(
        "{:?}: {} samples in {:.1} ms ({} pose evaluations); max error {:.3e} rad at t = {:.4} s, {:.3e} m at t = {:.4} s \
         (scene size {:.4} m); converged: {}",
        opts.sampling,
        stats.sample_count,
        elapsed.as_secs_f64() * 1e3,
        stats.pose_evaluations,
        stats.max_rotation_error_rad,
        stats.max_rotation_error_time,
        stats.max_position_error,
        stats.max_position_error_time,
        stats.scene_size,
        stats.converged
    );
    // For comparison: the same motion at 30 frames per second.
    let fixed = ExportOptions { sampling: Sampling::FixedRate { fps: 30.0 }, ..opts.clone() };
    let fixed_stats = export(&motion, &fixed, &mut |_| true).map_err(|e| e.to_string())?.stats();
    println!(
        "for comparison, 30 fps: {} samples; max error {:.3e} rad, {:.3e} m",
        fixed_stats.sample_count, fixed_stats.max_rotation_error_rad, fixed_stats.max_position_error
    );

    // Times to check: an even grid, the keyframes, and midpoints between consecutive samples.
    let doc = expected_poses(&motion, &exported, &opts);
    let checks = doc["poses"].as_array().map_or(0, Vec::len);
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    std::fs::write(&expected, text).map_err(|e| format!("cannot write {}: {e}", expected.display()))?;
    println!("wrote {}, {} and {} ({checks} check times)", glb.display(), gltf.display(), expected.display());
    Ok(())
}
