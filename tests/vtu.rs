//! Snapshots in the three VTU encodings hold the same numbers, read back by remous's reader and,
//! where python3-vtk9 is installed, by VTK's own XML reader (REMOUS_REQUIRE_VTK=1 makes its
//! absence a failure: `.ci/run` sets it when it installed the package).

mod common;
use assert_cmd::Command;
use remous::output::vtu::{read_vtu, VtuData};
use std::path::Path;

const FIELDS: [&str; 11] =
    ["velocity", "pressure", "density", "speed", "nu_t", "k", "eps", "kind", "free_surface", "id", "Points"];

/// The gate case at 1 cm with k-epsilon to 0.02 s, its snapshots written with `encoding`.
fn run(dir: &Path, encoding: &str) -> std::path::PathBuf {
    let src = std::fs::read_to_string(common::case_path("janosi_d38"))
        .unwrap()
        .replace("[output]\n", &format!("[output]\nvtu_encoding = \"{encoding}\"\n"));
    assert!(src.contains("vtu_encoding"));
    let case = dir.join(format!("{encoding}.toml"));
    std::fs::write(&case, src).unwrap();
    let out = dir.join(encoding);
    Command::cargo_bin("remous")
        .unwrap()
        .arg("run")
        .arg(&case)
        .args(["--backend", "cpu", "--closure", "k-epsilon", "--dr", "0.01", "--t-end", "0.02", "-q", "--out"])
        .arg(&out)
        .assert()
        .success();
    out
}

fn same(a: &VtuData, b: &VtuData, what: &str) {
    assert_eq!(a.time, b.time, "{what}");
    assert_eq!(a.points, b.points, "{what}");
    let names = |d: &VtuData| d.arrays.iter().map(|x| (x.0.clone(), x.1)).collect::<Vec<_>>();
    assert_eq!(names(a), names(b), "{what}");
    for (x, y) in a.arrays.iter().zip(&b.arrays) {
        assert_eq!(x.2.len(), y.2.len(), "{what} {}", x.0);
        // every value as the f32 it was: ascii writes the shortest text that reads back exactly
        for (u, v) in x.2.iter().zip(&y.2) {
            assert_eq!(*u as f32, *v as f32, "{what} {}", x.0);
        }
    }
}

#[test]
fn raw_zlib_and_ascii_snapshots_hold_the_same_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs: Vec<_> = ["raw", "zlib", "ascii"].iter().map(|e| (*e, run(tmp.path(), e))).collect();
    let file = "particles_0001.vtu";
    let data: Vec<VtuData> = dirs.iter().map(|(_, d)| read_vtu(&d.join(file)).unwrap()).collect();
    let d = &data[0];
    assert!(d.points > 1000, "{}", d.points);
    assert!((d.time - 0.02).abs() < 1e-9, "{}", d.time);
    for name in FIELDS {
        let a = d.array(name).unwrap_or_else(|| panic!("no array {name}"));
        let comps = d.arrays.iter().find(|x| x.0 == name).unwrap().1;
        assert_eq!(a.len(), d.points * comps, "{name}");
        assert!(a.iter().all(|v| v.is_finite()), "{name}");
    }
    assert!(d.array("speed").unwrap().iter().any(|&s| s > 0.05));
    same(d, &data[1], "zlib");
    same(d, &data[2], "ascii");
    let size = |e: usize| std::fs::metadata(dirs[e].1.join(file)).unwrap().len();
    assert!(size(1) < size(0) && size(0) < size(2), "zlib {} raw {} ascii {}", size(1), size(0), size(2));
    // identical runs write identical files, whatever the encoding
    std::fs::create_dir_all(tmp.path().join("again")).unwrap();
    let again = run(&tmp.path().join("again"), "zlib").join(file);
    assert_eq!(std::fs::read(again).unwrap(), std::fs::read(dirs[1].1.join(file)).unwrap());

    // VTK's own reader
    // Debian's python3-vtk9 is for the system's python3, whatever else is first on the PATH
    let python = if Path::new("/usr/bin/python3").exists() { "/usr/bin/python3" } else { "python3" };
    let probe = std::process::Command::new(python).args(["-c", "import vtk"]).output();
    if !probe.is_ok_and(|o| o.status.success()) {
        assert!(
            std::env::var_os("REMOUS_REQUIRE_VTK").is_none(),
            "REMOUS_REQUIRE_VTK is set but python3 cannot import vtk"
        );
        common::skip(
            common::Skip::Missing,
            "VTK's reader of the snapshots",
            "python3 cannot import vtk (python3-vtk9)",
        );
        return;
    }
    let script = r#"
import sys, vtk
def total(a):
    return sum(a.GetComponent(i, c) for i in range(a.GetNumberOfTuples()) for c in range(a.GetNumberOfComponents()))
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(sys.argv[1])
r.Update()
g = r.GetOutput()
pd = g.GetPointData()
print("points", g.GetNumberOfPoints())
print("cells", g.GetNumberOfCells())
for i in range(pd.GetNumberOfArrays()):
    a = pd.GetArray(i)
    print("array", a.GetName(), a.GetNumberOfComponents(), repr(total(a)))
print("array Points 3", repr(total(g.GetPoints().GetData())))
"#;
    for (e, dir) in &dirs {
        let o = std::process::Command::new(python).args(["-c", script]).arg(dir.join(file)).output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{e}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(text.contains(&format!("points {}", d.points)), "{e}: {text}");
        assert!(text.contains(&format!("cells {}", d.points)), "{e}: {text}");
        for (name, comps, values) in
            d.arrays.iter().filter(|a| !["connectivity", "offsets", "types"].contains(&a.0.as_str()))
        {
            let line = text
                .lines()
                .find(|l| l.starts_with(&format!("array {name} {comps} ")))
                .unwrap_or_else(|| panic!("{e}: VTK does not see {name} ({comps}): {text}"));
            let sum: f64 = line.rsplit(' ').next().unwrap().parse().unwrap();
            let want: f64 = values.iter().map(|v| *v as f32 as f64).sum();
            assert!((sum - want).abs() <= 1e-9 * want.abs().max(1.0), "{e} {name}: VTK {sum}, remous {want}");
        }
        println!("{e}: VTK reads {} points and {} arrays", d.points, d.arrays.len());
    }
}
