//! How VTU arrays are stored: compressed, in the file's raw appended section.
//!
//! [`AppendedFile`] writes the VTK XML document with each array in an `<AppendedData
//! encoding="raw">` section, compressed in VTK's block layout: at the array's offset, the header
//! [number of blocks, block size, size of the last block (0: full), compressed size of each block]
//! as u64, then the compressed blocks. That is what VTK's own writer does by default
//! (`SetDataModeToAppended`, raw encoding), and it skips base64's third more bytes. (vtkio writes
//! every array inline, base64 of the uncompressed bytes, and its compressing path feeds the
//! compressor one value at a time, 0.3 s per MB; talus once had it write inline and moved the
//! arrays afterwards, which took half of a snapshot's time.) Two compressors, as VTK names them:
//!
//! - `vtkZLibDataCompressor` (the default): zlib at level 1 in VTK's 32 KiB blocks, read by
//!   every ParaView ≥ 5.0. On a snapshot of the seed wall column in flow (22,800 points, all
//!   fields, 3.06 MB raw; one thread of this machine) level 1 stores 0.483 of the raw bytes in
//!   15 ms, level 6 0.472 in 124 ms: the 2% of bytes that level 6 saves cost 8× the time.
//! - `vtkLZMADataCompressor` (`output.compression = "lzma"`, for archives): one xz stream per
//!   1 MiB block, LZMA2 at preset 0 with lc = 0, lp = 2, pb = 2 — literals coded by their
//!   position within 4-byte words, which suits arrays of Float32 and Int32. The same snapshot:
//!   0.380 of the raw bytes (0.79 of zlib's) in 219 ms, 14× zlib's time — at the seed wall
//!   column's snapshot interval that was 45% of a run's wall time. Read by VTK ≥ 8.1 and
//!   ParaView ≥ 5.5.
//!
//! `talus bench` prints both compressors' time and bytes per point for a snapshot.
//!
//! Arrays are compressed in parallel (each on its own, so the file is the same for any thread
//! count). [`decode`] turns such a file back into vtkio's uncompressed inline form so that vtkio
//! (which reads LZMA only through a C library) parses it; files of the inline layout written by
//! earlier talus versions pass through unchanged.

use base64::Engine;
use base64::engine::general_purpose::STANDARD as BASE64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::{Read, Write};

/// The compressor of the VTU arrays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Compression {
    /// LZMA (xz streams): the smallest files, 14× zlib's time; ParaView ≥ 5.5.
    Lzma,
    /// zlib at level 1: fast; any ParaView ≥ 5.0.
    #[default]
    Zlib,
}

impl Compression {
    fn vtk_name(self) -> &'static str {
        match self {
            Self::Lzma => "vtkLZMADataCompressor",
            Self::Zlib => "vtkZLibDataCompressor",
        }
    }

    fn from_vtk_name(name: &str) -> Option<Self> {
        [Self::Lzma, Self::Zlib].into_iter().find(|c| c.vtk_name() == name)
    }

    /// Uncompressed bytes per block.
    fn block(self) -> usize {
        match self {
            Self::Lzma => 1 << 20,
            Self::Zlib => 1 << 15,
        }
    }

    fn pack(self, raw: &[u8]) -> std::io::Result<Vec<u8>> {
        match self {
            Self::Lzma => {
                let mut o = lzma_rust2::XzOptions::with_preset(0);
                (o.lzma_options.lc, o.lzma_options.lp, o.lzma_options.pb) = (0, 2, 2);
                let mut w = lzma_rust2::XzWriter::new(Vec::with_capacity(raw.len() / 2), o)?;
                w.write_all(raw)?;
                w.finish()
            }
            Self::Zlib => {
                let mut e = flate2::write::ZlibEncoder::new(Vec::with_capacity(raw.len() / 2), flate2::Compression::new(1));
                e.write_all(raw)?;
                e.finish()
            }
        }
    }

    fn unpack(self, packed: &[u8], size: usize) -> std::io::Result<Vec<u8>> {
        let mut out = Vec::with_capacity(size);
        match self {
            Self::Lzma => lzma_rust2::XzReader::new(packed, false).read_to_end(&mut out)?,
            Self::Zlib => flate2::read::ZlibDecoder::new(packed).read_to_end(&mut out)?,
        };
        if out.len() != size {
            return Err(std::io::Error::other(format!("a block holds {} bytes where its header says {size}", out.len())));
        }
        Ok(out)
    }
}

