//! The keyframe list (left panel) and the structural edits of the keyframe sequence.
//!
//! Every edit is a pure function from a project to a new project and the keyframe to select.
//! Conventions:
//! * A project without times gets explicit times first (the playback times the motion uses).
//! * **Add** inserts a keyframe at the playhead with the motion's pose there; at the first or
//!   last keyframe it extends the motion by one segment, continuing the last rotation and
//!   displacement.
//! * **Insert** puts the motion's pose at the middle of the selected keyframe's segment.
//! * **Duplicate** copies the keyframe (pose and pinned data) to the middle of its segment,
//!   turned by 1° about the motion's angular velocity, so that the copy does not make a rest
//!   (equal consecutive orientations are a constant segment, which the copied rotation data
//!   would contradict).
//! * **Move up / down swap the poses and derivative data, not the times**: times stay
//!   increasing, so the keyframe moves one place in the sequence and takes its neighbour's time.
//! * **Delete** keeps at least two keyframes.
//!
//! Root choices of the segments an edit touches are reset to the paper's minimal-length rule.

use super::error::EditError;
use g3motion_solver::prepare::U3Mode;
use g3motion_solver::quat::from_dquat;
use g3motion_solver::{Keyframe, Motion, Project, RootChoice};
use glam::{DQuat, DVec3};

/// A structural edit asked for in the panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyframeAction {
    /// Select keyframe `i`.
    Select(usize),
    /// Add at the playhead.
    Add,
    /// Insert in the middle of the selected keyframe's segment.
    Insert,
    /// Duplicate the selected keyframe.
    Duplicate,
    /// Delete the selected keyframe.
    Delete,
    /// Move the selected keyframe one place earlier.
    MoveUp,
    /// Move it one place later.
    MoveDown,
}

/// The result of an edit: the new project and the keyframe to select.
pub type Edited = Result<(Project, usize), EditError>;

/// The project with explicit times (those of the motion) on every keyframe.
pub fn with_times(project: &Project, motion: &Motion) -> Project {
    let mut p = project.clone();
    if p.keyframes.iter().any(|k| k.time.is_none()) {
        for (k, t) in p.keyframes.iter_mut().zip(&motion.data().keyframe_times()) {
            k.time = Some(*t);
        }
    }
    p
}

fn times(p: &Project) -> Vec<f64> {
    p.keyframes.iter().enumerate().map(|(i, k)| k.time.unwrap_or(i as f64)).collect()
}

fn normalized_choices(p: &mut Project) {
    let segs = p.keyframes.len().saturating_sub(1);
    p.root_choices.resize(segs, None);
}

fn tidy_choices(p: &mut Project) {
    while p.root_choices.last() == Some(&None) {
        p.root_choices.pop();
    }
}

/// Root choices before inserting a keyframe at index `i`.
fn choices_on_insert(p: &mut Project, i: usize) {
    normalized_choices(p);
    let k = p.keyframes.len();
    if i == 0 {
        p.root_choices.insert(0, None);
    } else if i >= k {
        p.root_choices.push(None);
    } else {
        p.root_choices[i - 1] = None;
        p.root_choices.insert(i - 1, None);
    }
}

/// Root choices before deleting keyframe `i`.
fn choices_on_delete(p: &mut Project, i: usize) {
    normalized_choices(p);
    let k = p.keyframes.len();
    if p.root_choices.is_empty() {
        return;
    }
    if i == 0 {
        p.root_choices.remove(0);
    } else if i + 1 >= k {
        p.root_choices.pop();
    } else {
        p.root_choices.remove(i);
        p.root_choices[i - 1] = None;
    }
}

fn keyframe_from_pose(rotation: DQuat, translation: DVec3, time: f64) -> Keyframe {
    let q = from_dquat(rotation.normalize());
    let mut k = Keyframe::pose(q.to_array(), translation.to_array());
    k.time = Some(time);
    k
}

fn unit_rotation(k: &Keyframe) -> DQuat {
    let [q0, q1, q2, q3] = k.q;
    DQuat::from_xyzw(q1, q2, q3, q0).normalize()
}

/// A keyframe continuing the motion beyond keyframe `a` away from keyframe `b`
/// (the rotation and displacement from `b` to `a` applied once more to `a`).
fn extrapolate(a: &Keyframe, b: &Keyframe, time: f64) -> Keyframe {
    let (qa, qb) = (unit_rotation(a), unit_rotation(b));
    let step = qa * qb.inverse();
    let c = DVec3::from_array(a.c) + (DVec3::from_array(a.c) - DVec3::from_array(b.c));
    keyframe_from_pose(step * qa, c, time)
}

