//! CPU side of a frame: turns a [`Scene`] into GPU instance data, skipping non-finite input.
//!
//! [`FrameBatch`] owns reusable `Vec`s: after the first frames of a given size, building a frame
//! does not allocate. It is public so that the per-frame CPU cost can be measured (and tested)
//! without a GPU; [`crate::Renderer`] uses one internally.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Quat, Vec3, Vec4};

use crate::camera::OrbitCamera;
use crate::scene::{Cuboid, CuboidStyle, Grid, Polyline, Scene, palette};

/// Counts of what one frame drew and skipped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    /// Items not drawn because of non-finite input: cuboids, polyline points (a polyline is split
    /// at each such point), whole polylines or markers with a non-finite colour/width/size or
    /// position, a non-finite grid, and — if the camera itself is invalid — every item. Also
    /// counts instances beyond the device's maximum buffer size (hundreds of MB; not expected).
    pub skipped: usize,
    /// `true` if the camera was invalid (non-finite or degenerate) and only the background was drawn.
    pub camera_invalid: bool,
    /// Cuboids drawn (solid and ghost).
    pub cuboids: usize,
    /// Line segments drawn (trajectories, cuboid edges, axes, grid).
    pub line_segments: usize,
    /// Markers drawn.
    pub markers: usize,
    /// Triangles submitted (12 per cuboid, 2 per segment and per marker).
    pub triangles: usize,
}

/// Per-frame uniform block (`Globals` in `shaders/common.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct Globals {
    pub view: [[f32; 4]; 4],
    pub proj: [[f32; 4]; 4],
    pub view_proj: [[f32; 4]; 4],
    pub light_dir: [f32; 4],
    pub viewport: [f32; 4],
    pub params: [f32; 4],
}

/// One cuboid (instance buffer of `cuboid.wgsl`), 44 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct CuboidInstance {
    pub rotation: [f32; 4],
    pub translation: [f32; 3],
    pub half_extents: [f32; 3],
    pub color: [u8; 4],
}

/// One line segment (instance buffer of `line.wgsl`), 48 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct LineInstance {
    pub p0: [f32; 3],
    pub p1: [f32; 3],
    pub color: [u8; 4],
    /// width px, dash phase at p0 px, dash length px (0 = solid), gap px
    pub style: [f32; 4],
    pub depth_bias: f32,
}

/// One marker (instance buffer of `marker.wgsl`), 20 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct MarkerInstance {
    pub position: [f32; 3],
    pub color: [u8; 4],
    pub size_px: f32,
}

/// Fraction of the view distance by which cuboid edges are pulled towards the eye so that they
/// win the depth test against their own faces.
const EDGE_DEPTH_BIAS: f32 = 0.004;
/// Same for body axes.
const AXIS_DEPTH_BIAS: f32 = 0.002;
/// Width of body axes in pixels.
const BODY_AXIS_WIDTH_PX: f32 = 2.5;
/// Width of world axes in pixels.
const WORLD_AXIS_WIDTH_PX: f32 = 3.0;

/// Direction (view space: x right, y up, z towards the viewer) towards the key light: from the
/// upper left, slightly behind the camera.
const KEY_LIGHT_VIEW: Vec3 = Vec3::new(-0.45, 0.62, 0.64);

/// Converts an sRGB colour in `0..=1` to bytes; `None` if a component is not finite.
fn color_bytes(c: [f32; 4]) -> Option<[u8; 4]> {
    if c.iter().all(|v| v.is_finite()) { Some(c.map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8)) } else { None }
}

/// Reusable CPU buffers for one frame's instance data.
#[derive(Debug, Default)]
pub struct FrameBatch {
    pub(crate) globals: Option<Globals>,
    /// Solid cuboids first, then `ghost_count` ghosts.
    pub(crate) cuboids: Vec<CuboidInstance>,
    pub(crate) ghost_count: u32,
    ghost_scratch: Vec<CuboidInstance>,
    /// Grid segments first (`grid_count` of them), then everything else in draw order.
    pub(crate) lines: Vec<LineInstance>,
    pub(crate) grid_count: u32,
    /// Edges and axes of cuboids are collected here and appended after the polylines.
    edge_scratch: Vec<LineInstance>,
    pub(crate) markers: Vec<MarkerInstance>,
    pub(crate) background: [f32; 4],
}

