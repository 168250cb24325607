//! A small transform gizmo drawn with egui over the viewport: three world-axis arrows and a
//! centre square move the selected keyframe's centre (the body origin `C_i`), three rings
//! rotate its orientation about world axes through `C_i`. Hold Ctrl to snap (0.1 of the
//! handle length / 15°).
//!
//! A rotation turns the keyframe's pinned `U`, `U^[2]`, `U^[3]` with it (left multiplication by
//! the same rotation quaternion), so pinned derivative data keep their meaning relative to the
//! body.

use super::viewport::View;
use egui::{Color32, Pos2, Response, Stroke, Ui};
use g3motion_solver::Keyframe;
use g3motion_solver::quat::mul;
use glam::{DQuat, DVec3, DVec4, Vec3};
use serde::{Deserialize, Serialize};

/// What the gizmo does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum GizmoMode {
    /// Move the centre.
    #[default]
    Translate,
    /// Rotate the orientation.
    Rotate,
    /// Hidden.
    Off,
}

/// A handle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Handle {
    /// Arrow along world axis 0, 1, 2.
    Axis(usize),
    /// Move in the screen plane.
    Plane,
    /// Ring about world axis 0, 1, 2.
    Ring(usize),
}

#[derive(Clone, Debug)]
struct Drag {
    handle: Handle,
    start_pointer: Pos2,
    start: Keyframe,
    /// The screen vector of the handle's axis at the start (translation).
    axis_screen: egui::Vec2,
    length: f32,
    world_per_point: f32,
    centre_screen: Pos2,
}

/// The gizmo's state.
#[derive(Clone, Debug, Default)]
pub struct Gizmo {
    /// The mode.
    pub mode: GizmoMode,
    drag: Option<Drag>,
    hovered: Option<Handle>,
}

/// What an interaction did.
#[derive(Clone, Debug, Default)]
pub struct GizmoResult {
    /// The pointer is on the gizmo or dragging it: the camera must not move.
    pub claimed: bool,
    /// A drag started this frame.
    pub started: bool,
    /// The keyframe as the drag makes it.
    pub keyframe: Option<Keyframe>,
    /// The drag ended this frame.
    pub ended: bool,
}

const AXES: [Vec3; 3] = [Vec3::X, Vec3::Y, Vec3::Z];
const COLORS: [Color32; 3] =
    [Color32::from_rgb(220, 45, 40), Color32::from_rgb(40, 160, 50), Color32::from_rgb(40, 90, 230)];
const HANDLE_POINTS: f32 = 90.0;
const PICK: f32 = 8.0;

