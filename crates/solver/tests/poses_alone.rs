//! Motions from poses alone with the default pipeline (the spline estimator): a torque-free rigid
//! body integrated from Euler's equations, random smooth motions of 3 to 50 keyframes at random
//! spacings, and hand-typed keyframes. Each must be admissible on every segment, keep
//! `|q|^2 >= 0.25` (no near pole), and stay close to the truth where there is one.

mod verify_common;

use g3motion_solver::examples::TorqueFreeBody as RigidBody;
use g3motion_solver::{Keyframe, Motion, Project};
use glam::{DQuat, DVec3, DVec4};
use verify_common::Rng;

/// Scalar-first quaternion product.
fn mul(a: DVec4, b: DVec4) -> DVec4 {
    DVec4::new(
        a.x * b.x - a.y * b.y - a.z * b.z - a.w * b.w,
        a.x * b.y + a.y * b.x + a.z * b.w - a.w * b.z,
        a.x * b.z - a.y * b.w + a.z * b.x + a.w * b.y,
        a.x * b.w + a.y * b.z - a.z * b.y + a.w * b.x,
    )
}

/// The rotation angle between `a` and the scalar-first `q`: `2 atan2(|vec r|, |r_0|)` for
/// `r = conj(a) q`, accurate to rounding (`2 acos |<a, q>|` cannot resolve angles below 3e-8).
fn angle(a: DQuat, q: DVec4) -> f64 {
    let r = a.conjugate() * DQuat::from_xyzw(q.y, q.z, q.w, q.x).normalize();
    2.0 * glam::DVec3::new(r.x, r.y, r.z).length().atan2(r.w.abs())
}

fn smallest_norm(m: &Motion) -> f64 {
    m.segments().iter().filter_map(|s| s.norm_minimum()).map(|(_, v)| v).fold(f64::INFINITY, f64::min)
}

/// The largest rotation angle and centre distance of `m` from the rigid body at every one of its
/// samples, at equal times.
fn body_errors(m: &Motion, body: &RigidBody) -> (f64, f64) {
    let (mut rot, mut pos) = (0.0f64, 0.0f64);
    for (i, q) in body.q.iter().enumerate() {
        let t = i as f64 * body.dt;
        let p = m.pose_at_time(t);
        rot = rot.max(angle(p.rotation, *q));
        pos = pos.max((p.translation - RigidBody::centre(t)).length());
    }
    (rot, pos)
}

/// The rigid body at 9, 17, 33, 65 and 129 keyframes: errors at equal times (at every sample the
/// keyframes do not contain) fall with an observed order of at least 4, and the centre error
/// stays below 1e-3 of the path's extent.
#[test]
fn rigid_body_from_poses_converges_at_order_four_or_more() {
    let body = RigidBody::new(256, 1.0 / 64.0);
    let mut rows = Vec::new();
    for stride in [32, 16, 8, 4, 2] {
        let m = Motion::new(&body.project(stride)).unwrap();
        assert!(m.all_admissible(), "stride {stride}");
        assert!(smallest_norm(&m) >= 0.25, "stride {stride}: |q|^2 {}", smallest_norm(&m));
        let (rot, pos) = body_errors(&m, &body);
        println!("{} keyframes: rotation {rot:.3e} rad, centre {pos:.3e}", body.q.len() / stride + 1);
        rows.push((rot, pos));
    }
    let extent = (RigidBody::centre(4.0) - RigidBody::centre(0.0)).length();
    for (k, w) in rows.windows(2).enumerate() {
        let order = (w[0].0 / w[1].0).log2();
        // Until the error reaches the integrator's and rounding's floor.
        assert!(order >= 4.0 || w[1].0 < 1e-9, "halving {k}: observed order {order}");
    }
    for (rot, pos) in &rows {
        assert!(*pos <= 1e-3 * extent, "centre error {pos}");
        assert!(*rot < 0.05);
    }
    // 33 keyframes (h = 0.125): RotationSpline is 2.5e-3 rad from the truth here (scipy 1.17,
    // measured outside the tests); g3motion must be two orders better.
    assert!(rows[2].0 < 2.5e-5, "{}", rows[2].0);
}

