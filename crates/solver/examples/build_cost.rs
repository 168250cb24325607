//! Times `Motion::new` from poses alone (the default pipeline) on the smooth benchmark motion:
//! `build_cost [keyframes] [spacing]`, the fastest of five runs.
use g3motion_solver::examples::smooth_motion_raw;
use g3motion_solver::{Keyframe, Motion, Project};
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let h: f64 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(0.05);
    let keyframes = (0..n)
        .map(|i| {
            let s = i as f64 * h;
            let (q, c) = smooth_motion_raw(s);
            Keyframe { time: Some(s), ..Keyframe::pose(q[0].to_array(), c[0].to_array()) }
        })
        .collect();
    let project = Project { keyframes, ..Project::default() };
    let mut best = f64::INFINITY;
    let mut admissible = false;
    for _ in 0..5 {
        let t = Instant::now();
        match Motion::new(&project) {
            Ok(m) => admissible = m.all_admissible(),
            Err(e) => return eprintln!("{e}"),
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    let (mut prep, mut solve, mut parts) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let t = Instant::now();
        let Ok(prepared) = g3motion_solver::prepare::Prepared::new(&project) else { return };
        prep = prep.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let choices: Vec<_> = (1..prepared.len()).map(|l| prepared.root_choice(l)).collect();
        let spherical = g3motion_solver::spline::SphericalSpline::solve(&prepared, |l| choices[l - 1]);
        solve = solve.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let m = Motion::from_parts(prepared, spherical);
        parts = parts.min(t.elapsed().as_secs_f64());
        drop(m);
    }
    println!(
        "parts (fastest of 5 each): data (Prepared::new) {:.1} ms, spherical solve {:.1} ms, assembly (Motion::from_parts) {:.1} ms",
        prep * 1e3,
        solve * 1e3,
        parts * 1e3
    );
    println!("{n} keyframes, h = {h}: Motion::new {:.1} ms (fastest of 5), all admissible: {admissible}", best * 1e3);
}
