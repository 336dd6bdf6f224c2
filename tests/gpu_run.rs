//! Whole runs on the GPU path: agreement with the CPU path on the gate case, and bit-identical
//! repeated runs. Need a GPU adapter (lavapipe in CI); REMOUS_SKIP_GPU=1 skips them.

mod common;
use remous::case::Overrides;
use remous::{analysis, Backend, Engine};

fn gpu_available() -> bool {
    common::gpu_context().is_some()
}

/// janosi_d38 at dr = 5 mm to t = 0.3 s, laminar.
///
/// At 0.3 s the front, a toe reading on a plunging jet, moves by up to a spacing with the order of
/// the sums alone. Measured at 70ea6b1, this case on each grid of cells (`cell_reach` x
/// `cell_reach_y`), fronts at 0.3 s in m (0.4498 m at 0.1 s and 0.5744 m at 0.2 s in all eight):
///
/// | grid | CPU | lavapipe | apart |
/// |---|---|---|---|
/// | 2 x 2 (the default) | 0.6911 | 0.6959 | 4.8 mm |
/// | 4 x 1 | 0.6922 | 0.6871 | 5.1 mm |
/// | 3 x 1 | 0.6930 | 0.6937 | 0.7 mm |
/// | 1 x 1 | 0.6887 | 0.6870 | 1.7 mm |
///
/// So the fronts are compared at 0.1 and 0.2 s only, and at every time the water's level over
/// three bands and the energies, which the order of the sums does not move so. Measured
/// (`cargo test --release --test gpu_run -- --nocapture`, solver of f51a849, lavapipe of Mesa
/// 25.0.7 against the CPU path): fronts 0.0 mm apart at 0.1 and 0.2 s; levels at most 0.70 mm
/// apart (the jet's landing band at 0.2 s), the others within 0.01 mm; kinetic energy 0.075 %
/// apart at 0.3 s, 0.002 % before, potential energy at most 0.005 %.
#[test]
fn janosi_d38_gpu_follows_the_cpu_path() {
    if !gpu_available() {
        return;
    }
    compare_paths(Overrides { dr_m: Some(0.005), ..Default::default() }, 0.25, 3e-3);
}

/// The same with the non-linear closure (k, eps, the tensor eddy viscosity, the wall function),
/// at 8 mm. The front is a maximum over particles: at 8 mm one particle at the jet's tip
/// crossing the 1 cm threshold moves it by a spacing or more, and after 0.1 s the two paths'
/// rounding differences (1e-7 per pass) decide such crossings (measured 1.5 cm apart at 0.2 s
/// at 70ea6b1, while the energies agreed to 0.1 %). So the fronts are compared at 0.1 s only.
///
/// Measured as above: fronts equal at 0.1 s; levels within 0.011 mm; energies within 0.007 %
/// up to 0.2 s and 0.016 % at 0.3 s. The energies at 0.3 s are held to 3 % all the same: after
/// the jet has plunged, this case's kinetic energy moves by more than 1 % with nothing but the
/// time steps that output times clip (on the CPU path, `remous run --dr 0.008 --closure nonlinear
/// --t-end 0.3` with `times_s` of the case edited: 9.46 to 9.93 J/m over five output schedules;
/// for the same schedule, the GPU path was 1.8 % above to 0.55 % below the CPU path). At 0.3 s
/// the energies therefore catch gross errors only; the levels, and the twin tests of every pass,
/// catch the small ones.
#[test]
fn janosi_d38_nonlinear_closure_gpu_follows_the_cpu_path() {
    if !gpu_available() {
        return;
    }
    compare_paths(
        Overrides { dr_m: Some(0.008), closure: Some(remous::case::ClosureKind::Nonlinear), ..Default::default() },
        0.15,
        0.03,
    );
}

