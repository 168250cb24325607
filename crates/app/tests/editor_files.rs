//! Files: save then open gives the same project; a corrupted or invalid file leaves the open
//! project untouched with a message; the recovery file is offered at the next start; unsaved
//! changes are guarded on close; the editor's own path dialog opens files.

mod editor_common;

use editor_common::{config, harness};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use g3motion::editor::app::{Dialog, PendingAction};

#[test]
fn save_then_open_gives_the_same_project() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    // An edit, so the saved project is not just the example.
    h.get_by_role_and_label(Role::TextInput, "Gamma").set_text_value_accesskit("117.5");
    h.run_steps(2);
    assert!(h.state().is_dirty());
    let path = dir.path().join("saved.json");
    h.state_mut().save_to(&path).unwrap();
    assert!(!h.state().is_dirty());
    let saved = h.state().project().clone();
    // No temporary file is left next to it.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(names.iter().all(|n| !n.to_string_lossy().contains(".tmp")), "{names:?}");
    h.state_mut().load_example(0);
    assert_ne!(h.state().project(), &saved);
    h.state_mut().open_path(&path).unwrap();
    h.run_steps(2);
    assert_eq!(h.state().project(), &saved);
    assert_eq!(h.state().path(), Some(path.as_path()));
    assert_eq!(g3motion_solver::Project::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap(), saved);
}

#[test]
fn a_corrupted_file_leaves_the_state_intact() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.get_by_role_and_label(Role::TextInput, "Gamma").set_text_value_accesskit("42");
    h.run_steps(2);
    let before = h.state().project().clone();
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{\"keyframes\": [\n  {\"q\": [1, 0, 0, 0]},\n  {\"q\": [0, 1, \"x\", 0]}\n]}").unwrap();
    let err = h.state_mut().open_path(&bad).unwrap_err().to_string();
    assert!(err.contains("line 3"), "{err}");
    assert!(err.contains("keyframes[1].q[2]"), "{err}");
    h.run_steps(2);
    assert_eq!(h.state().project(), &before);
    assert!(h.state().is_dirty());
    assert!(matches!(h.state().dialog(), Some(Dialog::Error(_))));
    assert!(h.query_all_by_label_contains("keyframes[1].q[2]").next().is_some());
    h.get_by_label("OK").click();
    h.run_steps(2);
    assert!(h.state().dialog().is_none());
    // Valid JSON whose data cannot be interpolated: refused too.
    let zero = dir.path().join("zero.json");
    std::fs::write(&zero, r#"{"keyframes": [{"q": [1,0,0,0]}, {"q": [0,0,0,0]}]}"#).unwrap();
    let err = h.state_mut().open_path(&zero).unwrap_err().to_string();
    assert!(err.contains("zero"), "{err}");
    assert_eq!(h.state().project(), &before);
    // A missing file as well.
    assert!(h.state_mut().open_path(&dir.path().join("missing.json")).is_err());
    assert_eq!(h.state().project(), &before);
}

#[test]
fn recovery_is_offered_at_the_next_start() {
    let dir = tempfile::tempdir().unwrap();
    let edited = {
        let mut h = harness(config(dir.path()));
        h.get_by_role_and_label(Role::TextInput, "Gamma").set_text_value_accesskit("77");
        h.run_steps(2);
        h.state_mut().autosave_now();
        assert!(dir.path().join("recovery.json").exists());
        h.state().project().clone()
    };
    let mut cfg = config(dir.path());
    cfg.offer_recovery = true;
    let mut h = harness(cfg);
    assert!(matches!(h.state().dialog(), Some(Dialog::Recovery(_))));
    h.get_by_label("Restore").click();
    h.run_steps(2);
    assert_eq!(h.state().project(), &edited);
    assert!(h.state().is_dirty());
}

#[test]
fn unsaved_changes_are_guarded() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.get_by_role_and_label(Role::TextInput, "Gamma").set_text_value_accesskit("5");
    h.run_steps(2);
    let edited = h.state().project().clone();
    // Opening an example asks first; Cancel keeps the project.
    h.state_mut().request(PendingAction::Example(0));
    h.run_steps(2);
    assert!(matches!(h.state().dialog(), Some(Dialog::Unsaved(_))));
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert_eq!(h.state().project(), &edited);
    // A close request from the window is cancelled and asks too.
    h.input_mut().viewports.entry(egui::ViewportId::ROOT).or_default().events.push(egui::ViewportEvent::Close);
    h.run_steps(2);
    assert!(matches!(h.state().dialog(), Some(Dialog::Unsaved(PendingAction::Close))));
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    // Discard runs the action.
    h.state_mut().request(PendingAction::Example(0));
    h.run_steps(2);
    h.get_by_label("Discard").click();
    h.run_steps(2);
    assert!(h.state().project().name.starts_with("Example 1"));
}

#[test]
fn the_path_dialog_opens_and_saves() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    let path = dir.path().join("via-dialog.json");
    // Ctrl+Shift+S: Save As with the editor's own dialog (no native dialogs in tests).
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::S);
    h.run_steps(2);
    assert!(matches!(h.state().dialog(), Some(Dialog::Path { .. })));
    h.get_by_role_and_label(Role::TextInput, "Path").set_text_value_accesskit(path.to_str().unwrap());
    h.run_steps(1);
    h.get_by_label("Save").click();
    h.run_steps(2);
    assert!(path.exists());
    assert_eq!(h.state().path(), Some(path.as_path()));
    // Ctrl+O, a wrong path: the error is shown in the dialog, the project stays.
    let before = h.state().project().clone();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run_steps(2);
    h.get_by_role_and_label(Role::TextInput, "Path").set_text_value_accesskit("/nonexistent/x.json");
    h.run_steps(1);
    h.get_by_label("Open").click();
    h.run_steps(2);
    assert!(matches!(h.state().dialog(), Some(Dialog::Path { error: Some(_), .. })));
    assert_eq!(h.state().project(), &before);
}
