use g3motion_solver::ddouble::DoubleDouble;
use g3motion_solver::*;
use std::time::Instant;
fn main() {
    let mut segs = vec![];
    for k in 0..5 {
        let a = examples::curve38(k as f64);
        let b = examples::curve38((k + 1) as f64);
        segs.push(SegmentData { q: [a[0], b[0]], u: [a[1], b[1]], u2: [a[2], b[2]], u3: [a[3], b[3]] });
    }
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(200000);
    let only: Option<usize> = std::env::args().nth(2).map(|s| s.parse().unwrap());
    for (name, f) in [("f64", 0), ("dd", 1), ("auto", 2)] {
        if only.is_some_and(|o| o != f) {
            continue;
        }
        let t = Instant::now();
        let mut acc = 0.0;
        for i in 0..n {
            let d = &segs[i % 5];
            let r = match f {
                0 => segment::solve_segment_in::<f64>(d),
                1 => segment::solve_segment_in::<DoubleDouble>(d),
                _ => solve_segment(d),
            };
            if let Ok(r) = r {
                acc += r.roots.len() as f64;
            }
        }
        println!("{name}: {:.0} ns/segment ({acc})", t.elapsed().as_nanos() as f64 / n as f64);
    }
}
