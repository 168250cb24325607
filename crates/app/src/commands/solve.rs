//! `g3motion solve PROJECT`: the solution as JSON on stdout.

use anyhow::Result;
use g3motion_solver::Solution;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// Runs the subcommand.
pub fn run(path: &Path) -> Result<ExitCode> {
    let (project, motion) = super::motion(path)?;
    let solution = Solution::new(&motion, project.gamma);
    let text = g3motion_solver::json::to_string(&solution)?;
    std::io::stdout().lock().write_all(text.as_bytes())?;
    Ok(if solution.all_admissible { ExitCode::SUCCESS } else { ExitCode::from(2) })
}
