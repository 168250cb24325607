//! Segment kinds in the editor: the turntable (opened from the Examples menu) and the door and
//! slide are planar everywhere and admissible, named "planar" in the segment list and the status
//! bar, with an explanation instead of a Fig. 1 region; a project with a rest (two equal
//! consecutive orientations) opens admissible with a "constant (rest)" segment, and pauses around
//! turns about changing axes with "into/out of a rest" segments.

mod editor_common;

use editor_common::{config, harness};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use g3motion::editor::EditorApp;
use g3motion::editor::examples::{DOOR_AND_SLIDE, EXAMPLES, TURNTABLE};
use g3motion_solver::special::SegmentKind;

/// Nothing on screen is a failure badge or a non-finite number.
fn assert_nothing_fails_or_is_nan(h: &Harness<'_, EditorApp>, what: &str) {
    for bad in ["FAILS", " fail", "NaN", "inf"] {
        let hits: Vec<String> = h.query_all_by_label_contains(bad).filter_map(|n| n.accesskit_node().label()).collect();
        assert!(hits.is_empty(), "{what}: {bad:?} on screen: {hits:?}");
    }
}

/// Selects every knot in turn (so the Fig. 1 panel draws each one): it explains why there is no
/// region at a knot of a planar or constant segment, and nothing fails or shows NaN.
fn visit_every_knot(h: &mut Harness<'_, EditorApp>, what: &str) {
    for k in 0..h.state().document().keyframe_count() {
        h.state_mut().select(k);
        h.run_steps(2);
        assert!(h.state().document().region(k).is_none(), "{what}: knot {k} has a region");
        assert!(h.state().beta_point_screen_pos().is_none(), "{what}: knot {k}: a point is drawn");
        let notes = h.state().document().knot_notes(k);
        assert!(!notes.is_empty(), "{what}: knot {k}: no note");
        for note in notes {
            assert!(h.query_by_label(&note).is_some(), "{what}: knot {k}: {note} not shown");
        }
        assert!(h.query_by_label(&format!("Knot {k}: no region of Theorem 2")).is_some(), "{what}: knot {k}");
        assert_nothing_fails_or_is_nan(h, &format!("{what}, knot {k}"));
    }
}

#[test]
fn turntable_from_the_examples_menu_is_planar_and_admissible() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.get_by_label("Examples").click();
    h.run_steps(2);
    h.get_by_label(EXAMPLES[TURNTABLE].title).click();
    h.run_steps(3);
    assert_eq!(h.state().project().name, "Turntable: 90° a second about z");
    let doc = h.state().document();
    assert_eq!(doc.segments.len(), 4);
    assert_eq!(doc.failing_count(), 0);
    for s in &doc.segments {
        assert_eq!(s.kind, SegmentKind::Planar, "segment {}", s.segment);
        assert!(s.error.is_none(), "segment {}: {:?}", s.segment, s.error);
    }
    // The segment list names the kind, in the admissible colour (no failure badge anywhere).
    for l in 1..=4 {
        assert!(h.query_by_label(&format!("Segment {l}: planar, admissible")).is_some(), "segment {l}");
    }
    assert!(h.query_all_by_label_contains("planar").count() >= 4);
    // No root to choose for a planar segment.
    assert!(h.query_all_by_label_contains("Root of segment").next().is_none());
    // The status bar counts the kinds.
    assert!(h.query_by_label("all segments admissible (4 planar)").is_some());
    assert_nothing_fails_or_is_nan(&h, "turntable");
    // Fig. 1 at knot 0: the explanation instead of a region.
    assert_eq!(
        h.state().document().knot_notes(0),
        ["segment 1 is planar (a turn about one axis): no region of Theorem 2 is needed, it is admissible"]
    );
    visit_every_knot(&mut h, "turntable");
    // A drag in the Fig. 1 panel's place does nothing (there is no point), and the API refuses.
    assert!(h.state_mut().set_beta_point(1, [0.0, 0.0]).is_err());
    assert!(!h.state().is_dirty());
}

#[test]
fn door_and_slide_is_planar_and_admissible() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().load_example(DOOR_AND_SLIDE);
    h.run_steps(3);
    let doc = h.state().document();
    assert!(doc.segments.iter().all(|s| s.kind == SegmentKind::Planar && s.error.is_none()));
    let n = doc.segments.len();
    assert!(h.query_by_label(&format!("all segments admissible ({n} planar)")).is_some());
    visit_every_knot(&mut h, "door and slide");
}

