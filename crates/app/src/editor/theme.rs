//! The editor's colours and spacing: the light theme, and the colours of statuses (admissible,
//! warning, failure) shared by the status bar, the inspector and the import and export windows.

use egui::Color32;

/// A failure: a failing segment, a refused edit, an error message.
pub const BAD: Color32 = Color32::from_rgb(200, 35, 35);
/// Admissible (all segments solve).
pub const GOOD: Color32 = Color32::from_rgb(30, 140, 60);
/// A warning (admissible, but something to look at).
pub const WARN: Color32 = Color32::from_rgb(200, 120, 20);
/// A finished import or export.
pub const DONE: Color32 = Color32::from_rgb(20, 120, 40);

/// Sets the editor's theme on a context: light, with a little more spacing between items.
pub fn apply(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Light);
    let mut style = (*ctx.global_style()).clone();
    style.spacing.item_spacing = egui::vec2(6.0, 4.0);
    ctx.set_global_style(style);
}