impl FrameBatch {
    /// An empty batch.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of solid cuboids in the last built frame.
    pub fn solid_cuboid_count(&self) -> usize {
        self.cuboids.len() - self.ghost_count as usize
    }

    /// Bytes of instance data the last built frame uploads (cuboids + lines + markers + uniforms).
    pub fn upload_bytes(&self) -> usize {
        self.cuboids.len() * size_of::<CuboidInstance>()
            + self.lines.len() * size_of::<LineInstance>()
            + self.markers.len() * size_of::<MarkerInstance>()
            + size_of::<Globals>()
    }

    /// Builds the instance data for `scene` seen by `camera` in a `width × height` pixel viewport.
    ///
    /// Never produces non-finite vertex data: invalid items are skipped and counted.
    pub fn build(&mut self, scene: &Scene, camera: &OrbitCamera, width: u32, height: u32) -> RenderStats {
        self.cuboids.clear();
        self.ghost_scratch.clear();
        self.lines.clear();
        self.edge_scratch.clear();
        self.markers.clear();
        self.ghost_count = 0;
        self.grid_count = 0;
        self.globals = None;
        self.background = match color_bytes(scene.background) {
            Some(_) => scene.background.map(|v| v.clamp(0.0, 1.0)),
            None => palette::BACKGROUND,
        };
        let mut stats = RenderStats::default();

        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        let view = camera.view();
        let proj = camera.proj(w / h);
        let view_proj = proj * view;
        if !camera.is_valid() || !view_proj.is_finite() {
            stats.camera_invalid = true;
            stats.skipped = scene.cuboids.len()
                + scene.polylines.len()
                + scene.markers.len()
                + usize::from(scene.grid.is_some())
                + usize::from(scene.world_axes);
            return stats;
        }
        let light = (camera.right() * KEY_LIGHT_VIEW.x + camera.up() * KEY_LIGHT_VIEW.y
            - camera.forward() * KEY_LIGHT_VIEW.z)
            .normalize();
        self.globals = Some(Globals {
            view: view.to_cols_array_2d(),
            proj: proj.to_cols_array_2d(),
            view_proj: view_proj.to_cols_array_2d(),
            light_dir: light.extend(0.0).to_array(),
            viewport: [w, h, 1.0 / w, 1.0 / h],
            params: [camera.near(), 0.0, 0.0, 0.0],
        });

        // Grid first: it is drawn in its own range, before the translucent ghosts.
        if let Some(grid) = &scene.grid
            && !self.push_grid(grid)
        {
            stats.skipped += 1;
        }
        self.grid_count = self.lines.len() as u32;

        if scene.world_axes {
            let len = scene.world_axes_length;
            if len.is_finite() && len > 0.0 {
                for (axis, color) in
                    [(Vec3::X, palette::AXIS_X), (Vec3::Y, palette::AXIS_Y), (Vec3::Z, palette::AXIS_Z)]
                {
                    push_segment(&mut self.lines, Vec3::ZERO, axis * len, color, WORLD_AXIS_WIDTH_PX, 0.001);
                }
            } else {
                stats.skipped += 1;
            }
        }

        for cuboid in &scene.cuboids {
            if !cuboid.is_valid() {
                stats.skipped += 1;
                continue;
            }
            let rotation = cuboid.pose.rotation.normalize();
            let half = cuboid.half_extents.abs();
            let Some(color) = color_bytes(cuboid.style.face_color()) else {
                stats.skipped += 1;
                continue;
            };
            let instance = CuboidInstance {
                rotation: rotation.to_array(),
                translation: cuboid.pose.translation.to_array(),
                half_extents: half.to_array(),
                color,
            };
            if cuboid.style.is_translucent() {
                self.ghost_scratch.push(instance);
            } else {
                self.cuboids.push(instance);
            }
            push_cuboid_lines(&mut self.edge_scratch, cuboid, rotation, half);
        }
        self.ghost_count = self.ghost_scratch.len() as u32;
        self.cuboids.extend_from_slice(&self.ghost_scratch);

        for polyline in &scene.polylines {
            stats.skipped += push_polyline(&mut self.lines, polyline, &view_proj, camera.near(), w, h);
        }
        self.lines.extend_from_slice(&self.edge_scratch);

        for marker in &scene.markers {
            let color = color_bytes(marker.color);
            match color {
                Some(color) if marker.position.is_finite() && marker.size_px.is_finite() && marker.size_px > 0.0 => {
                    self.markers.push(MarkerInstance {
                        position: marker.position.to_array(),
                        color,
                        size_px: marker.size_px.min(512.0),
                    });
                }
                _ => stats.skipped += 1,
            }
        }

        stats.cuboids = self.cuboids.len();
        stats.line_segments = self.lines.len();
        stats.markers = self.markers.len();
        stats.triangles = 12 * stats.cuboids + 2 * (stats.line_segments + stats.markers);
        stats
    }

