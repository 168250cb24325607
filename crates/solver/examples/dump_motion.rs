//! Writes keyframes and dense truth samples of a built-in reference motion as JSON, for
//! comparisons with other tools: `dump_motion smooth|curve38 SPACING END`. The smooth benchmark
//! motion carries its centre; curve (38) is orientations only (centre at the origin).
use g3motion_solver::examples::{curve38, smooth_motion_raw};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(name), Some(h), Some(end)) =
        (args.get(1), args.get(2).and_then(|s| s.parse::<f64>().ok()), args.get(3).and_then(|s| s.parse::<f64>().ok()))
    else {
        return eprintln!("usage: dump_motion smooth|curve38 SPACING END");
    };
    let at = |s: f64| -> Option<([f64; 4], [f64; 3])> {
        match name.as_str() {
            "smooth" => {
                let (q, c) = smooth_motion_raw(s);
                Some((q[0].normalize().to_array(), c[0].to_array()))
            }
            "curve38" => Some((curve38(s)[0].normalize().to_array(), [0.0; 3])),
            _ => None,
        }
    };
    let n = (end / h).round() as usize;
    let keys: Vec<_> = (0..=n).filter_map(|i| at(i as f64 * h).map(|p| (i as f64 * h, p))).collect();
    let dense: Vec<_> =
        (0..=2000).filter_map(|i| at(end * i as f64 / 2000.0).map(|p| (end * i as f64 / 2000.0, p))).collect();
    if keys.is_empty() {
        return eprintln!("unknown motion {name}");
    }
    println!("{}", serde_json::json!({ "keys": keys, "dense": dense }));
}
