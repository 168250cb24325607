//! The editor's commands and their keyboard shortcuts, in one table ([`COMMANDS`]) that the key
//! handling, the menu's shortcut texts and the Help > Keyboard shortcuts window all read.
//!
//! (Named `actions` so as not to be confused with [`crate::commands`], the CLI's subcommands.)

use super::EditorApp;
use super::dialogs::PendingAction;
use crate::editor::files::DialogKind;
use crate::editor::gizmo::GizmoMode;
use crate::editor::keyframes::KeyframeAction;
use egui::{Key, KeyboardShortcut, Modifiers};

/// Something the editor can be told to do from the keyboard or the menu.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// File > Save As….
    SaveAs,
    /// File > Save.
    Save,
    /// File > Open….
    Open,
    /// File > New.
    New,
    /// File > Export glTF….
    Export,
    /// File > Import poses….
    Import,
    /// File > Quit.
    Quit,
    /// Edit > Redo.
    Redo,
    /// Edit > Undo.
    Undo,
    /// Play or pause.
    PlayPause,
    /// View > Frame all.
    FrameAll,
    /// Jump to the start.
    JumpStart,
    /// Jump to the end.
    JumpEnd,
    /// The move gizmo.
    MoveGizmo,
    /// The rotate gizmo.
    RotateGizmo,
    /// Delete the selected keyframe.
    DeleteKeyframe,
    /// Select the previous keyframe.
    SelectPrevious,
    /// Select the next keyframe.
    SelectNext,
}

/// A command with its shortcuts.
#[derive(Clone, Copy, Debug)]
pub struct Command {
    /// What it does.
    pub action: Action,
    /// Its shortcuts; the first is the one the menu shows.
    pub keys: &'static [KeyboardShortcut],
    /// Whether it works while a text field has the keyboard or a dialog is open.
    pub always: bool,
}

const fn key(modifiers: Modifiers, key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(modifiers, key)
}
const CMD: Modifiers = Modifiers::COMMAND;
const CMD_SHIFT: Modifiers = Modifiers { shift: true, ..Modifiers::COMMAND };
const NONE: Modifiers = Modifiers::NONE;

const fn command(action: Action, keys: &'static [KeyboardShortcut], always: bool) -> Command {
    Command { action, keys, always }
}

/// Every command with a shortcut, in the order the keys are tested: a shortcut with Shift comes
/// before the same one without (egui matches Ctrl+S on Ctrl+Shift+S too).
pub const COMMANDS: &[Command] = &[
    command(Action::SaveAs, &[key(CMD_SHIFT, Key::S)], true),
    command(Action::Save, &[key(CMD, Key::S)], true),
    command(Action::Open, &[key(CMD, Key::O)], true),
    command(Action::New, &[key(CMD, Key::N)], true),
    command(Action::Export, &[key(CMD, Key::E)], true),
    command(Action::Import, &[key(CMD, Key::I)], true),
    command(Action::Quit, &[key(CMD, Key::Q)], true),
    command(Action::Redo, &[key(CMD_SHIFT, Key::Z), key(CMD, Key::Y)], false),
    command(Action::Undo, &[key(CMD, Key::Z)], false),
    command(Action::PlayPause, &[key(NONE, Key::Space)], false),
    command(Action::FrameAll, &[key(NONE, Key::F)], false),
    command(Action::JumpStart, &[key(NONE, Key::Home)], false),
    command(Action::JumpEnd, &[key(NONE, Key::End)], false),
    command(Action::MoveGizmo, &[key(NONE, Key::W)], false),
    command(Action::RotateGizmo, &[key(NONE, Key::E)], false),
    command(Action::DeleteKeyframe, &[key(NONE, Key::Delete)], false),
    command(Action::SelectPrevious, &[key(NONE, Key::ArrowUp)], false),
    command(Action::SelectNext, &[key(NONE, Key::ArrowDown)], false),
];

/// The rows of the Help window: the commands of a row (their keys joined by " / ") and what
/// they do.
pub const HELP: &[(&[Action], &str)] = &[
    (&[Action::PlayPause], "play / pause"),
    (&[Action::JumpStart, Action::JumpEnd], "jump to start / end"),
    (&[Action::FrameAll], "frame all"),
    (&[Action::MoveGizmo, Action::RotateGizmo], "move / rotate gizmo (Ctrl: snap)"),
    (&[Action::SelectPrevious, Action::SelectNext], "select previous / next keyframe"),
    (&[Action::DeleteKeyframe], "delete keyframe"),
    (&[Action::Export], "export glTF"),
    (&[Action::Import], "import poses (glTF animation, CSV)"),
    (&[Action::Undo], "undo"),
    (&[Action::Redo], "redo"),
    (&[Action::New, Action::Open, Action::Save], "new / open / save"),
    (&[Action::SaveAs], "save as"),
];

