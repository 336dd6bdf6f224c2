//! `surface_NNNN.csv` per snapshot; `front.csv`, `energy.csv` and `probes.csv` as time series.
//! Comma-separated with one header line; units in the column names.

use super::{named, Snapshot, SnapshotWriter};
use crate::analysis;
use std::fmt::Write as _;
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

/// Free-surface particles of each snapshot.
pub struct SurfaceWriter;

impl SnapshotWriter for SurfaceWriter {
    fn write(&mut self, dir: &Path, s: &Snapshot) -> std::io::Result<()> {
        let mut f = String::from("x_m,y_m\n");
        for i in 0..s.ps.len() {
            if s.surface[i] {
                let _ = writeln!(f, "{:.6},{:.6}", s.ps.pos[i][0], s.ps.pos[i][1]);
            }
        }
        crate::atomic::write_atomic(&dir.join(format!("surface_{:04}.csv", s.index)), f.as_bytes())
    }
}

/// Append-only time series: the header is written when the file is created, one row per call,
/// written at once so that nothing is lost if the run stops. Its length is kept, so that a
/// resumed run cuts it back to the rows of its checkpoint.
pub struct Series {
    path: PathBuf,
    file: std::fs::File,
    len: u64,
}

impl Series {
    pub fn create(path: &Path, header: &str) -> std::io::Result<Series> {
        let file = std::fs::File::create(path).map_err(named(path))?;
        let mut s = Series { path: path.to_path_buf(), file, len: 0 };
        s.line(header)?;
        Ok(s)
    }

    fn line(&mut self, text: &str) -> std::io::Result<()> {
        let line = format!("{text}\n");
        self.file.write_all(line.as_bytes()).map_err(named(&self.path))?;
        self.len += line.len() as u64;
        Ok(())
    }

    pub fn row(&mut self, cells: &[String]) -> std::io::Result<()> {
        self.line(&cells.join(","))
    }

    /// Open an existing series cut back to `len` bytes, to go on appending there.
    pub fn reopen(path: &Path, len: u64) -> std::io::Result<Series> {
        let mut file = std::fs::OpenOptions::new().write(true).open(path).map_err(named(path))?;
        if file.metadata().map_err(named(path))?.len() < len {
            return Err(std::io::Error::other(format!(
                "{}: shorter than its checkpoint says ({len} bytes)",
                path.display()
            )));
        }
        file.set_len(len).map_err(named(path))?;
        file.seek(std::io::SeekFrom::Start(len)).map_err(named(path))?;
        Ok(Series { path: path.to_path_buf(), file, len })
    }
}

/// front.csv, energy.csv and (with probes) probes.csv.
pub struct SeriesWriter {
    front: Series,
    energy: Series,
    probes: Option<Series>,
    probe_points: Vec<[f64; 2]>,
}

impl SeriesWriter {
    pub fn create(dir: &Path, probe_points: Vec<[f64; 2]>) -> std::io::Result<Self> {
        Ok(SeriesWriter {
            front: Series::create(&dir.join("front.csv"), "t_s,front_x_m")?,
            energy: Series::create(&dir.join("energy.csv"), "t_s,kinetic_J_per_m,potential_J_per_m,mass_kg_per_m")?,
            probes: if probe_points.is_empty() {
                None
            } else {
                Some(Series::create(&dir.join("probes.csv"), "t_s,probe,x_m,y_m,p_Pa,u_m_s,v_m_s")?)
            },
            probe_points,
        })
    }

    /// The series of an interrupted run, cut back to the lengths of its checkpoint
    /// ([`SnapshotWriter::state`]) to go on from there.
    pub fn reopen(dir: &Path, probe_points: Vec<[f64; 2]>, state: &serde_json::Value) -> std::io::Result<Self> {
        let lens: Vec<u64> = serde_json::from_value(state.clone()).map_err(std::io::Error::other)?;
        let want = if probe_points.is_empty() { 2 } else { 3 };
        if lens.len() != want {
            return Err(std::io::Error::other("the checkpoint's series do not match the case's"));
        }
        Ok(SeriesWriter {
            front: Series::reopen(&dir.join("front.csv"), lens[0])?,
            energy: Series::reopen(&dir.join("energy.csv"), lens[1])?,
            probes: if want == 3 { Some(Series::reopen(&dir.join("probes.csv"), lens[2])?) } else { None },
            probe_points,
        })
    }

    fn series(&self) -> Vec<&Series> {
        [Some(&self.front), Some(&self.energy), self.probes.as_ref()].into_iter().flatten().collect()
    }
}

impl SnapshotWriter for SeriesWriter {
    fn state(&self) -> serde_json::Value {
        serde_json::json!(self.series().iter().map(|s| s.len).collect::<Vec<u64>>())
    }

    fn write(&mut self, _dir: &Path, s: &Snapshot) -> std::io::Result<()> {
        let t = format!("{:.6}", s.t);
        let front = s.front.map_or("nan".to_string(), |x| format!("{x:.6}"));
        self.front.row(&[t.clone(), front])?;
        let (ek, ep, m) = analysis::energy(s.prm, s.ps);
        self.energy.row(&[t.clone(), format!("{ek:.9e}"), format!("{ep:.9e}"), format!("{m:.9e}")])?;
        if let Some(pr) = &mut self.probes {
            for (k, pt) in self.probe_points.iter().enumerate() {
                let (p, u) = analysis::probe(s.prm, s.ps, *pt)
                    .map_or(("nan".into(), ["nan".into(), "nan".into()]), |(p, u)| {
                        (format!("{p:.6e}"), [format!("{:.6e}", u[0]), format!("{:.6e}", u[1])])
                    });
                pr.row(&[
                    t.clone(),
                    k.to_string(),
                    format!("{}", pt[0]),
                    format!("{}", pt[1]),
                    p,
                    u[0].clone(),
                    u[1].clone(),
                ])?;
            }
        }
        Ok(())
    }
}
