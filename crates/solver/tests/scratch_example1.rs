use g3motion_solver::algorithm1::*;
use g3motion_solver::*;
#[test]
fn example2_print() {
    let d: Vec<_> = (0..6).map(|i| examples::curve38(i as f64)).collect();
    let q: Vec<_> = d.iter().map(|x| x[0]).collect();
    let u: Vec<_> = d.iter().map(|x| x[1]).collect();
    let u2: Vec<_> = d.iter().map(|x| x[2]).collect();
    for order in [StepOrder::ModifyFirst, StepOrder::AsListed] {
        let r = algorithm1_ordered(&q, &u, &u2, &Algorithm1Options::with_gamma(230.0), order).unwrap();
        println!(
            "{order:?} mods: {:?}",
            r.modifications.iter().map(|m| (m.keyframe, m.relative_change)).collect::<Vec<_>>()
        );
        for l in 1..6 {
            let sd = SegmentData {
                q: [q[l - 1], q[l]],
                u: [u[l - 1], u[l]],
                u2: [r.u2[l - 1], r.u2[l]],
                u3: [r.u3[l - 1], r.u3[l]],
            };
            let a = solve_segment(&sd).unwrap();
            let f = segment::solve_segment_in::<f64>(&sd).unwrap();
            let (c64, e64, ae, be) = segment::debug_coefficients::<f64>(&sd).unwrap();
            let (cdd, _, _, _) = segment::debug_coefficients::<g3motion_solver::ddouble::DoubleDouble>(&sd).unwrap();
            println!(
                "   actual err {:?}\n   bound      {:?}\n   alpha err bound {:?}\n  beta err bound {:?}\n  alpha {:?} beta {:?}",
                c64.iter().zip(cdd.iter()).map(|(a, b)| (a - b).abs()).collect::<Vec<_>>(),
                e64,
                ae,
                be,
                a.alpha,
                a.beta
            );
            println!("   f64: {:?} coef {:?} cond {:.2e}", f.uncertain, f.quartic, f.frame_condition);
            let th = regions::TheoremChecks::new(&a.alpha, &a.beta, !a.candidates.is_empty());
            println!(
                " seg {l}: {:?} roots {:?} cands {:?} th2 {} (26) {} (27) {}",
                a.precision,
                a.roots,
                a.candidates.iter().map(|c| c.u).collect::<Vec<_>>(),
                th.theorem_2,
                th.inequality_26,
                th.inequality_27
            );
        }
    }
}