/// A random smooth motion: `Q(t) = Q_b exp(v(t))` with `v` a sum of three random sinusoids
/// (amplitudes up to 0.6 rad, frequencies 0.3–1 rad/s), the centre on a random curve; keyframes
/// at random spacings of 0.2–1 s.
fn random_motion(rng: &mut Rng, n: usize) -> Project {
    random_motion_scaled(rng, n, 1.0).0
}

/// [`random_motion`] with the rotation's amplitudes scaled by `scale`, and the exact
/// orientation as a function of time.
fn random_motion_scaled(rng: &mut Rng, n: usize, scale: f64) -> (Project, impl Fn(f64) -> DVec4) {
    let axis = |rng: &mut Rng| DVec3::new(rng.range(-0.6, 0.6), rng.range(-0.6, 0.6), rng.range(-0.6, 0.6)) * scale;
    let a = [axis(rng), axis(rng), axis(rng)];
    let w = [rng.range(0.3, 1.0), rng.range(0.3, 1.0), rng.range(0.3, 1.0)];
    let phase = [rng.range(0.0, 6.3), rng.range(0.0, 6.3), rng.range(0.0, 6.3)];
    let base =
        DVec4::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
    let b: Vec<DVec3> =
        (0..3).map(|_| DVec3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-2.0, 2.0))).collect();
    let q_at = move |t: f64| {
        let v = (0..3).fold(DVec3::ZERO, |acc, k| acc + a[k] * (w[k] * t + phase[k]).sin());
        let (s, c) = v.length().sin_cos();
        let e = if v.length() > 0.0 { v * (s / v.length()) } else { DVec3::ZERO };
        mul(base, DVec4::new(c, e.x, e.y, e.z))
    };
    let c_at = |t: f64| b[0] * t + b[1] * (w[2] * t).sin() + b[2] * (0.1 * t * t);
    let mut t = 0.0;
    let keyframes = (0..n)
        .map(|_| {
            let k = Keyframe { time: Some(t), ..Keyframe::pose(q_at(t).to_array(), c_at(t).to_array()) };
            t += rng.range(0.2, 1.0);
            k
        })
        .collect();
    (Project { keyframes, ..Project::default() }, q_at)
}

