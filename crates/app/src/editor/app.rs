//! The editor's state and frame: [`EditorApp`] and its [`eframe::App::ui`], which lays out the
//! menu bar, the keyframe list (left), the inspector (right), the Fig. 1 panel and the motion
//! plots (bottom), the transport bar, the viewport (centre) and the status bar; and the edits,
//! with undo.
//!
//! The rest of the editor's behaviour is in its submodules:
//! * [`actions`]: the table of commands and shortcuts (keys, menu, Help window);
//! * [`dialogs`]: the modal dialogs;
//! * `panels`: the menu bar, status bar, transport bar, bottom panel and viewport;
//! * [`persistence`]: opening and saving, the autosave's recovery file, the preferences;
//! * `screenshot`: the screenshot mode.

pub mod actions;
pub mod dialogs;
mod panels;
pub mod persistence;
mod screenshot;

pub use dialogs::{Dialog, PendingAction};
pub use persistence::Prefs;

use super::document::Document;
use super::error::EditorError;
use super::examples::{EXAMPLES, START};
use super::export::ExportPanel;
use super::fields::FieldBuffers;
use super::files::{self, DialogKind, PendingDialog, RecoveryStore};
use super::gizmo::Gizmo;
use super::history::History;
use super::import::ImportPanel;
use super::inspector;
use super::keyframes::{self, KeyframeAction};
use super::motion_plots::MotionPlots;
use super::playback::Playback;
use super::regions_plot::{RegionsPlot, u3_for_point};
use super::theme;
use super::viewport::Viewport;
use anyhow::Result;
use egui::{RichText, Ui};
use g3motion_solver::{InputError, Keyframe, Project};
use screenshot::ScreenshotJob;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How the editor is set up (the command line, or a test).
#[derive(Clone, Debug)]
pub struct EditorConfig {
    /// A project to open; `None` opens the built-in example.
    pub project: Option<PathBuf>,
    /// The data directory (recovery file, preferences); `None`: nothing is written.
    pub data_dir: Option<PathBuf>,
    /// Screenshot mode: save the window to this PNG after `frames` frames, then quit.
    pub screenshot: Option<PathBuf>,
    /// Frames before the screenshot.
    pub frames: u32,
    /// Offer to restore the recovery file at start.
    pub offer_recovery: bool,
    /// Use native file dialogs (otherwise the editor's own path dialog).
    pub native_dialogs: bool,
    /// How long changes wait before they are written to the recovery file.
    pub autosave_delay: Duration,
    /// Start playing (for measuring the cost of playback).
    pub autoplay: bool,
    /// Show the per-frame CPU times in the status bar (off for image snapshots).
    pub show_frame_times: bool,
}

impl Default for EditorConfig {
    fn default() -> Self {
        EditorConfig {
            project: None,
            data_dir: None,
            screenshot: None,
            frames: 10,
            offer_recovery: true,
            native_dialogs: false,
            autosave_delay: Duration::from_secs(2),
            autoplay: false,
            show_frame_times: true,
        }
    }
}

/// Per-frame CPU time of the editor's own work.
#[derive(Clone, Debug, Default)]
pub struct FrameTimes {
    /// Recent `ui` times without the render call.
    pub ui: VecDeque<Duration>,
    /// Recent render calls (scene batching, upload, submission).
    pub render: VecDeque<Duration>,
}

impl FrameTimes {
    fn push(&mut self, ui: Duration, render: Option<Duration>) {
        self.ui.push_back(ui);
        if self.ui.len() > 240 {
            self.ui.pop_front();
        }
        if let Some(r) = render {
            self.render.push_back(r);
            if self.render.len() > 240 {
                self.render.pop_front();
            }
        }
    }
    /// Mean of a series in milliseconds.
    pub fn mean_ms(v: &VecDeque<Duration>) -> f64 {
        if v.is_empty() {
            return 0.0;
        }
        v.iter().map(Duration::as_secs_f64).sum::<f64>() * 1e3 / v.len() as f64
    }
}

/// The editor.
pub struct EditorApp {
    doc: Document,
    selected: usize,
    playback: Playback,
    history: History,
    buffers: FieldBuffers,
    viewport: Viewport,
    gizmo: Gizmo,
    regions_plot: RegionsPlot,
    motion_plots: MotionPlots,
    path: Option<PathBuf>,
    saved: Project,
    recovery: RecoveryStore,
    recovery_written: Option<Project>,
    changed_at: Option<Instant>,
    autosave_delay: Duration,
    data_dir: Option<PathBuf>,
    dialog: Option<Dialog>,
    native_pending: Option<(PendingDialog, Option<PendingAction>)>,
    native_dialogs: bool,
    message: Option<(String, bool)>,
    allow_close: bool,
    screenshot: Option<ScreenshotJob>,
    /// Per-frame CPU time of the editor's own work.
    pub frame_times: FrameTimes,
    body_point: Option<usize>,
    reframe: bool,
    title: String,
    beta_drag: bool,
    show_frame_times: bool,
    export: ExportPanel,
    import: ImportPanel,
}

