//! The whole motion: (4) on every solved segment, point trajectories as exact rational Bézier
//! curves, G^3 at the knots, motions from poses alone, time, and typed errors for bad poses.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

mod verify_common;

use g3motion_solver::bezier;
use g3motion_solver::quat::rotation_matrix;
use g3motion_solver::trajectory::CurveGeometry;
use g3motion_solver::{InputError, Keyframe, Motion, Project};
use glam::{DQuat, DVec3, DVec4};
use verify_common::Rng;

fn example(name: &str) -> Project {
    let path = format!("{}/../../assets/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    Project::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A random smooth motion sampled at `n` increasing times: poses only.
fn random_pose_project(rng: &mut Rng, n: usize) -> Project {
    random_motion(rng, n).0
}

/// The same, with the exact motion (orientation, centre) as a function of time.
#[allow(clippy::type_complexity)]
fn random_motion(rng: &mut Rng, n: usize) -> (Project, Box<dyn Fn(f64) -> (DVec4, DVec3)>) {
    let a: Vec<DVec4> = (0..3)
        .map(|_| DVec4::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)))
        .collect();
    let w = [rng.range(0.2, 0.6), rng.range(0.2, 0.6), rng.range(0.3, 1.2)];
    let b: Vec<DVec3> =
        (0..3).map(|_| DVec3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-2.0, 2.0))).collect();
    let (a2, w2, b2) = (a.clone(), w, b.clone());
    let q_at = move |t: f64| {
        (DVec4::new(1.5, 0.0, 0.0, 0.0) + a2[0] * (w2[0] * t).sin() + a2[1] * (w2[1] * t).cos() * 0.5 + a2[2] * t * 0.2)
            .normalize()
    };
    let c_at = move |t: f64| b2[0] * t + b2[1] * (w2[2] * t).sin() + b2[2] * (0.1 * t * t);
    let mut t = 0.0;
    let keyframes = (0..n)
        .map(|_| {
            let k = Keyframe { time: Some(t), ..Keyframe::pose(q_at(t).to_array(), c_at(t).to_array()) };
            t += rng.range(0.5, 1.5);
            k
        })
        .collect();
    let project = Project { gamma: rng.range(1.0, 50.0), keyframes, ..Project::default() };
    (project, Box::new(move |t| (q_at(t), c_at(t))))
}

/// The derivatives 0..=3 of a polynomial.
fn derivs<P: bezier::Point, const N: usize>(a: &bezier::TwoSidedPower<P, N>, t: f64) -> [P; 4] {
    [0, 1, 2, 3].map(|k| a.derivative(k, t))
}

/// (4) as conditions on the centre itself: with c = w / r and the reparameterisation phi of the
/// rotational solve, c(j) = C, c' = phi_1 f, c'' = phi_2 f + phi_1^2 f2,
/// c''' = phi_3 f + 3 phi_1 phi_2 f2 + phi_1^3 f3 (the chain rule for c = C~ o sigma).
fn check_centre_conditions(m: &Motion) -> (usize, f64) {
    let d = m.data();
    let mut worst: f64 = 0.0;
    let mut count = 0;
    for (seg, ms) in m.spherical().segments.iter().zip(m.segments()) {
        let (Some(cand), Some(w)) = (seg.candidate(), ms.w_bezier) else { continue };
        let qa = bezier::TwoSidedPower::from_bezier(&cand.control_points);
        let wa = bezier::TwoSidedPower::from_bezier(&w);
        for j in 0..2 {
            let t = j as f64;
            let i = seg.segment - 1 + j;
            let q = derivs(&qa, t);
            let wd = derivs(&wa, t);
            let r = [
                q[0].dot(q[0]),
                2.0 * q[0].dot(q[1]),
                2.0 * (q[1].dot(q[1]) + q[0].dot(q[2])),
                2.0 * (3.0 * q[1].dot(q[2]) + q[0].dot(q[3])),
            ];
            // Quotient rule for c = w / r.
            let c0 = wd[0] / r[0];
            let c1 = (wd[1] - c0 * r[1]) / r[0];
            let c2 = (wd[2] - c1 * (2.0 * r[1]) - c0 * r[2]) / r[0];
            let c3 = (wd[3] - c2 * (3.0 * r[1]) - c1 * (3.0 * r[2]) - c0 * r[3]) / r[0];
            let [p1, p2, p3] = cand.phi[j];
            let want = [
                d.c[i],
                d.f[i] * p1,
                d.f[i] * p2 + d.f2[i] * (p1 * p1),
                d.f[i] * p3 + d.f2[i] * (3.0 * p1 * p2) + d.f3[i] * (p1 * p1 * p1),
            ];
            for (k, (got, want)) in [c0, c1, c2, c3].iter().zip(want).enumerate() {
                let scale = want.length().max(d.c[i].length()).max(1.0);
                let e = (*got - want).length() / scale;
                if e > 1e-9 && std::env::var("G3DEBUG").is_ok() {
                    println!("  seg {} end {j} order {k}: got {got} want {want} rel {e:e}", seg.segment);
                }
                worst = worst.max(e);
            }
            count += 1;
        }
    }
    (count, worst)
}

