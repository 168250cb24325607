//! The command line the study programs share: `[OUT_DIR] [--venv DIR] [FLAG ...] [-h | --help]`,
//! where each program names its own flags.

use anyhow::{Result, anyhow, bail};
use std::path::{Path, PathBuf};

/// A parsed command line.
pub struct Args {
    /// The output directory, if given.
    pub out: Option<PathBuf>,
    /// The Python environment: `--venv DIR`, or [`default_venv`].
    pub venv: PathBuf,
    flags: Vec<&'static str>,
}

impl Args {
    /// Parses the program's arguments; `flags` are the options without a value it takes. `-h` or
    /// `--help` prints `usage: {usage}` and exits.
    ///
    /// # Errors
    /// On an unknown option or `--venv` without a directory.
    pub fn parse(usage: &str, flags: &[&'static str]) -> Result<Self> {
        Self::parse_from(std::env::args().skip(1), usage, flags)
    }

    /// [`Args::parse`] of the given arguments (the program's name left out).
    ///
    /// # Errors
    /// As [`Args::parse`].
    pub fn parse_from(args: impl IntoIterator<Item = String>, usage: &str, flags: &[&'static str]) -> Result<Self> {
        let mut out = None;
        let mut venv = None;
        let mut given = Vec::new();
        let mut args = args.into_iter();
        while let Some(a) = args.next() {
            match a.as_str() {
                "--venv" => venv = Some(PathBuf::from(args.next().ok_or_else(|| anyhow!("--venv needs a directory"))?)),
                "-h" | "--help" => {
                    println!("usage: {usage}");
                    std::process::exit(0);
                }
                s if s.starts_with('-') => match flags.iter().find(|f| **f == s) {
                    Some(f) => given.push(*f),
                    None => bail!("unknown option {s}"),
                },
                s => out = Some(PathBuf::from(s)),
            }
        }
        Ok(Args { out, venv: venv.unwrap_or_else(default_venv), flags: given })
    }

    /// Whether `flag` was given.
    pub fn flag(&self, flag: &str) -> bool {
        self.flags.contains(&flag)
    }
}

/// The workspace's root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `$CARGO_TARGET_DIR/bench-venv`, or `target/bench-venv` in the workspace.
pub fn default_venv() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| workspace().join("target"));
    target.join("bench-venv")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_flags_venv_and_the_directory() {
        let v = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        let a = Args::parse_from(v(&["out", "--quick", "--venv", "/v"]), "", &["--quick", "--keep"]).unwrap();
        assert_eq!(a.out, Some(PathBuf::from("out")));
        assert_eq!(a.venv, PathBuf::from("/v"));
        assert!(a.flag("--quick") && !a.flag("--keep"));
        assert!(Args::parse_from(v(&["--nope"]), "", &["--quick"]).is_err());
        assert!(Args::parse_from(v(&["--venv"]), "", &[]).is_err());
    }
}
