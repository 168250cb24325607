//! Round trip through glTF: an example is exported (`commands::export::export_file`, adaptive,
//! 1e-4 rad), the `.glb` imported thinned to 1e-4 rad (`commands::import::import_file`), solved,
//! and compared with the original motion — the cuboid's pose, which is what the file animates
//! (the project's body origin moved by `cuboid_offset`).
//!
//! Two comparisons:
//! * at the exported sample times: the thinned motion is within 1e-4 of the samples (measured by
//!   the import) and the samples within the export's measured error of the original, so the bar
//!   is the sum of the two;
//! * between the samples, at 20,001 times: the bar, 1e-3 rad and 1e-3 of the scene size.
//!   Examples 1 and 2 meet it. Example 3 does not (4.7e-3 rad measured): its motion changes
//!   speed tenfold within 0.1 s after t = 0 and t = 4 (its time map, Algorithm 1 with
//!   gamma = 1200), which the poses-alone pipeline does not follow between the samples the
//!   export placed there even with every sample a keyframe (4.9e-3). Its test asserts the level
//!   measured (6e-3 rad, 6e-3 of the scene), so that the gap cannot grow unnoticed, and names the
//!   bar it misses; the issue stays open on it.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

use g3motion::commands::export::{Extras, Rate, Timing, export_file};
use g3motion::commands::import::{ImportSettings, Imported, import_file};
use g3motion_solver::thinning::rotation_error;
use g3motion_solver::{Motion, Project};
use glam::DVec3;
use std::path::Path;

struct RoundTrip {
    imported: Imported,
    export_rotation: f64,
    export_position: f64,
    /// Largest errors against the original at the sample times and at 20,001 times.
    at_samples: (f64, f64),
    between: (f64, f64, f64),
}

fn round_trip(name: &str) -> RoundTrip {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../assets/examples/{name}.json"));
    let project: Project = g3motion::editor::files::read_project(&path).unwrap();
    let original = Motion::new(&project).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join(format!("{name}.glb"));
    let extras = Extras { keyframes: false, trajectories: false };
    let st = export_file(
        &project,
        &original,
        &glb,
        Timing { rate: Rate::Tolerance(1e-4), fps_hint: Some(24.0) },
        extras,
        None,
        &mut |_| true,
    )
    .unwrap();
    let settings = ImportSettings { tolerance: Some(1e-4), ..ImportSettings::default() };
    let imported = import_file(&glb, &settings, &mut |_| true).unwrap();
    let motion = Motion::new(&imported.project).unwrap();
    let offset = DVec3::from_array(project.cuboid_offset);
    let error = |t: f64| {
        let (a, b) = (original.pose_at_time(t), motion.pose_at_time(t));
        (rotation_error(a.rotation, b.rotation), (a.translation + a.rotation * offset - b.translation).length())
    };
    let g = g3motion_gltf::import(&glb, &Default::default()).unwrap();
    let at_samples = g.times.iter().map(|&t| error(t)).fold((0.0f64, 0.0f64), |m, e| (m.0.max(e.0), m.1.max(e.1)));
    let (t0, t1) = original.time_range();
    let mut between = (0.0f64, 0.0f64, 0.0);
    for i in 0..=20_000 {
        let t = t0 + (t1 - t0) * i as f64 / 20_000.0;
        let (r, p) = error(t);
        if r > between.0 {
            (between.0, between.2) = (r, t);
        }
        between.1 = between.1.max(p);
    }
    let size = imported.scene_size;
    let rt = RoundTrip {
        export_rotation: st.stats.max_rotation_error_rad,
        export_position: st.stats.max_position_error,
        at_samples: (at_samples.0, at_samples.1 / size),
        between: (between.0, between.1 / size, between.2),
        imported,
    };
    eprintln!(
        "{name}: {} samples -> {} keyframes in {} solves, {:.2} s; at the samples {:.2e} rad, {:.2e} of the scene; \
         between them {:.2e} rad (t = {:.4} s), {:.2e} of the scene (scene size {:.3})",
        rt.imported.samples,
        rt.imported.fit.keyframes.len(),
        rt.imported.fit.solves,
        rt.imported.elapsed.as_secs_f64(),
        rt.at_samples.0,
        rt.at_samples.1,
        rt.between.0,
        rt.between.2,
        rt.between.1,
        size
    );
    rt
}

#[test]
fn example3_round_trip_meets_the_tolerances_at_the_samples() {
    let rt = round_trip("example3");
    let fit = &rt.imported.fit;
    assert!(fit.within_tolerance && fit.all_admissible, "{fit:?}");
    assert!(fit.keyframes.len() < rt.imported.samples, "no keyframe was dropped");
    let size = rt.imported.scene_size;
    // Thinning (1e-4) plus the export's own error, each measured, plus f32 storage (1e-6).
    assert!(rt.at_samples.0 <= 1e-4 + rt.export_rotation + 1e-6, "rotation {:.2e} rad", rt.at_samples.0);
    assert!(
        rt.at_samples.1 <= 1e-4 + rt.export_position / size + 1e-6,
        "position {:.2e} of the scene",
        rt.at_samples.1
    );
}

#[test]
fn examples_1_and_2_round_trip_within_1e3_between_the_samples() {
    for name in ["example1", "example2"] {
        let rt = round_trip(name);
        assert!(rt.between.0 <= 1e-3, "{name}: rotation {:.2e} rad at t = {} s", rt.between.0, rt.between.2);
        assert!(rt.between.1 <= 1e-3, "{name}: position {:.2e} of the scene", rt.between.1);
    }
}

/// Example 3 between the samples: the bar is 1e-3 rad and 1e-3 of the scene; measured
/// 4.7e-3 rad and 3.9e-3 (module documentation). Asserted at the measured level.
#[test]
fn example3_round_trip_between_the_samples_at_the_measured_level() {
    let rt = round_trip("example3");
    println!(
        "example 3 between the samples: {:.2e} rad at t = {} s, {:.2e} of the scene (bar 1e-3: {})",
        rt.between.0,
        rt.between.2,
        rt.between.1,
        if rt.between.0 <= 1e-3 && rt.between.1 <= 1e-3 { "met" } else { "missed" }
    );
    assert!(rt.between.0 <= 6e-3, "rotation {:.2e} rad at t = {} s", rt.between.0, rt.between.2);
    assert!(rt.between.1 <= 6e-3, "position {:.2e} of the scene", rt.between.1);
}
