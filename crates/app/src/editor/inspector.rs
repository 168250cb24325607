//! The inspector (right panel): the selected keyframe's time, centre and orientation
//! (quaternion, axis–angle, Euler angles), its derivative data with their sources and "pinned"
//! toggles, the construction's settings (gamma, Algorithm 1, the `U^[3]` rule) and every
//! segment's status with its root choice (a planar or constant segment is named by its kind and
//! has no root to choose).
//!
//! Every field commits only a valid value: the edited project is checked with
//! [`Project::validate`] before it is returned, and a refusal is shown at the field.

use super::document::{Document, kind_meaning, source_name};
use super::fields::{self, FieldBuffers};
use super::keyframes::{repair_by_unpinning, set_root_choice, with_times};
use super::orientation;
use super::theme::{BAD, GOOD, WARN};
use egui::{Color32, Id, RichText, Ui};
use g3motion_solver::prepare::{Source, U3Mode};
use g3motion_solver::special::SegmentKind;
use g3motion_solver::{Keyframe, Project, RootChoice};

/// An edit the inspector asks for: the new project and a description for the status bar.
pub type Edit = Option<(Project, String)>;

fn validated(p: Project) -> Result<Project, String> {
    p.validate().map_err(|e| e.to_string())?;
    Ok(p)
}

/// The project with keyframe `i` replaced by `f(keyframe)`, times made explicit if needed.
fn edit_keyframe(doc: &Document, i: usize, f: impl Fn(&mut Keyframe)) -> Project {
    let mut p = doc.project.clone();
    f(&mut p.keyframes[i]);
    p
}

fn check_project(p: Project) -> Result<(), String> {
    validated(p).map(|_| ())
}

/// Shows the inspector for keyframe `i`; returns an edit.
pub fn ui(ui: &mut Ui, doc: &Document, i: usize, buffers: &mut FieldBuffers) -> Edit {
    let mut edit: Edit = None;
    egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
        egui::CollapsingHeader::new(RichText::new(format!("Keyframe {i}")).strong())
            .id_salt("insp-keyframe")
            .default_open(true)
            .show(ui, |ui| {
                if let Some(e) = keyframe_pose(ui, doc, i, buffers) {
                    edit = Some(e);
                }
            });
        egui::CollapsingHeader::new(RichText::new("Derivative data").strong())
            .id_salt("insp-derivatives")
            .default_open(true)
            .show(ui, |ui| {
                if let Some(e) = derivatives(ui, doc, i, buffers) {
                    edit = Some(e);
                }
            });
        egui::CollapsingHeader::new(RichText::new("Construction").strong())
            .id_salt("insp-construction")
            .default_open(true)
            .show(ui, |ui| {
                if let Some(e) = construction(ui, doc, buffers) {
                    edit = Some(e);
                }
            });
        egui::CollapsingHeader::new(RichText::new("Segments").strong())
            .id_salt("insp-segments")
            .default_open(true)
            .show(ui, |ui| {
                if let Some(e) = segments(ui, doc) {
                    edit = Some(e);
                }
            });
    });
    edit
}