/// Turns about a random axis at a random varying speed, wobbling slightly off the axis (by
/// `eps` from 1e-6 to 3e-3 rad, or exactly about it for every fourth): the keyframes lie close to a plane of R^4, so each run takes the
/// near-planar construction or the spline estimator's data, whichever is closer to the reference
/// (`prepare::choose_planar_runs`). Every segment admissible, no near pole, and the motion within
/// 0.05 rad of the motion sampled (keyframes 0.3–1 s apart, speeds up to 2.1 rad/s).
#[test]
fn wobbling_turns_are_admissible_and_close() {
    let mut rng = Rng::new(11);
    let (mut near_planar, mut worst, mut worst_abs): (usize, f64, f64) = (0, 0.0, 0.0);
    for k in 0..100 {
        let n = 4 + (rng.range(0.0, 12.0) as usize).min(11);
        // Every fourth turn exactly about its axis (planar data).
        let eps = if k % 4 == 0 { 0.0 } else { 10f64.powf(rng.range(-6.0, -2.5)) };
        let axis = DVec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
        let side = axis.any_orthonormal_vector();
        let (a, b, c) = (rng.range(0.5, 1.5), rng.range(0.0, 0.3), rng.range(0.5, 2.0));
        let q_at = move |t: f64| {
            let th = a * t + b * (c * t).sin();
            let turn = DVec4::new((0.5 * th).cos(), 0.0, 0.0, 0.0) + {
                let v = axis * (0.5 * th).sin();
                DVec4::new(0.0, v.x, v.y, v.z)
            };
            let w = side * (0.5 * eps * (1.3 * t).sin());
            let wobble = DVec4::new(w.length().cos(), 0.0, 0.0, 0.0)
                + if w.length() > 0.0 {
                    let v = w * (w.length().sin() / w.length());
                    DVec4::new(0.0, v.x, v.y, v.z)
                } else {
                    DVec4::ZERO
                };
            mul(wobble, turn)
        };
        let mut t = 0.0;
        let keyframes = (0..n)
            .map(|_| {
                let kf = Keyframe { time: Some(t), ..Keyframe::pose(q_at(t).to_array(), [t, 0.0, 0.0]) };
                t += rng.range(0.3, 1.0);
                kf
            })
            .collect();
        let m = Motion::new(&Project { keyframes, ..Project::default() }).unwrap();
        let fails: Vec<String> = m
            .spherical()
            .segments
            .iter()
            .filter(|s| s.candidate().is_none())
            .map(|s| format!("{} {:?} phi {:?}", s.segment, s.status().err(), m.data().phi[s.segment - 1]))
            .collect();
        assert!(fails.is_empty(), "turn {k} ({n} keyframes, eps {eps:.1e}): {fails:?}");
        let norm = smallest_norm(&m);
        assert!(norm >= 0.25, "turn {k}: |q|^2 {norm}");
        near_planar += usize::from(m.data().phi.iter().any(Option::is_some));
        let (t0, t1) = m.time_range();
        let mut err = 0.0f64;
        for i in 0..=400 {
            let t = t0 + (t1 - t0) * i as f64 / 400.0;
            err = err.max(angle(m.pose_at_time(t).rotation, q_at(t)));
        }
        if eps > 0.0 {
            worst = worst.max(err / eps);
        }
        worst_abs = worst_abs.max(err);
    }
    println!("largest error {worst_abs:.2e}");
    println!("{near_planar} of 100 wobbling turns took the near-planar construction; largest error / eps {worst:.2}");
    assert!(worst_abs <= 0.05, "largest error {worst_abs:.2e}");
}

/// Small motions (rotations of a few degrees about changing axes, so that the keyframes lie
/// close to a plane of R^4 and many runs take the near-planar construction): every segment
/// admissible, no near pole, and the error against the motion sampled a small fraction of the
/// motion's own size.
#[test]
fn small_random_motions_stay_close_to_the_sampled_motion() {
    let mut rng = Rng::new(7);
    let (mut near_planar, mut total, mut worst_ratio) = (0, 0, 0.0f64);
    for k in 0..200 {
        let n = 3 + (rng.range(0.0, 18.0) as usize).min(17);
        let scale = 10f64.powf(rng.range(-3.0, -1.0));
        let (p, q_at) = random_motion_scaled(&mut rng, n, scale);
        let m = Motion::new(&p).unwrap();
        assert!(m.all_admissible(), "motion {k} ({n} keyframes, scale {scale:.1e})");
        let norm = smallest_norm(&m);
        assert!(norm >= 0.25, "motion {k}: |q|^2 {norm}");
        near_planar += usize::from(m.data().phi.iter().any(Option::is_some));
        total += 1;
        let (t0, t1) = m.time_range();
        let (mut err, mut size) = (0.0f64, 0.0f64);
        let q0 = q_at(t0);
        for i in 0..=400 {
            let t = t0 + (t1 - t0) * i as f64 / 400.0;
            let exact = q_at(t);
            err = err.max(angle(m.pose_at_time(t).rotation, exact));
            size = size.max(2.0 * exact.dot(q0).abs().min(1.0).acos());
        }
        worst_ratio = worst_ratio.max(err / size.max(1e-300));
        assert!(
            err <= 0.05 * size,
            "motion {k} ({n} keyframes, scale {scale:.1e}): error {err:.2e}, motion {size:.2e}"
        );
    }
    println!("{near_planar} of {total} small motions near-planar; largest error / motion size {worst_ratio:.2e}");
}

