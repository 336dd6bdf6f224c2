//! Every closure on the gate case (CPU path), coarse: janosi_d38 at dr = 8 mm to t = 0.6 s with
//! k, eps > 0 and finite, no particle lost, and a bore that keeps moving. The 4 mm check (front
//! speed 1.0 to 1.4 m/s on both paths) is `remous validate --suite closures`; see
//! docs/validation.md.

mod common;
use remous::case::{ClosureKind, Overrides};
use remous::cpu::CpuSolver;
use remous::geometry::{FLUID, OUT};

/// The round-off spread of the toe speeds (m/s), rounded up.
const ROUNDOFF_M_S: f64 = 0.15;

#[test]
fn every_closure_runs_the_gate_case() {
    for kind in ClosureKind::ALL {
        let ov = Overrides { dr_m: Some(0.008), closure: Some(kind), ..Default::default() };
        let case = common::load("janosi_d38", ov);
        let mut s = CpuSolver::new(&case);
        let mut fronts = vec![];
        for t in [0.3, 0.6] {
            s.run_to(t);
            assert!(s.find_nan().is_none(), "{}: non-finite field at t = {t}", kind.name());
            let (_, front) = remous::surface_and_front(&case, &s.prm, &s.grid, &s.ps);
            fronts.push(front.expect("a front"));
        }
        let fluid: Vec<usize> = (0..s.ps.len()).filter(|&i| s.ps.kind[i] == FLUID).collect();
        if kind.has_k() {
            for &i in &fluid {
                let (k, eps) = (s.nu_k[i][2], s.nu_k[i][3]);
                assert!(k > 0.0 && eps > 0.0 && k.is_finite() && eps.is_finite(), "{}: k {k} eps {eps}", kind.name());
            }
        }
        let nu_max = fluid.iter().map(|&i| s.nu_k[i][0]).fold(0f32, f32::max);
        let speed = (fronts[1] - fronts[0]) / 0.3;
        println!("{}: fronts {fronts:?}, mean speed {speed:.3} m/s, max nu_T {nu_max:.3e}", kind.name());
        // no particle through a wall or the bed. Since the wall law became every closure's
        // default, constant viscosity and mixing length at this 8 mm spacing each lose one spray
        // particle of 2369: carried up the moving gate from the reservoir's top corner and thrown
        // back over the back wall's top (measured: at t = 0.419 s, x = -0.05 m, y = 0.355 m). One
        // such particle, above the tank's walls (0.3 m), is allowed here; it was none before.
        let out: Vec<[f32; 2]> = (0..s.ps.len()).filter(|&i| s.ps.kind[i] == OUT).map(|i| s.ps.pos[i]).collect();
        assert!(s.escaped <= 1, "{}: {} particles escaped", kind.name(), s.escaped);
        assert!(out.iter().all(|p| p[1] > 0.3), "{}: a particle left below the walls' top: {out:?}", kind.name());
        // the speed measured for each closure (`cargo test --release --test closure_runs --
        // --nocapture`, solver of f51a849, CPU path; rng-k-epsilon's with the solver of dfea24e), within the round-off spread of the toe speeds (the
        // most a change that only reorders sums moved them: -0.14 to +0.09 m/s,
        // docs/validation.md), rounded up
        let measured = match kind {
            ClosureKind::Laminar => 1.360,
            ClosureKind::Constant => 1.220,
            ClosureKind::MixingLength => 1.307,
            ClosureKind::OneEquation => 1.317,
            ClosureKind::KEpsilon => 1.235,
            ClosureKind::Nonlinear => 1.174,
            ClosureKind::Sps => 1.321,
            ClosureKind::RngKEpsilon => 1.263,
        };
        assert!(
            (speed - measured).abs() <= ROUNDOFF_M_S,
            "{}: the bore's speed {speed} m/s, measured {measured} within {ROUNDOFF_M_S}",
            kind.name()
        );
        if kind != ClosureKind::Laminar {
            assert!(nu_max > 0.0, "{}: no eddy viscosity", kind.name());
        }
    }
}

/// The pass clock of `remous bench` on the CPU path: it names every pass of a step once per
/// call (forces twice in the predictor-corrector step), the closure passes only with a closure,
/// and timing a step does not change it.
#[test]
fn pass_clock_names_the_passes_and_leaves_the_step_alone() {
    for kind in [ClosureKind::Laminar, ClosureKind::KEpsilon, ClosureKind::Nonlinear] {
        let ov = Overrides { dr_m: Some(0.01), closure: Some(kind), ..Default::default() };
        let case = common::load("janosi_d38", ov);
        let (mut timed, mut plain) = (CpuSolver::new(&case), CpuSolver::new(&case));
        for _ in 0..3 {
            timed.clock = Some(vec![]);
            timed.advance(f64::MAX);
            plain.advance(f64::MAX);
        }
        let clock = timed.clock.take().unwrap();
        let count = |name: &str| clock.iter().filter(|p| p.0 == name).count();
        assert!(clock.iter().all(|p| p.1.is_finite() && p.1 >= 0.0), "{clock:?}");
        assert_eq!(count("forces"), 2, "{}: {clock:?}", kind.name());
        for name in ["dt_reduce", "integrate_predictor", "integrate_corrector", "gate_motion", "bin"] {
            assert!(count(name) >= 1, "{}: no {name} in {clock:?}", kind.name());
        }
        let closure_passes = ["velocity_gradient", "closure", "wall_turbulence", "turbulence_update"];
        for name in closure_passes {
            // k-epsilon sums its gradient in the forces loop: no velocity_gradient pass
            let want = kind != ClosureKind::Laminar && !(name == "velocity_gradient" && kind.production_in_forces());
            assert_eq!(count(name), usize::from(want), "{}: {name}", kind.name());
        }
        assert!(plain.clock.is_none());
        assert_eq!(timed.ps.pos, plain.ps.pos, "{}: timing changed the step", kind.name());
        assert_eq!(timed.nu_k, plain.nu_k, "{}: timing changed the closure state", kind.name());
    }
}