fn keyframe_pose(ui: &mut Ui, doc: &Document, i: usize, buffers: &mut FieldBuffers) -> Edit {
    let mut edit: Edit = None;
    let k = &doc.project.keyframes[i];
    let id = |name: &str| Id::unique(("inspector", i, name.to_string()));
    // Time.
    let t = doc.motion.data().times[doc.knot(i)];
    ui.horizontal(|ui| {
        ui.label("Time (s)");
        if k.time.is_none() {
            ui.label(RichText::new("automatic (centripetal)").weak());
        }
    });
    let check_time = |x: f64| {
        let mut p = with_times(&doc.project, &doc.motion);
        p.keyframes[i].time = Some(x);
        check_project(p)
    };
    if let Some(x) = fields::number(ui, buffers, id("time"), "Time", t, &check_time) {
        let mut p = with_times(&doc.project, &doc.motion);
        p.keyframes[i].time = Some(x);
        edit = Some((p, format!("keyframe {i}: time {x} s")));
    }
    // Centre.
    ui.label("Centre C");
    let check_c = |v: &[f64]| check_project(edit_keyframe(doc, i, |k| k.c = [v[0], v[1], v[2]]));
    if let Some(v) = fields::vector_row(ui, buffers, id("c"), "C", &["x", "y", "z"], &k.c, true, &check_c) {
        edit = Some((edit_keyframe(doc, i, |k| k.c = [v[0], v[1], v[2]]), format!("keyframe {i}: centre")));
    }
    // Orientation.
    ui.add_space(4.0);
    ui.horizontal(|ui| {
        ui.label("Orientation Q (scalar first)");
        let norm = k.q.iter().map(|x| x * x).sum::<f64>().sqrt();
        if (norm - 1.0).abs() > 1e-12
            && ui.small_button("Normalize").on_hover_text(format!("|Q| = {norm:.6}")).clicked()
        {
            let p = edit_keyframe(doc, i, |k| k.q = k.q.map(|x| x / norm));
            edit = Some((p, format!("keyframe {i}: orientation normalised")));
        }
    });
    let check_q = |v: &[f64]| {
        if v.iter().all(|x| *x == 0.0) {
            return Err("the orientation quaternion must not be zero".into());
        }
        check_project(edit_keyframe(doc, i, |k| k.q = [v[0], v[1], v[2], v[3]]))
    };
    if let Some(v) = fields::vector_row(ui, buffers, id("q"), "Q", &["q0", "q1", "q2", "q3"], &k.q, true, &check_q) {
        edit = Some((edit_keyframe(doc, i, |k| k.q = [v[0], v[1], v[2], v[3]]), format!("keyframe {i}: orientation")));
    }
    let norm = k.q.iter().map(|x| x * x).sum::<f64>().sqrt();
    let scaled = |q: [f64; 4]| q.map(|x| x * norm);
    ui.label("Axis–angle (axis, degrees)");
    let (axis, angle) = orientation::axis_angle(k.q);
    let aa = [axis[0], axis[1], axis[2], angle];
    let with_aa = |v: &[f64]| orientation::from_axis_angle([v[0], v[1], v[2]], v[3], k.q).map(scaled);
    let check_aa = |v: &[f64]| {
        let q = with_aa(v)?;
        check_project(edit_keyframe(doc, i, |k| k.q = q))
    };
    if let Some(v) =
        fields::vector_row(ui, buffers, id("aa"), "Axis-angle", &["x", "y", "z", "°"], &aa, true, &check_aa)
        && let Ok(q) = with_aa(&v)
    {
        edit = Some((edit_keyframe(doc, i, |k| k.q = q), format!("keyframe {i}: orientation (axis–angle)")));
    }
    ui.label("Euler angles (°): yaw z, pitch y', roll x''")
        .on_hover_text("Intrinsic Z–Y'–X'': R = Rz(yaw) · Ry(pitch) · Rx(roll) (glam EulerRot::ZYX); z-up world");
    let e = orientation::euler(k.q);
    let with_e = |v: &[f64]| scaled(orientation::from_euler([v[0], v[1], v[2]], k.q));
    let check_e = |v: &[f64]| check_project(edit_keyframe(doc, i, |k| k.q = with_e(v)));
    if let Some(v) =
        fields::vector_row(ui, buffers, id("euler"), "Euler", &["yaw", "pitch", "roll"], &e, true, &check_e)
    {
        edit = Some((edit_keyframe(doc, i, |k| k.q = with_e(&v)), format!("keyframe {i}: orientation (Euler)")));
    }
    if doc.motion.data().flipped[doc.knot(i)] {
        ui.label(RichText::new("Q is negated for <Q_{i-1}, Q_i> >= 0 (Section 3)").weak().small());
    }
    edit
}

