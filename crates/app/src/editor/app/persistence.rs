//! What the editor keeps on disk and how it gets there: opening and saving projects (with the
//! unsaved-changes guard, the path dialogs and dropped files), the recovery file written by the
//! autosave, and the preferences kept between sessions. The file formats and atomic writes are
//! in [`crate::editor::files`].

use super::dialogs::{Dialog, PendingAction};
use super::{EditorApp, example_document, new_project};
use crate::editor::document::Document;
use crate::editor::error::FileError;
use crate::editor::examples::EXAMPLES;
use crate::editor::files::{self, DialogKind, PendingDialog};
use crate::editor::gizmo::GizmoMode;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Preferences kept between sessions (`prefs.json` in the data directory).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Prefs {
    /// Playback speed.
    pub speed: Option<f64>,
    /// Looping.
    pub looping: Option<bool>,
    /// Gizmo mode.
    pub gizmo: GizmoMode,
    /// Corner trajectories shown.
    pub corner_trajectories: bool,
}

impl Prefs {
    /// The preferences in the data directory `dir`; the defaults if there are none.
    pub fn load(dir: Option<&Path>) -> Self {
        dir.and_then(|d| std::fs::read_to_string(d.join("prefs.json")).ok())
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default()
    }
}

impl EditorApp {
    /// Makes `doc` the open document (from `path`, if it has a file), with a fresh history.
    pub(super) fn load_document(&mut self, mut doc: Document, path: Option<PathBuf>) {
        // Revisions keep increasing across documents: the viewport's texture and the motion
        // plots are cached by revision, and a new document's own count would repeat the old one's.
        doc.revision += self.doc.revision + 1;
        self.saved = doc.project.clone();
        self.doc = doc;
        self.path = path;
        self.history.clear();
        self.buffers.clear();
        self.selected = 0;
        self.doc.set_selected(0);
        self.playback.time = self.doc.motion.time_range().0;
        self.playback.playing = false;
        self.reframe = true;
        self.recovery.clear();
        self.recovery_written = None;
        self.changed_at = None;
    }

    /// Shows a file error, once, in the error dialog (`what`: "open" or "save").
    pub(super) fn report_file_error(&mut self, what: &str, e: &FileError) {
        self.dialog = Some(Dialog::Error(format!("Cannot {what} the project.\n\n{e}")));
    }

    /// Opens a project file without reporting a failure (the caller shows it).
    pub(super) fn try_open(&mut self, path: &Path) -> Result<(), FileError> {
        let doc = files::load(path)?;
        self.load_document(doc, Some(path.to_path_buf()));
        self.info(format!("opened {}", path.display()));
        Ok(())
    }

    /// Saves to `path` without reporting a failure (the caller shows it).
    pub(super) fn try_save(&mut self, path: &Path) -> Result<(), FileError> {
        files::save_atomic(path, &self.doc.project)?;
        self.saved = self.doc.project.clone();
        self.path = Some(path.to_path_buf());
        self.recovery.clear();
        self.recovery_written = None;
        self.info(format!("saved {}", path.display()));
        Ok(())
    }

    /// Opens a project file, replacing the open project (no unsaved-changes guard). A file that
    /// cannot be read leaves the open project untouched.
    ///
    /// # Errors
    /// The file's problem in one line; it is shown in the error dialog.
    pub fn open_path(&mut self, path: &Path) -> Result<(), FileError> {
        self.try_open(path).inspect_err(|e| self.report_file_error("open", e))
    }

    /// Saves to `path` (atomically) and makes it the project's file.
    ///
    /// # Errors
    /// When the file cannot be written; the error is shown in the error dialog.
    pub fn save_to(&mut self, path: &Path) -> Result<(), FileError> {
        self.try_save(path).inspect_err(|e| self.report_file_error("save", e))
    }

    /// Saves to `path`, then runs `then` if the save succeeded; a failure is shown in the error
    /// dialog.
    fn save_then(&mut self, path: &Path, then: Option<PendingAction>, ctx: Option<&egui::Context>) {
        match self.try_save(path) {
            Ok(()) => {
                if let Some(a) = then {
                    self.run_action(a, ctx);
                }
            }
            Err(e) => self.report_file_error("save", &e),
        }
    }

    /// Opens example `k` (0-based).
    pub fn load_example(&mut self, k: usize) {
        match example_document(k) {
            Ok(doc) => {
                self.load_document(doc, None);
                self.info(format!("opened {}", EXAMPLES[k].title));
            }
            Err(e) => self.error(e.to_string()),
        }
    }

    /// Runs `action`, first asking about unsaved changes if there are any.
    pub fn request(&mut self, action: PendingAction) {
        if self.is_dirty() {
            self.dialog = Some(Dialog::Unsaved(action));
        } else {
            self.run_action(action, None);
        }
    }

