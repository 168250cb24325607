//! The screenshot mode (`g3motion edit --screenshot`): draws a number of frames, saves the window
//! to a PNG, prints the editor's CPU time per frame and quits.

use super::{EditorApp, FrameTimes};
use anyhow::anyhow;
use std::path::PathBuf;

/// Screenshot mode's job: where to save, after how many frames.
pub(super) struct ScreenshotJob {
    pub(super) path: PathBuf,
    pub(super) frames_left: u32,
    pub(super) requested: bool,
    pub(super) image: std::sync::Arc<std::sync::Mutex<Option<std::sync::Arc<egui::ColorImage>>>>,
}

impl EditorApp {
    /// Screenshot mode: after the job's frames, saves the window to the PNG and closes.
    pub(super) fn screenshot_step(&mut self, ctx: &egui::Context) {
        let Some(job) = &mut self.screenshot else { return };
        let image = job.image.lock().ok().and_then(|mut g| g.take());
        if let Some(image) = image {
            let [w, h] = image.size;
            let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
            let result = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
                .ok_or_else(|| anyhow!("the screenshot has the wrong size"))
                .and_then(|img| img.save(&job.path).map_err(|e| anyhow!("{}: {e}", job.path.display())));
            match result {
                Ok(()) => eprintln!(
                    "wrote {} ({w}x{h}); editor CPU {:.2} ms/frame (mean over {} frames), render call {:.2} ms",
                    job.path.display(),
                    FrameTimes::mean_ms(&self.frame_times.ui),
                    self.frame_times.ui.len(),
                    FrameTimes::mean_ms(&self.frame_times.render),
                ),
                Err(e) => eprintln!("error: {e:#}"),
            }
            self.screenshot = None;
            self.allow_close = true;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            return;
        }
        if !job.requested {
            if job.frames_left == 0 {
                let slot = job.image.clone();
                let repaint = ctx.clone();
                ctx.request_screenshot(move |image| {
                    if let Ok(mut g) = slot.lock() {
                        *g = Some(image);
                    }
                    repaint.request_repaint();
                });
                job.requested = true;
            } else {
                job.frames_left -= 1;
            }
        }
        ctx.request_repaint();
    }
}
