//! File > Import: the import of the command line (`commands::import::import_file`) on a worker
//! thread, with a progress bar for the thinning (its phase and keyframe count), cancel, and the
//! report shown in the window. A finished import is handed to the editor as a new, unsaved
//! project ([`ImportPanel::take_imported`]).

use super::theme;
use crate::commands::import::{ImportSettings, import_file, report};
use egui::RichText;
use g3motion_solver::Project;
use g3motion_solver::thinning::Progress;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

enum Msg {
    Progress(Progress),
    Done(Result<(Project, String), String>),
}

struct Job {
    rx: mpsc::Receiver<Msg>,
    cancel: Arc<AtomicBool>,
    progress: Option<Progress>,
}

/// The import window's state.
pub struct ImportPanel {
    /// Whether the window is shown.
    pub open: bool,
    /// The file to read (.glb, .gltf or .csv).
    pub path: String,
    /// glTF: the node's name (empty: the one node the animation moves).
    pub node: String,
    /// glTF: the animation's name (empty: the first that moves the node).
    pub animation: String,
    /// Thin the keyframes (otherwise one at every sample).
    pub thin: bool,
    /// The thinning's rotation tolerance, radians (positions: this × the scene size).
    pub tolerance: f64,
    /// Set when "Browse…" was clicked; the editor opens its file dialog and clears it.
    pub browse: bool,
    job: Option<Job>,
    /// The last result: the report, or the error.
    pub last: Option<Result<String, String>>,
    imported: Option<Project>,
}

impl Default for ImportPanel {
    fn default() -> Self {
        ImportPanel {
            open: false,
            path: String::new(),
            node: String::new(),
            animation: String::new(),
            thin: true,
            tolerance: 1e-4,
            browse: false,
            job: None,
            last: None,
            imported: None,
        }
    }
}

impl ImportPanel {
    /// Opens the window.
    pub fn show(&mut self) {
        self.open = true;
    }

    /// Whether an import is running.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// The thinning's progress, while it runs (`None` before its first solve).
    pub fn progress(&self) -> Option<Progress> {
        self.job.as_ref().and_then(|j| j.progress)
    }

    /// The settings the window describes.
    pub fn settings(&self) -> ImportSettings {
        let name = |s: &str| Some(s.trim().to_owned()).filter(|s| !s.is_empty());
        ImportSettings {
            node: name(&self.node),
            animation: name(&self.animation),
            tolerance: self.thin.then_some(self.tolerance),
        }
    }

    /// Starts importing on a worker thread.
    pub fn start(&mut self) {
        let (tx, rx) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let stop = cancel.clone();
        let path = PathBuf::from(self.path.trim());
        let settings = self.settings();
        std::thread::spawn(move || {
            let mut progress = |p: Progress| {
                let _ = tx.send(Msg::Progress(p));
                !stop.load(Ordering::Relaxed)
            };
            let result = import_file(&path, &settings, &mut progress)
                .map(|im| (im.project.clone(), report(&path, &im)))
                .map_err(|e| format!("{e:#}"));
            let _ = tx.send(Msg::Done(result));
        });
        self.last = None;
        self.job = Some(Job { rx, cancel, progress: None });
    }

    /// Collects what the worker reported.
    pub fn poll(&mut self) {
        let Some(job) = &mut self.job else { return };
        while let Ok(m) = job.rx.try_recv() {
            match m {
                Msg::Progress(p) => job.progress = Some(p),
                Msg::Done(r) => {
                    self.last = Some(r.map(|(project, text)| {
                        self.imported = Some(project);
                        text
                    }));
                    self.job = None;
                    return;
                }
            }
        }
    }

    /// Asks the running import to stop.
    pub fn cancel(&self) {
        if let Some(j) = &self.job {
            j.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// The project of a finished import, once.
    pub fn take_imported(&mut self) -> Option<Project> {
        self.imported.take()
    }

    /// The window; `browse` says whether a native file dialog can be offered.
    pub fn ui(&mut self, ctx: &egui::Context, browse: bool) {
        self.poll();
        if self.running() {
            ctx.request_repaint();
        }
        if !self.open {
            return;
        }
        let mut open = self.open;
        egui::Window::new("Import poses").open(&mut open).collapsible(false).resizable(false).show(ctx, |ui| {
            ui.add_enabled_ui(!self.running(), |ui| {
                ui.horizontal(|ui| {
                    ui.label("File");
                    ui.add(egui::TextEdit::singleline(&mut self.path).desired_width(360.0))
                        .accessible_name("Import file")
                        .on_hover_text(".glb or .gltf (one node's animation), or .csv (time, x, y, z, qw, qx, qy, qz)");
                    if browse && ui.button("Browse…").clicked() {
                        self.browse = true;
                    }
                });
                ui.horizontal(|ui| {
                    ui.label("Node");
                    ui.add(
                        egui::TextEdit::singleline(&mut self.node).desired_width(150.0).hint_text("the animated one"),
                    )
                    .accessible_name("Node");
                    ui.label("Animation");
                    ui.add(egui::TextEdit::singleline(&mut self.animation).desired_width(150.0).hint_text("the first"))
                        .accessible_name("Animation");
                });
                ui.horizontal(|ui| {
                    ui.checkbox(&mut self.thin, "Thin keyframes to");
                    ui.add_enabled(
                        self.thin,
                        egui::DragValue::new(&mut self.tolerance).range(1e-7..=1e-1).speed(1e-5).suffix(" rad"),
                    )
                    .on_hover_text("rotation error at every sample; positions: this × the scene size");
                });
            });
            ui.separator();
            if self.running() {
                let (fraction, text) = match self.progress() {
                    Some(p) => (p.fraction, format!("{}: {} keyframes", p.phase, p.keyframes)),
                    None => (0.0, "reading…".to_owned()),
                };
                ui.add(egui::ProgressBar::new(fraction as f32).text(text));
                if ui.button("Cancel").clicked() {
                    self.cancel();
                }
            } else if ui.button("Import").clicked() {
                self.start();
            }
            match &self.last {
                Some(Ok(s)) => {
                    ui.label(RichText::new(s).color(theme::DONE));
                }
                Some(Err(e)) => {
                    ui.label(RichText::new(e).color(theme::BAD));
                }
                None => {}
            }
        });
        self.open = open;
    }
}