/// 1,000 random smooth motions (the bar), 3 to 50 keyframes at random spacings, poses only: every segment
/// admissible and no near pole.
#[test]
fn random_motions_from_poses_are_admissible_without_near_poles() {
    let mut rng = Rng::new(31);
    let (mut segments, mut low) = (0, f64::INFINITY);
    for k in 0..1000 {
        let n = 3 + (rng.range(0.0, 48.0) as usize).min(47);
        let p = random_motion(&mut rng, n);
        let m = Motion::new(&p).unwrap();
        for s in &m.spherical().segments {
            assert!(
                s.candidate().is_some(),
                "motion {k} ({n} keyframes), segment {}: {:?}",
                s.segment,
                s.status().err()
            );
        }
        let norm = smallest_norm(&m);
        assert!(norm >= 0.25, "motion {k} ({n} keyframes): |q|^2 dips to {norm}");
        low = low.min(norm);
        segments += m.segment_count();
    }
    println!("{segments} segments, all admissible; smallest |q|^2 {low:.3}");
}

fn euler_xyz(deg: [f64; 3]) -> [f64; 4] {
    let [a, b, c] = deg.map(f64::to_radians);
    let q = DQuat::from_euler(glam::EulerRot::XYZ, a, b, c);
    [q.w, q.x, q.y, q.z]
}

/// Hand-typed keyframes: Euler angles a quarter turn apart, positions on the corners of a unit
/// square, with and without times. No segment fails, no near pole, and the centre stays within
/// the keyframes' bounding box grown by a quarter of its size.
#[test]
fn hand_typed_keyframes_have_no_spike() {
    let turns =
        [[0.0, 0.0, 0.0], [90.0, 0.0, 0.0], [90.0, 90.0, 0.0], [90.0, 90.0, 90.0], [0.0, 90.0, 90.0], [0.0, 0.0, 90.0]];
    let square = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    for n in 3..=6 {
        for timed in [true, false] {
            let keyframes = (0..n)
                .map(|i| Keyframe { time: timed.then_some(i as f64), ..Keyframe::pose(euler_xyz(turns[i]), square[i]) })
                .collect();
            let m = Motion::new(&Project { keyframes, ..Project::default() }).unwrap();
            assert!(m.all_admissible(), "{n} keyframes, timed {timed}");
            let norm = smallest_norm(&m);
            assert!(norm >= 0.25, "{n} keyframes: |q|^2 {norm}");
            let (lo, hi) = square[..n].iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), c| {
                (lo.min(DVec3::from_array(*c)), hi.max(DVec3::from_array(*c)))
            });
            let grow = (hi - lo).max_element() * 0.25;
            let (t0, t1) = m.time_range();
            for i in 0..=800 {
                let c = m.pose_at_time(t0 + (t1 - t0) * i as f64 / 800.0).translation;
                let inside = c.cmpge(lo - grow).all() && c.cmple(hi + grow).all();
                assert!(inside, "{n} keyframes, timed {timed}: centre {c} outside the grown box");
            }
        }
    }
}

