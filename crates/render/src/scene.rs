//! Plain-data description of what to draw.
//!
//! Conventions for everything in this module:
//! * world space is **right-handed and z-up** (the ground grid lies in the plane z = 0, like the
//!   figures of the paper);
//! * lengths are in world units except fields ending in `_px`, which are physical pixels of the
//!   render target;
//! * colours are `[r, g, b, a]` in `0.0..=1.0`, **sRGB-encoded** (the values a colour picker or
//!   CSS shows) with straight (not premultiplied) alpha. A colour drawn unlit (lines, markers,
//!   background) appears in the output image with exactly these values.

use glam::{Quat, Vec3};

/// Colour constants used by the renderer's defaults (sRGB-encoded, straight alpha).
pub mod palette {
    /// Default background: an almost white grey, as in the paper's figures.
    pub const BACKGROUND: [f32; 4] = [0.965, 0.965, 0.960, 1.0];
    /// Faces of the moving cuboid ([`super::CuboidStyle::Moving`]): warm orange.
    pub const MOVING: [f32; 4] = [0.937, 0.541, 0.235, 1.0];
    /// Faces of keyframe cuboids ([`super::CuboidStyle::Keyframe`]): steel blue.
    pub const KEYFRAME: [f32; 4] = [0.431, 0.584, 0.773, 1.0];
    /// Faces of the selected keyframe ([`super::CuboidStyle::KeyframeSelected`]): gold.
    pub const KEYFRAME_SELECTED: [f32; 4] = [0.973, 0.812, 0.251, 1.0];
    /// Faces of ghost cuboids ([`super::CuboidStyle::Ghost`]): translucent grey.
    pub const GHOST: [f32; 4] = [0.62, 0.64, 0.68, 0.22];
    /// Edges of solid cuboids.
    pub const EDGE: [f32; 4] = [0.075, 0.075, 0.095, 1.0];
    /// Edges of ghost cuboids.
    pub const GHOST_EDGE: [f32; 4] = [0.30, 0.31, 0.34, 0.55];
    /// x axes (body and world).
    pub const AXIS_X: [f32; 4] = [0.86, 0.16, 0.14, 1.0];
    /// y axes (body and world).
    pub const AXIS_Y: [f32; 4] = [0.16, 0.62, 0.18, 1.0];
    /// z axes (body and world).
    pub const AXIS_Z: [f32; 4] = [0.14, 0.33, 0.90, 1.0];
    /// Minor grid lines.
    pub const GRID_MINOR: [f32; 4] = [0.80, 0.80, 0.80, 1.0];
    /// Major grid lines (every [`super::Grid::major_every`] lines, and the lines through the origin).
    pub const GRID_MAJOR: [f32; 4] = [0.62, 0.62, 0.63, 1.0];
    /// Default colour of the trajectory of the cuboid centre.
    pub const TRAJECTORY: [f32; 4] = [0.78, 0.10, 0.32, 1.0];
    /// Default colour of trajectories of other body points.
    pub const POINT_TRAJECTORY: [f32; 4] = [0.33, 0.25, 0.62, 1.0];
    /// Default marker colour (knot points).
    pub const MARKER: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
}

/// A rigid-body pose: `x_world = rotation * x_body + translation` (f32, as used on the GPU).
///
/// `rotation` need not be normalised (it is normalised when drawn), but it must be finite and
/// non-zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Orientation of the body frame.
    pub rotation: Quat,
    /// Position of the body origin (the cuboid centre).
    pub translation: Vec3,
}

impl Pose {
    /// The identity pose.
    pub const IDENTITY: Self = Self { rotation: Quat::IDENTITY, translation: Vec3::ZERO };

    /// A pose from a rotation and a translation.
    pub fn new(rotation: Quat, translation: Vec3) -> Self {
        Self { rotation, translation }
    }

    /// Maps a point given in body coordinates to world coordinates.
    pub fn transform_point(&self, body_point: Vec3) -> Vec3 {
        self.rotation.normalize() * body_point + self.translation
    }

    /// `true` if every component is finite and the rotation is not (nearly) zero.
    pub fn is_valid(&self) -> bool {
        self.rotation.is_finite() && self.translation.is_finite() && self.rotation.length_squared() > 1e-12
    }
}

impl Default for Pose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// How a cuboid is drawn. Keyframes get bold edges, as in the paper's Figs 2–5.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum CuboidStyle {
    /// The cuboid moving along the motion: [`palette::MOVING`] faces, 2 px edges.
    #[default]
    Moving,
    /// A keyframe (interpolated pose): [`palette::KEYFRAME`] faces, bold 3.5 px edges.
    Keyframe,
    /// The keyframe being edited: [`palette::KEYFRAME_SELECTED`] faces, 4.5 px edges.
    KeyframeSelected,
    /// An intermediate position of the motion: translucent [`palette::GHOST`] faces, thin edges,
    /// drawn after the solid geometry without writing depth.
    Ghost,
}

impl CuboidStyle {
    /// Face colour (sRGB, straight alpha).
    pub fn face_color(self) -> [f32; 4] {
        match self {
            Self::Moving => palette::MOVING,
            Self::Keyframe => palette::KEYFRAME,
            Self::KeyframeSelected => palette::KEYFRAME_SELECTED,
            Self::Ghost => palette::GHOST,
        }
    }

    /// Edge colour (sRGB, straight alpha).
    pub fn edge_color(self) -> [f32; 4] {
        match self {
            Self::Ghost => palette::GHOST_EDGE,
            _ => palette::EDGE,
        }
    }

