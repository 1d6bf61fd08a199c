//! Everything written to a run's output folder, always atomically (see [`atomic`]):
//! - `particles_NNNNN.vtu` + `particles.pvd`, `grid_NNNNN.vtu` + `grid.pvd` (ParaView),
//! - `time_series.csv` (one row per snapshot), `summary.json`, `case.toml` (the case as run),
//! - `checkpoint.bin` (resume with `talus run --resume`).

pub mod atomic;
pub mod checkpoint;
pub mod read;
pub mod vtu;

use atomic::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The output index: snapshots written so far and the time-series table.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct OutputIndex {
    pub particles: Vec<(f64, String)>,
    pub grid: Vec<(f64, String)>,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

pub struct OutputWriter {
    pub dir: PathBuf,
    pub index: OutputIndex,
}

impl OutputWriter {
    pub fn create(dir: &Path) -> std::io::Result<Self> {
        std::fs::create_dir_all(dir)?;
        Ok(Self { dir: dir.to_path_buf(), index: OutputIndex::default() })
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Record a particle snapshot file (already written) and rewrite the PVD.
    pub fn add_particles(&mut self, time: f64, name: String) -> std::io::Result<()> {
        self.index.particles.push((time, name));
        vtu::write_pvd(&self.path("particles.pvd"), &self.index.particles)
    }

    pub fn add_grid(&mut self, time: f64, name: String) -> std::io::Result<()> {
        self.index.grid.push((time, name));
        vtu::write_pvd(&self.path("grid.pvd"), &self.index.grid)
    }

    /// Append a row to the time series and rewrite `time_series.csv`.
    pub fn add_row(&mut self, columns: &[&str], row: Vec<f64>) -> std::io::Result<()> {
        if self.index.columns.is_empty() {
            self.index.columns = columns.iter().map(|s| s.to_string()).collect();
        }
        self.index.rows.push(row);
        let mut s = self.index.columns.join(",");
        s.push('\n');
        for r in &self.index.rows {
            let cells: Vec<String> = r.iter().map(|v| format!("{v:.10e}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        write_atomic(&self.path("time_series.csv"), s.as_bytes())
    }

    pub fn write_json(&self, name: &str, value: &impl Serialize) -> std::io::Result<()> {
        let s = serde_json::to_string_pretty(value).map_err(std::io::Error::other)?;
        write_atomic(&self.path(name), s.as_bytes())
    }

    /// Drop entries after `time` (used when resuming from a checkpoint).
    pub fn truncate_after(&mut self, time: f64) {
        let keep = |t: f64| t <= time * (1.0 + 1e-12) + 1e-300;
        self.index.particles.retain(|(t, _)| keep(*t));
        self.index.grid.retain(|(t, _)| keep(*t));
        if let Some(col) = self.index.columns.iter().position(|c| c == "time") {
            self.index.rows.retain(|r| keep(r[col]));
        }
    }
}