#[test]
fn condition_4_holds_on_every_solved_segment() {
    let mut rng = Rng::new(7);
    let mut total = 0;
    let mut worst: f64 = 0.0;
    for k in 0..40 {
        let p = random_pose_project(&mut rng, 4 + k % 5);
        let m = Motion::new(&p).unwrap();
        let (n, w) = check_centre_conditions(&m);
        total += n;
        worst = worst.max(w);
    }
    for name in ["example1.json", "example2.json", "example3.json", "example4.json"] {
        let (n, w) = check_centre_conditions(&Motion::new(&example(name)).unwrap());
        total += n;
        worst = worst.max(w);
    }
    println!("(4) checked at {total} segment ends; worst relative residual {worst:.3e}");
    assert!(total > 200);
    assert!(worst < 1e-8, "worst {worst:e}");
}

#[test]
fn trajectories_are_the_rational_bezier_curves_and_g3_at_knots() {
    let mut rng = Rng::new(11);
    let mut worst_fit: f64 = 0.0;
    let mut worst = [0.0f64; 4];
    for k in 0..12 {
        let mut p = random_pose_project(&mut rng, 6);
        // A cuboid corner and an off-centre point.
        p.body_points = vec![[0.5, 0.25, 0.125], [-0.3, 0.7, 0.2]];
        let m = Motion::new(&p).unwrap();
        assert!(m.all_admissible(), "random smooth motion {k} not admissible");
        for &ph in &p.body_points {
            let ph = DVec3::from_array(ph);
            let curves: Vec<_> = m.segments().iter().map(|s| s.trajectory(ph).unwrap()).collect();
            // Equal to c + R p_hat to rounding.
            for (l, curve) in curves.iter().enumerate() {
                for i in 0..=10 {
                    let t = i as f64 / 10.0;
                    let pose = m.pose(l as f64 + t);
                    let direct = pose.translation + pose.rotation * ph;
                    let q = m.segments()[l].q_bezier;
                    let chi = rotation_matrix(bezier::eval(&q, t));
                    let c = pose.translation;
                    let via_chi = c + chi * ph;
                    let got = curve.eval(t);
                    worst_fit = worst_fit.max((got - direct).length()).max((got - via_chi).length());
                }
            }
            // G^3 at interior knots.
            for l in 1..curves.len() {
                let left = CurveGeometry::new(&curves[l - 1].derivatives(1.0));
                let right = CurveGeometry::new(&curves[l].derivatives(0.0));
                let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs()).max(1e-3);
                let e = [
                    (left.tangent - right.tangent).length(),
                    rel(left.curvature, right.curvature),
                    rel(left.torsion, right.torsion),
                    rel(left.dkappa_ds, right.dkappa_ds),
                ];
                if k == 0 {
                    println!(
                        "knot {l} p^ {ph}: T {:.6?}|{:.6?}  kappa {:.9}|{:.9}  tau {:.9}|{:.9}  dkappa/ds {:.9}|{:.9}",
                        left.tangent,
                        right.tangent,
                        left.curvature,
                        right.curvature,
                        left.torsion,
                        right.torsion,
                        left.dkappa_ds,
                        right.dkappa_ds
                    );
                }
                for i in 0..4 {
                    worst[i] = worst[i].max(e[i]);
                }
            }
        }
    }
    println!(
        "trajectory vs c + R p^: {worst_fit:.3e}; G^3 worst: tangent {:.2e}, curvature {:.2e}, torsion {:.2e}, dkappa/ds {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(worst_fit < 1e-10);
    assert!(worst[0] < 1e-8 && worst[1] < 1e-7 && worst[2] < 1e-6 && worst[3] < 1e-6, "{worst:?}");
}

