//! VTK XML unstructured grids, one per snapshot (`particles_NNNN.vtu`), and the time-series
//! index `particles.pvd`. Fixed formatting and no wall-clock data: identical runs give identical
//! files.
//!
//! Three encodings ([`VtuEncoding`], `output.vtu_encoding`): `raw` (the default), the arrays as
//! little-endian bytes in one appended block after the XML header; `zlib`, the same blocks
//! compressed (zlib at its fastest level, in blocks of 64 KiB) as VTK's `vtkZLibDataCompressor`
//! reads them; `ascii`, every value as text (2.4 times the size of `raw`, and 20 times its write
//! time: `cargo bench --bench snapshot`). Every array block of `raw` and `zlib` starts with a
//! UInt64 header (`header_type="UInt64"`), so files above 4 GiB stay valid.
//! [`read_vtu`] reads all three back.

use super::{Snapshot, SnapshotWriter};
use crate::geometry::{Particles, OUT};

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

pub use crate::case::VtuEncoding;

#[derive(Default)]
pub struct VtuWriter {
    pub encoding: VtuEncoding,
    entries: Vec<(f64, String)>,
}

impl VtuWriter {
    pub fn new(encoding: VtuEncoding) -> VtuWriter {
        VtuWriter { encoding, entries: vec![] }
    }
}

pub fn vtu_name(index: usize) -> String {
    format!("particles_{index:04}.vtu")
}

impl SnapshotWriter for VtuWriter {
    fn write(&mut self, dir: &Path, s: &Snapshot) -> std::io::Result<()> {
        let name = vtu_name(s.index);
        write_vtu(&dir.join(&name), s, self.encoding)?;
        self.entries.push((s.t, name));
        // rewrite the index every time, so a run that stops early still opens in ParaView
        self.write_pvd(dir)
    }

    fn finish(&mut self, dir: &Path) -> std::io::Result<()> {
        self.write_pvd(dir)
    }

    fn state(&self) -> serde_json::Value {
        serde_json::json!(self.entries)
    }

    fn restore(&mut self, _dir: &Path, state: &serde_json::Value) -> std::io::Result<()> {
        self.entries = serde_json::from_value(state.clone()).map_err(std::io::Error::other)?;
        Ok(())
    }
}

/// The values of one array, in the type the file declares.
enum Values {
    F32(Vec<f32>),
    I32(Vec<i32>),
    U8(Vec<u8>),
}

impl Values {
    fn type_name(&self) -> &'static str {
        match self {
            Values::F32(_) => "Float32",
            Values::I32(_) => "Int32",
            Values::U8(_) => "UInt8",
        }
    }
    fn bytes(&self) -> Vec<u8> {
        match self {
            Values::F32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::U8(v) => v.clone(),
        }
    }
    /// One value per line, or `components` per line.
    fn ascii(&self, o: &mut String, components: usize) {
        let len = match self {
            Values::F32(v) => v.len(),
            Values::I32(v) => v.len(),
            Values::U8(v) => v.len(),
        };
        for k in 0..len {
            let sep = if (k + 1) % components == 0 { '\n' } else { ' ' };
            let _ = match self {
                Values::F32(v) => write!(o, "{:e}", v[k]),
                Values::I32(v) => write!(o, "{}", v[k]),
                Values::U8(v) => write!(o, "{}", v[k]),
            };
            o.push(sep);
        }
    }
}

/// An array as it goes into the file: its name (None for the points), components, values.
struct Array {
    name: Option<&'static str>,
    components: usize,
    values: Values,
}

/// Blocks of at most this many bytes are compressed separately (VTK's own default is 32 KiB).
const ZLIB_BLOCK: usize = 1 << 16;

