//! Line plots in PNG with plotters: axis labels with units, legends, shaded spans (the
//! downstroke of each wing) and marked published values. The font (DejaVu Sans) is embedded,
//! so no system font or font library is needed.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use plotters::style::FontStyle;

/// Colours for successive series.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 150, 60),
    RGBColor(150, 60, 170),
    RGBColor(230, 140, 0),
    RGBColor(90, 90, 90),
];

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Dashed line.
    pub dashed: bool,
    /// Line width in pixels.
    pub width: u32,
    /// Draw markers at the points as well.
    pub markers: bool,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            dashed: false,
            width: 2,
            markers: false,
        }
    }
    /// Dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
    /// Thin.
    pub fn thin(mut self) -> Self {
        self.width = 1;
        self
    }
    /// With point markers.
    pub fn with_markers(mut self) -> Self {
        self.markers = true;
        self
    }
}

/// A shaded span of x, e.g. a wing's downstroke.
#[derive(Debug, Clone)]
pub struct Span {
    /// Legend text.
    pub label: String,
    /// Intervals [x0, x1] (a stroke that wraps round the cycle is two intervals).
    pub intervals: Vec<(f64, f64)>,
    /// Colour (drawn translucent).
    pub color: RGBColor,
}

/// A published value, drawn as a black marker with its legend entry.
#[derive(Debug, Clone)]
pub struct Mark {
    /// Legend text.
    pub label: String,
    /// Position.
    pub at: (f64, f64),
}

/// A horizontal or vertical reference line.
#[derive(Debug, Clone)]
pub struct RefLine {
    /// Legend text.
    pub label: String,
    /// x (vertical line) or y (horizontal line) position.
    pub value: f64,
    /// Vertical if true.
    pub vertical: bool,
    /// Colour.
    pub color: RGBColor,
}

/// One chart.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the chart.
    pub title: String,
    /// x axis label with unit.
    pub x_label: String,
    /// y axis label with unit.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Shaded spans.
    pub spans: Vec<Span>,
    /// Published values.
    pub marks: Vec<Mark>,
    /// Reference lines.
    pub lines: Vec<RefLine>,
    /// Fixed x range; otherwise from the data.
    pub x_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: Option<SeriesLabelPosition>,
    /// Fixed y range; otherwise from the data (curves are clipped to it).
    pub y_range: Option<(f64, f64)>,
    /// Extra space above the data, as a fraction of its range (room for the legend).
    pub headroom: f64,
}

impl Panel {
    /// A chart of `series` against time t [s], its y axis `y_label` with `headroom` (the
    /// fraction of the data's range above it); the rest default.
    pub fn against_time(
        title: impl Into<String>,
        y_label: impl Into<String>,
        headroom: f64,
        series: Vec<Series>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: "time t [s]".into(),
            y_label: y_label.into(),
            series,
            headroom,
            ..Default::default()
        }
    }
}

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        return (
            lo - 0.5 * (1.0 + lo.abs()) * 0.1,
            hi + 0.5 * (1.0 + hi.abs()) * 0.1,
        );
    }
    let m = 0.06 * (hi - lo);
    (lo - m, hi + m)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    p: &Panel,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let xs = p
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.0))
        .chain(p.marks.iter().map(|m| m.at.0));
    let (x0, x1) = p.x_range.unwrap_or_else(|| {
        let (a, b) = range(xs);
        let m = (b - a) * 0.06 / 1.12;
        (a + m, b - m)
    });
    let ys = p
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .chain(p.marks.iter().map(|m| m.at.1))
        .chain(p.lines.iter().filter(|l| !l.vertical).map(|l| l.value));
    let (y0, mut y1) = p.y_range.unwrap_or_else(|| range(ys));
    y1 += p.headroom * (y1 - y0);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| anyhow!("plot: {e}"))?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_labels(10)
        .y_labels(8)
        .x_label_formatter(&|x| tick(*x))
        .y_label_formatter(&|y| tick(*y))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(|e| anyhow!("plot: {e}"))?;
    for s in &p.spans {
        let color = s.color;
        let mut first = true;
        for &(a, b) in &s.intervals {
            let rect = Rectangle::new([(a, y0), (b, y1)], color.mix(0.10).filled());
            let drawn = chart
                .draw_series(std::iter::once(rect))
                .map_err(|e| anyhow!("plot: {e}"))?;
            if first {
                drawn.label(&s.label).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 18, y + 6)], color.mix(0.3).filled())
                });
                first = false;
            }
        }
    }
    for l in &p.lines {
        let pts = if l.vertical {
            vec![(l.value, y0), (l.value, y1)]
        } else {
            vec![(x0, l.value), (x1, l.value)]
        };
        let style = l.color.stroke_width(1);
        let color = l.color;
        chart
            .draw_series(DashedLineSeries::new(pts, 6, 4, style))
            .map_err(|e| anyhow!("plot: {e}"))?
            .label(&l.label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(1))
            });
    }
    for s in &p.series {
        let style = s.color.stroke_width(s.width);
        let color = s.color;
        let width = s.width;
        let drawn = if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(s.points.clone(), 8, 5, style))
                .map_err(|e| anyhow!("plot: {e}"))?
        } else {
            chart
                .draw_series(LineSeries::new(s.points.clone(), style))
                .map_err(|e| anyhow!("plot: {e}"))?
        };
        if !s.label.is_empty() {
            drawn.label(&s.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(width))
            });
        }
        if s.markers {
            chart
                .draw_series(
                    s.points
                        .iter()
                        .map(|&q| Circle::new(q, 3, s.color.filled())),
                )
                .map_err(|e| anyhow!("plot: {e}"))?;
        }
    }
    for m in &p.marks {
        chart
            .draw_series(std::iter::once(Cross::new(m.at, 8, BLACK.stroke_width(3))))
            .map_err(|e| anyhow!("plot: {e}"))?
            .label(&m.label)
            .legend(|(x, y)| Cross::new((x + 9, y), 6, BLACK.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(p.legend.clone().unwrap_or(SeriesLabelPosition::UpperRight))
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(150, 150, 150))
        .draw()
        .map_err(|e| anyhow!("plot: {e}"))?;
    Ok(())
}

/// A tick label without trailing zeros ("50", "0.15", "1e-4").
fn tick(v: f64) -> String {
    if v.abs() < 1e-12 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Draws the panels stacked vertically into a PNG of the given width; each panel is
/// `panel_height` pixels high.
pub fn save(path: &Path, panels: &[Panel], width: u32, panel_height: u32) -> Result<()> {
    register_font();
    let h = panel_height * panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (width, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("plot: {e}"))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (a, p) in areas.iter().zip(panels) {
        draw_panel(a, p)?;
    }
    root.present()
        .map_err(|e| anyhow!("writing {}: {e}", path.display()))?;
    Ok(())
}
