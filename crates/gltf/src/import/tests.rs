//! Import: files written by the exporter come back as written; hand-built files check each
//! interpolation, merged time sets, parents, and every error.

use super::*;
use crate::demo::DemoMotion;
use crate::{ExportOptions, export};
use serde_json::{Value, json};
use track::rotation_angle as angle;

/// A `.gltf` document built by hand, its buffer embedded as a data URI.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    accessors: Vec<Value>,
    views: Vec<Value>,
    nodes: Vec<Value>,
    samplers: Vec<Value>,
    channels: Vec<Value>,
}

impl Builder {
    fn accessor(&mut self, data: &[f32], ty: &str) -> usize {
        let offset = self.bin.len();
        self.bin.extend(data.iter().flat_map(|x| x.to_le_bytes()));
        let n = match ty {
            "SCALAR" => 1,
            "VEC3" => 3,
            _ => 4,
        };
        self.views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4}));
        self.accessors.push(json!({
            "bufferView": self.views.len() - 1, "componentType": 5126, "count": data.len() / n, "type": ty
        }));
        self.accessors.len() - 1
    }

    fn node(&mut self, node: Value) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    /// A channel on `node` with its own sampler.
    fn channel(&mut self, node: usize, path: &str, interpolation: &str, times: &[f32], values: &[f32]) {
        let input = self.accessor(times, "SCALAR");
        let output = self.accessor(values, if path == "rotation" { "VEC4" } else { "VEC3" });
        self.samplers.push(json!({"input": input, "output": output, "interpolation": interpolation}));
        self.channels.push(json!({"sampler": self.samplers.len() - 1, "target": {"node": node, "path": path}}));
    }

    fn document(&self, with_animation: bool) -> Value {
        let mut doc = json!({
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": self.nodes,
            "buffers": [{"byteLength": self.bin.len(), "uri": crate::encode::data_uri(&self.bin)}],
            "bufferViews": self.views,
            "accessors": self.accessors,
        });
        if with_animation {
            doc["animations"] = json!([{"name": "move", "samplers": self.samplers, "channels": self.channels}]);
        }
        doc
    }

    fn write(&self, dir: &Path, name: &str) -> PathBuf {
        self.write_doc(dir, name, &self.document(true))
    }

    fn write_doc(&self, dir: &Path, name: &str, doc: &Value) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, serde_json::to_string_pretty(doc).unwrap()).unwrap();
        path
    }
}

const SQ: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// One node "box" with a LINEAR translation and rotation on the same times.
fn simple() -> Builder {
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "translation", "LINEAR", &[0.0, 1.0, 2.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0, 0.0]);
    b.channel(n, "rotation", "LINEAR", &[0.0, 1.0, 2.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, SQ, SQ, 0.0, 0.0, 1.0, 0.0]);
    b
}

fn to_editor() -> DQuat {
    DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2)
}

#[test]
fn an_export_comes_back_as_written_in_the_editor_frame() {
    let dir = tempfile::tempdir().unwrap();
    let motion = DemoMotion::new();
    let opts = ExportOptions { name: "demo".into(), keyframe_cuboids: true, ..ExportOptions::default() };
    let exported = export(&motion, &opts, &mut |_| true).unwrap();
    for file in ["demo.glb", "demo.gltf"] {
        let path = dir.path().join(file);
        exported.write(&path).unwrap();
        // The animated node is found without naming it; the keyframe cuboids are static.
        let imported = import(&path, &ImportOptions::default()).unwrap();
        assert_eq!(imported.node, "demo");
        assert_eq!(imported.times.len(), exported.keys().len());
        let (mut rot, mut pos) = (0.0f64, 0.0f64);
        for ((t, pose), key) in imported.times.iter().zip(&imported.poses).zip(exported.keys()) {
            assert_eq!(*t, f64::from(key.time));
            let exact = crate::PoseSource::pose(&motion, *t);
            rot = rot.max(angle(pose.rotation, exact.rotation));
            pos = pos.max((pose.translation - exact.translation).length());
        }
        // f32 storage: about 1e-7 relative; the root node's f32 rotation adds ~1e-8.
        assert!(rot < 1e-6, "{file}: rotation {rot:.2e} rad");
        assert!(pos < 1e-6 * crate::PoseSource::scene_size(&motion), "{file}: position {pos:.2e}");
        let (lo, hi) = imported.mesh_bounds.unwrap();
        for c in 0..3 {
            assert!((hi[c] - opts.cuboid_half_extents[c]).abs() < 1e-6 && (lo[c] + hi[c]).abs() < 1e-6);
        }
        assert_eq!(imported.scale, 1.0);
    }
}

