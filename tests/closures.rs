//! The closures' own behaviour (PHYSICS.md section 4), from their formulas: equilibria,
//! decay, and the non-linear model's simple-shear constants.

use remous::closure::nonlinear::{coefficients, production_ratio, Constants};
use remous::closure::one_equation::{equilibrium_k, one_equation};
use remous::closure::{invariants, k_epsilon::k_epsilon, update_eps, update_k, Production};

const C_MU: f32 = 0.09;

#[test]
fn invariants_of_simple_shear() {
    let g = 3.0;
    let inv = invariants([0.0, g, 0.0, 0.0]);
    assert!((inv.s - g).abs() < 1e-6 && (inv.omega - g).abs() < 1e-6);
    assert!((inv.omega12 - 0.5 * g).abs() < 1e-6);
    // pure strain: no rotation
    let inv = invariants([g, 0.0, 0.0, -g]);
    assert!((inv.s - 2.0 * g).abs() < 1e-5 && inv.omega == 0.0);
}

/// One-equation model in uniform shear, no diffusion: k relaxes to L^2 S^2 / sqrt(C_mu), where
/// P = eps, for both production forms.
#[test]
fn one_equation_relaxes_to_its_shear_equilibrium() {
    let (s, l) = (10.0f32, 0.01f32);
    let want = equilibrium_k(s, l, C_MU);
    for form in [Production::Plain, Production::Limited] {
        for k0 in [1e-6f32, 10.0 * want] {
            let mut k = k0;
            let dt = 1e-3;
            for _ in 0..20_000 {
                let o = one_equation(invariants([0.0, s, 0.0, 0.0]), k, l, C_MU, form);
                k = update_k(k, o.eps, o.production, 0.0, dt);
            }
            let o = one_equation(invariants([0.0, s, 0.0, 0.0]), k, l, C_MU, form);
            println!("{form:?} from k0 = {k0:e}: k = {k:e}, closed form {want:e}, P/eps = {}", o.production / o.eps);
            assert!((k - want).abs() <= 1e-3 * want, "{form:?}: k = {k}, want {want}");
            assert!((o.production / o.eps - 1.0).abs() < 1e-3);
        }
    }
}

/// Decaying homogeneous turbulence: k = k0 (1 + t/T)^(-n), n = 1/(C_eps2 - 1), T = n k0/eps0,
/// within 1 % over two decades of k, through the positivity-preserving update.
#[test]
fn k_epsilon_decay_follows_the_power_law() {
    let (c1, c2) = (1.44f32, 1.92f32);
    let n = 1.0 / (c2 - 1.0) as f64;
    assert!((n - 1.087).abs() < 1e-3);
    let (k0, eps0) = (1e-2f32, 1e-2f32);
    let t_scale = n * (k0 / eps0) as f64;
    let (mut k, mut eps) = (k0, eps0);
    let dt = (t_scale / 2000.0) as f32;
    let mut t = 0f64;
    let mut worst = 0f64;
    while (k as f64) > 0.01 * k0 as f64 {
        let o = k_epsilon(invariants([0.0; 4]), k, eps, C_MU, Production::Limited);
        assert_eq!(o.production, 0.0);
        let k_new = update_k(k, eps, 0.0, 0.0, dt);
        eps = update_eps(k, eps, 0.0, 0.0, dt, c1, c2);
        k = k_new;
        t += dt as f64;
        let exact = k0 as f64 * (1.0 + t / t_scale).powf(-n);
        worst = worst.max((k as f64 - exact).abs() / exact);
    }
    println!("k-epsilon decay over two decades: worst relative error {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
}

/// Equilibrium simple shear (P = eps, Omega = S): tau^2 S^2 = 11.47, C_mu = 0.0872,
/// C_SO = 0.0215, normal stresses 0.914 k and 0.420 k, -<u'v'>/k = 0.295.
#[test]
fn nonlinear_model_in_equilibrium_simple_shear() {
    let c = Constants::default();
    // find x = tau^2 S^2 with P' = 1 at Omega = S
    let (mut lo, mut hi) = (1.0f32, 50.0f32);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if production_ratio(c, mid, mid) < 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let x = 0.5 * (lo + hi);
    let (c_mu, c_so, pp) = coefficients(c, 1.0, x.sqrt(), x.sqrt());
    let uu = 2.0 / 3.0 + c_so * x; // <u'u'>_11 / k
    let vv = 2.0 / 3.0 - c_so * x;
    let uv = c_mu * x.sqrt(); // -<u'v'>/k
    println!("x = {x:.4}, P' = {pp:.5}, C_mu = {c_mu:.5}, C_SO = {c_so:.5}, uu {uu:.4}, vv {vv:.4}, -uv {uv:.4}");
    assert!((x - 11.47).abs() < 1e-2, "tau^2 S^2 = {x}");
    for (got, want, name) in
        [(c_mu, 0.0872, "C_mu"), (c_so, 0.0215, "C_SO"), (uu, 0.914, "uu/k"), (vv, 0.420, "vv/k"), (uv, 0.295, "-uv/k")]
    {
        assert!((got - want).abs() <= 1e-3, "{name} = {got}, want {want}");
    }
}

#[test]
fn nonlinear_c_mu_tends_to_one_third_without_strain() {
    let c = Constants::default();
    for s in [1e-3f32, 1e-5, 0.0] {
        let (c_mu, _, pp) = coefficients(c, 1.0, s, s);
        assert!((c_mu - 1.0 / 3.0).abs() < 1e-4, "S = {s}: C_mu = {c_mu}");
        assert!(pp >= 0.0);
    }
}

/// The cubic's root equals a direct solve of P' = C_mu(P') tau^2 S^2.
#[test]
fn nonlinear_cubic_root_matches_a_direct_solve() {
    let c = Constants::default();
    for &(x, y) in &[(0.5f32, 0.1f32), (11.47, 11.47), (100.0, 10.0), (3.0, 40.0), (1e3, 1e3)] {
        let pp = production_ratio(c, x, y);
        // g(P) = P - C_mu(P) x is increasing from g(0) < 0: bisection in f64
        let cmu = |p: f64| {
            let d = c.b0 as f64 + p;
            0.5 * c.b3 as f64 * d / (d * d + (c.b1 as f64).powi(2) * y as f64)
        };
        let (mut lo, mut hi) = (0f64, 1e6f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid - cmu(mid) * (x as f64) < 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let direct = 0.5 * (lo + hi);
        assert!(((pp as f64) - direct).abs() <= 1e-5 * direct.max(1.0), "x {x} y {y}: cubic {pp}, direct {direct}");
    }
}
