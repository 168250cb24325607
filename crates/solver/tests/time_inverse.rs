//! The inverse time map (`timing.rs`): every inversion reported certified lies within
//! `INVERSE_BOUND` of the exact inverse of the stored map, checked against bisection on the map
//! evaluated in double-double; the four-lane AVX2 path agrees with the scalar one bit for bit; and a
//! pose by time is the pose at `param_at_time` of that time.
#![allow(clippy::unwrap_used)] // test code

mod verify_common;

use g3motion_solver::ddouble::DoubleDouble;
use g3motion_solver::real::Real;
use g3motion_solver::timing::{INVERSE_BOUND, Inversion, TimeMap, TimeMapKind};
use g3motion_solver::{Keyframe, Motion, Pose, Project};
use verify_common::Rng;

/// `sigma(t) - s` of the stored Bernstein coefficients in double-double (de Casteljau; the inputs
/// are exact, the result is correct to about `1e-30` of the coefficients' magnitude).
fn residual_dd(b: &[f64; 8], t: f64, s: f64) -> DoubleDouble {
    let tt = DoubleDouble::from_f64(t);
    let mut w = b.map(DoubleDouble::from_f64);
    for level in 1..8 {
        for i in 0..8 - level {
            w[i] = w[i] + (w[i + 1] - w[i]) * tt;
        }
    }
    w[0] - DoubleDouble::from_f64(s)
}

