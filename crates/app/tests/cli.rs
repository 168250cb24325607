//! The command line, run as a user runs it: exit codes, one-line errors, and the files written.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_g3motion"))
}

fn example(n: u32) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../assets/examples/example{n}.json"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

#[test]
fn solve_exit_codes_follow_admissibility() {
    // Example 1: segment 3 has no real root of (21); Examples 2 and 3 are admissible.
    for (n, code) in [(1, 2), (2, 0), (3, 0)] {
        let out = run(&["solve", example(n).to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(code), "example {n}: {}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let segs = v["segments"].as_array().unwrap();
        assert_eq!(segs.len(), 5);
        for s in segs {
            for key in [
                "status",
                "error",
                "roots",
                "u",
                "v",
                "phi",
                "lambda",
                "quaternion_control_points",
                "translation_control_points",
            ] {
                assert!(s.get(key).is_some(), "missing {key}");
            }
            if s["status"] == "admissible" {
                assert_eq!(s["quaternion_control_points"].as_array().unwrap().len(), 5);
                assert_eq!(s["translation_control_points"].as_array().unwrap().len(), 8);
            } else {
                assert!(s["error"].as_str().unwrap().contains("(21)"));
            }
        }
        for k in v["keyframes"].as_array().unwrap() {
            for key in ["q", "u", "u2", "u3", "c", "f", "f2", "f3", "u2_modified"] {
                assert!(k.get(key).is_some(), "missing keyframe field {key}");
            }
        }
    }
    // Example 2: Algorithm 1 modifies U^[2] at the second and fourth positions (the paper's claim).
    let out = run(&["solve", example(2).to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modified: Vec<bool> =
        v["keyframes"].as_array().unwrap().iter().map(|k| k["u2_modified"].as_bool().unwrap()).collect();
    assert_eq!(modified, [false, true, false, true, false, false]);
}

#[test]
fn unreadable_input_is_one_line_naming_file_position_and_field() {
    let p = tmp("bad.json");
    std::fs::write(&p, "{\"keyframes\": [\n  {\"q\": [1, 0, 0, 0]},\n  {\"q\": [0, 1, \"x\", 0]}\n]}").unwrap();
    for cmd in ["solve", "check", "export-curves"] {
        let mut args = vec![cmd, p.to_str().unwrap()];
        if cmd == "export-curves" {
            args.extend(["-o", "/dev/null"]);
        }
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("bad.json") && err.contains("line 3") && err.contains("keyframes[1].q[2]"), "{err}");
    }
    let out = run(&["solve", "/nonexistent/project.json"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/project.json"));
    // Parses, but cannot be interpolated: names the keyframe. (Equal orientations are not such
    // input any more: they are a rest, see `check_names_planar_and_constant_segments`.)
    std::fs::write(&p, r#"{"keyframes": [{"q": [1, 0, 0, 0], "time": 1}, {"q": [0, 1, 0, 0], "time": 0}]}"#).unwrap();
    let out = run(&["solve", p.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("keyframe 1") && err.contains("does not increase"), "{err}");
}

#[test]
fn check_names_planar_and_constant_segments() {
    // The turntable: four quarter turns about z, every segment planar.
    let turntable = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/examples/turntable.json");
    let out = run(&["check", turntable.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    for l in 1..=4 {
        assert!(
            text.contains(&format!("segment {l}: planar (turn about one axis), admissible; phi linear, h = 1\n")),
            "{text}"
        );
    }
    assert!(!text.contains("roots of (21)"), "{text}");
    // A rest (equal orientations, Q_1 = -Q_0) then a turn: constant, then planar.
    let p = tmp("rest.json");
    std::fs::write(
        &p,
        r#"{"keyframes": [{"q": [1, 0, 0, 0], "c": [0, 0, 0]}, {"q": [-1, 0, 0, 0], "c": [1, 0, 0]},
            {"q": [0.7071067811865476, 0, 0, 0.7071067811865475], "c": [2, 0, 0]}]}"#,
    )
    .unwrap();
    let out = run(&["check", p.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("segment 1: constant (rest), admissible; phi linear, h = "), "{text}");
    // The turn out of the rest: the planar segment from the rest to a third of the interval, then
    // the spline clamped to its jet there (inner knots, `orientation_rests.rs`), planar too.
    assert!(text.contains("segment 2 (interval 2, piece 1 of 3): planar (turn about one axis), admissible"), "{text}");
    assert!(text.contains("segment 4 (interval 2, piece 3 of 3): planar (turn about one axis), admissible"), "{text}");
    let out = run(&["solve", p.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["segments"][0]["kind"], "constant");
    // Rotation data pinned on a rest cannot hold: the failure names the kind and (3).
    std::fs::write(
        &p,
        r#"{"keyframes": [{"q": [1, 0, 0, 0], "u": [0, 0, 0, 0.5]}, {"q": [1, 0, 0, 0]},
            {"q": [0.7071067811865476, 0, 0, 0.7071067811865475]}]}"#,
    )
    .unwrap();
    let out = run(&["check", p.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("segment 1: constant (rest), FAILS (3): "), "{text}");
}

#[test]
fn check_names_the_failing_condition() {
    let out = run(&["check", example(1).to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("segment 3: FAILS (21): the quartic (21) has no real root"), "{text}");
    assert!(text.contains("segment 1: admissible"), "{text}");
    let out = run(&["check", example(2).to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("(37) failed at knot 1"));
}

#[test]
fn every_subcommand_has_help() {
    for cmd in ["solve", "check", "render", "export", "export-curves"] {
        let out = run(&[cmd, "--help"]);
        assert!(out.status.success(), "{cmd}");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"), "{cmd}");
    }
}

#[test]
fn export_round_trips_through_the_gltf_importer() {
    for n in 1..=4 {
        for ext in ["glb", "gltf"] {
            let out_path = tmp(&format!("example{n}.{ext}"));
            let out = run(&[
                "export",
                example(n).to_str().unwrap(),
                "-o",
                out_path.to_str().unwrap(),
                "--keyframes",
                "--trajectories",
            ]);
            assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
            let bytes = std::fs::read(&out_path).unwrap();
            let (doc, buffers, _) = gltf::import_slice(&bytes).unwrap();
            let anim = doc.animations().next().expect("one animation");
            let mut paths: Vec<String> = anim.channels().map(|c| format!("{:?}", c.target().property())).collect();
            paths.sort();
            assert_eq!(paths, ["Rotation", "Translation"]);
            for ch in anim.channels() {
                assert_eq!(ch.sampler().interpolation(), gltf::animation::Interpolation::Linear);
                let input = ch.sampler().input();
                assert!(input.min().is_some() && input.max().is_some());
                assert!(input.view().unwrap().stride().is_none());
            }
            // Rotations: unit and sign-continuous.
            let reader = anim
                .channels()
                .find(|c| c.target().property() == gltf::animation::Property::Rotation)
                .unwrap()
                .reader(|b| Some(&buffers[b.index()]));
            let rot: Vec<[f32; 4]> = match reader.read_outputs().unwrap() {
                gltf::animation::util::ReadOutputs::Rotations(r) => r.into_f32().collect(),
                _ => panic!("rotation output"),
            };
            assert!(rot.len() > 20);
            for w in rot.windows(2) {
                let d: f32 = (0..4).map(|i| w[0][i] * w[1][i]).sum();
                assert!(d >= 0.0);
            }
            for r in &rot {
                let n2: f32 = r.iter().map(|x| x * x).sum();
                assert!((n2 - 1.0).abs() < 1e-5);
            }
            // Keyframe cuboids and the trajectory line strip.
            assert!(doc.meshes().any(|m| m.primitives().any(|p| p.mode() == gltf::mesh::Mode::LineStrip)));
            assert!(doc.nodes().count() >= 3 + 6);
        }
    }
}

#[test]
fn export_curves_writes_weights_and_control_points() {
    let out_path = tmp("curves.json");
    let out = run(&[
        "export-curves",
        example(2).to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
        "--point",
        "0.5,0.25,0.125",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out_path).unwrap()).unwrap();
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    let seg = &pts[1]["segments"][0]["curve"];
    assert_eq!(seg["weights"].as_array().unwrap().len(), 9);
    assert_eq!(seg["points"].as_array().unwrap().len(), 9);
    let bad = run(&["export-curves", example(2).to_str().unwrap(), "-o", "/dev/null", "--point", "1,nan,2"]);
    assert_eq!(bad.status.code(), Some(2)); // clap's usage error
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not finite"));
}

#[test]
fn check_warns_where_the_quaternion_norm_dips() {
    // Example 4's first segment (with the estimated data) is admissible, but its quartic nearly
    // passes through zero just after t = 0: the rotation swings round within a thousandth of the
    // segment.
    let out = run(&["check", example(4).to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    let seg1 = text.split("segment 2:").next().unwrap_or("");
    assert!(seg1.contains("segment 1: admissible") && seg1.contains("warning: |q|^2 dips to"), "{text}");
    // The paper's Examples 2 and 3 dip to about 0.02: below the caution level 0.25 (a
    // warning), above the near-pole level 1e-2.
    for k in [2, 3] {
        let out = run(&["check", example(k).to_str().unwrap()]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("warning: |q|^2 dips to"), "example {k}: {text}");
        assert!(!text.contains("near a pole"), "example {k}: {text}");
    }
}

#[test]
fn export_warns_where_blenders_timeline_cannot_hold_the_motion() {
    // Example 4 passes within 1e-5 of a pole twice (just after t = 0 and near t = 1.2475 s): at
    // 24 fps Blender keeps no samples closer than 0.52 ms, so the export warns there, naming the
    // span and the error. Example 2 has no near pole: no warning.
    let export = |n: u32, hint: &str| {
        let glb = tmp(&format!("timeline{n}-{hint}.glb"));
        let expected = tmp(&format!("timeline{n}-{hint}.expected.json"));
        let p = example(n);
        let out = run(&[
            "export",
            p.to_str().unwrap(),
            "-o",
            glb.to_str().unwrap(),
            "--fps-hint",
            hint,
            "--expected",
            expected.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&expected).unwrap()).unwrap();
        (String::from_utf8_lossy(&out.stderr).into_owned(), v)
    };
    for hint in ["24", "60"] {
        let (stderr, v) = export(4, hint);
        let warnings: Vec<&str> = stderr.lines().filter(|l| l.starts_with("warning: t = ")).collect();
        assert_eq!(warnings.len(), 2, "{stderr}");
        assert!(warnings[0].contains(&format!("Blender's timeline at {hint} fps")), "{stderr}");
        assert!(warnings[1].contains(" .. 1.24") || warnings[1].contains(" .. 1.25"), "{stderr}");
        let spans = v["blender"]["near_pole_spans"].as_array().unwrap();
        assert_eq!(spans.len(), 2);
        // The stated error is what the warning prints, and it is large (the body swings round).
        let vertex = spans[1]["blender"]["vertex"].as_f64().unwrap();
        assert!(vertex > 1.0, "{spans:?}");
        assert!(warnings[1].contains(&format!("up to {vertex:.3} m off")), "{stderr}");
        assert_eq!(v["blender"]["fps_hint"].as_f64(), Some(hint.parse().unwrap()));

        let (stderr, v) = export(2, hint);
        assert!(!stderr.contains("warning"), "{stderr}");
        assert_eq!(v["blender"]["near_pole_spans"].as_array().map(Vec::len), Some(0));
    }
    // 0 turns the spacing off: Example 4's poles are then resolved, with no warning.
    let (stderr, v) = export(4, "0");
    assert!(!stderr.contains("warning"), "{stderr}");
    assert!(v["blender"]["fps_hint"].is_null() && v["blender"]["min_sample_spacing"].as_f64() == Some(0.0));
    let bad = run(&["export", example(2).to_str().unwrap(), "-o", "/dev/null", "--fps-hint=-1"]);
    assert_eq!(bad.status.code(), Some(2)); // clap's usage error
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not a frame rate"));
}

/// A smooth tumbling motion as CSV rows, `n` samples over 2 s, columns in a shuffled order.
fn poses_csv(n: usize) -> String {
    let mut s = String::from("qx,qy,qz,qw,t,x,y,z\n");
    for i in 0..n {
        let t = 2.0 * i as f64 / (n - 1) as f64;
        let (half, axis) = (0.5 * (1.2 * t + 0.1 * (3.0 * t).sin()), [0.6f64, 0.0, 0.8]);
        let (sn, cs) = half.sin_cos();
        s.push_str(&format!(
            "{},{},{},{cs},{t},{},{},{}\n",
            sn * axis[0],
            sn * axis[1],
            sn * axis[2],
            t.cos(),
            0.5 * t,
            (1.3 * t).sin()
        ));
    }
    s
}

#[test]
fn import_csv_every_sample_and_thinned() {
    let csv = tmp("import-poses.csv");
    std::fs::write(&csv, poses_csv(81)).unwrap();
    let all = tmp("import-all.json");
    let out = run(&["import", csv.to_str().unwrap(), "-o", all.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("kept all 81 samples"), "{err}");
    let p = g3motion_solver::Project::from_json(&std::fs::read_to_string(&all).unwrap()).unwrap();
    assert_eq!(p.keyframes.len(), 81);
    let thin = tmp("import-thin.json");
    let out = run(&["import", csv.to_str().unwrap(), "--tolerance", "1e-4", "-o", thin.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let p = g3motion_solver::Project::from_json(&std::fs::read_to_string(&thin).unwrap()).unwrap();
    assert!(p.keyframes.len() < 81, "{err}");
    assert!(err.contains(&format!("kept {} of 81 samples", p.keyframes.len())), "{err}");
    assert!(err.contains("max rotation error") && err.contains("max position error"), "{err}");
}

/// A standard base64 encoding (for the hand-made .gltf files below).
fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in data.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (k, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            out.push(if k <= c.len() { T[((n >> shift) & 63) as usize] as char } else { '=' });
        }
    }
    out
}

/// A .gltf with node "box" and one translation channel with these times and values.
fn gltf_translation(times: &[f32], values: &[f32], animated: bool) -> String {
    let mut bin: Vec<u8> = times.iter().chain(values).flat_map(|x| x.to_le_bytes()).collect();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let mut doc = serde_json::json!({
        "asset": {"version": "2.0"},
        "nodes": [{"name": "box"}],
        "scenes": [{"nodes": [0]}],
        "buffers": [{"byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{}", base64(&bin))}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": times.len() * 4},
            {"buffer": 0, "byteOffset": times.len() * 4, "byteLength": values.len() * 4}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": times.len(), "type": "SCALAR"},
            {"bufferView": 1, "componentType": 5126, "count": values.len() / 3, "type": "VEC3"}
        ]
    });
    if animated {
        doc["animations"] = serde_json::json!([{"name": "slide",
            "samplers": [{"input": 0, "output": 1, "interpolation": "LINEAR"}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}]);
    }
    doc.to_string()
}

#[test]
fn import_bad_input_names_the_problem_and_writes_nothing() {
    let glb = tmp("import-bad-source.glb");
    assert!(run(&["export", example(2).to_str().unwrap(), "-o", glb.to_str().unwrap()]).status.success());
    let h = "time,x,y,z,qw,qx,qy,qz\n";
    let cases: Vec<(&str, String, Vec<&str>, Vec<&str>)> = vec![
        (
            "missing-node.glb",
            String::new(),
            vec!["--node", "lid"],
            vec!["missing-node.glb", "no node is named \"lid\""],
        ),
        (
            "no-animation.gltf",
            gltf_translation(&[0.0, 1.0], &[0.0; 6], false),
            vec![],
            vec!["no-animation.gltf", "no animation"],
        ),
        (
            "mismatch.gltf",
            gltf_translation(&[0.0, 1.0, 2.0], &[0.0; 6], true),
            vec![],
            vec!["mismatch.gltf", "channel 0 (translation of node \"box\")", "3 times but 2 values"],
        ),
        (
            "nan.gltf",
            gltf_translation(&[0.0, 1.0], &[0.0, 0.0, 0.0, 1.0, f32::NAN, 0.0], true),
            vec![],
            vec!["nan.gltf", "translation of node \"box\"", "value 1 is not finite"],
        ),
        (
            "backwards.gltf",
            gltf_translation(&[0.0, 2.0, 1.0], &[0.0; 9], true),
            vec![],
            vec!["backwards.gltf", "translation of node \"box\"", "time 2 (1 s) does not increase"],
        ),
        ("nan.csv", format!("{h}0,0,0,0,1,0,0,0\n1,NaN,0,0,1,0,0,0\n"), vec![], vec!["nan.csv", "line 3, column x"]),
        (
            "backwards.csv",
            format!("{h}0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n0.5,0,0,0,1,0,0,0\n"),
            vec![],
            vec!["backwards.csv", "line 4", "does not increase"],
        ),
    ];
    for (name, text, extra, parts) in cases {
        let src = tmp(&format!("import-bad-{name}"));
        if text.is_empty() {
            std::fs::copy(&glb, &src).unwrap();
        } else {
            std::fs::write(&src, text).unwrap();
        }
        // An existing output stays as it was; a new one is not created.
        let kept = tmp(&format!("import-bad-{name}.kept.json"));
        std::fs::write(&kept, "old").unwrap();
        let fresh = tmp(&format!("import-bad-{name}.fresh.json"));
        let _ = std::fs::remove_file(&fresh);
        for out_path in [&kept, &fresh] {
            let mut args = vec!["import", src.to_str().unwrap(), "-o", out_path.to_str().unwrap()];
            args.extend(&extra);
            let out = run(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{name}: {err}");
            assert_eq!(err.lines().count(), 1, "{name}: one line: {err}");
            for p in &parts {
                let p = p.replace("import-bad-", "");
                assert!(err.contains(&p), "{name}: {err:?} does not name {p:?}");
            }
        }
        assert_eq!(std::fs::read_to_string(&kept).unwrap(), "old", "{name}");
        assert!(!fresh.exists(), "{name}: {} was created", fresh.display());
    }
}
