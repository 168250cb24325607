//! The transport bar, driven by its labels: Play advances time, Pause stops it, the Time slider
//! scrubs, Loop wraps around, the speed scales, Space toggles.

mod editor_common;

use editor_common::{config, harness};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;

#[test]
fn play_advances_and_pause_stops() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    let t0 = h.state().playback().time;
    assert!(!h.state().playback().playing);
    h.get_by_label("Play").click();
    h.run_steps(12);
    assert!(h.state().playback().playing);
    let t1 = h.state().playback().time;
    assert!(t1 > t0 + 0.05, "time did not advance: {t0} -> {t1}");
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(!h.state().playback().playing);
    let t2 = h.state().playback().time;
    h.run_steps(10);
    assert_eq!(h.state().playback().time, t2, "time advanced while paused");
    // The readout shows the spline parameter.
    assert!(h.query_by_label_contains("s = ").is_some());
}

#[test]
fn scrub_sets_time() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.get_by_role_and_label(Role::Slider, "Time").set_value_accesskit(2.5);
    h.run_steps(2);
    let t = h.state().playback().time;
    assert!((t - 2.5).abs() < 1e-9, "{t}");
    let s = h.state().document().motion.param_at_time(t);
    assert!((2.0..3.0).contains(&s), "{s}");
}

#[test]
fn loop_wraps_and_no_loop_stops_at_the_end() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    let (t0, t1) = h.state().document().motion.time_range();
    assert!(h.state().playback().looping);
    h.get_by_role_and_label(Role::Slider, "Time").set_value_accesskit(t1 - 0.02);
    h.run_steps(2);
    h.get_by_label("Play").click();
    h.run_steps(10);
    let t = h.state().playback().time;
    assert!(h.state().playback().playing);
    assert!(t < t0 + 0.5, "did not wrap: {t}");
    // Loop off: playback stops at the end.
    h.get_by_label("Loop").click();
    h.get_by_role_and_label(Role::Slider, "Time").set_value_accesskit(t1 - 0.02);
    h.run_steps(12);
    assert!(!h.state().playback().looping);
    assert_eq!(h.state().playback().time, t1);
    assert!(!h.state().playback().playing);
}

#[test]
fn speed_scales_and_space_toggles() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.get_by_role_and_label(Role::Slider, "Speed").set_value_accesskit(4.0);
    h.run_steps(2);
    assert_eq!(h.state().playback().speed, 4.0);
    h.key_press(egui::Key::Space);
    h.run_steps(6);
    assert!(h.state().playback().playing);
    let t = h.state().playback().time;
    // 6 steps of 1/60 s at 4x: about 0.4 s.
    assert!(t > 0.25, "{t}");
    h.key_press(egui::Key::Space);
    h.run_steps(2);
    assert!(!h.state().playback().playing);
}