/// The exact inverse of the stored map at `s`, to an ulp of `t`: bisection in `f64` on the sign of
/// the double-double residual (the map increases).
fn reference_t(b: &[f64; 8], s: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while hi - lo > f64::EPSILON * hi.max(f64::MIN_POSITIVE) {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if residual_dd(b, mid, s).hi < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The motions whose maps are checked: the paper's examples (Example 3 changes speed tenfold
/// within segments), the benchmark's smooth motion with Algorithm 1 data (maps far from linear),
/// the same poses alone (affine maps), both moved far from time zero (the inverse works relative
/// to each segment, where `s` carries large absolute values).
fn motions() -> Vec<(String, Motion)> {
    let mut out: Vec<(String, Motion)> =
        (1..=4).map(|k| (format!("example {k}"), verify_common::example_motion(k))).collect();
    for (offset, n) in [(0.0, 120), (4000.0, 60)] {
        let mut p = g3motion_solver::examples::smooth_motion_project(n, 0.5, 50.0);
        for k in &mut p.keyframes {
            k.time = k.time.map(|t| t + offset);
        }
        let alone = Project {
            keyframes: p.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect(),
            ..Project::default()
        };
        out.push((format!("smooth motion from {offset} s, Algorithm 1 data"), Motion::new(&p).unwrap()));
        out.push((format!("smooth motion from {offset} s, poses alone"), Motion::new(&alone).unwrap()));
    }
    out
}

/// Random maps, strongly non-linear ones among them: end speeds from a tenth to ten times the
/// mean, random second and third derivatives, some far from `s = 0` (only increasing maps exist;
/// the others fall back to C^1 or linear ones, checked as well).
fn random_maps(rng: &mut Rng, n: usize) -> Vec<TimeMap> {
    (0..n)
        .map(|_| {
            let s0 = if rng.next_f64() < 0.3 { rng.range(1000.0, 9000.0) } else { rng.range(-5.0, 5.0) };
            let len = rng.log_range(1e-3, 10.0);
            let phi = [0, 1].map(|_| {
                let v = len * rng.log_range(0.1, 10.0);
                [v, len * rng.range(-30.0, 30.0), len * rng.range(-300.0, 300.0)]
            });
            TimeMap::new(s0, s0 + len, &phi)
        })
        .collect()
}

/// The parameters checked on one map: equally spaced, near both ends, at the split between the
/// halves and at the quarters (where the first guess changes), and random.
fn parameters(tm: &TimeMap, rng: &mut Rng) -> Vec<f64> {
    let (s0, s1) = (tm.bezier[0], tm.bezier[7]);
    let mut s: Vec<f64> = (0..=64).map(|i| s0 + (s1 - s0) * i as f64 / 64.0).collect();
    for t in [0.25, 0.5, 0.75] {
        let m = tm.eval(t).0;
        s.extend([m, m.next_up(), m.next_down()]);
    }
    for k in 1..8 {
        let d = (s1 - s0) * 10f64.powi(-2 * k);
        s.extend([s0 + d, s1 - d]);
    }
    s.extend((0..32).map(|_| rng.range(s0, s1)));
    s.retain(|x| *x >= s0 && *x <= s1);
    s
}

/// How one inversion compares with the reference.
#[derive(Default)]
struct Tally {
    certified: usize,
    uncertified: usize,
    worst: f64,
}

/// Checks one inversion of `s` on `tm`: within `INVERSE_BOUND` of the reference when certified
/// (plus the rounding of `t = 1 - x` and the reference's ulp), at the residual's rounding level
/// otherwise. Affine maps are the line through their ends (the stored coefficients differ from it by
/// their own rounding, which the map's documentation bounds; checked here too).
fn check(tm: &TimeMap, s: f64, inv: Inversion, what: &str, tally: &mut Tally) {
    let b = &tm.bezier;
    let (s0, s1) = (b[0], b[7]);
    let t = inv.t();
    let slack = INVERSE_BOUND + 4.0 * f64::EPSILON;
    if tm.is_affine() {
        assert!(inv.certified && inv.steps == 0, "{what}: affine map, {inv:?}");
        let line = (DoubleDouble::sum(s, -s0) / DoubleDouble::sum(s1, -s0)).to_f64();
        assert!((t - line).abs() <= slack, "{what}: affine, s {s}: t {t} against the line's {line}");
        let dev = residual_dd(b, line, s).to_f64().abs();
        assert!(dev <= 64.0 * f64::EPSILON * (s0.abs().max(s1.abs()) + (s1 - s0)), "{what}: not a line: {dev:e}");
        tally.certified += 1;
        return;
    }
    let reference = reference_t(b, s);
    let err = (t - reference).abs();
    if inv.certified {
        assert!(err <= slack, "{what}: s {s} (map {b:?}): t {t} is {err:e} from {reference}, certified ({inv:?})");
        tally.certified += 1;
        tally.worst = tally.worst.max(err);
    } else {
        let r = residual_dd(b, t, s).to_f64().abs();
        assert!(r <= 64.0 * f64::EPSILON * (s1 - s0), "{what}: s {s}: uncertified with residual {r:e} ({inv:?})");
        tally.uncertified += 1;
    }
}

#[test]
fn certified_inversions_are_within_the_bound() {
    let mut rng = Rng::new(2026);
    let mut maps: Vec<(String, TimeMap)> = Vec::new();
    for (name, m) in motions() {
        for seg in m.segments() {
            maps.push((format!("{name}, segment {}", seg.segment), seg.time_map.clone()));
        }
    }
    for (i, tm) in random_maps(&mut rng, 400).into_iter().enumerate() {
        maps.push((format!("random map {i} ({:?})", tm.kind), tm));
    }
    let kinds = [TimeMapKind::C3, TimeMapKind::C1, TimeMapKind::Linear];
    let count = |k: TimeMapKind| maps.iter().filter(|(_, tm)| tm.kind == k).count();
    println!("maps: {} ({:?} of kinds {kinds:?})", maps.len(), kinds.map(count));
    let (mut portable, mut dispatched) = (Tally::default(), Tally::default());
    for (name, tm) in &maps {
        for s in parameters(tm, &mut rng) {
            check(tm, s, tm.locate_portable(s), name, &mut portable);
            check(tm, s, tm.locate(s), name, &mut dispatched);
        }
    }
    for (path, t) in [("portable", &portable), ("dispatched", &dispatched)] {
        println!(
            "{path}: {} certified (largest error {:.2e}), {} at the residual's rounding level instead",
            t.certified, t.worst, t.uncertified
        );
        // The bound is out of reach only where sigma' is tiny; those are rare even on these maps.
        assert!(t.uncertified * 100 <= t.certified, "{path}: {} uncertified", t.uncertified);
    }
}

/// The four-lane path (its AVX2 build, and its AVX-512 build where the CPU has it) reproduces the
/// scalar FMA path bit for bit on every lane it certifies.
#[test]
fn four_lanes_agree_with_the_scalar_path() {
    if !g3motion_solver::pose_kernel::has_avx2_fma() {
        eprintln!("no AVX2/FMA on this CPU: the four-lane path is not used here");
        return;
    }
    let avx512 = std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx512vl");
    let mut rng = Rng::new(7);
    let mut maps: Vec<TimeMap> =
        motions().iter().flat_map(|(_, m)| m.segments().iter().map(|s| s.time_map.clone())).collect();
    maps.extend(random_maps(&mut rng, 200));
    let (mut lanes, mut certified) = (0usize, 0usize);
    for tm in &maps {
        let s = parameters(tm, &mut rng);
        // Groups in order (mostly one half and quarter) and shuffled (mixed groups).
        let mut shuffled = s.clone();
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, (rng.next_f64() * (i + 1) as f64) as usize % (i + 1));
        }
        for group in s.chunks_exact(4).chain(shuffled.chunks_exact(4)) {
            let g = [group[0], group[1], group[2], group[3]];
            // SAFETY: AVX2 and FMA checked above.
            let (sides, x, ok) = unsafe { tm.locate4_fma(g) };
            // The AVX-512 build of the same lanes, where the CPU has it: identical results.
            if avx512 {
                // SAFETY: AVX-512F and AVX-512VL checked below.
                assert_eq!(unsafe { tm.locate4_avx512(g) }, (sides, x, ok), "group {g:?}");
            }
            for (k, s) in g.iter().enumerate() {
                // SAFETY: as above.
                let single = unsafe { tm.locate_fma(*s) };
                lanes += 1;
                if ok >> k & 1 == 1 {
                    certified += 1;
                    assert!(single.certified, "s {s}: certified in the lanes only");
                    assert_eq!(((sides >> k & 1) as usize, x[k].to_bits()), (single.side, single.x.to_bits()), "s {s}");
                }
            }
        }
    }
    println!("{certified} of {lanes} lanes certified in the four-lane path");
    assert!(certified * 100 >= lanes * 95, "{certified} of {lanes}");
}

