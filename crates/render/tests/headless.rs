//! Headless rendering on a real wgpu adapter (Mesa lavapipe in CI).
//!
//! Run with `WGPU_BACKEND=vulkan XDG_RUNTIME_DIR=<mode-700 dir> cargo test -p g3motion-render`.
//! These tests FAIL (they never skip) when no adapter is available.

use std::path::PathBuf;

use g3motion_render::{
    Cuboid, CuboidStyle, Marker, OrbitCamera, Polyline, Pose, RenderError, Renderer, Scene, headless_device, palette,
    render_to_image,
};
use glam::{Quat, Vec2, Vec3};
use image::RgbaImage;

const W: u32 = 320;
const H: u32 = 240;
const LINE_COLOR: [f32; 4] = [0.85, 0.10, 0.55, 1.0];
const BACKGROUND: [f32; 4] = [0.20, 0.30, 0.40, 1.0];

fn device() -> (wgpu::Device, wgpu::Queue) {
    match headless_device() {
        Ok(dq) => dq,
        Err(e) => panic!(
            "no GPU adapter for the headless render tests: {e}\n\
             Install Mesa lavapipe (`apt-get install mesa-vulkan-drivers libvulkan1`) and run with \
             WGPU_BACKEND=vulkan"
        ),
    }
}

fn out_path(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("g3motion-render");
    std::fs::create_dir_all(&dir).expect("create output dir");
    dir.join(name)
}

fn to_bytes(c: [f32; 4]) -> [u8; 4] {
    c.map(|v| (v * 255.0 + 0.5) as u8)
}

fn pixel(img: &RgbaImage, p: Vec2) -> [u8; 4] {
    img.get_pixel(p.x as u32, p.y as u32).0
}

fn close(a: [u8; 4], b: [u8; 4], tol: u8) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= tol)
}

fn camera() -> OrbitCamera {
    OrbitCamera { target: Vec3::new(0.0, 0.0, 0.5), distance: 9.0, yaw: -0.9, pitch: 0.5, fov_y: 50f32.to_radians() }
}

/// A cuboid at the origin, a trajectory in front of it and one hidden behind it.
fn test_scene(cam: &OrbitCamera) -> (Scene, Vec3, Vec3) {
    let centre = Vec3::new(0.0, 0.0, 0.8);
    let mut scene = Scene { background: BACKGROUND, world_axes: false, ..Scene::default() };
    scene.cuboids.push(Cuboid {
        show_axes: false,
        ..Cuboid::new(Pose::new(Quat::from_rotation_z(0.3), centre), Vec3::new(0.8, 0.6, 0.5), CuboidStyle::Moving)
    });
    // In front of the cuboid, towards the camera, above the ground.
    let a = cam.target + cam.right() * -2.5 + cam.forward() * -2.5 + Vec3::new(0.0, 0.0, -0.2);
    let b = cam.target + cam.right() * 2.5 + cam.forward() * -2.5 + Vec3::new(0.0, 0.0, -0.2);
    scene.polylines.push(Polyline::new(vec![a, 0.5 * (a + b), b], LINE_COLOR, 6.0));
    // Behind the cuboid, crossing the ray through its centre: must be hidden there.
    let behind = centre + cam.forward() * 3.0;
    scene.polylines.push(Polyline::new(
        vec![behind - cam.right() * 3.0, behind + cam.right() * 3.0],
        [0.0, 1.0, 0.0, 1.0],
        12.0,
    ));
    (scene, centre, 0.5 * (a + b) + (b - a) * 0.2)
}