#[test]
fn linear_rotations_are_slerped_and_time_sets_merged() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "translation", "LINEAR", &[0.0, 1.0, 2.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0, 0.0]);
    // Rotation about glTF's +y (the editor's +z) by 0 and 90°, on other times.
    b.channel(n, "rotation", "LINEAR", &[0.0, 0.5, 2.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, SQ, 0.0, SQ]);
    let imported = import(&b.write(dir.path(), "a.gltf"), &ImportOptions::default()).unwrap();
    assert_eq!(imported.times, vec![0.0, 0.5, 1.0, 2.0]);
    // At t = 1 the rotation is a third of the way from 0 to 90°: 30° about the editor's z,
    // after the body frame's own turn from y-up (`to_editor`).
    let r = imported.poses[2].rotation;
    assert!(angle(r, DQuat::from_rotation_z(std::f64::consts::FRAC_PI_6) * to_editor()) < 1e-6, "{r:?}");
    // At t = 0.5 the translation is halfway to (1, 0, 0); glTF x is the editor's x.
    assert!((imported.poses[1].translation - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-7);
    // glTF (1, 2, 0) is the editor's (1, 0, 2).
    assert!((imported.poses[3].translation - DVec3::new(1.0, 0.0, 2.0)).length() < 1e-7);
}

#[test]
fn step_and_cubicspline_follow_their_rules() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    // CUBICSPLINE translation: keys 0 and 1 at x = 0 and 1, in/out tangents (a, v, b) per key.
    b.channel(
        n,
        "translation",
        "CUBICSPLINE",
        &[0.0, 2.0],
        &[
            0.0, 0.0, 0.0, /* v0 */ 0.0, 0.0, 0.0, /* b0 */ 3.0, 0.0, 0.0, /* a1 */ -1.0, 0.0, 0.0,
            /* v1 */ 1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
    );
    // STEP rotation: identity until t = 1.5, then 90° about glTF x.
    b.channel(n, "rotation", "STEP", &[0.0, 1.5], &[0.0, 0.0, 0.0, 1.0, SQ, 0.0, 0.0, SQ]);
    let imported = import(&b.write(dir.path(), "c.gltf"), &ImportOptions::default()).unwrap();
    assert_eq!(imported.times, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    // Hermite at s = 0.75, Δ = 2: h00 v0 + Δ h10 b0 + h01 v1 + Δ h11 a1.
    let s: f64 = 0.75;
    let (h10, h01, h11) = (s.powi(3) - 2.0 * s * s + s, -2.0 * s.powi(3) + 3.0 * s * s, s.powi(3) - s * s);
    let (v1, b0, a1, dt) = (1.0, 3.0, -1.0, 2.0);
    let x = dt * h10 * b0 + h01 * v1 + dt * h11 * a1;
    // The cubic's interior times (CUBIC_SUBDIVISIONS = 4) are samples; t = 1.5 is the 4th.
    assert!((imported.poses[3].translation.x - x).abs() < 1e-6, "{} vs {x}", imported.poses[3].translation.x);
    assert!(angle(imported.poses[0].rotation, to_editor()) < 1e-7);
    assert!(angle(imported.poses[2].rotation, to_editor()) < 1e-7, "STEP holds until its next key");
    let turned = to_editor() * DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2);
    assert!(angle(imported.poses[3].rotation, turned) < 1e-6);
}

#[test]
fn parents_transforms_give_the_world_pose() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    // Parent: translated by (0, 1, 0), turned 90° about glTF y, uniform scale 2.
    b.node(json!({"name": "parent", "children": [1], "translation": [0.0, 1.0, 0.0],
                  "rotation": [0.0, SQ, 0.0, SQ], "scale": [2.0, 2.0, 2.0]}));
    let n = b.node(json!({"name": "child"}));
    b.channel(n, "translation", "LINEAR", &[0.0, 1.0], &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    let imported =
        import(&b.write(dir.path(), "p.gltf"), &ImportOptions { node: Some("child".into()), animation: None }).unwrap();
    // World (glTF): (0, 1, 0) + 2 · R_y(90°) (1, 0, 0) = (0, 1, −2); editor: (0, 2, 1).
    assert!((imported.poses[0].translation - DVec3::new(0.0, 2.0, 1.0)).length() < 1e-6);
    let parent = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
    assert!(angle(imported.poses[0].rotation, to_editor() * parent) < 1e-6);
    assert!((imported.scale - 2.0).abs() < 1e-6);
}

/// The error's message, which must name everything in `parts`.
fn message_names(e: &ImportError, parts: &[&str]) {
    let m = e.to_string();
    for p in parts {
        assert!(m.contains(p), "{m:?} does not name {p:?}");
    }
}

#[test]
fn a_missing_node_and_a_missing_animation_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = simple().write(dir.path(), "s.gltf");
    let e = import(&path, &ImportOptions { node: Some("lid".into()), animation: None }).unwrap_err();
    assert!(matches!(e, ImportError::NodeNotFound { .. }), "{e:?}");
    message_names(&e, &["s.gltf", "\"lid\"", "\"box\""]);
    let e = import(&path, &ImportOptions { node: None, animation: Some("run".into()) }).unwrap_err();
    assert!(matches!(e, ImportError::AnimationNotFound { .. }), "{e:?}");
    message_names(&e, &["s.gltf", "\"run\"", "\"move\""]);
    let b = simple();
    let none = b.write_doc(dir.path(), "none.gltf", &b.document(false));
    let e = import(&none, &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::NoAnimation { .. }), "{e:?}");
    message_names(&e, &["none.gltf", "no animation"]);
}

