//! Solves the segments of a smooth motion with Algorithm 1 data many times (for profilers).
use g3motion_solver::examples::smooth_motion_project;
use g3motion_solver::prepare::Prepared;
use std::hint::black_box;
fn main() {
    let reps: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let p = smooth_motion_project(100, 0.5, 50.0);
    let d = Prepared::new(&p).unwrap();
    let segs: Vec<_> = (1..=100).map(|l| d.segment_data(l)).collect();
    let mut dd = 0;
    for s in &segs {
        if g3motion_solver::solve_segment(s)
            .map(|a| a.precision == g3motion_solver::Precision::DoubleDouble)
            .unwrap_or(false)
        {
            dd += 1;
        }
    }
    eprintln!("{dd} of 100 in double-double");
    let t = std::time::Instant::now();
    for _ in 0..reps {
        for s in &segs {
            black_box(g3motion_solver::solve_segment(black_box(s)).ok());
        }
    }
    eprintln!("{:.0} ns/segment", t.elapsed().as_nanos() as f64 / (reps * 100) as f64);
}
