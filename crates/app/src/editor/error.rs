//! The editor's typed errors: [`FileError`] for reading and writing files, [`ContentError`] for
//! a project's text, [`EditorError`] for edits and the built-in examples, [`EditError`] for
//! structural keyframe edits and repairs.
//!
//! Each message is one line, names the file (if any) and ends with the cause, so it can be shown
//! as it is, once, where the user acted: the error dialog, the path dialog or the status bar.

use g3motion_solver::{InputError, ProjectError};
use std::path::PathBuf;

/// What is wrong with a project's text.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ContentError {
    /// Malformed JSON, or a field of the wrong type or value (line, column and field).
    #[error(transparent)]
    Syntax(#[from] ProjectError),
    /// Data that parses but cannot be interpolated (keyframe and field).
    #[error(transparent)]
    Input(#[from] InputError),
}

/// A file that cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The operating system refused (`action` is "read", "create", "write", "flush", "replace").
    #[error("{}: cannot {action}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What was being done.
        action: &'static str,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The file was read, but its project is unusable.
    #[error("{}: {error}", path.display())]
    Content {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        error: ContentError,
    },
    /// The data cannot be written as JSON.
    #[error("the {what} cannot be written as JSON: {error}")]
    Json {
        /// What was being written ("project", "recovery record", "preferences").
        what: &'static str,
        /// serde_json's error.
        error: serde_json::Error,
    },
}

impl FileError {
    /// An I/O error at `path`.
    pub fn io(path: impl Into<PathBuf>, action: &'static str) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |error| FileError::Io { path, action, error }
    }
}

/// An edit or a built-in project that the editor refuses.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditorError {
    /// The edited project cannot be interpolated.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The knot has no Fig. 1 region (e.g. on a planar or constant segment).
    #[error("no region at this knot")]
    NoRegion,
    /// There is no built-in example with this (1-based) number.
    #[error("no example {0}")]
    NoExample(usize),
    /// A built-in example cannot be used (a bug).
    #[error("built-in example {number}: {error}")]
    Example {
        /// Its 1-based number.
        number: usize,
        /// What is wrong with it.
        error: ContentError,
    },
}

/// A structural keyframe edit or a repair that cannot be done (the project is unchanged).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// Add at the playhead, with the playhead at no finite time.
    #[error("the playhead time is not finite")]
    NonFiniteTime,
    /// Add at the playhead, on a keyframe.
    #[error("keyframe {keyframe} is already at t = {time:.4} s: move the playhead first")]
    KeyframeAtPlayhead {
        /// The keyframe there.
        keyframe: usize,
        /// The playhead's time.
        time: f64,
    },
    /// Delete with two keyframes left.
    #[error("a motion needs at least two keyframes")]
    TooFewKeyframes,
    /// Move the first keyframe up.
    #[error("the first keyframe cannot move up")]
    FirstCannotMoveUp,
    /// Move the last keyframe down.
    #[error("the last keyframe cannot move down")]
    LastCannotMoveDown,
    /// Repair by unpinning, with nothing pinned at the segments' keyframes.
    #[error("segments {segments}: no pinned rotation data at keyframes {keyframes} to release")]
    NothingPinned {
        /// The segments, as listed ("2, 3").
        segments: String,
        /// Their keyframes, as listed.
        keyframes: String,
    },
    /// Repair by unpinning, still inadmissible with everything unpinned.
    #[error("segments {segments}: still inadmissible with U, U^[2] and U^[3] unpinned at keyframes {keyframes}")]
    StillInadmissible {
        /// The segments, as listed ("2, 3").
        segments: String,
        /// Their keyframes, as listed.
        keyframes: String,
    },
}
