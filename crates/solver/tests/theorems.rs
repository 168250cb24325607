//! Section 5: Theorem 2's regions guarantee admissibility; Algorithm 1 makes every segment
//! satisfy Theorem 2; the order of its steps matters (our choice against the paper's listing).

mod verify_common;

use g3motion_solver::algorithm1::{Algorithm1Options, StepOrder, algorithm1_ordered};
use g3motion_solver::frame::Frame;
use g3motion_solver::regions::{Hats, TheoremChecks};
use g3motion_solver::{SegmentData, solve_segment};
use glam::DVec4;
use verify_common::Rng;

/// Random keyframes along a wandering path on the unit sphere of quaternions.
fn random_keyframes(rng: &mut Rng, n: usize) -> (Vec<DVec4>, Vec<DVec4>, Vec<DVec4>) {
    let mut q = vec![rng.vec4(1.0).normalize()];
    let mut u = Vec::new();
    let mut dir = rng.vec4(1.0);
    for i in 0..n {
        dir = (dir + rng.vec4(0.6)).normalize();
        let t = dir - q[i] * dir.dot(q[i]);
        u.push(t * rng.range(0.3, 0.8));
        if i + 1 < n {
            q.push((q[i] + t * 0.35 + rng.vec4(0.12)).normalize());
        }
    }
    let u2 = (0..n).map(|_| rng.vec4(1.0)).collect();
    (q, u, u2)
}

#[test]
fn random_beta_inside_the_regions_of_theorem_2_is_always_admissible() {
    let mut rng = Rng::new(42);
    let (mut tried, mut solved) = (0, 0);
    for _ in 0..4000 {
        if tried == 400 {
            break;
        }
        let (q, u, u2) = random_keyframes(&mut rng, 2);
        let Ok(frame) = Frame::<f64>::new([q[0], q[1], u[0], u[1]].map(|v| v.to_array())) else { continue };
        let alpha = [frame.coords(&u2[0].to_array()).0, frame.coords(&u2[1].to_array()).0];
        if alpha[0][3].abs() < 1e-3 || alpha[1][2].abs() < 1e-3 {
            continue;
        }
        let h = Hats::new(&alpha);
        let (s03, s12) = (alpha[0][3].signum(), alpha[1][2].signum());
        // beta_1: (26) a1 + a2 b12 < s03 b10, the others free.
        let b12 = rng.range(-50.0, 50.0);
        let b10 = s03 * (h.a1 + h.a2 * b12 + rng.range(0.01, 50.0));
        let beta1 = [b10, rng.range(-20.0, 20.0), b12, rng.range(-20.0, 20.0)];
        // beta_0: (27) s12 b01 < a3 b03 and b03 < a4.
        let b03 = h.a4 - rng.range(0.01, 50.0);
        let b01 = s12 * (h.a3 * b03 - rng.range(0.01, 50.0));
        let beta0 = [rng.range(-20.0, 20.0), b01, rng.range(-20.0, 20.0), b03];
        let m = |b: [f64; 4]| q[0] * b[0] + q[1] * b[1] + u[0] * b[2] + u[1] * b[3];
        let data = SegmentData { q: [q[0], q[1]], u: [u[0], u[1]], u2: [u2[0], u2[1]], u3: [m(beta0), m(beta1)] };
        let a = solve_segment(&data).expect("(6) and (28) hold");
        if a.candidates.is_empty() {
            std::fs::write(
                "/tmp/failcase.json",
                serde_json::to_string(&[data.q, data.u, data.u2, data.u3].map(|x| x.map(|v| v.to_array()))).unwrap(),
            )
            .unwrap();
        }
        let th = TheoremChecks::new(&a.alpha, &a.beta, !a.candidates.is_empty());
        assert!(th.inequality_26 && th.inequality_27, "constructed inside: {th:?}");
        tried += 1;
        // Theorem 2: an admissible root exists. (The solver withholds a candidate whose control
        // points, rounded to f64, miss (3) by more than 1e-9: extreme reparameterisations.)
        assert!(
            !a.candidates.is_empty() || !a.unreliable.is_empty(),
            "Theorem 2 holds but no admissible root: roots {:?}, V {:?}",
            a.roots,
            a.root_v
        );
        solved += usize::from(!a.candidates.is_empty());
    }
    println!(
        "{tried} random segments with beta inside the regions: all have an admissible root; {solved} with a candidate offered, {} withheld as extreme",
        tried - solved
    );
    assert_eq!(tried, 400);
    assert!(solved * 10 >= tried * 9, "too many withheld: {solved} of {tried}");
}

