//! Round trips through the `gltf` crate's importer (which validates the document), for the GLB
//! and the single-file .gltf, and the file-writing API.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

mod common;

use g3motion_gltf::demo::DemoMotion;
use g3motion_gltf::{Export, ExportError, ExportOptions, PoseSource, Z_UP_TO_Y_UP_XYZW, export};
use gltf::animation::Property;
use gltf::animation::util::ReadOutputs;

fn demo_export() -> Export {
    let opts = ExportOptions {
        name: "demo".into(),
        keyframe_cuboids: true,
        trajectories: vec![DemoMotion::trajectory(50)],
        ..ExportOptions::default()
    };
    export(&DemoMotion::new(), &opts, &mut |_| true).unwrap()
}

fn json_f64s(v: &gltf::json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Checks everything the brief asks of the file, on an imported document.
fn check_document(exported: &Export, bytes: &[u8]) {
    let (doc, buffers, _images) = gltf::import_slice(bytes).unwrap();
    assert_eq!(buffers.len(), 1);
    let buffer = doc.buffers().next().unwrap();
    assert_eq!(buffer.length(), buffers[0].len(), "buffer byteLength is not exact");
    assert_eq!(buffer.length() % 4, 0);

    // Scene: one root node with the z-up → y-up rotation, the animated node below it.
    let scene = doc.default_scene().unwrap();
    let roots: Vec<_> = scene.nodes().collect();
    assert_eq!(roots.len(), 1);
    let (t, r, s) = roots[0].transform().decomposed();
    assert_eq!(t, [0.0; 3]);
    assert_eq!(s, [1.0; 3]);
    assert_eq!(r, Z_UP_TO_Y_UP_XYZW.map(|c| c as f32));
    let animated = doc.nodes().nth(exported.animated_node_index()).unwrap();
    assert!(roots[0].children().any(|c| c.index() == animated.index()));
    assert_eq!(animated.name(), Some("demo"));
    // 1 animated cuboid + 8 keyframe cuboids + 1 trajectory.
    assert_eq!(roots[0].children().count(), 1 + DemoMotion::KEYFRAMES.len() + 1);

    // The cuboid: POSITION (with min/max), flat NORMAL, u16 indices, a PBR material.
    let prim = animated.mesh().unwrap().primitives().next().unwrap();
    assert_eq!(prim.mode(), gltf::mesh::Mode::Triangles);
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
    let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    assert_eq!((positions.len(), normals.len(), indices.len()), (24, 24, 36));
    let bounds = prim.bounding_box();
    assert_eq!((bounds.min, bounds.max), ([-0.1, -0.05, -0.025], [0.1, 0.05, 0.025]));
    for n in &normals {
        assert_eq!(n.iter().filter(|c| c.abs() == 1.0).count(), 1, "normal {n:?} is not a face normal");
    }
    let material = prim.material();
    assert!(material.index().is_some());
    assert_eq!(material.pbr_metallic_roughness().metallic_factor(), 0.0);

    // Keyframe cuboids have their own material; the trajectory is a line strip.
    let others: Vec<_> = roots[0].children().filter(|c| c.index() != animated.index()).collect();
    let keyframe_material = others[0].mesh().unwrap().primitives().next().unwrap().material().index();
    assert!(keyframe_material.is_some() && keyframe_material != material.index());
    for (node, &t) in others.iter().zip(DemoMotion::KEYFRAMES.iter()) {
        let (tr, rot, _) = node.transform().decomposed();
        let exact = DemoMotion::new().pose(t);
        let q = exact.rotation;
        assert_eq!(rot, [q.x as f32, q.y as f32, q.z as f32, q.w as f32], "keyframe cuboid at t = {t}");
        assert_eq!(tr, exact.translation.as_vec3().to_array(), "keyframe cuboid at t = {t}");
    }
    let line = others.last().unwrap().mesh().unwrap().primitives().next().unwrap();
    assert_eq!(line.mode(), gltf::mesh::Mode::LineStrip);
    assert!(line.material().index().is_some());
    assert_ne!(line.material().index(), material.index());
    assert_ne!(line.material().index(), keyframe_material);

    // The animation.
    assert_eq!(doc.animations().count(), 1);
    let anim = doc.animations().next().unwrap();
    let channels: Vec<_> = anim.channels().collect();
    assert_eq!(channels.len(), 2);
    let mut paths = Vec::new();
    for channel in &channels {
        assert_eq!(channel.target().node().index(), exported.animated_node_index());
        let sampler = channel.sampler();
        assert_eq!(sampler.interpolation(), gltf::animation::Interpolation::Linear);
        let input = sampler.input();
        let output = sampler.output();
        for acc in [&input, &output] {
            let view = acc.view().unwrap();
            assert_eq!(view.stride(), None, "animation accessor {} has a byteStride", acc.index());
            assert_eq!(view.target(), None);
            assert_eq!((view.offset() + acc.offset()) % 4, 0, "accessor {} misaligned", acc.index());
            assert_eq!(acc.data_type(), gltf::accessor::DataType::F32);
            assert!(!acc.normalized());
        }
        let times: Vec<f32> = channel.reader(|b| Some(&buffers[b.index()])).read_inputs().unwrap().collect();
        let keys = exported.keys();
        assert_eq!(times, keys.iter().map(|k| k.time).collect::<Vec<_>>());
        assert_eq!(json_f64s(&input.min().unwrap()), vec![f64::from(times[0])]);
        assert_eq!(json_f64s(&input.max().unwrap()), vec![f64::from(times[times.len() - 1])]);
        assert_eq!(output.count(), keys.len());
        match channel.reader(|b| Some(&buffers[b.index()])).read_outputs().unwrap() {
            ReadOutputs::Translations(it) => {
                paths.push(Property::Translation);
                assert_eq!(channel.target().property(), Property::Translation);
                let values: Vec<[f32; 3]> = it.collect();
                assert_eq!(values, keys.iter().map(|k| k.translation).collect::<Vec<_>>());
                check_min_max(&output, values.iter().map(|v| v.to_vec()));
            }
            ReadOutputs::Rotations(it) => {
                paths.push(Property::Rotation);
                assert_eq!(channel.target().property(), Property::Rotation);
                let values: Vec<[f32; 4]> = it.into_f32().collect();
                assert_eq!(values, keys.iter().map(|k| k.rotation_xyzw).collect::<Vec<_>>());
                check_min_max(&output, values.iter().map(|v| v.to_vec()));
                for w in values.windows(2) {
                    let dot: f32 = (0..4).map(|i| w[0][i] * w[1][i]).sum();
                    assert!(dot >= 0.0);
                }
            }
            _ => panic!("unexpected animation output"),
        }
    }
    paths.sort_by_key(|p| *p as u32);
    assert_eq!(paths, vec![Property::Translation, Property::Rotation]);

    // The node's static pose is the first sample.
    let (t, r, _) = animated.transform().decomposed();
    assert_eq!((t, r), (exported.keys()[0].translation, exported.keys()[0].rotation_xyzw));

    // Every view and accessor is 4-byte aligned; only non-animation views have targets.
    for view in doc.views() {
        assert_eq!(view.offset() % 4, 0);
        assert!(view.offset() + view.length() <= buffer.length());
    }
}

fn check_min_max(acc: &gltf::Accessor, values: impl Iterator<Item = Vec<f32>>) {
    let values: Vec<Vec<f32>> = values.collect();
    let n = values[0].len();
    let min: Vec<f64> = (0..n).map(|i| f64::from(values.iter().map(|v| v[i]).fold(f32::INFINITY, f32::min))).collect();
    let max: Vec<f64> =
        (0..n).map(|i| f64::from(values.iter().map(|v| v[i]).fold(f32::NEG_INFINITY, f32::max))).collect();
    assert_eq!(json_f64s(&acc.min().unwrap()), min);
    assert_eq!(json_f64s(&acc.max().unwrap()), max);
}

/// Checks the GLB container: header length = file length; chunks 4-byte aligned; the JSON chunk
/// padded with spaces, the BIN chunk with zeros.
/// Returns the number of padding bytes after the JSON.
fn check_glb_container(glb: &[u8]) -> usize {
    let u32_at = |i: usize| u32::from_le_bytes(glb[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(&glb[0..4], b"glTF");
    assert_eq!(u32_at(4), 2);
    assert_eq!(u32_at(8), glb.len());
    let json_len = u32_at(12);
    assert_eq!(&glb[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let json = std::str::from_utf8(&glb[20..20 + json_len]).unwrap();
    let end = json.rfind('}').unwrap() + 1;
    assert!(json.len() - end < 4 && json[end..].bytes().all(|b| b == b' '), "JSON padding {:?}", &json[end..]);
    assert!(!json.contains("byteStride"));
    assert!(!json.contains("\"uri\""), "a GLB's buffer must not have a uri");
    let bin_at = 20 + json_len;
    assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
    let bin_len = u32_at(bin_at);
    assert_eq!(bin_len % 4, 0);
    assert_eq!(bin_at + 8 + bin_len, glb.len());
    let value: serde_json::Value = serde_json::from_str(&json[..end]).unwrap();
    assert_eq!(value["buffers"][0]["byteLength"].as_u64().unwrap() as usize, bin_len);
    json.len() - end
}

#[test]
fn glb_round_trips_through_the_gltf_importer() {
    let exported = demo_export();
    let glb = exported.to_glb().unwrap();
    check_glb_container(&glb);
    check_document(&exported, &glb);
}

#[test]
fn glb_padding_is_right_for_every_json_length() {
    let mut paddings = std::collections::BTreeSet::new();
    for len in 1..=12 {
        let opts = ExportOptions { name: "n".repeat(len), ..ExportOptions::default() };
        let glb = export(&DemoMotion::new(), &opts, &mut |_| true).unwrap().to_glb().unwrap();
        paddings.insert(check_glb_container(&glb));
        gltf::import_slice(&glb).unwrap();
    }
    assert_eq!(paddings.into_iter().collect::<Vec<_>>(), [0, 1, 2, 3], "not every padding was exercised");
}

#[test]
fn single_file_gltf_round_trips_through_the_gltf_importer() {
    let exported = demo_export();
    let text = exported.to_gltf().unwrap();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let uri = value["buffers"][0]["uri"].as_str().unwrap();
    assert!(uri.starts_with("data:application/octet-stream;base64,"));
    assert_eq!(value["asset"]["version"], "2.0");
    assert_eq!(value["animations"][0]["samplers"][0]["interpolation"], "LINEAR");
    check_document(&exported, text.as_bytes());
}

#[test]
fn write_picks_the_format_by_extension_atomically() {
    let exported = demo_export();
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("motion.glb");
    let gltf_path = dir.path().join("motion.GLTF");
    std::fs::write(&glb, b"old contents").unwrap();
    exported.write(&glb).unwrap();
    exported.write(&gltf_path).unwrap();
    assert_eq!(std::fs::read(&glb).unwrap(), exported.to_glb().unwrap());
    assert_eq!(std::fs::read_to_string(&gltf_path).unwrap(), exported.to_gltf().unwrap());
    let mut names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names, ["motion.GLTF", "motion.glb"], "temporary files left behind");

    let err = exported.write(&dir.path().join("motion.obj")).unwrap_err();
    assert!(matches!(err, ExportError::UnsupportedExtension { .. }));
    assert!(err.to_string().contains("motion.obj") && err.to_string().contains(".glb or .gltf"), "{err}");

    let missing = dir.path().join("no such dir").join("motion.glb");
    let err = exported.write(&missing).unwrap_err();
    assert!(matches!(err, ExportError::Io { .. }));
    assert!(err.to_string().starts_with(&format!("cannot write {}", missing.display())), "{err}");
}
