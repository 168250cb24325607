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

/// scipy's `RotationSpline` and `Slerp` through given keyframes, evaluated at given times.
pub struct ScipyAt {
    /// `RotationSpline` at the evaluation times, unit quaternions scalar first.
    pub rotation_spline: Vec<glam::DVec4>,
    /// `Slerp` at the evaluation times, likewise.
    pub slerp: Vec<glam::DVec4>,
}

/// The versions of Python, numpy and scipy that a run of the script reported.
pub struct Versions {
    /// Python's.
    pub python: String,
    /// numpy's.
    pub numpy: String,
    /// scipy's.
    pub scipy: String,
}

/// Keyframes for [`interpolate`] and the times to evaluate at.
pub struct Keyed {
    /// A name for the files, unique in the run.
    pub name: String,
    /// Keyframe times, increasing.
    pub times: Vec<f64>,
    /// Unit quaternions, scalar first.
    pub q: Vec<glam::DVec4>,
    /// The evaluation times.
    pub at: Vec<f64>,
}

/// Evaluates scipy's `RotationSpline` and `Slerp` through each case's keyframes (times and unit
/// quaternions, scalar first) at the case's evaluation times, in one run of the script; the files
/// go to `dir`. Only times and orientations reach scipy: the derivative columns of the keyframe
/// array are written as zeros (the script does not read them).
///
/// # Errors
/// When a file cannot be written or read, or the script fails.
pub fn interpolate(python: &Path, dir: &Path, cases: &[Keyed]) -> Result<(Vec<ScipyAt>, Versions)> {
    use super::npy;
    use anyhow::anyhow;
    std::fs::create_dir_all(dir)?;
    let mut manifest = Vec::new();
    for Keyed { name, times, q, at } in cases {
        let mut v = Vec::with_capacity(12 * times.len());
        for (t, q) in times.iter().zip(q) {
            v.extend_from_slice(&[*t, q.y, q.z, q.w, q.x, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        }
        npy::write_f64(&dir.join(format!("{name}.npy")), &[times.len(), 12], &v)?;
        npy::write_f64(&dir.join(format!("{name}-acc.npy")), &[at.len()], at)?;
        manifest.push(serde_json::json!({
            "name": name,
            "keyframes": format!("{name}.npy"),
            "accuracy_times": format!("{name}-acc.npy"),
            "accuracy_out": {
                "rotation_spline": format!("{name}-acc-rs.npy"),
                "slerp": format!("{name}-acc-slerp.npy"),
            },
        }));
    }
    let path = dir.join("manifest.json");
    std::fs::write(&path, serde_json::to_vec_pretty(&serde_json::json!({ "cases": manifest }))?)?;
    let out = run(python, &path)?;
    let text = |k: &str| out[k].as_str().unwrap_or("unknown").to_string();
    let versions = Versions { python: text("python"), numpy: text("numpy"), scipy: text("scipy") };
    let read = |f: String, m: usize| -> Result<Vec<glam::DVec4>> {
        let q = read_quaternions(&dir.join(&f))?;
        if q.len() != m {
            return Err(anyhow!("{f}: {} quaternions, expected {m}", q.len()));
        }
        Ok(q)
    };
    let results = cases
        .iter()
        .map(|Keyed { name, at, .. }| {
            Ok(ScipyAt {
                rotation_spline: read(format!("{name}-acc-rs.npy"), at.len())?,
                slerp: read(format!("{name}-acc-slerp.npy"), at.len())?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((results, versions))
}

/// The quaternions of a `.npy` array of shape `[m, 4]` that the script wrote (scalar first).
///
/// # Errors
/// When the file cannot be read or has another shape.
pub fn read_quaternions(path: &Path) -> Result<Vec<glam::DVec4>> {
    let (shape, v) = super::npy::read_f64(path)?;
    if shape.len() != 2 || shape[1] != 4 {
        bail!("{}: shape {shape:?}, expected [m, 4]", path.display());
    }
    Ok(v.chunks_exact(4).map(|c| glam::DVec4::new(c[0], c[1], c[2], c[3])).collect())
}
