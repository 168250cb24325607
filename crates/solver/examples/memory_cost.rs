//! What a solved motion stores per segment, and how long its poses take: `memory_cost [sizes]`
//! prints `std::mem::size_of` of the per-segment types; `memory_cost candidates [keyframes]` how
//! many segments of the benchmark motion have how many candidates; `memory_cost poses [keyframes] [rounds]`
//! times 10^6 poses by parameter and by time on the benchmark motion (with Algorithm 1 data and
//! from poses alone), the median of `rounds` rounds in ms.
use g3motion_solver::examples::smooth_motion_project;
use g3motion_solver::motion::MotionSegment;
use g3motion_solver::pose_kernel::PoseKernel;
use g3motion_solver::spline::SphericalSegment;
use g3motion_solver::timing::TimeMap;
use g3motion_solver::{Candidate, Keyframe, Motion, Pose, Project, SegmentAnalysis};
use std::hint::black_box;
use std::mem::size_of;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let p = smooth_motion_project(n, 0.5, 50.0);
    let alone = Project {
        keyframes: p.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect(),
        ..Project::default()
    };
    if args.get(1).map(String::as_str) == Some("candidates") {
        // How many segments have 0, 1, .. 4 candidates, and how many failed before any.
        for (name, project) in [("algorithm 1", &p), ("poses alone", &alone)] {
            let Ok(m) = Motion::new(project) else { return eprintln!("{name}: input error") };
            let mut count = [0usize; 6];
            for s in &m.spherical().segments {
                count[s.analysis.as_ref().map_or(5, |a| a.candidates.len())] += 1;
            }
            println!("{name}: segments with 0..=4 candidates {:?}, failed {}", &count[..5], count[5]);
        }
        return;
    }
    if args.get(1).map(String::as_str) != Some("poses") {
        println!("Candidate {} B", size_of::<Candidate>());
        println!("SegmentAnalysis {} B", size_of::<SegmentAnalysis>());
        println!("SphericalSegment {} B", size_of::<SphericalSegment>());
        println!("TimeMap {} B", size_of::<TimeMap>());
        println!("MotionSegment {} B", size_of::<MotionSegment>());
        println!("PoseKernel {} B, Option<PoseKernel> {} B", size_of::<PoseKernel>(), size_of::<Option<PoseKernel>>());
        return;
    }
    let rounds: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(9);
    let count = 1_000_000;
    let mut out = vec![Pose::default(); count];
    for (name, project) in [("algorithm 1", &p), ("poses alone", &alone)] {
        let Ok(m) = Motion::new(project) else { return eprintln!("{name}: input error") };
        let segments = m.segment_count() as f64;
        let params: Vec<f64> = (0..count).map(|i| segments * i as f64 / count as f64).collect();
        let (t0, t1) = m.time_range();
        let times: Vec<f64> = (0..count).map(|i| t0 + (t1 - t0) * i as f64 / count as f64).collect();
        let median = |f: &mut dyn FnMut()| {
            let mut v: Vec<f64> = (0..rounds.max(1))
                .map(|_| {
                    let t = Instant::now();
                    f();
                    t.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let by_param = median(&mut || m.poses(black_box(&params), &mut out));
        let by_time = median(&mut || m.poses_at_times(black_box(&times), &mut out));
        println!("{name}: 10^6 poses by parameter {by_param:.2} ms, by time {by_time:.2} ms (medians of {rounds})");
    }
}
