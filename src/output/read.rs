//! Reading a run's output back (for `talus plot` and `talus compare`): particle snapshots from
//! VTU, the PVD index, the time series.

use std::collections::BTreeMap;
use std::path::Path;
use vtkio::model::{Attribute, DataSet, Piece};

/// One particle snapshot: positions in the vertical plane and scalar fields by name (vectors and
/// tensors as their first component are not kept). A 3D snapshot (any point off z = 0) is read
/// as its side view (x, z), projected along y: for an axisymmetric deposit about an axis on
/// x = 0 (the quarter model) the outer envelope of that projection is its radial profile.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    pub time: f64,
    pub x: Vec<[f64; 2]>,
    /// Whether the run was 3D (`x` is then the side view (x, z)).
    pub three_d: bool,
    /// 3D: each point's y, the coordinate the side view projects away (empty in 2D).
    pub depth: Vec<f64>,
    /// The run's dimension, 2 or 3 (a volume per point is an area in 2D).
    pub dimension: usize,
    pub fields: BTreeMap<String, Vec<f64>>,
}

impl Snapshot {
    /// Mean point spacing: the mean volume per point to the power 1/dimension (m).
    pub fn spacing(&self) -> Option<f64> {
        let v = self.fields.get("volume")?;
        let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
        Some(mean.powf(1.0 / self.dimension.max(2) as f64))
    }
}

pub fn read_snapshot(path: &Path, time: f64) -> Result<Snapshot, String> {
    let v = super::vtk_encoding::import(path)?;
    let DataSet::UnstructuredGrid { pieces, .. } = v.data else {
        return Err(format!("{}: not an unstructured grid", path.display()));
    };
    let Some(Piece::Inline(p)) = pieces.into_iter().next() else {
        return Err(format!("{}: no inline piece", path.display()));
    };
    let pts: Vec<f64> = p.points.cast_into().ok_or_else(|| format!("{}: unreadable points", path.display()))?;
    let three_d = pts.chunks(3).any(|c| c[2] != 0.0);
    let x = pts.chunks(3).map(|c| if three_d { [c[0], c[2]] } else { [c[0], c[1]] }).collect();
    let depth = if three_d { pts.chunks(3).map(|c| c[1]).collect() } else { Vec::new() };
    let mut fields = BTreeMap::new();
    for a in p.data.point {
        if let Attribute::DataArray(d) = a
            && let Some(v) = d.data.cast_into::<f64>()
            && v.len() == pts.len() / 3
        {
            fields.insert(d.name, v);
        }
    }
    Ok(Snapshot { time, x, three_d, depth, dimension: if three_d { 3 } else { 2 }, fields })
}

/// Entries (time, file) of a PVD collection.
pub fn read_pvd(path: &Path) -> Result<Vec<(f64, String)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let attr = |line: &str, name: &str| -> Option<String> {
        let i = line.find(&format!("{name}=\""))? + name.len() + 2;
        Some(line[i..i + line[i..].find('"')?].to_string())
    };
    let mut out = Vec::new();
    for line in text.lines().filter(|l| l.contains("<DataSet")) {
        let t = attr(line, "timestep").and_then(|s| s.parse().ok()).ok_or_else(|| format!("{}: bad DataSet line", path.display()))?;
        let f = attr(line, "file").ok_or_else(|| format!("{}: bad DataSet line", path.display()))?;
        out.push((t, f));
    }
    Ok(out)
}

/// A CSV time series as columns by name.
#[derive(Clone, Debug, Default)]
pub struct Series {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

pub fn read_series(path: &Path) -> Result<Series, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let columns: Vec<String> =
        lines.next().ok_or_else(|| format!("{}: empty", path.display()))?.split(',').map(|s| s.to_string()).collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                // An empty field is a value undefined for the run (see OutputWriter::add_row).
                .map(|v| {
                    if v.is_empty() { Ok(f64::NAN) } else { v.parse::<f64>().map_err(|_| format!("{}: bad number {v:?}", path.display())) }
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Series { columns, rows })
}
