//! `g3motion`: the editor and command line of G^3 rational motions of degree eight.
//!
//! With no arguments the editor opens on a built-in example. Subcommands work without a
//! display; every one has `--help`.

mod commands;
mod load;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Design rigid-body motions whose points travel on G^3 rational splines of degree eight.
#[derive(Parser, Debug)]
#[command(name = "g3motion", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Solve a project and print the solution as JSON on stdout.
    ///
    /// Exit status: 0 when every segment is admissible, 2 when some is not (the JSON is still
    /// printed, failing segments carry their error), 1 when the project cannot be read.
    Solve {
        /// The project file (JSON).
        project: PathBuf,
    },
    /// Print a readable report per segment: admissible, or which condition of the paper fails.
    ///
    /// Exit status: 0 when every segment is admissible, 2 otherwise, 1 for unreadable input.
    Check {
        /// The project file (JSON).
        project: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => {
            eprintln!("the editor is not built yet; try `g3motion --help`");
            Ok(ExitCode::from(1))
        }
        Some(Command::Solve { project }) => commands::solve::run(&project),
        Some(Command::Check { project }) => commands::check::run(&project),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