/// Adds a keyframe at the playhead `time`.
///
/// # Errors
/// When the motion cannot be evaluated there.
pub fn add_at(project: &Project, motion: &Motion, time: f64) -> Edited {
    let mut p = with_times(project, motion);
    let ts = times(&p);
    let n = ts.len();
    let span = (ts[n - 1] - ts[0]).max(1e-9);
    let eps = 1e-6 * span;
    if !time.is_finite() {
        return Err(EditError::NonFiniteTime);
    }
    if time >= ts[n - 1] - eps {
        let dt = ts[n - 1] - ts[n - 2];
        let k = extrapolate(&p.keyframes[n - 1], &p.keyframes[n - 2], ts[n - 1] + dt);
        choices_on_insert(&mut p, n);
        p.keyframes.push(k);
        tidy_choices(&mut p);
        return Ok((p, n));
    }
    if time <= ts[0] + eps {
        let dt = ts[1] - ts[0];
        let k = extrapolate(&p.keyframes[0], &p.keyframes[1], ts[0] - dt);
        choices_on_insert(&mut p, 0);
        p.keyframes.insert(0, k);
        tidy_choices(&mut p);
        return Ok((p, 0));
    }
    let i = ts.partition_point(|&x| x < time);
    if (ts[i] - time).abs() < eps || (ts[i - 1] - time).abs() < eps {
        return Err(EditError::KeyframeAtPlayhead { keyframe: i, time });
    }
    let pose = motion.pose_at_time(time);
    choices_on_insert(&mut p, i);
    p.keyframes.insert(i, keyframe_from_pose(pose.rotation, pose.translation, time));
    tidy_choices(&mut p);
    Ok((p, i))
}

/// The segment `(a, a + 1)` an edit of keyframe `selected` works on.
fn segment_of(selected: usize, n: usize) -> usize {
    if selected + 1 >= n { n - 2 } else { selected }
}

/// Inserts the motion's pose in the middle of the selected keyframe's segment.
///
/// # Errors
/// Never for a valid project; kept for symmetry.
pub fn insert_between(project: &Project, motion: &Motion, selected: usize) -> Edited {
    let mut p = with_times(project, motion);
    let ts = times(&p);
    let a = segment_of(selected, ts.len());
    let mid = 0.5 * (ts[a] + ts[a + 1]);
    let pose = motion.pose_at_time(mid);
    choices_on_insert(&mut p, a + 1);
    p.keyframes.insert(a + 1, keyframe_from_pose(pose.rotation, pose.translation, mid));
    tidy_choices(&mut p);
    Ok((p, a + 1))
}

/// Duplicates the selected keyframe into the middle of its segment (or beyond the end).
///
/// # Errors
/// Never for a valid project; kept for symmetry.
pub fn duplicate(project: &Project, motion: &Motion, selected: usize) -> Edited {
    let mut p = with_times(project, motion);
    let ts = times(&p);
    let n = ts.len();
    let (at, time) = if selected + 1 < n {
        (selected + 1, 0.5 * (ts[selected] + ts[selected + 1]))
    } else {
        (n, ts[n - 1] + (ts[n - 1] - ts[n - 2]))
    };
    let mut k = p.keyframes[selected].clone();
    k.time = Some(time);
    let omega = motion.pose_velocity_at_time(ts[selected]).angular;
    let axis = if omega.length() > 1e-12 { omega.normalize() } else { DVec3::Z };
    let turn = DQuat::from_axis_angle(axis, 1f64.to_radians());
    let q = from_dquat(turn * unit_rotation(&k));
    let norm = k.q.iter().map(|x| x * x).sum::<f64>().sqrt();
    k.q = (q * norm).to_array();
    choices_on_insert(&mut p, at);
    p.keyframes.insert(at, k);
    tidy_choices(&mut p);
    Ok((p, at))
}

/// Deletes the selected keyframe (at least two remain).
///
/// # Errors
/// When only two keyframes are left.
pub fn delete(project: &Project, selected: usize) -> Edited {
    let n = project.keyframes.len();
    if n <= 2 {
        return Err(EditError::TooFewKeyframes);
    }
    let mut p = project.clone();
    choices_on_delete(&mut p, selected);
    p.keyframes.remove(selected);
    tidy_choices(&mut p);
    Ok((p, selected.min(n - 2)))
}

/// Swaps the poses and derivative data of keyframes `i` and `i + 1`, keeping the times.
fn swap_data(p: &mut Project, i: usize) {
    let (ta, tb) = (p.keyframes[i].time, p.keyframes[i + 1].time);
    p.keyframes.swap(i, i + 1);
    p.keyframes[i].time = ta;
    p.keyframes[i + 1].time = tb;
    normalized_choices(p);
    for l in [i, i + 1, i + 2] {
        if l >= 1
            && let Some(c) = p.root_choices.get_mut(l - 1)
        {
            *c = None;
        }
    }
    tidy_choices(p);
}