#[test]
fn renders_cuboid_line_and_background() {
    let (device, queue) = device();
    let cam = camera();
    let (scene, centre, line_point) = test_scene(&cam);
    let mut renderer = Renderer::new(&device, W, H);
    let stats = renderer.render(&device, &queue, &scene, &cam);
    assert_eq!(stats.skipped, 0);
    assert_eq!(stats.cuboids, 1);
    let img = renderer.read_image(&device, &queue).expect("read back");
    let path = out_path("cuboid_line.png");
    img.save(&path).expect("save png");
    eprintln!("wrote {}", path.display());
    assert_eq!(img.dimensions(), (W, H));

    // Background in a corner (above the horizon: no grid there).
    assert!(close(img.get_pixel(2, 2).0, to_bytes(BACKGROUND), 1), "corner {:?}", img.get_pixel(2, 2));

    // The cuboid's lit orange face at its projected centre, not the green line behind it.
    let c = cam.project_to_pixel(centre, W, H).expect("centre in front of the camera");
    let px = pixel(&img, c);
    let [r, g, b, a] = px.map(|v| v as i32);
    assert_eq!(a, 255);
    assert!(r > 110 && r > g + 30 && g > b + 20, "cuboid centre pixel {px:?} is not the orange cuboid");

    // The trajectory colour on a projected line point.
    let l = cam.project_to_pixel(line_point, W, H).expect("line point in front of the camera");
    assert!(close(pixel(&img, l), to_bytes(LINE_COLOR), 2), "line pixel {:?}", pixel(&img, l));
    // ... and not 10 px off the line (perpendicular), which is background or grid.
    let l_off = l + Vec2::new(0.0, 10.0);
    assert!(!close(pixel(&img, l_off), to_bytes(LINE_COLOR), 40), "line too wide: {:?}", pixel(&img, l_off));

    // Dark edges: the corner of the cuboid nearest to the eye is drawn in the edge colour.
    let pose = scene.cuboids[0].pose;
    let half = scene.cuboids[0].half_extents;
    let nearest = (0..8)
        .map(|i| {
            let s = |bit: u32| if i & (1 << bit) != 0 { 1.0 } else { -1.0 };
            pose.transform_point(half * Vec3::new(s(0), s(1), s(2)))
        })
        .min_by(|p, q| p.distance(cam.eye()).total_cmp(&q.distance(cam.eye())))
        .expect("8 corners");
    let e = pixel(&img, cam.project_to_pixel(nearest, W, H).expect("corner visible"));
    assert!(e[0] < 70 && e[1] < 70 && e[2] < 70, "edge pixel {e:?} is not dark");

    // Where the trajectory (in front) crosses the nearest vertical edge, the trajectory wins even
    // though edges are drawn after polylines (depth pre-pass of line cores).
    let body = pose.rotation.inverse() * (nearest - pose.translation);
    let other = pose.transform_point(body * Vec3::new(1.0, 1.0, -1.0));
    let (e0, e1) = (cam.project_to_pixel(nearest, W, H).unwrap(), cam.project_to_pixel(other, W, H).unwrap());
    let pts = &scene.polylines[0].points;
    let (l0, l1) = (cam.project_to_pixel(pts[0], W, H).unwrap(), cam.project_to_pixel(pts[2], W, H).unwrap());
    let cross = segment_intersection(e0, e1, l0, l1).expect("trajectory crosses the vertical edge on screen");
    assert!(close(pixel(&img, cross), to_bytes(LINE_COLOR), 2), "crossing pixel {:?}", pixel(&img, cross));

    // The green line behind the cuboid is visible beside it.
    let greens = img.pixels().filter(|p| p.0[1] > 200 && p.0[0] < 60 && p.0[2] < 60).count();
    assert!(greens > 100, "hidden-line test needs the line visible outside the cuboid ({greens} px)");
}

