//! Export of hand-designed rigid-body motions as glTF 2.0 animations.
//!
//! The crate knows nothing of how a motion is computed: it samples any [`PoseSource`] (a function
//! from time to a rigid pose) and writes a glTF 2.0 asset that ordinary viewers play — a `.glb`
//! (binary container) or a single `.gltf` with its buffer embedded as a base64 data URI.
//!
//! # What the file contains
//!
//! * **Root node** `"<name> (z-up to y-up)"`: the editor is **z-up**, glTF is **y-up** (+y up,
//!   +z towards the viewer, right-handed, metres). The root node carries the rotation of −90°
//!   about +x, [`Z_UP_TO_Y_UP_XYZW`], which maps the editor's axes `(x, y, z)` to glTF's
//!   `(x, z, −y)`: the editor's up (+z) becomes glTF's up (+y). Everything else is a child of
//!   this node, so every child's local frame *is* the editor's world frame, in metres.
//! * **Animated node** (named [`ExportOptions::name`]): a cuboid mesh (24 vertices with
//!   `POSITION`, flat per-face `NORMAL`, `u16` indices, an opaque PBR material), centred on the
//!   body origin with [`ExportOptions::cuboid_half_extents`]. Its static TRS is the pose at the
//!   first sample; one animation targets its `translation` and `rotation` with `LINEAR`
//!   interpolation, so the channel values are the motion's own poses (`x_world = R·x_body + t`).
//! * Optionally, **keyframe cuboids** (static nodes at the keyframe poses, a second,
//!   translucent material) and **trajectories** (`LINE_STRIP` meshes, mode 3, each with its own
//!   material), all in the editor's frame.
//!
//! # Sampling
//!
//! The keyframe times of the source, and [`ExportOptions::extra_sample_times`], always appear as
//! samples (up to rounding to `f32`, the only time type glTF has). Between them the motion is sampled either at a fixed rate or adaptively
//! ([`Sampling`]): an interval is bisected until glTF's interpolation between its end samples —
//! slerp for rotations (glTF's `LINEAR` on a rotation *is* slerp) and lerp for translations —
//! stays within the tolerance of the exact pose at 7 interior test points, and then at 8 more
//! points between those (a check that the refinement has converged rather than aliased). The
//! depth is capped; [`ExportStats`] reports the largest error measured and whether every
//! interval converged. Errors are measured with the values as written (`f32`), so they include
//! the rounding a viewer sees.
//!
//! An interval is accepted only when *two* interpolations of its end samples are within the
//! tolerance: slerp (glTF's `LINEAR`, what three.js plays) and Blender's, which interpolates
//! each quaternion component linearly and normalises ([`blender_lerp`]; the two differ by
//! O(θ³) for keys θ apart: Door and slide's 5 slerp-exact samples played 2.7e-4 off at the
//! cuboid's vertices in Blender 5.0; measuring both takes 9 samples, played 3.4e-5 off).
//!
//! # Blender's timeline
//!
//! Blender's glTF importer puts sample time `t` on frame `t · fps` (the scene's rate) and
//! `FCurve.update()` then merges keys that are [`BLENDER_MERGE_THRESHOLD_FRAMES`] or less apart.
//! With [`ExportOptions::fps_hint`] (default [`DEFAULT_FPS_HINT`]) no two samples are closer than
//! [`min_sample_spacing`], so an import at that rate (or a higher one) keeps every key. Where the
//! motion changes too fast for that spacing (near a pole of the rational motion, where the
//! quaternion passes near zero and the body turns by up to π within microseconds) the tolerance
//! cannot be met: [`Export::timeline_spans`] lists those spans with the largest error a
//! consumer will show there, measured densely ([`TimelineSpan`]).
//!
//! Rotations are written as unit quaternions in glTF's `xyzw` order, sign-continuous between
//! consecutive samples (the dot product of neighbours is ≥ 0), so viewers that do not take the
//! shortest path still play the intended motion.
//!
//! # Example
//!
//! ```
//! use g3motion_gltf::{demo::DemoMotion, export, ExportOptions};
//!
//! let motion = DemoMotion::new();
//! let opts = ExportOptions { name: "demo".into(), ..ExportOptions::default() };
//! let exported = export(&motion, &opts, &mut |_fraction| true)?;
//! let glb: Vec<u8> = exported.to_glb()?;
//! assert_eq!(&glb[0..4], b"glTF");
//! assert!(exported.stats().max_rotation_error_rad <= 1e-4);
//! # Ok::<(), g3motion_gltf::ExportError>(())
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod demo;
mod expected;
pub use expected::expected_poses;
mod document;
mod encode;
mod error;
pub mod import;
mod sampling;