/// The gate case with its air (cases/janosi_d38_air.toml, docs/physics.md section 7) at 1 cm,
/// laminar, on both paths: the water's and the air's kinetic energy, the water's potential
/// energy, front and levels.
///
/// Measured (`cargo test --release --test gpu_run -- janosi_d38_air --nocapture`, lavapipe of
/// Mesa 25.0.7 against the CPU path), the energies (relative): within 4e-6 up to 0.02 s, where
/// the paths differ by their rounding, which then grows as the jet forms under the air. At 0.1 s
/// it depends on the output times, which clip time steps: 1e-5 (water) and 7e-4 (air) with this
/// test's, 0.12 % with the single-phase test's (0.1, 0.2, 0.3 s), 0.5 % with outputs at
/// 0.5, 1, 2, 5, 10, 20 and 50 ms before it; the single-phase runs agree to 0.002 % at 0.1 s.
/// So the energies are held to 2e-5 up to 0.02 s (five times the measured) and to 2 % at 0.1 s
/// (four times), the front and the levels as the single-phase runs'.
#[test]
fn janosi_d38_air_gpu_follows_the_cpu_path() {
    if !gpu_available() {
        return;
    }
    let case = common::load("janosi_d38_air", Overrides { dr_m: Some(0.01), ..Default::default() });
    let air_energy = |ps: &remous::geometry::Particles| -> f64 {
        (0..ps.len())
            .filter(|&i| ps.kind[i] == remous::geometry::FLUID && ps.phase[i] == remous::phase::AIR)
            .map(|i| 0.5 * ps.mass[i] as f64 * (ps.vel[i][0].powi(2) + ps.vel[i][1].powi(2)) as f64)
            .sum()
    };
    let mut runs = vec![];
    for backend in [Backend::Cpu, Backend::Gpu] {
        let mut e = Engine::new(&case, backend).unwrap();
        let mut rows = vec![];
        for t in [0.01, 0.02, 0.1] {
            e.advance_to(t, &mut |_, _| {}).expect("finite fields");
            let h = e.host_state();
            let (_, front) = remous::surface_and_front(&case, &h.prm, &h.grid, &h.ps);
            let (ek, ep, _) = analysis::energy(&h.prm, &h.ps);
            let levels = LEVEL_BANDS_M.map(|b| analysis::level_over(&h.prm, &h.ps, b).expect("water in the band"));
            rows.push((h.t, front, [ek, ep, air_energy(&h.ps)], levels));
        }
        runs.push(rows);
    }
    for (c, g) in runs[0].iter().zip(&runs[1]) {
        println!("t = {:.3}: front cpu {:?} gpu {:?}; energies cpu {:?} gpu {:?}", c.0, c.1, g.1, c.2, g.2);
        assert!((c.0 - g.0).abs() < 1e-6, "times {} {}", c.0, g.0);
        // the front: none before the water has left the gate's foot
        match (c.1, g.1) {
            (Some(fc), Some(fg)) => assert!((fc - fg).abs() <= 1e-3, "fronts {fc} and {fg} at t = {}", c.0),
            (fc, fg) => assert_eq!(fc, fg, "fronts at t = {}", c.0),
        }
        for (b, (lc, lg)) in c.3.iter().zip(&g.3).enumerate() {
            assert!((lc - lg).abs() <= 1.5e-3, "levels over {:?}: {lc} and {lg} at t = {}", LEVEL_BANDS_M[b], c.0);
        }
        let tol = if c.0 < 0.05 { 2e-5 } else { 0.02 };
        for (k, name) in ["water's kinetic", "water's potential", "air's kinetic"].iter().enumerate() {
            let rel = (c.2[k] - g.2[k]).abs() / c.2[k];
            println!("  {name} energy: {rel:.2e} apart");
            assert!(rel <= tol, "{name} energy {rel:.2e} apart (tolerance {tol:.0e}) at t = {}", c.0);
        }
    }
}

/// The bands of x (m) whose water level (analysis::level_over) the paths are compared over: the
/// reservoir, the jet's landing ahead of the gate, the bore's run ahead.
const LEVEL_BANDS_M: [[f64; 2]; 3] = [[0.0, 0.3], [0.45, 0.55], [0.8, 1.0]];

