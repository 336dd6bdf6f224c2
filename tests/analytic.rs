//! Analytic checks of the laminar CPU path (PHYSICS.md section 6) on the shipped cases.

mod common;
use remous::case::Overrides;
use remous::cpu::CpuSolver;
use remous::geometry::FLUID;
use std::f64::consts::PI;

/// Hydrostatic tank, H = 0.4 m, 40 particles deep, settled for 2 s.
#[test]
fn hydrostatic_tank_settles_to_rho_g_h() {
    let case = common::load("hydrostatic", Overrides::default());
    let mut s = CpuSolver::new(&case);
    s.run_to(case.case.t_end_s);
    let (rho0, g, h_sph) = (case.fluid.rho0_kg_m3, 9.81, case.h());
    let depth = case.fluid_block[0].max_m[1];
    let ps = &s.ps;
    let (mut err, mut n, mut umax) = (0f64, 0usize, 0f64);
    for i in 0..ps.len() {
        if ps.kind[i] != FLUID {
            continue;
        }
        let y = ps.pos[i][1] as f64;
        umax = umax.max((ps.vel[i][0] as f64).hypot(ps.vel[i][1] as f64));
        if y < depth - 2.0 * h_sph {
            err += (ps.p[i] as f64 - rho0 * g * (depth - y)).abs();
            n += 1;
        }
    }
    let rel = err / n as f64 / (rho0 * g * depth);
    let umax_rel = umax / (g * depth).sqrt();
    println!("hydrostatic: mean |p - rho0 g (H - y)| / (rho0 g H) = {rel:.5}, max|u|/sqrt(gH) = {umax_rel:.5}");
    assert!(rel < 0.02, "pressure error {rel}");
    assert!(umax_rel < 0.01, "max speed {umax_rel}");
    assert_eq!(s.escaped, 0);
}

fn poiseuille(y: f64, t: f64, f: f64, l: f64, nu: f64) -> f64 {
    let mut u = f * y * (l - y) / (2.0 * nu);
    for n in 0..100 {
        let m = (2 * n + 1) as f64;
        u -= 4.0 * f * l * l / (nu * PI.powi(3) * m.powi(3))
            * (m * PI * y / l).sin()
            * (-m * m * PI * PI * nu * t / (l * l)).exp();
    }
    u
}

fn couette(y: f64, t: f64, v0: f64, l: f64, nu: f64) -> f64 {
    let mut u = v0 * y / l;
    for n in 1..400 {
        let nf = n as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        u += 2.0 * v0 / (nf * PI) * sign * (nf * PI * y / l).sin() * (-nu * nf * nf * PI * PI * t / (l * l)).exp();
    }
    u
}

/// Relative L2 error of u_x over fluid particles against `exact(y, t)` at each output time.
fn profile_errors(name: &str, exact: &dyn Fn(f64, f64) -> f64) -> Vec<(f64, f64)> {
    let case = common::load(name, Overrides::default());
    let mut s = CpuSolver::new(&case);
    let mut out = vec![];
    for &t in &case.output.times_s {
        s.run_to(t);
        let (mut num, mut den) = (0f64, 0f64);
        for i in 0..s.ps.len() {
            if s.ps.kind[i] == FLUID {
                let ua = exact(s.ps.pos[i][1] as f64, t);
                num += (s.ps.vel[i][0] as f64 - ua).powi(2);
                den += ua * ua;
            }
        }
        out.push((t, (num / den).sqrt()));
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
