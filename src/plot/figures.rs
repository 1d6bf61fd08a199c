//! The figures: panels of particle configurations with a colour bar, and curves with a legend
//! beside the axes (never over the curves). Every axis and bar label carries its unit; ticks are
//! round values ([`ticks`]).

use super::{Figure, PlotResult, SERIES, colour, err, ticks};
use crate::output::read::Snapshot;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

/// Tick labels and axis names readable at print size: a 1000-pixel-wide figure printed 16 cm
/// wide puts 20 px at about 9 pt.
const TICK_PX: u32 = 20;
const AXIS_PX: u32 = 22;
const TITLE_PX: u32 = 24;

/// One panel: a snapshot and its caption.
pub struct Panel<'a> {
    pub snapshot: &'a Snapshot,
    pub caption: String,
}

/// What to colour by: a field, its label with unit, the colour range in shown units, and the
/// factor from the file's units to the shown ones (1e-3 for Pa shown as kPa).
#[derive(Clone, Debug)]
pub struct Colouring {
    pub field: String,
    pub label: String,
    pub range: (f64, f64),
    pub scale: f64,
}

/// A robust colour range for a field over several snapshots (2nd–98th percentile), in the
/// field's units times `scale`.
pub fn field_range(snaps: &[&Snapshot], field: &str, scale: f64) -> (f64, f64) {
    let mut v: Vec<f64> = snaps.iter().filter_map(|s| s.fields.get(field)).flatten().map(|x| x * scale).filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (0.0, 1.0);
    }
    v.sort_by(f64::total_cmp);
    let lo = v[(v.len() as f64 * 0.02) as usize];
    let hi = v[((v.len() as f64 * 0.98) as usize).min(v.len() - 1)];
    if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
}

/// Axis ticks for `[lo, hi]` and the label formatter they need.
fn axis(lo: f64, hi: f64, n: usize) -> (Vec<f64>, usize) {
    (ticks::ticks(lo, hi, n), ticks::decimals(ticks::step(lo, hi, n)))
}

