//! File > Import: through the menu, a CSV of poses is imported on a worker thread (thinned, with
//! progress), the report shown in the window, and the project loaded unsaved; a bad file is
//! reported in the window and leaves the open project untouched.

mod editor_common;

use editor_common::on_example;
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;

fn wait(h: &mut egui_kittest::Harness<'static, g3motion::editor::EditorApp>) -> bool {
    let mut saw_running = false;
    for _ in 0..3000 {
        h.run_steps(1);
        saw_running |= h.state_mut().import_panel().running();
        if h.state_mut().import_panel().last.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    saw_running
}

#[test]
fn file_import_loads_a_thinned_csv_through_the_menu() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("poses.csv");
    let mut text = String::from("time,x,y,z,qw,qx,qy,qz\n");
    for i in 0..41 {
        let t = i as f64 * 0.05;
        let (s, c) = (0.4 * t).sin_cos();
        text.push_str(&format!("{t},{},{},{},{c},0,0,{s}\n", t.cos(), t.sin(), 0.2 * t));
    }
    std::fs::write(&csv, text).unwrap();
    let mut h = on_example(dir.path(), 1);
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Import poses").click();
    h.run_steps(2);
    assert!(h.state_mut().import_panel().open);
    h.get_by_role_and_label(Role::TextInput, "Import file").set_text_value_accesskit(csv.to_str().unwrap());
    h.run_steps(2);
    assert!(h.state_mut().import_panel().thin, "thinning is on by default");
    h.get_by_role_and_label(Role::Button, "Import").click();
    wait(&mut h);
    let report = h.state_mut().import_panel().last.clone().expect("finished").expect("succeeded");
    assert!(report.contains("of 41 samples as keyframes"), "{report}");
    h.run_steps(3);
    let p = h.state().project().clone();
    assert!(p.keyframes.len() >= 2 && p.keyframes.len() < 41, "{} keyframes", p.keyframes.len());
    assert!(p.name.contains("poses.csv"), "{}", p.name);
    assert!(h.state().is_dirty(), "an imported project is unsaved");
    assert!(h.query_by_label_contains("max rotation error").is_some());

    // A file whose times go backwards: the error in the window, the project unchanged.
    std::fs::write(&csv, "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n0.5,0,0,0,1,0,0,0\n").unwrap();
    h.get_by_role_and_label(Role::Button, "Import").click();
    wait(&mut h);
    let err = h.state_mut().import_panel().last.clone().unwrap().unwrap_err();
    assert!(err.contains("poses.csv: line 4"), "{err}");
    h.run_steps(3);
    assert_eq!(h.state().project(), &p);
    assert!(h.query_by_label_contains("line 4").is_some());
}
