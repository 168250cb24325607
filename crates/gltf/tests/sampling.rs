//! Sampling: tolerance met when checked densely, keyframes kept, sign continuity, fixed rate,
//! convergence reporting, the fps hint's spacing for Blender's timeline (near a pole, close
//! keyframes, Blender's playback), errors, progress and cancellation.

mod common;

use common::{Canonical, FnSource, dense_error, key_rotation};
use g3motion_gltf::demo::DemoMotion;
use g3motion_gltf::{
    BLENDER_MERGE_THRESHOLD_FRAMES, DEFAULT_POSITION_TOL_REL, DEFAULT_ROTATION_TOL_RAD, DQuat, DVec3, ExportError,
    ExportOptions, Key, Pose, PoseSource, Sampling, TimeOrigin, Trajectory, export, min_sample_spacing,
};

fn export_ok(source: &dyn PoseSource, opts: &ExportOptions) -> g3motion_gltf::Export {
    match export(source, opts, &mut |_| true) {
        Ok(e) => e,
        Err(e) => panic!("export failed: {e}"),
    }
}

#[test]
fn adaptive_sampling_meets_the_default_tolerance_when_checked_densely() {
    let motion = DemoMotion::new();
    let exported = export_ok(&motion, &ExportOptions::default());
    let stats = exported.stats();
    let pos_tol = DEFAULT_POSITION_TOL_REL * motion.scene_size();
    let (rot, pos) = dense_error(&motion, exported.keys(), 10_000, 0.0);
    println!("{} samples; dense max error {rot:.3e} rad, {pos:.3e} m; stats {stats:?}", stats.sample_count);
    assert!(rot <= DEFAULT_ROTATION_TOL_RAD, "dense rotation error {rot} rad exceeds the tolerance");
    assert!(pos <= pos_tol, "dense position error {pos} m exceeds the tolerance {pos_tol}");
    assert!(stats.converged && stats.unconverged_intervals == 0);
    assert!(stats.max_rotation_error_rad <= DEFAULT_ROTATION_TOL_RAD);
    assert!(stats.max_position_error <= pos_tol);
    // The reported maxima are real measurements, close to what the dense check finds.
    assert!(stats.max_rotation_error_rad >= 0.5 * rot && stats.max_position_error >= 0.5 * pos);
    assert_eq!(stats.sample_count, exported.keys().len());
    assert_eq!(stats.sample_count, exported.samples().len());
    let tol = stats.tolerance.unwrap();
    assert_eq!(tol.rotation_rad, DEFAULT_ROTATION_TOL_RAD);
    assert!((tol.position - pos_tol).abs() < 1e-15);
}

#[test]
fn the_dense_check_catches_missing_samples() {
    // Drop every second sample that is not a keyframe: the playback must now be out of tolerance,
    // which shows that the dense check (and so the test above) can fail.
    let motion = DemoMotion::new();
    let exported = export_ok(&motion, &ExportOptions::default());
    let keyframes: Vec<f32> = DemoMotion::KEYFRAMES.iter().map(|&t| t as f32).collect();
    let thinned: Vec<Key> = exported
        .keys()
        .iter()
        .enumerate()
        .filter(|(i, k)| i % 2 == 0 || keyframes.contains(&k.time))
        .map(|(_, k)| *k)
        .collect();
    let (rot, pos) = dense_error(&motion, &thinned, 10_000, 0.0);
    assert!(
        rot > DEFAULT_ROTATION_TOL_RAD || pos > DEFAULT_POSITION_TOL_REL * motion.scene_size(),
        "thinned samples still within tolerance ({rot}, {pos}): the sampling is wastefully dense"
    );
}

