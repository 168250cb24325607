//! Undo and redo of project edits.
//!
//! Every committed edit pushes the project as it was before. A continuous edit (a gizmo or
//! Fig. 1 drag) is coalesced into one step: [`History::begin`] keeps the project from before
//! the drag, [`History::end`] pushes it once on release if the drag changed anything.

use g3motion_solver::Project;

/// How many steps are kept.
pub const LIMIT: usize = 256;

/// The undo and redo stacks.
#[derive(Default, Debug, Clone)]
pub struct History {
    undo: Vec<Project>,
    redo: Vec<Project>,
    pending: Option<Project>,
}

impl History {
    /// Records `before`, the project before a discrete edit; clears redo.
    pub fn push(&mut self, before: Project) {
        if self.undo.last() == Some(&before) {
            return;
        }
        self.undo.push(before);
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Starts a continuous edit from `before` (ignored if one is in progress).
    pub fn begin(&mut self, before: &Project) {
        if self.pending.is_none() {
            self.pending = Some(before.clone());
        }
    }

    /// Whether a continuous edit is in progress.
    pub fn in_progress(&self) -> bool {
        self.pending.is_some()
    }

    /// Ends a continuous edit: one step if `current` differs from the project at its start.
    pub fn end(&mut self, current: &Project) {
        if let Some(before) = self.pending.take()
            && &before != current
        {
            self.push(before);
        }
    }

    /// Undoes: returns the previous project (and keeps `current` for redo).
    pub fn undo(&mut self, current: &Project) -> Option<Project> {
        self.end(current);
        let p = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(p)
    }

    /// Redoes the last undone step.
    pub fn redo(&mut self, current: &Project) -> Option<Project> {
        let p = self.redo.pop()?;
        self.undo.push(current.clone());
        Some(p)
    }

    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Forgets everything (a new document).
    pub fn clear(&mut self) {
        *self = History::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(gamma: f64) -> Project {
        Project { gamma, ..Project::default() }
    }

    #[test]
    fn undo_redo_and_coalescing() {
        let mut h = History::default();
        h.push(project(1.0));
        let cur = project(2.0);
        h.begin(&cur);
        h.begin(&project(3.0));
        h.end(&project(4.0));
        // One step for the drag from 2 to 4.
        assert_eq!(h.undo(&project(4.0)), Some(project(2.0)));
        assert_eq!(h.undo(&project(2.0)), Some(project(1.0)));
        assert_eq!(h.undo(&project(1.0)), None);
        assert_eq!(h.redo(&project(1.0)), Some(project(2.0)));
        assert!(h.can_redo());
        h.push(project(2.0));
        h.push(project(5.0));
        assert!(!h.can_redo());
    }

    #[test]
    fn unchanged_drag_is_no_step() {
        let mut h = History::default();
        h.begin(&project(1.0));
        h.end(&project(1.0));
        assert!(!h.can_undo());
    }
}
