//! Measures the per-frame CPU cost of a large scene: building the instance data
//! ([`FrameBatch::build`], no GPU) and [`Renderer::prepare`] (build + `write_buffer` uploads),
//! plus a full frame on the GPU.
//!
//! ```text
//! WGPU_BACKEND=vulkan cargo run --release -p g3motion-render --example prepare_bench [KEYFRAMES]
//! ```
//! Scene: KEYFRAMES (default 1000) keyframe cuboids, 20 samples per keyframe interval for the
//! centre trajectory and two body-point trajectories, one marker per keyframe, grid and axes.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use g3motion_render::{
    Cuboid, CuboidStyle, FrameBatch, Marker, OrbitCamera, Polyline, Pose, Renderer, Scene, headless_device, palette,
};
use glam::{Quat, Vec3};

fn pose_at(t: f32) -> Pose {
    let a = t * 40.0;
    Pose::new(
        Quat::from_rotation_z(a) * Quat::from_rotation_x(0.5 * a.sin()),
        Vec3::new(5.0 * a.cos(), 5.0 * a.sin(), 1.0 + 4.0 * t),
    )
}

fn build_scene(scene: &mut Scene, keyframes: usize) {
    scene.clear_items();
    let half = Vec3::new(0.3, 0.2, 0.1);
    for i in 0..keyframes {
        let t = i as f32 / (keyframes - 1).max(1) as f32;
        scene.cuboids.push(Cuboid::new(pose_at(t), half, CuboidStyle::Keyframe));
        scene.markers.push(Marker { position: pose_at(t).translation, color: palette::MARKER, size_px: 6.0 });
    }
    scene.cuboids.push(Cuboid { show_axes: true, ..Cuboid::new(pose_at(0.5), half, CuboidStyle::Moving) });
    let samples = keyframes * 20;
    for (body_point, color) in
        [(Vec3::ZERO, palette::TRAJECTORY), (half, palette::POINT_TRAJECTORY), (-half, palette::POINT_TRAJECTORY)]
    {
        let points = (0..=samples).map(|i| pose_at(i as f32 / samples as f32).transform_point(body_point)).collect();
        scene.polylines.push(Polyline::new(points, color, 2.0));
    }
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn main() -> ExitCode {
    let keyframes = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000usize);
    let mut scene = Scene::default();
    build_scene(&mut scene, keyframes);
    let mut camera = OrbitCamera::default();
    if let Some((min, max)) = scene.bounds() {
        camera.frame_bounds(min, max);
    }
    let (w, h) = (1280, 800);

    let mut batch = FrameBatch::new();
    let stats = batch.build(&scene, &camera, w, h);
    let build: Vec<Duration> = (0..50)
        .map(|_| {
            let t = Instant::now();
            batch.build(&scene, &camera, w, h);
            t.elapsed()
        })
        .collect();
    println!("{stats:?}, {:.2} MB uploaded per frame", batch.upload_bytes() as f64 / 1e6);
    println!("FrameBatch::build (CPU only): median {:.3} ms", median(build));

    let (device, queue) = match headless_device() {
        Ok(dq) => dq,
        Err(e) => {
            eprintln!("prepare_bench: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut renderer = Renderer::new(&device, w, h);
    renderer.render(&device, &queue, &scene, &camera);
    let prepare: Vec<Duration> = (0..50)
        .map(|_| {
            let t = Instant::now();
            renderer.prepare(&device, &queue, &scene, &camera);
            let d = t.elapsed();
            queue.submit([]);
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
            d
        })
        .collect();
    println!("Renderer::prepare (build + write_buffer): median {:.3} ms", median(prepare));
    let frames: Vec<Duration> = (0..5)
        .map(|_| {
            let t = Instant::now();
            renderer.render(&device, &queue, &scene, &camera);
            let _ = device.poll(wgpu::PollType::wait_indefinitely());
            t.elapsed()
        })
        .collect();
    println!("full {w}x{h} frame on the GPU (submit + wait): median {:.1} ms", median(frames));
    ExitCode::SUCCESS
}
