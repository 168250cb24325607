//! A log-log plot of errors against spacing, drawn with plotters into a PNG.

use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::path::Path;

/// One curve: a name, a colour and the points `(x, y)` (positive).
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Colour.
    pub colour: RGBColor,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// Registers the font plotters draws text with (egui's default font, bundled).
fn register_font() {
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
}

/// Where the legend covers the fewest points of the curves (each line sampled at 16 points per
/// segment, in the plot's log coordinates): a corner (lower right on a tie), else a place of a
/// 9 x 9 grid over the plotting area.
fn legend_position(series: &[Series], xr: (f64, f64), yr: (f64, f64), size: (u32, u32)) -> SeriesLabelPosition {
    // The legend's extent as fractions of the plotting area: about 21 px a line, 8 px a
    // character and 40 px for the sample line and padding; the area is the image less the
    // caption, the label areas and the margins.
    let (pw, ph) = (f64::from(size.0).max(200.0) - 106.0, f64::from(size.1).max(200.0) - 110.0);
    let chars = series.iter().map(|s| s.name.chars().count()).max().unwrap_or(0) as f64;
    let (w, h) = (((chars * 8.0 + 40.0) / pw).min(1.0), ((series.len() as f64 * 21.0 + 10.0) / ph).min(1.0));
    let norm = |v: f64, (lo, hi): (f64, f64)| (v.ln() - lo.ln()) / (hi.ln() - lo.ln());
    let mut samples = Vec::new();
    for s in series {
        let p: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
        for pair in p.windows(2) {
            let (a, b) = ((norm(pair[0].0, xr), norm(pair[0].1, yr)), (norm(pair[1].0, xr), norm(pair[1].1, yr)));
            samples.extend((0..=16).map(|k| {
                let f = k as f64 / 16.0;
                (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
            }));
        }
        samples.extend(p.iter().map(|&(x, y)| (norm(x, xr), norm(y, yr))));
    }
    let covered = |(x0, y0): (f64, f64)| {
        samples.iter().filter(|&&(x, y)| x >= x0 && x <= x0 + w && y >= y0 && y <= y0 + h).count()
    };
    // The corners first (a tie keeps the first), then a grid of other places inside the area.
    let corners = [(1.0 - w, 0.0), (1.0 - w, 1.0 - h), (0.0, 0.0), (0.0, 1.0 - h)];
    let grid = (0..=8).flat_map(|i| (0..=8).map(move |j| (i as f64 / 8.0 * (1.0 - w), j as f64 / 8.0 * (1.0 - h))));
    let mut best = (usize::MAX, (1.0 - w, 0.0));
    for origin in corners.into_iter().chain(grid) {
        let c = covered(origin);
        if c < best.0 {
            best = (c, origin);
        }
    }
    // Pixels from the plotting area's upper-left corner, a little inside.
    let (u0, v0) = best.1;
    SeriesLabelPosition::Coordinate(
        (u0 * pw).round() as i32 + if u0 > 0.0 { -6 } else { 6 },
        ((1.0 - v0 - h) * ph).round() as i32 + if v0 > 0.0 { 6 } else { -6 },
    )
}

/// Draws `series` on log-log axes into `path` (PNG, `w x h`).
///
/// # Errors
/// When the file cannot be written.
pub fn loglog(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    size: (u32, u32),
) -> Result<()> {
    register_font();
    let pts = || series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0 > 0.0 && p.1 > 0.0);
    let (xmin, xmax) = pts().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (ymin, ymax) = pts().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    if !(xmin.is_finite() && ymin.is_finite()) {
        return Err(anyhow!("nothing to plot"));
    }
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d((xmin / 1.5..xmax * 1.5).log_scale(), (ymin / 5.0..ymax * 5.0).log_scale())
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .x_labels(8)
        .x_label_formatter(&|v| {
            let s = format!("{v:.4}");
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        })
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    for s in series {
        let c = s.colour;
        let p: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
        chart
            .draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))
            .map_err(|e| anyhow!("{e}"))?
            .label(s.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(p.iter().map(|&q| Circle::new(q, 4, c.filled()))).map_err(|e| anyhow!("{e}"))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(legend_position(series, (xmin / 1.5, xmax * 1.5), (ymin / 5.0, ymax * 5.0), size))
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    root.present().map_err(|e| anyhow!("{}: {e}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod legend_tests {
    use super::*;

    fn series(points: Vec<(f64, f64)>) -> Vec<Series> {
        vec![Series { name: "a curve".into(), colour: RED, points }]
    }

    #[test]
    fn the_legend_avoids_the_curves() {
        let (xr, yr) = ((1.0, 1e4), (1e-3, 1.0));
        let size = (900, 600);
        // Its top edge, in pixels from the top of the plotting area.
        let top = |p: SeriesLabelPosition| match p {
            SeriesLabelPosition::Coordinate(_, y) => y,
            other => panic!("{other:?}"),
        };
        // A curve along the bottom: the legend goes up, above the lower half.
        let low = series(vec![(1.0, 1.2e-3), (10.0, 1.2e-3), (100.0, 1.2e-3), (1e3, 1.2e-3), (1e4, 1.2e-3)]);
        assert!(top(legend_position(&low, xr, yr, size)) < 200);
        // A curve along the top: the lower right corner.
        let high = series(vec![(1.0, 0.9), (1e4, 0.9)]);
        match legend_position(&high, xr, yr, size) {
            SeriesLabelPosition::Coordinate(x, y) => assert!(x > 400 && y > 350, "{x}, {y}"),
            other => panic!("{other:?}"),
        }
    }
}
