//! `g3motion render PROJECT -o image.png`: the viewport's scene drawn with no window.

use crate::scene::{SceneOptions, StaticScene};
use anyhow::{Context, Result, anyhow};
use std::path::Path;
use std::process::ExitCode;

/// Parses `WxH`.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("`{s}` is not WIDTHxHEIGHT"))?;
    let w: u32 = w.trim().parse().map_err(|_| format!("width `{w}` is not a whole number"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("height `{h}` is not a whole number"))?;
    if !(1..=8192).contains(&w) || !(1..=8192).contains(&h) {
        return Err(format!("{w}x{h} is outside 1x1 ..= 8192x8192"));
    }
    Ok((w, h))
}

/// Runs the subcommand.
pub fn run(path: &Path, out: &Path, time: Option<f64>, size: (u32, u32), corners: bool) -> Result<ExitCode> {
    let (project, motion) = super::motion(path)?;
    let opts = SceneOptions { corner_trajectories: corners, ..SceneOptions::default() };
    let stat = StaticScene::new(&project, &motion, &opts);
    let (t0, t1) = motion.time_range();
    let t = time.unwrap_or(0.5 * (t0 + t1));
    if !t.is_finite() {
        return Err(anyhow!("--time {t} is not finite"));
    }
    let scene = stat.frame(&motion, t.clamp(t0, t1));
    let camera = stat.camera();
    let image = g3motion_render::render_to_image(&scene, &camera, size.0, size.1)
        .map_err(|e| anyhow!("{}: cannot render: {e}", path.display()))?;
    image.save(out).with_context(|| format!("{}: cannot write the image", out.display()))?;
    eprintln!("wrote {} ({}x{}, t = {t:.3} s)", out.display(), size.0, size.1);
    Ok(ExitCode::SUCCESS)
}