/// Which derivative field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Field {
    U,
    U2,
    U3,
    F,
    F2,
    F3,
}

impl Field {
    const ALL: [Field; 6] = [Field::U, Field::U2, Field::U3, Field::F, Field::F2, Field::F3];
    fn name(self) -> &'static str {
        match self {
            Field::U => "U",
            Field::U2 => "U^[2]",
            Field::U3 => "U^[3]",
            Field::F => "f",
            Field::F2 => "f^[2]",
            Field::F3 => "f^[3]",
        }
    }
    fn is_quaternion(self) -> bool {
        matches!(self, Field::U | Field::U2 | Field::U3)
    }
    fn get(self, k: &Keyframe) -> Option<Vec<f64>> {
        match self {
            Field::U => k.u.map(|v| v.to_vec()),
            Field::U2 => k.u2.map(|v| v.to_vec()),
            Field::U3 => k.u3.map(|v| v.to_vec()),
            Field::F => k.f.map(|v| v.to_vec()),
            Field::F2 => k.f2.map(|v| v.to_vec()),
            Field::F3 => k.f3.map(|v| v.to_vec()),
        }
    }
    fn set(self, k: &mut Keyframe, v: Option<&[f64]>) {
        let q = v.map(|v| {
            [v[0], v.get(1).copied().unwrap_or(0.0), v.get(2).copied().unwrap_or(0.0), v.get(3).copied().unwrap_or(0.0)]
        });
        let c = v.map(|v| [v[0], v.get(1).copied().unwrap_or(0.0), v.get(2).copied().unwrap_or(0.0)]);
        match self {
            Field::U => k.u = q,
            Field::U2 => k.u2 = q,
            Field::U3 => k.u3 = q,
            Field::F => k.f = c,
            Field::F2 => k.f2 = c,
            Field::F3 => k.f3 = c,
        }
    }
    /// The value interpolated, in the project's scale.
    fn current(self, doc: &Document, i: usize) -> Vec<f64> {
        let d = doc.motion.data();
        let i = doc.knot(i);
        match self {
            Field::U => d.to_project_scale(i, d.u[i]).to_array().to_vec(),
            Field::U2 => d.to_project_scale(i, d.u2[i]).to_array().to_vec(),
            Field::U3 => d.to_project_scale(i, d.u3[i]).to_array().to_vec(),
            Field::F => d.f[i].to_array().to_vec(),
            Field::F2 => d.f2[i].to_array().to_vec(),
            Field::F3 => d.f3[i].to_array().to_vec(),
        }
    }
    fn source(self, doc: &Document, i: usize) -> Source {
        let s = doc.motion.data().sources[doc.knot(i)];
        match self {
            Field::U => s.u,
            Field::U2 => s.u2,
            Field::U3 => s.u3,
            Field::F => s.f,
            Field::F2 => s.f2,
            Field::F3 => s.f3,
        }
    }
}