#[test]
fn algorithm1_makes_theorem_2_hold_on_every_segment_and_the_listed_order_can_fail() {
    let mut rng = Rng::new(7);
    let opts = Algorithm1Options::with_gamma(5.0);
    let (mut runs, mut modified, mut listed_broken, mut attempts) = (0, 0, 0, 0);
    while runs < 200 {
        attempts += 1;
        assert!(attempts < 5000, "too few usable random data: {runs} runs");
        let (q, u, u2) = random_keyframes(&mut rng, 6);
        let ours = match algorithm1_ordered(&q, &u, &u2, None, None, &opts, StepOrder::ModifyFirst) {
            Ok(r) => r,
            Err(_) => continue, // (6) or (28) fails on these random data
        };
        runs += 1;
        modified += usize::from(!ours.modifications.is_empty());
        for l in 1..q.len() {
            let d = SegmentData {
                q: [q[l - 1], q[l]],
                u: [u[l - 1], u[l]],
                u2: [ours.u2[l - 1], ours.u2[l]],
                u3: [ours.u3[l - 1], ours.u3[l]],
            };
            let a = solve_segment(&d).unwrap();
            let th = TheoremChecks::new(&a.alpha, &a.beta, !a.candidates.is_empty() || !a.unreliable.is_empty());
            assert!(th.theorem_2, "run {runs}, segment {l}: {th:?}");
            assert!(th.theorem_1, "run {runs}, segment {l}: Theorem 2 holds, so Theorem 1 must");
        }
        // The paper's listing picks U_0^[3] before U_1^[2] is modified.
        let listed = algorithm1_ordered(&q, &u, &u2, None, None, &opts, StepOrder::AsListed).unwrap();
        let d = SegmentData {
            q: [q[0], q[1]],
            u: [u[0], u[1]],
            u2: [listed.u2[0], listed.u2[1]],
            u3: [listed.u3[0], listed.u3[1]],
        };
        let a = solve_segment(&d).unwrap();
        if !TheoremChecks::new(&a.alpha, &a.beta, true).inequality_27 {
            listed_broken += 1;
        }
    }
    println!(
        "{runs} runs, {modified} with a modification of U^[2]; the listed order broke (27) on segment 1 in {listed_broken}"
    );
    assert!(modified > 20);
    assert!(listed_broken > 0, "no case found where the listed order matters");
}

/// `KnotRegion::u3_for` inverts `KnotRegion::current`: at every knot of the examples, the `U^[3]`
/// made from a point of the plane has that point as its coordinates, and the data's own point
/// gives back the data's `U^[3]`.
#[test]
fn u3_for_inverts_the_plane_coordinates_at_every_knot() {
    for k in 1..=4 {
        let m = verify_common::example_motion(k);
        let d = m.data();
        let regions = g3motion_solver::solution::knot_regions(&m);
        assert_eq!(regions.len(), d.len(), "example {k}");
        for r in &regions {
            let i = r.knot;
            let same = r.u3_for(r.current, &d.q, &d.u, d.u3[i]).expect("frame");
            assert!((same - d.u3[i]).length() <= 1e-12 * (1.0 + d.u3[i].length()), "example {k}, knot {i}");
            let p = [r.current[0] + 3.5, r.current[1] - 7.25];
            let moved = r.u3_for(p, &d.q, &d.u, d.u3[i]).expect("frame");
            let mut d2 = g3motion_solver::prepare::Prepared::clone(d);
            d2.u3[i] = moved;
            let m2 = g3motion_solver::Motion::from_parts(
                d2.clone(),
                g3motion_solver::spline::SphericalSpline::solve(&d2, |_| Default::default()),
            );
            let r2 = g3motion_solver::solution::knot_regions(&m2).into_iter().find(|x| x.knot == i).expect("region");
            let err = (r2.current[0] - p[0]).hypot(r2.current[1] - p[1]);
            assert!(err <= 1e-9 * (1.0 + p[0].hypot(p[1])), "example {k}, knot {i}: {:?} vs {p:?}", r2.current);
        }
    }
}
