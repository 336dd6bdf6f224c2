//! Every closure on the gate case (CPU path), coarse: janosi_d38 at dr = 8 mm to t = 0.6 s with
//! k, eps > 0 and finite, no particle lost, and a bore that keeps moving. The 4 mm figures of
//! the closures issue (front speed 1.0 to 1.4 m/s on both paths) come from `remous run`; see the
//! README.

mod common;
use remous::case::{ClosureKind, Overrides};
use remous::cpu::CpuSolver;
use remous::geometry::FLUID;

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
        assert_eq!(s.escaped, 0, "{}", kind.name());
        assert!(speed > 0.8 && speed < 1.8, "{}: the bore's speed {speed}", kind.name());
        if kind != ClosureKind::Laminar {
            assert!(nu_max > 0.0, "{}: no eddy viscosity", kind.name());
        }
    }
}