/// Moves the selected keyframe one place earlier (swapping poses, keeping times).
///
/// # Errors
/// At the first keyframe.
pub fn move_up(project: &Project, selected: usize) -> Edited {
    if selected == 0 {
        return Err(EditError::FirstCannotMoveUp);
    }
    let mut p = project.clone();
    swap_data(&mut p, selected - 1);
    Ok((p, selected - 1))
}

/// Moves the selected keyframe one place later (swapping poses, keeping times).
///
/// # Errors
/// At the last keyframe.
pub fn move_down(project: &Project, selected: usize) -> Edited {
    if selected + 1 >= project.keyframes.len() {
        return Err(EditError::LastCannotMoveDown);
    }
    let mut p = project.clone();
    swap_data(&mut p, selected);
    Ok((p, selected + 1))
}

/// Which pinned rotation data [`repair_by_unpinning`] releases, in order: `U^[3]`, then `U^[2]`
/// with it, then `U` as well.
const UNPIN_LEVELS: [(&str, [bool; 3]); 3] = [
    ("U^[3]", [false, false, true]),
    ("U^[2] and U^[3]", [false, true, true]),
    ("U, U^[2] and U^[3]", [true, true, true]),
];

/// The explicit repair of segments that fail because of pinned data: at the keyframes of the
/// `segments` (1-based), the fewest pinned rotation data are unpinned — `U^[3]`, then also
/// `U^[2]`, then also `U` — that make every one of them admissible, and Algorithm 1 is turned
/// on in the repair mode if it was off (it then computes only the unpinned `U^[3]`: pinned data
/// elsewhere stay). Nothing else changes; undo restores the pinned values. Returns the project
/// and what was done.
///
/// # Errors
/// When even unpinning all three leaves a segment inadmissible, or nothing is pinned there (the
/// pipeline already repairs unpinned data).
pub fn repair_by_unpinning(project: &Project, segments: &[usize]) -> Result<(Project, String), EditError> {
    let n1 = project.keyframes.len();
    let mut knots: Vec<usize> = segments.iter().flat_map(|&l| [l - 1, l]).filter(|&i| i < n1).collect();
    knots.sort_unstable();
    knots.dedup();
    let names = |v: &[usize]| v.iter().map(usize::to_string).collect::<Vec<_>>().join(", ");
    let segs = names(segments);
    let mut last = project.clone();
    for (what, fields) in UNPIN_LEVELS {
        let mut p = project.clone();
        let mut changed = false;
        for &i in &knots {
            let k = &mut p.keyframes[i];
            for (field, unpin) in [&mut k.u, &mut k.u2, &mut k.u3].into_iter().zip(fields) {
                if unpin && field.is_some() {
                    *field = None;
                    changed = true;
                }
            }
        }
        if !changed {
            continue;
        }
        if !p.algorithm1 {
            p.algorithm1 = true;
            p.u3_rule = U3Mode::Repair;
        }
        let Ok(m) = Motion::new(&p) else { continue };
        let solved = |l: usize| {
            l >= 1
                && l < m.data().keyframe_count()
                && m.data().segments_of(l).all(|s| m.segments().get(s - 1).is_some_and(|s| !s.is_fallback()))
        };
        if segments.iter().all(|&l| solved(l)) {
            let alg = if project.algorithm1 { "" } else { "; Algorithm 1 on (repair mode)" };
            return Ok((p, format!("segments {segs}: unpinned {what} at keyframes {}{alg}", names(&knots))));
        }
        last = p;
    }
    let (segments, keyframes) = (segs, names(&knots));
    if last == *project {
        Err(EditError::NothingPinned { segments, keyframes })
    } else {
        Err(EditError::StillInadmissible { segments, keyframes })
    }
}

/// Sets the root choice of segment `l` (1-based).
pub fn set_root_choice(project: &Project, l: usize, choice: Option<RootChoice>) -> Project {
    let mut p = project.clone();
    normalized_choices(&mut p);
    if let Some(c) = p.root_choices.get_mut(l - 1) {
        *c = choice;
    }
    tidy_choices(&mut p);
    p
}

