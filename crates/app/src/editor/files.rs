//! Project files: reading, atomic saving, the recovery file and native file dialogs.
//!
//! * Saving writes a temporary file in the target's directory, flushes it to disk and renames it
//!   over the target, so a crash never leaves a half-written project.
//! * The recovery file (`recovery.json` in the data directory) holds the unsaved project; the
//!   next start offers to restore it. The data directory is `$G3MOTION_DATA_DIR`, else
//!   `$XDG_DATA_HOME/g3motion`, else `~/.local/share/g3motion`.
//! * Native dialogs (rfd, XDG desktop portal) run on a worker thread so they never block the
//!   UI. They need a D-Bus session; without one (CI, Xvfb) the editor asks for a path in its
//!   own dialog instead.

use super::document::Document;
use super::error::{ContentError, FileError};
use g3motion_solver::Project;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

/// Reads a project without solving it (the CLI's commands solve it themselves). The error is
/// one line: `FILE: line L, column C: PATH: message`.
///
/// # Errors
/// Unreadable file, or malformed JSON (line, column and field).
pub fn read_project(path: &Path) -> Result<Project, FileError> {
    let text = std::fs::read_to_string(path).map_err(FileError::io(path, "read"))?;
    Project::from_json(&text).map_err(|e| FileError::Content { path: path.to_path_buf(), error: e.into() })
}

/// Reads a project and solves it, once: the document is what the editor shows. The error is
/// one line.
///
/// # Errors
/// Unreadable file, malformed JSON (line, column and field), or data that cannot be
/// interpolated (keyframe and field).
pub fn load(path: &Path) -> Result<Document, FileError> {
    let text = std::fs::read_to_string(path).map_err(FileError::io(path, "read"))?;
    parse(&text).map_err(|error| FileError::Content { path: path.to_path_buf(), error })
}

/// Parses a project from JSON text and solves it.
///
/// # Errors
/// As [`load`], without the file name.
pub fn parse(text: &str) -> Result<Document, ContentError> {
    Ok(Document::new(Project::from_json(text)?)?)
}

/// Writes `project` to `path` atomically (temporary file in the same directory, then rename).
///
/// # Errors
/// When the project cannot be serialised or the file cannot be written.
pub fn save_atomic(path: &Path, project: &Project) -> Result<(), FileError> {
    let json = project.to_json().map_err(|error| FileError::Json { what: "project", error })?;
    write_atomic(path, json.as_bytes())
}

/// Writes bytes to `path` atomically.
///
/// # Errors
/// When the temporary file cannot be created, written or renamed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "project".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| -> Result<(), FileError> {
        let mut f = std::fs::File::create(&tmp).map_err(FileError::io(&tmp, "create"))?;
        f.write_all(bytes).map_err(FileError::io(&tmp, "write"))?;
        f.sync_all().map_err(FileError::io(&tmp, "flush"))?;
        drop(f);
        std::fs::rename(&tmp, path).map_err(FileError::io(path, "replace"))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The data directory (recovery file, preferences).
pub fn default_data_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("G3MOTION_DATA_DIR").filter(|d| !d.is_empty()) {
        return Some(PathBuf::from(d));
    }
    if let Some(d) = std::env::var_os("XDG_DATA_HOME").filter(|d| !d.is_empty()) {
        return Some(PathBuf::from(d).join("g3motion"));
    }
    std::env::var_os("HOME").filter(|d| !d.is_empty()).map(|h| PathBuf::from(h).join(".local/share/g3motion"))
}

/// What the recovery file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recovery {
    /// The file the project belongs to, if it had been saved.
    pub path: Option<PathBuf>,
    /// Seconds since the Unix epoch when it was written.
    pub written_at: u64,
    /// The project, as JSON (the project file format).
    pub project: String,
}

/// The recovery file in a data directory.
#[derive(Clone, Debug)]
pub struct RecoveryStore {
    /// The data directory, `None` when there is none (then nothing is written).
    pub dir: Option<PathBuf>,
}

