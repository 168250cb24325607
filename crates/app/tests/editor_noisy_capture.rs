//! A capture-like project in the editor: the torque-free rigid body sampled with noise of
//! 1e-3 rad and 1e-3 in position at 41 keyframes, poses and times only. The spline estimator
//! gives every keyframe interval an inner knot (`g3motion_solver::inner_knots`), so the motion has
//! 80 segments: the editor still lists the project's 41 keyframes at their own times, names the
//! segments by interval and half ("Segment 3a", "Segment 3b"), draws the Fig. 1 panel of the
//! selected keyframe's knot, and nothing fails or shows NaN.

mod editor_common;

use editor_common::{config, harness};
use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT, Queryable};
use g3motion_solver::examples::TorqueFreeBody;
use g3motion_solver::{Keyframe, Project};
use glam::{DVec3, DVec4};

/// The body every 100th sample of 4,000 (41 keyframes over 4 s), each orientation turned by a
/// random rotation vector and each centre moved, both of standard deviation 1e-3 per axis
/// (xorshift and Box–Muller, fixed seed).
fn noisy_capture() -> Project {
    let body = TorqueFreeBody::new(4000, 0.001);
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut normal = move || (-2.0 * uniform().ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos();
    let sigma = 1e-3;
    let keyframes = (0..=4000)
        .step_by(100)
        .map(|i| {
            let t = i as f64 * body.dt;
            // exp of half the rotation vector, scalar first.
            let v = DVec3::new(normal(), normal(), normal()) * (0.5 * sigma);
            let (a, s) = (v.length(), if v.length() > 0.0 { v.length().sin() / v.length() } else { 1.0 });
            let turn = DVec4::new(a.cos(), v.x * s, v.y * s, v.z * s);
            let q = g3motion_solver::quat::mul(body.q[i], turn);
            let c = TorqueFreeBody::centre(t) + DVec3::new(normal(), normal(), normal()) * sigma;
            Keyframe { time: Some(t), ..Keyframe::pose(q.to_array(), c.to_array()) }
        })
        .collect();
    Project { name: "noisy capture".into(), keyframes, ..Project::default() }
}

#[test]
fn a_noisy_capture_opens_admissible_with_inner_knots() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("capture.json");
    std::fs::write(&path, noisy_capture().to_json().unwrap()).unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().open_path(&path).unwrap();
    h.run_steps(3);
    let doc = h.state().document();
    assert_eq!(doc.keyframe_count(), 41);
    assert_eq!(doc.motion.data().len(), 81, "one inner knot per interval");
    assert_eq!(doc.segments.len(), 80);
    assert_eq!(doc.failing_count(), 0);
    assert!(doc.low_norm_segments().is_empty(), "{:?}", doc.low_norm_segments());
    let times = doc.motion.data().keyframe_times();
    // The keyframe list: the project's keyframes, at their times (not the knots').
    for i in [0, 1, 20, 40] {
        let label = format!("Key {i:<3}{:>9.3} s", times[i]);
        assert!(h.query_by_label(&label).is_some(), "{label}");
    }
    assert!(h.query_by_label_contains("Key 41").is_none());
    // The segment list: every interval in two halves.
    for l in [1, 20, 40] {
        for half in ["a", "b"] {
            let label = format!("Segment {l}{half}: admissible");
            assert!(h.query_by_label(&label).is_some(), "{label}");
        }
    }
    assert!(h.query_by_label("Segment 41a: admissible").is_none());
    // Keyframe 20 selected: the inspector shows its time, the Fig. 1 panel its knot (40 of the
    // motion), between the second half of interval 20 and the first of interval 21.
    h.state_mut().select(20);
    h.run_steps(2);
    let doc = h.state().document();
    assert_eq!(doc.knot(20), 40);
    let k = doc.knot(20);
    assert!(doc.region(k).is_some(), "keyframe 20's knot has a region");
    let title = "Knot 20 — (31) of segment 20b, (32) of segment 21a";
    assert!(h.query_by_label(title).is_some(), "{title}");
    assert!(h.state().beta_point_screen_pos().is_some(), "the point of keyframe 20's knot is drawn");
    // The transport names the segment at the playhead: a quarter into the interval after
    // keyframe 20 it is segment 21a (the spline parameter counts the halves: 40.5 of 80).
    let t = times[20] + 0.25 * (times[21] - times[20]);
    h.get_by_role_and_label(Role::Slider, "Time").set_value_accesskit(t);
    h.run_steps(2);
    assert!(h.query_by_label_contains(" (21a)").is_some(), "the readout names segment 21a");
    for bad in ["FAILS", " fail", "NaN", "inf"] {
        let hits: Vec<String> = h.query_all_by_label_contains(bad).filter_map(|n| n.accesskit_node().label()).collect();
        assert!(hits.is_empty(), "{bad:?} on screen: {hits:?}");
    }
}

/// The command line and the export see the project's keyframes: `g3motion check` counts 41
/// keyframes and names the halves, the glTF export's keyframe times are the 41 keyframes' (the
/// inner knots are no keyframe cuboids), and with Algorithm 1 on every knot (the paper's mode)
/// no inner knot is put in.
#[test]
fn the_check_and_the_export_count_the_projects_keyframes() {
    use g3motion_gltf::PoseSource;
    let p = noisy_capture();
    let m = g3motion_solver::Motion::new(&p).unwrap();
    let report = g3motion::commands::check::report(&g3motion_solver::Solution::new(&m, p.gamma));
    assert!(report.starts_with("41 keyframes, 80 segments (40 inner knots of the spline estimator)"), "{report}");
    assert!(report.contains("segment 3 (interval 2, first half): admissible"), "{report}");
    let source = g3motion::pose_source::MotionSource::new(&p, &m);
    let times = source.keyframe_times();
    assert_eq!(times.len(), 41);
    for (t, k) in times.iter().zip(&p.keyframes) {
        assert!((t - k.time.unwrap()).abs() < 1e-12);
    }
    let paper = Project { algorithm1: true, u3_rule: g3motion_solver::prepare::U3Mode::Bisector, ..p };
    let m = g3motion_solver::Motion::new(&paper).unwrap();
    assert!(!m.data().inner.iter().any(|&x| x), "inner knots with Algorithm 1 on every knot");
}