#[test]
fn tighter_tolerances_need_more_samples_and_are_met() {
    let motion = DemoMotion::new();
    let mut previous = 0;
    for tol in [1e-2, 1e-3, 1e-4, 1e-5] {
        let opts = ExportOptions {
            sampling: Sampling::Adaptive { rotation_tol_rad: tol, position_tol_rel: tol },
            ..ExportOptions::default()
        };
        let exported = export_ok(&motion, &opts);
        let n = exported.stats().sample_count;
        let (rot, pos) = dense_error(&motion, exported.keys(), 10_000, 0.0);
        println!("tolerance {tol:e}: {n} samples, dense error {rot:.3e} rad {pos:.3e} m");
        assert!(n > previous, "tolerance {tol}: {n} samples, not more than {previous}");
        assert!(rot <= tol && pos <= tol * motion.scene_size(), "tolerance {tol}: dense error {rot} rad, {pos} m");
        previous = n;
    }
}

#[test]
fn keyframe_times_appear_as_samples_and_times_increase() {
    let motion = DemoMotion::new();
    for sampling in [Sampling::default(), Sampling::FixedRate { fps: 7.0 }] {
        let exported = export_ok(&motion, &ExportOptions { sampling, ..ExportOptions::default() });
        let samples = exported.samples();
        for &kf in &DemoMotion::KEYFRAMES {
            assert!(samples.contains(&f64::from(kf as f32)), "{sampling:?}: keyframe {kf} is not a sample");
        }
        assert!(samples.windows(2).all(|w| w[0] < w[1]), "{sampling:?}: times not strictly increasing");
        assert_eq!(samples[0], 0.0);
        assert_eq!(samples[samples.len() - 1], 6.0);
    }
}

#[test]
fn extra_sample_times_appear_as_samples_without_keyframe_cuboids() {
    let motion = DemoMotion::new();
    let plain = ExportOptions { keyframe_cuboids: true, ..ExportOptions::default() };
    let base = export_ok(&motion, &plain);
    // Times between the samples of the plain export, not keyframes.
    let extra: Vec<f64> =
        base.samples().windows(2).step_by(7).map(|w| f64::from((0.5 * (w[0] + w[1])) as f32)).collect();
    for sampling in [Sampling::default(), Sampling::FixedRate { fps: 7.0 }] {
        let opts = ExportOptions { sampling, extra_sample_times: extra.clone(), ..plain.clone() };
        let exported = export_ok(&motion, &opts);
        for &t in &extra {
            assert!(exported.samples().contains(&t), "{sampling:?}: extra time {t} is not a sample");
        }
        assert!(exported.samples().windows(2).all(|w| w[0] < w[1]), "{sampling:?}: times not strictly increasing");
        let nodes = |e: &g3motion_gltf::Export| -> usize {
            let glb = e.to_glb().unwrap();
            gltf::Gltf::from_slice(&glb).unwrap().nodes().count()
        };
        let plain_sampled = export_ok(&motion, &ExportOptions { sampling, ..plain.clone() });
        assert_eq!(nodes(&exported), nodes(&plain_sampled), "{sampling:?}: extra times got keyframe cuboids");
    }
    let outside = ExportOptions { extra_sample_times: vec![1.0, 6.5], ..ExportOptions::default() };
    let err = export(&motion, &outside, &mut |_| true).unwrap_err();
    assert_eq!(err.to_string(), "extra sample time t = 6.5 s is outside the time range [0, 6] s");
}

#[test]
fn rotations_are_sign_continuous_even_when_the_source_flips_signs() {
    let motion = Canonical(DemoMotion::new());
    let exported = export_ok(&motion, &ExportOptions::default());
    let keys = exported.keys();
    for w in keys.windows(2) {
        let dot = key_rotation(&w[0]).dot(key_rotation(&w[1]));
        assert!(dot >= 0.0, "keys at {} and {} s have dot {dot}", w[0].time, w[1].time);
    }
    // The source really does flip sign between some consecutive samples (the motion turns by
    // more than 2π), so the continuity above was made by the exporter.
    let flips = exported
        .samples()
        .windows(2)
        .filter(|w| motion.pose(w[0]).rotation.dot(motion.pose(w[1]).rotation) < 0.0)
        .count();
    assert!(flips > 0, "the canonicalised source never flips sign: the test proves nothing");
    // And playback through the shortest-path-agnostic reference slerp is right.
    let (rot, _) = dense_error(&motion, keys, 10_000, 0.0);
    assert!(rot <= DEFAULT_ROTATION_TOL_RAD, "dense rotation error {rot}");
    // Every written quaternion is unit length to f32 precision.
    for k in keys {
        let n: f64 = k.rotation_xyzw.iter().map(|c| f64::from(*c).powi(2)).sum::<f64>().sqrt();
        assert!((n - 1.0).abs() < 1e-6, "key at {} s has |q| = {n}", k.time);
    }
}