/// Fronts within 1 mm (measured equal) before `fronts_until` s; levels within 1.5 mm (twice the
/// largest measured difference) at every time; energies within 0.05 % (seven times the largest
/// measured) up to 0.2 s and within `late_energy` (relative) at 0.3 s; the mass to 1e-6.
fn compare_paths(ov: Overrides, fronts_until: f64, late_energy: f64) {
    let case = common::load("janosi_d38", ov);
    let mut runs = vec![];
    for backend in [Backend::Cpu, Backend::Gpu] {
        let mut e = Engine::new(&case, backend).unwrap();
        let mut rows = vec![];
        for t in [0.1, 0.2, 0.3] {
            e.advance_to(t, &mut |_, _| {}).expect("finite fields");
            let h = e.host_state();
            let (_, front) = remous::surface_and_front(&case, &h.prm, &h.grid, &h.ps);
            let (ek, ep, m) = analysis::energy(&h.prm, &h.ps);
            let levels = LEVEL_BANDS_M.map(|b| analysis::level_over(&h.prm, &h.ps, b).expect("water in the band"));
            rows.push((h.t, front.unwrap(), ek, ep, m, levels));
            if case.closure.kind.has_k() {
                let k = &h.fields.iter().find(|f| f.0 == "k").expect("k field").1;
                let fluid = (0..h.ps.len()).filter(|&i| h.ps.kind[i] == remous::geometry::FLUID);
                assert!(fluid.clone().all(|i| k[i] > 0.0 && k[i].is_finite()), "k > 0 on {backend:?}");
            }
        }
        runs.push(rows);
    }
    for (c, g) in runs[0].iter().zip(&runs[1]) {
        println!(
            "t = {:.3}: front cpu {:.4} gpu {:.4}; kinetic cpu {:.4} gpu {:.4}; potential cpu {:.4} gpu {:.4}; levels cpu {:?} gpu {:?}",
            c.0, c.1, g.1, c.2, g.2, c.3, g.3, c.5, g.5
        );
        assert!((c.0 - g.0).abs() < 1e-6, "times {} {}", c.0, g.0);
        if c.0 < fronts_until {
            assert!((c.1 - g.1).abs() <= 1e-3, "fronts {} and {} at t = {}", c.1, g.1, c.0);
        }
        for (b, (lc, lg)) in c.5.iter().zip(&g.5).enumerate() {
            assert!((lc - lg).abs() <= 1.5e-3, "levels over {:?}: {lc} and {lg} at t = {}", LEVEL_BANDS_M[b], c.0);
        }
        let etol = if c.0 < 0.25 { 5e-4 } else { late_energy };
        assert!(
            (c.2 - g.2).abs() <= etol * c.2,
            "kinetic energy differs by more than {etol} (relative) at t = {}",
            c.0
        );
        assert!(
            (c.3 - g.3).abs() <= etol * c.3,
            "potential energy differs by more than {etol} (relative) at t = {}",
            c.0
        );
        assert!((c.4 - g.4).abs() <= 1e-6 * c.4, "mass");
    }
}

/// Two GPU runs of the same case through the CLI give identical snapshot files.
#[test]
fn gpu_runs_are_bit_identical() {
    if !gpu_available() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let case = common::case_path("janosi_d38");
    for d in ["a", "b"] {
        assert_cmd::Command::cargo_bin("remous")
            .unwrap()
            .args(["run", case.to_str().unwrap(), "--backend", "gpu", "--dr", "0.01", "--t-end", "0.05", "--out"])
            .arg(tmp.path().join(d))
            .assert()
            .success();
    }
    for f in ["particles_0001.vtu", "surface_0001.csv", "front.csv", "energy.csv", "frame_0001.png"] {
        let a = std::fs::read(tmp.path().join("a").join(f)).unwrap();
        let b = std::fs::read(tmp.path().join("b").join(f)).unwrap();
        assert!(a == b, "{f} differs between two identical GPU runs");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("a/run.json")).unwrap()).unwrap();
    assert_eq!(json["backend"], "gpu");
    assert_ne!(json["adapter"], "cpu");
}

/// Double-buffered snapshots: a state staged at an output time and read while the next steps
/// already run is the state of that time, and the steps started early leave the run unchanged.
#[test]
fn staged_snapshots_hold_their_time_while_the_solver_goes_on() {
    if !gpu_available() {
        return;
    }
    let ov = Overrides { dr_m: Some(0.01), closure: Some(remous::case::ClosureKind::KEpsilon), ..Default::default() };
    let case = common::load("janosi_d38", ov);
    let mut overlapped = Engine::new(&case, Backend::Gpu).unwrap();
    let mut plain = Engine::new(&case, Backend::Gpu).unwrap();
    for t in [0.02, 0.04] {
        overlapped.advance_to(t, &mut |_, _| {}).unwrap();
        plain.advance_to(t, &mut |_, _| {}).unwrap();
        let pending = overlapped.begin_output();
        overlapped.start_towards(t + 0.02);
        let a = overlapped.finish_output(pending);
        let Engine::Gpu(g) = &plain else { unreachable!() };
        let b = g.download();
        assert_eq!(a.t, plain.status().0, "staged time");
        assert_eq!(a.ps.pos, b.pos, "positions at t = {t}");
        assert_eq!(a.ps.vel, b.vel, "velocities at t = {t}");
        assert_eq!(a.fields.len(), g.closure_fields().len());
        for (fa, fb) in a.fields.iter().zip(g.closure_fields()) {
            assert_eq!(fa.0, fb.0);
            assert_eq!(fa.1, fb.1, "{} at t = {t}", fa.0);
        }
    }
}
