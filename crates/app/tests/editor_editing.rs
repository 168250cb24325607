//! Editing, driven by the widgets' labels: gamma and Algorithm 1 change a segment's status,
//! keyframes are added and deleted, undo restores, bad input is refused at the field, and a
//! real drag of the Fig. 1 point out of its region names the violated inequality.

mod editor_common;

use editor_common::{config, harness, on_example};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;

#[test]
fn gamma_changes_a_segments_status() {
    let dir = tempfile::tempdir().unwrap();
    // Example 2 (Algorithm 1 on): gamma = 230 (the paper's) is admissible everywhere; a gamma
    // near zero puts U^[3] at the corner of every region, where the solutions degenerate.
    let mut h = on_example(dir.path(), 1);
    assert!(h.state().project().algorithm1);
    h.get_by_role_and_label(Role::TextInput, "Gamma").set_text_value_accesskit("230");
    h.run_steps(3);
    assert_eq!(h.state().project().gamma, 230.0);
    assert!(h.state().document().segments.iter().all(|s| s.error.is_none()));
    // Admissible (Example 2 dips below |q|^2 = 0.25, so the label carries an amber warning).
    assert!(h.query_all_by_label_contains("Segment 2: admissible").next().is_some());
    h.get_by_role_and_label(Role::TextInput, "Gamma").set_text_value_accesskit("1e-6");
    h.run_steps(3);
    assert_eq!(h.state().project().gamma, 1e-6);
    let err = h.state().document().segments[1].error.clone().expect("segment 2 should fail with gamma = 1e-6");
    assert!(err.starts_with("segment 2:") && err.contains("(21)"), "{err}");
    // The badge names the failing condition of the paper, which the full text explains.
    let cond = h.state().document().segments[1].condition.expect("a failing segment has a condition");
    assert!(err.contains(cond), "{cond} not in {err}");
    assert!(h.query_by_label(&format!("Segment 2: FAILS — {cond}")).is_some());
    assert!(h.query_all_by_label_contains("segment 2: ").next().is_some());
    // The status bar lists every failing segment with its condition ("segments 2 (3), 4 (21) fail").
    let bar = h.state().document().failing_summary();
    assert!(bar.split(", ").any(|item| item == format!("2 {cond}")), "{bar}");
    assert!(h.query_all_by_label_contains(&bar).next().is_some(), "status bar shows {bar}");
}

#[test]
fn algorithm1_never_changes_pinned_data_of_example1() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = on_example(dir.path(), 0);
    let err = h.state().document().segments[2].error.clone().expect("segment 3 of Example 1 fails");
    assert!(err.contains("(21)"), "{err}");
    assert!(h.query_by_label("Segment 3: FAILS — (21)").is_some());
    h.get_by_role_and_label(Role::CheckBox, "Algorithm 1").click();
    h.run_steps(3);
    assert!(h.state().project().algorithm1);
    // Example 1 pins U^[2] and U^[3] at every keyframe: Algorithm 1 computes no U^[3], so its
    // modification of U^[2] (Line 6) does not apply and segment 3 still fails, saying why.
    let m = &h.state().document().motion;
    assert!((0..m.data().len()).all(|i| m.data().u2[i] == m.data().u2_input[i]));
    assert!(h.query_by_label("Segment 3: FAILS — (21)").is_some());
}

#[test]
fn add_and_delete_keyframes_and_undo() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    let original = h.state().project().clone();
    let n = original.keyframes.len();
    h.get_by_role_and_label(Role::Slider, "Time").set_value_accesskit(1.5);
    h.run_steps(2);
    h.get_by_label("Add").click();
    h.run_steps(3);
    assert_eq!(h.state().project().keyframes.len(), n + 1);
    assert_eq!(h.state().selected(), 2);
    assert_eq!(h.state().project().keyframes[2].time, Some(1.5));
    // The new keyframe is the motion's pose at the playhead.
    let pose = h.state().document().motion.pose_at_time(1.5);
    let c = h.state().project().keyframes[2].c;
    assert!((glam::DVec3::from_array(c) - pose.translation).length() < 1e-9);
    h.get_by_label("Delete").click();
    h.run_steps(3);
    assert_eq!(h.state().project().keyframes.len(), n);
    // Undo twice: the deletion, then the addition.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().project().keyframes.len(), n + 1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().project(), &original);
    // Redo with Ctrl+Shift+Z and Ctrl+Y.
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().project().keyframes.len(), n + 1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Y);
    h.run_steps(2);
    assert_eq!(h.state().project().keyframes.len(), n);
    // Insert, duplicate, move keep the motion valid; the last two keyframes cannot be deleted.
    for label in ["Insert", "Duplicate", "Move down", "Move up"] {
        h.get_by_label(label).click();
        h.run_steps(2);
        assert!(h.state().project().validate().is_ok(), "{label}");
    }
}