/// The keyframe list. Returns the action the user asked for.
pub fn panel(
    ui: &mut egui::Ui,
    project: &Project,
    times: &[f64],
    failing: &[bool],
    selected: usize,
) -> Option<KeyframeAction> {
    let mut action = None;
    let n = project.keyframes.len();
    ui.horizontal_wrapped(|ui| {
        if ui.button("Add").on_hover_text("Add a keyframe at the playhead (the motion's pose there)").clicked() {
            action = Some(KeyframeAction::Add);
        }
        if ui.button("Insert").on_hover_text("Insert the motion's midpoint pose into the selected segment").clicked() {
            action = Some(KeyframeAction::Insert);
        }
        if ui.button("Duplicate").on_hover_text("Copy the keyframe into the middle of its segment").clicked() {
            action = Some(KeyframeAction::Duplicate);
        }
    });
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(n > 2, egui::Button::new("Delete"))
            .on_hover_text("Delete (Del); two keyframes remain at least")
            .clicked()
        {
            action = Some(KeyframeAction::Delete);
        }
        if ui
            .add_enabled(selected > 0, egui::Button::new("Move up"))
            .on_hover_text("Swap pose and data with the previous keyframe (times stay)")
            .clicked()
        {
            action = Some(KeyframeAction::MoveUp);
        }
        if ui
            .add_enabled(selected + 1 < n, egui::Button::new("Move down"))
            .on_hover_text("Swap pose and data with the next keyframe (times stay)")
            .clicked()
        {
            action = Some(KeyframeAction::MoveDown);
        }
    });
    ui.separator();
    egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
        for i in 0..n {
            let bad =
                (i > 0 && failing.get(i - 1).copied().unwrap_or(false)) || failing.get(i).copied().unwrap_or(false);
            let t = times.get(i).copied().unwrap_or(i as f64);
            let pinned = {
                let k = &project.keyframes[i];
                [k.u.is_some(), k.u2.is_some(), k.u3.is_some(), k.f.is_some(), k.f2.is_some(), k.f3.is_some()]
                    .iter()
                    .filter(|x| **x)
                    .count()
            };
            let mut text = egui::RichText::new(format!("Key {i:<3}{t:>9.3} s")).monospace();
            if bad {
                text = text.color(egui::Color32::from_rgb(200, 30, 30));
            }
            let r = ui.add_sized([ui.available_width(), 20.0], egui::Button::selectable(i == selected, text));
            let r = r.on_hover_text(format!(
                "{pinned} of 6 derivative fields pinned{}",
                if bad { "; an adjacent segment fails" } else { "" }
            ));
            if r.clicked() {
                action = Some(KeyframeAction::Select(i));
            }
        }
    });
    action
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> (Project, Motion) {
        let p = Project::from_json(crate::editor::examples::EXAMPLES[1].json).unwrap();
        let m = Motion::new(&p).unwrap();
        (p, m)
    }

    #[test]
    fn add_insert_duplicate_delete_keep_times_increasing() {
        let (p, m) = example();
        let n = p.keyframes.len();
        let (q, i) = add_at(&p, &m, 1.5).unwrap();
        assert_eq!((q.keyframes.len(), i), (n + 1, 2));
        assert!(Motion::new(&q).is_ok());
        let (q, i) = add_at(&p, &m, 100.0).unwrap();
        assert_eq!(i, n);
        assert!(Motion::new(&q).is_ok(), "{:?}", Motion::new(&q).err());
        let (q, i) = insert_between(&p, &m, 0).unwrap();
        assert_eq!(i, 1);
        assert_eq!(q.keyframes[1].time, Some(0.5));
        let (q, _) = duplicate(&p, &m, 2).unwrap();
        assert!(Motion::new(&q).is_ok());
        let (q, i) = delete(&p, n - 1).unwrap();
        assert_eq!((q.keyframes.len(), i), (n - 1, n - 2));
        let two = Project { keyframes: p.keyframes[..2].to_vec(), ..p.clone() };
        assert!(delete(&two, 0).is_err());
    }

    #[test]
    fn move_swaps_poses_not_times() {
        let (p, _) = example();
        let (q, i) = move_down(&p, 1).unwrap();
        assert_eq!(i, 2);
        assert_eq!(q.keyframes[2].q, p.keyframes[1].q);
        assert_eq!(q.keyframes[2].time, p.keyframes[2].time);
        assert!(move_up(&p, 0).is_err());
    }

    #[test]
    fn root_choices_follow_segments() {
        let (mut p, m) = example();
        p.root_choices = vec![None, Some(RootChoice::Index(0)), None, Some(RootChoice::Index(0))];
        let (q, _) = insert_between(&p, &m, 1).unwrap();
        assert_eq!(q.root_choices, vec![None, None, None, None, Some(RootChoice::Index(0))]);
        let (q, _) = delete(&p, 5).unwrap();
        assert_eq!(q.root_choices, p.root_choices);
        let (q, _) = delete(&p, 2).unwrap();
        assert_eq!(q.root_choices, vec![None, None, Some(RootChoice::Index(0))]);
    }
}
