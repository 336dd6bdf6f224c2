//! VTK XML unstructured grids, one per snapshot (`particles_NNNN.vtu`), and the time-series
//! index `particles.pvd`. ASCII, fixed formatting, no wall-clock data: identical runs give
//! identical files.

use super::{Snapshot, SnapshotWriter};
use crate::geometry::OUT;
use std::fmt::Write as _;
use std::path::Path;

#[derive(Default)]
pub struct VtuWriter {
    entries: Vec<(f64, String)>,
}

pub fn vtu_name(index: usize) -> String {
    format!("particles_{index:04}.vtu")
}

impl SnapshotWriter for VtuWriter {
    fn write(&mut self, dir: &Path, s: &Snapshot) -> std::io::Result<()> {
        let name = vtu_name(s.index);
        write_vtu(&dir.join(&name), s)?;
        self.entries.push((s.t, name));
        // rewrite the index every time, so a run that stops early still opens in ParaView
        self.write_pvd(dir)
    }

    fn finish(&mut self, dir: &Path) -> std::io::Result<()> {
        self.write_pvd(dir)
    }
}

/// One snapshot as a VTK XML unstructured grid of vertices (flagged-out particles left out).
pub fn write_vtu(path: &Path, s: &Snapshot) -> std::io::Result<()> {
    let ps = s.ps;
    let idx: Vec<usize> = (0..ps.len()).filter(|&i| ps.kind[i] != OUT).collect();
    let n = idx.len();
    let mut o = String::with_capacity(n * 160 + 1024);
    o.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n");
    let _ = writeln!(o, "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:.9e}</DataArray></FieldData>", s.t);
    let _ = writeln!(o, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">");
    o.push_str("<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    o.push_str("<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{:e} {:e} 0", ps.vel[i][0], ps.vel[i][1]);
    }
    o.push_str("</DataArray>\n");
    let scalar = |o: &mut String, name: &str, f: &dyn Fn(usize) -> f32| {
        let _ = writeln!(o, "<DataArray type=\"Float32\" Name=\"{name}\" format=\"ascii\">");
        for &i in &idx {
            let _ = writeln!(o, "{:e}", f(i));
        }
        o.push_str("</DataArray>\n");
    };
    scalar(&mut o, "pressure", &|i| ps.p[i]);
    scalar(&mut o, "density", &|i| ps.rho[i]);
    scalar(&mut o, "speed", &|i| super::speed(ps.vel[i]));
    for (name, v) in &s.fields {
        scalar(&mut o, name, &|i| v[i]);
    }
    o.push_str("<DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{}", ps.kind[i]);
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"free_surface\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{}", s.surface[i] as i32);
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"id\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{i}");
    }
    o.push_str("</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{:e} {:e} 0", ps.pos[i][0], ps.pos[i][1]);
    }
    o.push_str("</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
    for k in 0..n {
        let _ = writeln!(o, "{k}");
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
    for k in 0..n {
        let _ = writeln!(o, "{}", k + 1);
    }
    o.push_str("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for _ in 0..n {
        o.push_str("1\n");
    }
    o.push_str("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    std::fs::write(path, o)
}

impl VtuWriter {
    fn write_pvd(&self, dir: &Path) -> std::io::Result<()> {
        let mut o = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n");
        for (t, name) in &self.entries {
            let _ = writeln!(o, "<DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{name}\"/>");
        }
        o.push_str("</Collection>\n</VTKFile>\n");
        std::fs::write(dir.join("particles.pvd"), o)
    }
}
