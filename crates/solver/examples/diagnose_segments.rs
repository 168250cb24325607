//! Prints, for each segment of a project, its kind, the root choice, the real roots of (21),
//! the candidates and unreliable roots and the arithmetic: `diagnose_segments PROJECT.json`.
use g3motion_solver::{Motion, Project};

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        return eprintln!("usage: diagnose_segments PROJECT.json");
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => return eprintln!("{e}"),
    };
    let project = match Project::from_json(&text) {
        Ok(p) => p,
        Err(e) => return eprintln!("{e}"),
    };
    let m = match Motion::new(&project) {
        Ok(m) => m,
        Err(e) => return eprintln!("{e}"),
    };
    for s in &m.spherical().segments {
        let l = s.segment;
        let h = m.data().param[l] - m.data().param[l - 1];
        let spline = (m.data().spline[l - 1], m.data().spline[l]);
        let src = (m.data().sources[l - 1].u3, m.data().sources[l].u3);
        if let Err(e) = g3motion_solver::special::solve_linear(&m.data().segment_data(l), h) {
            println!("{l}: linear construction fails: {e}");
        }
        match &s.analysis {
            Ok(a) => println!(
                "{l}: {} h^2 {:.3e} spline {spline:?} u3 {src:?} choice {:?} chosen {:?} roots {:?} cand {:?} unreliable {:?} {:?}",
                s.kind.label(),
                h * h,
                s.choice,
                s.chosen,
                a.roots.as_slice(),
                a.candidates.iter().map(|c| (c.u, c.v)).collect::<Vec<_>>(),
                a.unreliable.as_slice(),
                a.precision
            ),
            Err(e) => println!("{l}: {} spline {spline:?} failure {e}", s.kind.label()),
        }
    }
}