use std::path::Path;

pub use error::ExportError;
pub use glam::{DQuat, DVec3};
pub use import::{ImportError, ImportOptions, ImportedAnimation, import};

/// The root node's rotation, glTF `xyzw` order: −90° about +x, taking the editor's z-up frame to
/// glTF's y-up frame (`(x, y, z)` ↦ `(x, z, −y)`).
pub const Z_UP_TO_Y_UP_XYZW: [f64; 4] = [-std::f64::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f64::consts::FRAC_1_SQRT_2];

/// Default rotation tolerance of adaptive sampling, in radians.
pub const DEFAULT_ROTATION_TOL_RAD: f64 = 1e-4;

/// Default position tolerance of adaptive sampling, relative to [`PoseSource::scene_size`].
pub const DEFAULT_POSITION_TOL_REL: f64 = 1e-4;

/// Blender's F-curve key merge threshold, in frames.
///
/// Measured in bpy 5.0.0 (`tests/gltf-consumers/blender-merge-threshold.py`): two keys `d`
/// frames apart, set with `keyframe_points.foreach_set("co", …)` as the glTF importer does, stay
/// two keys after `FCurve.update()` exactly when their `f32` frames differ by more than 0.01.
/// Bisected in `f64`, the boundary is d = 0.0100000002 at frame 0, 0.01000005 at frame 1,
/// 0.0099983 at frame 100 (the `f32` rounding of the frames), and 0.01025 at frame 10,000, where
/// `f32` frames are 0.001 apart. Merging is greedy against the previous kept key (6 keys 0.006
/// apart become 3), and the merged key keeps the earlier time and the later value.
pub const BLENDER_MERGE_THRESHOLD_FRAMES: f64 = 0.01;

/// Default [`ExportOptions::fps_hint`]: Blender's default scene rate, 24 fps.
pub const DEFAULT_FPS_HINT: f64 = 24.0;

/// Safety factor on [`BLENDER_MERGE_THRESHOLD_FRAMES`] in [`min_sample_spacing`].
const SPACING_MARGIN: f64 = 1.25;

/// The smallest spacing of sample times, seconds, that Blender keeps as separate keys when it
/// imports a file at `fps` frames per second whose times reach `end` seconds:
///
/// `Δ = (1.25 · 0.01 + 4 · ulp_f32(max(1, end · fps))) / fps`
///
/// — the measured merge threshold [`BLENDER_MERGE_THRESHOLD_FRAMES`] with a 25 % margin, plus
/// the rounding of the two frames to `f32` (Blender's key type; half an ulp each) and of the
/// two file times to `f32` (glTF's; at most as much in frames), counted twice. At 24 fps and
/// 7 s: 5.21e-4 s; at 60 fps: 2.08e-4 s.
pub fn min_sample_spacing(fps: f64, end: f64) -> f64 {
    let frames = (end.abs() * fps).max(1.0) as f32;
    let ulp = f64::from(frames.next_up() - frames);
    (SPACING_MARGIN * BLENDER_MERGE_THRESHOLD_FRAMES + 4.0 * ulp) / fps
}

/// A rigid pose: `x_world = rotation · x_body + translation`, in the editor's z-up frame, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Orientation, a unit quaternion in glam's layout (converted to glTF's `xyzw` only when
    /// written; glam stores `x, y, z, w` too, but no code here relies on that).
    pub rotation: DQuat,
    /// Position of the body origin, metres.
    pub translation: DVec3,
}

impl Pose {
    /// The identity pose.
    pub const IDENTITY: Pose = Pose { rotation: DQuat::IDENTITY, translation: DVec3::ZERO };
}

