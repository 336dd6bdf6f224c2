//! Analytic checks of the laminar CPU path (docs/physics.md section 6) on the shipped cases.

mod common;
use remous::case::Overrides;
use remous::cpu::CpuSolver;
use remous::validate::analytic::{couette, hydrostatic_errors, poiseuille, profile_error};

/// Hydrostatic tank, H = 0.4 m, 40 particles deep, settled for 2 s.
#[test]
fn hydrostatic_tank_settles_to_rho_g_h() {
    let case = common::load("hydrostatic", Overrides::default());
    let mut s = CpuSolver::new(&case);
    s.run_to(case.case.t_end_s);
    let (rho0, g, h_sph) = (case.fluid.rho0_kg_m3, 9.81, case.h());
    let depth = case.fluid_block[0].max_m[1];
    let (rel, umax_rel) = hydrostatic_errors(&s.ps, rho0, g, depth, h_sph);
    println!("hydrostatic: mean |p - rho0 g (H - y)| / (rho0 g H) = {rel:.5}, max|u|/sqrt(gH) = {umax_rel:.5}");
    assert!(rel < 0.02, "pressure error {rel}");
    assert!(umax_rel < 0.01, "max speed {umax_rel}");
    assert_eq!(s.escaped, 0);
}

/// Relative L2 error of u_x over fluid particles against `exact(y, t)` at each output time.
fn profile_errors(name: &str, exact: &dyn Fn(f64, f64) -> f64) -> Vec<(f64, f64)> {
    let case = common::load(name, Overrides::default());
    let mut s = CpuSolver::new(&case);
    let mut out = vec![];
    for &t in &case.output.times_s {
        s.run_to(t);
        out.push((t, profile_error(&s.ps, &|y| exact(y, t))));
        // the flow stays between the plates and along x
        assert_eq!(s.escaped, 0);
    }
    println!("{name}: relative L2 error of u(y) at (t, err): {out:?}");
    out
}

#[test]
fn poiseuille_start_up_matches_the_series_solution() {
    let errs = profile_errors("poiseuille", &|y, t| poiseuille(y, t, 1e-4, 1e-3, 1e-6));
    assert!(errs.len() >= 3 && errs.last().unwrap().0 >= 1.0, "three times up to steady state");
    for (t, e) in errs {
        assert!(e < 0.03, "Poiseuille at t = {t}: L2 error {e}");
    }
}

#[test]
fn couette_start_up_matches_the_series_solution() {
    let errs = profile_errors("couette", &|y, t| couette(y, t, 1.25e-5, 1e-3, 1e-6));
    assert!(errs.len() >= 3 && errs.last().unwrap().0 >= 1.0);
    for (t, e) in errs {
        assert!(e < 0.03, "Couette at t = {t}: L2 error {e}");
    }
}
