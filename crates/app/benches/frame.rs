//! The editor's per-frame CPU cost for a 1,000-keyframe motion: sampling the motion into the
//! scene, the per-frame scene, building the GPU geometry, and uploading it (Mesa lavapipe or
//! whatever adapter `WGPU_BACKEND` selects).
//!
//! `WGPU_BACKEND=vulkan cargo bench -p g3motion --bench frame`
#![allow(missing_docs, clippy::unwrap_used)] // criterion_group! makes an undocumented `pub fn`; benchmarks unwrap their setup

use criterion::{Criterion, criterion_group, criterion_main};
use g3motion::scene::{SceneOptions, StaticScene};
use g3motion_render::{FrameBatch, Renderer, headless_device};
use g3motion_solver::Motion;
use g3motion_solver::examples::smooth_motion_project;
use std::hint::black_box;

fn frame(c: &mut Criterion) {
    let project = smooth_motion_project(1_000, 0.5, 50.0);
    let motion = Motion::new(&project).expect("the benchmark motion solves");
    let opts = SceneOptions::default();
    let (t0, t1) = motion.time_range();
    let t = 0.5 * (t0 + t1);
    let mut g = c.benchmark_group("frame-1000-keyframes");
    g.sample_size(20);
    // When the project changes: every trajectory sampled again (24 poses per segment).
    g.bench_function("sample-static-scene", |b| b.iter(|| StaticScene::new(black_box(&project), &motion, &opts)));
    let stat = StaticScene::new(&project, &motion, &opts);
    let camera = stat.camera();
    // Every frame during playback: the static scene plus the moving cuboid at time t.
    g.bench_function("frame-scene", |b| b.iter(|| stat.frame(&motion, black_box(t))));
    let mut batch = FrameBatch::new();
    g.bench_function("frame-scene+geometry", |b| {
        b.iter(|| {
            let scene = stat.frame(&motion, black_box(t));
            batch.build(&scene, &camera, 1280, 800)
        })
    });
    match headless_device() {
        Ok((device, queue)) => {
            let mut renderer = Renderer::new(&device, 1280, 800);
            g.bench_function("frame-scene+geometry+upload", |b| {
                b.iter(|| {
                    let scene = stat.frame(&motion, black_box(t));
                    renderer.prepare(&device, &queue, &scene, &camera)
                })
            });
            g.bench_function("resample+geometry+upload", |b| {
                b.iter(|| {
                    let stat = StaticScene::new(&project, &motion, &opts);
                    let scene = stat.frame(&motion, black_box(t));
                    renderer.prepare(&device, &queue, &scene, &camera)
                })
            });
        }
        Err(e) => eprintln!("no GPU adapter, upload not measured: {e}"),
    }
    g.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