/// The bytes that stand for one array in the appended block.
fn encode(bytes: &[u8], encoding: VtuEncoding) -> Vec<u8> {
    let mut o = vec![];
    match encoding {
        VtuEncoding::Zlib => {
            // header: blocks, block size, last block's size, then each block's compressed size
            let blocks: Vec<&[u8]> = if bytes.is_empty() { vec![] } else { bytes.chunks(ZLIB_BLOCK).collect() };
            let last = blocks.last().map_or(0, |b| b.len());
            let packed: Vec<Vec<u8>> = blocks
                .iter()
                .map(|b| {
                    let mut z = flate2::write::ZlibEncoder::new(vec![], flate2::Compression::fast());
                    z.write_all(b).expect("writing to memory");
                    z.finish().expect("writing to memory")
                })
                .collect();
            for h in [blocks.len(), ZLIB_BLOCK, last] {
                o.extend_from_slice(&(h as u64).to_le_bytes());
            }
            for p in &packed {
                o.extend_from_slice(&(p.len() as u64).to_le_bytes());
            }
            for p in &packed {
                o.extend_from_slice(p);
            }
        }
        _ => {
            o.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
            o.extend_from_slice(bytes);
        }
    }
    o
}

/// One snapshot as a VTK XML unstructured grid of vertices (flagged-out particles left out).
pub fn write_vtu(path: &Path, s: &Snapshot, encoding: VtuEncoding) -> std::io::Result<()> {
    crate::atomic::write_atomic(path, &vtu_bytes(s, encoding))
}

/// The file [`write_vtu`] writes.
pub fn vtu_bytes(s: &Snapshot, encoding: VtuEncoding) -> Vec<u8> {
    let ps = s.ps;
    let idx: Vec<usize> = (0..ps.len()).filter(|&i| ps.kind[i] != OUT).collect();
    let n = idx.len();
    let f32s = |f: &dyn Fn(usize) -> f32| Values::F32(idx.iter().map(|&i| f(i)).collect());
    let i32s = |f: &dyn Fn(usize) -> i32| Values::I32(idx.iter().map(|&i| f(i)).collect());
    let vec3 = |v: &[[f32; 2]]| Values::F32(idx.iter().flat_map(|&i| [v[i][0], v[i][1], 0.0]).collect());
    let named = |name, values| Array { name: Some(name), components: 1, values };
    let mut point_data = vec![
        Array { name: Some("velocity"), components: 3, values: vec3(&ps.vel) },
        named("pressure", f32s(&|i| ps.p[i])),
        named("density", f32s(&|i| ps.rho[i])),
        named("speed", f32s(&|i| super::speed(ps.vel[i]))),
    ];
    for (name, v) in &s.fields {
        point_data.push(named(name, f32s(&|i| v[i])));
    }
    point_data.push(named("kind", i32s(&|i| ps.kind[i] as i32)));
    point_data.push(named("free_surface", i32s(&|i| s.surface[i] as i32)));
    point_data.push(named("id", i32s(&|i| i as i32)));
    let points = Array { name: None, components: 3, values: vec3(&ps.pos) };
    let cells = [
        named("connectivity", Values::I32((0..n as i32).collect())),
        named("offsets", Values::I32((1..=n as i32).collect())),
        named("types", Values::U8(vec![1; n])),
    ];

    let binary = encoding != VtuEncoding::Ascii;
    let mut xml = String::with_capacity(if binary { 4096 } else { n * 160 + 1024 });
    let mut appended: Vec<u8> = vec![];
    xml.push_str("<?xml version=\"1.0\"?>\n");
    match encoding {
        VtuEncoding::Ascii => xml.push_str(
            "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n",
        ),
        VtuEncoding::Raw => xml.push_str(
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
        ),
        VtuEncoding::Zlib => xml.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n"),
    }
    xml.push_str("<UnstructuredGrid>\n");
    let _ = writeln!(xml, "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:e}</DataArray></FieldData>", s.t);
    let _ = writeln!(xml, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">");
    let mut put = |xml: &mut String, a: &Array| {
        let _ = write!(xml, "<DataArray type=\"{}\"", a.values.type_name());
        if let Some(name) = a.name {
            let _ = write!(xml, " Name=\"{name}\"");
        }
        if a.components > 1 {
            let _ = write!(xml, " NumberOfComponents=\"{}\"", a.components);
        }
        if binary {
            let _ = writeln!(xml, " format=\"appended\" offset=\"{}\"/>", appended.len());
            appended.extend(encode(&a.values.bytes(), encoding));
        } else {
            xml.push_str(" format=\"ascii\">\n");
            a.values.ascii(xml, a.components);
            xml.push_str("</DataArray>\n");
        }
    };
    xml.push_str("<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    for a in &point_data {
        put(&mut xml, a);
    }
    xml.push_str("</PointData>\n<Points>\n");
    put(&mut xml, &points);
    xml.push_str("</Points>\n<Cells>\n");
    for a in &cells {
        put(&mut xml, a);
    }
    xml.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n");
    let mut out = xml.into_bytes();
    if binary {
        out.extend_from_slice(b"<AppendedData encoding=\"raw\">\n_");
        out.extend_from_slice(&appended);
        out.extend_from_slice(b"\n</AppendedData>\n");
    }
    out.extend_from_slice(b"</VTKFile>\n");
    out
}