#[test]
fn c0_jump_would_be_detected() {
    // The G^3 check above must be able to fail: a torsion computed on a perturbed curve differs.
    let mut rng = Rng::new(3);
    let m = Motion::new(&random_pose_project(&mut rng, 5)).unwrap();
    let ph = DVec3::new(0.5, 0.25, 0.125);
    let a = m.segments()[0].trajectory(ph).unwrap();
    let mut b = m.segments()[1].trajectory(ph).unwrap();
    b.numerators[3] += DVec3::splat(1e-3);
    let left = CurveGeometry::new(&a.derivatives(1.0));
    let right = CurveGeometry::new(&b.derivatives(0.0));
    assert!((left.torsion - right.torsion).abs() > 1e-6);
}

#[test]
fn motions_from_poses_alone_are_admissible() {
    let mut rng = Rng::new(2024);
    let mut segs = 0;
    for k in 0..60 {
        let p = random_pose_project(&mut rng, 4 + k % 10);
        let m = Motion::new(&p).unwrap();
        for s in &m.spherical().segments {
            assert!(s.candidate().is_some(), "project {k}, segment {}: {:?}", s.segment, s.status().err());
        }
        segs += m.segment_count();
    }
    println!("{segs} segments from poses alone, all admissible");
}

#[test]
fn bad_poses_give_typed_errors() {
    let ok = |q: [f64; 4]| Keyframe::pose(q, [0.0; 3]);
    let mut p = Project { keyframes: vec![ok([1.0, 0.0, 0.0, 0.0])], ..Project::default() };
    assert_eq!(Motion::new(&p).unwrap_err(), InputError::TooFewKeyframes { count: 1 });
    p.keyframes.push(ok([f64::NAN, 0.0, 0.0, 1.0]));
    assert_eq!(Motion::new(&p).unwrap_err(), InputError::NonFinite { keyframe: 1, field: "q" });
    p.keyframes[1] = ok([0.0, 0.0, 0.0, 0.0]);
    assert_eq!(Motion::new(&p).unwrap_err(), InputError::ZeroQuaternion { keyframe: 1 });
    // Equal orientations are a rest, not an error.
    p.keyframes[1] = ok([-2.0, 0.0, 0.0, 0.0]);
    assert!(Motion::new(&p).unwrap().all_admissible());
    p.keyframes[1] = ok([0.0, 1.0, 0.0, 0.0]);
    p.keyframes[1].c = [0.0, f64::INFINITY, 0.0];
    assert_eq!(Motion::new(&p).unwrap_err(), InputError::NonFinite { keyframe: 1, field: "c" });
    p.keyframes[1].c = [0.0; 3];
    p.keyframes[0].time = Some(1.0);
    assert_eq!(Motion::new(&p).unwrap_err(), InputError::MissingTime { keyframe: 1 });
    p.keyframes[1].time = Some(0.5);
    assert_eq!(Motion::new(&p).unwrap_err(), InputError::TimeNotIncreasing { keyframe: 1, time: 0.5 });
    p.keyframes[1].time = Some(2.0);
    assert!(Motion::new(&p).is_ok());
}

#[test]
fn time_maps_keyframe_times_to_knots_and_is_monotone() {
    let mut rng = Rng::new(5);
    for _ in 0..10 {
        let p = random_pose_project(&mut rng, 7);
        let m = Motion::new(&p).unwrap();
        for (i, k) in p.keyframes.iter().enumerate() {
            // Keyframe i's knot (after any inner knots, `g3motion_solver::inner_knots`).
            let s = m.param_at_time(k.time.unwrap());
            let knot = m.data().keyframe_knot[i] as f64;
            assert!((s - knot).abs() < 1e-9, "keyframe {i}: {s} (knot {knot})");
            let pose = m.pose_at_time(k.time.unwrap());
            let q = DQuat::from_xyzw(k.q[1], k.q[2], k.q[3], k.q[0]).normalize();
            assert!(pose.rotation.dot(q).abs() > 1.0 - 1e-12);
        }
        let (t0, t1) = m.time_range();
        let mut last = -1.0;
        for i in 0..=500 {
            let t = t0 + (t1 - t0) * i as f64 / 500.0;
            let s = m.param_at_time(t);
            assert!(s >= last - 1e-12);
            assert!((m.time_at_param(s) - t).abs() < 1e-9);
            last = s;
        }
    }
}

