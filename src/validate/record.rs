//! The record of a validation run: what one simulation left (run facts, fronts, surfaces at the
//! profile times, measures), its key (the fingerprint of its inputs) and how the runs folder
//! keeps it. The runner writes records; the report's sections read them.

use crate::backend::Backend;
use crate::case::Case;
use crate::error::RunError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A surface at one time (m).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct SurfaceAt {
    pub t: f64,
    pub points: Vec<[f32; 2]>,
    /// Per point: on the outer outline (analysis::outer_outline); empty in records without it.
    #[serde(default)]
    pub outer: Vec<bool>,
}

/// What one simulation left: run facts, fronts, surfaces at the profile times, extra figures.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Record {
    pub key: String,
    pub label: String,
    pub case: String,
    pub closure: String,
    pub dr_m: f64,
    pub backend: Backend,
    pub adapter: String,
    /// The processor, threads and system the run (its last part) ran on (`host::machine`;
    /// empty in records written before it was kept).
    #[serde(default)]
    pub machine: String,
    pub particles: usize,
    pub steps: u64,
    /// Fluid particles that left the domain box (None in records written before it was kept).
    #[serde(default)]
    pub escaped: Option<usize>,
    pub wall_time_s: f64,
    /// "completed" or the error that stopped the run.
    pub status: String,
    pub times: Vec<f64>,
    /// The bore's toe at each output time (analysis::front_position).
    pub fronts: Vec<Option<f64>>,
    /// The front with splashes landed ahead of the bore (analysis::front_position_any; empty in
    /// records written before it was kept).
    #[serde(default)]
    pub fronts_any: Vec<Option<f64>>,
    pub surfaces: Vec<SurfaceAt>,
    /// The gate cases, per output time (with `times`; empty in records written before they were
    /// kept): the air enclosed by the water past the gate (m^2, analysis::enclosed_air), the
    /// level over analysis::UPSTREAM_BAND_M (m), and the largest nu_T / nu0 of the fluid with
    /// its place (nu_T / nu0, x, y; None for laminar).
    #[serde(default)]
    pub cavity_m2: Vec<f64>,
    /// ... and the air under water there (m^2, analysis::air_under_water).
    #[serde(default)]
    pub air_under_m2: Vec<f64>,
    #[serde(default)]
    pub upstream_level_m: Vec<Option<f64>>,
    #[serde(default)]
    pub nu_t_peak: Vec<Option<[f64; 3]>>,
    /// Smallest k and eps of any fluid particle over the outputs (k-models).
    pub k_min: Option<f64>,
    pub eps_min: Option<f64>,
    /// Case-specific measures: (name, value).
    pub measures: Vec<(String, f64)>,
    /// Profiles for figures: (name, points).
    pub curves: Vec<(String, Vec<[f64; 2]>)>,
}

impl Record {
    pub fn ok(&self) -> bool {
        self.status == "completed"
    }
    pub fn measure(&self, name: &str) -> Option<f64> {
        self.measures.iter().find(|m| m.0 == name).map(|m| m.1)
    }
    pub fn surface_at(&self, t: f64) -> Option<&SurfaceAt> {
        self.surfaces.iter().find(|s| (s.t - t).abs() < 1e-9)
    }
    pub fn front_at(&self, t: f64) -> Option<f64> {
        self.times.iter().position(|&x| (x - t).abs() < 1e-9).and_then(|i| self.fronts[i])
    }
}

/// What a record's figures mean; a record of another format is run again. 3: `fronts` is the
/// bore's toe (the unbroken run of raised columns, any fluid), `fronts_any` the largest raised x
/// of the bulk.
/// 4: surfaces carry their outer-outline flags.
pub(crate) const RECORD_FORMAT: u32 = 4;

/// The key of a record: the fingerprint of the run's inputs (the case as the suite sets it, the
/// path, the kept times, the version and the record format). A wall treatment that runs the
/// closure as `k-models` does leaves `wall` out, so that the records of cases without the key
/// serve.
pub(crate) fn record_key(case: &Case, backend: crate::backend::Backend, keep: &[f64]) -> String {
    let mut ident = serde_json::to_string(&(case, backend, keep, env!("CARGO_PKG_VERSION"), RECORD_FORMAT))
        .expect("case serialises");
    if case.closure.wall.as_earlier(case.closure.kind) {
        // the closure's field, the one string field named "wall" (the walls are a list)
        let wall_field = format!("\"wall\":{},", serde_json::to_string(&case.closure.wall).expect("an enum"));
        ident = ident.replacen(&wall_field, "", 1);
    }
    fingerprint(&ident)
}

/// A record of a run as the runs folder keeps it: `<label>.json.gz` (gzip, which the records'
/// surfaces at 1 mm need: a few MB of JSON a run), or `<label>.json` (uncompressed), which it reads too.
pub(crate) fn read_record(dir: &Path, label: &str) -> Option<(PathBuf, String)> {
    let gz = dir.join(format!("{label}.json.gz"));
    if let Ok(bytes) = std::fs::read(&gz) {
        let mut text = String::new();
        use std::io::Read;
        flate2::read::GzDecoder::new(&bytes[..]).read_to_string(&mut text).ok()?;
        return Some((gz, text));
    }
    let plain = dir.join(format!("{label}.json"));
    std::fs::read_to_string(&plain).ok().map(|t| (plain, t))
}

/// Write a record as [`read_record`] reads it (gzip JSON, replaced atomically).
pub(crate) fn write_record(path: &Path, rec: &Record) -> Result<(), RunError> {
    use std::io::Write;
    let json = serde_json::to_string(rec).expect("record serialises");
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(json.as_bytes()).expect("in memory");
    let gz = e.finish().expect("in memory");
    crate::atomic::write_atomic(path, &gz).map_err(|e| RunError::Io { path: path.to_path_buf(), err: e })
}

/// A simple, stable fingerprint (FNV-1a) of a record's inputs.
pub(crate) fn fingerprint(s: &str) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}
