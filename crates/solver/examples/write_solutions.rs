//! Writes the solved documents of Examples 1–3 that `tests/reference/examples_mpmath.py` reads,
//! exactly as `g3motion solve` prints them, for when the command line is not at hand:
//! `cargo run -p g3motion-solver --example write_solutions -- DIR` writes
//! `DIR/example{1,2,3}.solution.json` (default `DIR`: the system's temporary directory).
use g3motion_solver::solution::Solution;
use g3motion_solver::{Motion, Project};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| std::env::temp_dir().display().to_string());
    for k in 1..=3 {
        let path = format!("{}/../../assets/examples/example{k}.json", env!("CARGO_MANIFEST_DIR"));
        let project = Project::from_json(&std::fs::read_to_string(&path)?)?;
        let motion = Motion::new(&project)?;
        let solution = Solution::new(&motion, project.gamma);
        let out = format!("{dir}/example{k}.solution.json");
        std::fs::write(&out, g3motion_solver::json::to_string(&solution)?)?;
        println!("wrote {out}");
    }
    Ok(())
}
