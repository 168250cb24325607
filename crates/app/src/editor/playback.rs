//! Playback: the playhead, play/pause, speed and looping, and the transport bar.

use egui::Ui;
use serde::{Deserialize, Serialize};

/// Speeds offered, as factors of real time.
pub const SPEED_RANGE: (f64, f64) = (0.25, 4.0);

/// The playback state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Playback {
    /// The playhead in seconds.
    pub time: f64,
    /// Whether time advances.
    pub playing: bool,
    /// Speed factor.
    pub speed: f64,
    /// Whether playback wraps around at the end.
    pub looping: bool,
}

impl Default for Playback {
    fn default() -> Self {
        Playback { time: 0.0, playing: false, speed: 1.0, looping: true }
    }
}

impl Playback {
    /// Advances by `dt` seconds of wall time within `range`; returns whether the time changed.
    /// At the end without looping playback stops there.
    pub fn advance(&mut self, dt: f64, range: (f64, f64)) -> bool {
        let (t0, t1) = range;
        if !self.playing || dt.is_nan() || dt <= 0.0 || !dt.is_finite() {
            return false;
        }
        let before = self.time;
        let mut t = self.time + dt * self.speed.clamp(SPEED_RANGE.0, SPEED_RANGE.1);
        if t > t1 {
            if self.looping && t1 > t0 {
                t = t0 + (t - t0).rem_euclid(t1 - t0);
            } else {
                t = t1;
                self.playing = false;
            }
        }
        self.time = t.clamp(t0, t1);
        self.time != before
    }

    /// Starts or stops; starting at the end (without looping) starts from the beginning.
    pub fn toggle(&mut self, range: (f64, f64)) {
        if self.playing {
            self.playing = false;
        } else {
            if self.time >= range.1 {
                self.time = range.0;
            }
            self.playing = true;
        }
    }

    /// Keeps the playhead inside `range` (after the motion changed).
    pub fn clamp(&mut self, range: (f64, f64)) {
        if !self.time.is_finite() {
            self.time = range.0;
        }
        self.time = self.time.clamp(range.0, range.1);
    }

    /// The transport bar: jump to start, Play/Pause, jump to end, the Time slider, the speed,
    /// Loop, and the readout of time, spline parameter and the segment at the playhead
    /// (`segment`, its label: "3", or "3a" where the interval has an inner knot). Returns whether
    /// anything changed.
    pub fn ui(&mut self, ui: &mut Ui, range: (f64, f64), param: f64, segment: &str, keyframe_times: &[f64]) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            if ui.button("|<").on_hover_text("Jump to start (Home)").clicked() {
                self.time = range.0;
                changed = true;
            }
            if ui.button("<").on_hover_text("Previous keyframe").clicked()
                && let Some(t) = keyframe_times.iter().rev().find(|t| **t < self.time - 1e-9)
            {
                self.time = *t;
                changed = true;
            }
            let label = if self.playing { "Pause" } else { "Play" };
            if ui.add_sized([56.0, 20.0], egui::Button::new(label)).on_hover_text("Play / pause (Space)").clicked() {
                self.toggle(range);
                changed = true;
            }
            if ui.button(">").on_hover_text("Next keyframe").clicked()
                && let Some(t) = keyframe_times.iter().find(|t| **t > self.time + 1e-9)
            {
                self.time = *t;
                changed = true;
            }
            if ui.button(">|").on_hover_text("Jump to end (End)").clicked() {
                self.time = range.1;
                changed = true;
            }
            ui.separator();
            // The rest from the right, so that Loop and Speed are never clipped: the Time slider
            // takes what is left between them and the buttons.
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                changed |= ui.checkbox(&mut self.looping, "Loop").changed();
                ui.spacing_mut().slider_width = 90.0;
                let mut sp = self.speed;
                let r = ui.add(
                    egui::Slider::new(&mut sp, SPEED_RANGE.0..=SPEED_RANGE.1)
                        .logarithmic(true)
                        .text("Speed")
                        .suffix("×")
                        .fixed_decimals(2),
                );
                if r.changed() && sp.is_finite() {
                    self.speed = sp.clamp(SPEED_RANGE.0, SPEED_RANGE.1);
                    changed = true;
                }
                ui.separator();
                ui.label(egui::RichText::new(format!("s = {param:.4} ({segment})")).monospace()).on_hover_text(
                    "The spline parameter s in [0, N] at the playhead (N segments, the halves of an \
                     interval with an inner knot counted apart), and the segment it is on",
                );
                // The slider's value box and label take about 110 points.
                ui.spacing_mut().slider_width = (ui.available_width() - 110.0).max(60.0);
                let mut t = self.time;
                let r = ui.add(
                    egui::Slider::new(&mut t, range.0..=range.1)
                        .text("Time")
                        .suffix(" s")
                        .fixed_decimals(3)
                        .clamping(egui::SliderClamping::Always),
                );
                if r.changed() && t.is_finite() {
                    self.time = t.clamp(range.0, range.1);
                    changed = true;
                }
            });
        });
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn advances_loops_and_stops() {
        let mut p = Playback { playing: true, ..Playback::default() };
        assert!(p.advance(0.5, (0.0, 1.0)));
        assert!((p.time - 0.5).abs() < 1e-12);
        p.advance(0.75, (0.0, 1.0));
        assert!((p.time - 0.25).abs() < 1e-12, "{}", p.time);
        p.looping = false;
        p.advance(2.0, (0.0, 1.0));
        assert_eq!(p.time, 1.0);
        assert!(!p.playing);
        p.toggle((0.0, 1.0));
        assert_eq!(p.time, 0.0);
        p.speed = 2.0;
        p.advance(0.25, (0.0, 1.0));
        assert!((p.time - 0.5).abs() < 1e-12);
    }
}
