//! Every candidate the solver offers satisfies the defining conditions (3) (with (5) and
//! `phi_{j,1} > 0`), checked from its control points alone by `verify_common::verify_candidate`:
//! the paper's examples, random segments, and dense samples of curve (38).

mod verify_common;

use g3motion_solver::{RootChoice, SegmentAnalysis, SegmentData, solve_segment};
use verify_common::{
    Rng, Verification, dense_curve38, example_motion, quartic_length, random_segment, rel_diff, verify_candidate,
};

/// Tallies of a run of verifications.
#[derive(Default)]
struct Tally {
    segments: usize,
    solved: usize,
    candidates: usize,
    failures: Vec<String>,
    max_residual: f64,
    max_param_error: f64,
    unreliable: usize,
}

impl Tally {
    fn add(&mut self, label: &str, data: &SegmentData) {
        self.segments += 1;
        let Ok(analysis) = solve_segment(data) else { return };
        self.unreliable += analysis.unreliable.len();
        if analysis.candidates.is_empty() {
            return;
        }
        self.solved += 1;
        for (k, cand) in analysis.candidates.iter().enumerate() {
            self.candidates += 1;
            let v: Verification = verify_candidate(data, cand);
            if let Err(why) = v.check(cand) {
                self.failures.push(format!("{label} candidate {k} (u = {:e}): {why}\n  data: {data:?}", cand.u));
            } else {
                self.max_residual = self.max_residual.max(v.max_residual());
                self.max_param_error = self.max_param_error.max(v.param_error);
            }
        }
    }

    fn report(&self, name: &str) {
        println!(
            "{name:<28} segments {:>5}  with candidates {:>5}  candidates verified {:>5}  failed {:>3}  \
             verified: max rel. residual of (3) {:.2e}, max rel. |phi,lambda - reported| {:.2e}  (withheld as unreliable: {})",
            self.segments,
            self.solved,
            self.candidates - self.failures.len(),
            self.failures.len(),
            self.max_residual,
            self.max_param_error,
            self.unreliable
        );
        for f in self.failures.iter().take(5) {
            println!("  FAIL {f}");
        }
        assert!(self.failures.is_empty(), "{name}: {} candidates violate (3)", self.failures.len());
    }
}

#[test]
fn examples_1_to_4_satisfy_conditions_3() {
    let mut total = Tally::default();
    for k in 1..=4 {
        let m = example_motion(k);
        let mut t = Tally::default();
        for seg in &m.spherical().segments {
            let data = m.data().segment_data(seg.segment);
            t.add(&format!("example {k} segment {}", seg.segment), &data);
            // The solver's own analysis inside the motion is the same as a fresh solve.
            if let (Ok(a), Ok(b)) = (&seg.analysis, solve_segment(&data)) {
                assert_eq!(a.candidates, b.candidates, "example {k} segment {}", seg.segment);
            }
        }
        t.report(&format!("example {k}"));
        total.segments += t.segments;
        total.solved += t.solved;
        total.candidates += t.candidates;
    }
    println!("examples: {} segments, {} candidates verified", total.segments, total.candidates);
    assert!(total.candidates >= 20, "too few candidates verified: {}", total.candidates);
}

#[test]
fn random_segments_satisfy_conditions_3() {
    let mut rng = Rng::new(0x9e37_79b9_7f4a_7c15);
    let mut t = Tally::default();
    for i in 0..3000 {
        let data = random_segment(&mut rng);
        t.add(&format!("random segment {i}"), &data);
    }
    t.report("random segments");
    assert!(t.solved >= 300, "too few random segments with candidates: {}", t.solved);
}

