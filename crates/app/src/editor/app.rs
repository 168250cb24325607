//! The editor's state and frame: menu bar, keyframe list (left), inspector (right), the Fig. 1
//! panel and the motion plots (bottom), the transport bar, the viewport (centre), the status
//! bar, dialogs, shortcuts, undo, files, autosave and the screenshot mode.

use super::document::Document;
use super::examples::{EXAMPLES, START, TURNTABLE};
use super::export::ExportPanel;
use super::fields::FieldBuffers;
use super::files::{self, DialogKind, PendingDialog, Recovery, RecoveryStore};
use super::gizmo::{Gizmo, GizmoMode};
use super::history::History;
use super::import::ImportPanel;
use super::inspector;
use super::keyframes::{self, KeyframeAction};
use super::motion_plots::MotionPlots;
use super::playback::Playback;
use super::regions_plot::{RegionsPlot, u3_for_point};
use super::viewport::{RenderKey, View, Viewport};
use anyhow::{Result, anyhow};
use egui::{Color32, Key, KeyboardShortcut, Modifiers, RichText, Ui};
use g3motion_solver::{Keyframe, Project};
use serde::{Deserialize, Serialize};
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

/// Preferences kept between sessions (`prefs.json` in the data directory).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Prefs {
    /// Playback speed.
    pub speed: Option<f64>,
    /// Looping.
    pub looping: Option<bool>,
    /// Gizmo mode.
    pub gizmo: GizmoMode,
    /// Corner trajectories shown.
    pub corner_trajectories: bool,
}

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
    /// The recovery file from a previous session.
    Recovery(Box<(Recovery, Project)>),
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

struct ScreenshotJob {
    path: PathBuf,
    frames_left: u32,
    requested: bool,
    image: std::sync::Arc<std::sync::Mutex<Option<std::sync::Arc<egui::ColorImage>>>>,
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

fn example_project(k: usize) -> Result<Project> {
    let e = EXAMPLES.get(k).ok_or_else(|| anyhow!("no example {}", k + 1))?;
    files::parse(e.json).map_err(|e| anyhow!("built-in example {}: {e}", k + 1))
}

fn start_document() -> Result<Document> {
    let p = example_project(START)?;
    Document::new(p).map_err(|e| anyhow!("built-in example: {e}"))
}

impl EditorApp {
    /// The editor (eframe's creation context supplies the wgpu device through the frame).
    ///
    /// # Errors
    /// Only if the built-in start project cannot be solved (a bug).
    pub fn new(cc: &eframe::CreationContext<'_>, config: EditorConfig) -> Result<Self> {
        let ctx = &cc.egui_ctx;
        ctx.set_theme(egui::Theme::Light);
        let mut style = (*ctx.global_style()).clone();
        style.spacing.item_spacing = egui::vec2(6.0, 4.0);
        ctx.set_global_style(style);
        Self::with_config(config)
    }