fn bad(what: &str) -> std::io::Error {
    std::io::Error::other(format!("VTU encoding failed: {what}"))
}

/// One array in VTK's compressed block layout: header, then blocks.
fn blocks(raw: &[u8], c: Compression) -> std::io::Result<Vec<u8>> {
    let packed: Vec<Vec<u8>> = raw.chunks(c.block()).map(|b| c.pack(b)).collect::<Result<_, _>>()?;
    let mut out = Vec::with_capacity(8 * (3 + packed.len()) + packed.iter().map(Vec::len).sum::<usize>());
    for v in [packed.len(), c.block(), raw.len() % c.block()].into_iter().chain(packed.iter().map(Vec::len)) {
        out.extend_from_slice(&(v as u64).to_le_bytes());
    }
    for p in &packed {
        out.extend_from_slice(p);
    }
    Ok(out)
}

/// The values of one VTU data array, in the file's byte order (little-endian).
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    F32(Vec<f32>),
    F64(Vec<f64>),
    U8(Vec<u8>),
    I32(Vec<i32>),
    U32(Vec<u32>),
    U64(Vec<u64>),
}

impl Values {
    fn vtk_type(&self) -> &'static str {
        match self {
            Self::F32(_) => "Float32",
            Self::F64(_) => "Float64",
            Self::U8(_) => "UInt8",
            Self::I32(_) => "Int32",
            Self::U32(_) => "UInt32",
            Self::U64(_) => "UInt64",
        }
    }

    fn bytes(&self) -> Vec<u8> {
        fn le<T: Copy, const N: usize>(v: &[T], f: impl Fn(T) -> [u8; N]) -> Vec<u8> {
            v.iter().flat_map(|&x| f(x)).collect()
        }
        match self {
            Self::F32(v) => le(v, f32::to_le_bytes),
            Self::F64(v) => le(v, f64::to_le_bytes),
            Self::U8(v) => v.clone(),
            Self::I32(v) => le(v, i32::to_le_bytes),
            Self::U32(v) => le(v, u32::to_le_bytes),
            Self::U64(v) => le(v, u64::to_le_bytes),
        }
    }

    /// The smallest and largest value over all components (VTK's RangeMin, RangeMax).
    fn range(&self) -> Option<(f64, f64)> {
        fn mm(it: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
            it.fold(None, |r, x| Some(r.map_or((x, x), |(a, b): (f64, f64)| (a.min(x), b.max(x)))))
        }
        match self {
            Self::F32(v) => mm(v.iter().map(|&x| x as f64)),
            Self::F64(v) => mm(v.iter().copied()),
            Self::U8(v) => mm(v.iter().map(|&x| x as f64)),
            Self::I32(v) => mm(v.iter().map(|&x| x as f64)),
            Self::U32(v) => mm(v.iter().map(|&x| x as f64)),
            Self::U64(v) => mm(v.iter().map(|&x| x as f64)),
        }
    }
}

/// One array's tag and bytes, waiting for its offset.
struct Pending {
    /// The document's text before the array's tag.
    before: String,
    /// The tag's attributes before `format` (type, name, components).
    head: String,
    /// The tag's attributes after `offset` (the range).
    tail: String,
    raw: Vec<u8>,
}

/// A VTK XML document whose arrays go, compressed, into its raw appended section, as VTK's own
/// writer lays them out: written as text and arrays in document order, then [`finish`]ed.
///
/// [`finish`]: AppendedFile::finish
pub struct AppendedFile {
    compression: Compression,
    pending: Vec<Pending>,
    text: String,
}

impl AppendedFile {
    /// A document of VTK type `kind` ("UnstructuredGrid"), its `<VTKFile>` element opened.
    pub fn new(kind: &str, compression: Compression) -> Self {
        let text = format!(
            "<VTKFile type=\"{kind}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" compressor=\"{}\">",
            compression.vtk_name()
        );
        Self { compression, pending: Vec::new(), text }
    }

    /// Append XML text.
    pub fn text(&mut self, s: &str) {
        self.text.push_str(s);
    }

