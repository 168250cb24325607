//! File > Export: the glTF export of the command line (`commands::export::export_file`) on a
//! worker thread, with a progress bar, cancel, and the result reported in the window.

use super::theme;
use crate::commands::export::{Extras, Rate, Timing, export_file, summary};
use egui::RichText;
use g3motion_solver::{Motion, Project};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

enum Msg {
    Progress(f64),
    /// The summary and the warnings, or the error.
    Done(Result<(String, Vec<String>), String>),
}

struct Job {
    rx: mpsc::Receiver<Msg>,
    cancel: Arc<AtomicBool>,
    progress: f64,
}

/// The export window's state.
pub struct ExportPanel {
    /// Whether the window is shown.
    pub open: bool,
    /// The file to write (.glb or .gltf).
    pub path: String,
    /// Adaptive sampling (otherwise a fixed rate).
    pub adaptive: bool,
    /// Rotation tolerance of adaptive sampling, radians.
    pub tolerance: f64,
    /// Frames per second of fixed-rate sampling.
    pub fps: f64,
    /// Extra nodes.
    pub extras: Extras,
    /// The frame rate a Blender import will use; sample times stay far enough apart for its
    /// timeline (0: no spacing). See [`g3motion_gltf::min_sample_spacing`].
    pub fps_hint: f64,
    job: Option<Job>,
    /// The last result: a summary, or the error.
    pub last: Option<Result<String, String>>,
    /// The last export's warnings (the command line's, where Blender's timeline cannot hold the
    /// motion).
    pub warnings: Vec<String>,
}

impl Default for ExportPanel {
    fn default() -> Self {
        ExportPanel {
            open: false,
            path: "motion.glb".into(),
            adaptive: true,
            tolerance: 1e-4,
            fps: 30.0,
            extras: Extras { keyframes: true, trajectories: true },
            fps_hint: g3motion_gltf::DEFAULT_FPS_HINT,
            job: None,
            last: None,
            warnings: Vec::new(),
        }
    }
}

impl ExportPanel {
    /// Opens the window, proposing a file next to the project's.
    pub fn show(&mut self, project_path: Option<&std::path::Path>) {
        if let Some(p) = project_path {
            self.path = p.with_extension("glb").display().to_string();
        }
        self.open = true;
    }

    /// Whether an export is running.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// The progress of the running export in `[0, 1]`.
    pub fn progress(&self) -> Option<f64> {
        self.job.as_ref().map(|j| j.progress)
    }

    /// Starts exporting `project` (solved again on the worker, so the editor stays free).
    pub fn start(&mut self, project: Project) {
        let (tx, rx) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let stop = cancel.clone();
        let out = PathBuf::from(self.path.trim());
        let rate = if self.adaptive { Rate::Tolerance(self.tolerance) } else { Rate::Fps(self.fps) };
        let extras = self.extras;
        let timing = Timing { rate, fps_hint: (self.fps_hint > 0.0).then_some(self.fps_hint) };
        std::thread::spawn(move || {
            let result = Motion::new(&project).map_err(|e| e.to_string()).and_then(|motion| {
                let mut progress = |f: f64| {
                    let _ = tx.send(Msg::Progress(f));
                    !stop.load(Ordering::Relaxed)
                };
                export_file(&project, &motion, &out, timing, extras, None, &mut progress)
                    .map(|done| {
                        // The re-import check's line (adaptive sampling): with the summary where
                        // it holds, with the warnings where it does not.
                        let (mut summary, mut warnings) =
                            (summary(&out, &done.stats, motion.all_admissible()), done.warnings());
                        if let Some(r) = &done.reimport {
                            if r.within_tolerance() {
                                summary = format!("{summary}\n{}", r.line(&done.stats));
                            } else {
                                warnings.push(r.line(&done.stats));
                            }
                        }
                        (summary, warnings)
                    })
                    .map_err(|e| format!("{e:#}"))
            });
            let _ = tx.send(Msg::Done(result));
        });
        self.last = None;
        self.warnings.clear();
        self.job = Some(Job { rx, cancel, progress: 0.0 });
    }

    /// Collects what the worker reported.
    pub fn poll(&mut self) {
        let Some(job) = &mut self.job else { return };
        while let Ok(m) = job.rx.try_recv() {
            match m {
                Msg::Progress(f) => job.progress = f,
                Msg::Done(r) => {
                    self.last = Some(r.map(|(summary, warnings)| {
                        self.warnings = warnings;
                        summary
                    }));
                    self.job = None;
                    return;
                }
            }
        }
    }

    /// Asks the running export to stop.
    pub fn cancel(&self) {
        if let Some(j) = &self.job {
            j.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// The window.
    pub fn ui(&mut self, ctx: &egui::Context, project: &Project) {
        self.poll();
        if self.running() {
            ctx.request_repaint();
        }
        if !self.open {
            return;
        }
        let mut open = self.open;
        egui::Window::new("Export glTF").open(&mut open).collapsible(false).resizable(false).show(ctx, |ui| {
            ui.add_enabled_ui(!self.running(), |ui| {
                ui.horizontal(|ui| {
                    ui.label("File");
                    ui.add(egui::TextEdit::singleline(&mut self.path).desired_width(360.0))
                        .on_hover_text(".glb or .gltf");
                });
                ui.horizontal(|ui| {
                    ui.radio_value(&mut self.adaptive, true, "Adaptive");
                    ui.add_enabled(
                        self.adaptive,
                        egui::DragValue::new(&mut self.tolerance)
                            .range(1e-7..=1e-1)
                            .speed(1e-5)
                            .prefix("tolerance ")
                            .suffix(" rad"),
                    );
                    ui.radio_value(&mut self.adaptive, false, "Fixed rate");
                    ui.add_enabled(
                        !self.adaptive,
                        egui::DragValue::new(&mut self.fps).range(1.0..=1000.0).suffix(" fps"),
                    );
                });
                ui.horizontal(|ui| {
                    ui.label("Blender frame rate");
                    ui.add(egui::DragValue::new(&mut self.fps_hint).range(0.0..=1000.0).suffix(" fps")).on_hover_text(
                        "Sample times stay at least 0.0125 frame apart at this rate: Blender's importer merges keys \
                         0.01 frame apart. 0 turns the spacing off.",
                    );
                });
                ui.checkbox(&mut self.extras.keyframes, "Keyframe cuboids");
                ui.checkbox(&mut self.extras.trajectories, "Centre trajectory (LINE_STRIP)");
            });
            ui.separator();
            if let Some(p) = self.progress() {
                ui.add(
                    egui::ProgressBar::new(p as f32).show_percentage().text(format!("exporting… {:.0} %", 100.0 * p)),
                );
                if ui.button("Cancel").clicked() {
                    self.cancel();
                }
            } else if ui.button("Export").clicked() {
                self.start(project.clone());
            }
            match &self.last {
                Some(Ok(s)) => {
                    ui.label(RichText::new(s).color(theme::DONE));
                    for w in &self.warnings {
                        ui.add(egui::Label::new(RichText::new(w).color(theme::WARN)).wrap());
                    }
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
