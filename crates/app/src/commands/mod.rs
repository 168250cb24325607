//! The subcommands.

pub mod check;
pub mod curves;
pub mod export;
pub mod import;
pub mod render;
pub mod solve;

use anyhow::{Result, anyhow};
use g3motion_solver::{Motion, Project};
use std::path::Path;

/// Builds the motion of a project read from `path`; input errors name the file.
pub fn motion(path: &Path) -> Result<(Project, Motion)> {
    let project = crate::editor::files::read_project(path)?;
    let motion = Motion::new(&project).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    Ok((project, motion))
}
