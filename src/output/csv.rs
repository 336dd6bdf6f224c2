//! `surface_NNNN.csv` per snapshot; `front.csv`, `energy.csv` and `probes.csv` as time series.
//! Comma-separated with one header line; units in the column names.

use super::{Snapshot, SnapshotWriter};
use crate::analysis;
use std::io::Write;
use std::path::Path;

/// Free-surface particles of each snapshot.
pub struct SurfaceWriter;

impl SnapshotWriter for SurfaceWriter {
    fn write(&mut self, dir: &Path, s: &Snapshot) -> std::io::Result<()> {
        let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join(format!("surface_{:04}.csv", s.index)))?);
        writeln!(f, "x_m,y_m")?;
        for i in 0..s.ps.len() {
            if s.surface[i] {
                writeln!(f, "{:.6},{:.6}", s.ps.pos[i][0], s.ps.pos[i][1])?;
            }
        }
        f.flush()
    }
}

/// Append-only time series: the header is written when the file is created, one row per call,
/// flushed at once so that nothing is lost if the run stops.
pub struct Series {
    file: std::io::BufWriter<std::fs::File>,
}

impl Series {
    pub fn create(path: &Path, header: &str) -> std::io::Result<Series> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(file, "{header}")?;
        file.flush()?;
        Ok(Series { file })
    }

    pub fn row(&mut self, cells: &[String]) -> std::io::Result<()> {
        writeln!(self.file, "{}", cells.join(","))?;
        self.file.flush()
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
}

impl SnapshotWriter for SeriesWriter {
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