    /// The editor without an egui context (for tests of the state).
    ///
    /// # Errors
    /// Only if the built-in start project cannot be solved (a bug).
    pub fn with_config(config: EditorConfig) -> Result<Self> {
        let mut message = None;
        let mut path = None;
        let (doc, saved_ok) = match &config.project {
            Some(p) => match files::load(p).and_then(|proj| Document::new(proj).map_err(|e| anyhow!(e))) {
                Ok(d) => {
                    path = Some(p.clone());
                    (d, true)
                }
                Err(e) => {
                    message = Some((format!("{e:#}; opened the built-in example instead"), true));
                    (start_document()?, false)
                }
            },
            None => (start_document()?, true),
        };
        let _ = saved_ok;
        let recovery = RecoveryStore { dir: config.data_dir.clone() };
        let prefs: Prefs = config
            .data_dir
            .as_ref()
            .and_then(|d| std::fs::read_to_string(d.join("prefs.json")).ok())
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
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
            app.dialog = Some(Dialog::Recovery(Box::new((rec, p))));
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
        let r = self.doc.region(self.selected)?;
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

    fn info(&mut self, m: impl Into<String>) {
        self.message = Some((m.into(), false));
    }
    fn error(&mut self, m: impl Into<String>) {
        self.message = Some((m.into(), true));
    }

    // ----- edits -----

    /// Commits an edited project as one undo step.
    ///
    /// # Errors
    /// When the project cannot be interpolated (the state is unchanged, the message shown).
    pub fn commit(&mut self, project: Project, what: &str) -> Result<(), String> {
        let before = self.doc.project.clone();
        match self.doc.set_project(project) {
            Ok(()) => {
                if self.doc.project != before {
                    self.history.push(before);
                    self.changed();
                }
                self.after_change();
                self.info(what.to_string());
                Ok(())
            }
            Err(e) => {
                self.error(format!("{what}: refused: {e}"));
                Err(e)
            }
        }
    }

    /// Applies a step of a continuous edit (a drag); [`History::begin`] must have been called.
    fn apply_live(&mut self, project: Project) {
        match self.doc.set_project(project) {
            Ok(()) => {
                self.changed();
                self.after_change();
            }
            Err(e) => self.error(format!("refused: {e}")),
        }
    }

    fn changed(&mut self) {
        self.changed_at = Some(Instant::now());
    }

    fn after_change(&mut self) {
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
        if let Some(p) = self.history.undo(&self.doc.project) {
            if let Err(e) = self.doc.set_project(p) {
                self.error(format!("undo: {e}"));
            }
            self.buffers.clear();
            self.changed();
            self.after_change();
            self.info("undo");
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if let Some(p) = self.history.redo(&self.doc.project) {
            if let Err(e) = self.doc.set_project(p) {
                self.error(format!("redo: {e}"));
            }
            self.buffers.clear();
            self.changed();
            self.after_change();
            self.info("redo");
        }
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
            Err(e) => self.error(e),
        }
    }

    /// Pins `U^[3]` at knot `k` to the point `point` of its Fig. 1 plane (one undo step).
    ///
    /// # Errors
    /// When the knot has no region or the result cannot be interpolated.
    pub fn set_beta_point(&mut self, k: usize, point: [f64; 2]) -> Result<(), String> {
        let u3 = u3_for_point(&self.doc, k, point).ok_or("no region at this knot")?;
        let mut p = self.doc.project.clone();
        p.keyframes[k].u3 = Some(u3);
        self.commit(p, &format!("keyframe {k}: U^[3] pinned from the Fig. 1 plane"))
    }

    // ----- files -----

    fn load_document(&mut self, project: Project, path: Option<PathBuf>) -> Result<(), String> {
        let mut doc = Document::new(project)?;
        // Revisions keep increasing across documents: the viewport's texture and the motion
        // plots are cached by revision, and a new document's own count would repeat the old one's.
        doc.revision += self.doc.revision + 1;
        self.saved = doc.project.clone();
        self.doc = doc;
        self.path = path;
        self.history.clear();
        self.buffers.clear();
        self.selected = 0;
        self.doc.set_selected(0);
        self.playback.time = self.doc.motion.time_range().0;
        self.playback.playing = false;
        self.reframe = true;
        self.recovery.clear();
        self.recovery_written = None;
        self.changed_at = None;
        Ok(())
    }

    /// Opens a project file, replacing the open project (no unsaved-changes guard). A file that
    /// cannot be read leaves the open project untouched.
    ///
    /// # Errors
    /// The file's problem in one line (also shown).
    pub fn open_path(&mut self, path: &Path) -> Result<()> {
        let result = files::load(path).and_then(|p| {
            self.load_document(p, Some(path.to_path_buf())).map_err(|e| anyhow!("{}: {e}", path.display()))
        });
        match &result {
            Ok(()) => self.info(format!("opened {}", path.display())),
            Err(e) => {
                self.error(format!("cannot open: {e:#}"));
                self.dialog = Some(Dialog::Error(format!("Cannot open the project.\n\n{e:#}")));
            }
        }
        result
    }

    /// Saves to `path` (atomically) and makes it the project's file.
    ///
    /// # Errors
    /// When the file cannot be written.
    pub fn save_to(&mut self, path: &Path) -> Result<()> {
        match files::save_atomic(path, &self.doc.project) {
            Ok(()) => {
                self.saved = self.doc.project.clone();
                self.path = Some(path.to_path_buf());
                self.recovery.clear();
                self.recovery_written = None;
                self.info(format!("saved {}", path.display()));
                Ok(())
            }
            Err(e) => {
                self.error(format!("cannot save: {e:#}"));
                self.dialog = Some(Dialog::Error(format!("Cannot save the project.\n\n{e:#}")));
                Err(e)
            }
        }
    }

    /// Opens example `k` (0-based).
    pub fn load_example(&mut self, k: usize) {
        match example_project(k).and_then(|p| self.load_document(p, None).map_err(|e| anyhow!(e))) {
            Ok(()) => self.info(format!("opened {}", EXAMPLES[k].title)),
            Err(e) => self.error(format!("{e:#}")),
        }
    }

    /// Runs `action`, first asking about unsaved changes if there are any.
    pub fn request(&mut self, action: PendingAction) {
        if self.is_dirty() {
            self.dialog = Some(Dialog::Unsaved(action));
        } else {
            self.run_action(action, None);
        }
    }

    fn run_action(&mut self, action: PendingAction, ctx: Option<&egui::Context>) {
        match action {
            PendingAction::New => {
                if let Err(e) = self.load_document(new_project(), None) {
                    self.error(e);
                } else {
                    self.info("new project");
                }
            }
            PendingAction::Open(p) => {
                let _ = self.open_path(&p);
            }
            PendingAction::OpenDialog => self.ask_path(DialogKind::Open, None, ctx),
            PendingAction::Example(k) => self.load_example(k),
            PendingAction::Imported(project) => {
                let n = project.keyframes.len();
                match self.load_document(*project, None) {
                    Ok(()) => {
                        // Not saved anywhere yet: closing asks, and the recovery file keeps it.
                        self.saved = new_project();
                        self.changed();
                        self.info(format!("imported {n} keyframes (unsaved)"));
                    }
                    Err(e) => self.error(format!("cannot import: {e}")),
                }
            }
            PendingAction::Close => {
                self.allow_close = true;
                self.recovery.clear();
                if let Some(ctx) = ctx {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
        }
    }

    fn ask_path(&mut self, kind: DialogKind, then: Option<PendingAction>, ctx: Option<&egui::Context>) {
        let start_dir = self.path.as_ref().and_then(|p| p.parent().map(Path::to_path_buf));
        if self.native_dialogs
            && let Some(ctx) = ctx
        {
            self.native_pending = Some((PendingDialog::spawn(kind, start_dir, ctx.clone()), then));
            return;
        }
        if kind == DialogKind::Import {
            // Without a native dialog the import window's own File field is the path dialog.
            return;
        }
        let text = match (&self.path, kind) {
            (Some(p), _) => p.display().to_string(),
            (None, DialogKind::SaveAs) => std::env::current_dir()
                .map(|d| d.join("project.json").display().to_string())
                .unwrap_or_else(|_| "project.json".into()),
            (None, DialogKind::Open | DialogKind::Import) => {
                std::env::current_dir().map(|d| format!("{}/", d.display())).unwrap_or_default()
            }
        };
        self.dialog = Some(Dialog::Path { kind, text, error: None, then });
    }

    fn save(&mut self, then: Option<PendingAction>, ctx: Option<&egui::Context>) {
        match self.path.clone() {
            Some(p) => {
                if self.save_to(&p).is_ok()
                    && let Some(a) = then
                {
                    self.run_action(a, ctx);
                }
            }
            None => self.ask_path(DialogKind::SaveAs, then, ctx),
        }
    }

    fn poll_native(&mut self, ctx: &egui::Context) {
        let Some((pending, _)) = &self.native_pending else { return };
        let Some(result) = pending.poll() else {
            ctx.request_repaint_after(Duration::from_millis(100));
            return;
        };
        let kind = pending.kind;
        let then = self.native_pending.take().and_then(|(_, t)| t);
        if let Some(path) = result {
            match kind {
                DialogKind::Open => {
                    let _ = self.open_path(&path);
                }
                DialogKind::SaveAs => {
                    if self.save_to(&path).is_ok()
                        && let Some(a) = then
                    {
                        self.run_action(a, Some(ctx));
                    }
                }
                DialogKind::Import => self.import.path = path.display().to_string(),
            }
        }
    }

    fn autosave(&mut self) {
        if !self.is_dirty() {
            if self.recovery_written.is_some() {
                self.recovery.clear();
                self.recovery_written = None;
            }
            return;
        }
        let due = self.changed_at.is_none_or(|t| t.elapsed() >= self.autosave_delay);
        if due && self.recovery_written.as_ref() != Some(&self.doc.project) && !self.history.in_progress() {
            match self.recovery.write(&self.doc.project, self.path.as_deref()) {
                Ok(()) => self.recovery_written = Some(self.doc.project.clone()),
                Err(e) => {
                    self.error(format!("autosave failed: {e:#}"));
                    self.recovery_written = Some(self.doc.project.clone());
                }
            }
        }
    }

    /// Writes the recovery file now if there are unsaved changes (as the autosave would).
    pub fn autosave_now(&mut self) {
        self.changed_at = None;
        self.autosave();
    }

    fn save_prefs(&self) {
        let Some(dir) = &self.data_dir else { return };
        let prefs = Prefs {
            speed: Some(self.playback.speed),
            looping: Some(self.playback.looping),
            gizmo: self.gizmo.mode,
            corner_trajectories: self.doc.scene_options.corner_trajectories,
        };
        if let Ok(json) = serde_json::to_string_pretty(&prefs) {
            let _ = std::fs::create_dir_all(dir);
            let _ = files::write_atomic(&dir.join("prefs.json"), json.as_bytes());
        }
    }

    // ----- input -----

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let cmd = Modifiers::COMMAND;
        let sc = |m: Modifiers, k: Key| KeyboardShortcut::new(m, k);
        let typing = ctx.egui_wants_keyboard_input();
        let take = |s: KeyboardShortcut| ctx.input_mut(|i| i.consume_shortcut(&s));
        if take(sc(cmd | Modifiers::SHIFT, Key::S)) {
            self.ask_path(DialogKind::SaveAs, None, Some(ctx));
        }
        if take(sc(cmd, Key::S)) {
            self.save(None, Some(ctx));
        }
        if take(sc(cmd, Key::O)) {
            if self.is_dirty() {
                self.request(PendingAction::OpenDialog);
            } else {
                self.ask_path(DialogKind::Open, None, Some(ctx));
            }
        }
        if take(sc(cmd, Key::N)) {
            self.request(PendingAction::New);
        }
        if take(sc(cmd, Key::E)) {
            self.export.show(self.path.as_deref());
        }
        if take(sc(cmd, Key::I)) {
            self.import.show();
        }
        if take(sc(cmd, Key::Q)) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        if typing || self.dialog.is_some() {
            return;
        }
        if take(sc(cmd | Modifiers::SHIFT, Key::Z)) || take(sc(cmd, Key::Y)) {
            self.redo();
        }
        if take(sc(cmd, Key::Z)) {
            self.undo();
        }
        let range = self.doc.motion.time_range();
        if take(sc(Modifiers::NONE, Key::Space)) {
            self.playback.toggle(range);
        }
        if take(sc(Modifiers::NONE, Key::F)) {
            self.viewport.frame_all(self.doc.scene.bounds);
        }
        if take(sc(Modifiers::NONE, Key::Home)) {
            self.playback.time = range.0;
        }
        if take(sc(Modifiers::NONE, Key::End)) {
            self.playback.time = range.1;
        }
        if take(sc(Modifiers::NONE, Key::W)) {
            self.gizmo.mode = GizmoMode::Translate;
        }
        if take(sc(Modifiers::NONE, Key::E)) {
            self.gizmo.mode = GizmoMode::Rotate;
        }
        if take(sc(Modifiers::NONE, Key::Delete)) {
            self.keyframe_action(KeyframeAction::Delete);
        }
        if take(sc(Modifiers::NONE, Key::ArrowUp)) && self.selected > 0 {
            self.select(self.selected - 1);
        }
        if take(sc(Modifiers::NONE, Key::ArrowDown)) {
            self.select(self.selected + 1);
        }
    }

    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        if let Some(p) = dropped.into_iter().next() {
            self.request(PendingAction::Open(p));
        }
    }

    fn close_request(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close && self.is_dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.dialog = Some(Dialog::Unsaved(PendingAction::Close));
        }
    }

