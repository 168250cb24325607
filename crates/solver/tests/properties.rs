//! Property tests on random and near-degenerate data: the solver never panics, an `Ok` result is
//! verified from its control points alone, and failures are typed errors naming the condition.

mod verify_common;

use g3motion_solver::{Motion, Project, SegmentData, SegmentFailure, solve_segment};
use glam::DVec4;
use proptest::prelude::*;
use verify_common::verify_candidate;

fn quat() -> impl Strategy<Value = DVec4> {
    prop::array::uniform4(-1.0f64..1.0).prop_map(DVec4::from_array)
}

/// A segment: random data, or one of several near-degenerate kinds.
fn segment() -> impl Strategy<Value = SegmentData> {
    (quat(), quat(), quat(), quat(), quat(), quat(), quat(), quat(), 0u8..8, -12i32..0).prop_map(
        |(q0, q1, u0, u1, a0, a1, b0, b1, kind, e)| {
            let eps = 10f64.powi(e);
            let q0 = if q0.length() < 1e-3 { DVec4::X } else { q0.normalize() };
            let mut q1 = if q1.length() < 1e-3 { DVec4::Y } else { q1.normalize() };
            if q0.dot(q1) < 0.0 {
                q1 = -q1;
            }
            let (mut u0, mut u1, mut a0, mut a1) = (u0, u1, a0, a1);
            match kind {
                // Q_1 nearly Q_0.
                1 => q1 = (q0 + q1 * eps).normalize(),
                // U_1 nearly in span(Q_0, Q_1, U_0): (6) nearly fails.
                2 => u1 = q0 * 0.3 + q1 * -0.2 + u0 * 0.7 + u1 * eps,
                // U_0^[2] nearly in span(Q_0, Q_1, U_0): alpha_{0,3} nearly 0 (28).
                3 => a0 = q0 * 0.5 + q1 + u0 * 2.0 + a0 * eps,
                // U_1^[2] nearly in span(Q_0, Q_1, U_1): alpha_{1,2} nearly 0 (28).
                4 => a1 = q0 - q1 * 0.5 + u1 * 3.0 + a1 * eps,
                // Large and small magnitudes: velocities four orders of magnitude apart. (At six,
                // extreme candidates — reparameterisations with phi of 40 against 0.007 — appear
                // whose f64 control points carry the third derivative at the slow end only to
                // about 1e-9, the verification's own tolerance; see docs/numerics.md.)
                5 => {
                    u0 *= 1e2;
                    u1 *= 1e-2;
                }
                // Exactly dependent velocities.
                6 => u1 = u0 * 2.0,
                _ => {}
            }
            if kind == 7 {
                a0 = a1;
            }
            SegmentData { q: [q0, q1], u: [u0, u1], u2: [a0, a1], u3: [b0, b1] }
        },
    )
}

proptest! {
    // A fixed seed: CI runs the same 2,000 cases every time (set PROPTEST_RNG_SEED to explore).
    #![proptest_config(ProptestConfig {
        cases: 2000,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x6733_6d6f),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn ok_means_verified_and_errors_are_typed(d in segment()) {
        match solve_segment(&d) {
            Ok(a) => {
                for c in &a.candidates {
                    let v = verify_candidate(&d, c);
                    prop_assert!(v.check(c).is_ok(), "{:?}: {:?}", d, v.check(c));
                }
                prop_assert_eq!(a.roots.len(), a.root_v.len());
                // No candidate means the failure names (21), (19)/(20) or the withheld root.
                if a.candidates.is_empty() {
                    let e = a.choose(Default::default()).unwrap_err();
                    let typed = matches!(e, SegmentFailure::NoRealRoot { .. } | SegmentFailure::NoAdmissibleRoot { .. } | SegmentFailure::Unreliable { .. });
                    prop_assert!(typed, "{:?}", e);
                    prop_assert!(e.to_string().contains("(21)"));
                }
            }
            Err(e) => {
                let text = e.to_string();
                prop_assert!(text.contains("(6)") || text.contains("(28)") || text.contains("(20)"), "{}", text);
            }
        }
    }

    #[test]
    fn projects_never_panic(kf in prop::collection::vec((quat(), prop::array::uniform3(-10.0f64..10.0), 0u8..4), 0..7)) {
        let mut p = Project::default();
        for (i, (q, c, kind)) in kf.iter().enumerate() {
            let mut k = g3motion_solver::Keyframe::pose(q.to_array(), *c);
            match kind {
                1 => k.q = [f64::NAN, 0.0, 0.0, 1.0],
                2 if i > 0 => k.q = p.keyframes[i - 1].q,
                _ => {}
            }
            p.keyframes.push(k);
        }
        match Motion::new(&p) {
            Ok(m) => {
                // Every pose is finite, failing segments included (their fallback).
                for i in 0..=20 {
                    let pose = m.pose(m.segment_count() as f64 * i as f64 / 20.0);
                    prop_assert!(pose.rotation.is_finite() && pose.translation.is_finite(), "{:?}", pose);
                }
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