    /// Drops instances beyond the given per-buffer counts (the GPU buffer size limit), counting
    /// them as skipped. Ghosts and the last-drawn lines are dropped first.
    pub(crate) fn truncate(
        &mut self,
        max_cuboids: usize,
        max_lines: usize,
        max_markers: usize,
        stats: &mut RenderStats,
    ) {
        let mut dropped = 0;
        if self.cuboids.len() > max_cuboids {
            dropped += self.cuboids.len() - max_cuboids;
            let solid = self.solid_cuboid_count().min(max_cuboids);
            self.cuboids.truncate(max_cuboids);
            self.ghost_count = (max_cuboids - solid) as u32;
        }
        if self.lines.len() > max_lines {
            dropped += self.lines.len() - max_lines;
            self.lines.truncate(max_lines);
            self.grid_count = self.grid_count.min(max_lines as u32);
        }
        if self.markers.len() > max_markers {
            dropped += self.markers.len() - max_markers;
            self.markers.truncate(max_markers);
        }
        if dropped > 0 {
            stats.skipped += dropped;
            stats.cuboids = self.cuboids.len();
            stats.line_segments = self.lines.len();
            stats.markers = self.markers.len();
            stats.triangles = 12 * stats.cuboids + 2 * (stats.line_segments + stats.markers);
        }
    }

    /// Pushes the grid lines; `false` (nothing pushed) if the grid is not finite.
    fn push_grid(&mut self, grid: &Grid) -> bool {
        let (Some(_), Some(_)) = (color_bytes(grid.minor_color), color_bytes(grid.major_color)) else {
            return false;
        };
        let extent = grid.spacing * grid.half_count as f32;
        if !(grid.spacing.is_finite()
            && grid.spacing > 0.0
            && extent.is_finite()
            && grid.minor_width_px.is_finite()
            && grid.major_width_px.is_finite())
        {
            return false;
        }
        // Clamp absurd line counts (a typo must not allocate gigabytes).
        let n = grid.half_count.min(2000) as i64;
        let extent = grid.spacing * n as f32;
        // Minor lines first so major lines are drawn over them.
        for pass_major in [false, true] {
            for i in -n..=n {
                let major = i == 0 || (grid.major_every > 0 && i % grid.major_every as i64 == 0);
                if major != pass_major {
                    continue;
                }
                let (color, width) = if major {
                    (grid.major_color, grid.major_width_px)
                } else {
                    (grid.minor_color, grid.minor_width_px)
                };
                let c = i as f32 * grid.spacing;
                push_segment(&mut self.lines, Vec3::new(c, -extent, 0.0), Vec3::new(c, extent, 0.0), color, width, 0.0);
                push_segment(&mut self.lines, Vec3::new(-extent, c, 0.0), Vec3::new(extent, c, 0.0), color, width, 0.0);
            }
        }
        true
    }
}

/// Pushes one solid segment (inputs known to be finite).
fn push_segment(out: &mut Vec<LineInstance>, p0: Vec3, p1: Vec3, color: [f32; 4], width_px: f32, depth_bias: f32) {
    if let Some(color) = color_bytes(color) {
        out.push(LineInstance {
            p0: p0.to_array(),
            p1: p1.to_array(),
            color,
            style: [width_px.clamp(0.0, 256.0), 0.0, 0.0, 0.0],
            depth_bias,
        });
    }
}

