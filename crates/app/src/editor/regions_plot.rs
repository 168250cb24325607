//! The Fig. 1 panel: the plane of `U^[3]`'s coordinates at the selected knot with the
//! admissible region of Theorem 2 and the point of the current data.
//!
//! * First knot: the plane `(beta^1_{0,1}, beta^1_{0,3})`, bounded by the two lines of (27).
//! * Interior knot `l`: `(beta^{l+1}_{0,1}, beta^{l+1}_{0,3})`, bounded by (31) and (32).
//! * Last knot `N`: `(beta^N_{1,0}, beta^N_{1,2})`, bounded by (26).
//!
//! The region (the intersection of the admissible half-planes, convex) is clipped to a box
//! around the view and filled; the vertex, the bisector (or the normal at the last knot) and
//! Algorithm 1's point at distance `gamma` are drawn. Dragging the current point pins
//! `U^[3]` at the knot to the quaternion with the new plane coordinates (the other two
//! coordinates kept) and the motion re-solves live.
//!
//! A knot that touches a planar or constant segment has no region (that segment's `alpha`,
//! `beta` and (21) do not exist): the panel says so ([`Document::knot_notes`]) instead.

use super::document::Document;
use egui::{Color32, RichText, Ui};
use egui_plot::{
    Line, LineStyle, MarkerShape, Plot, PlotBounds, PlotPoint, PlotPoints, PlotTransform, Points, Polygon,
};
use g3motion_solver::regions::{HalfPlane, KnotKind, KnotRegion};

/// Colour of the admissible region.
const REGION_FILL: Color32 = Color32::from_rgba_premultiplied(40, 140, 60, 46);
const OK: Color32 = Color32::from_rgb(25, 70, 210);
const BAD: Color32 = Color32::from_rgb(215, 35, 35);
/// The height kept for the status lines under the plot.
pub const STATUS_HEIGHT: f32 = 64.0;

/// The panel's state.
#[derive(Debug, Default)]
pub struct RegionsPlot {
    dragging: bool,
    transform: Option<PlotTransform>,
    framed: Option<(usize, u64)>,
    refit: u64,
}

/// What the panel did to the point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BetaDrag {
    /// The new plane coordinates, while dragging.
    pub point: Option<[f64; 2]>,
    /// The drag started this frame.
    pub started: bool,
    /// The drag ended this frame.
    pub ended: bool,
}

/// `U^[3]` at knot `k` (in the project's scale and sign) whose plane coordinates are `point`,
/// the two other coordinates those of the current `U^[3]`.
pub fn u3_for_point(doc: &Document, k: usize, point: [f64; 2]) -> Option<[f64; 4]> {
    let d = doc.motion.data();
    let u3 = doc.region(k)?.u3_for(point, &d.q, &d.u, d.u3[k])?;
    let raw = d.to_project_scale(k, u3);
    raw.is_finite().then(|| raw.to_array())
}

/// The segment whose Theorem 2 condition an inequality of knot `k`'s region belongs to, and
/// that condition.
pub fn affected_segment(region: &KnotRegion, equation: &str) -> (usize, &'static str) {
    match region.kind {
        KnotKind::First => (1, "(27)"),
        KnotKind::Interior if equation.starts_with("(31)") => (region.knot, "(26)"),
        KnotKind::Interior => (region.knot + 1, "(27)"),
        KnotKind::Last => (region.knot, "(26)"),
    }
}

/// Readable axis names: `beta^2_0,1` as `β²₀,₁`-like `β^2_{0,1}`.
fn axis_name(s: &str) -> String {
    match s.strip_prefix("beta^").and_then(|r| r.split_once('_')) {
        Some((sup, sub)) => format!("β^{sup}_{{{sub}}}"),
        None => s.to_string(),
    }
}

/// Sutherland–Hodgman: the part of a convex polygon with `normal . x <= offset`.
pub fn clip(poly: &[[f64; 2]], h: &HalfPlane) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    let n = poly.len();
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let (va, vb) = (h.value(a), h.value(b));
        if va <= 0.0 {
            out.push(a);
        }
        if (va < 0.0) != (vb < 0.0) && va != vb {
            let t = va / (va - vb);
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    out
}