#[test]
fn fixed_rate_samples_the_grid_plus_keyframes_and_reports_its_error() {
    let motion = DemoMotion::new();
    let opts = ExportOptions { sampling: Sampling::FixedRate { fps: 30.0 }, ..ExportOptions::default() };
    let exported = export_ok(&motion, &opts);
    let stats = exported.stats();
    // 181 frames on [0, 6] s; keyframes 0.35, 3.05 and 4.75 s fall between frames.
    assert_eq!(stats.sample_count, 184);
    assert_eq!(stats.tolerance, None);
    assert!(stats.converged);
    let (rot, pos) = dense_error(&motion, exported.keys(), 10_000, 0.0);
    // The stats measure the same thing as the dense check.
    assert!((stats.max_rotation_error_rad - rot).abs() <= 0.05 * rot, "{} vs {rot}", stats.max_rotation_error_rad);
    assert!((stats.max_position_error - pos).abs() <= 0.05 * pos, "{} vs {pos}", stats.max_position_error);
    // 30 fps is not enough for 1e-4 rad on this motion: that is why adaptive sampling exists.
    assert!(rot > DEFAULT_ROTATION_TOL_RAD);
}

#[test]
fn a_discontinuous_motion_is_reported_as_not_converged() {
    let jump = FnSource {
        range: (0.0, 2.0),
        keyframes: vec![],
        size: 1.0,
        pose: |t: f64| Pose {
            rotation: DQuat::from_rotation_z(if t < 0.7 { 0.0 } else { 1.0 }),
            translation: DVec3::ZERO,
        },
    };
    // Without the fps hint's spacing, refinement runs into the f32 time resolution.
    let exported = export_ok(&jump, &ExportOptions { fps_hint: None, ..ExportOptions::default() });
    let stats = exported.stats();
    assert!(!stats.converged);
    assert_eq!(stats.unconverged_intervals, 1);
    assert_eq!(stats.timeline_limited_intervals, 0);
    assert!(exported.timeline_spans().is_empty());
    assert!(stats.max_rotation_error_rad > 0.1, "{stats:?}");
    assert!((stats.max_rotation_error_time - 0.7).abs() < 1e-5, "{stats:?}");
    // Refinement stopped at the f32 time resolution, not at a huge sample count.
    assert!(stats.sample_count < 100, "{stats:?}");

    // With the default hint (24 fps) the spacing stops it first: one timeline-limited interval,
    // reported as a span around the jump. Slerp between its ends has turned u·1 rad at the
    // fraction u of the span, so the largest error is max(u*, 1 − u*) rad at the jump (u*), and
    // the corners (at |(±0.1, ±0.05)| = 0.1118 from the z axis) are 2 sin(error/2) · 0.1118 off.
    let exported = export_ok(&jump, &ExportOptions::default());
    let stats = exported.stats();
    assert!(!stats.converged);
    assert_eq!((stats.unconverged_intervals, stats.timeline_limited_intervals), (0, 1), "{stats:?}");
    let spans = exported.timeline_spans();
    assert_eq!(spans.len(), 1, "{spans:?}");
    let span = spans[0];
    assert!(span.start < 0.7 && span.end > 0.7 && span.end - span.start < 2.0 * stats.min_spacing, "{span:?}");
    let u = (0.7 - span.start) / (span.end - span.start);
    let rot = u.max(1.0 - u);
    let at_corners = 2.0 * (0.5 * rot).sin() * 0.1f64.hypot(0.05);
    // Blender's lerp-and-normalise turns by slightly other angles than slerp: 1e-2 rad for it.
    for (e, slack) in [(span.slerp, 1e-4), (span.blender, 1e-2)] {
        assert!((e.rotation_rad - rot).abs() < slack, "{e:?} vs {rot} rad");
        assert!((e.vertex - at_corners).abs() < slack * 0.12, "{e:?} vs {at_corners}");
        assert!((e.vertex_time - 0.7).abs() < 1e-6, "{e:?}");
    }
}