fn seg_distance(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

fn ring_points(view: &View, c: Vec3, axis: usize, radius: f32) -> Vec<Pos2> {
    let e = AXES[axis];
    let u = AXES[(axis + 1) % 3];
    let v = e.cross(u);
    (0..=64)
        .filter_map(|i| {
            let a = i as f32 / 64.0 * std::f32::consts::TAU;
            view.project(c + radius * (a.cos() * u + a.sin() * v))
        })
        .collect()
}

fn rotate_keyframe(k: &Keyframe, r: DQuat) -> Keyframe {
    let rv = DVec4::new(r.w, r.x, r.y, r.z);
    let turn = |q: [f64; 4]| mul(rv, DVec4::from_array(q)).to_array();
    let mut out = k.clone();
    out.q = turn(k.q);
    out.u = k.u.map(turn);
    out.u2 = k.u2.map(turn);
    out.u3 = k.u3.map(turn);
    out
}

impl Gizmo {
    /// A gizmo in `mode`.
    pub fn new(mode: GizmoMode) -> Self {
        Gizmo { mode, ..Gizmo::default() }
    }

    /// Whether a drag is in progress.
    pub fn dragging(&self) -> bool {
        self.drag.is_some()
    }

    fn pick(&self, view: &View, c: Vec3, pointer: Pos2) -> Option<Handle> {
        let cs = view.project(c)?;
        let len = HANDLE_POINTS * view.world_per_point(c);
        match self.mode {
            GizmoMode::Off => None,
            GizmoMode::Translate => {
                if (pointer - cs).abs().max_elem() < 9.0 {
                    return Some(Handle::Plane);
                }
                let mut best: Option<(Handle, f32)> = None;
                for (i, axis) in AXES.iter().enumerate() {
                    if let Some(tip) = view.project(c + *axis * len) {
                        let d = seg_distance(pointer, cs, tip);
                        if d < PICK && best.is_none_or(|(_, bd)| d < bd) {
                            best = Some((Handle::Axis(i), d));
                        }
                    }
                }
                best.map(|b| b.0)
            }
            GizmoMode::Rotate => {
                let mut best: Option<(Handle, f32)> = None;
                for i in 0..3 {
                    let pts = ring_points(view, c, i, len);
                    for w in pts.windows(2) {
                        let d = seg_distance(pointer, w[0], w[1]);
                        if d < PICK && best.is_none_or(|(_, bd)| d < bd) {
                            best = Some((Handle::Ring(i), d));
                        }
                    }
                }
                best.map(|b| b.0)
            }
        }
    }

    /// Handles the pointer over the viewport for the selected keyframe `k`.
    pub fn interact(&mut self, ui: &Ui, response: &Response, view: &View, k: &Keyframe) -> GizmoResult {
        let mut out = GizmoResult::default();
        if self.mode == GizmoMode::Off {
            self.drag = None;
            return out;
        }
        let c = DVec3::from_array(k.c).as_vec3();
        let hover_pos = response.hover_pos();
        if self.drag.is_none() {
            self.hovered = hover_pos.and_then(|p| self.pick(view, c, p));
        }
        let press_origin = ui.input(|i| i.pointer.press_origin());
        if response.drag_started_by(egui::PointerButton::Primary)
            && !ui.input(|i| i.modifiers.shift)
            && let Some(origin) = press_origin
            && let Some(handle) = self.pick(view, c, origin)
            && let Some(cs) = view.project(c)
        {
            let wpp = view.world_per_point(c);
            let len = HANDLE_POINTS * wpp;
            let axis_screen = match handle {
                Handle::Axis(i) => view.project(c + AXES[i] * len).map(|t| t - cs).unwrap_or(egui::Vec2::X),
                _ => egui::Vec2::ZERO,
            };
            self.drag = Some(Drag {
                handle,
                start_pointer: origin,
                start: k.clone(),
                axis_screen,
                length: len,
                world_per_point: wpp,
                centre_screen: cs,
            });
            out.started = true;
        }
        if let Some(d) = &self.drag {
            out.claimed = true;
            if let Some(p) = ui.input(|i| i.pointer.latest_pos()) {
                let snap = ui.input(|i| i.modifiers.command);
                let m = p - d.start_pointer;
                let c0 = DVec3::from_array(d.start.c);
                let new = match d.handle {
                    Handle::Axis(i) => {
                        let a = d.axis_screen;
                        let mut t = m.dot(a) / a.length_sq().max(1e-6) * d.length;
                        if snap {
                            let step = 0.1 * d.length;
                            t = (t / step).round() * step;
                        }
                        let mut k2 = d.start.clone();
                        k2.c = (c0 + AXES[i].as_dvec3() * f64::from(t)).to_array();
                        k2
                    }
                    Handle::Plane => {
                        let cam = view.camera;
                        let delta = (cam.right() * m.x - cam.up() * m.y) * d.world_per_point;
                        let mut k2 = d.start.clone();
                        k2.c = (c0 + delta.as_dvec3()).to_array();
                        k2
                    }
                    Handle::Ring(i) => {
                        let ang = |q: Pos2| (-(q.y - d.centre_screen.y)).atan2(q.x - d.centre_screen.x);
                        let mut delta = ang(p) - ang(d.start_pointer);
                        if delta > std::f32::consts::PI {
                            delta -= std::f32::consts::TAU;
                        } else if delta < -std::f32::consts::PI {
                            delta += std::f32::consts::TAU;
                        }
                        let toward = AXES[i].dot(view.camera.eye() - c).signum();
                        let mut angle = f64::from(delta * toward);
                        if snap {
                            let step = 15f64.to_radians();
                            angle = (angle / step).round() * step;
                        }
                        rotate_keyframe(&d.start, DQuat::from_axis_angle(AXES[i].as_dvec3(), angle))
                    }
                };
                if &new != k {
                    out.keyframe = Some(new);
                }
            }
            let released = !ui.input(|i| i.pointer.primary_down());
            if released || response.drag_stopped() {
                self.drag = None;
                out.ended = true;
            }
        } else if self.hovered.is_some() {
            out.claimed = true;
        }
        out
    }

    /// Draws the gizmo for a keyframe with centre `c`.
    pub fn paint(&self, ui: &Ui, view: &View, c: [f64; 3]) {
        if self.mode == GizmoMode::Off {
            return;
        }
        let c = DVec3::from_array(c).as_vec3();
        let Some(cs) = view.project(c) else { return };
        let painter = ui.painter().with_clip_rect(view.rect);
        let len = HANDLE_POINTS * view.world_per_point(c);
        let active = self.drag.as_ref().map(|d| d.handle).or(self.hovered);
        let highlight = Color32::from_rgb(255, 200, 40);
        match self.mode {
            GizmoMode::Translate => {
                for (i, axis) in AXES.iter().enumerate() {
                    let Some(tip) = view.project(c + *axis * len) else { continue };
                    let on = active == Some(Handle::Axis(i));
                    let col = if on { highlight } else { COLORS[i] };
                    painter.line_segment([cs, tip], Stroke::new(if on { 4.0 } else { 3.0 }, col));
                    let dir = (tip - cs).normalized();
                    let side = egui::vec2(-dir.y, dir.x) * 5.0;
                    painter.add(egui::Shape::convex_polygon(
                        vec![tip + dir * 10.0, tip + side, tip - side],
                        col,
                        Stroke::NONE,
                    ));
                    painter.text(
                        tip + dir * 18.0,
                        egui::Align2::CENTER_CENTER,
                        ["X", "Y", "Z"][i],
                        egui::FontId::proportional(12.0),
                        col,
                    );
                }
                let on = active == Some(Handle::Plane);
                painter.rect(
                    egui::Rect::from_center_size(cs, egui::vec2(12.0, 12.0)),
                    2.0,
                    if on { highlight } else { Color32::from_white_alpha(200) },
                    Stroke::new(1.5, Color32::from_gray(40)),
                    egui::StrokeKind::Middle,
                );
            }
            GizmoMode::Rotate => {
                for (i, colour) in COLORS.iter().enumerate() {
                    let on = active == Some(Handle::Ring(i));
                    let pts = ring_points(view, c, i, len);
                    painter.add(egui::Shape::line(
                        pts,
                        Stroke::new(if on { 4.0 } else { 2.5 }, if on { highlight } else { *colour }),
                    ));
                }
                painter.circle_filled(cs, 3.0, Color32::from_gray(40));
            }
            GizmoMode::Off => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_turns_pinned_derivatives() {
        let mut k = Keyframe::pose([1.0, 0.0, 0.0, 0.0], [0.0; 3]);
        k.u = Some([0.0, 0.0, 0.0, 0.5]);
        let r = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
        let k2 = rotate_keyframe(&k, r);
        assert!((k2.q[0] - r.w).abs() < 1e-12 && (k2.q[3] - r.z).abs() < 1e-12);
        assert!(k2.u.is_some() && k2.u2.is_none());
    }
}
