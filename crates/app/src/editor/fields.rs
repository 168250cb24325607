//! Validated numeric input: text fields that commit only parsed, finite, accepted values.
//!
//! While a field is being edited its text lives in a side buffer ([`FieldBuffers`]) keyed by the
//! field's id, so what the user typed survives frames and refusals. A value is committed when
//! the field loses focus (or Enter is pressed) and the text parses as a finite number that the
//! field's check accepts; otherwise the text stays in the buffer, the field is outlined red and
//! the reason is shown under it. Escape reverts to the current value.

use egui::{Color32, Id, RichText, Ui};
use std::collections::HashMap;

/// Texts being edited and the refusals of the last commit attempt, per field id.
#[derive(Default, Debug)]
pub struct FieldBuffers {
    texts: HashMap<Id, String>,
    errors: HashMap<Id, String>,
}

impl FieldBuffers {
    /// Forgets every buffer (after the project changed under the fields, e.g. undo).
    pub fn clear(&mut self) {
        self.texts.clear();
        self.errors.clear();
    }

    /// The refusal shown for a field, if any.
    pub fn error(&self, id: Id) -> Option<&str> {
        self.errors.get(&id).map(String::as_str)
    }

    /// All refusals currently shown (for tests and the status bar).
    pub fn errors(&self) -> impl Iterator<Item = &str> {
        self.errors.values().map(String::as_str)
    }
}

/// Parses one number: finite only (`NaN`, `inf` and text are refused).
///
/// # Errors
/// A message naming what is wrong.
pub fn parse_number(text: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err("enter a number".into());
    }
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("`{t}` is not a finite number")),
        Err(_) => Err(format!("`{t}` is not a number")),
    }
}

/// Formats a value for display in a field that is not being edited: 6 significant digits.
pub fn format_short(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        format!("{x:.4e}")
    }
}

/// Formats a value for editing: round-trippable to about 10 digits.
pub fn format_number(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-4..1e7).contains(&a) {
        let s = format!("{x:.10}");
        let s = s.trim_end_matches('0');
        s.trim_end_matches('.').to_string()
    } else {
        format!("{x:.9e}")
    }
}

/// How a vector field is checked before it is committed.
pub type Check<'a> = &'a dyn Fn(&[f64]) -> Result<(), String>;

/// A row of `values.len()` number fields with one label; returns the new vector when the user
/// committed a valid edit of any component.
///
/// Each component's text edit is labelled `"{label} {names[i]}"` for accessibility (and tests),
/// or `label` alone for a single component.
#[allow(clippy::too_many_arguments)]
pub fn vector_row(
    ui: &mut Ui,
    buffers: &mut FieldBuffers,
    id: Id,
    label: &str,
    names: &[&str],
    values: &[f64],
    enabled: bool,
    check: Check<'_>,
) -> Option<Vec<f64>> {
    let mut committed = None;
    let width = match values.len() {
        1 => 110.0,
        2 | 3 => 76.0,
        _ => 60.0,
    };
    let mut first_error: Option<String> = None;
    ui.horizontal(|ui| {
        for (i, v) in values.iter().enumerate() {
            let fid = id.with(i);
            let name = if values.len() == 1 {
                label.to_string()
            } else {
                format!("{label} {}", names.get(i).copied().unwrap_or("?"))
            };
            let editing = buffers.texts.contains_key(&fid);
            let mut text = buffers.texts.get(&fid).cloned().unwrap_or_else(|| format_short(*v));
            let has_error = buffers.errors.contains_key(&fid);
            let mut edit = egui::TextEdit::singleline(&mut text).desired_width(width);
            if has_error {
                edit = edit.text_color(Color32::from_rgb(200, 30, 30));
            }
            let short = names.get(i).copied().unwrap_or("");
            if !short.is_empty() {
                ui.label(RichText::new(short).weak());
            }
            let resp = ui.add_enabled(enabled, edit).accessible_name(name.clone());
            let resp = resp.on_hover_text(&name);
            if resp.gained_focus() && !editing {
                // Edit at full precision.
                buffers.texts.insert(fid, format_number(*v));
            }
            if resp.changed() {
                buffers.texts.insert(fid, text.clone());
            }
            let escape = resp.has_focus() && ui.input(|inp| inp.key_pressed(egui::Key::Escape));
            if escape {
                buffers.texts.remove(&fid);
                buffers.errors.remove(&fid);
                continue;
            }
            // Commit when focus leaves (Enter, Tab, click elsewhere), or at once when the text was
            // set without focus (assistive technology, tests).
            let external = resp.changed() && !resp.has_focus();
            if (resp.lost_focus() && (editing || resp.changed())) || external {
                let typed = buffers.texts.get(&fid).cloned().unwrap_or(text);
                match parse_number(&typed) {
                    Ok(x) => {
                        let mut candidate = values.to_vec();
                        candidate[i] = x;
                        match check(&candidate) {
                            Ok(()) => {
                                buffers.texts.remove(&fid);
                                buffers.errors.remove(&fid);
                                let unchanged = format_number(*v) == typed.trim() || x == *v;
                                if !unchanged {
                                    committed = Some(candidate);
                                }
                            }
                            Err(e) => {
                                buffers.errors.insert(fid, e);
                            }
                        }
                    }
                    Err(e) => {
                        buffers.errors.insert(fid, format!("{name}: {e}"));
                    }
                }
            }
            if let Some(e) = buffers.errors.get(&fid) {
                first_error.get_or_insert_with(|| e.clone());
                ui.painter().rect_stroke(
                    resp.rect.expand(1.0),
                    2.0,
                    egui::Stroke::new(1.5, Color32::from_rgb(210, 40, 40)),
                    egui::StrokeKind::Outside,
                );
            }
        }
    });
    if let Some(e) = first_error {
        ui.label(RichText::new(format!("! {e}")).color(Color32::from_rgb(200, 30, 30)).small());
    }
    committed
}

/// A single number field: `vector_row` with one component.
pub fn number(
    ui: &mut Ui,
    buffers: &mut FieldBuffers,
    id: Id,
    label: &str,
    value: f64,
    check: &dyn Fn(f64) -> Result<(), String>,
) -> Option<f64> {
    let c = |v: &[f64]| check(v[0]);
    vector_row(ui, buffers, id, label, &[""], &[value], true, &c).map(|v| v[0])
}

/// Accepts every finite value.
pub fn any(_: &[f64]) -> Result<(), String> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_non_finite_and_text() {
        assert!(parse_number("nan").is_err());
        assert!(parse_number("inf").is_err());
        assert!(parse_number("-infinity").is_err());
        assert!(parse_number("abc").is_err());
        assert!(parse_number("").is_err());
        assert_eq!(parse_number(" 1.5e-3 "), Ok(1.5e-3));
    }

    #[test]
    fn formats_round_numbers_compactly() {
        assert_eq!(format_number(1.0), "1");
        assert_eq!(format_number(0.25), "0.25");
        assert_eq!(format_number(-2.5), "-2.5");
        assert_eq!(format_number(0.0), "0");
        assert!(format_number(1e-9).contains('e'));
    }
}
