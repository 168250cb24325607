//! The 3D viewport: the offscreen renderer's texture shown as an egui image, and the camera
//! controls (orbit: left drag; pan: middle or right drag, or Shift + left drag; zoom: wheel;
//! frame all: F).
//!
//! The scene is rendered into a texture of the viewport's physical size only when something
//! it shows changed (scene revision, time, camera, size); otherwise the last texture is shown.

use eframe::egui_wgpu::RenderState;
use egui::{Pos2, Rect, Response, Ui, Vec2};
use g3motion_render::{OrbitCamera, Renderer, Scene};
use glam::Vec3;
use std::time::{Duration, Instant};

/// What a rendered frame depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderKey {
    /// The document's revision.
    pub revision: u64,
    /// The playhead.
    pub time: f64,
    /// The camera.
    pub camera: OrbitCamera,
    /// Target size in physical pixels.
    pub size: (u32, u32),
    /// Pixels per point.
    pub ppp: f32,
}

struct Gpu {
    renderer: Renderer,
    texture: Option<(egui::TextureId, u64)>,
}

/// The viewport's state.
pub struct Viewport {
    /// The camera.
    pub camera: OrbitCamera,
    gpu: Option<Gpu>,
    last_key: Option<RenderKey>,
    /// CPU time of the last render call (scene batching, upload, submission).
    pub last_render: Duration,
    /// Frames rendered so far.
    pub renders: u64,
}

impl std::fmt::Debug for Viewport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Viewport").field("camera", &self.camera).field("renders", &self.renders).finish()
    }
}

/// Where the viewport is on screen and how the camera projects into it (in points).
#[derive(Clone, Copy, Debug)]
pub struct View {
    /// The camera.
    pub camera: OrbitCamera,
    /// The viewport's rectangle.
    pub rect: Rect,
}

impl View {
    /// The screen position of a world point, `None` behind the camera.
    pub fn project(&self, p: Vec3) -> Option<Pos2> {
        let (w, h) = (self.rect.width().max(1.0), self.rect.height().max(1.0));
        let clip = self.camera.view_proj(w / h) * p.extend(1.0);
        if !clip.is_finite() || clip.w < self.camera.near() {
            return None;
        }
        let ndc = clip.truncate().truncate() / clip.w;
        Some(Pos2::new(self.rect.min.x + (ndc.x * 0.5 + 0.5) * w, self.rect.min.y + (0.5 - ndc.y * 0.5) * h))
    }

    /// World units per point at the depth of `p`.
    pub fn world_per_point(&self, p: Vec3) -> f32 {
        let depth = (p - self.camera.eye()).dot(self.camera.forward()).max(self.camera.near());
        2.0 * depth * (0.5 * self.camera.fov_y).tan() / self.rect.height().max(1.0)
    }
}

impl Default for Viewport {
    fn default() -> Self {
        Viewport { camera: OrbitCamera::default(), gpu: None, last_key: None, last_render: Duration::ZERO, renders: 0 }
    }
}

impl Viewport {
    /// Frames the box `lo..hi`.
    pub fn frame_all(&mut self, bounds: (Vec3, Vec3)) {
        self.camera.frame_bounds(bounds.0, bounds.1);
    }

    /// Camera controls from the viewport's response; returns whether the camera moved.
    pub fn camera_input(&mut self, ui: &Ui, response: &Response, claimed: bool) -> bool {
        let before = self.camera;
        let h = response.rect.height();
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        if !claimed && delta != Vec2::ZERO {
            if response.dragged_by(egui::PointerButton::Secondary)
                || response.dragged_by(egui::PointerButton::Middle)
                || (shift && response.dragged_by(egui::PointerButton::Primary))
            {
                self.camera.pan(delta.x, delta.y, h);
            } else if response.dragged_by(egui::PointerButton::Primary) {
                self.camera.orbit(delta.x, delta.y);
            }
        }
        if response.hovered() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            if scroll != 0.0 {
                self.camera.zoom((scroll * 0.003).exp());
            }
            if zoom != 1.0 {
                self.camera.zoom(zoom);
            }
        }
        self.camera != before
    }

    /// Renders (if `key` changed) and returns the texture to show; `None` without wgpu.
    pub fn texture(
        &mut self,
        rs: Option<&RenderState>,
        key: RenderKey,
        scene: impl FnOnce() -> Scene,
    ) -> Option<egui::TextureId> {
        let rs = rs?;
        let (w, h) = key.size;
        let gpu = self.gpu.get_or_insert_with(|| Gpu { renderer: Renderer::new(&rs.device, w, h), texture: None });
        gpu.renderer.resize(&rs.device, w, h);
        if self.last_key != Some(key) {
            let mut s = scene();
            for l in &mut s.polylines {
                l.width_px *= key.ppp;
            }
            for m in &mut s.markers {
                m.size_px *= key.ppp;
            }
            let start = Instant::now();
            gpu.renderer.render(&rs.device, &rs.queue, &s, &key.camera);
            self.last_render = start.elapsed();
            self.renders += 1;
            self.last_key = Some(key);
        }
        let generation = gpu.renderer.generation();
        let id = match gpu.texture {
            Some((id, g)) if g == generation => id,
            Some((id, _)) => {
                rs.renderer.write().update_egui_texture_from_wgpu_texture(
                    &rs.device,
                    gpu.renderer.target_view(),
                    wgpu::FilterMode::Linear,
                    id,
                );
                id
            }
            None => rs.renderer.write().register_native_texture(
                &rs.device,
                gpu.renderer.target_view(),
                wgpu::FilterMode::Linear,
            ),
        };
        gpu.texture = Some((id, generation));
        Some(id)
    }
}