#[test]
fn several_animated_nodes_need_a_name() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = simple();
    let other = b.node(json!({"name": "lid"}));
    b.channel(other, "translation", "LINEAR", &[0.0, 1.0], &[0.0; 6]);
    let path = b.write(dir.path(), "two.gltf");
    let e = import(&path, &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::SeveralAnimatedNodes { .. }), "{e:?}");
    message_names(&e, &["two.gltf", "\"box\"", "\"lid\"", "--node"]);
    let ok = import(&path, &ImportOptions { node: Some("lid".into()), animation: None }).unwrap();
    assert_eq!(ok.times, vec![0.0, 1.0]);
}

#[test]
fn mismatched_sampler_lengths_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "translation", "LINEAR", &[0.0, 1.0, 2.0], &[0.0; 6]);
    let e = import(&b.write(dir.path(), "m.gltf"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::MismatchedLengths { inputs: 3, outputs: 2, expected: 3, .. }), "{e:?}");
    message_names(&e, &["m.gltf", "channel 0", "translation of node \"box\"", "3 times but 2 values"]);
    // CUBICSPLINE needs three values per time.
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "rotation", "CUBICSPLINE", &[0.0, 1.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    let e = import(&b.write(dir.path(), "c.gltf"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::MismatchedLengths { expected: 6, outputs: 2, .. }), "{e:?}");
    message_names(&e, &["c.gltf", "CUBICSPLINE", "rotation of node \"box\"", "expected 6"]);
}

#[test]
fn non_finite_values_and_times_are_refused_with_their_index() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "translation", "LINEAR", &[0.0, 1.0, 2.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, f32::NAN, 0.0]);
    let e = import(&b.write(dir.path(), "nan.gltf"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::NonFinite { what: "value", index: 2, .. }), "{e:?}");
    message_names(&e, &["nan.gltf", "translation of node \"box\"", "value 2"]);
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "rotation", "LINEAR", &[0.0, f32::INFINITY], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    let e = import(&b.write(dir.path(), "inf.gltf"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::NonFinite { what: "time", index: 1, .. }), "{e:?}");
    message_names(&e, &["inf.gltf", "rotation of node \"box\"", "time 1"]);
}

#[test]
fn times_that_do_not_increase_are_refused_with_their_index() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "translation", "LINEAR", &[0.0, 1.0, 1.0, 2.0], &[0.0; 12]);
    let e = import(&b.write(dir.path(), "t.gltf"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::TimesNotIncreasing { index: 2, .. }), "{e:?}");
    message_names(&e, &["t.gltf", "translation of node \"box\"", "time 2 (1 s)", "time 1 (1 s)"]);
}

#[test]
fn zero_rotations_wrong_accessors_and_broken_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = Builder::default();
    let n = b.node(json!({"name": "box"}));
    b.channel(n, "rotation", "LINEAR", &[0.0, 1.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    let e = import(&b.write(dir.path(), "z.gltf"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::ZeroQuaternion { index: 1, .. }), "{e:?}");
    message_names(&e, &["z.gltf", "rotation value 1"]);
    // A translation read from a VEC4 accessor.
    let mut b = simple();
    let mut doc = b.document(true);
    doc["animations"][0]["samplers"][0]["output"] = doc["animations"][0]["samplers"][1]["output"].clone();
    let e = import(&b.write_doc(dir.path(), "ty.gltf", &doc), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::Accessor { which: "output", .. }), "{e:?}");
    message_names(&e, &["ty.gltf", "translation of node \"box\"", "VEC3"]);
    // A buffer view running past its buffer.
    let mut doc = b.document(true);
    doc["bufferViews"][0]["byteLength"] = json!(4000);
    let e = import(&b.write_doc(dir.path(), "v.gltf", &doc), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::Accessor { which: "input", .. }), "{e:?}");
    message_names(&e, &["v.gltf", "runs past"]);
    // Not glTF at all, and a truncated GLB.
    let junk = dir.path().join("junk.glb");
    std::fs::write(&junk, b"{ not json").unwrap();
    assert!(matches!(import(&junk, &ImportOptions::default()), Err(ImportError::Malformed { .. })));
    let motion = DemoMotion::new();
    let glb = export(&motion, &ExportOptions::default(), &mut |_| true).unwrap().to_glb().unwrap();
    let cut = dir.path().join("cut.glb");
    std::fs::write(&cut, &glb[..glb.len() / 2]).unwrap();
    let e = import(&cut, &ImportOptions::default()).unwrap_err();
    message_names(&e, &["cut.glb"]);
    b = simple();
    b.nodes[0] = json!({"name": "box", "scale": [1.0, 2.0, 1.0]});
    let e = import(&b.write(dir.path(), "s.gltf"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::NotRigid { .. }), "{e:?}");
    message_names(&e, &["s.gltf", "\"box\"", "not uniform"]);
}
