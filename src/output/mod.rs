//! Everything written to a run's output folder, always atomically (see [`atomic`]):
//! - `particles_NNNNN.vtu` + `particles.pvd`, `grid.vtu` (the mesh, once) and, when a case asks
//!   for nodal fields, `grid_NNNNN.vtu` + `grid.pvd` (ParaView; see [`vtu`]),
//! - `time_series.csv` (one row per snapshot), `steps.csv` (one row per attempted step, see
//!   [`steps`]), `summary.json`, `case.toml` (the case as run),
//! - `checkpoint.bin` (resume with `talus run --resume`).

pub mod atomic;
pub mod checkpoint;
pub mod folder;
pub mod read;
pub mod steps;
pub mod vtk_encoding;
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
    /// Rows may hold NaN (a quantity undefined for the case, e.g. the left front of a column
    /// against a wall); JSON has no NaN, so it is stored as null.
    #[serde(with = "nan_as_null")]
    pub rows: Vec<Vec<f64>>,
}

mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(rows: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        let opt: Vec<Vec<Option<f64>>> = rows.iter().map(|r| r.iter().map(|v| (!v.is_nan()).then_some(*v)).collect()).collect();
        opt.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        let opt = Vec::<Vec<Option<f64>>>::deserialize(d)?;
        Ok(opt.into_iter().map(|r| r.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect()).collect())
    }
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

    /// Append a row to the time series and rewrite `time_series.csv`. A value undefined for the
    /// run (NaN: the left front of a column against a wall, the front of a body narrower than a
    /// cell) is an empty field, which spreadsheets and pandas read as missing.
    pub fn add_row(&mut self, columns: &[&str], row: Vec<f64>) -> std::io::Result<()> {
        if self.index.columns.is_empty() {
            self.index.columns = columns.iter().map(|s| s.to_string()).collect();
        }
        self.index.rows.push(row);
        let mut s = self.index.columns.join(",");
        s.push('\n');
        for r in &self.index.rows {
            let cells: Vec<String> = r.iter().map(|v| if v.is_nan() { String::new() } else { format!("{v:.10e}") }).collect();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_index_with_undefined_values_survives_the_round_trip() {
        // A column against a wall has no left front: NaN in the table must read back as NaN
        // (resuming such a run once failed here).
        let index = OutputIndex {
            particles: vec![(0.0, "particles_00000.vtu".into())],
            grid: vec![],
            columns: vec!["time".into(), "front_left".into()],
            rows: vec![vec![0.0, f64::NAN], vec![0.5, 1.25]],
        };
        let back: OutputIndex = serde_json::from_str(&serde_json::to_string(&index).unwrap()).unwrap();
        assert_eq!(back.rows[1], vec![0.5, 1.25]);
        assert!(back.rows[0][1].is_nan() && back.rows[0][0] == 0.0);
    }
}
