//! Snapshot writers behind one trait: VTU + PVD (ParaView), PNG frames, CSV tables.

pub mod csv;
pub mod font;
pub mod png;
pub mod vtu;

use crate::geometry::Particles;
use crate::layout::SimParams;
use std::path::Path;

/// What a writer gets at an output time.
pub struct Snapshot<'a> {
    pub index: usize,
    pub t: f64,
    pub prm: &'a SimParams,
    pub ps: &'a Particles,
    /// Free-surface flag per particle (fluid only).
    pub surface: &'a [bool],
    /// Front position (m), docs/physics.md section 5.
    pub front: Option<f64>,
    /// Extra per-particle scalar fields (closure fields when present).
    pub fields: Vec<(&'static str, Vec<f32>)>,
}

/// A writer of each snapshot's files. Errors name the file. Files are written whole or not at
/// all ([`crate::atomic::write_atomic`]), except the series, which grow a row at a time.
pub trait SnapshotWriter {
    fn write(&mut self, dir: &Path, snap: &Snapshot) -> std::io::Result<()>;
    /// Called once after the last snapshot (and after a failure).
    fn finish(&mut self, _dir: &Path) -> std::io::Result<()> {
        Ok(())
    }
    /// What the writer must remember across an interruption (kept in the checkpoint).
    fn state(&self) -> serde_json::Value {
        serde_json::Value::Null
    }
    /// Take up a [`Self::state`] after a resume, with the folder as the checkpoint left it.
    fn restore(&mut self, _dir: &Path, _state: &serde_json::Value) -> std::io::Result<()> {
        Ok(())
    }
}

/// An i/o error that names its file.
pub fn named(path: &Path) -> impl FnOnce(std::io::Error) -> std::io::Error + '_ {
    move |e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

/// Speed of a particle.
pub fn speed(v: [f32; 2]) -> f32 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}