#[test]
fn a_rest_opens_admissible_with_a_constant_segment() {
    let dir = tempfile::tempdir().unwrap();
    // Keyframes 0 and 1 have the same orientation (a rest while the centre moves on), then two
    // quarter turns about z.
    let path = dir.path().join("rest.json");
    std::fs::write(
        &path,
        r#"{"name": "rest, then a turn", "keyframes": [
            {"time": 0, "q": [1, 0, 0, 0], "c": [0, 0, 0]},
            {"time": 1, "q": [1, 0, 0, 0], "c": [1, 0, 0]},
            {"time": 2, "q": [0.7071067811865476, 0, 0, 0.7071067811865475], "c": [2, 0, 0]},
            {"time": 3, "q": [0, 0, 0, 1], "c": [3, 0, 0]}
        ]}"#,
    )
    .unwrap();
    let mut h = harness(config(dir.path()));
    let before = h.state().document().revision;
    h.state_mut().open_path(&path).expect("a rest is not an input error");
    // A new document's revision is past the old one's (the caches of the viewport and the
    // motion plots are keyed by it).
    assert!(h.state().document().revision > before);
    h.run_steps(3);
    assert!(h.state().dialog().is_none());
    assert_eq!(h.state().path(), Some(path.as_path()));
    let doc = h.state().document();
    assert_eq!(doc.failing_count(), 0);
    assert_eq!(doc.segments[0].kind, SegmentKind::Constant);
    assert!(doc.segments.iter().all(|s| s.error.is_none()));
    assert!(h.query_by_label("Segment 1: constant (rest), admissible").is_some());
    let summary = doc.kinds_summary().unwrap();
    assert!(summary.contains("1 constant (rest)"), "{summary}");
    assert!(h.query_by_label(&format!("all segments admissible ({summary})")).is_some(), "{summary}");
    assert_nothing_fails_or_is_nan(&h, "rest");
    // Knots 0 and 1 touch the rest: the Fig. 1 panel says so.
    for k in [0, 1] {
        h.state_mut().select(k);
        h.run_steps(2);
        let note = h.state().document().knot_notes(k)[0].clone();
        assert_eq!(
            note,
            "segment 1 is constant (a rest, no rotation): no region of Theorem 2 is needed, it is admissible"
        );
        assert!(h.query_by_label(&note).is_some(), "knot {k}");
    }
}

#[test]
fn a_rest_with_rotation_data_fails_and_names_its_kind() {
    let dir = tempfile::tempdir().unwrap();
    // U pinned at keyframe 0 of a rest: (3) cannot hold. The failure is red and names the kind.
    let path = dir.path().join("rest-turning.json");
    std::fs::write(
        &path,
        r#"{"keyframes": [{"q": [1, 0, 0, 0], "u": [0, 0, 0, 0.5]}, {"q": [1, 0, 0, 0], "c": [1, 0, 0]},
            {"q": [0.7071067811865476, 0, 0, 0.7071067811865475], "c": [2, 0, 0]}]}"#,
    )
    .unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().open_path(&path).unwrap();
    h.run_steps(3);
    let doc = h.state().document();
    assert_eq!(doc.failing_count(), 1);
    assert_eq!(doc.segments[0].condition, Some("(3)"));
    assert_eq!(doc.failing_summary(), "1 constant (3)");
    assert!(h.query_by_label("Segment 1: constant (rest), FAILS — (3)").is_some());
    // The turn out of the rest, in three planar pieces (inner knots, `orientation_rests.rs`).
    for piece in ["2a", "2b", "2c"] {
        assert!(h.query_by_label(&format!("Segment {piece}: planar, admissible")).is_some(), "{piece}");
    }
    assert!(h.query_by_label("segment 1 constant (3) fails").is_some());
    let note = &h.state().document().knot_notes(0)[0];
    assert!(
        note.starts_with(
            "segment 1 is constant (a rest, no rotation): Theorem 2 does not apply to it; it fails: condition (3)"
        ),
        "{note}"
    );
}

/// A segment whose `|q|^2` dips is a warning in the segment list and the status bar, never
/// green: the rigid body of Euler's equations at 33 keyframes with the log-map estimator and
/// Algorithm 1 dips to about 0.06 (the default, the spline estimator, does not).
#[test]
fn a_dip_of_the_norm_is_a_warning_not_green() {
    use g3motion_solver::Estimator;
    use g3motion_solver::examples::TorqueFreeBody;
    let dir = tempfile::tempdir().unwrap();
    let body = TorqueFreeBody::new(256, 1.0 / 64.0);
    let path = dir.path().join("tumble.json");
    let mut project = body.project(8);
    project.name = "tumble, log map".into();
    project.estimator = Estimator::LogMap;
    std::fs::write(&path, project.to_json().unwrap()).unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().open_path(&path).unwrap();
    h.run_steps(3);
    let doc = h.state().document();
    assert_eq!(doc.failing_count(), 0);
    let low = doc.low_norm_segments();
    assert!(!low.is_empty(), "the log-map tumble no longer dips: pick another project");
    let summary = doc.low_norm_summary().unwrap();
    assert!(h.query_by_label("all segments admissible").is_none(), "green despite {summary}");
    assert!(h.query_by_label(&format!("all segments admissible, but {summary}")).is_some(), "{summary}");
    let (l, r) = low[0];
    assert!(h.query_by_label(&format!("Segment {l}: admissible, |q|² dips to {r:.1e}")).is_some(), "segment {l}");
    // The default estimator on the same poses: green, nothing dips.
    project.estimator = Estimator::Spline;
    std::fs::write(&path, project.to_json().unwrap()).unwrap();
    h.state_mut().open_path(&path).unwrap();
    h.run_steps(3);
    assert!(h.state().document().low_norm_segments().is_empty());
    assert!(h.query_by_label("all segments admissible").is_some());
}