#[test]
fn dense_curve38_satisfies_conditions_3() {
    let mut total = 0;
    for h in [1.0 / 16.0, 1.0 / 32.0] {
        let mut t = Tally::default();
        for (l, data) in dense_curve38(h, 5.0).iter().enumerate() {
            t.add(&format!("curve (38), h = {h}, segment {}", l + 1), data);
        }
        t.report(&format!("curve (38), h = 1/{}", (1.0 / h) as usize));
        // Whether a dense segment has admissible roots at all is decided in extended precision
        // (`extended_precision.rs`); here every candidate offered must satisfy (3).
        assert!(t.solved * 2 > t.segments, "most dense segments of curve (38) have candidates");
        total += t.candidates;
    }
    println!("dense curve (38): {total} candidates verified");
}

/// The arc length of every candidate (the paper's criterion for choosing among them) against an
/// independent composite Gauss–Legendre quadrature (5 points on 128 panels, checked against 256
/// panels), and `RootChoice::MinimalLength` against the argmin of those lengths. Examples 1–4
/// and 12000 random segments.
#[test]
fn candidate_lengths_and_minimal_length_choice() {
    let mut rng = Rng::new(0x9e37_79b9_7f4a_7c15);
    let mut analyses: Vec<(String, SegmentAnalysis)> = Vec::new();
    for k in 1..=4 {
        let m = example_motion(k);
        for seg in &m.spherical().segments {
            if let Ok(a) = &seg.analysis {
                analyses.push((format!("example {k} segment {}", seg.segment), a.clone()));
            }
        }
    }
    let mut data_of = Vec::new();
    for i in 0..12000 {
        let d = random_segment(&mut rng);
        if let Ok(a) = solve_segment(&d)
            && !a.candidates.is_empty()
        {
            analyses.push((format!("random segment {i}"), a));
            data_of.push(d);
        }
    }
    let (mut lengths, mut multi, mut unconverged) = (0, 0, 0);
    let mut max_err = 0.0f64;
    let mut bad_length = Vec::new();
    let mut bad_choice = Vec::new();
    for (label, a) in &analyses {
        let mut acc = Vec::new();
        for c in &a.candidates {
            let (l1, l2) = (quartic_length(&c.control_points, 128), quartic_length(&c.control_points, 256));
            let converged = rel_diff(l1, l2) <= 1e-11;
            if !converged {
                // Composite Gauss–Legendre converges slowly where the speed nearly vanishes; the
                // reference is then not accurate enough to judge the solver's adaptive rule.
                unconverged += 1;
            }
            lengths += 1;
            let e = rel_diff(c.length(), l2);
            if converged {
                max_err = max_err.max(e);
            }
            if converged && e > 1e-8 {
                bad_length.push(format!("{label}, u = {:e}: length {} vs {l2} (rel. error {e:.1e})", c.u, c.length()));
            }
            acc.push(l2);
        }
        if acc.len() < 2 {
            continue;
        }
        multi += 1;
        let chosen = a.choose(RootChoice::MinimalLength).unwrap();
        let best = (0..acc.len()).min_by(|&x, &y| acc[x].total_cmp(&acc[y])).unwrap();
        // Only a decisive difference counts.
        if chosen != best && rel_diff(acc[chosen], acc[best]) > 1e-9 {
            bad_choice.push(format!(
                "{label}: chose candidate {chosen} (u = {:e}), reported lengths {:?}, accurate lengths {acc:?}",
                a.candidates[chosen].u,
                a.candidates.iter().map(|c| c.length()).collect::<Vec<_>>()
            ));
        }
    }
    println!(
        "lengths compared {lengths} (quadrature not converged to 1e-11: {unconverged}); max rel. error of the \
         reported length (converged references) {max_err:.2e}; lengths off by > 1e-8: {}; segments with several candidates {multi}, \
         wrong minimal-length choice: {}",
        bad_length.len(),
        bad_choice.len()
    );
    for f in bad_length.iter().take(5) {
        println!("  LENGTH {f}");
    }
    for f in &bad_choice {
        println!("  CHOICE {f}");
    }
    assert!(bad_choice.is_empty(), "{} segments: MinimalLength picks a longer candidate", bad_choice.len());
    assert!(bad_length.is_empty(), "{} candidates: reported length off by more than 1e-8", bad_length.len());
}
