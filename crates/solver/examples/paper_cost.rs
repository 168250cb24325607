//! Times `Motion::new` in paper mode (Algorithm 1 data) on the smooth benchmark motion, for
//! profilers: `paper_cost [keyframes] [rounds]`, the fastest round.
use g3motion_solver::Motion;
use g3motion_solver::examples::smooth_motion_project;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let rounds: usize = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    let project = smooth_motion_project(n, 0.5, 50.0);
    let mut best = f64::INFINITY;
    for _ in 0..rounds {
        let t = Instant::now();
        if let Err(e) = Motion::new(&project) {
            return eprintln!("{e}");
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    println!("{n} keyframes, paper mode: Motion::new {:.1} ms (fastest of {rounds})", best * 1e3);
}