/// Pushes the 12 edges and optionally the 3 body axes of a (valid) cuboid.
fn push_cuboid_lines(out: &mut Vec<LineInstance>, cuboid: &Cuboid, rotation: Quat, half: Vec3) {
    let t = cuboid.pose.translation;
    let ax = rotation * Vec3::new(half.x, 0.0, 0.0);
    let ay = rotation * Vec3::new(0.0, half.y, 0.0);
    let az = rotation * Vec3::new(0.0, 0.0, half.z);
    // Corner i has sign + on axis k iff bit k of i is set.
    let corner = |i: usize| -> Vec3 {
        let s = |bit: usize| if i & (1 << bit) != 0 { 1.0 } else { -1.0 };
        t + ax * s(0) + ay * s(1) + az * s(2)
    };
    let style: CuboidStyle = cuboid.style;
    let (color, width) = (style.edge_color(), style.edge_width_px());
    for i in 0..8 {
        for bit in 0..3 {
            if i & (1 << bit) == 0 {
                push_segment(out, corner(i), corner(i | (1 << bit)), color, width, EDGE_DEPTH_BIAS);
            }
        }
    }
    if cuboid.show_axes {
        let stick_out = 0.5 * half.max_element();
        for (k, color) in [palette::AXIS_X, palette::AXIS_Y, palette::AXIS_Z].into_iter().enumerate() {
            let mut local = Vec3::ZERO;
            local[k] = half[k] + stick_out;
            push_segment(out, t, t + rotation * local, color, BODY_AXIS_WIDTH_PX, AXIS_DEPTH_BIAS);
        }
    }
}