/// A linear axis on `[lo, hi]` whose ticks are ours (plotters' own choice of key points
/// cannot be paired with a label formatter that knows the step).
#[derive(Clone)]
struct Ticked {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ticked {
    fn new(lo: f64, hi: f64, n: usize) -> (Self, usize) {
        let (ticks, decimals) = axis(lo, hi, n);
        (Self { lo, hi, ticks }, decimals)
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, (a, b): (i32, i32)) -> i32 {
        let s = (v - self.lo) / (self.hi - self.lo);
        (a as f64 + s * (b - a) as f64).round() as i32
    }
    fn key_points<H: KeyPointHint>(&self, _hint: H) -> Vec<f64> {
        self.ticks.clone()
    }
    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// A font anchored at its left end and vertical centre.
fn left_centred(font: &FontDesc<'_>) -> TextStyle<'static> {
    TextStyle::from(("sans-serif", font.get_size()).into_font()).pos(Pos::new(HPos::Left, VPos::Center))
}

/// A grid of configuration panels (rows × columns) sharing the axes `xr`, `yr` (m) and one
/// colour bar.
pub struct Configurations<'a> {
    pub title: String,
    pub panels: Vec<Vec<Panel<'a>>>,
    pub colouring: Colouring,
    pub xr: (f64, f64),
    pub yr: (f64, f64),
}

impl Configurations<'_> {
    fn columns(&self) -> usize {
        self.panels.iter().map(|r| r.len()).max().unwrap_or(1).max(1)
    }
    fn panel_size(&self) -> (u32, u32) {
        let cols = self.columns();
        let w: u32 = if cols == 1 { 1100 } else { (2400 / cols as u32).clamp(420, 700) };
        let aspect = (self.yr.1 - self.yr.0) / (self.xr.1 - self.xr.0);
        let h = ((w as f64 - 70.0) * aspect + 100.0).clamp(200.0, 900.0) as u32;
        (w, h)
    }
}

const BAR_W: u32 = 170;

impl Figure for Configurations<'_> {
    fn size(&self) -> (u32, u32) {
        let (w, h) = self.panel_size();
        (w * self.columns() as u32 + BAR_W, h * self.panels.len().max(1) as u32 + 44)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult {
        let cols = self.columns();
        let (panel_w, _) = self.panel_size();
        let (head, body) = root.split_vertically(44);
        head.draw(&Text::new(self.title.clone(), (10, 10), ("sans-serif", TITLE_PX).into_font())).map_err(err)?;
        let (grid, bar) = body.split_horizontally(panel_w * cols as u32);
        let cells = grid.split_evenly((self.panels.len().max(1), cols));
        for (ri, row) in self.panels.iter().enumerate() {
            for (ci, p) in row.iter().enumerate() {
                draw_panel(&cells[ri * cols + ci], p, &self.colouring, self.xr, self.yr)?;
            }
        }
        colour_bar(&bar.margin(30, 30, 10, 10), &self.colouring)
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel<'_>,
    c: &Colouring,
    xr: (f64, f64),
    yr: (f64, f64),
) -> PlotResult {
    let (xt, xd) = Ticked::new(xr.0, xr.1, 6);
    let (yt, yd) = Ticked::new(yr.0, yr.1, 3);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.caption, ("sans-serif", TICK_PX))
        .margin(8)
        .x_label_area_size(48)
        .y_label_area_size(62)
        .build_cartesian_2d(xt, yt)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc(if p.snapshot.three_d { "z (m), side view" } else { "y (m)" })
        .x_label_formatter(&|v| ticks::label(*v, xd))
        .y_label_formatter(&|v| ticks::label(*v, yd))
        .label_style(("sans-serif", TICK_PX - 2))
        .axis_desc_style(("sans-serif", TICK_PX))
        .draw()
        .map_err(err)?;

    // The points, as squares of the mean point spacing, rendered into a bitmap of the plotting
    // area (in the SVG an embedded image: a vector square per point would make the file tens of
    // megabytes) and laid onto it.
    let plot = chart.plotting_area();
    let (w, h) = plot.dim_in_pixel();
    let (base_x, base_y) = plot.get_base_pixel();
    let scale = (w as f64 - 1.0) / (xr.1 - xr.0);
    let spacing = p.snapshot.spacing().unwrap_or(0.003);
    let r = ((spacing * scale).ceil() as i32).clamp(1, 6);
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    {
        let layer = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        let values = p.snapshot.fields.get(&c.field);
        let span = c.range.1 - c.range.0;
        for (i, x) in p.snapshot.x.iter().enumerate() {
            let t = values.map(|v| (v[i] * c.scale - c.range.0) / span).unwrap_or(0.5);
            let (px, py) = chart.backend_coord(&(x[0], x[1]));
            let (px, py) = (px - base_x, py - base_y);
            layer.draw(&Rectangle::new([(px - r / 2, py - r / 2), (px - r / 2 + r, py - r / 2 + r)], colour(t).filled())).map_err(err)?;
        }
        layer.present().map_err(err)?;
    }
    let image = BitMapElement::with_owned_buffer((0, 0), (w, h), rgb).ok_or("plotting failed: bitmap size")?;
    plot.strip_coord_spec().draw(&image).map_err(err)?;
    Ok(())
}

/// A vertical colour bar: the gradient, round ticks, and the label (with unit) on top.
fn colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, c: &Colouring) -> PlotResult {
    let (w, h) = area.dim_in_pixel();
    let (top, bottom) = (40i32, h as i32 - 20);
    let (x0, x1) = (10i32, (w as i32 / 4).max(22));
    let (lo, hi) = c.range;
    let rows = 120;
    for k in 0..rows {
        let y = top + (bottom - top) * k / rows;
        let y1 = top + (bottom - top) * (k + 1) / rows;
        let t = 1.0 - (k as f64 + 0.5) / rows as f64;
        area.draw(&Rectangle::new([(x0, y), (x1, y1)], colour(t).filled())).map_err(err)?;
    }
    area.draw(&Rectangle::new([(x0, top), (x1, bottom)], BLACK.stroke_width(1))).map_err(err)?;
    let font = ("sans-serif", TICK_PX - 2).into_font();
    let (ts, d) = axis(lo, hi, 5);
    for v in ts {
        let y = bottom - ((bottom - top) as f64 * (v - lo) / (hi - lo)).round() as i32;
        area.draw(&PathElement::new(vec![(x1, y), (x1 + 5, y)], BLACK.stroke_width(1))).map_err(err)?;
        area.draw(&Text::new(ticks::label(v, d), (x1 + 8, y), left_centred(&font))).map_err(err)?;
    }
    // The label may be wider than the bar: break it at its last space before the unit.
    for (k, line) in c.label.rsplitn(2, " (").collect::<Vec<_>>().iter().rev().enumerate() {
        let text = if k == 1 { format!("({line}") } else { line.to_string() };
        area.draw(&Text::new(text, (x0, 2 + 18 * k as i32), font.clone())).map_err(err)?;
    }
    Ok(())
}

