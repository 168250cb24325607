//! Evaluates batches of poses many times (for profilers), alternating the dispatched batch
//! path (`Motion::poses`) with the portable scalar one (`MotionSegment::pose` in a loop), and
//! with `Motion::poses_at_times`, and prints the fastest round of each: `profile_poses [reps]`.
use g3motion_solver::examples::smooth_motion_project;
use g3motion_solver::spline::locate;
use g3motion_solver::{Motion, Pose};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let reps: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(2_000);
    let m = match Motion::new(&smooth_motion_project(1_000, 0.5, 50.0)) {
        Ok(m) => m,
        Err(e) => return eprintln!("{e}"),
    };
    let n = m.segment_count();
    let params: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.618_033_988_75 * n as f64) % n as f64).collect();
    let mut out = vec![Pose::default(); params.len()];
    let per = (reps * params.len()) as f64;
    let (t0, t1) = m.time_range();
    let times: Vec<f64> = (0..1000).map(|i| t0 + (t1 - t0) * ((i as f64 * 0.618_033_988_75) % 1.0)).collect();
    let mut sorted_times = times.clone();
    sorted_times.sort_by(f64::total_cmp);
    let (mut fast, mut scalar, mut by_time, mut by_sorted_time) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut single = f64::INFINITY;
    for _ in 0..15 {
        let t = Instant::now();
        for _ in 0..reps {
            m.poses(black_box(&params), &mut out);
            black_box(&out);
        }
        fast = fast.min(t.elapsed().as_nanos() as f64 / per);
        let t = Instant::now();
        for _ in 0..reps {
            for (s, o) in black_box(&params).iter().zip(out.iter_mut()) {
                let (l, u) = locate(*s, n);
                *o = m.segments()[l - 1].pose(u);
            }
            black_box(&out);
        }
        scalar = scalar.min(t.elapsed().as_nanos() as f64 / per);
        let t = Instant::now();
        for _ in 0..reps {
            for (s, o) in black_box(&params).iter().zip(out.iter_mut()) {
                *o = m.pose(*s);
            }
            black_box(&out);
        }
        single = single.min(t.elapsed().as_nanos() as f64 / per);
        let t = Instant::now();
        for _ in 0..reps {
            m.poses_at_times(black_box(&times), &mut out);
            black_box(&out);
        }
        by_time = by_time.min(t.elapsed().as_nanos() as f64 / per);
        let t = Instant::now();
        for _ in 0..reps {
            m.poses_at_times(black_box(&sorted_times), &mut out);
            black_box(&out);
        }
        by_sorted_time = by_sorted_time.min(t.elapsed().as_nanos() as f64 / per);
    }
    // A large batch at 10,000 keyframes: 1,000,000 equally spaced parameters (56 MB of output).
    let big = match Motion::new(&smooth_motion_project(10_000, 0.5, 50.0)) {
        Ok(m) => m,
        Err(e) => return eprintln!("{e}"),
    };
    let nb = big.segment_count() as f64;
    let big_params: Vec<f64> = (0..1_000_000).map(|i| nb * i as f64 / 1e6).collect();
    let mut big_out = vec![Pose::default(); big_params.len()];
    let mut large = f64::INFINITY;
    for _ in 0..7 {
        let t = Instant::now();
        big.poses(black_box(&big_params), &mut big_out);
        black_box(&big_out);
        large = large.min(t.elapsed().as_nanos() as f64 / 1e6);
    }
    println!("1e6 equally spaced poses at 10,000 keyframes: {large:.2} ns/pose (fastest of 7)");
    println!(
        "fastest of 15 rounds: poses {fast:.2} ns/pose, scalar loop {scalar:.2} ns/pose (ratio {:.2}), \
         pose() in a loop {single:.2} ns/pose, poses_at_times: random times {by_time:.2} ns/pose, sorted {by_sorted_time:.2} ns/pose",
        scalar / fast
    );
}