/// Pushes the segments of a polyline, splitting it at non-finite points. Returns the number of
/// skipped items (points, or 1 for a polyline with a non-finite colour or width).
fn push_polyline(out: &mut Vec<LineInstance>, line: &Polyline, view_proj: &Mat4, near: f32, w: f32, h: f32) -> usize {
    let Some(color) = color_bytes(line.color) else {
        return 1;
    };
    if !line.width_px.is_finite() || line.width_px <= 0.0 {
        return 1;
    }
    let width = line.width_px.min(256.0);
    let (dash, gap) = if line.dashed {
        let d = (3.0 * width).max(6.0);
        (d, 0.8 * d)
    } else {
        (0.0, 0.0)
    };
    let half_vp = glam::Vec2::new(0.5 * w, 0.5 * h);
    let to_screen = |p: Vec3| -> Option<glam::Vec2> {
        let c: Vec4 = *view_proj * p.extend(1.0);
        (c.w > near).then(|| glam::Vec2::new(c.x, c.y) / c.w * half_vp)
    };

    let mut skipped = 0;
    let mut prev: Option<(Vec3, Option<glam::Vec2>)> = None;
    let mut phase = 0.0f32;
    for &p in &line.points {
        if !p.is_finite() {
            skipped += 1;
            prev = None;
            continue;
        }
        let screen = if line.dashed { to_screen(p) } else { None };
        if let Some((q, q_screen)) = prev {
            out.push(LineInstance {
                p0: q.to_array(),
                p1: p.to_array(),
                color,
                style: [width, phase, dash, gap],
                depth_bias: 0.0,
            });
            if let (Some(a), Some(b)) = (q_screen, screen) {
                phase += (b - a).length();
                // Keep the phase small so f32 precision does not degrade the dash pattern.
                phase %= dash + gap;
            }
        }
        prev = Some((p, screen));
    }
    skipped
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Marker, Pose};

    #[test]
    fn instance_sizes_match_shaders() {
        assert_eq!(size_of::<CuboidInstance>(), 44);
        assert_eq!(size_of::<LineInstance>(), 48);
        assert_eq!(size_of::<MarkerInstance>(), 20);
        assert_eq!(size_of::<Globals>(), 240);
    }

    #[test]
    fn cuboid_lines() {
        let mut scene = Scene { grid: None, world_axes: false, ..Scene::default() };
        scene.cuboids.push(Cuboid { show_axes: true, ..Cuboid::new(Pose::IDENTITY, Vec3::ONE, CuboidStyle::Keyframe) });
        let mut batch = FrameBatch::new();
        let stats = batch.build(&scene, &OrbitCamera::default(), 64, 64);
        assert_eq!(stats.cuboids, 1);
        assert_eq!(stats.line_segments, 15);
        assert_eq!(stats.skipped, 0);
        // Every edge has length 2 (the cube has side 2).
        for l in &batch.lines[..12] {
            let d = Vec3::from(l.p1) - Vec3::from(l.p0);
            assert!((d.length() - 2.0).abs() < 1e-5);
        }
    }

    #[test]
    fn non_finite_is_skipped() {
        let mut scene = Scene::default();
        scene.cuboids.push(Cuboid::new(
            Pose::new(Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0), Vec3::ZERO),
            Vec3::ONE,
            CuboidStyle::Moving,
        ));
        scene.cuboids.push(Cuboid::new(
            Pose::new(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0), Vec3::ZERO),
            Vec3::ONE,
            CuboidStyle::Moving,
        ));
        scene.cuboids.push(Cuboid::new(Pose::IDENTITY, Vec3::new(1.0, f32::INFINITY, 1.0), CuboidStyle::Ghost));
        scene.cuboids.push(Cuboid::new(Pose::IDENTITY, Vec3::ONE, CuboidStyle::Ghost));
        scene.polylines.push(Polyline::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::NAN, Vec3::Y, Vec3::Z, Vec3::ONE],
            [1.0, 0.0, 0.0, 1.0],
            3.0,
        ));
        scene.polylines.push(Polyline { dashed: true, ..Polyline::new(vec![Vec3::ZERO, Vec3::X], [0.0; 4], f32::NAN) });
        scene.markers.push(Marker { position: Vec3::NAN, color: [1.0; 4], size_px: 5.0 });
        scene.markers.push(Marker { position: Vec3::ONE, color: [1.0; 4], size_px: 5.0 });
        let mut batch = FrameBatch::new();
        let stats = batch.build(&scene, &OrbitCamera::default(), 64, 64);
        assert_eq!(stats.skipped, 3 + 1 + 1 + 1);
        assert_eq!(stats.cuboids, 1);
        assert_eq!(batch.ghost_count, 1);
        assert_eq!(stats.markers, 1);
        // polyline: 0-X, then Y-Z, Z-ONE (split at the NaN): 3 segments
        let grid_and_axes = batch.grid_count as usize + 3;
        assert_eq!(stats.line_segments, grid_and_axes + 3 + 12);
        let all_finite = batch
            .lines
            .iter()
            .all(|l| l.p0.iter().chain(&l.p1).chain(&l.style).all(|v| v.is_finite()) && l.depth_bias.is_finite());
        assert!(all_finite);
        assert!(
            batch
                .cuboids
                .iter()
                .all(|c| { c.rotation.iter().chain(&c.translation).chain(&c.half_extents).all(|v| v.is_finite()) })
        );
    }

    #[test]
    fn truncation_keeps_ranges_consistent() {
        let mut scene = Scene::default();
        for style in [CuboidStyle::Moving, CuboidStyle::Ghost, CuboidStyle::Keyframe, CuboidStyle::Ghost] {
            scene.cuboids.push(Cuboid::new(Pose::IDENTITY, Vec3::ONE, style));
        }
        let mut batch = FrameBatch::new();
        let mut stats = batch.build(&scene, &OrbitCamera::default(), 64, 64);
        let lines = stats.line_segments;
        batch.truncate(3, 10, 0, &mut stats);
        assert_eq!((batch.cuboids.len(), batch.ghost_count, batch.solid_cuboid_count()), (3, 1, 2));
        assert_eq!((stats.line_segments, batch.grid_count), (10, 10));
        assert_eq!(stats.skipped, 1 + lines - 10);
    }

    #[test]
    fn invalid_camera_draws_nothing() {
        let mut scene = Scene::default();
        scene.cuboids.push(Cuboid::new(Pose::IDENTITY, Vec3::ONE, CuboidStyle::Moving));
        let cam = OrbitCamera { distance: f32::NAN, ..Default::default() };
        let mut batch = FrameBatch::new();
        let stats = batch.build(&scene, &cam, 64, 64);
        assert!(stats.camera_invalid);
        assert_eq!(stats.skipped, 3);
        assert!(batch.globals.is_none() && batch.lines.is_empty() && batch.cuboids.is_empty());
    }
}
