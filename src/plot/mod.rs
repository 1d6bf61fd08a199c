//! PNG figures with plotters' bitmap backend and an embedded DejaVu font: no system fonts, no
//! display. Two kinds of figure: particle configurations coloured by a field (one panel per
//! time, runs side by side for comparisons), and curves against time.

pub mod figures;
pub mod report;

use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::Once;

pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
pub type PlotResult<T = ()> = Result<T, String>;

static FONT: Once = Once::new();

/// Make the embedded font available as "sans-serif".
pub fn init() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

pub fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("plotting failed: {e:?}")
}

/// Viridis-like colour map on [0, 1] (piecewise linear through 6 anchors of matplotlib's viridis).
pub fn colour(t: f64) -> RGBColor {
    const A: [(f64, [f64; 3]); 6] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.2, [65.0, 68.0, 135.0]),
        (0.4, [42.0, 120.0, 142.0]),
        (0.6, [34.0, 168.0, 132.0]),
        (0.8, [122.0, 209.0, 81.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let k = A.iter().position(|a| a.0 >= t).unwrap_or(5).max(1);
    let (t0, c0) = A[k - 1];
    let (t1, c1) = A[k];
    let s = (t - t0) / (t1 - t0);
    let c = |i: usize| (c0[i] + s * (c1[i] - c0[i])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// Distinct colours for curves of several runs.
pub const SERIES: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Draw a vertical colour bar with its range and label.
pub fn colour_bar(area: &Area<'_>, lo: f64, hi: f64, label: &str) -> PlotResult {
    let (w, h) = area.dim_in_pixel();
    let top = 30i32;
    let bottom = h as i32 - 30;
    let x0 = 10i32;
    let x1 = (w as i32 / 4).max(x0 + 12);
    for y in top..bottom {
        let t = 1.0 - (y - top) as f64 / (bottom - top) as f64;
        area.draw(&Rectangle::new([(x0, y), (x1, y + 1)], colour(t).filled())).map_err(err)?;
    }
    let font = ("sans-serif", 14).into_font();
    for (k, t) in [0.0, 0.5, 1.0].iter().enumerate() {
        let y = bottom - ((bottom - top) as f64 * t) as i32;
        let v = lo + t * (hi - lo);
        area.draw(&Text::new(format!("{v:.3}"), (x1 + 4, y - 7), font.clone())).map_err(err)?;
        let _ = k;
    }
    area.draw(&Text::new(label.to_string(), (x0, 6), font)).map_err(err)?;
    Ok(())
}
