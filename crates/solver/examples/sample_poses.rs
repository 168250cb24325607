//! Samples a project's motion at given times, for studies driven from other tools:
//! `sample_poses PROJECT.json TIMES.json` prints one JSON object with the poses at those times
//! (`[q0, q1, q2, q3, x, y, z]`, scalar first), whether every segment is admissible, the smallest
//! `|q|^2` and the kind of each segment.
use g3motion_solver::{Motion, Project};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: sample_poses PROJECT.json TIMES.json");
        std::process::exit(2);
    }
    let run = || -> Result<String, String> {
        let text = std::fs::read_to_string(&args[1]).map_err(|e| e.to_string())?;
        let project = Project::from_json(&text).map_err(|e| e.to_string())?;
        let times: Vec<f64> = serde_json::from_str(&std::fs::read_to_string(&args[2]).map_err(|e| e.to_string())?)
            .map_err(|e| e.to_string())?;
        let m = Motion::new(&project).map_err(|e| e.to_string())?;
        let poses: Vec<[f64; 7]> = times
            .iter()
            .map(|&t| {
                let p = m.pose_at_time(t);
                let r = p.rotation;
                [r.w, r.x, r.y, r.z, p.translation.x, p.translation.y, p.translation.z]
            })
            .collect();
        let min_norm =
            m.segments().iter().filter_map(|s| s.norm_minimum()).map(|(_, v)| v).fold(f64::INFINITY, f64::min);
        let kinds: Vec<String> = m.spherical().segments.iter().map(|s| s.kind.label().to_string()).collect();
        let failing: Vec<usize> = m.segments().iter().filter(|s| s.is_fallback()).map(|s| s.segment).collect();
        let out = serde_json::json!({
            "poses": poses,
            "admissible": m.all_admissible(),
            "failing": failing,
            "min_norm": min_norm,
            "kinds": kinds,
        });
        Ok(out.to_string())
    };
    match run() {
        Ok(s) => println!("{s}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