/// A curve: its name, its pieces (drawn each on its own, never joined), colour and style;
/// `markers` puts a dot on every computed point.
pub struct Curve {
    pub name: String,
    pub segments: Vec<Vec<(f64, f64)>>,
    pub colour: usize,
    pub dashed: bool,
    pub markers: bool,
}

impl Curve {
    /// A curve of one piece.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>, colour: usize, dashed: bool) -> Self {
        Self { name: name.into(), segments: vec![points], colour, dashed, markers: false }
    }
}

/// Curves on one set of axes, the legend beside them.
pub struct Curves {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub curves: Vec<Curve>,
}

const CHART_W: u32 = 1000;
const LEGEND_PX: u32 = 18;

impl Curves {
    fn legend_width(&self) -> u32 {
        let longest = self.curves.iter().map(|c| c.name.chars().count()).max();
        // DejaVu Sans averages about 0.55 em per character.
        longest.map(|n| 70 + (n as f64 * 0.56 * LEGEND_PX as f64) as u32).unwrap_or(0)
    }
    fn style(&self, c: &Curve) -> ShapeStyle {
        let col = SERIES[c.colour % SERIES.len()];
        if c.dashed { col.mix(0.75).stroke_width(2) } else { col.stroke_width(2) }
    }
}

impl Figure for Curves {
    fn size(&self) -> (u32, u32) {
        (CHART_W + self.legend_width(), (650).max(60 + 28 * self.curves.len() as u32))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult {
        let (chart_area, legend) = root.split_horizontally(CHART_W);
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let all = self.curves.iter().flat_map(|c| c.segments.iter().flatten()).filter(finite);
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for p in all {
            (x0, x1, y0, y1) = (x0.min(p.0), x1.max(p.0), y0.min(p.1), y1.max(p.1));
        }
        if !(x0.is_finite() && x1 > x0) {
            (x0, x1) = (if x0.is_finite() { x0 } else { 0.0 }, if x0.is_finite() { x0 + 1.0 } else { 1.0 });
        }
        if !(y0.is_finite() && y1 > y0) {
            (y0, y1) = (if y0.is_finite() { y0 } else { 0.0 }, if y0.is_finite() { y0 + 1.0 } else { 1.0 });
        }
        let pad = 0.05 * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let (xt, xd) = Ticked::new(x0, x1, 8);
        let (yt, yd) = Ticked::new(y0, y1, 6);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(&self.title, ("sans-serif", TITLE_PX))
            .margin(18)
            .x_label_area_size(60)
            .y_label_area_size(90)
            .build_cartesian_2d(xt, yt)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.xlabel)
            .y_desc(&self.ylabel)
            .x_label_formatter(&|v| ticks::label(*v, xd))
            .y_label_formatter(&|v| ticks::label(*v, yd))
            .bold_line_style(BLACK.mix(0.12))
            .light_line_style(TRANSPARENT)
            .label_style(("sans-serif", TICK_PX))
            .axis_desc_style(("sans-serif", AXIS_PX))
            .draw()
            .map_err(err)?;
        for c in &self.curves {
            let style = self.style(c);
            for seg in &c.segments {
                let pts: Vec<(f64, f64)> = seg.iter().filter(finite).cloned().collect();
                if c.dashed {
                    chart.draw_series(DashedLineSeries::new(pts.clone(), 10, 6, style)).map_err(err)?;
                } else {
                    chart.draw_series(LineSeries::new(pts.clone(), style)).map_err(err)?;
                }
                if c.markers {
                    chart.draw_series(pts.iter().map(|p| Circle::new(*p, 5, style.color.filled()))).map_err(err)?;
                }
            }
        }

        // The legend, right of the axes: a sample of each line (and marker), then its name.
        let font = ("sans-serif", LEGEND_PX).into_font();
        let (_, top) = chart.plotting_area().get_base_pixel();
        let top = top - root.get_base_pixel().1 + 4;
        let row = |k: usize| top + 28 * k as i32;
        for (k, c) in self.curves.iter().enumerate() {
            let style = self.style(c);
            let y = row(k);
            if c.dashed {
                for s in [(4, 14), (20, 30), (36, 44)] {
                    legend.draw(&PathElement::new(vec![(s.0, y), (s.1, y)], style)).map_err(err)?;
                }
            } else {
                legend.draw(&PathElement::new(vec![(4, y), (44, y)], style)).map_err(err)?;
            }
            if c.markers {
                legend.draw(&Circle::new((24, y), 5, style.color.filled())).map_err(err)?;
            }
            legend.draw(&Text::new(c.name.clone(), (54, y), left_centred(&font))).map_err(err)?;
        }
        Ok(())
    }
}