/// Example 1 as given pins every datum, and segment 3 fails (21). The segment's repair button
/// unpins as little as needed (its keyframes' U^[3], with Algorithm 1 turned on in the repair
/// mode to compute them), the segment becomes admissible, every other pinned datum stays, and
/// undo restores the project.
#[test]
fn repair_button_unpins_only_what_segment_3_of_example_1_needs() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().load_example(0);
    h.run_steps(3);
    let before = h.state().project().clone();
    assert!(before.name.starts_with("Example 1"), "{}", before.name);
    assert!(h.state().document().segments[2].error.is_some(), "segment 3 of Example 1 no longer fails");
    h.get_by_label("Repair segment 3").scroll_to_me();
    h.run_steps(2);
    h.get_by_label("Repair segment 3").click_accesskit();
    h.run_steps(3);
    let after = h.state().project().clone();
    assert!(after != before, "the repair did nothing: {:?}", h.state().message());
    assert!(h.state().document().segments[2].error.is_none(), "segment 3 still fails");
    assert_eq!(h.state().document().failing_count(), 0);
    for (i, (a, b)) in before.keyframes.iter().zip(&after.keyframes).enumerate() {
        assert_eq!(
            (a.q, a.c, a.u, a.f, a.f2, a.f3),
            (b.q, b.c, b.u, b.f, b.f2, b.f3),
            "keyframe {i}: pose or velocity changed"
        );
        if i == 2 || i == 3 {
            assert!(b.u3.is_none(), "keyframe {i}: U^[3] still pinned");
        } else {
            assert_eq!((a.u2, a.u3), (b.u2, b.u3), "keyframe {i}: pinned curvature data changed");
        }
    }
    assert!(after.algorithm1);
    // The status bar says what was done.
    assert!(h.query_all_by_label_contains("unpinned U^[3] at keyframes 2, 3").next().is_some());
    // One undo step restores the pinned data.
    h.state_mut().undo();
    h.run_steps(2);
    assert_eq!(h.state().project(), &before);
}

/// A pause at each end of turns about three different axes (the whole body at rest: centre
/// and orientation). The turns into and out of the pauses are "into/out of a rest" segments, the
/// turn between them general; everything is admissible, the Fig. 1 panel explains the knots of
/// the rest segments, and nothing on screen fails or is not a number.
#[test]
fn pauses_around_turns_about_changing_axes_open_admissible() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pauses.json");
    std::fs::write(
        &path,
        r#"{"keyframes": [
            {"time": 0, "q": [1, 0, 0, 0]},
            {"time": 1, "q": [1, 0, 0, 0]},
            {"time": 2, "q": [0.9238795325112867, 0, 0, 0.3826834323650898]},
            {"time": 3, "q": [0.8535533905932737, 0.3535533905932738, -0.1464466094067262, 0.3535533905932738]},
            {"time": 4, "q": [0.8446231986207332, 0.4619397662556434, 0.1913417161825449, 0.1913417161825449]},
            {"time": 5, "q": [0.8446231986207332, 0.4619397662556434, 0.1913417161825449, 0.1913417161825449]}
        ]}"#,
    )
    .unwrap();
    let mut h = harness(config(dir.path()));
    h.state_mut().open_path(&path).unwrap();
    h.run_steps(3);
    let doc = h.state().document();
    assert_eq!(doc.failing_count(), 0);
    let kinds: Vec<SegmentKind> = doc.segments.iter().map(|s| s.kind).collect();
    use SegmentKind::{Constant, General, RestEnd};
    assert_eq!(kinds, vec![Constant, RestEnd, General, RestEnd, Constant]);
    for (l, name) in [(2, "into/out of a rest"), (3, ""), (4, "into/out of a rest")] {
        let label = if name.is_empty() {
            format!("Segment {l}: admissible")
        } else {
            format!("Segment {l}: {name}, admissible")
        };
        assert!(h.query_by_label(&label).is_some(), "{label}");
    }
    let summary = doc.kinds_summary().unwrap();
    assert!(summary.contains("2 into/out of a rest"), "{summary}");
    assert_nothing_fails_or_is_nan(&h, "pauses");
    // Knot 1 (the first pause's end) touches the constant segment and the turn out of it.
    h.state_mut().select(1);
    h.run_steps(2);
    let notes = h.state().document().knot_notes(1);
    assert_eq!(notes.len(), 2, "{notes:?}");
    assert!(
        notes[1]
            == "segment 2 is a turn out of or into a rest (the frame (6) is singular at the rest): no region of Theorem 2 \
                is needed, it is admissible",
        "{notes:?}"
    );
    for note in &notes {
        assert!(h.query_by_label(note).is_some(), "{note}");
    }
    assert_nothing_fails_or_is_nan(&h, "pauses, knot 1");
}
