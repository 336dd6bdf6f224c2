//! Water and air (docs/physics.md section 5) on the CPU path: the shipped two-phase cases at
//! coarse spacings, the case checks of the air phase, and the single-phase path left as it was.

mod common;
use remous::case::{Case, Overrides};
use remous::cpu::CpuSolver;
use remous::validate::two_phase::{rayleigh_taylor, two_layers};

/// Tolerances wide of what was measured (`cargo test --release --test two_phase --
/// --nocapture`, docs/physics.md section 7): at dr = 2 cm after 1 s the largest speed is
/// 0.069 sqrt(g h), the water's pressure 0.72 % off hydrostatic, the air's 11.5 % of its own
/// column's weight (0.28 Pa of 2.4). They catch an interface that mixes or a phase that pushes
/// the other (speeds of order sqrt(g h)); they are not the targets (1e-3 sqrt(g h), 1 %),
/// which the run does not meet, nor does the single-phase tank at 1 s (tests/polygon_rest.rs).
#[test]
fn two_layers_stay_at_rest() {
    let case = common::load("two_layers", Overrides { dr_m: Some(0.02), ..Default::default() });
    let mut s = CpuSolver::new(&case);
    s.run_to(case.case.t_end_s);
    let m = two_layers(&case, &s.ps);
    println!(
        "two_layers at dr = 2 cm, 1 s: largest speed {:.3e} sqrt(g h), water pressure error {:.3} %, air {:.3} %, {} crossed",
        m.speed,
        100.0 * m.water_pressure,
        100.0 * m.air_pressure,
        m.crossed
    );
    assert_eq!(m.crossed, 0, "particles on the other phase's side of the interface");
    assert!(m.speed < 0.15, "largest speed {} sqrt(g h)", m.speed);
    assert!(m.water_pressure < 0.015, "water pressure error {}", m.water_pressure);
    assert!(m.air_pressure < 0.25, "air pressure error {}", m.air_pressure);
}

/// The target itself: the growth rate within 10 % of linear theory (measured at dr = 5 mm:
/// 8.79 1/s against 8.45, +4.1 %).
#[test]
fn rayleigh_taylor_grows_at_the_linear_rate() {
    let case = common::load("rayleigh_taylor", Overrides { dr_m: Some(0.005), ..Default::default() });
    let rt = rayleigh_taylor(&case, 0.005);
    for (t, a) in &rt.samples {
        println!("t {t:.3} s  a {a:.5} m");
    }
    println!(
        "rayleigh_taylor at dr = 5 mm: growth {:.3} 1/s over {} samples, linear theory {:.3} (inviscid {:.3})",
        rt.growth,
        rt.fitted.len(),
        rt.theory,
        rt.inviscid
    );
    assert_eq!(rt.escaped, 0);
    assert!((rt.growth / rt.theory - 1.0).abs() < 0.1, "growth {} against {}", rt.growth, rt.theory);
}

/// The air phase's case checks: each refusal names its key and line.
#[test]
fn bad_air_is_refused_with_its_key() {
    let head =
        common::case_head("air", 0.1, [-0.1, -0.1], [0.5, 0.5]) + "[fluid]\nc0_m_s = 20.0\n[numerics]\ndr_m = 0.01\n";
    let water = "[[fluid_block]]\nmin_m = [0.0, 0.0]\nmax_m = [0.1, 0.1]\n";
    let air = "[[fluid_block]]\nphase = \"air\"\nmin_m = [0.0, 0.1]\nmax_m = [0.1, 0.2]\n";
    for (src, key) in [
        (format!("{head}{water}{air}"), "fluid_block[1].phase"),
        (format!("{head}[air]\n{water}"), "air"),
        (format!("{head}[air]\n{air}"), "air"),
        (format!("{head}[air]\nrho0_kg_m3 = -1.0\n{water}{air}"), "air.rho0_kg_m3"),
        (format!("{head}[air]\ngamma = 0.5\n{water}{air}"), "air.gamma"),
        (format!("{head}[air]\nartificial_viscosity = 2.0\n{water}{air}"), "air.artificial_viscosity"),
        (
            format!("{head}[air]\n{water}[[fluid_block]]\nphase = \"steam\"\nmin_m = [0.0, 0.1]\nmax_m = [0.1, 0.2]\n"),
            "phase",
        ),
    ] {
        let e = Case::parse(&src, "air.toml", &Overrides::default()).expect_err(key).to_string();
        assert!(e.contains(key), "{key}: {e}");
        assert!(e.starts_with("air.toml"), "{key}: {e}");
    }
    let ok = Case::parse(&format!("{head}[air]\n{water}{air}"), "air.toml", &Overrides::default()).unwrap();
    assert!(ok.two_phase());
}