    /// Append a `<DataArray>` of `components` per tuple (1: a scalar; no attribute written).
    pub fn array(&mut self, name: &str, components: usize, values: &Values) {
        let mut head = format!("type=\"{}\" Name=\"{name}\"", values.vtk_type());
        if components > 1 {
            head.push_str(&format!(" NumberOfComponents=\"{components}\""));
        }
        let tail = values.range().map(|(lo, hi)| format!(" RangeMin=\"{lo}\" RangeMax=\"{hi}\"")).unwrap_or_default();
        self.pending.push(Pending { before: std::mem::take(&mut self.text), head, tail, raw: values.bytes() });
    }

    /// The file: the arrays compressed in parallel (each on its own, so the bytes are the same
    /// for any thread count), their offsets in place, the appended section after the document.
    pub fn finish(self) -> std::io::Result<Vec<u8>> {
        let c = self.compression;
        let arrays: Vec<Vec<u8>> = self.pending.par_iter().map(|p| blocks(&p.raw, c)).collect::<Result<_, _>>()?;
        let mut out = Vec::with_capacity(self.text.len() + arrays.iter().map(Vec::len).sum::<usize>() + 4096);
        let mut offset = 0usize;
        for (p, a) in self.pending.iter().zip(&arrays) {
            out.extend_from_slice(p.before.as_bytes());
            out.extend_from_slice(format!("<DataArray {} format=\"appended\" offset=\"{offset}\"{}/>", p.head, p.tail).as_bytes());
            offset += a.len();
        }
        out.extend_from_slice(self.text.as_bytes());
        out.extend_from_slice(b"<AppendedData encoding=\"raw\">\n_");
        for a in &arrays {
            out.extend_from_slice(a);
        }
        out.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
        Ok(out)
    }
}

/// The value of attribute `name` in the tag text `tag`.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    tag[at..].split('"').next()
}

/// A file written by [`encode`] → vtkio's uncompressed inline XML; other files unchanged.
pub fn decode(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let Some(section) = bytes.windows(13).position(|w| w == b"<AppendedData") else {
        return Ok(bytes.to_vec());
    };
    let xml = std::str::from_utf8(&bytes[..section]).map_err(|e| bad(&e.to_string()))?;
    let underscore = section + bytes[section..].iter().position(|&b| b == b'_').ok_or_else(|| bad("no appended data"))?;
    let data = &bytes[underscore + 1..];
    let head = xml.find("<VTKFile").and_then(|i| xml[i..].find('>').map(|j| &xml[i..i + j])).ok_or_else(|| bad("no <VTKFile>"))?;
    let c = attribute(head, "compressor").and_then(Compression::from_vtk_name).ok_or_else(|| bad("unknown compressor"))?;

    let u64_at = |k: usize| -> std::io::Result<usize> {
        let b = data.get(k..k + 8).ok_or_else(|| bad("appended data cut short"))?;
        Ok(u64::from_le_bytes(b.try_into().unwrap()) as usize)
    };
    let mut out = String::with_capacity(xml.len() + 4 * data.len());
    let mut rest = 0;
    while let Some(i) = xml[rest..].find("format=\"appended\"") {
        let attr = rest + i;
        let tag_start = xml[..attr].rfind('<').ok_or_else(|| bad("stray attribute"))?;
        let tag_end = attr + xml[attr..].find("/>").ok_or_else(|| bad("unclosed DataArray"))?;
        let offset: usize = attribute(&xml[tag_start..tag_end], "offset").and_then(|o| o.parse().ok()).ok_or_else(|| bad("no offset"))?;
        let (n, block, last) = (u64_at(offset)?, u64_at(offset + 8)?, u64_at(offset + 16)?);
        if n > data.len() / 8 {
            return Err(bad("block count beyond the file"));
        }
        let mut raw = Vec::new();
        let mut at = offset + 8 * (3 + n);
        for k in 0..n {
            let size = u64_at(offset + 8 * (3 + k))?;
            let packed = data.get(at..at + size).ok_or_else(|| bad("appended data cut short"))?;
            let full = if k + 1 == n && last != 0 { last } else { block };
            raw.extend(c.unpack(packed, full)?);
            at += size;
        }
        let mut inline = (raw.len() as u64).to_le_bytes().to_vec();
        inline.extend(raw);
        out.push_str(&xml[rest..attr]);
        out.push_str("format=\"binary\"");
        // The attributes after format, without the offset.
        let after = &xml[attr + "format=\"appended\"".len()..tag_end];
        let off = format!(" offset=\"{offset}\"");
        out.push_str(&after.replacen(&off, "", 1));
        out.push('>');
        out.push_str(&BASE64.encode(&inline));
        out.push_str("</DataArray>");
        rest = tag_end + 2;
    }
    out.push_str(&xml[rest..]);
    out.push_str("</VTKFile>\n");
    let compressor = format!(" compressor=\"{}\"", c.vtk_name());
    Ok(out.replacen(&compressor, "", 1).into_bytes())
}