/// A rigid motion to export.
///
/// Implementations must be deterministic: the exporter may evaluate [`PoseSource::pose`] many
/// times at the same or nearby times.
pub trait PoseSource {
    /// The time range of the motion, `(start, end)` in seconds, with `start < end`.
    fn time_range(&self) -> (f64, f64);
    /// Times (seconds, within the time range, any order) that must appear as samples, typically
    /// the editor's keyframes. Duplicates are merged.
    fn keyframe_times(&self) -> Vec<f64>;
    /// The exact pose at time `t` (seconds). The rotation should be a unit quaternion; one whose
    /// length is off by less than 1e-3 is normalised, a worse one is an error.
    fn pose(&self, t: f64) -> Pose;
    /// A length that scales the position tolerance, metres, e.g. the diagonal of the
    /// trajectory's bounding box. Zero (a motion that does not move) falls back to the cuboid's
    /// diagonal.
    fn scene_size(&self) -> f64;
}

/// How the motion is sampled between (and always including) the keyframe times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// Samples at `start + k / fps`, plus the end time and every keyframe time.
    FixedRate {
        /// Samples per second, finite and positive.
        fps: f64,
    },
    /// Bisects each interval until slerp/lerp between its end samples is within tolerance.
    Adaptive {
        /// Largest allowed angle between the interpolated and the exact rotation, radians
        /// (default [`DEFAULT_ROTATION_TOL_RAD`]).
        rotation_tol_rad: f64,
        /// Largest allowed distance between the interpolated and the exact position, as a
        /// fraction of [`PoseSource::scene_size`] (default [`DEFAULT_POSITION_TOL_REL`]).
        position_tol_rel: f64,
    },
}

impl Sampling {
    /// Adaptive sampling with the default tolerances (1e-4 rad and 1e-4 × scene size).
    pub const ADAPTIVE_DEFAULT: Sampling =
        Sampling::Adaptive { rotation_tol_rad: DEFAULT_ROTATION_TOL_RAD, position_tol_rel: DEFAULT_POSITION_TOL_REL };
}

impl Default for Sampling {
    /// [`Sampling::ADAPTIVE_DEFAULT`].
    fn default() -> Self {
        Sampling::ADAPTIVE_DEFAULT
    }
}

/// Where the animation's time axis starts in the file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TimeOrigin {
    /// File times are the source's times (they must not be negative: glTF forbids it).
    #[default]
    Source,
    /// File times are shifted so that the animation starts at t = 0.
    Zero,
}

/// A polyline exported as a `LINE_STRIP` mesh, in the editor's z-up frame (metres).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Name of the node and mesh.
    pub name: String,
    /// At least two finite points.
    pub points: Vec<[f64; 3]>,
    /// Linear RGBA colour, components in `[0, 1]`.
    pub colour: [f32; 4],
}

/// What to export and how.
///
/// Build it with struct-update syntax: `ExportOptions { name: "arm".into(), ..Default::default() }`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Sampling strategy; default adaptive with 1e-4 rad and 1e-4 × scene size.
    pub sampling: Sampling,
    /// Half extents of the animated cuboid along its body x, y, z axes, metres (default
    /// 0.1 × 0.05 × 0.025).
    pub cuboid_half_extents: [f64; 3],
    /// Add a static cuboid at each keyframe pose (default false).
    pub keyframe_cuboids: bool,
    /// Polylines to add as `LINE_STRIP` meshes (default none).
    pub trajectories: Vec<Trajectory>,
    /// Name of the animated node and of the animation (default `"motion"`).
    pub name: String,
    /// Linear RGBA base colour of the animated cuboid.
    pub cuboid_colour: [f32; 4],
    /// Linear RGBA base colour of the keyframe cuboids (alpha < 1 makes them translucent).
    pub keyframe_cuboid_colour: [f32; 4],
    /// Where the file's time axis starts (default [`TimeOrigin::Source`]).
    pub time_origin: TimeOrigin,
    /// Upper bound on the number of samples; exceeding it is an error (default 1,000,000).
    pub max_samples: usize,
    /// The frame rate a Blender import will use (default [`DEFAULT_FPS_HINT`], 24): no two
    /// sample times are closer than [`min_sample_spacing`] at this rate (keyframes closer than
    /// that are merged into the earlier one; the end time is always kept). `None` turns the
    /// spacing off (samples may then be as close as `f32` times allow).
    pub fps_hint: Option<f64>,
    /// Source times (seconds, within the time range, any order) that must appear as samples
    /// besides [`PoseSource::keyframe_times`], spaced like them (default none). Unlike keyframe
    /// times they get no keyframe cuboid: they are for a consumer that interpolates the samples
    /// differently from glTF and needs them denser somewhere (`g3motion export` adds them where
    /// its own import, a G^3 motion through every sample, would leave the tolerance).
    pub extra_sample_times: Vec<f64>,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            sampling: Sampling::default(),
            cuboid_half_extents: [0.1, 0.05, 0.025],
            keyframe_cuboids: false,
            trajectories: Vec::new(),
            name: "motion".to_owned(),
            cuboid_colour: [0.8, 0.35, 0.1, 1.0],
            keyframe_cuboid_colour: [0.2, 0.45, 0.9, 0.35],
            time_origin: TimeOrigin::Source,
            max_samples: 1_000_000,
            fps_hint: Some(DEFAULT_FPS_HINT),
            extra_sample_times: Vec::new(),
        }
    }
}