/// A pose of a rational motion near its pole at `t = 1`: the quaternion polynomial
/// `(t − 1) + ε i` passes within ε = 1e-5 of zero, so the body turns by π about x within a few ε,
/// and the translation `ε² / ((t − 1)² + ε²)` along y makes a 1 m excursion of width ε.
fn near_pole(t: f64) -> Pose {
    const EPS: f64 = 1e-5;
    let s = t - 1.0;
    Pose {
        rotation: DQuat::from_xyzw(EPS, 0.0, 0.0, s).normalize(),
        translation: DVec3::new(0.0, EPS * EPS / (s * s + EPS * EPS), 0.0),
    }
}

/// Blender's playback of `keys` at file time `t`: per-component lerp of the quaternion, written
/// independently of the crate's `blender_lerp` (the importer's sign fix: flip a key whose dot
/// product with the previous one is negative; then normalise, as Blender does before use).
fn blender_played(keys: &[Key], t: f64) -> (DQuat, DVec3) {
    let i = keys.partition_point(|k| f64::from(k.time) <= t).clamp(1, keys.len() - 1);
    let (a, b) = (&keys[i - 1], &keys[i]);
    let (ta, tb) = (f64::from(a.time), f64::from(b.time));
    let u = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
    let (qa, qb) = (key_rotation(a), key_rotation(b));
    let qb = if qa.dot(qb) < 0.0 { -qb } else { qb };
    let q = DQuat::from_xyzw(
        qa.x * (1.0 - u) + qb.x * u,
        qa.y * (1.0 - u) + qb.y * u,
        qa.z * (1.0 - u) + qb.z * u,
        qa.w * (1.0 - u) + qb.w * u,
    )
    .normalize();
    let pa = DVec3::from_array(a.translation.map(f64::from));
    let pb = DVec3::from_array(b.translation.map(f64::from));
    (q, pa.lerp(pb, u))
}

/// The cuboid's corners with the default half extents.
fn corners() -> Vec<DVec3> {
    let [x, y, z] = ExportOptions::default().cuboid_half_extents;
    (0..8)
        .map(|i| {
            let s = |bit: u32| if i & (1 << bit) == 0 { -1.0 } else { 1.0 };
            DVec3::new(s(0) * x, s(1) * y, s(2) * z)
        })
        .collect()
}

