//! The exact poses a consumer should reproduce: the reference data of the three.js playback
//! check (`tests/gltf-consumers/three-check.mjs`) and of the Blender import check
//! (`tests/gltf-consumers/blender-check.py`).

use crate::{Export, ExportOptions, PoseSource, Z_UP_TO_Y_UP_XYZW};
use serde_json::{Value, json};

/// Check times and exact poses for `export` of `source`: an even grid of 41 times, the
/// keyframes, points between samples (where interpolation errors are largest), and in each
/// [`crate::TimelineSpan`] its ends, 9 even times and the times of its largest vertex errors; in
/// the animated node's local frame with glTF conventions (xyzw quaternions). Times are those of
/// the file (shifted by the export's time offset).
///
/// `blender` carries the fps hint, the minimum sample spacing and the timeline spans with their
/// measured errors (`near_pole_spans`: `start`, `end`, and for `blender` and `slerp` the largest
/// `rotation_rad`, `position`, `vertex` error and `vertex_time`), which the checks hold the times
/// inside a span to instead of the tolerances.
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
    let spans = export.timeline_spans();
    for s in spans {
        checks.extend((0..=8).map(|i| (s.start + (s.end - s.start) * f64::from(i) / 8.0, "near-pole span")));
        checks.push((s.blender.vertex_time, "near-pole span, Blender's largest error"));
        checks.push((s.slerp.vertex_time, "near-pole span, slerp's largest error"));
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
        "blender": {
            "fps_hint": opts.fps_hint,
            "min_sample_spacing": stats.min_spacing,
            "near_pole_spans": spans.iter().map(|s| {
                let e = |e: &crate::SpanError| json!({
                    "rotation_rad": e.rotation_rad, "position": e.position, "vertex": e.vertex, "vertex_time": e.vertex_time,
                });
                json!({"start": s.start, "end": s.end, "blender": e(&s.blender), "slerp": e(&s.slerp)})
            }).collect::<Vec<_>>(),
        },
        "poses": poses,
    })
}