    pub(super) fn run_action(&mut self, action: PendingAction, ctx: Option<&egui::Context>) {
        match action {
            PendingAction::New => match Document::new(new_project()) {
                Ok(doc) => {
                    self.load_document(doc, None);
                    self.info("new project");
                }
                Err(e) => self.error(e.to_string()),
            },
            PendingAction::Open(p) => {
                if let Err(e) = self.try_open(&p) {
                    self.report_file_error("open", &e);
                }
            }
            PendingAction::OpenDialog => self.ask_path(DialogKind::Open, None, ctx),
            PendingAction::Example(k) => self.load_example(k),
            PendingAction::Imported(project) => {
                let n = project.keyframes.len();
                match Document::new(*project) {
                    Ok(doc) => {
                        self.load_document(doc, None);
                        // Not saved anywhere yet: closing asks, and the recovery file keeps it.
                        self.saved = new_project();
                        self.changed();
                        self.info(format!("imported {n} keyframes (unsaved)"));
                    }
                    Err(e) => self.error(format!("cannot import: {e}")),
                }
            }
            PendingAction::Close => {
                self.allow_close = true;
                self.recovery.clear();
                if let Some(ctx) = ctx {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
        }
    }

    pub(super) fn ask_path(&mut self, kind: DialogKind, then: Option<PendingAction>, ctx: Option<&egui::Context>) {
        let start_dir = self.path.as_ref().and_then(|p| p.parent().map(Path::to_path_buf));
        if self.native_dialogs
            && let Some(ctx) = ctx
        {
            self.native_pending = Some((PendingDialog::spawn(kind, start_dir, ctx.clone()), then));
            return;
        }
        if kind == DialogKind::Import {
            // Without a native dialog the import window's own File field is the path dialog.
            return;
        }
        let text = match (&self.path, kind) {
            (Some(p), _) => p.display().to_string(),
            (None, DialogKind::SaveAs) => std::env::current_dir()
                .map(|d| d.join("project.json").display().to_string())
                .unwrap_or_else(|_| "project.json".into()),
            (None, DialogKind::Open | DialogKind::Import) => {
                std::env::current_dir().map(|d| format!("{}/", d.display())).unwrap_or_default()
            }
        };
        self.dialog = Some(Dialog::Path { kind, text, error: None, then });
    }

    pub(super) fn save(&mut self, then: Option<PendingAction>, ctx: Option<&egui::Context>) {
        match self.path.clone() {
            Some(p) => self.save_then(&p, then, ctx),
            None => self.ask_path(DialogKind::SaveAs, then, ctx),
        }
    }

    pub(super) fn poll_native(&mut self, ctx: &egui::Context) {
        let Some((pending, _)) = &self.native_pending else { return };
        let Some(result) = pending.poll() else {
            ctx.request_repaint_after(Duration::from_millis(100));
            return;
        };
        let kind = pending.kind;
        let then = self.native_pending.take().and_then(|(_, t)| t);
        if let Some(path) = result {
            match kind {
                DialogKind::Open => {
                    if let Err(e) = self.try_open(&path) {
                        self.report_file_error("open", &e);
                    }
                }
                DialogKind::SaveAs => self.save_then(&path, then, Some(ctx)),
                DialogKind::Import => self.import.path = path.display().to_string(),
            }
        }
    }

    pub(super) fn autosave(&mut self) {
        if !self.is_dirty() {
            if self.recovery_written.is_some() {
                self.recovery.clear();
                self.recovery_written = None;
            }
            return;
        }
        let due = self.changed_at.is_none_or(|t| t.elapsed() >= self.autosave_delay);
        if due && self.recovery_written.as_ref() != Some(&self.doc.project) && !self.history.in_progress() {
            match self.recovery.write(&self.doc.project, self.path.as_deref()) {
                Ok(()) => self.recovery_written = Some(self.doc.project.clone()),
                Err(e) => {
                    self.error(format!("autosave failed: {e}"));
                    self.recovery_written = Some(self.doc.project.clone());
                }
            }
        }
    }

    /// Writes the recovery file now if there are unsaved changes (as the autosave would).
    pub fn autosave_now(&mut self) {
        self.changed_at = None;
        self.autosave();
    }

    /// Writes the preferences to the data directory (nothing without one).
    ///
    /// # Errors
    /// When the directory or the file cannot be written.
    pub(super) fn save_prefs(&self) -> Result<(), FileError> {
        let Some(dir) = &self.data_dir else { return Ok(()) };
        let prefs = Prefs {
            speed: Some(self.playback.speed),
            looping: Some(self.playback.looping),
            gizmo: self.gizmo.mode,
            corner_trajectories: self.doc.scene_options.corner_trajectories,
        };
        let json =
            serde_json::to_string_pretty(&prefs).map_err(|error| FileError::Json { what: "preferences", error })?;
        std::fs::create_dir_all(dir).map_err(FileError::io(dir, "create"))?;
        files::write_atomic(&dir.join("prefs.json"), json.as_bytes())
    }

    pub(super) fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        if let Some(p) = dropped.into_iter().next() {
            self.request(PendingAction::Open(p));
        }
    }

    pub(super) fn close_request(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close && self.is_dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.dialog = Some(Dialog::Unsaved(PendingAction::Close));
        }
    }
}
