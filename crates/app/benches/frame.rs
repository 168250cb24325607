//! The editor's per-frame CPU cost for a 1,000-keyframe motion: sampling the motion into the
//! scene, the per-frame scene, building the GPU geometry, and uploading it (Mesa lavapipe or
//! whatever adapter `WGPU_BACKEND` selects); and a drag, which solves the project again on every
//! step of the pointer.
//!
//! `WGPU_BACKEND=vulkan cargo bench -p g3motion --bench frame`
#![allow(missing_docs, clippy::unwrap_used)] // criterion_group! makes an undocumented `pub fn`; benchmarks unwrap their setup

use criterion::{Criterion, criterion_group, criterion_main};
use g3motion::editor::document::Document;
use g3motion::scene::{SceneOptions, StaticScene};
use g3motion_render::{FrameBatch, Renderer, headless_device};
use g3motion_solver::examples::smooth_motion_project;
use g3motion_solver::{Keyframe, Motion, Project};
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

/// A drag in the editor at 1,000 keyframes: every step of the pointer moves keyframe 500 and
/// the document solves the project again (`Document::set_project`: `Motion::new`, the
/// solution's statuses and regions, the static scene), then the frame is built and uploaded.
/// The project alternates between two positions of the keyframe, so that every iteration solves.
/// Timed for the paper's mode (Algorithm 1 data) and for poses alone (the default pipeline).
fn drag(c: &mut Criterion) {
    let paper = smooth_motion_project(1_000, 0.5, 50.0);
    let poses = Project {
        keyframes: paper.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect(),
        ..Project::default()
    };
    let mut g = c.benchmark_group("drag-1000-keyframes");
    g.sample_size(20);
    let device = headless_device().ok();
    let mut renderer = device.as_ref().map(|(d, _)| Renderer::new(d, 1280, 800));
    for (name, project) in [("paper-mode", paper), ("poses-alone", poses)] {
        let moved = |dx: f64| {
            let mut p = project.clone();
            p.keyframes[500].c[0] += dx;
            p
        };
        let (a, b) = (moved(0.01), moved(-0.01));
        let mut doc = Document::new(a.clone()).expect("the benchmark motion solves");
        let mut flip = false;
        g.bench_function(name, |bench| {
            bench.iter(|| {
                flip = !flip;
                doc.set_project(if flip { b.clone() } else { a.clone() }).expect("the moved motion solves");
                let (t0, t1) = doc.motion.time_range();
                let scene = doc.scene.frame(&doc.motion, black_box(0.5 * (t0 + t1)));
                if let (Some((device, queue)), Some(renderer)) = (&device, renderer.as_mut()) {
                    renderer.prepare(device, queue, &scene, &doc.scene.camera());
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, frame, drag);
criterion_main!(benches);
