//! ParaView output: particles as VTU point clouds (one vertex cell per point), the background
//! grid as a VTU mesh, and PVD collections that index the snapshots in time.
//!
//! Files are VTK XML (vtkio's model and writer), binary, zlib-compressed: VTK's
//! `vtkZLibDataCompressor` layout with 64-bit headers, read by ParaView ≥ 5.0 and VTK ≥ 6.
//! vtkio's own compressing encoder feeds the compressor one value at a time (0.3 s per MB, a
//! third of a quick run's time); so vtkio writes the arrays uncompressed and [`compress`] packs
//! each into VTK's 32 KiB blocks with flate2, one block per call. Float32
//! by default (`output.precision = "double"` for Float64), and carry their simulated time as the
//! `TimeValue` field that ParaView shows. The grid's mesh does not change during a run: it is
//! written once (`grid.vtu`, with the fixity); nodal fields, when a case asks for them, go into
//! `grid_NNNNN.vtu` snapshots.
//!
//! Particle fields ([`ParticleField`]): displacement, velocity, acceleration (vectors), Cauchy
//! stress (tensor), pressure p = −tr σ / 3 (Pa, compression positive), von Mises stress
//! √(3/2)‖dev σ‖, accumulated plastic strain, J = det F, mass, volume, regime (0 elastic,
//! 1 plastic, 2 apex), material and body ids. Grid fields ([`GridField`]): nodal mass, velocity,
//! active flag and (mixed formulation) the nodal pressure p = −π/J̄ ≈ −π (compression positive).

use super::atomic::write_atomic;
use crate::model::Model;
use crate::particles::Particles;
use crate::tensor::{Mat3, dev, norm};
use base64::Engine;
use base64::engine::general_purpose::STANDARD as BASE64;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;
use vtkio::model::*;
use vtkio::xml::Compressor;

/// Bytes of floating-point values in the files.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Precision {
    /// Float32: seven significant digits, what visualisation needs.
    #[default]
    Single,
    /// Float64.
    Double,
}

/// A field of the particle snapshots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParticleField {
    Displacement,
    Velocity,
    Acceleration,
    Stress,
    Pressure,
    VonMises,
    PlasticStrain,
    #[serde(rename = "J")]
    J,
    Mass,
    Volume,
    Regime,
    Material,
    Body,
}

impl ParticleField {
    pub const ALL: [ParticleField; 13] = [
        Self::Displacement,
        Self::Velocity,
        Self::Acceleration,
        Self::Stress,
        Self::Pressure,
        Self::VonMises,
        Self::PlasticStrain,
        Self::J,
        Self::Mass,
        Self::Volume,
        Self::Regime,
        Self::Material,
        Self::Body,
    ];
}

/// A nodal field of the grid snapshots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GridField {
    Mass,
    Velocity,
    Active,
    /// The mixed formulation's nodal pressure (absent from irreducible runs).
    Pressure,
}

/// What snapshots hold and how they are encoded.
#[derive(Clone, Debug, PartialEq)]
pub struct SnapshotFormat {
    pub precision: Precision,
    pub particle_fields: Vec<ParticleField>,
    /// Empty: the grid is written once, without nodal fields.
    pub grid_fields: Vec<GridField>,
}

impl Default for SnapshotFormat {
    fn default() -> Self {
        Self { precision: Precision::Single, particle_fields: ParticleField::ALL.to_vec(), grid_fields: Vec::new() }
    }
}

/// zlib level: 6 (zlib's default) writes the quick column's snapshots within a few per cent of
/// level 9's size at a fraction of its time.
const ZLIB_LEVEL: u32 = 6;

/// Uncompressed bytes per block (VTK's default).
const BLOCK: usize = 1 << 15;

