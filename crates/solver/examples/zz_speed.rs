#![allow(missing_docs)]
use g3motion_solver::{Motion, Project};
fn main() {
    let dir = std::env::args().nth(1).unwrap();
    let n: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    for k in 0..n {
        let p = Project::from_json(&std::fs::read_to_string(format!("{dir}/c{k}.json")).unwrap()).unwrap();
        match Motion::new(&p) {
            Ok(m) => {
                let fails = m.segments().iter().filter(|s| s.failure.is_some()).count();
                let minq =
                    m.segments().iter().filter_map(|s| s.norm_minimum()).map(|x| x.1).fold(f64::INFINITY, f64::min);
                let (t0, t1) = m.time_range();
                let mut speed: f64 = 0.0;
                for i in 0..=4000 {
                    let t = t0 + (t1 - t0) * i as f64 / 4000.0;
                    speed = speed.max(m.pose_velocity_at_time(t).angular.length());
                }
                println!("{k} {speed} {minq} {fails}");
            }
            Err(e) => println!("{k} err {e}"),
        }
    }
}
