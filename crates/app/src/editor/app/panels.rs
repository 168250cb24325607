//! The editor's panels: the menu bar, the status bar, the transport bar, the bottom panel (the
//! Fig. 1 plane and the plots along the motion) and the viewport with its gizmo and overlays.

use super::actions::{Action, menu_text};
use super::dialogs::{Dialog, PendingAction};
use super::{EditorApp, FrameTimes};
use crate::editor::examples::{EXAMPLES, TURNTABLE};
use crate::editor::gizmo::GizmoMode;
use crate::editor::keyframes::KeyframeAction;
use crate::editor::regions_plot::u3_for_point;
use crate::editor::theme;
use crate::editor::viewport::{RenderKey, View};
use egui::{Color32, RichText, Ui};
use std::time::Duration;

impl EditorApp {
    /// The menu bar; the entries with shortcuts run [`Action`]s and show their keys.
    pub(super) fn menu_bar(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        let mut run = None;
        let item = |ui: &mut Ui, label: &str, action: Action, enabled: bool, run: &mut Option<Action>| {
            if ui.add_enabled(enabled, egui::Button::new(label).shortcut_text(menu_text(action))).clicked() {
                *run = Some(action);
            }
        };
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                item(ui, "New", Action::New, true, &mut run);
                item(ui, "Open…", Action::Open, true, &mut run);
                item(ui, "Save", Action::Save, true, &mut run);
                item(ui, "Save As…", Action::SaveAs, true, &mut run);
                ui.separator();
                item(ui, "Import poses…", Action::Import, true, &mut run);
                item(ui, "Export glTF…", Action::Export, true, &mut run);
                ui.separator();
                item(ui, "Quit", Action::Quit, true, &mut run);
            });
            ui.menu_button("Edit", |ui| {
                item(ui, "Undo", Action::Undo, self.history.can_undo(), &mut run);
                item(ui, "Redo", Action::Redo, self.history.can_redo(), &mut run);
                ui.separator();
                for (label, a) in [
                    ("Add keyframe at playhead", KeyframeAction::Add),
                    ("Insert keyframe in segment", KeyframeAction::Insert),
                    ("Duplicate keyframe", KeyframeAction::Duplicate),
                    ("Delete keyframe", KeyframeAction::Delete),
                ] {
                    if ui.button(label).clicked() {
                        self.keyframe_action(a);
                    }
                }
            });
            ui.menu_button("View", |ui| {
                item(ui, "Frame all", Action::FrameAll, true, &mut run);
                ui.separator();
                let move_label = format!("Move gizmo ({})", menu_text(Action::MoveGizmo));
                ui.radio_value(&mut self.gizmo.mode, GizmoMode::Translate, move_label);
                let rotate_label = format!("Rotate gizmo ({})", menu_text(Action::RotateGizmo));
                ui.radio_value(&mut self.gizmo.mode, GizmoMode::Rotate, rotate_label);
                ui.radio_value(&mut self.gizmo.mode, GizmoMode::Off, "No gizmo");
                ui.separator();
                let mut corners = self.doc.scene_options.corner_trajectories;
                if ui.checkbox(&mut corners, "Corner trajectories").changed() {
                    self.doc.set_corner_trajectories(corners);
                }
            });
            ui.menu_button("Examples", |ui| {
                for (k, e) in EXAMPLES.iter().enumerate() {
                    if k == TURNTABLE {
                        // The paper's examples, then the motions of planar segments.
                        ui.separator();
                    }
                    if ui.button(e.title).clicked() {
                        self.request(PendingAction::Example(k));
                    }
                }
            });
            ui.menu_button("Help", |ui| {
                if ui.button("Keyboard shortcuts").clicked() {
                    self.dialog = Some(Dialog::Shortcuts);
                }
            });
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let name = if self.doc.project.name.is_empty() { "(unnamed)" } else { self.doc.project.name.as_str() };
                ui.label(RichText::new(name).weak());
            });
        });
        if let Some(a) = run {
            self.run_command(a, &ctx);
        }
    }

    pub(super) fn status_bar(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let file = self.path.as_ref().map_or("unsaved project".to_string(), |p| p.display().to_string());
            ui.label(format!("{file}{}", if self.is_dirty() { " •" } else { "" }));
            ui.separator();
            let f = self.doc.failing_count();
            if f == 0 {
                // Planar and constant segments are counted by kind ("all segments admissible (4 planar)").
                let kinds = self.doc.kinds_summary().map_or(String::new(), |k| format!(" ({k})"));
                // A dip of |q|^2 is a warning, never green.
                match self.doc.low_norm_summary() {
                    None => ui.label(RichText::new(format!("all segments admissible{kinds}")).color(theme::GOOD)),
                    Some(w) => {
                        ui.label(RichText::new(format!("all segments admissible{kinds}, but {w}")).color(theme::WARN))
                    }
                };
            } else {
                let which = self.doc.failing_summary();
                let text = if f == 1 { format!("segment {which} fails") } else { format!("segments {which} fail") };
                ui.label(RichText::new(text).color(theme::BAD));
            }
            ui.separator();
            if let Some((m, err)) = &self.message {
                let col = if *err { theme::BAD } else { ui.visuals().text_color() };
                ui.label(RichText::new(m).color(col));
            }
            if !self.show_frame_times {
                return;
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.label(
                    RichText::new(format!(
                        "editor {:.2} ms/frame · render call {:.2} ms · solve {:.0} µs",
                        FrameTimes::mean_ms(&self.frame_times.ui),
                        FrameTimes::mean_ms(&self.frame_times.render),
                        self.doc.solve_time.as_secs_f64() * 1e6
                    ))
                    .weak()
                    .small(),
                );
            });
        });
    }

    pub(super) fn transport(&mut self, ui: &mut Ui) {
        let range = self.doc.motion.time_range();
        let param = self.doc.motion.param_at_time(self.playback.time);
        let segment = self.doc.segment_label(segment_at(param, self.doc.motion.segment_count()));
        let times = self.doc.motion.data().keyframe_times();
        self.playback.ui(ui, range, param, &segment, &times);
    }

    pub(super) fn bottom(&mut self, ui: &mut Ui) {
        let h = ui.available_height().max(290.0);
        ui.columns(2, |cols| {
            cols[0].label(RichText::new("Fig. 1 — admissible region of U^[3] (Theorem 2)").strong());
            let drag = self.regions_plot.ui(&mut cols[0], &self.doc, self.selected, h - 24.0);
            if drag.started {
                self.history.begin(&self.doc.project);
                self.beta_drag = true;
            }
            if let Some(pt) = drag.point
                && let Some(u3) = u3_for_point(&self.doc, self.doc.knot(self.selected), pt)
            {
                let mut p = self.doc.project.clone();
                p.keyframes[self.selected].u3 = Some(u3);
                self.apply_live(p);
            }
            if drag.ended {
                self.history.end(&self.doc.project);
                self.beta_drag = false;
                self.info(format!("keyframe {}: U^[3] pinned from the Fig. 1 plane", self.selected));
            }
            let ui = &mut cols[1];
            ui.horizontal(|ui| {
                ui.label(RichText::new("Along the motion").strong());
                let names: Vec<String> = std::iter::once("cuboid centre".to_string())
                    .chain(self.doc.project.body_points.iter().enumerate().map(|(i, p)| format!("point {i} {p:?}")))
                    .collect();
                let sel = self.body_point.map_or(0, |i| i + 1);
                let mut s = sel.min(names.len() - 1);
                egui::ComboBox::from_label("Body point").selected_text(names[s].clone()).show_ui(ui, |ui| {
                    for (i, n) in names.iter().enumerate() {
                        ui.selectable_value(&mut s, i, n);
                    }
                });
                self.body_point = s.checked_sub(1);
            });
            if let Some(t) = self.motion_plots.ui(ui, &self.doc, self.body_point, self.playback.time) {
                let (t0, t1) = self.doc.motion.time_range();
                self.playback.time = t.clamp(t0, t1);
            }
        });
    }

    pub(super) fn viewport_ui(&mut self, ui: &mut Ui, frame: &eframe::Frame) -> Option<Duration> {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        if self.reframe {
            self.viewport.camera = self.doc.scene.camera();
            self.viewport.camera.zoom(1.3);
            self.reframe = false;
        }
        let view = View { camera: self.viewport.camera, rect };
        let sel = self.selected;
        let k = self.doc.project.keyframes[sel].clone();
        let g = if self.dialog.is_none() { self.gizmo.interact(ui, &response, &view, &k) } else { Default::default() };
        if g.started {
            self.history.begin(&self.doc.project);
        }
        if let Some(newk) = g.keyframe {
            let mut p = self.doc.project.clone();
            p.keyframes[sel] = newk;
            self.apply_live(p);
        }
        if g.ended {
            self.history.end(&self.doc.project);
            self.info(format!("keyframe {sel}: moved with the gizmo"));
        }
        self.viewport.camera_input(ui, &response, g.claimed);
        // Click on a keyframe cuboid to select it.
        if response.clicked()
            && !g.claimed
            && let Some(pos) = response.interact_pointer_pos()
        {
            let view = View { camera: self.viewport.camera, rect };
            let offset = glam::DVec3::from_array(self.doc.project.cuboid_offset);
            let mut best: Option<(usize, f32)> = None;
            for i in 0..self.doc.keyframe_count() {
                let p = self.doc.motion.keyframe_pose(i);
                let c = (p.translation + p.rotation * offset).as_vec3();
                if let Some(s) = view.project(c) {
                    let d = (s - pos).length();
                    if d < 40.0 && best.is_none_or(|(_, bd)| d < bd) {
                        best = Some((i, d));
                    }
                }
            }
            if let Some((i, _)) = best {
                self.select(i);
            }
        }
        let ppp = ui.ctx().pixels_per_point();
        let size = (((rect.width() * ppp).round() as u32).max(1), ((rect.height() * ppp).round() as u32).max(1));
        let key = RenderKey {
            revision: self.doc.revision,
            time: self.playback.time,
            camera: self.viewport.camera,
            size,
            ppp,
        };
        let renders = self.viewport.renders;
        let (doc, t) = (&self.doc, self.playback.time);
        let tex = self.viewport.texture(frame.wgpu_render_state(), key, || doc.scene.frame(&doc.motion, t));
        let rendered = (self.viewport.renders != renders).then_some(self.viewport.last_render);
        match tex {
            Some(id) => egui::Image::new(egui::load::SizedTexture::new(id, rect.size())).paint_at(ui, rect),
            None => {
                ui.painter().rect_filled(rect, 0.0, Color32::from_gray(235));
                ui.painter().text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "3D view: no wgpu renderer",
                    egui::FontId::proportional(16.0),
                    Color32::GRAY,
                );
            }
        }
        let view = View { camera: self.viewport.camera, rect };
        self.gizmo.paint(ui, &view, self.doc.project.keyframes[sel].c);
        // Overlay toolbar.
        let bar = egui::Rect::from_min_size(rect.min + egui::vec2(8.0, 8.0), egui::vec2(rect.width() - 16.0, 24.0));
        ui.scope_builder(egui::UiBuilder::new().max_rect(bar), |ui| {
            ui.horizontal(|ui| {
                ui.selectable_value(
                    &mut self.gizmo.mode,
                    GizmoMode::Translate,
                    format!("Move ({})", menu_text(Action::MoveGizmo)),
                );
                ui.selectable_value(
                    &mut self.gizmo.mode,
                    GizmoMode::Rotate,
                    format!("Rotate ({})", menu_text(Action::RotateGizmo)),
                );
                ui.selectable_value(&mut self.gizmo.mode, GizmoMode::Off, "Select");
                if ui.button(format!("Frame all ({})", menu_text(Action::FrameAll))).clicked() {
                    self.viewport.frame_all(self.doc.scene.bounds);
                }
            });
        });
        let hint = "orbit: drag · pan: right/middle drag or Shift+drag · zoom: wheel · click a cuboid to select";
        ui.painter().text(
            rect.left_bottom() + egui::vec2(8.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            hint,
            egui::FontId::proportional(11.0),
            Color32::from_gray(110),
        );
        let t = self.playback.time;
        ui.painter().text(
            rect.right_bottom() + egui::vec2(-8.0, -8.0),
            egui::Align2::RIGHT_BOTTOM,
            {
                let s = self.doc.motion.param_at_time(t);
                let segment = self.doc.segment_label(segment_at(s, self.doc.motion.segment_count()));
                format!("t = {t:.3} s   s = {s:.4}   segment {segment}")
            },
            egui::FontId::monospace(12.0),
            Color32::from_gray(60),
        );
        if ui.ctx().input(|i| !i.raw.hovered_files.is_empty()) {
            ui.painter().rect_filled(rect, 0.0, Color32::from_black_alpha(90));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "Drop a project file to open it",
                egui::FontId::proportional(22.0),
                Color32::WHITE,
            );
        }
        rendered
    }
}

/// The segment (1-based) the spline parameter `s` in `[0, n]` lies on: `s` in `[l - 1, l)`, the
/// last segment at `s = n`.
fn segment_at(s: f64, n: usize) -> usize {
    // `as` saturates: NaN and negative values give 0.
    (s as usize + 1).clamp(1, n.max(1))
}
