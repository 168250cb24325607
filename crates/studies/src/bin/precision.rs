//! How often the solver's f64 evaluation is certified, and what naive f64 would get wrong.
//!
//! `cargo run --release -p g3motion-studies --bin precision`

use anyhow::Result;
use g3motion_solver::examples::{curve38, smooth_motion_project};
use g3motion_solver::segment::solve_segment_in;
use g3motion_solver::{Motion, Precision, Project, SegmentData, solve_segment};

fn count(name: &str, segs: &[SegmentData]) {
    let (mut f64n, mut dd, mut err, mut naive_wrong) = (0, 0, 0, 0);
    for s in segs {
        let robust = solve_segment(s);
        let naive = solve_segment_in::<f64>(s);
        match &robust {
            Ok(a) if a.precision == Precision::F64 => f64n += 1,
            Ok(_) => dd += 1,
            Err(_) => err += 1,
        }
        // Admissible roots (u > 0, V(u) > 0): the solver's candidates and the roots it withholds
        // as extreme; naive: the same test on naive f64 roots.
        let nr = robust.as_ref().map(|a| a.candidates.len() + a.unreliable.len()).unwrap_or(0);
        let nn = naive
            .as_ref()
            .map(|a| a.roots.iter().zip(&a.root_v).filter(|(u, v)| **u > 0.0 && **v > 0.0).count())
            .unwrap_or(0);
        if nr != nn {
            naive_wrong += 1;
        }
    }
    println!("| {name} | {} | {f64n} | {dd} | {err} | {naive_wrong} |", segs.len());
}

fn sampled(h: f64) -> Vec<SegmentData> {
    let n = (5.0 / h).round() as usize;
    (0..n)
        .map(|k| {
            let a = curve38(k as f64 * h);
            let b = curve38((k + 1) as f64 * h);
            SegmentData { q: [a[0], b[0]], u: [a[1], b[1]], u2: [a[2], b[2]], u3: [a[3], b[3]] }
        })
        .collect()
}

fn project_segments(p: &Project) -> Result<Vec<SegmentData>> {
    let m = Motion::new(p)?;
    Ok((1..=m.segment_count()).map(|l| m.data().segment_data(l)).collect())
}

fn main() -> Result<()> {
    println!(
        "| data | segments | certified in f64 | double-double | degenerate | naive f64 admissible count differs |"
    );
    println!("|---|---|---|---|---|---|");
    for n in 1..=4 {
        let path = format!("{}/../../assets/examples/example{n}.json", env!("CARGO_MANIFEST_DIR"));
        let p = Project::from_json(&std::fs::read_to_string(path)?)?;
        count(&format!("Example {n}"), &project_segments(&p)?);
    }
    count(
        "smooth motion, h = 0.5, Algorithm 1 (gamma 50)",
        &project_segments(&smooth_motion_project(1000, 0.5, 50.0))?,
    );
    let mut p = smooth_motion_project(1000, 0.5, 50.0);
    p.u3_rule = g3motion_solver::prepare::U3Mode::Repair;
    for k in &mut p.keyframes {
        k.u2 = None;
    }
    count("smooth motion, h = 0.5, U^[2] estimated, repair", &project_segments(&p)?);
    for h in [1.0, 0.25, 1.0 / 16.0, 1.0 / 32.0] {
        count(&format!("curve (38), exact data, h = {h}"), &sampled(h));
    }
    Ok(())
}
