//! Image snapshots of the whole editor rendered headless with the wgpu harness (lavapipe
//! here), so the 3D viewport, the Fig. 1 panel and the plots appear. Create or update them
//! with `UPDATE_SNAPSHOTS=1`.

mod editor_common;

use editor_common::{config, wgpu_harness};
use g3motion::editor::EditorConfig;

fn snapshot_config(dir: &std::path::Path) -> EditorConfig {
    EditorConfig { show_frame_times: false, ..config(dir) }
}

#[test]
fn editor_window() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = wgpu_harness(snapshot_config(dir.path()));
    h.state_mut().select(2);
    h.run_steps(4);
    assert!(h.state().renders() > 0, "the viewport was not rendered");
    h.snapshot("editor_window");
}

#[test]
fn editor_failing_segment_and_point_outside() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = wgpu_harness(snapshot_config(dir.path()));
    h.state_mut().load_example(0);
    h.state_mut().select(2);
    h.run_steps(4);
    // Example 1: segment 3 fails (dashed red), the knot-2 point lies outside its region.
    assert!(h.state().document().segments[2].error.is_some());
    h.snapshot("editor_failing_segment");
}
