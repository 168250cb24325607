//! File > Export: through the menu, a glTF file is written on a worker thread with progress, and
//! the result is reported in the window; a bad path is reported, not a panic; Example 4's
//! near-pole warnings (Blender's timeline) are shown as the command line prints them.

mod editor_common;

use editor_common::{config, on_example};
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;

#[test]
fn file_export_writes_a_gltf_through_the_menu() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = on_example(dir.path(), 1);
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Export glTF").click();
    h.run_steps(2);
    assert!(h.state_mut().export_panel().open);
    let out = dir.path().join("example2.glb");
    h.state_mut().export_panel().path = out.display().to_string();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Export").click();
    let mut saw_running = false;
    for _ in 0..600 {
        h.run_steps(1);
        saw_running |= h.state_mut().export_panel().running();
        if h.state_mut().export_panel().last.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let last = h.state_mut().export_panel().last.clone().expect("the export finished");
    let text = last.expect("the export succeeded");
    assert!(text.contains("samples"), "{text}");
    assert!(saw_running || text.contains("wrote"));
    // The re-import check of the adaptive sampling, met: with the summary.
    assert!(text.contains("g3motion import of the file (every sample a keyframe)"), "{text}");
    let bytes = std::fs::read(&out).unwrap();
    let (doc, _, _) = gltf::import_slice(&bytes).unwrap();
    assert_eq!(doc.animations().count(), 1);
    assert!(h.query_by_label_contains("wrote").is_some());
    // Example 2 has no near pole: no warning.
    assert!(h.state_mut().export_panel().warnings.is_empty());

    // A directory that does not exist: an error in the window, nothing else changes.
    let _ = config(dir.path());
    h.state_mut().export_panel().path = dir.path().join("no/such/dir/x.glb").display().to_string();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Export").click();
    for _ in 0..600 {
        h.run_steps(1);
        if h.state_mut().export_panel().last.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let err = h.state_mut().export_panel().last.clone().unwrap().unwrap_err();
    assert!(err.contains("no/such/dir"), "{err}");
}

/// Clicks Export and waits for the worker.
fn export_and_wait(h: &mut egui_kittest::Harness<'static, g3motion::editor::EditorApp>) -> String {
    h.get_by_role_and_label(Role::Button, "Export").click();
    for _ in 0..2000 {
        h.run_steps(1);
        if h.state_mut().export_panel().last.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let last = h.state_mut().export_panel().last.clone().expect("the export finished");
    h.run_steps(2);
    last.expect("the export succeeded")
}

#[test]
fn file_export_shows_the_near_pole_warnings_of_example_4() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = on_example(dir.path(), 3);
    h.state_mut().export_panel().show(None);
    h.state_mut().export_panel().path = dir.path().join("example4.glb").display().to_string();
    h.run_steps(2);
    assert!(h.query_by_label_contains("Blender frame rate").is_some());
    for fps in [24.0, 60.0] {
        h.state_mut().export_panel().fps_hint = fps;
        h.run_steps(2);
        let summary = export_and_wait(&mut h);
        assert!(summary.contains("samples"), "{summary}");
        let warnings = h.state_mut().export_panel().warnings.clone();
        // Two near-pole spans for Blender, and the re-import check, which the near poles
        // keep out of the tolerance (where the fps hint's spacing keeps samples apart).
        assert_eq!(warnings.len(), 3, "{warnings:?}");
        let needle = format!("Blender's timeline at {fps} fps");
        assert!(warnings[..2].iter().all(|w| w.contains(&needle) && w.contains("m off there")), "{warnings:?}");
        assert!(
            warnings[2].contains("g3motion import of the file") && warnings[2].contains("out of the tolerance"),
            "{warnings:?}"
        );
        // Shown in the window, each one.
        assert_eq!(h.query_all_by_label_contains(&needle).count(), 2);
        assert!(h.query_by_label_contains("g3motion import of the file").is_some());
    }
    // 0 turns the spacing off: no warnings.
    h.state_mut().export_panel().fps_hint = 0.0;
    h.run_steps(2);
    export_and_wait(&mut h);
    // No Blender warning, and none of the re-import check: without the spacing, samples come
    // close enough at the near poles for the G^3 re-import too.
    let warnings = h.state_mut().export_panel().warnings.clone();
    assert!(warnings.is_empty(), "{warnings:?}");
}