#[test]
fn three_keyframes_from_poses_alone_solve() {
    // Relative to one of the keyframes, log-map data of three orientations stay in their span
    // and (6) fails; the spline estimator's reference is charted at each segment's midpoint, so
    // its data leave that 3-space and every segment is the spline's own.
    let mut rng = Rng::new(99);
    for k in 0..20 {
        let (p, truth) = random_motion(&mut rng, 3);
        let m = Motion::new(&p).unwrap();
        assert!(
            m.all_admissible(),
            "motion {k}: {:?}",
            m.spherical().segments.iter().map(|s| s.status().err()).collect::<Vec<_>>()
        );
        let low = m.segments().iter().filter_map(|s| s.norm_minimum()).map(|(_, v)| v).fold(f64::INFINITY, f64::min);
        assert!(low >= 0.25, "motion {k}: |q|^2 dips to {low}");
        // Three keyframes of a smooth motion over a few seconds: the error is the
        // interpolant's, not a failure's.
        let e = max_angle_error(&m, &*truth, 200);
        assert!(e < 0.5, "motion {k}: {e} rad from the truth");
    }
}

/// The largest rotation angle between the motion and the truth over `samples` times.
fn max_angle_error(m: &Motion, truth: &dyn Fn(f64) -> (DVec4, DVec3), samples: usize) -> f64 {
    let (t0, t1) = m.time_range();
    (0..=samples)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / samples as f64;
            let (q, _) = truth(t);
            2.0 * m.pose_at_time(t).rotation.dot(DQuat::from_xyzw(q.y, q.z, q.w, q.x)).abs().min(1.0).acos()
        })
        .fold(0.0, f64::max)
}

#[test]
fn repair_mode_keeps_the_motion_closer_to_the_truth_than_the_bisector_rule() {
    use g3motion_solver::prepare::U3Mode;
    let mut medians = Vec::new();
    for mode in [U3Mode::Bisector, U3Mode::Nearest, U3Mode::Repair] {
        let mut rng = Rng::new(2024);
        let mut errors = Vec::new();
        let mut admissible = 0;
        let mut segments = 0;
        for k in 0..60 {
            let (mut p, truth) = random_motion(&mut rng, 4 + k % 10);
            p.u3_rule = mode;
            let m = Motion::new(&p).unwrap();
            admissible += m.spherical().segments.iter().filter(|s| s.candidate().is_some()).count();
            segments += m.segment_count();
            errors.push(max_angle_error(&m, &truth, 200));
        }
        errors.sort_by(f64::total_cmp);
        let med = errors[errors.len() / 2];
        println!(
            "{mode:?}: {admissible}/{segments} segments admissible; max rotation error per motion: median {med:.3e} rad, 90th percentile {:.3e}",
            errors[errors.len() * 9 / 10]
        );
        medians.push(med);
    }
    assert!(medians[2] < medians[0] / 5.0, "{medians:?}");
}

#[test]
fn batch_by_time_equals_single_poses_in_any_order() {
    let mut rng = Rng::new(77);
    let p = random_pose_project(&mut rng, 9);
    let m = Motion::new(&p).unwrap();
    let (t0, t1) = m.time_range();
    let mut times: Vec<f64> = (0..=300).map(|i| t0 - 0.5 + (t1 - t0 + 1.0) * i as f64 / 300.0).collect();
    for pass in 0..2 {
        let mut out = vec![g3motion_solver::Pose::default(); times.len()];
        m.poses_at_times(&times, &mut out);
        for (t, pose) in times.iter().zip(&out) {
            let single = m.pose_at_time(*t);
            assert!(
                single.rotation.dot(pose.rotation).abs() > 1.0 - 1e-15
                    && (single.translation - pose.translation).length() < 1e-12 * (1.0 + single.translation.length()),
                "pass {pass}, t {t}: {single:?} vs {pose:?} (range {t0} .. {t1})"
            );
        }
        // Then in a scrambled order. (The single call goes through the global parameter, whose
        // rounding moves the pose by an ulp or so of its magnitude.)
        times.sort_by(|a, b| (a * 7.3).sin().total_cmp(&(b * 7.3).sin()));
    }
}