/// A two-phase case runs on both paths (`auto` by its usual choice); the outputs carry the
/// phase and run.json the air's particles.
#[test]
fn both_paths_run_water_and_air_and_the_outputs_carry_the_phase() {
    let d = tempfile::tempdir().unwrap();
    let case = common::case_path("two_layers");
    let run = |backend: &str| {
        let o = assert_cmd::Command::cargo_bin("remous")
            .unwrap()
            .arg("run")
            .arg(&case)
            .args(["--backend", backend, "--dr", "0.04", "--t-end", "0.01", "-q", "--out"])
            .arg(d.path().join(backend))
            .output()
            .unwrap();
        assert!(o.status.success(), "{backend}: {}", String::from_utf8_lossy(&o.stderr));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.path().join(backend).join("run.json")).unwrap()).unwrap();
        assert!(summary["air_particles"].as_u64().unwrap() > 0, "{backend}: air particles");
        for f in ["particles_0000.vtu", "particles_0001.vtu"] {
            let vtu = std::fs::read(d.path().join(backend).join(f)).unwrap();
            assert!(String::from_utf8_lossy(&vtu).contains("Name=\"phase\""), "{backend}: {f} has no phase");
        }
        summary
    };
    assert_eq!(run("cpu")["backend"], "cpu");
    run("auto");
    if common::gpu_context().is_some() {
        assert_eq!(run("gpu")["backend"], "gpu");
    }
}

/// A case without air builds no phase but water, and its particles are those of the
/// single-phase geometry: the single-phase path does not change (the runs' outputs of the
/// gate case at 8 mm, CPU and GPU, are byte-identical to those before two phases; the
/// solver's branches for two phases are taken only with `[air]`).
#[test]
fn a_case_without_air_is_single_phase() {
    let case = common::load("janosi_d38", Overrides { dr_m: Some(0.01), ..Default::default() });
    assert!(!case.two_phase());
    let s = CpuSolver::new(&case);
    assert!(s.phases.is_none());
    assert!(!s.ps.has_air());
    assert!(s.ps.phase.iter().all(|&p| p == remous::phase::WATER));
}

/// The single-phase path as it was: the gate case at 2 cm, k-epsilon, to 0.05 s on the CPU
/// path, hashed (FNV-1a over the bits of every particle's position, velocity, density and
/// pressure). The constant is the hash of the solver before two phases existed (6b84a5e): its
/// `remous run` of this case and time writes the same bytes as this build's.
#[test]
fn the_single_phase_state_is_unchanged() {
    let case = common::load(
        "janosi_d38",
        Overrides { dr_m: Some(0.02), closure: Some(remous::case::ClosureKind::KEpsilon), ..Default::default() },
    );
    let mut s = CpuSolver::new(&case);
    s.run_to(0.05);
    let (ps, _) = s.snapshot();
    let mut h: u64 = 0xcbf29ce484222325;
    let mut eat = |x: f32| {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x100000001b3);
        }
    };
    for i in 0..ps.len() {
        [ps.pos[i][0], ps.pos[i][1], ps.vel[i][0], ps.vel[i][1], ps.rho[i], ps.p[i]].into_iter().for_each(&mut eat);
    }
    println!("{} steps, state hash {h:#018x}", s.step);
    assert_eq!(h, SINGLE_PHASE_HASH);
}

const SINGLE_PHASE_HASH: u64 = 0xe465a6a784aba57a;

/// Under a lid the air that reaches the lid is the sky: the two layers enclose no air, and a
/// pocket of air under water is enclosed as on one phase.
#[test]
fn the_air_under_a_lid_is_open_sky() {
    let case = common::load("two_layers", Overrides { dr_m: Some(0.02), ..Default::default() });
    let s = CpuSolver::new(&case);
    assert_eq!(remous::analysis::enclosed_air(&s.prm, &s.ps, -1.0), 0.0);
    // a pocket: the water particles of a 10 cm square in the middle of the water turned to air
    let mut ps = s.ps.clone();
    let pocket = |p: [f32; 2]| (p[0] - 0.2).abs() < 0.05 && (p[1] - 0.1).abs() < 0.05;
    for i in 0..ps.len() {
        if ps.is_water(i) && pocket(ps.pos[i]) {
            ps.phase[i] = remous::phase::AIR;
        }
    }
    let area = remous::analysis::enclosed_air(&s.prm, &ps, -1.0);
    assert!(area > 0.0 && area < 0.1 * 0.1, "enclosed {area} m^2");
}
