//! Criterion benchmarks of the solver: one segment, whole splines with Algorithm 1, the whole
//! motion (estimation, translation, time), and pose evaluation.
//!
//! `cargo bench -p g3motion-solver --bench solver`
#![allow(missing_docs, clippy::unwrap_used)] // criterion_group! makes an undocumented `pub fn`; benchmarks unwrap their setup

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use g3motion_solver::examples::{curve38, smooth_motion_project};
use g3motion_solver::prepare::Prepared;
use g3motion_solver::spline::SphericalSpline;
use g3motion_solver::timing::TimeMap;
use g3motion_solver::{Keyframe, Motion, Pose, Project, SegmentData, solve_segment};
use std::hint::black_box;

fn segment_data(h: f64, k: usize) -> SegmentData {
    let a = curve38(k as f64 * h);
    let b = curve38((k + 1) as f64 * h);
    SegmentData { q: [a[0], b[0]], u: [a[1], b[1]], u2: [a[2], b[2]], u3: [a[3], b[3]] }
}

fn one_segment(c: &mut Criterion) {
    let mut g = c.benchmark_group("segment");
    // Example 2's segments (Algorithm 1 data, certified in f64) and Example 1's (exact data,
    // clustered roots: double-double) and dense data (h = 1/32, double-double).
    let p = smooth_motion_project(10, 0.5, 50.0);
    let data = Prepared::new(&p).unwrap();
    let alg1 = data.segment_data(3);
    g.bench_function("algorithm1-data", |b| b.iter(|| solve_segment(black_box(&alg1))));
    let ex1 = segment_data(1.0, 3);
    g.bench_function("example1-exact-data", |b| b.iter(|| solve_segment(black_box(&ex1))));
    let dense = segment_data(1.0 / 32.0, 40);
    g.bench_function("dense-h-1/32", |b| b.iter(|| solve_segment(black_box(&dense))));
    g.finish();
}

fn spline(c: &mut Criterion) {
    let mut g = c.benchmark_group("spline-algorithm1");
    g.sample_size(10);
    for n in [10usize, 1_000, 100_000] {
        let p = smooth_motion_project(n, 0.5, 50.0);
        let prepared = Prepared::new(&p).unwrap();
        g.throughput(Throughput::Elements(n as u64));
        // Algorithm 1 and every segment's spherical solve, from the prepared data.
        g.bench_with_input(BenchmarkId::new("algorithm1+solve", n), &n, |b, _| {
            b.iter_batched(
                || prepared.clone(),
                |mut d| {
                    d.apply_algorithm1(None);
                    SphericalSpline::solve(&d, |_| Default::default())
                },
                BatchSize::LargeInput,
            )
        });
        // Everything: validation, normalisation, Algorithm 1, solve, translation, time maps.
        g.bench_with_input(BenchmarkId::new("motion", n), &n, |b, _| b.iter(|| Motion::new(black_box(&p)).unwrap()));
    }
    g.finish();
}

fn poses(c: &mut Criterion) {
    let mut g = c.benchmark_group("pose");
    let p = smooth_motion_project(1_000, 0.5, 50.0);
    let m = Motion::new(&p).unwrap();
    // (Algorithm 1's bisector rule leaves a few segments withheld as extreme; they evaluate
    // their display fallback, at the same cost.)
    let failing = m.segments().iter().filter(|s| s.failure.is_some()).count();
    eprintln!("pose benchmarks on 1,000 segments, {failing} of them with the display fallback");
    let n = 1_000_000;
    let params: Vec<f64> = (0..n).map(|i| 1000.0 * ((i as f64 * 0.618_033_988_75) % 1.0)).collect();
    let mut out = vec![Pose::default(); n];
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("batch-1e6-random", |b| b.iter(|| m.poses(black_box(&params), &mut out)));
    let sorted: Vec<f64> = (0..n).map(|i| 1000.0 * i as f64 / n as f64).collect();
    g.bench_function("batch-1e6-sorted", |b| b.iter(|| m.poses(black_box(&sorted), &mut out)));
    let times: Vec<f64> = (0..n).map(|i| 499.5 * i as f64 / n as f64).collect();
    g.bench_function("batch-by-time-1e6-sorted", |b| b.iter(|| m.poses_at_times(black_box(&times), &mut out)));
    let small: Vec<f64> = (0..1000).map(|i| 1000.0 * ((i as f64 * 0.618_033_988_75) % 1.0)).collect();
    let mut small_out = vec![Pose::default(); small.len()];
    g.throughput(Throughput::Elements(small.len() as u64));
    g.bench_function("batch-1e3-random-in-cache", |b| b.iter(|| m.poses(black_box(&small), &mut small_out)));
    g.throughput(Throughput::Elements(1));
    g.bench_function("single", |b| b.iter(|| m.pose(black_box(437.25))));
    g.bench_function("single-by-time", |b| b.iter(|| m.pose_at_time(black_box(218.6))));
    // The default pipeline from poses alone: affine time maps, inverted with no iteration.
    let alone = Project {
        keyframes: p.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect(),
        ..Project::default()
    };
    let ma = Motion::new(&alone).unwrap();
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("poses-alone-batch-1e6-sorted", |b| b.iter(|| ma.poses(black_box(&sorted), &mut out)));
    g.bench_function("poses-alone-batch-by-time-1e6-sorted", |b| {
        b.iter(|| ma.poses_at_times(black_box(&times), &mut out))
    });
    g.finish();
}

