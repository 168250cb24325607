//! Solves the segments of a smooth motion with Algorithm 1 data many times (for profilers), and
//! prints the time per segment of those certified in `f64` and of those solved again in
//! double-double: `profile_segment [reps]`.
use g3motion_solver::examples::smooth_motion_project;
use g3motion_solver::prepare::Prepared;
use g3motion_solver::{Precision, SegmentData, solve_segment};
use std::hint::black_box;
use std::time::Instant;

fn time_per_segment(segs: &[SegmentData], reps: usize) -> f64 {
    let t = Instant::now();
    for _ in 0..reps {
        for s in segs {
            black_box(solve_segment(black_box(s)).ok());
        }
    }
    t.elapsed().as_nanos() as f64 / (reps * segs.len().max(1)) as f64
}

fn main() {
    let reps: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let p = smooth_motion_project(100, 0.5, 50.0);
    let Ok(mut d) = Prepared::new(&p) else { return eprintln!("the project does not prepare") };
    d.apply_algorithm1(None);
    let segs: Vec<_> = (1..=100).map(|l| d.segment_data(l)).collect();
    let dd = |s: &SegmentData| solve_segment(s).map(|a| a.precision == Precision::DoubleDouble).unwrap_or(false);
    let (double, single): (Vec<SegmentData>, Vec<SegmentData>) = segs.iter().partition(|s| dd(s));
    println!(
        "all {} segments: {:.0} ns/segment; {} certified in f64: {:.0} ns; {} in double-double: {:.0} ns",
        segs.len(),
        time_per_segment(&segs, reps),
        single.len(),
        time_per_segment(&single, reps),
        double.len(),
        time_per_segment(&double, reps / 10 + 1)
    );
}