/// Read a VTK XML file of talus (or any inline one vtkio reads).
pub fn import(path: &std::path::Path) -> Result<vtkio::Vtk, String> {
    let shown = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let bytes = std::fs::read(path).map_err(|e| shown(&e))?;
    let xml = decode(&bytes).map_err(|e| shown(&e))?;
    vtkio::Vtk::parse_xml(std::io::BufReader::new(&xml[..])).map_err(|e| shown(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file holding the given byte arrays, between the texts "<X>" and "</X>".
    fn appended(arrays: &[(String, Vec<u8>)], c: Compression) -> Vec<u8> {
        let mut f = AppendedFile::new("X", c);
        f.text("<X>");
        for (name, raw) in arrays {
            f.array(name, 1, &Values::U8(raw.clone()));
        }
        f.text("</X>");
        f.finish().unwrap()
    }

    #[test]
    fn arrays_round_trip_through_both_compressors_at_block_edges() {
        let noise = |n: usize| (0..n).map(|i| ((i as u64).wrapping_mul(2654435761) >> 7) as u8).collect::<Vec<u8>>();
        for c in [Compression::Lzma, Compression::Zlib] {
            // Empty, short, exactly one block, one block and a byte, several blocks.
            let arrays: Vec<(String, Vec<u8>)> =
                [0, 5, c.block(), c.block() + 1, 3 * c.block() + 17].iter().map(|&n| (format!("a{n}"), noise(n))).collect();
            let file = appended(&arrays, c);
            let back = String::from_utf8(decode(&file).unwrap()).unwrap();
            assert!(
                back.contains("<X><DataArray") && back.ends_with("</X></VTKFile>\n") && !back.contains("compressor"),
                "{c:?}: {back:.200}"
            );
            // Back to vtkio's inline form: base64 of the byte count and the bytes, array by array.
            for (name, raw) in &arrays {
                let at = back.find(&format!("Name=\"{name}\" format=\"binary\"")).unwrap_or_else(|| panic!("{c:?}: {name} not inline"));
                let open = at + back[at..].find('>').unwrap() + 1;
                let close = open + back[open..].find("</DataArray>").unwrap();
                let bytes = BASE64.decode(&back[open..close]).unwrap();
                assert_eq!(bytes[..8], (raw.len() as u64).to_le_bytes(), "{c:?}: {name}");
                assert!(bytes[8..] == raw[..], "{c:?}: {name} changed");
            }
        }
    }

    #[test]
    fn arrays_carry_their_type_components_and_range() {
        let mut f = AppendedFile::new("X", Compression::Zlib);
        f.array("v", 3, &Values::F32(vec![1.5, -2.0, 0.25, 7.0, 0.0, 3.0]));
        f.array("n", 1, &Values::I32(vec![]));
        let file = f.finish().unwrap();
        let text = String::from_utf8_lossy(&file);
        assert!(text.contains("<DataArray type=\"Float32\" Name=\"v\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\" RangeMin=\"-2\" RangeMax=\"7\"/>"), "{text:.400}");
        // An empty array has no range.
        assert!(text.contains("Name=\"n\" format=\"appended\" offset=\""), "{text:.400}");
    }

    #[test]
    fn damaged_files_are_errors_not_panics() {
        for c in [Compression::Lzma, Compression::Zlib] {
            let file = appended(&[("a".into(), vec![7u8; 3000]), ("b".into(), vec![1, 2, 3])], c);
            // Cut inside the first array's blocks and inside the second's header.
            let data = file.windows(7).position(|w| w == b"raw\">\n_").unwrap() + 7;
            for cut in [data + 40, data + 70] {
                assert!(decode(&file[..cut]).is_err(), "{c:?}: a file cut at {cut} of {} decoded", file.len());
            }
            // A flipped byte inside a compressed block: xz's CRC-64, zlib's Adler-32 catch it.
            let at = data + 32 + 8;
            let mut flipped = file.clone();
            flipped[at] ^= 0x55;
            assert!(decode(&flipped).is_err(), "{c:?}: a flipped byte decoded");
        }
    }
}
