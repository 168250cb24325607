//! Sampling: tolerance met when checked densely, keyframes kept, sign continuity, fixed rate,
//! convergence reporting, errors, progress and cancellation.

mod common;

use common::{Canonical, FnSource, dense_error, key_rotation};
use g3motion_gltf::demo::DemoMotion;
use g3motion_gltf::{
    DEFAULT_POSITION_TOL_REL, DEFAULT_ROTATION_TOL_RAD, DQuat, DVec3, ExportError, ExportOptions, Key, Pose,
    PoseSource, Sampling, TimeOrigin, Trajectory, export,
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
    let exported = export_ok(&jump, &ExportOptions::default());
    let stats = exported.stats();
    assert!(!stats.converged);
    assert_eq!(stats.unconverged_intervals, 1);
    assert!(stats.max_rotation_error_rad > 0.1, "{stats:?}");
    assert!((stats.max_rotation_error_time - 0.7).abs() < 1e-5, "{stats:?}");
    // Refinement stopped at the f32 time resolution, not at a huge sample count.
    assert!(stats.sample_count < 100, "{stats:?}");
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
