//! The editor (eframe with its wgpu backend).

use anyhow::Result;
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
/// When no window can be opened.
pub fn run(args: EditorArgs) -> Result<()> {
    let _ = args;
    anyhow::bail!("the editor is not built yet")
}
