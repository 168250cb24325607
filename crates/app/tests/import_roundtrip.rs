//! Round trip through glTF: an example is exported (`commands::export::export_file`, adaptive,
//! 1e-4 rad), the `.glb` imported thinned to 1e-4 rad (`commands::import::import_file`), solved,
//! and compared with the original motion — the cuboid's pose, which is what the file animates
//! (the project's body origin moved by `cuboid_offset`).
//!
//! Two comparisons:
//! * at the exported sample times: the thinned motion is within 1e-4 of the samples (measured by
//!   the import) and the samples within the export's measured error of the original, so the bar
//!   is the sum of the two;
//! * between the samples, at 20,001 times: the bar, 1e-3 rad and 1e-3 of the scene size,
//!   for Examples 1, 2 and 3.
//!
//! Example 3 is the hard one. Its time map (Algorithm 1, gamma = 1200) makes the body spin up at
//! its keyframes (5.7 rad/s at t = 0 against 0.78 at t = 0.1; 2.26 at t = 4 against 0.37 at
//! t = 4.1), so slerp needs samples 1 ms apart there and up to 62.5 ms apart between. The spline the import's G^3 motion comes from interpolates the samples
//! with a mode that alternates from interval to interval and does not decay, of size `a h^2` in an
//! interval of length `h`. The speed spikes excite it, and in the wide intervals it grew to
//! 4.8e-3 rad with every sample a keyframe, and 4.73e-3 rad (3.93e-3 of the scene) thinned,
//! against 1e-4 at the samples. Since the export checks its own re-import and adds samples where
//! that leaves the tolerance (`commands::export`, module documentation), the file has 1,191
//! samples instead of 461, and the thinned import keeps 1,159 of them. Measured here: 1.77e-4 rad
//! and 1.04e-4 of the scene between the samples, 9.6e-5 rad at them.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

use g3motion::commands::export::{Exported, Extras, Rate, Timing, export_file};
use g3motion::commands::import::{ImportSettings, Imported, import_file};
use g3motion_solver::thinning::rotation_error;
use g3motion_solver::{Motion, Project};
use glam::DVec3;
use std::path::Path;
use std::sync::OnceLock;

struct RoundTrip {
    imported: Imported,
    exported: Exported,
    /// Largest errors against the original at the sample times (rotation, position / scene
    /// size) and at 20,001 times (the same, and the time of the rotation's).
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
    let exported = export_file(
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
        at_samples: (at_samples.0, at_samples.1 / size),
        between: (between.0, between.1 / size, between.2),
        imported,
        exported,
    };
    let reimport = rt.exported.reimport.as_ref().unwrap();
    eprintln!(
        "{name}: export {} samples ({} from the sampler, {} rounds for the re-import; its check {:.2e} rad, {:.2e} of \
         the scene) -> {} keyframes in {} solves, {:.2} s; at the samples {:.2e} rad, {:.2e} of the scene; between \
         them {:.2e} rad (t = {:.4} s), {:.2e} of the scene (scene size {:.3})",
        rt.imported.samples,
        reimport.sampler_samples,
        reimport.rounds,
        reimport.rotation_rad,
        reimport.position / rt.exported.stats.scene_size,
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

/// Example 3's round trip, made once for the tests that look at it (the thinning takes about a
/// minute in a debug build).
fn example3() -> &'static RoundTrip {
    static RT: OnceLock<RoundTrip> = OnceLock::new();
    RT.get_or_init(|| round_trip("example3"))
}

#[test]
fn example3_round_trip_meets_the_tolerances_at_the_samples() {
    let rt = example3();
    let fit = &rt.imported.fit;
    assert!(fit.within_tolerance && fit.all_admissible, "{fit:?}");
    assert!(fit.keyframes.len() < rt.imported.samples, "no keyframe was dropped");
    let size = rt.imported.scene_size;
    let st = &rt.exported.stats;
    // Thinning (1e-4) plus the export's own error, each measured, plus f32 storage (1e-6).
    assert!(rt.at_samples.0 <= 1e-4 + st.max_rotation_error_rad + 1e-6, "rotation {:.2e} rad", rt.at_samples.0);
    assert!(
        rt.at_samples.1 <= 1e-4 + st.max_position_error / size + 1e-6,
        "position {:.2e} of the scene",
        rt.at_samples.1
    );
}

/// Example 3 between the samples: the bar, 1e-3 rad and 1e-3 of the scene (module
/// documentation). The export's re-import check converged, with every interval within the
/// tolerance: the file's samples carry the motion for the G^3 re-import, not only for slerp.
/// (Before the spline estimator's inner knots, the re-import needed 730 samples more than the
/// sampler's 461; now the sampler's own are enough, and the file holds exactly those.)
#[test]
fn example3_round_trip_within_1e3_between_the_samples() {
    let rt = example3();
    let reimport = rt.exported.reimport.as_ref().unwrap();
    assert!(reimport.converged && reimport.within_tolerance(), "{reimport:?}");
    assert!(rt.imported.samples >= reimport.sampler_samples, "{reimport:?}");
    assert!(rt.between.0 <= 1e-3, "rotation {:.2e} rad at t = {} s", rt.between.0, rt.between.2);
    assert!(rt.between.1 <= 1e-3, "position {:.2e} of the scene", rt.between.1);
}

#[test]
fn examples_1_and_2_round_trip_within_1e3_between_the_samples() {
    for name in ["example1", "example2"] {
        let rt = round_trip(name);
        assert!(rt.between.0 <= 1e-3, "{name}: rotation {:.2e} rad at t = {} s", rt.between.0, rt.between.2);
        assert!(rt.between.1 <= 1e-3, "{name}: position {:.2e} of the scene", rt.between.1);
    }
}