/// The rigid body sampled like a capture: each orientation turned by a random rotation vector of
/// standard deviation `sigma` per axis, each centre moved by `sigma` per axis. A standard normal
/// by Box–Muller from two uniform numbers.
fn noisy_body_project(body: &RigidBody, stride: usize, sigma: f64, rng: &mut Rng) -> Project {
    let mut normal = || {
        let (a, b) = (rng.next_f64().max(1e-300), rng.next_f64());
        (-2.0 * a.ln()).sqrt() * (core::f64::consts::TAU * b).cos()
    };
    let keyframes = (0..body.q.len())
        .step_by(stride)
        .map(|i| {
            let t = i as f64 * body.dt;
            // exp of the half rotation vector: (cos |v|, sin |v| v / |v|) with v = sigma n / 2.
            let v = DVec3::new(normal(), normal(), normal()) * (0.5 * sigma);
            let a = v.length();
            let s = if a > 0.0 { a.sin() / a } else { 1.0 };
            let turn = DVec4::new(a.cos(), v.x * s, v.y * s, v.z * s);
            let q = mul(body.q[i], turn);
            let c = RigidBody::centre(t) + DVec3::new(normal(), normal(), normal()) * sigma;
            Keyframe { time: Some(t), ..Keyframe::pose(q.to_array(), c.to_array()) }
        })
        .collect();
    Project { keyframes, ..Project::default() }
}

/// Capture-like noisy samples of the rigid body (noise of 1e-3 rad and 1e-3 in position at 33,
/// 161 and 401 keyframes): the motion stays within a few sigma of the truth at every time, and
/// the error does not grow with the number of keyframes. Without the spline estimator's inner
/// knots (`spline_estimator::data_with_inner_knots`) it was 4.6, 11 and 17 sigma in rotation:
/// interpolation at the keyframes alone amplifies the noise. Every interval gets its inner knot,
/// every segment is admissible, the trajectories of body points are G^3 at every knot, and the
/// same motion without noise, sampled densely, has no inner knot.
#[test]
fn noisy_samples_are_followed_not_amplified() {
    let body = RigidBody::new(8000, 0.0005);
    let sigma = 1e-3;
    let mut rng = Rng::new(2026);
    let mut errors = Vec::new();
    for stride in [250, 50, 20] {
        let n = body.q.len().div_ceil(stride);
        let m = Motion::new(&noisy_body_project(&body, stride, sigma, &mut rng)).unwrap();
        assert!(m.all_admissible(), "{n} keyframes");
        let norm = smallest_norm(&m);
        assert!(norm >= 0.9, "{n} keyframes: |q|^2 {norm}");
        let inner = m.data().inner.iter().filter(|&&x| x).count();
        assert_eq!(inner, n - 1, "{n} keyframes: inner knots");
        let (rot, pos) = body_errors(&m, &body);
        let points = [DVec3::new(0.5, 0.25, 0.125), DVec3::new(-0.3, 0.7, 0.2)];
        let (g3, compared, _) = verify_common::g3_jumps(&m, &points, "noisy body");
        println!(
            "{n} keyframes, sigma {sigma:e}: rotation {:.2} sigma, centre {:.2} sigma; {inner} inner knots; \
             |q|^2 >= {norm:.3}; G^3 jumps at {compared} knots {g3:?}",
            rot / sigma,
            pos / sigma
        );
        assert!(rot <= 8.0 * sigma && pos <= 8.0 * sigma, "{n} keyframes: rotation {rot:e}, centre {pos:e}");
        // Rounding, relative to the local geometry: the worst jumps are where a noisy trajectory
        // is nearly degenerate (at 401 keyframes d(kappa)/ds jumps by 1.8e-6 of itself where the
        // torsion is -2527, the osculating plane spinning; torsion by 1.1e-7). On the exact
        // motions of `special_motions.rs` the same measure stays below 1e-8.
        assert!(g3.iter().all(|&x| x <= 1e-5), "{n} keyframes: G^3 jumps {g3:?}");
        errors.push(rot);
        // Without noise, 161 and 401 keyframes follow the reference to 1e-7 through the
        // keyframes alone (33, 1/8 s apart, do not: 31 of their 32 intervals get the knot).
        let clean = Motion::new(&body.project(stride)).unwrap();
        assert!(n < 100 || !clean.data().inner.iter().any(|&x| x), "{n} clean keyframes got inner knots");
    }
    assert!(errors[2] <= 2.0 * errors[0], "the error grows with the keyframes: {errors:?}");
}
