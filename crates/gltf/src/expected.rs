//! The exact poses a consumer should reproduce: the reference data of the three.js playback
//! check (`tests/gltf-consumers/three-check.mjs`).

use crate::{Export, ExportOptions, PoseSource, Z_UP_TO_Y_UP_XYZW};
use serde_json::{Value, json};

/// Check times and exact poses for `export` of `source`: an even grid of 41 times, the
/// keyframes, and points between samples (where interpolation errors are largest), in the
/// animated node's local frame with glTF conventions (xyzw quaternions). Times are those of the
/// file (shifted by the export's time offset).
pub fn expected_poses(source: &dyn PoseSource, export: &Export, opts: &ExportOptions) -> Value {
    let stats = export.stats();
    let offset = stats.time_offset;
    let samples = export.samples();
    let (t0, t1) = (samples[0], samples[samples.len() - 1]);
    let mut checks: Vec<(f64, &str)> = (0..=40).map(|i| (t0 + (t1 - t0) * f64::from(i) / 40.0, "grid")).collect();
    checks.extend(source.keyframe_times().iter().map(|&t| (t - offset, "keyframe")));
    let step = (samples.len() / 25).max(1);
    for i in (0..samples.len() - 1).step_by(step) {
        checks.push((0.5 * (samples[i] + samples[i + 1]), "between samples"));
        checks.push((samples[i] + 0.3 * (samples[i + 1] - samples[i]), "between samples"));
    }
    checks.retain(|(t, _)| *t >= t0 && *t <= t1);
    checks.sort_by(|a, b| a.0.total_cmp(&b.0));
    let poses: Vec<Value> = checks
        .iter()
        .map(|&(t, kind)| {
            let p = source.pose(t + offset);
            let q = p.rotation;
            json!({"t": t, "kind": kind, "rotation_xyzw": [q.x, q.y, q.z, q.w], "translation": p.translation.to_array()})
        })
        .collect();
    json!({
        "description": "Exact poses in the animated node's local frame (glTF conventions: xyzw quaternions, metres).",
        "node_index": export.animated_node_index(),
        "node_name": opts.name,
        "root_rotation_xyzw": Z_UP_TO_Y_UP_XYZW,
        "scene_size": stats.scene_size,
        "rotation_tolerance_rad": 1e-3,
        "position_tolerance": 1e-4 * stats.scene_size,
        "duration": t1,
        "sample_count": stats.sample_count,
        "poses": poses,
    })
}
