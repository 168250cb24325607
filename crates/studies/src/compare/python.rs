//! The Python side: a virtual environment made by the harness (`python3 -m venv`, then `pip
//! install -r tests/bench-compare/requirements.txt`, skipped when the requirements have not
//! changed since the last install) and the run of `tests/bench-compare/scipy_bench.py`.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The directory of the Python side in the repository.
pub fn bench_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bench-compare")
}

/// Creates (or reuses) the virtual environment at `venv` and returns its interpreter.
///
/// # Errors
/// When `python3` (or `$PYTHON`) cannot make a venv or pip cannot install the requirements.
pub fn ensure_venv(venv: &Path) -> Result<PathBuf> {
    let req_path = bench_dir().join("requirements.txt");
    let req = std::fs::read_to_string(&req_path).with_context(|| format!("reading {}", req_path.display()))?;
    let python = venv.join("bin/python");
    let stamp = venv.join(".g3motion-requirements");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|s| s == req) {
        return Ok(python);
    }
    let base = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    eprintln!("creating the Python environment {} ({base} -m venv)", venv.display());
    let st = Command::new(&base).args(["-m", "venv"]).arg(venv).status().with_context(|| format!("running {base}"))?;
    if !st.success() {
        bail!("{base} -m venv {} failed", venv.display());
    }
    eprintln!("installing {}", req_path.display());
    let st = Command::new(&python)
        .args(["-m", "pip", "install", "--disable-pip-version-check", "-q", "-r"])
        .arg(&req_path)
        .stdout(Stdio::inherit())
        .status()
        .context("running pip")?;
    if !st.success() {
        bail!("pip install -r {} failed", req_path.display());
    }
    std::fs::write(&stamp, req)?;
    Ok(python)
}

/// Runs the benchmark script on `manifest` and returns its JSON output.
///
/// Python and its libraries run on one thread (`OPENBLAS_NUM_THREADS=1`, `OMP_NUM_THREADS=1`),
/// as g3motion does.
///
/// # Errors
/// When the script fails or prints something that is not JSON.
pub fn run(python: &Path, manifest: &Path) -> Result<serde_json::Value> {
    let script = bench_dir().join("scipy_bench.py");
    let out = Command::new(python)
        .arg(&script)
        .arg(manifest)
        .env("OPENBLAS_NUM_THREADS", "1")
        .env("OMP_NUM_THREADS", "1")
        .stderr(Stdio::inherit())
        .output()
        .with_context(|| format!("running {}", script.display()))?;
    if !out.status.success() {
        bail!("{} {} failed ({})", script.display(), manifest.display(), out.status);
    }
    serde_json::from_slice(&out.stdout).context("parsing the script's JSON")
}