impl VtuWriter {
    fn write_pvd(&self, dir: &Path) -> std::io::Result<()> {
        let mut o = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n");
        for (t, name) in &self.entries {
            let _ = writeln!(o, "<DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{name}\"/>");
        }
        o.push_str("</Collection>\n</VTKFile>\n");
        crate::atomic::write_atomic(&dir.join("particles.pvd"), o.as_bytes())
    }
}

/// A snapshot read back as a state: the time, the particles (those absent from the file,
/// flagged out, as OUT; what a snapshot does not hold, masses, bodies, initial positions, from
/// `template`, the case's particles as built) and the closure fields in the file's order.
#[allow(clippy::type_complexity)]
pub fn read_state(
    path: &Path,
    template: &Particles,
) -> Result<(f64, Particles, Vec<(&'static str, Vec<f32>)>), String> {
    let d = read_vtu(path).map_err(|e| e.to_string())?;
    let n = template.len();
    let get = |name: &str| d.array(name).ok_or_else(|| format!("no `{name}` array"));
    let (pts, vel, p, rho, kind, id) =
        (get("Points")?, get("velocity")?, get("pressure")?, get("density")?, get("kind")?, get("id")?);
    let mut ps = template.clone();
    ps.kind.iter_mut().for_each(|k| *k = OUT);
    for (r, &i) in id.iter().enumerate() {
        let i = i as usize;
        if i >= n {
            return Err(format!("particle id {i} past the case's {n} particles"));
        }
        ps.pos[i] = [pts[3 * r] as f32, pts[3 * r + 1] as f32];
        ps.vel[i] = [vel[3 * r] as f32, vel[3 * r + 1] as f32];
        ps.p[i] = p[r] as f32;
        ps.rho[i] = rho[r] as f32;
        ps.kind[i] = kind[r] as u32;
    }
    const FIELDS: [&str; 6] = ["nu_t", "nu_t_anti", "k", "eps", "production", "stress_ratio"];
    let mut fields = vec![];
    for (name, _, v) in &d.arrays {
        if let Some(&f) = FIELDS.iter().find(|f| *f == name) {
            let mut col = vec![0f32; n];
            for (r, &i) in id.iter().enumerate() {
                col[i as usize] = v[r] as f32;
            }
            fields.push((f, col));
        }
    }
    Ok((d.time, ps, fields))
}

/// What [`read_vtu`] gives back: the time and every array, as f64, with its component count.
#[derive(Clone, Debug, Default)]
pub struct VtuData {
    pub time: f64,
    pub points: usize,
    /// (name, components, values); the points are named "Points".
    pub arrays: Vec<(String, usize, Vec<f64>)>,
}

impl VtuData {
    pub fn array(&self, name: &str) -> Option<&[f64]> {
        self.arrays.iter().find(|a| a.0 == name).map(|a| a.2.as_slice())
    }
}

#[derive(Debug, thiserror::Error)]
pub enum VtuReadError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("not a VTU file remous can read: {0}")]
    Format(String),
}

fn attr<'a>(tag: &'a str, key: &str) -> Option<&'a str> {
    let pat = format!(" {key}=\"");
    let at = tag.find(&pat)? + pat.len();
    tag[at..].find('"').map(|end| &tag[at..at + end])
}

/// Read a .vtu file that remous wrote (any of the three encodings) back into numbers.
pub fn read_vtu(path: &Path) -> Result<VtuData, VtuReadError> {
    let bytes = std::fs::read(path)?;
    parse_vtu(&bytes).map_err(VtuReadError::Format)
}

