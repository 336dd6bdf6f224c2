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
    // measured 0.268 % and 0.325 % (`cargo test --release --test analytic -- --nocapture`,
    // solver of f51a849). The pressure error is the discretisation's: a quarter above it. The
    // largest speed is the settling's noise, which a change that only reorders sums moved from
    // 0.33 % to 0.51 % (docs/validation.md, the round-off table): twice the measured value.
    assert!(rel <= 1.25 * 0.00268, "pressure error {rel}, measured 0.00268");
    assert!(umax_rel <= 2.0 * 0.00325, "max speed {umax_rel}, measured 0.00325");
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
    // measured 0.609, 1.165 and 1.384 % at 0.1, 0.3 and 1 s
    within_measured("Poiseuille", &errs, &[(0.1, 0.00609), (0.3, 0.01165), (1.0, 0.01384)]);
}

/// Each time's L2 error within a quarter above its measured value (CPU path, `cargo test
/// --release --test analytic -- --nocapture`, solver of f51a849). The margin: these errors are
/// the discretisation's, which a change that only reorders sums leaves at the digits quoted
/// (docs/validation.md, the round-off table); a quarter lets the last digit move.
fn within_measured(name: &str, errs: &[(f64, f64)], measured: &[(f64, f64)]) {
    assert_eq!(errs.len(), measured.len(), "{name}: the output times");
    for (&(t, e), &(tm, m)) in errs.iter().zip(measured) {
        assert!((t - tm).abs() < 1e-9, "{name}: output at {t}, measured at {tm}");
        assert!(e <= 1.25 * m, "{name} at t = {t}: L2 error {e}, measured {m} (limit {})", 1.25 * m);
    }
}

#[test]
fn couette_start_up_matches_the_series_solution() {
    let errs = profile_errors("couette", &|y, t| couette(y, t, 1.25e-5, 1e-3, 1e-6));
    // measured 0.503, 0.170 and 0.0102 % at 0.1, 0.3 and 1 s
    within_measured("Couette", &errs, &[(0.1, 0.00503), (0.3, 0.00170), (1.0, 0.000102)]);
}