/// Absolute tolerances used by adaptive sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Radians.
    pub rotation_rad: f64,
    /// Metres (the relative tolerance times the effective scene size).
    pub position: f64,
}

/// What the export measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExportStats {
    /// Number of animation samples (keys) written.
    pub sample_count: usize,
    /// Largest angle between an interpolation of the written samples (slerp, and Blender's
    /// [`blender_lerp`]) and the exact rotation, over all test points, radians.
    pub max_rotation_error_rad: f64,
    /// File time (seconds) at which [`ExportStats::max_rotation_error_rad`] was measured.
    pub max_rotation_error_time: f64,
    /// Largest distance between glTF's interpolation of the written samples and the exact
    /// position, over all test points, metres.
    pub max_position_error: f64,
    /// File time (seconds) at which [`ExportStats::max_position_error`] was measured.
    pub max_position_error_time: f64,
    /// The tolerances of adaptive sampling; `None` for fixed-rate sampling.
    pub tolerance: Option<Tolerance>,
    /// Adaptive sampling: every interval met the tolerance before the depth cap, the `f32` time
    /// resolution or the fps hint's spacing stopped its refinement. Always true for fixed-rate
    /// sampling.
    pub converged: bool,
    /// Number of intervals whose refinement was stopped by the cap without meeting the tolerance.
    pub unconverged_intervals: usize,
    /// Number of intervals whose refinement was stopped by [`ExportOptions::fps_hint`]'s spacing
    /// without meeting the tolerance (they make up [`Export::timeline_spans`]).
    pub timeline_limited_intervals: usize,
    /// The smallest spacing kept between sample times, seconds ([`min_sample_spacing`]); 0 without
    /// an fps hint.
    pub min_spacing: f64,
    /// Number of times [`PoseSource::pose`] was called.
    pub pose_evaluations: usize,
    /// The scene size used to scale the position tolerance, metres.
    pub scene_size: f64,
    /// Offset added to file times to get source times (non-zero only with [`TimeOrigin::Zero`]).
    pub time_offset: f64,
}

/// The largest error of one interpolation over a [`TimelineSpan`], measured densely.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpanError {
    /// Largest angle between the interpolated and the exact rotation, radians.
    pub rotation_rad: f64,
    /// Largest distance between the interpolated and the exact node position, metres.
    pub position: f64,
    /// Largest distance between interpolated and exact positions of the cuboid's 8 corners
    /// (`±half extents` in body coordinates), metres.
    pub vertex: f64,
    /// File time (seconds) of [`SpanError::vertex`].
    pub vertex_time: f64,
}

/// A span where the motion changes too fast for [`ExportOptions::fps_hint`]'s spacing: the
/// adaptive tolerance is not met there, by the errors given.
///
/// The errors are measured between the written samples at times refined (from 32 even points per
/// sample interval, by bisection to depth 16) until the exact cuboid's corners move less than
/// `max(vertex tolerance, 1 % of the error found so far)` plus the interpolation's own share
/// between neighbouring points; the vertex tolerance is `position tolerance + rotation tolerance
/// · |corner|`. Sample intervals of the span that are less than 10 minimum spacings apart are
/// reported as one span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimelineSpan {
    /// File time where the span starts (a sample time), seconds.
    pub start: f64,
    /// File time where it ends (a sample time), seconds.
    pub end: f64,
    /// What Blender's interpolation ([`blender_lerp`], translations linear) shows.
    pub blender: SpanError,
    /// What glTF's `LINEAR` (slerp, translations linear; three.js) shows.
    pub slerp: SpanError,
}

