//! Shared set-up of the editor tests: a harness around the real app, with a private data
//! directory and no native dialogs.
#![allow(dead_code)]

use egui_kittest::Harness;
use g3motion::editor::{EditorApp, EditorConfig};
use std::path::Path;

/// The window size of the tests.
pub const SIZE: [f32; 2] = [1440.0, 900.0];

/// A config whose files go to `dir`.
pub fn config(dir: &Path) -> EditorConfig {
    EditorConfig {
        data_dir: Some(dir.to_path_buf()),
        offer_recovery: false,
        native_dialogs: false,
        ..EditorConfig::default()
    }
}

/// The editor without a GPU (the viewport shows a placeholder).
pub fn harness(config: EditorConfig) -> Harness<'static, EditorApp> {
    let mut h = Harness::builder()
        .with_size(SIZE)
        .with_step_dt(1.0 / 60.0)
        .build_eframe(move |cc| EditorApp::new(cc, config).expect("editor"));
    h.run_steps(3);
    h
}

/// The editor with the wgpu renderer (lavapipe here), so the 3D viewport is drawn.
pub fn wgpu_harness(config: EditorConfig) -> Harness<'static, EditorApp> {
    let mut h =
        Harness::builder().with_size(SIZE).wgpu().build_eframe(move |cc| EditorApp::new(cc, config).expect("editor"));
    h.run_steps(3);
    h
}

/// The editor on example `k` (0-based).
pub fn on_example(dir: &Path, k: usize) -> Harness<'static, EditorApp> {
    let mut h = harness(config(dir));
    h.state_mut().load_example(k);
    h.run_steps(3);
    h
}