/// The pose at a time equals the pose at `param_at_time` of that time, to the tolerance of
/// `batch_by_time_equals_single_poses_in_any_order` plus what the rounding of the global parameter
/// `l - 1 + t` (an ulp of `l`) moves the pose by (near a pole of the Algorithm 1 data the centre
/// moves fast); and the batch path equals the single pose bit for bit.
#[test]
fn poses_by_time_are_the_poses_at_param_at_time() {
    for (name, m) in motions() {
        let (t0, t1) = m.time_range();
        let times: Vec<f64> = (0..=2001).map(|i| t0 - 0.1 + (t1 - t0 + 0.2) * i as f64 / 2001.0).collect();
        let mut batch = vec![Pose::default(); times.len()];
        m.poses_at_times(&times, &mut batch);
        for (t, b) in times.iter().zip(&batch) {
            let single = m.pose_at_time(*t);
            assert_eq!(*b, single, "{name}, time {t}: batch and single differ");
            let s = m.param_at_time(*t);
            let at_param = m.pose(s);
            let v = m.pose_velocity(s);
            let ulp = 2.0 * f64::EPSILON * s.abs().max(1.0);
            let (dq, dc) = (
                single.rotation.dot(at_param.rotation).abs().min(1.0).acos() * 2.0,
                (single.translation - at_param.translation).length(),
            );
            assert!(
                dq <= 1e-7 + ulp * v.angular.length()
                    && dc <= 1e-12 * (1.0 + single.translation.length()) + ulp * v.linear.length(),
                "{name}, time {t}: {single:?} against {at_param:?} ({dq:e} rad, {dc:e})"
            );
        }
    }
}
