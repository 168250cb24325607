//! Plots along the motion, against time: the angular speed `|omega|`, and the curvature and
//! torsion of a body point's trajectory (the exact rational Bézier curve of degree 8 of each
//! solved segment). Knots are marked by vertical lines; G^3 continuity shows as continuous
//! torsion across them. Failing segments (display fallback) have no exact trajectory and are
//! left out of the curvature and torsion plots. Clicking a plot moves the playhead.

use super::document::Document;
use egui::{Color32, Ui};
use egui_plot::{Line, LineStyle, Plot, PlotPoints, VLine};
use g3motion_solver::trajectory::CurveGeometry;
use glam::DVec3;

/// Samples per segment.
pub const SAMPLES: usize = 96;

/// Sampled curves, one polyline per segment.
#[derive(Clone, Debug, Default)]
pub struct MotionCurves {
    /// `(revision, body point)` the samples belong to.
    pub key: Option<(u64, Option<usize>)>,
    /// `|omega|` (rad/s) per segment.
    pub angular_speed: Vec<Vec<[f64; 2]>>,
    /// Curvature per solved segment.
    pub curvature: Vec<Vec<[f64; 2]>>,
    /// Torsion per solved segment.
    pub torsion: Vec<Vec<[f64; 2]>>,
    /// Knot times.
    pub knots: Vec<f64>,
    /// Failing segments' time spans.
    pub failing: Vec<(f64, f64)>,
}

impl MotionCurves {
    /// Samples the document's motion for body point `point` (`None`: the cuboid centre).
    pub fn sample(doc: &Document, point: Option<usize>) -> Self {
        let m = &doc.motion;
        let p_hat = point
            .and_then(|i| doc.project.body_points.get(i).copied())
            .map_or(DVec3::from_array(doc.project.cuboid_offset), DVec3::from_array);
        let mut out =
            MotionCurves { key: Some((doc.revision, point)), knots: m.data().times.clone(), ..Default::default() };
        for (li, seg) in m.segments().iter().enumerate() {
            let s0 = li as f64;
            let mut w = Vec::with_capacity(SAMPLES + 1);
            for i in 0..=SAMPLES {
                let s = s0 + i as f64 / SAMPLES as f64;
                let t = m.time_at_param(s);
                let v = m.pose_velocity_at_time(t).angular.length();
                if t.is_finite() && v.is_finite() {
                    w.push([t, v]);
                }
            }
            out.angular_speed.push(w);
            let Some(curve) = seg.trajectory(p_hat) else {
                out.failing.push((m.time_at_param(s0), m.time_at_param(s0 + 1.0)));
                continue;
            };
            let (mut k, mut tau) = (Vec::with_capacity(SAMPLES + 1), Vec::with_capacity(SAMPLES + 1));
            for i in 0..=SAMPLES {
                let u = i as f64 / SAMPLES as f64;
                let t = m.time_at_param(s0 + u);
                let g = CurveGeometry::new(&curve.derivatives(u));
                if t.is_finite() && g.curvature.is_finite() {
                    k.push([t, g.curvature]);
                }
                if t.is_finite() && g.torsion.is_finite() {
                    tau.push([t, g.torsion]);
                }
            }
            out.curvature.push(k);
            out.torsion.push(tau);
        }
        out
    }
}

/// The plots' state.
#[derive(Debug, Default)]
pub struct MotionPlots {
    curves: MotionCurves,
}

impl MotionPlots {
    /// The sampled curves (resampled when the document or the point changed).
    pub fn curves(&mut self, doc: &Document, point: Option<usize>) -> &MotionCurves {
        if self.curves.key != Some((doc.revision, point)) {
            self.curves = MotionCurves::sample(doc, point);
        }
        &self.curves
    }

    /// Three stacked plots with a shared time axis; returns a time clicked.
    pub fn ui(&mut self, ui: &mut Ui, doc: &Document, point: Option<usize>, time: f64) -> Option<f64> {
        let curves = self.curves(doc, point).clone();
        let h = ((ui.available_height() - 12.0) / 3.0).max(60.0);
        let link = ui.scope_id().with("motion-plots-x");
        let mut clicked = None;
        type Series<'a> = (&'a str, &'a str, &'a Vec<Vec<[f64; 2]>>, Color32);
        let plots: [Series<'_>; 3] = [
            ("angular speed", "|ω| (rad/s)", &curves.angular_speed, Color32::from_rgb(200, 90, 30)),
            ("curvature", "κ", &curves.curvature, Color32::from_rgb(40, 110, 200)),
            ("torsion", "τ", &curves.torsion, Color32::from_rgb(150, 50, 160)),
        ];
        for (i, (name, ylabel, data, colour)) in plots.into_iter().enumerate() {
            let last = i == 2;
            let resp = Plot::new(("motion-plot", name))
                .height(h)
                .link_axis(link, [true, false])
                .link_cursor(link, [true, false])
                .y_axis_label(ylabel)
                .y_axis_min_width(48.0)
                .show_x(true)
                .x_axis_label(if last { "time (s)" } else { "" })
                .allow_boxed_zoom(false)
                .show(ui, |pui| {
                    for (k, seg) in data.iter().enumerate() {
                        let mut line = Line::new(name, PlotPoints::from(seg.clone())).color(colour).width(1.8);
                        if k > 0 {
                            line = line.id(egui::Id::unique((name, k)));
                        }
                        pui.line(line);
                    }
                    for (a, b) in &curves.failing {
                        pui.vline(VLine::new("failing", *a).color(Color32::from_rgb(220, 40, 40)).width(1.0));
                        pui.vline(VLine::new("failing", *b).color(Color32::from_rgb(220, 40, 40)).width(1.0));
                    }
                    for t in &curves.knots {
                        pui.vline(
                            VLine::new("knots", *t)
                                .color(Color32::from_gray(150))
                                .style(LineStyle::dashed_loose())
                                .width(1.0)
                                .allow_hover(false),
                        );
                    }
                    pui.vline(VLine::new("playhead", time).color(Color32::from_rgb(240, 160, 20)).width(1.5));
                    if pui.response().clicked() { pui.pointer_coordinate().map(|p| p.x) } else { None }
                });
            if let Some(t) = resp.inner {
                clicked = Some(t);
            }
        }
        clicked
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torsion_is_continuous_at_interior_knots() {
        let p = g3motion_solver::Project::from_json(crate::editor::examples::EXAMPLES[1].json).unwrap();
        let doc = Document::new(p).unwrap();
        let c = MotionCurves::sample(&doc, None);
        assert_eq!(c.torsion.len(), 5);
        for w in c.torsion.windows(2) {
            let (a, b) = (w[0][w[0].len() - 1][1], w[1][0][1]);
            assert!((a - b).abs() <= 1e-5 * (1.0 + a.abs()), "{a} vs {b}");
        }
        assert!(c.angular_speed.iter().flatten().all(|p| p[1] >= 0.0));
    }
}