/// One array's bytes in VTK's compressed layout, base64-encoded as VTK writes it: the header
/// [number of blocks, block size, size of the last block, compressed size of each block] as
/// u64, encoded on its own, then the compressed blocks. An array of a whole number of blocks
/// gets an empty last block (last size 0): vtkio reads that size literally, VTK reads 0 as "the
/// last block is full" and never reaches the empty block, so both read the array.
fn zlib_blocks(raw: &[u8]) -> std::io::Result<String> {
    let mut blocks: Vec<&[u8]> = raw.chunks(BLOCK).collect();
    if raw.len().is_multiple_of(BLOCK) {
        blocks.push(&[]);
    }
    let mut packed = Vec::with_capacity(blocks.len());
    for b in &blocks {
        let mut e = flate2::write::ZlibEncoder::new(Vec::with_capacity(b.len() / 2), flate2::Compression::new(ZLIB_LEVEL));
        e.write_all(b)?;
        packed.push(e.finish()?);
    }
    let mut header: Vec<u8> = Vec::with_capacity(8 * (3 + blocks.len()));
    let last = raw.len() % BLOCK;
    for v in [blocks.len(), BLOCK, last].into_iter().chain(packed.iter().map(|p| p.len())) {
        header.extend_from_slice(&(v as u64).to_le_bytes());
    }
    let mut s = BASE64.encode(&header);
    BASE64.encode_string(packed.concat(), &mut s);
    Ok(s)
}

/// Compress every binary array of an uncompressed VTK XML file written by vtkio (whose arrays
/// are base64 of a u64 byte count and the bytes) and declare the compressor.
fn compress(xml: &str) -> std::io::Result<String> {
    let bad = |what: &str| std::io::Error::other(format!("VTU encoding failed: {what}"));
    let head = "header_type=\"UInt64\"";
    let at = xml.find(head).ok_or_else(|| bad("no 64-bit header type"))? + head.len();
    let mut out = String::with_capacity(xml.len() / 2);
    out.push_str(&xml[..at]);
    out.push_str(" compressor=\"vtkZLibDataCompressor\"");
    let mut rest = &xml[at..];
    while let Some(i) = rest.find("format=\"binary\"") {
        let open = i + rest[i..].find('>').ok_or_else(|| bad("unclosed DataArray"))? + 1;
        let close = open + rest[open..].find("</DataArray>").ok_or_else(|| bad("unclosed DataArray"))?;
        let raw = BASE64.decode(rest[open..close].trim()).map_err(|e| bad(&e.to_string()))?;
        out.push_str(&rest[..open]);
        out.push_str(&zlib_blocks(raw.get(8..).ok_or_else(|| bad("short array"))?)?);
        rest = &rest[close..];
    }
    out.push_str(rest);
    Ok(out)
}

fn floats(values: Vec<f64>, precision: Precision) -> IOBuffer {
    match precision {
        Precision::Single => IOBuffer::F32(values.into_iter().map(|v| v as f32).collect()),
        Precision::Double => IOBuffer::F64(values),
    }
}

/// D-vectors as VTK's 3-vectors (z = 0 in 2D).
fn vec3<const D: usize>(v: &[[f64; D]]) -> Vec<f64> {
    v.iter().flat_map(|p| crate::dim::pad(*p)).collect()
}

fn tensor(m: &Mat3) -> [f64; 9] {
    [m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 0)], m[(1, 1)], m[(1, 2)], m[(2, 0)], m[(2, 1)], m[(2, 2)]]
}

/// Encode `piece` and write it to `path`, with the simulated `time` as its `TimeValue`.
fn write(path: &Path, piece: UnstructuredGridPiece, time: Option<f64>) -> std::io::Result<()> {
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(piece),
        file_path: None,
    };
    let failed = |e: &dyn std::fmt::Display| std::io::Error::other(format!("VTU encoding failed: {e}"));
    let file = vtk.try_into_xml_format(Compressor::None, 0).map_err(|e| failed(&e))?;
    let mut bytes = Vec::new();
    file.write(&mut bytes).map_err(|e| failed(&e))?;
    let mut text = compress(std::str::from_utf8(&bytes).map_err(|e| failed(&e))?)?;
    if let Some(t) = time {
        // vtkio has no dataset field data: the TimeValue array goes in before the piece, where
        // VTK's reader looks for it.
        let at = text.find("<Piece").ok_or_else(|| failed(&"no <Piece> element"))?;
        let field = format!(
            "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{t:e}</DataArray></FieldData>"
        );
        text.insert_str(at, &field);
    }
    write_atomic(path, text.as_bytes())
}