/// The dispatched pose path (SIMD kernel where the CPU has AVX2 and FMA) agrees with the
/// portable scalar evaluation of every segment, single and batched.
#[test]
fn pose_kernel_agrees_with_the_scalar_path() {
    for k in 1..=4 {
        let m = verify_common::example_motion(k);
        let n = m.segment_count();
        let params: Vec<f64> = (0..=64 * n).map(|i| i as f64 / 64.0).collect();
        let mut out = vec![g3motion_solver::Pose::default(); params.len()];
        m.poses(&params, &mut out);
        for (s, batch) in params.iter().zip(&out) {
            let l = ((*s as usize) + 1).min(n);
            let t = s - (l - 1) as f64;
            let scalar = m.segments()[l - 1].pose(t);
            for p in [*batch, m.pose(*s)] {
                let dq = (p.rotation - scalar.rotation).length();
                let dc = (p.translation - scalar.translation).length();
                assert!(
                    dq <= 1e-14 && dc <= 1e-13 * (1.0 + scalar.translation.length()),
                    "example {k}, s = {s}: {p:?} vs {scalar:?}"
                );
            }
        }
    }
}

/// Inverting the time maps of the examples and of a smooth motion: the result is the inverse
/// to rounding, and the Newton iteration from the Hermite first guess is short.
#[test]
fn time_map_inversion_steps() {
    let mut motions: Vec<(String, Motion)> =
        (1..=4).map(|k| (format!("example {k}"), verify_common::example_motion(k))).collect();
    let smooth = g3motion_solver::examples::smooth_motion_project(200, 0.5, 50.0);
    motions.push(("smooth motion, 200 keyframes".into(), Motion::new(&smooth).unwrap()));
    for (name, m) in &motions {
        let (mut total, mut worst, mut count) = (0usize, 0usize, 0usize);
        let mut hist = [0usize; 8];
        for seg in m.segments() {
            let tm = &seg.time_map;
            for i in 1..200 {
                let t = i as f64 / 200.0;
                let (s, _) = tm.eval(t);
                let (back, steps) = tm.invert_counting(s);
                // The FMA build of the same iteration (what AVX2/FMA machines run) lands on the
                // same parameter to rounding.
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("fma") {
                    // SAFETY: FMA checked on the line above.
                    let fused = unsafe { tm.invert_fma(s) };
                    let (s_fused, d) = tm.eval(fused);
                    let span = (tm.bezier[7] - tm.bezier[0]).abs().max(s.abs());
                    assert!(
                        (s_fused - s).abs() <= 16.0 * f64::EPSILON * span
                            || (fused - back).abs() <= 1e-12 * (1.0 + 1.0 / d.abs()),
                        "{name}: invert_fma {fused} vs invert {back}"
                    );
                }
                let (s_back, d) = tm.eval(back);
                assert!(
                    (s_back - s).abs()
                        <= 8.0 * f64::EPSILON * (tm.bezier[7] - tm.bezier[0]).abs().max(s.abs()) + 1e-300
                        || (back - t).abs() <= 1e-12 * (1.0 + 1.0 / d.abs()),
                    "{name}, segment {}: t {t} -> s {s} -> {back}",
                    seg.segment
                );
                total += steps;
                worst = worst.max(steps);
                count += 1;
                hist[steps.min(7)] += 1;
            }
        }
        let mean = total as f64 / count as f64;
        println!("{name}: Newton steps mean {mean:.2}, worst {worst}, histogram (0..=7+) {hist:?}");
        assert!(worst <= 10, "{name}: {worst} steps");
    }
}

/// From poses alone every segment of the smooth motion is solved with the linear
/// reparameterisation, so its time map is affine: it is inverted with no Newton step, and the
/// result is the inverse to rounding (the same check as `time_map_inversion_steps`).
#[test]
fn poses_alone_time_maps_invert_without_iteration() {
    let keyframes = (0..200)
        .map(|i| {
            let s = i as f64 * 0.5;
            let (q, c) = g3motion_solver::examples::smooth_motion_raw(s);
            Keyframe { time: Some(s), ..Keyframe::pose(q[0].to_array(), c[0].to_array()) }
        })
        .collect();
    let m = Motion::new(&Project { keyframes, ..Project::default() }).unwrap();
    assert!(m.all_admissible());
    let mut worst = 0.0f64;
    for seg in m.segments() {
        let tm = &seg.time_map;
        for i in 0..=200 {
            let t = i as f64 / 200.0;
            let (s, _) = tm.eval(t);
            let (back, steps) = tm.invert_counting(s);
            assert_eq!(steps, 0, "segment {}: {steps} Newton steps on an affine map", seg.segment);
            let span = (tm.bezier[7] - tm.bezier[0]).abs();
            worst = worst.max((back - t).abs());
            assert!(
                (back - t).abs() <= 64.0 * f64::EPSILON * (1.0 + s.abs() / span),
                "segment {}: t {t} -> {back}",
                seg.segment
            );
        }
    }
    println!("affine time maps: largest |t - invert(sigma(t))| = {worst:.2e}");
}

