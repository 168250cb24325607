mod verify_common;
use g3motion_solver::*;
#[test]
fn lengths_random() {
    let mut rng = verify_common::Rng::new(0x9e37_79b9_7f4a_7c15);
    let (mut multi, mut flips, mut maxerr) = (0, 0, 0.0f64);
    for i in 0..20000 {
        let d = verify_common::random_segment(&mut rng);
        let Ok(a) = solve_segment(&d) else { continue };
        if a.candidates.is_empty() { continue; }
        let acc: Vec<f64> = a.candidates.iter().map(|c| verify_common::quartic_length(&c.control_points, 256)).collect();
        for (c, l) in a.candidates.iter().zip(&acc) { maxerr = maxerr.max((c.length - l).abs() / l); }
        if a.candidates.len() < 2 { continue; }
        multi += 1;
        let ch = a.choose(RootChoice::MinimalLength).unwrap();
        let best = (0..acc.len()).min_by(|&x, &y| acc[x].total_cmp(&acc[y])).unwrap();
        if ch != best {
            flips += 1;
            if flips <= 3 {
                println!("seg {i}: solver lengths {:?} accurate {:?} chosen {ch} vs {best}\n data {:?}", a.candidates.iter().map(|c| c.length).collect::<Vec<_>>(), acc, d);
            }
        }
    }
    println!("multi {multi} flips {flips} max rel length err {maxerr:e}");
}
