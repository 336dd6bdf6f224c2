//! Checkpoints: everything a run needs to go on bit for bit, in one versioned, checksummed file
//! written atomically (a temporary file, fsync, rename), so that a folder holds either the last
//! good checkpoint or the one before it, never half of one.
//!
//! Layout (little-endian): the 8-byte magic `REMOUSCK`, the format (u32), the header's length
//! (u64) and the header (JSON: [`Header`]), the number of fields (u32) and each field as its
//! name's length (u32), its name, its length (u64) and its bytes; last the CRC-32 (u32) of
//! everything before it. The particle fields of the CPU path are in the input order; the GPU
//! path's are its buffers as they are on the device (its particle order, with the input index
//! of each slot in `p0`), so that its restart is the same state, not a re-sorted one.

use crate::backend::Backend;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub const MAGIC: &[u8; 8] = b"REMOUSCK";
/// The checkpoint format; a file of another is refused.
pub const FORMAT: u32 = 1;
/// A run folder's checkpoint.
pub const FILE_NAME: &str = "checkpoint.bin";

/// One interruption of a run, as run.json records it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Interruption {
    /// "SIGINT" or "SIGTERM".
    pub signal: String,
    pub step: u64,
    pub t_s: f64,
}

/// What a checkpoint says of itself and of the run it continues.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Header {
    /// The remous version that wrote it (CARGO_PKG_VERSION).
    pub version: String,
    /// The case in force, as checked (overrides applied), and its fingerprint.
    pub case: crate::case::Case,
    pub case_hash: String,
    /// The case file it was read from, and the command-line overrides.
    pub case_file: Option<String>,
    pub backend: Backend,
    pub adapter: String,
    pub particles: usize,
    pub t: f64,
    pub step: u64,
    pub escaped: usize,
    pub dt_min: f64,
    pub dt_max: f64,
    /// The index of the next output time to reach (the outputs before it are written).
    pub next_output: usize,
    /// Wall time of the run so far (s), over all its parts.
    pub wall_time_s: f64,
    /// Interruptions before this checkpoint.
    pub interruptions: Vec<Interruption>,
    /// What the driver of the run keeps (the run's writers, or a validation record).
    pub driver: serde_json::Value,
}

/// A checkpoint in memory: the header and the solver's fields (name, bytes).
#[derive(Clone, Debug)]
pub struct Checkpoint {
    pub header: Header,
    pub fields: Vec<(String, Vec<u8>)>,
}

#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{path}: {err}")]
    Io { path: PathBuf, err: std::io::Error },
    #[error("{path}: not a remous checkpoint")]
    NotACheckpoint { path: PathBuf },
    #[error("{path}: checkpoint format {found}, this remous reads format {FORMAT}")]
    Format { path: PathBuf, found: u32 },
    #[error("{path}: the checkpoint is truncated ({len} bytes)")]
    Truncated { path: PathBuf, len: usize },
    #[error("{path}: the checkpoint is corrupted (checksum {found:08x}, expected {expected:08x})")]
    Checksum { path: PathBuf, found: u32, expected: u32 },
    #[error("{path}: the checkpoint's header does not parse: {message}")]
    Header { path: PathBuf, message: String },
    #[error("{path}: {message}")]
    Mismatch { path: PathBuf, message: String },
}

