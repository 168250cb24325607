//! Renders a demo scene (cuboids along a helix, trajectories, knots) to a PNG.
//!
//! ```text
//! WGPU_BACKEND=vulkan cargo run -p g3motion-render --example render_demo -- out.png [WIDTH HEIGHT]
//! ```

use std::process::ExitCode;
use std::time::Instant;

use g3motion_render::{
    Cuboid, CuboidStyle, Marker, OrbitCamera, Polyline, Pose, Renderer, Scene, headless_device, palette,
};
use glam::{Quat, Vec3};

/// A smooth demo motion: the centre runs along a helix, the body turns with it and wobbles.
fn pose_at(t: f32) -> Pose {
    let angle = t * std::f32::consts::TAU * 0.8;
    let centre = Vec3::new(3.0 * angle.cos(), 3.0 * angle.sin(), 0.8 + 2.6 * t);
    let rotation = Quat::from_rotation_z(angle + 0.3) * Quat::from_rotation_x(0.6 * (2.0 * angle).sin());
    Pose::new(rotation, centre)
}

fn demo_scene() -> Scene {
    let half = Vec3::new(0.75, 0.42, 0.28);
    let mut scene = Scene { world_axes_length: 1.5, ..Scene::default() };
    let knots = [0.0, 0.25, 0.5, 0.75, 1.0];
    for (i, &t) in knots.iter().enumerate() {
        let style = if i == 2 { CuboidStyle::KeyframeSelected } else { CuboidStyle::Keyframe };
        scene.cuboids.push(Cuboid::new(pose_at(t), half, style));
    }
    for k in 1..16 {
        let t = k as f32 / 16.0;
        if knots.iter().all(|&kt| (kt - t).abs() > 0.03) {
            scene.cuboids.push(Cuboid::new(pose_at(t), half, CuboidStyle::Ghost));
        }
    }
    scene.cuboids.push(Cuboid { show_axes: true, ..Cuboid::new(pose_at(0.62), half, CuboidStyle::Moving) });

    let samples = 400;
    let ts = (0..=samples).map(|i| i as f32 / samples as f32);
    scene.polylines.push(Polyline::new(ts.clone().map(|t| pose_at(t).translation).collect(), palette::TRAJECTORY, 3.0));
    let corner = Vec3::new(half.x, half.y, half.z);
    scene.polylines.push(Polyline::new(
        ts.clone().map(|t| pose_at(t).transform_point(corner)).collect(),
        palette::POINT_TRAJECTORY,
        2.0,
    ));
    scene.polylines.push(Polyline {
        dashed: true,
        ..Polyline::new(
            ts.map(|t| pose_at(t).transform_point(Vec3::new(-half.x, -half.y, -half.z))).collect(),
            [0.10, 0.55, 0.50, 1.0],
            2.0,
        )
    });
    for &t in &knots {
        scene.markers.push(Marker { position: pose_at(t).translation, color: palette::MARKER, size_px: 10.0 });
    }
    scene
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let Some(path) = args.get(1) else {
        eprintln!("usage: render_demo OUT.png [WIDTH HEIGHT]");
        return ExitCode::from(2);
    };
    let width = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1280);
    let height = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(800);
    match run(path, width, height) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("render_demo: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(path: &str, width: u32, height: u32) -> Result<(), Box<dyn std::error::Error>> {
    let scene = demo_scene();
    let mut camera = OrbitCamera { yaw: -0.35, pitch: 0.33, ..OrbitCamera::default() };
    if let Some((min, max)) = scene.bounds() {
        camera.frame_bounds(min, max);
        camera.zoom(1.45);
    }

    let t0 = Instant::now();
    let (device, queue) = headless_device()?;
    let t1 = Instant::now();
    let mut renderer = Renderer::new(&device, width, height);
    let t2 = Instant::now();
    let stats = renderer.render(&device, &queue, &scene, &camera);
    let image = renderer.read_image(&device, &queue)?;
    let t3 = Instant::now();
    // A second frame shows the steady-state cost (pipelines compiled, buffers allocated).
    let prep0 = Instant::now();
    renderer.prepare(&device, &queue, &scene, &camera);
    let prep = prep0.elapsed();
    let f0 = Instant::now();
    renderer.render(&device, &queue, &scene, &camera);
    let _ = renderer.read_image(&device, &queue)?;
    let frame = f0.elapsed();
    image.save(path)?;
    eprintln!(
        "{path}: {width}x{height}, {stats:?}\n device {:.0} ms, renderer {:.0} ms, first frame+readback {:.0} ms, \
         steady frame+readback {:.0} ms, prepare (CPU+upload) {:.2} ms",
        (t1 - t0).as_secs_f64() * 1e3,
        (t2 - t1).as_secs_f64() * 1e3,
        (t3 - t2).as_secs_f64() * 1e3,
        frame.as_secs_f64() * 1e3,
        prep.as_secs_f64() * 1e3,
    );
    Ok(())
}
