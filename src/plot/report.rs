//! `talus plot DIR` and `talus compare DIR…`: figures from a run's output folder.

use super::figures::{Colouring, Curve, Panel, configurations, curves, field_range};
use crate::output::read::{Series, Snapshot, read_pvd, read_series, read_snapshot};
use std::path::{Path, PathBuf};

/// A run's output read back.
pub struct RunOutput {
    pub dir: PathBuf,
    pub label: String,
    pub series: Series,
    pub snapshots: Vec<(f64, String)>,
}

impl RunOutput {
    pub fn open(dir: &Path) -> Result<Self, String> {
        let series = read_series(&dir.join("time_series.csv"))?;
        let snapshots = read_pvd(&dir.join("particles.pvd"))?;
        let label = std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
            .and_then(|v| v["formulation"].as_str().map(|s| s.to_string()))
            .unwrap_or_else(|| dir.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default());
        Ok(Self { dir: dir.to_path_buf(), label, series, snapshots })
    }

    /// Dimensionless time of each snapshot (or the time, when no scales were given).
    fn snapshot_clock(&self) -> (Vec<f64>, &'static str) {
        let t = self.series.column("time").unwrap_or_default();
        match self.series.column("T") {
            Some(tt) => (self.snapshots.iter().map(|(ts, _)| interp(&t, &tt, *ts)).collect(), "T"),
            None => (self.snapshots.iter().map(|s| s.0).collect(), "t (s)"),
        }
    }

    /// The snapshot nearest each requested clock value (and the last one for `None`).
    pub fn pick(&self, clocks: &[Option<f64>]) -> Result<Vec<(f64, Snapshot)>, String> {
        let (clock, _) = self.snapshot_clock();
        clocks
            .iter()
            .map(|c| {
                let k = match c {
                    Some(v) => (0..clock.len())
                        .min_by(|&a, &b| (clock[a] - v).abs().partial_cmp(&(clock[b] - v).abs()).unwrap())
                        .ok_or("no snapshots")?,
                    None => clock.len().checked_sub(1).ok_or("no snapshots")?,
                };
                let (t, f) = &self.snapshots[k];
                Ok((clock[k], read_snapshot(&self.dir.join(f), *t)?))
            })
            .collect()
    }

    pub fn clock_name(&self) -> &'static str {
        self.snapshot_clock().1
    }
}

fn interp(x: &[f64], y: &[f64], at: f64) -> f64 {
    if x.is_empty() {
        return at;
    }
    for k in 1..x.len() {
        if at <= x[k] {
            let s = (at - x[k - 1]) / (x[k] - x[k - 1]).max(1e-300);
            return y[k - 1] + s * (y[k] - y[k - 1]);
        }
    }
    *y.last().unwrap()
}

/// Axes that hold every point of the snapshots, with a margin.
fn frame(snaps: &[&Snapshot]) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for s in snaps {
        for p in &s.x {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
    }
    let m = 0.04 * (x1 - x0).max(y1 - y0);
    ((x0 - m, x1 + m), (y0.min(0.0), y1 + m))
}

const FIELDS: [(&str, &str); 2] = [("plastic_strain", "plastic strain"), ("pressure", "pressure (Pa)")];

/// Figures of one run: configurations at the given clock values (and the last), coloured by
/// plastic strain and by pressure, and its curves.
pub fn plot_run(dir: &Path, clocks: &[f64]) -> Result<Vec<PathBuf>, String> {
    let run = RunOutput::open(dir)?;
    let mut want: Vec<Option<f64>> = clocks.iter().map(|&c| Some(c)).collect();
    want.push(None);
    let snaps = run.pick(&want)?;
    let refs: Vec<&Snapshot> = snaps.iter().map(|s| &s.1).collect();
    let (xr, yr) = frame(&refs);
    let mut written = Vec::new();
    for (field, label) in FIELDS {
        let c = Colouring { field: field.into(), label: label.into(), range: field_range(&refs, field) };
        let panels: Vec<Vec<Panel<'_>>> = snaps
            .iter()
            .map(|(clk, s)| vec![Panel { snapshot: s, caption: format!("{} = {clk:.2}   (t = {:.4} s)", run.clock_name(), s.time) }])
            .collect();
        let path = dir.join(format!("configurations_{field}.png"));
        configurations(&path, &format!("{} — coloured by {label}", run.label), &panels, &c, xr, yr)?;
        written.push(path);
    }
    written.extend(plot_curves(&[&run], dir)?);
    Ok(written)
}

/// Curves of one or several runs against their clock.
pub fn plot_curves(runs: &[&RunOutput], out: &Path) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    let groups: [(&str, &str, &[&str]); 3] = [
        ("energy", "energy (J/m)", &["kinetic_energy", "strain_energy"]),
        ("runout", "front position (m)", &["front_right", "front_left"]),
        ("heights", "height (m)", &["max_height", "corner_left_height", "corner_right_height"]),
    ];
    for (name, ylabel, cols) in groups {
        let mut cs = Vec::new();
        for (ri, run) in runs.iter().enumerate() {
            let x = run.series.column("T").or_else(|| run.series.column("time")).unwrap_or_default();
            for (ci, col) in cols.iter().enumerate() {
                if let Some(y) = run.series.column(col) {
                    cs.push(Curve {
                        name: format!("{} {col}", run.label),
                        points: x.iter().cloned().zip(y).collect(),
                        colour: ri,
                        dashed: ci > 0,
                    });
                }
            }
        }
        if cs.is_empty() {
            continue;
        }
        let path = out.join(format!("{name}.png"));
        curves(&path, &format!("{ylabel} against {}", runs[0].clock_name()), runs[0].clock_name(), ylabel, &cs, &[])?;
        written.push(path);
    }
    Ok(written)
}