impl RecoveryStore {
    /// The path of the recovery file.
    pub fn path(&self) -> Option<PathBuf> {
        self.dir.as_ref().map(|d| d.join("recovery.json"))
    }

    /// Writes the unsaved project.
    ///
    /// # Errors
    /// When the directory or file cannot be written.
    pub fn write(&self, project: &Project, path: Option<&Path>) -> Result<(), FileError> {
        let (Some(dir), Some(file)) = (&self.dir, self.path()) else { return Ok(()) };
        std::fs::create_dir_all(dir).map_err(FileError::io(dir, "create"))?;
        let written_at =
            std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
        let rec = Recovery {
            path: path.map(Path::to_path_buf),
            written_at,
            project: project.to_json().map_err(|error| FileError::Json { what: "project", error })?,
        };
        let json =
            serde_json::to_string_pretty(&rec).map_err(|error| FileError::Json { what: "recovery record", error })?;
        write_atomic(&file, json.as_bytes())
    }

    /// Reads the recovery file if there is a usable one (one that can be interpolated).
    pub fn read(&self) -> Option<(Recovery, Document)> {
        let text = std::fs::read_to_string(self.path()?).ok()?;
        let rec: Recovery = serde_json::from_str(&text).ok()?;
        let doc = parse(&rec.project).ok()?;
        Some((rec, doc))
    }

    /// Deletes the recovery file (after a save, a discard or a clean exit).
    pub fn clear(&self) {
        if let Some(p) = self.path() {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// Whether native dialogs can work here: the XDG portal needs a D-Bus session bus.
pub fn native_dialogs_available() -> bool {
    std::env::var_os("G3MOTION_NO_NATIVE_DIALOGS").is_none()
        && std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some_and(|a| !a.is_empty())
}

/// Which dialog a result belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DialogKind {
    /// Open a project.
    Open,
    /// Save the project under a new name.
    SaveAs,
    /// Pick a file to import (File > Import's "Browse…").
    Import,
}

/// A native dialog running on a worker thread.
#[derive(Debug)]
pub struct PendingDialog {
    /// What it is for.
    pub kind: DialogKind,
    rx: mpsc::Receiver<Option<PathBuf>>,
}

impl PendingDialog {
    /// Opens the dialog on a worker thread; `repaint` wakes the UI when it closes.
    pub fn spawn(kind: DialogKind, start_dir: Option<PathBuf>, repaint: egui::Context) -> Self {
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut d = if kind == DialogKind::Import {
                rfd::FileDialog::new().add_filter("glTF animation or CSV poses", &["glb", "gltf", "csv"])
            } else {
                rfd::FileDialog::new().add_filter("g3motion project", &["json"])
            };
            if let Some(dir) = start_dir {
                d = d.set_directory(dir);
            }
            let r = match kind {
                DialogKind::Open => d.set_title("Open project").pick_file(),
                DialogKind::SaveAs => d.set_title("Save project as").set_file_name("project.json").save_file(),
                DialogKind::Import => d.set_title("Import poses").pick_file(),
            };
            let _ = tx.send(r);
            repaint.request_repaint();
        });
        PendingDialog { kind, rx }
    }

    /// The result once the dialog closed: `Some(None)` when it was cancelled.
    pub fn poll(&self) -> Option<Option<PathBuf>> {
        match self.rx.try_recv() {
            Ok(r) => Some(r),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => Some(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_save_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        std::fs::write(&p, "old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn recovery_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let store = RecoveryStore { dir: Some(dir.path().join("sub")) };
        let p = parse(crate::editor::examples::EXAMPLES[1].json).unwrap().project;
        store.write(&p, None).unwrap();
        let (rec, q) = store.read().unwrap();
        assert_eq!(q.project, p);
        assert_eq!(rec.path, None);
        store.clear();
        assert!(store.read().is_none());
    }
}