/// The benchmark motion of `docs/benchmarks.md` (10,000 keyframes, h = 0.5): with Algorithm 1
/// data (the timed data) and from poses alone (the default pipeline).
fn benchmark_motions() -> [(&'static str, Motion); 2] {
    let p = smooth_motion_project(10_000, 0.5, 50.0);
    let alone = Project {
        keyframes: p.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect(),
        ..Project::default()
    };
    [("algorithm1", Motion::new(&p).unwrap()), ("poses-alone", Motion::new(&alone).unwrap())]
}

/// 10^6 poses by spline parameter and by time, equally spaced, on the benchmark motion (the
/// comparison of issue 14, item 4: by time within 1.5x of by parameter). Single thread.
fn poses_by_time(c: &mut Criterion) {
    let mut g = c.benchmark_group("pose-10000");
    g.sample_size(30);
    let n = 1_000_000;
    let mut out = vec![Pose::default(); n];
    g.throughput(Throughput::Elements(n as u64));
    for (name, m) in benchmark_motions() {
        let segments = m.segment_count() as f64;
        let params: Vec<f64> = (0..n).map(|i| segments * i as f64 / n as f64).collect();
        let (t0, t1) = m.time_range();
        let times: Vec<f64> = (0..n).map(|i| t0 + (t1 - t0) * i as f64 / n as f64).collect();
        g.bench_function(format!("{name}/by-param-1e6-sorted"), |b| b.iter(|| m.poses(black_box(&params), &mut out)));
        g.bench_function(format!("{name}/by-time-1e6-sorted"), |b| {
            b.iter(|| m.poses_at_times(black_box(&times), &mut out))
        });
    }
    g.finish();
}

/// The cost of the time maps (with their inverses) against the whole solve, on the benchmark
/// motion with Algorithm 1 data: every segment's `TimeMap::new` from its ends and `phi`, and
/// `Motion::new` (run with `RAYON_NUM_THREADS=1` for the single-thread figure).
fn time_map_build(c: &mut Criterion) {
    let mut g = c.benchmark_group("time-maps-10000");
    g.sample_size(20);
    let p = smooth_motion_project(10_000, 0.5, 50.0);
    let m = Motion::new(&p).unwrap();
    let param = &m.data().param;
    let inputs: Vec<(f64, f64, [[f64; 3]; 2])> = m
        .spherical()
        .segments
        .iter()
        .filter_map(|s| s.candidate().map(|c| (param[s.segment - 1], param[s.segment], c.phi)))
        .collect();
    g.throughput(Throughput::Elements(inputs.len() as u64));
    g.bench_function("time-map-new", |b| {
        b.iter(|| inputs.iter().map(|(s0, s1, phi)| TimeMap::new(*s0, *s1, phi)).collect::<Vec<_>>())
    });
    g.throughput(Throughput::Elements(m.segment_count() as u64));
    g.bench_function("motion-new", |b| b.iter(|| Motion::new(black_box(&p)).unwrap()));
    g.finish();
}

criterion_group!(benches, one_segment, spline, poses, poses_by_time, time_map_build);
criterion_main!(benches);