/// Largest corner error of Blender's playback over `n` even times of `[t0, t1]`.
fn blender_vertex_error(source: &dyn PoseSource, keys: &[Key], t0: f64, t1: f64, n: usize) -> f64 {
    let corners = corners();
    (0..=n)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / n as f64;
            let (q, p) = blender_played(keys, t);
            let exact = source.pose(t);
            corners.iter().map(|&c| (q * c + p).distance(exact.rotation * c + exact.translation)).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn samples_are_never_closer_than_blenders_merge_threshold() {
    let source = FnSource { range: (0.0, 2.0), keyframes: vec![0.5, 1.5], size: 2.0, pose: near_pole };
    // Without a hint the sampler resolves the pole with samples far closer than any frame grid.
    let free = export_ok(&source, &ExportOptions { fps_hint: None, ..ExportOptions::default() });
    let free_gap = free.samples().windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    println!("no hint: {} samples, smallest gap {free_gap:.3e} s", free.samples().len());
    assert!(free.stats().converged && free.timeline_spans().is_empty());
    for fps in [24.0, 60.0] {
        let min_dt = min_sample_spacing(fps, 2.0);
        // More than Blender's 0.01 frame (with the stated 25 % margin).
        assert!(min_dt * fps >= 1.25 * BLENDER_MERGE_THRESHOLD_FRAMES, "{min_dt} s at {fps} fps");
        assert!(free_gap < min_dt, "the unhinted export must be denser than the hint allows");
        let opts = ExportOptions { fps_hint: Some(fps), ..ExportOptions::default() };
        let exported = export_ok(&source, &opts);
        let stats = exported.stats();
        assert_eq!(stats.min_spacing, min_dt);
        let gap = exported.samples().windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        println!("{fps} fps: {} samples, smallest gap {gap:.3e} s >= {min_dt:.3e} s", stats.sample_count);
        assert!(gap >= min_dt, "{fps} fps: samples {gap} s apart, less than {min_dt} s");
        // Keyframes still appear.
        for k in [0.5f32, 1.5] {
            assert!(exported.keys().iter().any(|key| key.time == k), "keyframe {k} missing");
        }
        // Sign-consistent after spacing: Blender's lerp of neighbours never comes near zero.
        for w in exported.keys().windows(2) {
            let (a, b) = (key_rotation(&w[0]), key_rotation(&w[1]));
            assert!(a.dot(b) >= 0.0 && ((a + b) * 0.5).length() >= 0.5f64.sqrt() - 1e-6);
        }
        // One span, around the pole, with the error Blender shows there (dense independent check).
        let spans = exported.timeline_spans();
        assert_eq!(spans.len(), 1, "{fps} fps: {spans:?}");
        let span = spans[0];
        assert!(span.start < 1.0 && span.end > 1.0, "{span:?}");
        let dense = blender_vertex_error(&source, exported.keys(), span.start, span.end, 200_000);
        println!("{fps} fps: span {span:?}; dense Blender error {dense:.4e}");
        // Most of the 1 m excursion is between two spaced samples, so not in the file.
        assert!(span.blender.position > 0.7 && span.blender.position <= 1.0, "{span:?}");
        assert!((span.blender.vertex - dense).abs() <= 0.02 * dense, "stated {} vs dense {dense}", span.blender.vertex);
        assert!((span.blender.vertex_time - 1.0).abs() < 1e-4, "{span:?}");
        assert!(stats.timeline_limited_intervals >= 1 && !stats.converged);
        // Outside the span Blender's playback is within the tolerance (vertex: position tolerance
        // + rotation tolerance × corner radius).
        let tol = 1e-4 * 2.0 + 1e-4 * corners()[0].length();
        let before = blender_vertex_error(&source, exported.keys(), 0.0, span.start, 20_000);
        let after = blender_vertex_error(&source, exported.keys(), span.end, 2.0, 20_000);
        assert!(before <= tol && after <= tol, "{fps} fps: {before:.3e}, {after:.3e} > {tol:.3e}");
    }
}

#[test]
fn a_smooth_motion_has_no_timeline_spans_and_blender_plays_it_within_tolerance() {
    let motion = DemoMotion::new();
    let (t0, t1) = motion.time_range();
    let tol = DEFAULT_POSITION_TOL_REL * motion.scene_size() + DEFAULT_ROTATION_TOL_RAD * corners()[0].length();
    for fps in [24.0, 60.0] {
        let exported = export_ok(&motion, &ExportOptions { fps_hint: Some(fps), ..ExportOptions::default() });
        assert!(exported.timeline_spans().is_empty() && exported.stats().converged);
        let err = blender_vertex_error(&motion, exported.keys(), t0, t1, 20_000);
        println!("{fps} fps: Blender's vertex error {err:.3e} (tolerance {tol:.3e})");
        assert!(err <= tol, "{fps} fps: {err} > {tol}");
    }
}

#[test]
fn close_keyframes_are_merged_to_the_spacing_and_fixed_rate_frames_give_way_to_keyframes() {
    let source = FnSource {
        range: (0.0, 1.0),
        // 0.0002 s apart (less than 0.0125 frame at 24 fps); 0.9999 next to the end.
        keyframes: vec![0.3, 0.3002, 0.9999],
        size: 1.0,
        pose: |t: f64| Pose { rotation: DQuat::from_rotation_z(t), translation: DVec3::new(t, 0.0, 0.0) },
    };
    let min_dt = min_sample_spacing(24.0, 1.0);
    for sampling in [Sampling::ADAPTIVE_DEFAULT, Sampling::FixedRate { fps: 30.0 }] {
        let exported = export_ok(&source, &ExportOptions { sampling, ..ExportOptions::default() });
        let times = exported.samples();
        assert!(times.windows(2).all(|w| w[1] - w[0] >= min_dt), "{sampling:?}: {times:?}");
        assert!(times.contains(&f64::from(0.3f32)) && !times.contains(&f64::from(0.3002f32)), "{sampling:?}");
        assert_eq!(*times.last().unwrap(), 1.0);
        assert!(!times.contains(&f64::from(0.9999f32)), "{sampling:?}");
        assert!(exported.timeline_spans().is_empty());
    }
    // A fixed-rate frame 0.0001 s from a keyframe gives way to it.
    let near_frame = FnSource { keyframes: vec![0.1001], ..source };
    let exported = export_ok(
        &near_frame,
        &ExportOptions { sampling: Sampling::FixedRate { fps: 10.0 }, ..ExportOptions::default() },
    );
    let times = exported.samples();
    assert!(times.contains(&f64::from(0.1001f32)) && !times.contains(&f64::from(0.1f32)), "{times:?}");
    assert!(times.windows(2).all(|w| w[1] - w[0] >= min_dt), "{times:?}");
}

#[test]
fn a_still_motion_needs_only_its_ends_and_keyframes() {
    let still = FnSource {
        range: (1.0, 3.0),
        keyframes: vec![2.5],
        size: 0.0,
        pose: |_| Pose { rotation: DQuat::from_rotation_x(0.3), translation: DVec3::new(1.0, 2.0, 3.0) },
    };
    let exported = export_ok(&still, &ExportOptions::default());
    assert_eq!(exported.samples(), &[1.0, 2.5, 3.0]);
    let stats = exported.stats();
    assert!(stats.max_rotation_error_rad < 1e-7, "only f32 rounding: {stats:?}");
    // Scene size 0 falls back to the cuboid's diagonal.
    let [x, y, z] = ExportOptions::default().cuboid_half_extents;
    assert!((stats.scene_size - 2.0 * (x * x + y * y + z * z).sqrt()).abs() < 1e-12);
}

#[test]
fn time_origin_zero_shifts_the_file_times() {
    let motion = FnSource {
        range: (-2.0, 1.0),
        keyframes: vec![-1.0, 0.5],
        size: 1.0,
        pose: |t: f64| Pose { rotation: DQuat::from_rotation_y(t), translation: DVec3::new(t * t, 0.0, 0.0) },
    };
    let err = export(&motion, &ExportOptions::default(), &mut |_| true).unwrap_err();
    assert!(matches!(err, ExportError::NegativeStartTime { start } if start == -2.0), "{err}");
    assert!(err.to_string().contains("t = -2 s"), "{err}");

    let opts = ExportOptions { time_origin: TimeOrigin::Zero, ..ExportOptions::default() };
    let exported = export_ok(&motion, &opts);
    let s = exported.samples();
    assert_eq!((s[0], s[s.len() - 1]), (0.0, 3.0));
    assert!(s.contains(&1.0) && s.contains(&2.5));
    assert_eq!(exported.stats().time_offset, -2.0);
    let (rot, pos) = dense_error(&motion, exported.keys(), 5_000, -2.0);
    assert!(rot <= DEFAULT_ROTATION_TOL_RAD && pos <= DEFAULT_POSITION_TOL_REL, "{rot} {pos}");
}

#[test]
fn progress_rises_to_one_and_cancelling_stops_the_export() {
    let motion = DemoMotion::new();
    let mut seen = Vec::new();
    export(&motion, &ExportOptions::default(), &mut |f| {
        seen.push(f);
        true
    })
    .unwrap();
    assert!(seen.len() >= 3, "{seen:?}");
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "progress went backwards: {seen:?}");
    assert_eq!(seen.last(), Some(&1.0));
    assert!(seen.iter().all(|f| (0.0..=1.0).contains(f)));

    let mut calls = 0;
    let err = export(&motion, &ExportOptions::default(), &mut |f| {
        calls += 1;
        f < 0.3
    })
    .unwrap_err();
    assert!(matches!(err, ExportError::Cancelled), "{err}");
    assert_eq!(err.to_string(), "export cancelled");
}