/// A fingerprint (FNV-1a, 64 bits) of the case as JSON.
pub fn case_hash(case: &crate::case::Case) -> String {
    let s = serde_json::to_string(case).expect("case serialises");
    let mut h: u64 = 0xcbf29ce484222325;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

impl Checkpoint {
    pub fn field(&self, name: &str) -> Option<&[u8]> {
        self.fields.iter().find(|f| f.0 == name).map(|f| f.1.as_slice())
    }

    /// A field as a vector of plain values; a missing field or one of another length is an error.
    pub fn values<T: bytemuck::Pod>(&self, name: &str, len: usize) -> Result<Vec<T>, String> {
        let b = self.field(name).ok_or_else(|| format!("the checkpoint has no field `{name}`"))?;
        if b.len() != len * std::mem::size_of::<T>() {
            return Err(format!("the checkpoint's field `{name}` holds {} bytes, not {len} values", b.len()));
        }
        Ok(bytemuck::pod_collect_to_vec(b))
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        let header = serde_json::to_vec(&self.header).expect("header serialises");
        let mut out = Vec::with_capacity(header.len() + self.fields.iter().map(|f| f.1.len() + 64).sum::<usize>());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT.to_le_bytes());
        out.extend_from_slice(&(header.len() as u64).to_le_bytes());
        out.extend_from_slice(&header);
        out.extend_from_slice(&(self.fields.len() as u32).to_le_bytes());
        for (name, b) in &self.fields {
            out.extend_from_slice(&(name.len() as u32).to_le_bytes());
            out.extend_from_slice(name.as_bytes());
            out.extend_from_slice(&(b.len() as u64).to_le_bytes());
            out.extend_from_slice(b);
        }
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        out
    }

    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Checkpoint, CheckpointError> {
        let path = path.to_path_buf();
        if bytes.len() < 8 || &bytes[..8] != MAGIC {
            return Err(CheckpointError::NotACheckpoint { path });
        }
        let truncated = || CheckpointError::Truncated { path: path.clone(), len: bytes.len() };
        if bytes.len() < 12 {
            return Err(truncated());
        }
        let format = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if format != FORMAT {
            return Err(CheckpointError::Format { path, found: format });
        }
        if bytes.len() < 12 + 8 + 4 + 4 {
            return Err(truncated());
        }
        // the checksum first: a damaged file says so, whatever part of it is damaged
        let (body, tail) = bytes.split_at(bytes.len() - 4);
        let expected = u32::from_le_bytes(tail.try_into().expect("4 bytes"));
        let found = crc32fast::hash(body);
        if found != expected {
            // a file cut short reads as a checksum mismatch too; say truncated when its own
            // lengths reach past its end
            if Self::lengths_overrun(body) {
                return Err(truncated());
            }
            return Err(CheckpointError::Checksum { path, found, expected });
        }
        let mut r = Reader { b: body, at: 12 };
        type Parts = (Vec<u8>, Vec<(String, Vec<u8>)>);
        let parse = |r: &mut Reader| -> Option<Parts> {
            let hl = r.u64()? as usize;
            let header = r.take(hl)?.to_vec();
            let nf = r.u32()? as usize;
            let mut fields = Vec::with_capacity(nf.min(1024));
            for _ in 0..nf {
                let nl = r.u32()? as usize;
                let name = String::from_utf8(r.take(nl)?.to_vec()).ok()?;
                let len = r.u64()? as usize;
                fields.push((name, r.take(len)?.to_vec()));
            }
            (r.at == r.b.len()).then_some((header, fields))
        };
        let (header, fields) = parse(&mut r).ok_or_else(truncated)?;
        let header: Header = serde_json::from_slice(&header)
            .map_err(|e| CheckpointError::Header { path: path.clone(), message: e.to_string() })?;
        Ok(Checkpoint { header, fields })
    }

    /// Whether the lengths written in a (damaged) body reach past its end.
    fn lengths_overrun(body: &[u8]) -> bool {
        let mut r = Reader { b: body, at: 12 };
        let Some(hl) = r.u64() else { return true };
        if r.take(hl as usize).is_none() {
            return true;
        }
        let Some(nf) = r.u32() else { return true };
        for _ in 0..nf.min(1 << 16) {
            let Some(nl) = r.u32() else { return true };
            if r.take(nl as usize).is_none() {
                return true;
            }
            let Some(len) = r.u64() else { return true };
            if r.take(len as usize).is_none() {
                return true;
            }
        }
        false
    }

    /// Read and check a checkpoint file.
    pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|err| CheckpointError::Io { path: path.to_path_buf(), err })?;
        Checkpoint::from_bytes(&bytes, path)
    }

    /// Write atomically (temporary file, fsync, rename): the file at `path` is the old
    /// checkpoint or the new one at every moment.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        crate::atomic::write_atomic(path, &self.to_bytes())
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(n)?;
        let s = self.b.get(self.at..end)?;
        self.at = end;
        Some(s)
    }
    fn u32(&mut self) -> Option<u32> {
        self.take(4).map(|s| u32::from_le_bytes(s.try_into().expect("4 bytes")))
    }
    fn u64(&mut self) -> Option<u64> {
        self.take(8).map(|s| u64::from_le_bytes(s.try_into().expect("8 bytes")))
    }
}

/// The keys of two JSON values that differ, as dotted paths (`numerics.dr_m`).
pub fn differing_keys(a: &serde_json::Value, b: &serde_json::Value) -> Vec<String> {
    fn walk(a: &serde_json::Value, b: &serde_json::Value, at: &str, out: &mut Vec<String>) {
        use serde_json::Value::{Array, Object};
        match (a, b) {
            (Object(x), Object(y)) => {
                let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
                keys.sort();
                keys.dedup();
                for k in keys {
                    let p = if at.is_empty() { k.clone() } else { format!("{at}.{k}") };
                    match (x.get(k), y.get(k)) {
                        (Some(u), Some(v)) => walk(u, v, &p, out),
                        _ => out.push(p),
                    }
                }
            }
            (Array(x), Array(y)) if x.len() == y.len() => {
                for (i, (u, v)) in x.iter().zip(y).enumerate() {
                    walk(u, v, &format!("{at}[{i}]"), out);
                }
            }
            _ if a != b => out.push(at.to_string()),
            _ => {}
        }
    }
    let mut out = vec![];
    walk(a, b, "", &mut out);
    out
}
