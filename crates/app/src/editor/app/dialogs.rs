//! The modal dialogs: unsaved changes, the recovery file, the editor's own path dialog, an error
//! to acknowledge, and the keyboard shortcuts (read from [`super::actions`]).

use super::actions::{HELP, MOUSE_HELP, help_keys};
use super::{EditorApp, new_project};
use crate::editor::document::Document;
use crate::editor::files::{self, DialogKind, Recovery};
use crate::editor::theme;
use egui::{Key, RichText};
use g3motion_solver::Project;
use std::path::PathBuf;
use std::sync::Arc;

/// Something that would discard unsaved changes.
#[derive(Clone, Debug, PartialEq)]
pub enum PendingAction {
    /// A new project.
    New,
    /// Open this file.
    Open(PathBuf),
    /// Ask for a file to open.
    OpenDialog,
    /// Open example `k`.
    Example(usize),
    /// Load this imported project (unsaved).
    Imported(Box<Project>),
    /// Quit.
    Close,
}

/// A modal dialog.
#[derive(Clone, Debug)]
pub enum Dialog {
    /// Unsaved changes: save, discard or cancel before the action.
    Unsaved(PendingAction),
    /// The recovery file from a previous session, solved when it was read.
    Recovery(Arc<(Recovery, Document)>),
    /// The editor's own file dialog (no native one here).
    Path {
        /// Open or save.
        kind: DialogKind,
        /// The path typed.
        text: String,
        /// Why the last attempt failed.
        error: Option<String>,
        /// What to do after a successful save.
        then: Option<PendingAction>,
    },
    /// An error to acknowledge.
    Error(String),
    /// The keyboard shortcuts.
    Shortcuts,
}

impl EditorApp {
    /// Shows the open dialog and acts on its buttons.
    pub(super) fn dialogs(&mut self, ctx: &egui::Context) {
        let Some(dialog) = self.dialog.clone() else { return };
        match dialog {
            Dialog::Unsaved(action) => {
                egui::Modal::new(egui::Id::unique("unsaved")).show(ctx, |ui| {
                    ui.heading("Unsaved changes");
                    ui.label("The project has changes that are not saved.");
                    ui.horizontal(|ui| {
                        if ui.button("Save").clicked() {
                            self.dialog = None;
                            self.save(Some(action.clone()), Some(ctx));
                        }
                        if ui.button("Discard").clicked() {
                            self.dialog = None;
                            self.saved = self.doc.project.clone();
                            self.recovery.clear();
                            self.run_action(action.clone(), Some(ctx));
                        }
                        if ui.button("Cancel").clicked() {
                            self.dialog = None;
                        }
                    });
                });
            }
            Dialog::Recovery(b) => {
                let (rec, doc) = &*b;
                egui::Modal::new(egui::Id::unique("recovery")).show(ctx, |ui| {
                    ui.heading("Restore unsaved changes?");
                    let from = rec.path.as_ref().map_or("an unsaved project".to_string(), |p| p.display().to_string());
                    ui.label(format!("The last session ended with unsaved changes to {from}."));
                    ui.horizontal(|ui| {
                        if ui.button("Restore").clicked() {
                            self.dialog = None;
                            // The file as saved, only to compare with (not solved).
                            let saved = rec.path.as_ref().and_then(|p| files::read_project(p).ok());
                            self.load_document(doc.clone(), rec.path.clone());
                            self.saved = saved.unwrap_or_else(new_project);
                            self.changed();
                            self.info("restored the unsaved changes");
                        }
                        if ui.button("Discard").clicked() {
                            self.dialog = None;
                            self.recovery.clear();
                        }
                    });
                });
            }
            Dialog::Path { kind, mut text, error, then } => {
                let mut keep = true;
                let mut failure: Option<String> = None;
                egui::Modal::new(egui::Id::unique("path")).show(ctx, |ui| {
                    ui.heading(if kind == DialogKind::Open { "Open project" } else { "Save project as" });
                    let r = ui.add(egui::TextEdit::singleline(&mut text).desired_width(460.0)).accessible_name("Path");
                    let enter = r.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter));
                    if let Some(e) = &error {
                        ui.label(RichText::new(e).color(theme::BAD));
                    }
                    ui.horizontal(|ui| {
                        let ok = ui.button(if kind == DialogKind::Open { "Open" } else { "Save" }).clicked() || enter;
                        if ok {
                            keep = false;
                            self.dialog = None;
                            let path = PathBuf::from(text.trim());
                            let r = match kind {
                                // A failure is shown in this dialog, nowhere else.
                                DialogKind::Open => self.try_open(&path),
                                DialogKind::SaveAs => self.try_save(&path),
                                DialogKind::Import => {
                                    self.import.path = path.display().to_string();
                                    Ok(())
                                }
                            };
                            match r {
                                Ok(()) => {
                                    if kind == DialogKind::SaveAs
                                        && let Some(a) = then.clone()
                                    {
                                        self.run_action(a, Some(ctx));
                                    }
                                }
                                Err(e) => failure = Some(e.to_string()),
                            }
                        }
                        if ui.button("Cancel").clicked() {
                            keep = false;
                            self.dialog = None;
                        }
                    });
                });
                if keep {
                    self.dialog = Some(Dialog::Path { kind, text, error, then });
                } else if let Some(e) = failure {
                    // The error is shown in the path dialog, not in a second modal.
                    self.dialog = Some(Dialog::Path { kind, text, error: Some(e), then });
                }
            }
            Dialog::Error(text) => {
                egui::Modal::new(egui::Id::unique("error")).show(ctx, |ui| {
                    ui.heading("Error");
                    ui.label(text);
                    if ui.button("OK").clicked() {
                        self.dialog = None;
                    }
                });
            }
            Dialog::Shortcuts => {
                let mut open = true;
                egui::Window::new("Keyboard shortcuts").open(&mut open).collapsible(false).show(ctx, |ui| {
                    egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                        let keys = HELP.iter().map(|(actions, what)| (help_keys(actions), *what));
                        let mouse = MOUSE_HELP.iter().map(|(k, v)| (k.to_string(), *v));
                        for (k, v) in keys.chain(mouse) {
                            ui.label(RichText::new(k).monospace());
                            ui.label(v);
                            ui.end_row();
                        }
                    });
                });
                if !open {
                    self.dialog = None;
                }
            }
        }
    }
}
