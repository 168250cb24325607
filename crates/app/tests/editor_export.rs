//! File > Export: through the menu, a glTF file is written on a worker thread with progress, and
//! the result is reported in the window; a bad path is reported, not a panic.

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
    let bytes = std::fs::read(&out).unwrap();
    let (doc, _, _) = gltf::import_slice(&bytes).unwrap();
    assert_eq!(doc.animations().count(), 1);
    assert!(h.query_by_label_contains("wrote").is_some());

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