fn derivatives(ui: &mut Ui, doc: &Document, i: usize, buffers: &mut FieldBuffers) -> Edit {
    let mut edit: Edit = None;
    ui.label(
        RichText::new("Tick a field to pin it (use the value as given); untick to let it be estimated.").weak().small(),
    );
    let k = &doc.project.keyframes[i];
    for field in Field::ALL {
        let pinned_value = field.get(k);
        let mut pinned = pinned_value.is_some();
        let source = field.source(doc, i);
        let shown = field.current(doc, i);
        ui.horizontal(|ui| {
            let r = ui.checkbox(&mut pinned, field.name()).on_hover_text(format!("Pin {}", field.name()));
            if r.changed() {
                let p = edit_keyframe(doc, i, |k| field.set(k, pinned.then_some(shown.as_slice())));
                let what = if pinned { "pinned" } else { "unpinned (estimated)" };
                edit = Some((p, format!("keyframe {i}: {} {what}", field.name())));
            }
            let colour = match source {
                Source::Given => GOOD,
                Source::Modified => Color32::from_rgb(190, 120, 20),
                Source::Algorithm1 => Color32::from_rgb(70, 90, 200),
                Source::Estimated => Color32::GRAY,
            };
            ui.label(RichText::new(source_name(source)).color(colour).small());
        });
        let names: &[&str] = if field.is_quaternion() { &["0", "1", "2", "3"] } else { &["x", "y", "z"] };
        let values = pinned_value.clone().unwrap_or_else(|| shown.clone());
        let check = |v: &[f64]| check_project(edit_keyframe(doc, i, |k| field.set(k, Some(v))));
        if let Some(v) = fields::vector_row(
            ui,
            buffers,
            Id::unique(("deriv", i, field.name())),
            field.name(),
            names,
            &values,
            pinned,
            &check,
        ) {
            edit = Some((edit_keyframe(doc, i, |k| field.set(k, Some(&v))), format!("keyframe {i}: {}", field.name())));
        }
        if pinned && source == Source::Modified {
            ui.label(RichText::new(format!("interpolated: {}", fmt_vec(&shown))).weak().small());
        }
    }
    edit
}

/// The text with its first letter in upper case.
fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

fn fmt_vec(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("({})", parts.join(", "))
}

fn construction(ui: &mut Ui, doc: &Document, buffers: &mut FieldBuffers) -> Edit {
    let mut edit: Edit = None;
    let p = &doc.project;
    let positive = |x: f64| if x > 0.0 { Ok(()) } else { Err(format!("must be positive, got {x}")) };
    let mut a1 = p.algorithm1;
    if ui
        .checkbox(&mut a1, "Algorithm 1")
        .on_hover_text("Compute U^[3] by Algorithm 1 (keeping pinned ones) and repair (37) by modifying U^[2]")
        .changed()
    {
        edit =
            Some((Project { algorithm1: a1, ..p.clone() }, format!("Algorithm 1 {}", if a1 { "on" } else { "off" })));
    }
    if let Some(e) = &doc.algorithm1_error {
        ui.label(RichText::new(format!("Algorithm 1 could not run: {e}")).color(BAD).small());
    }
    ui.add_enabled_ui(p.algorithm1, |ui| {
        ui.horizontal(|ui| {
            ui.label("U^[3] rule");
            let mut rule = p.u3_rule;
            egui::ComboBox::from_id_salt("u3-rule")
                .selected_text(rule_name(rule))
                .show_ui(ui, |ui| {
                    for r in [U3Mode::Bisector, U3Mode::Nearest, U3Mode::Repair] {
                        ui.selectable_value(&mut rule, r, rule_name(r));
                    }
                })
                .response
                .accessible_name("U^[3] rule")
                .on_hover_text(
                    "Bisector: the paper's rule at distance γ on the bisector. Nearest: move the estimated U^[3] \
                     as little as possible into the regions. Repair: only where a segment fails.",
                );
            if rule != p.u3_rule {
                edit = Some((Project { u3_rule: rule, ..p.clone() }, format!("U^[3] rule: {}", rule_name(rule))));
            }
        });
        ui.label("Gamma (γ)");
        let check = |x: f64| positive(x).and_then(|()| check_project(Project { gamma: x, ..p.clone() }));
        if let Some(x) = fields::number(ui, buffers, Id::unique("gamma"), "Gamma", p.gamma, &check) {
            edit = Some((Project { gamma: x, ..p.clone() }, format!("gamma = {x}")));
        }
        ui.horizontal(|ui| {
            ui.vertical(|ui| {
                ui.label("Last knot distance");
                let check =
                    |x: f64| positive(x).and_then(|()| check_project(Project { last_knot_distance: x, ..p.clone() }));
                if let Some(x) = fields::number(
                    ui,
                    buffers,
                    Id::unique("lastdist"),
                    "Last knot distance",
                    p.last_knot_distance,
                    &check,
                ) {
                    edit = Some((Project { last_knot_distance: x, ..p.clone() }, format!("last knot distance = {x}")));
                }
            });
            ui.vertical(|ui| {
                ui.label("Margin");
                let check = |x: f64| positive(x).and_then(|()| check_project(Project { margin: x, ..p.clone() }));
                if let Some(x) = fields::number(ui, buffers, Id::unique("margin"), "Margin", p.margin, &check) {
                    edit = Some((Project { margin: x, ..p.clone() }, format!("margin = {x}")));
                }
            });
        });
    });
    ui.label("Cuboid half extents");
    let check = |v: &[f64]| {
        if v.iter().any(|x| *x <= 0.0) {
            return Err("half extents must be positive".into());
        }
        Ok(())
    };
    if let Some(v) = fields::vector_row(
        ui,
        buffers,
        Id::unique("half"),
        "Half extents",
        &["x", "y", "z"],
        &p.cuboid_half_extents,
        true,
        &check,
    ) {
        edit = Some((Project { cuboid_half_extents: [v[0], v[1], v[2]], ..p.clone() }, "cuboid size".into()));
    }
    ui.label("Cuboid offset (body frame)");
    if let Some(v) = fields::vector_row(
        ui,
        buffers,
        Id::unique("offset"),
        "Offset",
        &["x", "y", "z"],
        &p.cuboid_offset,
        true,
        &fields::any,
    ) {
        edit = Some((Project { cuboid_offset: [v[0], v[1], v[2]], ..p.clone() }, "cuboid offset".into()));
    }
    edit
}