#[test]
fn bad_sources_and_options_give_clear_errors() {
    let nan_at_half = FnSource {
        range: (0.0, 1.0),
        keyframes: vec![],
        size: 1.0,
        pose: |t: f64| Pose {
            rotation: DQuat::IDENTITY,
            translation: DVec3::new(if t == 0.5 { f64::NAN } else { t }, 0.0, 0.0),
        },
    };
    let err = export(&nan_at_half, &ExportOptions::default(), &mut |_| true).unwrap_err();
    assert!(err.to_string().starts_with("non-finite pose at t = 0.5 s"), "{err}");

    let empty = FnSource { range: (2.0, 2.0), keyframes: vec![], size: 1.0, pose: |_| Pose::IDENTITY };
    let err = export(&empty, &ExportOptions::default(), &mut |_| true).unwrap_err();
    assert!(matches!(err, ExportError::EmptyTimeRange { .. }), "{err}");
    assert!(err.to_string().contains("empty time range"), "{err}");

    let outside = FnSource { range: (0.0, 1.0), keyframes: vec![0.5, 1.5], size: 1.0, pose: |_| Pose::IDENTITY };
    let err = export(&outside, &ExportOptions::default(), &mut |_| true).unwrap_err();
    assert_eq!(err.to_string(), "keyframe time t = 1.5 s is outside the time range [0, 1] s");

    let skewed = FnSource {
        range: (0.0, 1.0),
        keyframes: vec![],
        size: 1.0,
        pose: |_| Pose { rotation: DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0), translation: DVec3::ZERO },
    };
    let err = export(&skewed, &ExportOptions::default(), &mut |_| true).unwrap_err();
    assert!(err.to_string().contains("length 2"), "{err}");

    let bad_size = FnSource { range: (0.0, 1.0), keyframes: vec![], size: f64::NAN, pose: |_| Pose::IDENTITY };
    let err = export(&bad_size, &ExportOptions::default(), &mut |_| true).unwrap_err();
    assert!(matches!(err, ExportError::InvalidSceneSize { .. }), "{err}");

    let motion = DemoMotion::new();
    let cases: Vec<(ExportOptions, &str)> = vec![
        (ExportOptions { sampling: Sampling::FixedRate { fps: 0.0 }, ..Default::default() }, "sampling.fps"),
        (
            ExportOptions {
                sampling: Sampling::Adaptive { rotation_tol_rad: -1.0, position_tol_rel: 1e-4 },
                ..Default::default()
            },
            "sampling.rotation_tol_rad",
        ),
        (ExportOptions { cuboid_half_extents: [0.1, 0.0, 0.1], ..Default::default() }, "cuboid_half_extents"),
        (ExportOptions { cuboid_colour: [2.0, 0.0, 0.0, 1.0], ..Default::default() }, "cuboid_colour"),
        (
            ExportOptions {
                trajectories: vec![Trajectory { name: "lonely".into(), points: vec![[0.0; 3]], colour: [1.0; 4] }],
                ..Default::default()
            },
            "trajectory \"lonely\": has 1 point(s)",
        ),
        (
            ExportOptions {
                sampling: Sampling::Adaptive { rotation_tol_rad: 1e-9, position_tol_rel: 1e-9 },
                max_samples: 500,
                ..Default::default()
            },
            "more than 500 samples",
        ),
    ];
    for (opts, needle) in cases {
        let err = export(&motion, &opts, &mut |_| true).unwrap_err();
        assert!(err.to_string().contains(needle), "expected {needle:?} in {err}");
    }
}
