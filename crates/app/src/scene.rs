//! What the viewport shows, built from a project and its motion: the moving cuboid, the bold
//! keyframe cuboids, trajectories of the cuboid centre and of chosen body points, the original
//! motion where the project has one, the ground grid and world axes (as in the paper's Figs 2–5).
//!
//! The parts that do not change during playback ([`StaticScene`]) are sampled once per change of
//! the project; a frame adds the moving cuboid ([`StaticScene::frame`]). Trajectories are sampled
//! from the exact motion; segments without an admissible solution are drawn dashed in red, and
//! nothing non-finite is passed on (the renderer would skip it, and it is counted).

use g3motion_render::{Cuboid, CuboidStyle, Grid, Marker, OrbitCamera, Polyline, Pose as RPose, Scene, palette};
use g3motion_solver::examples::curve38;
use g3motion_solver::project::Reference;
use g3motion_solver::quat::to_dquat;
use g3motion_solver::{Motion, Pose, Project};
use glam::{DVec3, Vec3};

/// Colour of the trajectory over failing segments.
pub const FAILING: [f32; 4] = [0.85, 0.05, 0.05, 1.0];
/// Colour of the original motion's trajectory.
pub const REFERENCE: [f32; 4] = [0.15, 0.15, 0.15, 1.0];

/// Display options.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneOptions {
    /// Samples per segment for trajectories.
    pub samples_per_segment: usize,
    /// The selected keyframe, drawn highlighted.
    pub selected: Option<usize>,
    /// Draw the keyframe cuboids.
    pub keyframes: bool,
    /// Draw trajectories.
    pub trajectories: bool,
    /// Draw the cuboid's corners' trajectories too.
    pub corner_trajectories: bool,
    /// Draw the original motion.
    pub reference: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions {
            samples_per_segment: 24,
            selected: None,
            keyframes: true,
            trajectories: true,
            corner_trajectories: false,
            reference: true,
        }
    }
}

fn to_render(p: &Pose) -> RPose {
    RPose::new(p.rotation.as_quat(), p.translation.as_vec3())
}

/// The pose of the cuboid's centre for a body pose: the cuboid sits at `offset` in the body frame.
fn cuboid_pose(p: &Pose, offset: DVec3) -> RPose {
    to_render(&Pose { rotation: p.rotation, translation: p.translation + p.rotation * offset })
}

/// The parts of the scene that do not change during playback.
#[derive(Clone, Debug, Default)]
pub struct StaticScene {
    /// Keyframe cuboids, trajectories, markers, grid, axes.
    pub scene: Scene,
    /// Bounds of everything, for framing.
    pub bounds: (Vec3, Vec3),
    /// Half extents of the cuboid.
    pub half_extents: Vec3,
    /// The cuboid's centre in body coordinates.
    pub offset: DVec3,
}

impl StaticScene {
    /// Samples the motion of `project`.
    pub fn new(project: &Project, motion: &Motion, opts: &SceneOptions) -> Self {
        let offset = DVec3::from_array(project.cuboid_offset);
        let half = DVec3::from_array(project.cuboid_half_extents);
        let mut scene = Scene { world_axes: true, ..Scene::default() };
        let n = motion.segment_count();
        let k = opts.samples_per_segment.max(2);
        // Body points: the cuboid centre, optionally its corners, and the project's points.
        let mut points = vec![(offset, palette::TRAJECTORY, 3.0)];
        if opts.corner_trajectories {
            for c in 0..8 {
                let s = DVec3::new(
                    if c & 1 == 0 { -1.0 } else { 1.0 },
                    if c & 2 == 0 { -1.0 } else { 1.0 },
                    if c & 4 == 0 { -1.0 } else { 1.0 },
                );
                points.push((offset + half * s, palette::POINT_TRAJECTORY, 1.5));
            }
        }
        for p in &project.body_points {
            points.push((DVec3::from_array(*p), palette::POINT_TRAJECTORY, 2.0));
        }
        let mut poses = Vec::with_capacity(k + 1);
        if opts.trajectories {
            for seg in motion.segments() {
                poses.clear();
                poses.extend((0..=k).map(|i| seg.pose(i as f64 / k as f64)));
                let failing = seg.failure.is_some();
                for (p, colour, width) in &points {
                    let pts: Vec<Vec3> = poses.iter().map(|q| (q.translation + q.rotation * *p).as_vec3()).collect();
                    let mut line = Polyline::new(pts, if failing { FAILING } else { *colour }, *width);
                    line.dashed = failing;
                    scene.polylines.push(line);
                }
            }
        }
        if opts.reference && opts.trajectories && project.reference == Some(Reference::PaperCurve38) {
            // Curve (38) over the keyframes' times, the data parameter s of Example 1.
            let (t0, t1) = motion.time_range();
            let m = 40 * n.max(1);
            let pts = (0..=m)
                .map(|i| {
                    let s = t0 + (t1 - t0) * i as f64 / m as f64;
                    let q = to_dquat(curve38(s)[0]);
                    (q * offset).as_vec3()
                })
                .collect();
            scene.polylines.push(Polyline::new(pts, REFERENCE, 1.0));
        }
        for i in 0..motion.data().keyframe_count() {
            let pose = motion.keyframe_pose(i);
            scene.markers.push(Marker {
                position: cuboid_pose(&pose, offset).translation,
                color: palette::MARKER,
                size_px: 6.0,
            });
            if opts.keyframes {
                let style =
                    if opts.selected == Some(i) { CuboidStyle::KeyframeSelected } else { CuboidStyle::Keyframe };
                scene.cuboids.push(Cuboid::new(cuboid_pose(&pose, offset), half.as_vec3(), style));
            }
        }
        let (lo, hi) = scene.bounds().unwrap_or((Vec3::splat(-1.0), Vec3::splat(1.0)));
        let extent = (hi - lo).max_element().max(1e-3);
        let spacing = nice_spacing(extent / 10.0);
        scene.grid =
            Some(Grid { spacing, half_count: ((extent / spacing).ceil() as u32 + 2).min(200), ..Grid::default() });
        scene.world_axes_length = extent * 0.2;
        StaticScene { scene, bounds: (lo, hi), half_extents: half.as_vec3(), offset }
    }

    /// The scene at time `time` (seconds): the static parts and the moving cuboid.
    pub fn frame(&self, motion: &Motion, time: f64) -> Scene {
        let mut scene = self.scene.clone();
        let pose = motion.pose_at_time(time);
        let mut c = Cuboid::new(cuboid_pose(&pose, self.offset), self.half_extents, CuboidStyle::Moving);
        c.show_axes = true;
        scene.cuboids.push(c);
        scene
    }

    /// A camera that frames everything.
    pub fn camera(&self) -> OrbitCamera {
        let mut cam = OrbitCamera::default();
        cam.frame_bounds(self.bounds.0, self.bounds.1);
        cam
    }
}

/// 1, 2 or 5 times a power of ten, near `x`.
fn nice_spacing(x: f32) -> f32 {
    if !(x > 0.0 && x.is_finite()) {
        return 1.0;
    }
    let p = 10f32.powf(x.log10().floor());
    let m = x / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}
