//! Size and write time of one .vtu snapshot of the gate case in each encoding, at the paper's
//! 1 mm (95 038 particles) and at 0.3 mm (about a million), k-epsilon fields included
//! (`cargo bench --bench snapshot`; REMOUS_SNAPSHOT_DR=0.002,0.001 picks other spacings).

use remous::case::{Case, ClosureKind, Overrides};
use remous::output::vtu::{read_vtu, write_vtu, VtuEncoding};
use remous::output::Snapshot;
use std::time::Instant;

fn main() {
    // `cargo bench` passes --bench; a filter argument is not used here
    let drs: Vec<f64> = std::env::var("REMOUS_SNAPSHOT_DR")
        .map(|s| s.split(',').map(|x| x.trim().parse().expect("a spacing in metres")).collect())
        .unwrap_or_else(|_| vec![0.001, 0.0003]);
    let dir = tempfile::tempdir().expect("a temporary folder");
    println!(
        "{:>10} {:>9} {:>10} {:>10} {:>10} {:>8}",
        "particles", "encoding", "MB", "B/particle", "write ms", "read ms"
    );
    for dr in drs {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/janosi_d38.toml");
        let ov = Overrides { dr_m: Some(dr), closure: Some(ClosureKind::KEpsilon), ..Default::default() };
        let case = Case::load(path.as_ref(), &ov).expect("the gate case");
        let mut ps = remous::geometry::build(&case);
        let prm = remous::layout::SimParams::new(&case, ps.len(), 0.15);
        let n = ps.len();
        // a state as a run leaves it: every float with a full mantissa (a fresh lattice at rest
        // compresses ten times better than any later snapshot)
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        for i in 0..n {
            ps.pos[i][0] += 0.3 * dr as f32 * (rnd() - 0.5);
            ps.pos[i][1] += 0.3 * dr as f32 * (rnd() - 0.5);
            ps.vel[i] = [2.0 * rnd() - 0.5, rnd() - 0.5];
            ps.rho[i] = 1000.0 * (1.0 + 0.01 * rnd());
            ps.p[i] = 1500.0 * rnd();
        }
        let fields_of: Vec<Vec<f32>> = (0..5).map(|_| (0..n).map(|_| 1e-4 * rnd()).collect()).collect();
        let field = |k: usize| fields_of[k - 1].clone();
        let fields = vec![
            ("nu_t", field(1)),
            ("k", field(2)),
            ("eps", field(3)),
            ("production", field(4)),
            ("stress_ratio", field(5)),
        ];
        let surface: Vec<bool> = (0..n).map(|i| i % 17 == 0).collect();
        let snap = Snapshot { index: 0, t: 0.343, prm: &prm, ps: &ps, surface: &surface, front: None, fields };
        for enc in [VtuEncoding::Ascii, VtuEncoding::Raw, VtuEncoding::Zlib] {
            let file = dir.path().join(format!("{}_{}.vtu", n, enc.name()));
            // the best of three (the machine is shared)
            let mut write = f64::MAX;
            let mut read = f64::MAX;
            for _ in 0..3 {
                let t = Instant::now();
                write_vtu(&file, &snap, enc).expect("write");
                write = write.min(t.elapsed().as_secs_f64() * 1e3);
                let t = Instant::now();
                let d = read_vtu(&file).expect("read back");
                read = read.min(t.elapsed().as_secs_f64() * 1e3);
                assert_eq!(d.points, n);
            }
            let bytes = std::fs::metadata(&file).expect("written").len() as f64;
            println!(
                "{:>10} {:>9} {:>10.1} {:>10.1} {:>10.0} {:>8.0}",
                n,
                enc.name(),
                bytes / 1e6,
                bytes / n as f64,
                write,
                read
            );
            std::fs::remove_file(&file).ok();
        }
    }
}