/// The project `File > New` creates: three poses turning about z while rising.
pub fn new_project() -> Project {
    let rot = |deg: f64, axis: glam::DVec3| {
        let q = glam::DQuat::from_axis_angle(axis.normalize(), deg.to_radians());
        [q.w, q.x, q.y, q.z]
    };
    let mut keyframes = vec![
        Keyframe::pose([1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        Keyframe::pose(rot(60.0, glam::DVec3::new(0.2, 0.1, 1.0)), [2.0, 0.5, 0.5]),
        Keyframe::pose(rot(120.0, glam::DVec3::new(0.3, -0.2, 1.0)), [3.5, 2.0, 1.0]),
    ];
    for (i, k) in keyframes.iter_mut().enumerate() {
        k.time = Some(i as f64);
    }
    Project { name: "Untitled".into(), keyframes, ..Project::default() }
}

/// Built-in example `k` (0-based), solved.
fn example_document(k: usize) -> Result<Document, EditorError> {
    let e = EXAMPLES.get(k).ok_or(EditorError::NoExample(k + 1))?;
    files::parse(e.json).map_err(|error| EditorError::Example { number: k + 1, error })
}

impl EditorApp {
    /// The editor (eframe's creation context supplies the wgpu device through the frame).
    ///
    /// # Errors
    /// Only if the built-in start project cannot be solved (a bug).
    pub fn new(cc: &eframe::CreationContext<'_>, config: EditorConfig) -> Result<Self> {
        theme::apply(&cc.egui_ctx);
        Self::with_config(config)
    }

    /// The editor without an egui context (for tests of the state).
    ///
    /// # Errors
    /// Only if the built-in start project cannot be solved (a bug).
    pub fn with_config(config: EditorConfig) -> Result<Self> {
        let mut message = None;
        let mut path = None;
        let doc = match &config.project {
            Some(p) => match files::load(p) {
                Ok(d) => {
                    path = Some(p.clone());
                    d
                }
                Err(e) => {
                    message = Some((format!("{e}; opened the built-in example instead"), true));
                    example_document(START)?
                }
            },
            None => example_document(START)?,
        };
        let recovery = RecoveryStore { dir: config.data_dir.clone() };
        let prefs = Prefs::load(config.data_dir.as_deref());
        let playback = Playback {
            speed: prefs.speed.unwrap_or(1.0).clamp(0.25, 4.0),
            looping: prefs.looping.unwrap_or(true),
            ..Playback::default()
        };
        let mut app = EditorApp {
            saved: doc.project.clone(),
            doc,
            selected: 0,
            playback,
            history: History::default(),
            buffers: FieldBuffers::default(),
            viewport: Viewport::default(),
            gizmo: Gizmo::new(prefs.gizmo),
            regions_plot: RegionsPlot::default(),
            motion_plots: MotionPlots::default(),
            path,
            recovery,
            recovery_written: None,
            changed_at: None,
            autosave_delay: config.autosave_delay,
            data_dir: config.data_dir.clone(),
            dialog: None,
            native_pending: None,
            native_dialogs: config.native_dialogs,
            message,
            allow_close: false,
            screenshot: config.screenshot.clone().map(|p| ScreenshotJob {
                path: p,
                frames_left: config.frames.max(1),
                requested: false,
                image: Default::default(),
            }),
            frame_times: FrameTimes::default(),
            body_point: None,
            reframe: true,
            title: String::new(),
            beta_drag: false,
            show_frame_times: config.show_frame_times,
            export: ExportPanel::default(),
            import: ImportPanel::default(),
        };
        app.doc.set_corner_trajectories(prefs.corner_trajectories);
        if config.screenshot.is_some() {
            let (t0, t1) = app.doc.motion.time_range();
            app.playback.time = 0.5 * (t0 + t1);
            app.selected = 2.min(app.doc.keyframe_count() - 1);
            app.doc.set_selected(app.selected);
        } else if config.offer_recovery
            && let Some((rec, p)) = app.recovery.read()
        {
            app.dialog = Some(Dialog::Recovery(std::sync::Arc::new((rec, p))));
        }
        app.playback.playing = config.autoplay;
        Ok(app)
    }

    // ----- state, for tests and the panels -----

    /// The open project.
    pub fn project(&self) -> &Project {
        &self.doc.project
    }
    /// The document (project, motion, statuses, regions).
    pub fn document(&self) -> &Document {
        &self.doc
    }
    /// The selected keyframe.
    pub fn selected(&self) -> usize {
        self.selected
    }
    /// The playback state.
    pub fn playback(&self) -> &Playback {
        &self.playback
    }
    /// The File > Export window.
    pub fn export_panel(&mut self) -> &mut ExportPanel {
        &mut self.export
    }
    /// The File > Import window.
    pub fn import_panel(&mut self) -> &mut ImportPanel {
        &mut self.import
    }
    /// Whether the project differs from the file.
    pub fn is_dirty(&self) -> bool {
        self.doc.project != self.saved
    }
    /// The project's file.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }
    /// The status bar's message and whether it is an error.
    pub fn message(&self) -> Option<(&str, bool)> {
        self.message.as_ref().map(|(m, e)| (m.as_str(), *e))
    }
    /// The open dialog.
    pub fn dialog(&self) -> Option<&Dialog> {
        self.dialog.as_ref()
    }
    /// Whether undo is possible.
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }
    /// Refusals shown at fields.
    pub fn field_errors(&self) -> Vec<String> {
        self.buffers.errors().map(str::to_string).collect()
    }
    /// Where the Fig. 1 point of the selected knot was drawn last frame.
    pub fn beta_point_screen_pos(&self) -> Option<egui::Pos2> {
        let r = self.doc.region(self.doc.knot(self.selected))?;
        self.regions_plot.point_screen_pos(r.current)
    }
    /// Where a point of the Fig. 1 plane was drawn last frame.
    pub fn regions_plot_pos(&self, point: [f64; 2]) -> Option<egui::Pos2> {
        self.regions_plot.point_screen_pos(point)
    }
    /// The camera.
    pub fn camera(&self) -> g3motion_render::OrbitCamera {
        self.viewport.camera
    }
    /// How many frames the viewport rendered.
    pub fn renders(&self) -> u64 {
        self.viewport.renders
    }

    pub(super) fn info(&mut self, m: impl Into<String>) {
        self.message = Some((m.into(), false));
    }
    pub(super) fn error(&mut self, m: impl Into<String>) {
        self.message = Some((m.into(), true));
    }

    // ----- edits -----

    /// Commits an edited project as one undo step.
    ///
    /// # Errors
    /// When the project cannot be interpolated (the state is unchanged, the refusal shown in
    /// the status bar).
    pub fn commit(&mut self, project: Project, what: &str) -> Result<(), InputError> {
        let before = self.doc.project.clone();
        if let Err(e) = self.doc.set_project(project) {
            self.error(format!("{what}: refused: {e}"));
            return Err(e);
        }
        if self.doc.project != before {
            self.history.push(before);
            self.changed();
        }
        self.after_change();
        self.info(what.to_string());
        Ok(())
    }

    /// Applies a step of a continuous edit (a drag); [`History::begin`] must have been called.
    pub(super) fn apply_live(&mut self, project: Project) {
        match self.doc.set_project(project) {
            Ok(()) => {
                self.changed();
                self.after_change();
            }
            Err(e) => self.error(format!("refused: {e}")),
        }
    }

    pub(super) fn changed(&mut self) {
        self.changed_at = Some(Instant::now());
    }

    pub(super) fn after_change(&mut self) {
        let n = self.doc.keyframe_count();
        self.selected = self.selected.min(n - 1);
        self.doc.set_selected(self.selected);
        self.playback.clamp(self.doc.motion.time_range());
    }

    /// Selects keyframe `i`.
    pub fn select(&mut self, i: usize) {
        self.selected = i.min(self.doc.keyframe_count() - 1);
        self.doc.set_selected(self.selected);
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        let p = self.history.undo(&self.doc.project);
        self.restore(p, "undo");
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        let p = self.history.redo(&self.doc.project);
        self.restore(p, "redo");
    }

    /// Puts back a project from the history (undo or redo, named by `what`).
    fn restore(&mut self, project: Option<Project>, what: &str) {
        let Some(p) = project else { return };
        if let Err(e) = self.doc.set_project(p) {
            self.error(format!("{what}: {e}"));
        }
        self.buffers.clear();
        self.changed();
        self.after_change();
        self.info(what);
    }

    /// A structural keyframe edit.
    pub fn keyframe_action(&mut self, a: KeyframeAction) {
        let (p, m, sel) = (&self.doc.project, &self.doc.motion, self.selected);
        let result = match a {
            KeyframeAction::Select(i) => {
                self.select(i);
                return;
            }
            KeyframeAction::Add => keyframes::add_at(p, m, self.playback.time),
            KeyframeAction::Insert => keyframes::insert_between(p, m, sel),
            KeyframeAction::Duplicate => keyframes::duplicate(p, m, sel),
            KeyframeAction::Delete => keyframes::delete(p, sel),
            KeyframeAction::MoveUp => keyframes::move_up(p, sel),
            KeyframeAction::MoveDown => keyframes::move_down(p, sel),
        };
        match result {
            Ok((p, i)) => {
                let what = format!("{a:?} keyframe: keyframe {i}").to_lowercase();
                if self.commit(p, &what).is_ok() {
                    self.buffers.clear();
                    self.select(i);
                }
            }
            Err(e) => self.error(e.to_string()),
        }
    }

    /// Pins `U^[3]` at knot `k` to the point `point` of its Fig. 1 plane (one undo step).
    ///
    /// # Errors
    /// When the knot has no region or the result cannot be interpolated.
    pub fn set_beta_point(&mut self, k: usize, point: [f64; 2]) -> Result<(), EditorError> {
        let u3 = u3_for_point(&self.doc, self.doc.knot(k), point).ok_or(EditorError::NoRegion)?;
        let mut p = self.doc.project.clone();
        p.keyframes[k].u3 = Some(u3);
        Ok(self.commit(p, &format!("keyframe {k}: U^[3] pinned from the Fig. 1 plane"))?)
    }

    fn update_title(&mut self, ctx: &egui::Context) {
        let file = self
            .path
            .as_ref()
            .and_then(|p| p.file_name())
            .map_or("untitled".to_string(), |n| n.to_string_lossy().into_owned());
        let title = format!("{file}{} — g3motion", if self.is_dirty() { " •" } else { "" });
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut Ui, frame: &mut eframe::Frame) {
        let start = Instant::now();
        let ctx = ui.ctx().clone();
        self.poll_native(&ctx);
        self.dropped_files(&ctx);
        self.close_request(&ctx);
        self.shortcuts(&ctx);
        let range = self.doc.motion.time_range();
        if self.playback.playing && !self.gizmo.dragging() && !self.beta_drag {
            let dt = f64::from(ctx.input(|i| i.stable_dt)).min(0.1);
            self.playback.advance(dt, range);
            ctx.request_repaint();
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui));
        egui::Panel::left("keyframes").resizable(true).default_size(200.0).show(ui, |ui| {
            ui.add_space(4.0);
            ui.label(RichText::new("Keyframes").strong());
            let failing = self.doc.failing_intervals();
            let times = self.doc.motion.data().keyframe_times();
            if let Some(a) = keyframes::panel(ui, &self.doc.project, &times, &failing, self.selected) {
                self.keyframe_action(a);
            }
        });
        egui::Panel::right("inspector").resizable(true).default_size(400.0).show(ui, |ui| {
            ui.add_space(4.0);
            if let Some((p, what)) = inspector::ui(ui, &self.doc, self.selected, &mut self.buffers) {
                // A refusal is shown in the status bar by `commit`; the field keeps its text.
                self.commit(p, &what).ok();
            }
        });
        egui::Panel::bottom("plots").resizable(true).default_size(340.0).min_size(300.0).show(ui, |ui| {
            ui.add_space(4.0);
            self.bottom(ui);
        });
        egui::Panel::bottom("transport").show(ui, |ui| {
            ui.add_space(2.0);
            self.transport(ui);
            ui.add_space(2.0);
        });
        let mut rendered = None;
        egui::CentralPanel::no_frame().show(ui, |ui| {
            rendered = self.viewport_ui(ui, frame);
        });
        self.dialogs(&ctx);
        self.export.ui(&ctx, &self.doc.project);
        self.import.ui(&ctx, self.native_dialogs);
        if std::mem::take(&mut self.import.browse) {
            self.ask_path(DialogKind::Import, None, Some(&ctx));
        }
        if let Some(project) = self.import.take_imported() {
            self.request(PendingAction::Imported(Box::new(project)));
        }
        self.autosave();
        self.update_title(&ctx);
        self.screenshot_step(&ctx);
        let total = start.elapsed();
        self.frame_times.push(total.saturating_sub(rendered.unwrap_or_default()), rendered);
    }

    fn on_exit(&mut self) {
        if !self.is_dirty() {
            self.recovery.clear();
        } else {
            self.autosave_now();
        }
        // The window is closing: the status bar cannot show it any more.
        if let Err(e) = self.save_prefs() {
            eprintln!("g3motion: the preferences were not saved: {e}");
        }
    }
}