#[test]
fn non_finite_input_is_skipped_not_drawn() {
    let (device, queue) = device();
    let cam = camera();
    let (mut scene, centre, line_point) = test_scene(&cam);
    scene.cuboids.push(Cuboid::new(
        Pose::new(Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0), Vec3::ZERO),
        Vec3::ONE,
        CuboidStyle::Keyframe,
    ));
    scene.cuboids.push(Cuboid::new(Pose::new(Quat::IDENTITY, Vec3::INFINITY), Vec3::ONE, CuboidStyle::Ghost));
    // Split the visible trajectory with a NaN point: both halves remain drawn.
    let pts = &mut scene.polylines[0].points;
    let (start, end) = (pts[0], pts[2]);
    *pts = vec![start, start.lerp(end, 0.4), Vec3::NAN, start.lerp(end, 0.6), end];
    scene.polylines.push(Polyline::new(vec![Vec3::NAN; 4], LINE_COLOR, 3.0));
    scene.markers.push(Marker { position: Vec3::new(f32::NAN, 0.0, 0.0), color: palette::MARKER, size_px: 8.0 });

    let mut renderer = Renderer::new(&device, W, H);
    let stats = renderer.render(&device, &queue, &scene, &cam);
    assert_eq!(stats.skipped, 2 + 1 + 4 + 1, "{stats:?}");
    assert_eq!(stats.cuboids, 1);
    let img = renderer.read_image(&device, &queue).expect("read back");
    img.save(out_path("nan_input.png")).expect("save png");

    let c = cam.project_to_pixel(centre, W, H).expect("centre");
    let [r, g, b, _] = pixel(&img, c).map(|v| v as i32);
    assert!(r > 110 && r > g + 30 && g > b + 20, "cuboid still drawn");
    // line_point is at 70 % of the polyline: in the second half, which must still be drawn.
    let l = cam.project_to_pixel(line_point, W, H).expect("line point");
    assert!(close(pixel(&img, l), to_bytes(LINE_COLOR), 2), "line pixel {:?}", pixel(&img, l));
    // The gap at the NaN (between 40 % and 60 %) is not drawn.
    let gap = cam.project_to_pixel(start.lerp(end, 0.5), W, H).expect("gap point");
    assert!(!close(pixel(&img, gap), to_bytes(LINE_COLOR), 30), "gap pixel {:?}", pixel(&img, gap));

    // An invalid camera draws only the background and does not panic.
    let bad = OrbitCamera { pitch: f32::NAN, ..cam };
    let stats = renderer.render(&device, &queue, &scene, &bad);
    assert!(stats.camera_invalid);
    let img = renderer.read_image(&device, &queue).expect("read back");
    assert!(img.pixels().all(|p| close(p.0, to_bytes(BACKGROUND), 1)));
}

#[test]
fn resize_and_unaligned_readback() {
    let (device, queue) = device();
    let cam = camera();
    let (scene, centre, _) = test_scene(&cam);
    let mut renderer = Renderer::new(&device, 64, 64);
    assert_eq!(renderer.size(), (64, 64));
    let generation = renderer.generation();
    renderer.resize(&device, 64, 64);
    assert_eq!(renderer.generation(), generation, "same size is a no-op");
    // 203 * 4 bytes is not a multiple of 256: exercises the row padding.
    renderer.resize(&device, 203, 157);
    assert_eq!(renderer.size(), (203, 157));
    assert_ne!(renderer.generation(), generation);
    renderer.render(&device, &queue, &scene, &cam);
    let img = renderer.read_image(&device, &queue).expect("read back");
    assert_eq!(img.dimensions(), (203, 157));
    assert!(close(img.get_pixel(202, 0).0, to_bytes(BACKGROUND), 1));
    let c = cam.project_to_pixel(centre, 203, 157).expect("centre");
    let [r, g, b, _] = pixel(&img, c).map(|v| v as i32);
    assert!(r > 110 && r > g + 30 && g > b + 20, "cuboid at the centre after resize");

    renderer.resize(&device, 0, 0);
    assert_eq!(renderer.size(), (1, 1), "sizes are clamped to at least 1");
    renderer.render(&device, &queue, &scene, &cam);
    assert_eq!(renderer.read_image(&device, &queue).expect("1x1").dimensions(), (1, 1));

    // The one-shot helper agrees with the renderer.
    let one_shot: Result<RgbaImage, RenderError> = render_to_image(&scene, &cam, 203, 157);
    assert_eq!(one_shot.expect("render_to_image"), img_at(&device, &queue, &scene, &cam));
}

fn img_at(device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene, cam: &OrbitCamera) -> RgbaImage {
    let mut r = Renderer::new(device, 203, 157);
    r.render(device, queue, scene, cam);
    r.read_image(device, queue).expect("read back")
}

/// Intersection of the 2D segments `a0..a1` and `b0..b1`.
fn segment_intersection(a0: Vec2, a1: Vec2, b0: Vec2, b1: Vec2) -> Option<Vec2> {
    let (da, db) = (a1 - a0, b1 - b0);
    let denom = da.perp_dot(db);
    if denom.abs() < 1e-9 {
        return None;
    }
    let t = (b0 - a0).perp_dot(db) / denom;
    let u = (b0 - a0).perp_dot(da) / denom;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then(|| a0 + da * t)
}