fn rule_name(r: U3Mode) -> &'static str {
    match r {
        U3Mode::Bisector => "Bisector (paper)",
        U3Mode::Nearest => "Nearest",
        U3Mode::Repair => "Repair",
    }
}

/// The edit of a repair button: the repaired project, or the unchanged one with the reason
/// (shown in the status bar; no undo step, nothing changes).
fn repair_edit(doc: &Document, segments: &[usize]) -> (Project, String) {
    match repair_by_unpinning(&doc.project, segments) {
        Ok(done) => done,
        Err(why) => (doc.project.clone(), format!("repair refused: {why}")),
    }
}

fn segments(ui: &mut Ui, doc: &Document) -> Edit {
    let mut edit: Edit = None;
    let failing = doc.failing_count();
    let low = doc.low_norm_segments();
    if failing == 0 && low.is_empty() {
        ui.label(RichText::new("All segments admissible").color(GOOD));
    } else if failing == 0 {
        ui.label(RichText::new(format!("All segments admissible; |q|² dips on {} of them", low.len())).color(WARN));
    } else {
        ui.label(RichText::new(format!("{failing} of {} segments fail", doc.segments.len())).color(BAD));
        let mut all: Vec<usize> = doc.segments.iter().filter(|s| s.error.is_some()).map(|s| s.interval).collect();
        all.dedup();
        if ui
            .button("Repair all failing segments")
            .on_hover_text(
                "Unpin as few of their keyframes' pinned rotation data (U^[3], then U^[2], then U) as make them \
                 admissible; undo restores them",
            )
            .clicked()
        {
            edit = Some(repair_edit(doc, &all));
        }
    }
    for s in &doc.segments {
        let l = &s.label;
        ui.separator();
        // A planar or constant segment is named by its kind ("Segment 2: planar, admissible").
        let kind = s.kind_name().map_or(String::new(), |k| format!(" {k},"));
        match &s.error {
            None => match low.iter().find(|x| x.0 == s.segment) {
                None => {
                    ui.label(RichText::new(format!("Segment {l}:{kind} admissible")).color(GOOD));
                }
                Some(&(_, r)) => {
                    ui.label(RichText::new(format!("Segment {l}:{kind} admissible, |q|² dips to {r:.1e}")).color(WARN));
                }
            },
            Some(e) => {
                let cond = s.condition.map_or(String::new(), |c| format!(" — {c}"));
                ui.label(RichText::new(format!("Segment {l}:{kind} FAILS{cond}")).color(BAD).strong());
                // The solver's text names the motion's segment; the list names it by its label.
                let e = match e.strip_prefix(&format!("segment {}: ", s.segment)) {
                    Some(rest) => format!("segment {l}: {rest}"),
                    None => e.clone(),
                };
                ui.label(RichText::new(e).color(BAD).small());
                if ui
                    .button(format!("Repair segment {l}"))
                    .on_hover_text(
                        "Unpin as few of its keyframes' pinned rotation data (U^[3], then U^[2], then U) as make \
                         it admissible; undo restores them",
                    )
                    .clicked()
                {
                    edit = Some(repair_edit(doc, &[s.interval]));
                }
            }
        }
        if let Some(meaning) = kind_meaning(s.kind) {
            ui.label(
                RichText::new(format!(
                    "{}: solved without the quartic (21); Theorem 2's regions do not apply",
                    capitalised(meaning)
                ))
                .weak()
                .small(),
            );
        }
        if let Some((t, r)) = s.norm_minimum
            && r < g3motion_solver::solution::NORM_WARNING
        {
            ui.label(
                RichText::new(format!(
                    "Segment {l}: |q|² dips to {r:.1e} at t = {t:.3}: near a pole, the centre and the \
                     trajectories are amplified {:.0e}×",
                    1.0 / r
                ))
                .color(WARN)
                .small(),
            );
        }
        if !s.theorem2_violated.is_empty() {
            ui.label(
                RichText::new(format!("Theorem 2's conditions: {} violated", s.theorem2_violated.join(", ")))
                    .weak()
                    .small(),
            );
        }
        // A planar or constant segment has one solution: there is no root to choose; nor has
        // the half of an interval with an inner knot (the spline's own quartic). The project
        // names root choices by keyframe interval.
        let whole = doc.motion.data().segments_of(s.interval).count() == 1;
        if !whole && doc.project.explicit_root_choice(s.interval).is_some() && s.label.ends_with('a') {
            ui.label(
                RichText::new(format!(
                    "The project's root choice for interval {} is not used: the interval has an inner knot, and \
                     each half is the spline's own quartic",
                    s.interval
                ))
                .weak()
                .small(),
            );
        }
        if !s.candidates.is_empty() && s.kind == SegmentKind::General && whole {
            let l = s.interval;
            let current = doc.project.root_choice(l);
            let text = |c: Option<usize>| match c {
                None => "minimal length (paper)".to_string(),
                Some(k) => s
                    .candidates
                    .get(k)
                    .map_or(format!("root {k}"), |(u, len)| format!("root {k}: u = {u:.4e}, length {len:.4}")),
            };
            let selected = match current {
                RootChoice::Index(k) => Some(k),
                _ => None,
            };
            let mut choice = selected;
            ui.horizontal(|ui| {
                ui.label("Root");
                egui::ComboBox::from_id_salt(("root", l))
                    .selected_text(text(choice))
                    .width(210.0)
                    .show_ui(ui, |ui| {
                        ui.selectable_value(&mut choice, None, text(None));
                        for k in 0..s.candidates.len() {
                            ui.selectable_value(&mut choice, Some(k), text(Some(k)));
                        }
                    })
                    .response
                    .accessible_name(format!("Root of segment {l}"));
            });
            if choice != selected {
                let p = set_root_choice(&doc.project, l, choice.map(RootChoice::Index));
                edit = Some((p, format!("segment {l}: {}", text(choice))));
            }
            if let Some(k) = s.chosen
                && s.candidates.len() > 1
            {
                ui.label(
                    RichText::new(format!("{} admissible roots, using root {k}", s.candidates.len())).weak().small(),
                );
            }
        }
    }
    edit
}