    // ----- panels -----

    fn menu_bar(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.add(egui::Button::new("New").shortcut_text("Ctrl+N")).clicked() {
                    self.request(PendingAction::New);
                }
                if ui.add(egui::Button::new("Open…").shortcut_text("Ctrl+O")).clicked() {
                    if self.is_dirty() {
                        self.request(PendingAction::OpenDialog);
                    } else {
                        self.ask_path(DialogKind::Open, None, Some(&ctx));
                    }
                }
                if ui.add(egui::Button::new("Save").shortcut_text("Ctrl+S")).clicked() {
                    self.save(None, Some(&ctx));
                }
                if ui.add(egui::Button::new("Save As…").shortcut_text("Ctrl+Shift+S")).clicked() {
                    self.ask_path(DialogKind::SaveAs, None, Some(&ctx));
                }
                ui.separator();
                if ui.add(egui::Button::new("Import poses…").shortcut_text("Ctrl+I")).clicked() {
                    self.import.show();
                }
                if ui.add(egui::Button::new("Export glTF…").shortcut_text("Ctrl+E")).clicked() {
                    self.export.show(self.path.as_deref());
                }
                ui.separator();
                if ui.add(egui::Button::new("Quit").shortcut_text("Ctrl+Q")).clicked() {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui.add_enabled(self.history.can_undo(), egui::Button::new("Undo").shortcut_text("Ctrl+Z")).clicked()
                {
                    self.undo();
                }
                if ui
                    .add_enabled(self.history.can_redo(), egui::Button::new("Redo").shortcut_text("Ctrl+Shift+Z"))
                    .clicked()
                {
                    self.redo();
                }
                ui.separator();
                for (label, a) in [
                    ("Add keyframe at playhead", KeyframeAction::Add),
                    ("Insert keyframe in segment", KeyframeAction::Insert),
                    ("Duplicate keyframe", KeyframeAction::Duplicate),
                    ("Delete keyframe", KeyframeAction::Delete),
                ] {
                    if ui.button(label).clicked() {
                        self.keyframe_action(a);
                    }
                }
            });
            ui.menu_button("View", |ui| {
                if ui.add(egui::Button::new("Frame all").shortcut_text("F")).clicked() {
                    self.viewport.frame_all(self.doc.scene.bounds);
                }
                ui.separator();
                ui.radio_value(&mut self.gizmo.mode, GizmoMode::Translate, "Move gizmo (W)");
                ui.radio_value(&mut self.gizmo.mode, GizmoMode::Rotate, "Rotate gizmo (E)");
                ui.radio_value(&mut self.gizmo.mode, GizmoMode::Off, "No gizmo");
                ui.separator();
                let mut corners = self.doc.scene_options.corner_trajectories;
                if ui.checkbox(&mut corners, "Corner trajectories").changed() {
                    self.doc.set_corner_trajectories(corners);
                }
            });
            ui.menu_button("Examples", |ui| {
                for (k, e) in EXAMPLES.iter().enumerate() {
                    if k == TURNTABLE {
                        // The paper's examples, then the motions of planar segments.
                        ui.separator();
                    }
                    if ui.button(e.title).clicked() {
                        self.request(PendingAction::Example(k));
                    }
                }
            });
            ui.menu_button("Help", |ui| {
                if ui.button("Keyboard shortcuts").clicked() {
                    self.dialog = Some(Dialog::Shortcuts);
                }
            });
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let name = if self.doc.project.name.is_empty() { "(unnamed)" } else { self.doc.project.name.as_str() };
                ui.label(RichText::new(name).weak());
            });
        });
    }

    fn status_bar(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let file = self.path.as_ref().map_or("unsaved project".to_string(), |p| p.display().to_string());
            ui.label(format!("{file}{}", if self.is_dirty() { " •" } else { "" }));
            ui.separator();
            let f = self.doc.failing_count();
            if f == 0 {
                // Planar and constant segments are counted by kind ("all segments admissible (4 planar)").
                let kinds = self.doc.kinds_summary().map_or(String::new(), |k| format!(" ({k})"));
                // A dip of |q|^2 is a warning, never green.
                match self.doc.low_norm_summary() {
                    None => ui.label(
                        RichText::new(format!("all segments admissible{kinds}")).color(Color32::from_rgb(30, 140, 60)),
                    ),
                    Some(w) => ui.label(
                        RichText::new(format!("all segments admissible{kinds}, but {w}"))
                            .color(Color32::from_rgb(200, 120, 20)),
                    ),
                };
            } else {
                let which = self.doc.failing_summary();
                let text = if f == 1 { format!("segment {which} fails") } else { format!("segments {which} fail") };
                ui.label(RichText::new(text).color(Color32::from_rgb(200, 35, 35)));
            }
            ui.separator();
            if let Some((m, err)) = &self.message {
                let col = if *err { Color32::from_rgb(200, 35, 35) } else { ui.visuals().text_color() };
                ui.label(RichText::new(m).color(col));
            }
            if !self.show_frame_times {
                return;
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.label(
                    RichText::new(format!(
                        "editor {:.2} ms/frame · render call {:.2} ms · solve {:.0} µs",
                        FrameTimes::mean_ms(&self.frame_times.ui),
                        FrameTimes::mean_ms(&self.frame_times.render),
                        self.doc.solve_time.as_secs_f64() * 1e6
                    ))
                    .weak()
                    .small(),
                );
            });
        });
    }

    fn transport(&mut self, ui: &mut Ui) {
        let range = self.doc.motion.time_range();
        let param = self.doc.motion.param_at_time(self.playback.time);
        let times = self.doc.motion.data().times.clone();
        self.playback.ui(ui, range, param, &times);
    }

    fn bottom(&mut self, ui: &mut Ui) {
        let h = ui.available_height().max(290.0);
        ui.columns(2, |cols| {
            cols[0].label(RichText::new("Fig. 1 — admissible region of U^[3] (Theorem 2)").strong());
            let drag = self.regions_plot.ui(&mut cols[0], &self.doc, self.selected, h - 24.0);
            if drag.started {
                self.history.begin(&self.doc.project);
                self.beta_drag = true;
            }
            if let Some(pt) = drag.point
                && let Some(u3) = u3_for_point(&self.doc, self.selected, pt)
            {
                let mut p = self.doc.project.clone();
                p.keyframes[self.selected].u3 = Some(u3);
                self.apply_live(p);
            }
            if drag.ended {
                self.history.end(&self.doc.project);
                self.beta_drag = false;
                self.info(format!("keyframe {}: U^[3] pinned from the Fig. 1 plane", self.selected));
            }
            let ui = &mut cols[1];
            ui.horizontal(|ui| {
                ui.label(RichText::new("Along the motion").strong());
                let names: Vec<String> = std::iter::once("cuboid centre".to_string())
                    .chain(self.doc.project.body_points.iter().enumerate().map(|(i, p)| format!("point {i} {p:?}")))
                    .collect();
                let sel = self.body_point.map_or(0, |i| i + 1);
                let mut s = sel.min(names.len() - 1);
                egui::ComboBox::from_label("Body point").selected_text(names[s].clone()).show_ui(ui, |ui| {
                    for (i, n) in names.iter().enumerate() {
                        ui.selectable_value(&mut s, i, n);
                    }
                });
                self.body_point = s.checked_sub(1);
            });
            if let Some(t) = self.motion_plots.ui(ui, &self.doc, self.body_point, self.playback.time) {
                let (t0, t1) = self.doc.motion.time_range();
                self.playback.time = t.clamp(t0, t1);
            }
        });
    }

    fn viewport_ui(&mut self, ui: &mut Ui, frame: &eframe::Frame) -> Option<Duration> {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        if self.reframe {
            self.viewport.camera = self.doc.scene.camera();
            self.viewport.camera.zoom(1.3);
            self.reframe = false;
        }
        let view = View { camera: self.viewport.camera, rect };
        let sel = self.selected;
        let k = self.doc.project.keyframes[sel].clone();
        let g = if self.dialog.is_none() { self.gizmo.interact(ui, &response, &view, &k) } else { Default::default() };
        if g.started {
            self.history.begin(&self.doc.project);
        }
        if let Some(newk) = g.keyframe {
            let mut p = self.doc.project.clone();
            p.keyframes[sel] = newk;
            self.apply_live(p);
        }
        if g.ended {
            self.history.end(&self.doc.project);
            self.info(format!("keyframe {sel}: moved with the gizmo"));
        }
        self.viewport.camera_input(ui, &response, g.claimed);
        // Click on a keyframe cuboid to select it.
        if response.clicked()
            && !g.claimed
            && let Some(pos) = response.interact_pointer_pos()
        {
            let view = View { camera: self.viewport.camera, rect };
            let offset = glam::DVec3::from_array(self.doc.project.cuboid_offset);
            let mut best: Option<(usize, f32)> = None;
            for i in 0..self.doc.keyframe_count() {
                let p = self.doc.motion.pose(i as f64);
                let c = (p.translation + p.rotation * offset).as_vec3();
                if let Some(s) = view.project(c) {
                    let d = (s - pos).length();
                    if d < 40.0 && best.is_none_or(|(_, bd)| d < bd) {
                        best = Some((i, d));
                    }
                }
            }
            if let Some((i, _)) = best {
                self.select(i);
            }
        }
        let ppp = ui.ctx().pixels_per_point();
        let size = (((rect.width() * ppp).round() as u32).max(1), ((rect.height() * ppp).round() as u32).max(1));
        let key = RenderKey {
            revision: self.doc.revision,
            time: self.playback.time,
            camera: self.viewport.camera,
            size,
            ppp,
        };
        let renders = self.viewport.renders;
        let (doc, t) = (&self.doc, self.playback.time);
        let tex = self.viewport.texture(frame.wgpu_render_state(), key, || doc.scene.frame(&doc.motion, t));
        let rendered = (self.viewport.renders != renders).then_some(self.viewport.last_render);
        match tex {
            Some(id) => egui::Image::new(egui::load::SizedTexture::new(id, rect.size())).paint_at(ui, rect),
            None => {
                ui.painter().rect_filled(rect, 0.0, Color32::from_gray(235));
                ui.painter().text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "3D view: no wgpu renderer",
                    egui::FontId::proportional(16.0),
                    Color32::GRAY,
                );
            }
        }
        let view = View { camera: self.viewport.camera, rect };
        self.gizmo.paint(ui, &view, self.doc.project.keyframes[sel].c);
        // Overlay toolbar.
        let bar = egui::Rect::from_min_size(rect.min + egui::vec2(8.0, 8.0), egui::vec2(rect.width() - 16.0, 24.0));
        ui.scope_builder(egui::UiBuilder::new().max_rect(bar), |ui| {
            ui.horizontal(|ui| {
                ui.selectable_value(&mut self.gizmo.mode, GizmoMode::Translate, "Move (W)");
                ui.selectable_value(&mut self.gizmo.mode, GizmoMode::Rotate, "Rotate (E)");
                ui.selectable_value(&mut self.gizmo.mode, GizmoMode::Off, "Select");
                if ui.button("Frame all (F)").clicked() {
                    self.viewport.frame_all(self.doc.scene.bounds);
                }
            });
        });
        let hint = "orbit: drag · pan: right/middle drag or Shift+drag · zoom: wheel · click a cuboid to select";
        ui.painter().text(
            rect.left_bottom() + egui::vec2(8.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            hint,
            egui::FontId::proportional(11.0),
            Color32::from_gray(110),
        );
        let t = self.playback.time;
        ui.painter().text(
            rect.right_bottom() + egui::vec2(-8.0, -8.0),
            egui::Align2::RIGHT_BOTTOM,
            format!("t = {t:.3} s   s = {:.4}", self.doc.motion.param_at_time(t)),
            egui::FontId::monospace(12.0),
            Color32::from_gray(60),
        );
        if ui.ctx().input(|i| !i.raw.hovered_files.is_empty()) {
            ui.painter().rect_filled(rect, 0.0, Color32::from_black_alpha(90));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "Drop a project file to open it",
                egui::FontId::proportional(22.0),
                Color32::WHITE,
            );
        }
        rendered
    }

    fn dialogs(&mut self, ctx: &egui::Context) {
        let Some(dialog) = self.dialog.clone() else { return };
        let mut close = false;
        match dialog {
            Dialog::Unsaved(action) => {
                egui::Modal::new(egui::Id::unique("unsaved")).show(ctx, |ui| {
                    ui.heading("Unsaved changes");
                    ui.label("The project has changes that are not saved.");
                    ui.horizontal(|ui| {
                        if ui.button("Save").clicked() {
                            close = true;
                            self.dialog = None;
                            self.save(Some(action.clone()), Some(ctx));
                        }
                        if ui.button("Discard").clicked() {
                            close = true;
                            self.dialog = None;
                            self.saved = self.doc.project.clone();
                            self.recovery.clear();
                            self.run_action(action.clone(), Some(ctx));
                        }
                        if ui.button("Cancel").clicked() {
                            close = true;
                            self.dialog = None;
                        }
                    });
                });
                let _ = close;
            }
            Dialog::Recovery(b) => {
                let (rec, project) = *b;
                egui::Modal::new(egui::Id::unique("recovery")).show(ctx, |ui| {
                    ui.heading("Restore unsaved changes?");
                    let from = rec.path.as_ref().map_or("an unsaved project".to_string(), |p| p.display().to_string());
                    ui.label(format!("The last session ended with unsaved changes to {from}."));
                    ui.horizontal(|ui| {
                        if ui.button("Restore").clicked() {
                            self.dialog = None;
                            let saved = rec.path.as_ref().and_then(|p| files::load(p).ok());
                            if self.load_document(project.clone(), rec.path.clone()).is_ok() {
                                self.saved = saved.unwrap_or_else(new_project);
                                self.changed();
                                self.info("restored the unsaved changes");
                            }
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
                        ui.label(RichText::new(e).color(Color32::from_rgb(200, 35, 35)));
                    }
                    ui.horizontal(|ui| {
                        let ok = ui.button(if kind == DialogKind::Open { "Open" } else { "Save" }).clicked() || enter;
                        if ok {
                            keep = false;
                            self.dialog = None;
                            let path = PathBuf::from(text.trim());
                            let r = match kind {
                                DialogKind::Open => self.open_path(&path),
                                DialogKind::SaveAs => self.save_to(&path),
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
                                Err(e) => failure = Some(format!("{e:#}")),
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
                        for (k, v) in [
                            ("Space", "play / pause"),
                            ("Home / End", "jump to start / end"),
                            ("F", "frame all"),
                            ("W / E", "move / rotate gizmo (Ctrl: snap)"),
                            ("Up / Down", "select previous / next keyframe"),
                            ("Delete", "delete keyframe"),
                            ("Ctrl+E", "export glTF"),
                            ("Ctrl+I", "import poses (glTF animation, CSV)"),
                            ("Ctrl+Z", "undo"),
                            ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
                            ("Ctrl+N / O / S", "new / open / save"),
                            ("Ctrl+Shift+S", "save as"),
                            ("Left drag", "orbit"),
                            ("Right or middle drag, Shift+drag", "pan"),
                            ("Wheel", "zoom"),
                        ] {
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

    fn screenshot_step(&mut self, ctx: &egui::Context) {
        let Some(job) = &mut self.screenshot else { return };
        let image = job.image.lock().ok().and_then(|mut g| g.take());
        if let Some(image) = image {
            let [w, h] = image.size;
            let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
            let result = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
                .ok_or_else(|| anyhow!("the screenshot has the wrong size"))
                .and_then(|img| img.save(&job.path).map_err(|e| anyhow!("{}: {e}", job.path.display())));
            match result {
                Ok(()) => eprintln!(
                    "wrote {} ({w}x{h}); editor CPU {:.2} ms/frame (mean over {} frames), render call {:.2} ms",
                    job.path.display(),
                    FrameTimes::mean_ms(&self.frame_times.ui),
                    self.frame_times.ui.len(),
                    FrameTimes::mean_ms(&self.frame_times.render),
                ),
                Err(e) => eprintln!("error: {e:#}"),
            }
            self.screenshot = None;
            self.allow_close = true;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            return;
        }
        if !job.requested {
            if job.frames_left == 0 {
                let slot = job.image.clone();
                let repaint = ctx.clone();
                ctx.request_screenshot(move |image| {
                    if let Ok(mut g) = slot.lock() {
                        *g = Some(image);
                    }
                    repaint.request_repaint();
                });
                job.requested = true;
            } else {
                job.frames_left -= 1;
            }
        }
        ctx.request_repaint();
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
            let failing: Vec<bool> = self.doc.segments.iter().map(|s| s.error.is_some()).collect();
            let times = self.doc.motion.data().times.clone();
            if let Some(a) = keyframes::panel(ui, &self.doc.project, &times, &failing, self.selected) {
                self.keyframe_action(a);
            }
        });
        egui::Panel::right("inspector").resizable(true).default_size(400.0).show(ui, |ui| {
            ui.add_space(4.0);
            if let Some((p, what)) = inspector::ui(ui, &self.doc, self.selected, &mut self.buffers) {
                let _ = self.commit(p, &what);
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
        self.save_prefs();
    }
}