/// Write the particles of `p` at simulated `time` to `path`.
pub fn write_particles<const D: usize>(path: &Path, p: &Particles<D>, time: f64, format: &SnapshotFormat) -> std::io::Result<()> {
    let n = p.len();
    let cells = Cells {
        cell_verts: VertexNumbers::XML { connectivity: (0..n as u64).collect(), offsets: (1..=n as u64).collect() },
        types: vec![CellType::Vertex; n],
    };
    let fl = |v: Vec<f64>| floats(v, format.precision);
    let ids = |v: &[u16]| v.iter().map(|&m| m as i32).collect::<Vec<_>>();
    let point = format
        .particle_fields
        .iter()
        .map(|f| match f {
            ParticleField::Displacement => Attribute::vectors("displacement").with_data(fl(vec3(&p.u))),
            ParticleField::Velocity => Attribute::vectors("velocity").with_data(fl(vec3(&p.v))),
            ParticleField::Acceleration => Attribute::vectors("acceleration").with_data(fl(vec3(&p.a))),
            ParticleField::Stress => Attribute::tensors("stress").with_data(fl(p.stress.iter().flat_map(tensor).collect())),
            ParticleField::Pressure => Attribute::scalars("pressure", 1).with_data(fl(p.stress.iter().map(|s| -s.trace() / 3.0).collect())),
            ParticleField::VonMises => {
                Attribute::scalars("von_mises", 1).with_data(fl(p.stress.iter().map(|s| 1.5f64.sqrt() * norm(&dev(s))).collect()))
            }
            ParticleField::PlasticStrain => {
                Attribute::scalars("plastic_strain", 1).with_data(fl(p.history.iter().map(|h| h.eps_p).collect()))
            }
            ParticleField::J => Attribute::scalars("J", 1).with_data(fl(p.f.iter().map(|f| f.determinant()).collect())),
            ParticleField::Mass => Attribute::scalars("mass", 1).with_data(fl(p.mass.clone())),
            ParticleField::Volume => Attribute::scalars("volume", 1).with_data(fl((0..n).map(|i| p.volume(i)).collect())),
            ParticleField::Regime => Attribute::scalars("regime", 1).with_data(p.regime.clone()),
            ParticleField::Material => Attribute::scalars("material", 1).with_data(ids(&p.material)),
            ParticleField::Body => Attribute::scalars("body", 1).with_data(ids(&p.body)),
        })
        .collect();
    let piece = UnstructuredGridPiece { points: fl(vec3(&p.x)), cells, data: Attributes { point, cell: vec![] } };
    write(path, piece, Some(time))
}

/// Nodal fields of a grid snapshot.
pub struct GridFields<'a, const D: usize> {
    pub mass: &'a [f64],
    pub velocity: &'a [[f64; D]],
    pub active: &'a [bool],
    /// Nodal Kirchhoff mean stress π (mixed formulation).
    pub pressure: Option<&'a [f64]>,
}