/// [`read_vtu`] of bytes in memory.
pub fn parse_vtu(bytes: &[u8]) -> Result<VtuData, String> {
    let bad = |what: &str| what.to_string();
    // the XML ends where the appended block starts
    let split = bytes.windows(15).position(|w| w == b"<AppendedData e").unwrap_or(bytes.len());
    let xml = std::str::from_utf8(&bytes[..split]).map_err(|_| bad("the XML part is not UTF-8"))?;
    let blob = match bytes[split..].iter().position(|&b| b == b'_') {
        Some(k) => &bytes[split + k + 1..],
        None => &[][..],
    };
    let zlib = xml.contains("compressor=\"vtkZLibDataCompressor\"");
    let mut d = VtuData::default();
    let piece = xml.find("<Piece").ok_or_else(|| bad("no <Piece>"))?;
    d.points =
        attr(&xml[piece..], "NumberOfPoints").and_then(|v| v.parse().ok()).ok_or_else(|| bad("no NumberOfPoints"))?;
    let mut rest = xml;
    let mut in_points = false;
    while let Some(k) = rest.find('<') {
        rest = &rest[k..];
        let end = rest.find('>').ok_or_else(|| bad("an unclosed tag"))?;
        let tag = &rest[..=end];
        if tag.starts_with("<Points") {
            in_points = true;
        } else if tag.starts_with("</Points") {
            in_points = false;
        } else if tag.starts_with("<DataArray") {
            let ty = attr(tag, "type").ok_or_else(|| bad("a DataArray without type"))?;
            let name = match attr(tag, "Name") {
                Some(nm) => nm.to_string(),
                None if in_points => "Points".to_string(),
                None => return Err(bad("a DataArray without Name")),
            };
            let comps: usize =
                attr(tag, "NumberOfComponents").map_or(Ok(1), |c| c.parse()).map_err(|_| bad("NumberOfComponents"))?;
            let format = attr(tag, "format").ok_or_else(|| bad("a DataArray without format"))?;
            let values: Vec<f64> = if format == "appended" {
                let off: usize = attr(tag, "offset")
                    .and_then(|o| o.parse().ok())
                    .ok_or_else(|| bad("an appended array without offset"))?;
                let raw = decode(blob, off, zlib)?;
                let width = match ty {
                    "Float32" | "Int32" => 4,
                    "UInt8" => 1,
                    "Float64" => 8,
                    other => return Err(format!("array type {other}")),
                };
                raw.chunks_exact(width)
                    .map(|c| match ty {
                        "Float32" => f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64,
                        "Int32" => i32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64,
                        "UInt8" => c[0] as f64,
                        _ => f64::from_le_bytes(c.try_into().expect("8 bytes")),
                    })
                    .collect()
            } else {
                let body_end = rest.find("</DataArray>").ok_or_else(|| bad("an unclosed DataArray"))?;
                rest[end + 1..body_end]
                    .split_ascii_whitespace()
                    .map(|w| w.parse::<f64>().map_err(|_| format!("`{w}` in {name}")))
                    .collect::<Result<_, _>>()?
            };
            if name == "TimeValue" {
                d.time = *values.first().ok_or_else(|| bad("an empty TimeValue"))?;
            } else {
                d.arrays.push((name, comps, values));
            }
        }
        rest = &rest[end + 1..];
    }
    Ok(d)
}

fn u64_at(b: &[u8], at: usize) -> Result<usize, String> {
    b.get(at..at + 8)
        .map(|s| u64::from_le_bytes(s.try_into().expect("8 bytes")) as usize)
        .ok_or_else(|| "the appended block is truncated".to_string())
}

/// The bytes of one appended array at `off`.
fn decode(blob: &[u8], off: usize, zlib: bool) -> Result<Vec<u8>, String> {
    let trunc = || "the appended block is truncated".to_string();
    if !zlib {
        let len = u64_at(blob, off)?;
        return blob.get(off + 8..off + 8 + len).map(|s| s.to_vec()).ok_or_else(trunc);
    }
    let blocks = u64_at(blob, off)?;
    let mut at = off + 24 + 8 * blocks;
    let mut out = vec![];
    for k in 0..blocks {
        let size = u64_at(blob, off + 24 + 8 * k)?;
        let packed = blob.get(at..at + size).ok_or_else(trunc)?;
        let mut z = flate2::read::ZlibDecoder::new(packed);
        std::io::Read::read_to_end(&mut z, &mut out).map_err(|e| format!("zlib: {e}"))?;
        at += size;
    }
    Ok(out)
}