/// The mouse's rows of the Help window.
pub const MOUSE_HELP: &[(&str, &str)] =
    &[("Left drag", "orbit"), ("Right or middle drag, Shift+drag", "pan"), ("Wheel", "zoom")];

fn shortcuts_of(action: Action) -> &'static [KeyboardShortcut] {
    COMMANDS.iter().find(|c| c.action == action).map_or(&[], |c| c.keys)
}

fn modifiers_text(m: Modifiers) -> String {
    let mut s = String::new();
    if m.command || m.ctrl {
        s.push_str("Ctrl+");
    }
    if m.alt {
        s.push_str("Alt+");
    }
    if m.shift {
        s.push_str("Shift+");
    }
    s
}

fn shortcut_text(k: &KeyboardShortcut) -> String {
    format!("{}{}", modifiers_text(k.modifiers), k.logical_key.name())
}

/// The shortcut the menu shows for `action` ("Ctrl+Shift+S"), empty if it has none.
pub fn menu_text(action: Action) -> String {
    shortcuts_of(action).first().map(shortcut_text).unwrap_or_default()
}

/// A Help row's keys: each command's shortcuts joined by ", ", the commands by " / ", with the
/// modifiers written once when the commands share them ("Ctrl+N / O / S").
pub fn help_keys(actions: &[Action]) -> String {
    let per: Vec<&[KeyboardShortcut]> = actions.iter().map(|&a| shortcuts_of(a)).collect();
    let first = per.first().and_then(|k| k.first()).map(|k| k.modifiers);
    let shared = actions.len() > 1 && per.iter().all(|k| k.len() == 1 && Some(k[0].modifiers) == first);
    if shared {
        let names: Vec<&str> = per.iter().map(|k| k[0].logical_key.name()).collect();
        return format!("{}{}", first.map(modifiers_text).unwrap_or_default(), names.join(" / "));
    }
    per.iter().map(|keys| keys.iter().map(shortcut_text).collect::<Vec<_>>().join(", ")).collect::<Vec<_>>().join(" / ")
}

impl EditorApp {
    /// Runs the commands whose shortcuts were pressed this frame.
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        for c in COMMANDS {
            // A command run above may have opened a dialog: test again for every command.
            if !c.always && (ctx.egui_wants_keyboard_input() || self.dialog.is_some()) {
                continue;
            }
            if c.keys.iter().any(|k| ctx.input_mut(|i| i.consume_shortcut(k))) {
                self.run_command(c.action, ctx);
            }
        }
    }

    /// Does what `action` says (from a shortcut or the menu).
    pub(super) fn run_command(&mut self, action: Action, ctx: &egui::Context) {
        let range = self.doc.motion.time_range();
        match action {
            Action::SaveAs => self.ask_path(DialogKind::SaveAs, None, Some(ctx)),
            Action::Save => self.save(None, Some(ctx)),
            Action::Open => {
                if self.is_dirty() {
                    self.request(PendingAction::OpenDialog);
                } else {
                    self.ask_path(DialogKind::Open, None, Some(ctx));
                }
            }
            Action::New => self.request(PendingAction::New),
            Action::Export => self.export.show(self.path.as_deref()),
            Action::Import => self.import.show(),
            Action::Quit => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
            Action::Redo => self.redo(),
            Action::Undo => self.undo(),
            Action::PlayPause => self.playback.toggle(range),
            Action::FrameAll => self.viewport.frame_all(self.doc.scene.bounds),
            Action::JumpStart => self.playback.time = range.0,
            Action::JumpEnd => self.playback.time = range.1,
            Action::MoveGizmo => self.gizmo.mode = GizmoMode::Translate,
            Action::RotateGizmo => self.gizmo.mode = GizmoMode::Rotate,
            Action::DeleteKeyframe => self.keyframe_action(KeyframeAction::Delete),
            Action::SelectPrevious => {
                if self.selected > 0 {
                    self.select(self.selected - 1);
                }
            }
            Action::SelectNext => self.select(self.selected + 1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn help_and_menu_texts() {
        assert_eq!(help_keys(&[Action::New, Action::Open, Action::Save]), "Ctrl+N / O / S");
        assert_eq!(help_keys(&[Action::Redo]), "Ctrl+Shift+Z, Ctrl+Y");
        assert_eq!(help_keys(&[Action::JumpStart, Action::JumpEnd]), "Home / End");
        assert_eq!(help_keys(&[Action::SelectPrevious, Action::SelectNext]), "Up / Down");
        assert_eq!(menu_text(Action::SaveAs), "Ctrl+Shift+S");
        assert_eq!(menu_text(Action::Redo), "Ctrl+Shift+Z");
        assert_eq!(menu_text(Action::FrameAll), "F");
    }
}
