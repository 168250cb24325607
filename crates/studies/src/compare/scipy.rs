//! The timed cases of `tests/bench-compare/scipy_bench.py`: the manifest entries the harness
//! writes ([`Case`]) and the timings and versions the script reports ([`ScipyOut`]).

use super::data::Data;
use super::results::InterpTimings;
use super::timing::Timing;
use super::{npy, python};
use anyhow::{Context, Result, anyhow};
use glam::DVec4;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What one run of the script reports.
#[derive(Debug, Deserialize, Serialize)]
pub struct ScipyOut {
    /// Python's version.
    pub python: String,
    /// numpy's version.
    pub numpy: String,
    /// scipy's version.
    pub scipy: String,
    /// The environment the script saw.
    pub env: serde_json::Value,
    /// One entry per case of the manifest.
    pub cases: Vec<ScipyCase>,
}

/// The timings of one case.
#[derive(Debug, Deserialize, Serialize)]
pub struct ScipyCase {
    /// The case's name.
    pub name: String,
    /// Its keyframe count.
    pub keyframes: usize,
    /// `Rotation.from_quat` of the keyframes.
    pub from_quat: Option<Timing>,
    /// `RotationSpline`.
    pub rotation_spline: Option<InterpTimings>,
    /// `Slerp`.
    pub slerp: Option<InterpTimings>,
}

/// One entry of the Python manifest.
#[derive(Clone, Serialize)]
pub struct Case {
    /// The case's name, also that of its files.
    pub name: String,
    /// The keyframes' file.
    pub keyframes: String,
    /// The evaluation times' files (`uniform`, `random`); none: nothing timed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eval: Option<serde_json::Value>,
    /// Samples of the builds.
    pub build_repeats: usize,
    /// Samples of the evaluations.
    pub eval_repeats: usize,
    /// The accuracy times' file; none once scipy's results there are written.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accuracy_times: Option<String>,
    /// The files scipy writes its results at the accuracy times to.
    pub accuracy_out: serde_json::Value,
}

impl Case {
    /// Writes `data` and `acc_times` to `dir` and names them in a case that times nothing yet.
    ///
    /// # Errors
    /// When a file cannot be written.
    pub fn new(dir: &Path, name: &str, data: &Data, acc_times: &[f64]) -> Result<Self> {
        data.write(&dir.join(format!("{name}.npy")))?;
        npy::write_f64(&dir.join(format!("{name}-acc.npy")), &[acc_times.len()], acc_times)?;
        Ok(Case {
            name: name.into(),
            keyframes: format!("{name}.npy"),
            eval: None,
            build_repeats: 0,
            eval_repeats: 0,
            accuracy_times: Some(format!("{name}-acc.npy")),
            accuracy_out: serde_json::json!({
                "rotation_spline": format!("{name}-acc-rs.npy"),
                "slerp": format!("{name}-acc-slerp.npy"),
            }),
        })
    }

    /// scipy's quaternions (scalar first) at the accuracy times: `(RotationSpline, Slerp)`.
    ///
    /// # Errors
    /// When the files are missing or malformed.
    pub fn results(&self, dir: &Path) -> Result<(Vec<DVec4>, Vec<DVec4>)> {
        let read = |key: &str| -> Result<Vec<DVec4>> {
            let f = self.accuracy_out[key].as_str().ok_or_else(|| anyhow!("manifest"))?;
            python::read_quaternions(&dir.join(f))
        };
        Ok((read("rotation_spline")?, read("slerp")?))
    }
}

/// Runs the script on `cases`, with the manifest written as `{name}-manifest.json` in `dir`.
///
/// # Errors
/// When the manifest cannot be written, the script fails or its output is not a [`ScipyOut`].
pub fn run(py: &Path, dir: &Path, name: &str, cases: &[Case]) -> Result<ScipyOut> {
    let manifest = dir.join(format!("{name}-manifest.json"));
    std::fs::write(&manifest, serde_json::to_vec_pretty(&serde_json::json!({ "cases": cases }))?)?;
    let v = python::run(py, &manifest)?;
    serde_json::from_value(v).context("scipy_bench.py output")
}