/// Write the grid to `path`: its mesh and fixity, and (a snapshot at `time`) the nodal fields
/// the format asks for.
pub fn write_grid<const D: usize>(
    path: &Path,
    model: &Model<D>,
    snapshot: Option<(f64, GridFields<'_, D>)>,
    format: &SnapshotFormat,
) -> std::io::Result<()> {
    let mesh = &model.mesh;
    let nn = mesh.kind.nodes() as u64;
    let ne = mesh.n_elements() as u64;
    let cell_type = mesh.kind.vtk_cell();
    let cells = Cells {
        cell_verts: VertexNumbers::XML {
            connectivity: mesh.connectivity().iter().map(|&c| c as u64).collect(),
            offsets: (1..=ne).map(|e| e * nn).collect(),
        },
        types: vec![cell_type; ne as usize],
    };
    let fl = |v: Vec<f64>| floats(v, format.precision);
    // Bit k set: displacement component k fixed.
    let fixity: Vec<i32> = model.fixed.iter().map(|f| (0..D).map(|k| (f[k] as i32) << k).sum()).collect();
    let mut point = vec![Attribute::scalars("fixity", 1).with_data(fixity)];
    let time = snapshot.as_ref().map(|(t, _)| *t);
    if let Some((_, f)) = snapshot {
        for field in &format.grid_fields {
            match field {
                GridField::Mass => point.push(Attribute::scalars("mass", 1).with_data(fl(f.mass.to_vec()))),
                GridField::Velocity => point.push(Attribute::vectors("velocity").with_data(fl(vec3(f.velocity)))),
                GridField::Active => {
                    point.push(Attribute::scalars("active", 1).with_data(f.active.iter().map(|&a| a as u8).collect::<Vec<_>>()))
                }
                GridField::Pressure => {
                    if let Some(p) = f.pressure {
                        let pr = p.iter().zip(f.active).map(|(&pi, &a)| if a { -pi } else { 0.0 }).collect();
                        point.push(Attribute::scalars("pressure", 1).with_data(fl(pr)));
                    }
                }
            }
        }
    }
    let piece = UnstructuredGridPiece { points: fl(vec3(&mesh.nodes)), cells, data: Attributes { point, cell: vec![] } };
    write(path, piece, time)
}

/// A PVD collection: (time, file name relative to the PVD).
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> std::io::Result<()> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, f) in entries {
        s.push_str(&format!("    <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{f}\"/>\n"));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    write_atomic(path, s.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Particles;

    fn read(path: &Path) -> UnstructuredGridPiece {
        let v = vtkio::Vtk::import(path).expect("vtkio reads the file");
        let DataSet::UnstructuredGrid { pieces, .. } = v.data else { panic!("not an unstructured grid") };
        let Some(Piece::Inline(p)) = pieces.into_iter().next() else { panic!("no inline piece") };
        *p
    }

    fn field(p: &UnstructuredGridPiece, name: &str) -> Vec<f64> {
        let a = p.data.point.iter().find(|a| a.name() == name).unwrap_or_else(|| panic!("{name} missing"));
        let Attribute::DataArray(d) = a else { panic!("{name} is not a data array") };
        d.data.cast_into::<f64>().unwrap()
    }

    /// Points whose arrays end exactly on a block boundary (8192 Float32 masses = 32 KiB) and
    /// across several blocks.
    fn cloud(n: usize) -> Particles<3> {
        let mut p = Particles::<3>::default();
        for i in 0..n {
            let t = i as f64 * 0.37;
            p.push([t.sin(), t.cos(), 1e-3 * t], 1e-6 * (1.0 + t.sin().abs()), 1500.0, [t.cos(), 0.0, -1.0], (i % 3) as u16, 0);
        }
        p
    }

    #[test]
    fn compressed_files_read_back_exactly_in_double_and_to_float32_in_single() {
        let dir = std::env::temp_dir().join(format!("talus-vtu-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for n in [1, 8192, 20000] {
            let p = cloud(n);
            for precision in [Precision::Double, Precision::Single] {
                let path = dir.join(format!("p{n}.vtu"));
                write_particles(&path, &p, 0.125, &SnapshotFormat { precision, ..Default::default() }).unwrap();
                let text = std::fs::read_to_string(&path).unwrap();
                assert!(text.contains("compressor=\"vtkZLibDataCompressor\"") && text.contains("Name=\"TimeValue\""));
                let back = read(&path);
                let x: Vec<f64> = back.points.cast_into().unwrap();
                let mass = field(&back, "mass");
                // Float32 keeps 24 bits: relative rounding ≤ 2^-24 ≈ 6e-8.
                let tol = |v: f64| if precision == Precision::Double { 0.0 } else { 6e-8 * v.abs() };
                for i in 0..n {
                    for c in 0..3 {
                        assert!((x[3 * i + c] - p.x[i][c]).abs() <= tol(p.x[i][c]), "n {n}, {precision:?}: point {i}");
                    }
                    assert!((mass[i] - p.mass[i]).abs() <= tol(p.mass[i]));
                }
                assert_eq!(field(&back, "material"), p.material.iter().map(|&m| m as f64).collect::<Vec<_>>());
            }
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_case_chooses_its_fields() {
        let dir = std::env::temp_dir().join(format!("talus-vtu-fields-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.vtu");
        let format = SnapshotFormat { particle_fields: vec![ParticleField::Velocity, ParticleField::J], ..Default::default() };
        write_particles(&path, &cloud(10), 0.0, &format).unwrap();
        let names: Vec<String> = read(&path).data.point.iter().map(|a| a.name().to_string()).collect();
        assert_eq!(names, ["velocity", "J"]);
        std::fs::remove_dir_all(&dir).ok();
    }
}