/// The part of the line `normal . x = offset` inside the box.
fn line_in_box(h: &HalfPlane, lo: [f64; 2], hi: [f64; 2]) -> Option<[[f64; 2]; 2]> {
    let n = h.normal;
    let nn = n[0] * n[0] + n[1] * n[1];
    if nn.is_nan() || nn <= 0.0 {
        return None;
    }
    let p0 = [n[0] * h.offset / nn, n[1] * h.offset / nn];
    let d = [-n[1], n[0]];
    ray_in_box(p0, d, lo, hi, f64::NEG_INFINITY).map(|(a, b)| [a, b])
}

/// Liang–Barsky: the segment of `p + t d`, `t >= t_min`, inside the box.
fn ray_in_box(p: [f64; 2], d: [f64; 2], lo: [f64; 2], hi: [f64; 2], t_min: f64) -> Option<([f64; 2], [f64; 2])> {
    let (mut t0, mut t1) = (t_min, f64::INFINITY);
    for k in 0..2 {
        if d[k] == 0.0 {
            if p[k] < lo[k] || p[k] > hi[k] {
                return None;
            }
        } else {
            let (a, b) = ((lo[k] - p[k]) / d[k], (hi[k] - p[k]) / d[k]);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    (t0 < t1 && t0.is_finite() && t1.is_finite())
        .then(|| ([p[0] + t0 * d[0], p[1] + t0 * d[1]], [p[0] + t1 * d[0], p[1] + t1 * d[1]]))
}

fn line_colour(equation: &str) -> Color32 {
    if equation.starts_with("(26)") {
        Color32::from_rgb(150, 60, 180)
    } else if equation.starts_with("(31)") {
        Color32::from_rgb(200, 110, 20)
    } else if equation.ends_with("second") {
        Color32::from_rgb(40, 100, 200)
    } else {
        Color32::from_rgb(20, 140, 150)
    }
}

/// The default view of a region: vertex, current point, Algorithm 1's point and the origin.
fn fit_bounds(region: &KnotRegion, alg_point: Option<[f64; 2]>) -> PlotBounds {
    let mut pts = vec![region.current, [0.0, 0.0]];
    pts.extend(region.vertex);
    pts.extend(alg_point);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pts.iter().filter(|p| p[0].is_finite() && p[1].is_finite()) {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-6);
    let pad = 0.35 * span;
    PlotBounds::from_min_max([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad])
}

impl RegionsPlot {
    /// The screen position of the current point at the last frame (for tests and picking).
    pub fn point_screen_pos(&self, point: [f64; 2]) -> Option<egui::Pos2> {
        self.transform.as_ref().map(|t| t.position_from_point(&PlotPoint::new(point[0], point[1])))
    }

    /// Shows the panel for keyframe `i`'s knot.
    pub fn ui(&mut self, ui: &mut Ui, doc: &Document, i: usize, total_height: f32) -> BetaDrag {
        let k = doc.knot(i);
        let height = (total_height - STATUS_HEIGHT - 34.0).max(100.0);
        let mut out = BetaDrag::default();
        let notes = doc.knot_notes(k);
        let region = match (notes.is_empty(), doc.region(k)) {
            // A planar or constant segment at the knot: its alpha, beta and (21) do not exist,
            // so neither does the region; say why instead of plotting zeros.
            (false, _) => {
                ui.label(RichText::new(format!("Knot {i}: no region of Theorem 2")).strong());
                for note in notes {
                    ui.label(note);
                }
                ui.label(
                    RichText::new("There is no point to drag here; U^[3] can still be pinned in the inspector.")
                        .weak()
                        .small(),
                );
                self.cancel_drag(&mut out);
                return out;
            }
            (true, Some(r)) => r.clone(),
            (true, None) => {
                ui.label("No region: the frame (6) of an adjacent segment is singular.");
                self.cancel_drag(&mut out);
                return out;
            }
        };
        let n = doc.keyframe_count() - 1;
        let alg_point = match region.kind {
            KnotKind::Last => region.point_at(doc.project.last_knot_distance),
            _ => region.point_at(doc.project.gamma),
        };
        ui.horizontal(|ui| {
            let title = match region.kind {
                KnotKind::First => format!("Knot 0 — (27), segment {}", doc.segment_label(1)),
                KnotKind::Interior => format!(
                    "Knot {i} — (31) of segment {}, (32) of segment {}",
                    doc.segment_label(k),
                    doc.segment_label(k + 1)
                ),
                KnotKind::Last => format!("Knot {n} — (26), segment {}", doc.segment_label(k)),
            };
            ui.label(RichText::new(title).strong());
            if ui.small_button("Fit").on_hover_text("Fit the view to the region's vertex and the point").clicked() {
                self.refit += 1;
            }
        });
        // Does a drag of the point start now? Decided from the last frame's transform.
        let press = ui.input(|i| if i.pointer.primary_pressed() { i.pointer.press_origin() } else { None });
        if let (Some(p), Some(t)) = (press, &self.transform)
            && t.frame().contains(p)
        {
            let sp = t.position_from_point(&PlotPoint::new(region.current[0], region.current[1]));
            if (sp - p).length() < 12.0 {
                self.dragging = true;
                out.started = true;
            }
        }
        let dragging = self.dragging;
        let key = (k, self.refit);
        let refit = self.framed != Some(key);
        self.framed = Some(key);
        let fit = fit_bounds(&region, alg_point);
        let inside = region.current_admissible;
        let axes = region.axes();
        let resp = Plot::new(("fig1", k))
            .height(height)
            .data_aspect(1.0)
            .allow_drag(!dragging)
            .allow_boxed_zoom(false)
            .allow_double_click_reset(false)
            .x_axis_label(axis_name(&axes[0]))
            .y_axis_label(axis_name(&axes[1]))
            .legend(
                egui_plot::Legend::default()
                    .position(egui_plot::Corner::LeftBottom)
                    .background_alpha(0.6)
                    .text_style(egui::TextStyle::Small),
            )
            .show(ui, |pui| {
                if refit {
                    pui.set_plot_bounds(fit);
                }
                let b = pui.plot_bounds();
                let (w, h) = (b.width().max(1e-9), b.height().max(1e-9));
                let lo = [b.min()[0] - 2.0 * w, b.min()[1] - 2.0 * h];
                let hi = [b.max()[0] + 2.0 * w, b.max()[1] + 2.0 * h];
                let mut poly = vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
                for hp in &region.half_planes {
                    poly = clip(&poly, hp);
                }
                if poly.len() >= 3 {
                    pui.polygon(
                        Polygon::new("admissible region", PlotPoints::from(poly))
                            .fill_color(REGION_FILL)
                            .stroke(egui::Stroke::NONE)
                            .allow_hover(false),
                    );
                }
                for hp in &region.half_planes {
                    if let Some(seg) = line_in_box(hp, lo, hi) {
                        pui.line(
                            Line::new(hp.equation, PlotPoints::from(seg.to_vec()))
                                .color(line_colour(hp.equation))
                                .width(2.0),
                        );
                    }
                }
                if let (Some(v), Some(d)) = (region.vertex, region.direction) {
                    if let Some((a, b2)) = ray_in_box(v, d, lo, hi, 0.0) {
                        let label = if region.kind == KnotKind::Last { "normal of (26)" } else { "bisector" };
                        pui.line(
                            Line::new(label, PlotPoints::from(vec![a, b2]))
                                .color(Color32::from_gray(110))
                                .style(LineStyle::dashed_dense())
                                .width(1.2),
                        );
                    }
                    pui.points(
                        Points::new("vertex", PlotPoints::from(vec![v]))
                            .shape(MarkerShape::Square)
                            .radius(4.0)
                            .color(Color32::from_gray(60)),
                    );
                }
                if let Some(a) = alg_point {
                    let name =
                        if region.kind == KnotKind::Last { "Algorithm 1 (distance)" } else { "Algorithm 1 (γ)" };
                    pui.points(
                        Points::new(name, PlotPoints::from(vec![a]))
                            .shape(MarkerShape::Diamond)
                            .filled(false)
                            .radius(6.0)
                            .color(Color32::from_rgb(90, 90, 200)),
                    );
                }
                pui.points(
                    Points::new("U^[3] (drag)", PlotPoints::from(vec![region.current]))
                        .shape(MarkerShape::Circle)
                        .radius(if dragging { 8.0 } else { 6.5 })
                        .color(if inside { OK } else { BAD }),
                );
                // The pointer's plane coordinates, also beyond the plot's edge while dragging.
                let latest = pui.ctx().input(|i| i.pointer.latest_pos());
                if dragging { latest.map(|p| pui.plot_from_screen(p)) } else { None }
            });
        self.transform = Some(resp.transform);
        if dragging {
            if let Some(p) = resp.inner
                && p.x.is_finite()
                && p.y.is_finite()
            {
                out.point = Some([p.x, p.y]);
            }
            if !ui.input(|i| i.pointer.primary_down()) {
                self.dragging = false;
                out.ended = true;
            }
        }
        if resp.response.hovered()
            && !dragging
            && let Some(pos) = ui.input(|i| i.pointer.hover_pos())
        {
            let sp = resp.transform.position_from_point(&PlotPoint::new(region.current[0], region.current[1]));
            if (sp - pos).length() < 12.0 {
                ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
            }
        }
        // A fixed height for the status, so that the panel's layout does not move with it.
        egui::ScrollArea::vertical()
            .id_salt("fig1-status")
            .max_height(STATUS_HEIGHT)
            .min_scrolled_height(STATUS_HEIGHT)
            .auto_shrink([false, false])
            .show(ui, |ui| Self::status(ui, doc, &region));
        out
    }

    /// Ends a drag when the knot has no region any more (so that the edit's undo step closes).
    fn cancel_drag(&mut self, out: &mut BetaDrag) {
        self.transform = None;
        if self.dragging {
            self.dragging = false;
            out.ended = true;
        }
    }

    fn status(ui: &mut Ui, doc: &Document, region: &KnotRegion) {
        let p = region.current;
        let violated = region.violated(p);
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(format!("point ({:.4}, {:.4})", p[0], p[1])).monospace());
            if violated.is_empty() {
                ui.label(RichText::new("inside the region").color(Color32::from_rgb(30, 140, 60)));
            } else {
                ui.label(RichText::new(format!("outside: {} violated", violated.join(", "))).color(BAD));
            }
            if let (Some(c37), Some((s1, s2))) = (region.condition_37, region.sigma) {
                let t = format!(
                    "σ1 = {s1:+}, σ2 = {s2:+}: (37) {}",
                    if c37 { "holds" } else { "fails — the region is empty" }
                );
                ui.label(RichText::new(t).color(if c37 { Color32::GRAY } else { BAD }));
            }
        });
        for eq in &violated {
            let (l, cond) = affected_segment(region, eq);
            let status = doc.segments.get(l - 1).and_then(|s| s.error.clone());
            let l = doc.segment_label(l);
            let text = match status {
                Some(e) => format!("{eq} violated: Theorem 2's {cond} fails for segment {l}; {e}"),
                None => format!(
                    "{eq} violated: Theorem 2's {cond} fails for segment {l}, which is still admissible \
                     (Theorem 2 is sufficient, not necessary)"
                ),
            };
            ui.label(RichText::new(text).color(BAD).small());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_a_box_by_a_half_plane() {
        let sq = vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
        let h = HalfPlane { normal: [1.0, 0.0], offset: 0.0, equation: "(27), first" };
        let c = clip(&sq, &h);
        assert_eq!(c.len(), 4);
        assert!(c.iter().all(|p| p[0] <= 1e-12));
        let seg = line_in_box(&h, [-1.0, -1.0], [1.0, 1.0]).unwrap();
        assert!(seg.iter().all(|p| p[0].abs() < 1e-12));
    }

    #[test]
    fn the_point_round_trips_through_u3() {
        let p = g3motion_solver::Project::from_json(crate::editor::examples::EXAMPLES[1].json).unwrap();
        let doc = Document::new(p).unwrap();
        for k in [0, 2, 5] {
            let r = doc.region(k).unwrap().clone();
            let target = [r.current[0] + 0.5, r.current[1] - 0.25];
            let u3 = u3_for_point(&doc, k, target).unwrap();
            let mut q = doc.project.clone();
            q.keyframes[k].u3 = Some(u3);
            let d2 = Document::new(q).unwrap();
            let c = d2.region(k).unwrap().current;
            assert!((c[0] - target[0]).abs() < 1e-6 && (c[1] - target[1]).abs() < 1e-6, "{k}: {c:?} {target:?}");
        }
    }
}
