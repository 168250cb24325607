//! Reading project files, with errors that name the file, the position and the field.

use anyhow::{Context, Result, anyhow};
use g3motion_solver::Project;
use std::path::Path;

/// Reads and parses a project; the error is one line: `FILE: line L, column C: PATH: message`.
pub fn project(path: &Path) -> Result<Project> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    Project::from_json(&text).map_err(|e| anyhow!("{}: {e}", path.display()))
}