    /// Edge width in pixels.
    pub fn edge_width_px(self) -> f32 {
        match self {
            Self::Moving => 2.0,
            Self::Keyframe => 3.5,
            Self::KeyframeSelected => 4.5,
            Self::Ghost => 1.0,
        }
    }

    /// `true` for the translucent style.
    pub fn is_translucent(self) -> bool {
        matches!(self, Self::Ghost)
    }
}

/// A box centred at the body origin with lit faces, dark edges and optional body axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    /// Pose of the body frame; the cuboid spans `-half_extents..=half_extents` in body coordinates.
    pub pose: Pose,
    /// Half side lengths along the body x, y, z axes (signs are ignored).
    pub half_extents: Vec3,
    /// Colours and edge width.
    pub style: CuboidStyle,
    /// Draw the body axes (x red, y green, z blue) from the centre, sticking out of the faces by
    /// half the largest half extent.
    pub show_axes: bool,
}

impl Cuboid {
    /// A cuboid with the given pose, half extents and style, without body axes.
    pub fn new(pose: Pose, half_extents: Vec3, style: CuboidStyle) -> Self {
        Self { pose, half_extents, style, show_axes: false }
    }

    /// `true` if pose and extents are finite (such cuboids are drawn; others are skipped).
    pub fn is_valid(&self) -> bool {
        self.pose.is_valid() && self.half_extents.is_finite()
    }
}

/// A polyline (trajectory), drawn as anti-aliased screen-space quads with round joins and caps.
///
/// A non-finite point splits the polyline there (it is skipped and counted in
/// [`crate::RenderStats::skipped`]); a piece of a single point draws nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    /// Vertices in world coordinates.
    pub points: Vec<Vec3>,
    /// sRGB colour with straight alpha. Overlapping joins of translucent lines show slightly darker.
    pub color: [f32; 4],
    /// Width in pixels (values below 1 are drawn 1 px wide with proportionally lower opacity).
    pub width_px: f32,
    /// Dashed (dash `max(6, 3·width)` px, gap 0.8 of that, measured along the projected line).
    pub dashed: bool,
}

impl Polyline {
    /// A solid polyline.
    pub fn new(points: Vec<Vec3>, color: [f32; 4], width_px: f32) -> Self {
        Self { points, color, width_px, dashed: false }
    }
}

/// A round marker with a dark outline (e.g. a knot point), drawn on top of everything.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// World position.
    pub position: Vec3,
    /// Fill colour (sRGB, straight alpha).
    pub color: [f32; 4],
    /// Diameter in pixels.
    pub size_px: f32,
}

/// A square ground grid in the plane z = 0, centred at the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Distance between grid lines (world units).
    pub spacing: f32,
    /// Number of lines on each side of the origin; the grid spans `±half_count·spacing`.
    pub half_count: u32,
    /// Every `major_every`-th line (and the lines through the origin) is a major line; 0 = none.
    pub major_every: u32,
    /// Colour of minor lines.
    pub minor_color: [f32; 4],
    /// Colour of major lines.
    pub major_color: [f32; 4],
    /// Width of minor lines in pixels.
    pub minor_width_px: f32,
    /// Width of major lines in pixels.
    pub major_width_px: f32,
}

impl Default for Grid {
    fn default() -> Self {
        Self {
            spacing: 1.0,
            half_count: 10,
            major_every: 5,
            minor_color: palette::GRID_MINOR,
            major_color: palette::GRID_MAJOR,
            minor_width_px: 1.0,
            major_width_px: 1.6,
        }
    }
}

/// Everything the renderer draws in one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Cuboids (moving, keyframes, ghosts) in any order; solid ones are drawn first.
    pub cuboids: Vec<Cuboid>,
    /// Trajectories and other polylines, drawn in order (see [`crate::Renderer`] for the draw
    /// order of the whole scene).
    pub polylines: Vec<Polyline>,
    /// Markers, drawn last, on top of everything.
    pub markers: Vec<Marker>,
    /// Optional ground grid in the plane z = 0.
    pub grid: Option<Grid>,
    /// Draw the world axes (x red, y green, z blue) from the origin.
    pub world_axes: bool,
    /// Length of the world axes in world units.
    pub world_axes_length: f32,
    /// Clear colour (sRGB, straight alpha). Keep alpha at 1 for display in egui.
    pub background: [f32; 4],
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            cuboids: Vec::new(),
            polylines: Vec::new(),
            markers: Vec::new(),
            grid: Some(Grid::default()),
            world_axes: true,
            world_axes_length: 1.0,
            background: palette::BACKGROUND,
        }
    }
}

impl Scene {
    /// An empty scene with the default grid, world axes and background.
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes all cuboids, polylines and markers but keeps the allocations, grid, axes and
    /// background (for rebuilding the scene every frame without allocating).
    pub fn clear_items(&mut self) {
        self.cuboids.clear();
        self.polylines.clear();
        self.markers.clear();
    }

    /// Axis-aligned bounds of all finite cuboid corners, polyline points and markers, or `None`
    /// if there is nothing finite (for [`crate::OrbitCamera::frame_bounds`]).
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut min = Vec3::splat(f32::INFINITY);
        let mut max = Vec3::splat(f32::NEG_INFINITY);
        let mut add = |p: Vec3| {
            if p.is_finite() {
                min = min.min(p);
                max = max.max(p);
            }
        };
        for c in &self.cuboids {
            if c.is_valid() {
                let r = c.half_extents.abs().length();
                add(c.pose.translation - Vec3::splat(r));
                add(c.pose.translation + Vec3::splat(r));
            }
        }
        for l in &self.polylines {
            l.points.iter().copied().for_each(&mut add);
        }
        for m in &self.markers {
            add(m.position);
        }
        (min.cmple(max).all()).then_some((min, max))
    }
}