/// Blender's interpolation of two rotation keys: each quaternion component linearly, then
/// normalised (Blender normalises an object's `rotation_quaternion` before use), with `b`'s sign
/// flipped to `a`'s hemisphere as Blender's glTF importer does (`dot < 0` ⇒ `−b`). With
/// `a·b ≥ 0` the unnormalised lerp's length stays ≥ √½, so it never passes near zero.
pub fn blender_lerp(a: DQuat, b: DQuat, u: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    (a * (1.0 - u) + b * u).normalize()
}

/// One animation key exactly as written to the file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key {
    /// File time, seconds.
    pub time: f32,
    /// Unit quaternion, glTF `xyzw` order, sign-continuous with the previous key.
    pub rotation_xyzw: [f32; 4],
    /// Translation, metres, in the animated node's parent (the editor's z-up) frame.
    pub translation: [f32; 3],
}

/// A finished export: the glTF document and its binary buffer, ready to be written.
#[derive(Clone, Debug)]
pub struct Export {
    root: gltf_json::Root,
    bin: Vec<u8>,
    keys: Vec<Key>,
    samples: Vec<f64>,
    stats: ExportStats,
    spans: Vec<TimelineSpan>,
    animated_node: usize,
}

impl Export {
    /// The asset as a binary glTF (`.glb`): header, JSON chunk padded with spaces, BIN chunk
    /// padded with zeros.
    pub fn to_glb(&self) -> Result<Vec<u8>, ExportError> {
        let json = self.root.to_vec().map_err(ExportError::Json)?;
        encode::glb(&json, &self.bin)
    }

    /// The asset as a single `.gltf` JSON document whose buffer is embedded as a base64 data URI.
    pub fn to_gltf(&self) -> Result<String, ExportError> {
        let mut root = self.root.clone();
        if let Some(buffer) = root.buffers.first_mut() {
            buffer.uri = Some(encode::data_uri(&self.bin));
        }
        root.to_string_pretty().map_err(ExportError::Json)
    }

    /// Writes the asset to `path`, as a `.glb` or a `.gltf` according to the extension
    /// (case-insensitive). The write is atomic: the data goes to a temporary file in the same
    /// directory, which is then renamed over `path`.
    pub fn write(&self, path: &Path) -> Result<(), ExportError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        let bytes = match ext.as_deref() {
            Some("glb") => self.to_glb()?,
            Some("gltf") => self.to_gltf()?.into_bytes(),
            _ => return Err(ExportError::UnsupportedExtension { path: path.to_path_buf() }),
        };
        encode::write_atomic(path, &bytes)
    }

    /// The animation's sample times as written (file times, seconds; `f32` values widened).
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// The animation keys exactly as written.
    pub fn keys(&self) -> &[Key] {
        &self.keys
    }

    /// Sample count and measured interpolation errors.
    pub fn stats(&self) -> ExportStats {
        self.stats
    }

    /// Where the motion changes too fast for [`ExportOptions::fps_hint`]'s spacing, in time
    /// order; empty when the tolerance was met everywhere.
    pub fn timeline_spans(&self) -> &[TimelineSpan] {
        &self.spans
    }

    /// Index (in the glTF `nodes` array) of the animated cuboid node.
    pub fn animated_node_index(&self) -> usize {
        self.animated_node
    }
}

/// Samples `source` and builds the glTF asset.
///
/// `progress` is called now and then with the fraction done, in `[0, 1]`; returning `false`
/// cancels the export with [`ExportError::Cancelled`].
pub fn export(
    source: &dyn PoseSource,
    opts: &ExportOptions,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Export, ExportError> {
    document::validate_options(opts)?;
    let sampled = sampling::sample(source, opts, &mut |f| progress(0.9 * f))?;
    if !progress(0.9) {
        return Err(ExportError::Cancelled);
    }
    let built = document::build(opts, &sampled)?;
    if !progress(1.0) {
        return Err(ExportError::Cancelled);
    }
    Ok(Export {
        root: built.root,
        bin: built.bin,
        samples: sampled.keys.iter().map(|k| f64::from(k.time)).collect(),
        keys: sampled.keys,
        stats: sampled.stats,
        spans: sampled.spans,
        animated_node: built.animated_node,
    })
}