#[test]
fn bad_input_is_refused_at_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    let before = h.state().project().clone();
    for text in ["nan", "inf", "abc", "-3", "0"] {
        h.get_by_role_and_label(Role::TextInput, "Gamma").set_text_value_accesskit(text);
        h.run_steps(2);
        assert_eq!(h.state().project(), &before, "{text} was committed");
        assert!(!h.state().field_errors().is_empty(), "{text}: no message");
    }
    // The typed text is kept in the field.
    let v = h.get_by_role_and_label(Role::TextInput, "Gamma").value();
    assert_eq!(v.as_deref(), Some("0"));
    // A zero quaternion is refused: three components at zero are fine, the fourth is not.
    h.state_mut().select(1);
    h.run_steps(2);
    for c in ["q0", "q1", "q2"] {
        h.get_by_role_and_label(Role::TextInput, &format!("Q {c}")).set_text_value_accesskit("0");
        h.run_steps(2);
    }
    assert_ne!(h.state().project().keyframes[1].q, [0.0; 4]);
    h.get_by_role_and_label(Role::TextInput, "Q q3").set_text_value_accesskit("0");
    h.run_steps(2);
    assert_ne!(h.state().project().keyframes[1].q, [0.0; 4]);
    assert!(h.state().field_errors().iter().any(|e| e.contains("zero")), "{:?}", h.state().field_errors());
    // A time that does not increase is refused with the solver's message.
    h.get_by_role_and_label(Role::TextInput, "Time").set_text_value_accesskit("99");
    h.run_steps(2);
    assert_ne!(h.state().project().keyframes[1].time, Some(99.0));
    assert!(h.state().field_errors().iter().any(|e| e.contains("does not increase")), "{:?}", h.state().field_errors());
}

#[test]
fn pinning_copies_the_estimate_and_unpinning_clears() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().select(2);
    h.run_steps(2);
    assert!(h.state().project().keyframes[2].u3.is_none());
    let interpolated = h.state().document().motion.data().u3[2];
    h.get_by_role_and_label(Role::CheckBox, "U^[3]").click();
    h.run_steps(2);
    let pinned = h.state().project().keyframes[2].u3.expect("pinned");
    let want = h.state().document().motion.data().to_project_scale(2, interpolated);
    assert!((glam::DVec4::from_array(pinned) - want).length() < 1e-12);
    // The motion is unchanged by pinning the value it already used.
    assert_eq!(h.state().document().motion.data().u3[2], interpolated);
    h.get_by_role_and_label(Role::CheckBox, "U^[3]").click();
    h.run_steps(2);
    assert!(h.state().project().keyframes[2].u3.is_none());
}

#[test]
fn dragging_the_beta_point_out_of_its_region_names_the_failure() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().select(2);
    h.run_steps(3);
    let region = h.state().document().region(2).unwrap().clone();
    assert!(region.current_admissible);
    let (v, d) = (region.vertex.unwrap(), region.direction.unwrap());
    let dist = ((region.current[0] - v[0]).powi(2) + (region.current[1] - v[1]).powi(2)).sqrt();
    // Beyond the vertex, against the bisector: outside every wedge of Fig. 1.
    let target = [v[0] - 0.3 * dist * d[0], v[1] - 0.3 * dist * d[1]];
    assert!(!region.contains(target));
    let from = h.state().beta_point_screen_pos().expect("point drawn");
    h.hover_at(from);
    h.run_steps(1);
    h.drag_at(from);
    h.run_steps(1);
    // Move towards where the target is drawn (the view may follow the point).
    let mut to = from;
    for i in 1..=8 {
        let goal = h.state().regions_plot_pos(target).expect("target on screen");
        to = from + (goal - from) * (i as f32 / 8.0);
        h.hover_at(to);
        h.run_steps(1);
    }
    // While dragging the motion re-solves live.
    assert!(h.state().project().keyframes[2].u3.is_some());
    h.drop_at(to);
    h.run_steps(3);
    let region = h.state().document().region(2).unwrap().clone();
    assert!(!region.current_admissible, "{:?} target {target:?}", region.current);
    let violated = region.violated(region.current);
    assert!(!violated.is_empty());
    assert!(h.query_all_by_label_contains("violated").next().is_some());
    assert!(h.query_all_by_label_contains(&format!("{} violated: Theorem 2", violated[0])).next().is_some());
    // The drag is one undo step.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert!(h.state().project().keyframes[2].u3.is_none());
}

#[test]
fn beta_point_through_the_api_and_root_choice() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = on_example(dir.path(), 0);
    // Example 1, segment 1 has two admissible roots: choose the other one.
    let seg = h.state().document().segments[0].clone();
    assert!(seg.candidates.len() >= 2);
    let other = if seg.chosen == Some(0) { 1 } else { 0 };
    let p = g3motion::editor::keyframes::set_root_choice(
        h.state().project(),
        1,
        Some(g3motion_solver::RootChoice::Index(other)),
    );
    h.state_mut().commit(p, "root").unwrap();
    assert_eq!(h.state().document().segments[0].chosen, Some(other));
    // The last knot's plane: move the point far across (26).
    let n = h.state().document().keyframe_count() - 1;
    let r = h.state().document().region(n).unwrap().clone();
    let hp = r.half_planes[0];
    let far = [r.current[0] + 1e3 * hp.normal[0], r.current[1] + 1e3 * hp.normal[1]];
    h.state_mut().set_beta_point(n, far).unwrap();
    let r2 = h.state().document().region(n).unwrap();
    assert_eq!(r2.violated(r2.current), vec!["(26)"]);
}

#[test]
fn a_near_pole_is_flagged_in_the_segment_list() {
    // Example 4's first segment is admissible but its quaternion nearly vanishes near t = 0.
    let dir = tempfile::tempdir().unwrap();
    let mut h = on_example(dir.path(), 3);
    h.run_steps(2);
    let (_, r) = h.state().document().segments[0].norm_minimum.expect("segment 1 is solved");
    assert!(r < 1e-2, "{r}");
    assert!(h.query_all_by_label_contains("Segment 1: |q|² dips to").next().is_some());
    assert!(h.query_all_by_label_contains("Segment 2: |q|² dips to").next().is_none());
}