/// `MotionSegment::norm_minimum` finds the smallest `|q|^2` of every solved segment of the
/// examples, checked against 20,000 samples of de Casteljau's algorithm per segment.
#[test]
fn norm_minimum_matches_dense_sampling() {
    for k in 1..=4 {
        let m = verify_common::example_motion(k);
        for seg in m.segments() {
            let Some((t, r)) = seg.norm_minimum() else {
                assert!(seg.is_fallback());
                continue;
            };
            let (mut st, mut sr) = (0.0, f64::INFINITY);
            for i in 0..=20_000 {
                let u = i as f64 / 20_000.0;
                let v = bezier::eval(&seg.q_bezier, u).length_squared();
                if v < sr {
                    (st, sr) = (u, v);
                }
            }
            println!("example {k} segment {}: min |q|^2 {r:.6e} at {t:.6} (sampled {sr:.6e} at {st:.6})", seg.segment);
            assert!(r <= sr * (1.0 + 1e-9) + 1e-15, "example {k} segment {}: {r} above the sampled {sr}", seg.segment);
            // The Bernstein coefficients of |q|^2 bound it from below (what the repair mode's
            // pre-check relies on).
            let bound = g3motion_solver::trajectory::norm_squared_bernstein(&seg.q_bezier)
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            assert!(bound <= sr * (1.0 + 1e-12), "example {k} segment {}: bound {bound} above {sr}", seg.segment);
            let at = bezier::eval(&seg.q_bezier, t).length_squared();
            assert!((at - r).abs() <= 1e-12 * (1.0 + r), "the reported value is |q(t)|^2 at the reported t");
        }
    }
}

/// The repair mode treats a near pole like a failure: Example 4's data with `U^[3]` estimated and
/// the default pipeline have one at segment 1 (`|q|^2` about 3e-6) without it; with it no
/// segment dips below `NORM_WARNING` and every segment stays admissible.
#[test]
fn repair_mode_removes_near_poles() {
    let mut p = example("example4.json");
    p.algorithm1 = true;
    p.u3_rule = g3motion_solver::prepare::U3Mode::Repair;
    for k in &mut p.keyframes {
        k.u3 = None;
    }
    // Without the repair, Algorithm 1's nearest rule is applied nowhere: the near pole is there.
    let mut plain = p.clone();
    plain.algorithm1 = false;
    let m0 = Motion::new(&plain).unwrap();
    let r0 = m0.segments()[0].norm_minimum().expect("segment 1 solved").1;
    assert!(r0 < g3motion_solver::solution::NORM_WARNING, "{r0}");
    let m = Motion::new(&p).unwrap();
    assert!(m.all_admissible());
    for seg in m.segments() {
        let (t, r) = seg.norm_minimum().expect("solved");
        println!("segment {}: min |q|^2 {r:.3e} at t = {t:.3}", seg.segment);
        assert!(r >= g3motion_solver::solution::NORM_WARNING, "segment {}: {r}", seg.segment);
    }
}

/// Pinned data are never changed: Example 1's exact data (`u2` and `u3` given at every keyframe)
/// with the default settings (Algorithm 1 on, repair mode). Line 6's modification of `U^[2]` where
/// (37) fails exists to make room for a computed `U^[3]`; here none is computed, so every `U^[2]`
/// and `U^[3]` stays as given, and segment 3 (whose quartic (21) has no real root with these
/// data) is reported failing instead of being repaired behind the user's back.
#[test]
fn pinned_curvature_data_are_never_modified() {
    let mut p = example("example1.json");
    p.algorithm1 = true;
    p.u3_rule = g3motion_solver::prepare::U3Mode::Repair;
    let m = Motion::new(&p).unwrap();
    let d = m.data();
    for i in 0..d.len() {
        assert_eq!(d.u2[i], d.u2_input[i], "keyframe {i}: U^[2] changed");
        assert_eq!(d.u3[i], d.u3_input[i], "keyframe {i}: U^[3] changed");
    }
    assert!(!m.all_admissible(), "segment 3 of Example 1's exact data has no admissible root");
    // With U^[3] not given, Algorithm 1 may act (and modify U^[2] where (37) fails).
    for k in &mut p.keyframes {
        k.u3 = None;
    }
    assert!(Motion::new(&p).unwrap().all_admissible());
}
