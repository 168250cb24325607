//! The editor (eframe with its wgpu backend): keyframe list, inspector, viewport with gizmo,
//! playback, the Fig. 1 panel, plots along the motion, undo, files.
//!
//! Modules, by what they hold:
//! * [`app`]: the editor's state and frame, with its submodules: [`app::actions`] (the one table
//!   of commands and shortcuts), [`app::dialogs`], the panels, [`app::persistence`] (open, save,
//!   autosave, preferences) and the screenshot mode;
//! * [`document`]: the project with its solved motion, statuses, regions and static scene;
//! * [`playback`]: the playhead and the transport bar;
//! * [`viewport`]: the offscreen renderer's texture and the camera controls;
//! * [`gizmo`]: the move/rotate gizmo;
//! * [`keyframes`]: the keyframe list and structural edits;
//! * [`inspector`]: the selected keyframe's data, the settings, the segments;
//! * [`regions_plot`]: the Fig. 1 panel (Theorem 2 regions);
//! * [`motion_plots`]: angular speed, curvature and torsion along the motion;
//! * [`history`]: undo/redo; [`files`]: reading, atomic saving, recovery, dialogs;
//! * [`error`]: the typed errors of files, projects, edits and keyframe edits;
//! * [`export`]: File > Export (glTF); [`import`]: File > Import (glTF animations, CSV poses);
//! * [`fields`]: validated numeric input; [`orientation`]: quaternion, axis–angle, Euler;
//! * [`examples`]: the paper's examples and the planar turntable and door and slide, embedded;
//! * [`theme`]: the colours of statuses and the editor's style.

pub mod app;
pub mod document;
pub mod error;
pub mod examples;
pub mod export;
pub mod fields;
pub mod files;
pub mod gizmo;
pub mod history;
pub mod import;
pub mod inspector;
pub mod keyframes;
pub mod motion_plots;
pub mod orientation;
pub mod playback;
pub mod regions_plot;
pub mod theme;
pub mod viewport;

pub use app::{EditorApp, EditorConfig};

use anyhow::{Result, anyhow};
use std::path::PathBuf;

/// How the editor is started.
#[derive(Clone, Debug, Default)]
pub struct EditorArgs {
    /// A project to open; `None` opens the built-in example.
    pub project: Option<PathBuf>,
    /// Write a screenshot of the window to this PNG after `frames` frames, then quit.
    pub screenshot: Option<PathBuf>,
    /// Frames to draw before the screenshot.
    pub frames: u32,
}

/// Opens the editor.
///
/// # Errors
/// When no window can be opened, or the screenshot could not be written.
pub fn run(args: EditorArgs) -> Result<()> {
    let screenshot = args.screenshot.clone();
    if let Some(p) = &screenshot {
        let _ = std::fs::remove_file(p);
    }
    let config = EditorConfig {
        project: args.project,
        data_dir: files::default_data_dir(),
        offer_recovery: screenshot.is_none(),
        native_dialogs: files::native_dialogs_available(),
        autoplay: std::env::var_os("G3MOTION_AUTOPLAY").is_some(),
        screenshot: args.screenshot,
        frames: args.frames,
        ..EditorConfig::default()
    };
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_title("g3motion")
            .with_app_id("g3motion")
            .with_inner_size([1560.0, 960.0])
            .with_min_inner_size([900.0, 600.0])
            .with_drag_and_drop(true),
        ..eframe::NativeOptions::default()
    };
    eframe::run_native(
        "g3motion",
        options,
        Box::new(move |cc| {
            let app =
                EditorApp::new(cc, config).map_err(|e| -> Box<dyn std::error::Error + Send + Sync> { e.into() })?;
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow!("cannot open the editor window: {e}"))?;
    if let Some(p) = screenshot
        && !p.exists()
    {
        return Err(anyhow!("{}: the screenshot was not written", p.display()));
    }
    Ok(())
}
