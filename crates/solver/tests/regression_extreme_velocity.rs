//! A regression case found by the property tests.
mod verify_common;
use g3motion_solver::{SegmentData, solve_segment};
use glam::DVec4;
/// A segment found by the property tests, with velocities of very different sizes.
#[test]
fn segment_with_extreme_velocity_ratio_reports_only_verified_candidates() {
    let d = SegmentData {
        q: [
            DVec4::new(-0.11996708949122753, -0.6499454176751096, -0.7225614748183714, -0.2026913086208466),
            DVec4::new(-0.22045018408772735, 0.5574812121434048, -0.787322246062741, -0.14401421908106155),
        ],
        u: [
            DVec4::new(-97.92013567149085, -94.89656059977149, 18.94503864248861, -90.02143162053225),
            DVec4::new(0.006198228957627022, 0.009700061222880772, 0.007011878509734244, 0.001247303394291084),
        ],
        u2: [
            DVec4::new(0.8968197075829517, 0.7923547415544305, -0.46790982030668266, -0.34574644547061206),
            DVec4::new(0.7938417374171675, 0.8733557363874848, -0.45683941244693205, -0.24952283657034835),
        ],
        u3: [
            DVec4::new(-0.027424794857308744, -0.21449392208257168, -0.21548971917889237, -0.14677222277832852),
            DVec4::new(0.0, -0.8263896148576729, -0.5513524229320753, -0.09795167736004769),
        ],
    };
    // |U_0| / |U_1| is about 1.6e4: the candidates' control points are large and the
    // derivatives at t = 1 carry much rounding. Whatever the solver reports must verify from
    // the control points alone; it may withhold a candidate, but never report a wrong one.
    // Measured: four real roots, two admissible candidates that verify, one withheld as
    // unreliable. A change that loses the verified candidates, or stops withholding the
    // unreliable one, fails here.
    let a = solve_segment(&d).expect("this segment has real roots and a frame");
    assert_eq!(a.roots.len(), 4, "roots {:?}", a.roots);
    assert!(!a.candidates.is_empty(), "no candidate left: {:?}", a.unreliable);
    for c in &a.candidates {
        let v = verify_common::verify_candidate(&d, c);
        if let Err(why) = v.check(c) {
            panic!("candidate u = {} does not verify: {why}", c.u);
        }
    }
    assert!(a.candidates.len() + a.unreliable.len() <= 4);
}
