//! The closures' own behaviour (docs/physics.md section 4), from their formulas: equilibria,
//! decay, and the non-linear model's simple-shear constants.

mod common;
use remous::case::ClosureKind;
use remous::closure::nonlinear::{coefficients, production_ratio, Constants};
use remous::closure::one_equation::{equilibrium_k, one_equation};
use remous::closure::{invariants, update_k, Production};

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
    let (worst, hist) = remous::validate::analytic::k_epsilon_decay(1e-2, 1e-2, C_MU, c1, c2);
    assert!(hist.last().unwrap().1 <= 1e-4 * 1.01, "two decades of k");
    println!("k-epsilon decay over two decades: worst relative error {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
}

/// Equilibrium simple shear (P = eps, Omega = S): tau^2 S^2 = 11.47, C_mu = 0.0872,
/// C_SO = 0.0215, normal stresses 0.914 k and 0.420 k, -<u'v'>/k = 0.295. Source: the
/// closed forms of Wallin & Johansson (2000, J. Fluid Mech. 403:89-132) with A2 = 0 in 2D and
/// their constants B0 = 0.8, B1 = 4/9, B3 = 8/15 (src/closure/nonlinear.rs), worked by hand:
/// D = B0 + 1 = 1.8, C_mu = ((B3/2) D - B1^2) / D^2 = 0.08718, tau^2 S^2 = 1/C_mu = 11.47,
/// C_SO = B1 C_mu / D = 0.02153, uu/k = 2/3 + C_SO tau^2 S^2 = 0.9136, vv/k = 0.4197,
/// -uv/k = C_mu tau S = 0.2953; the test finds them through the solver's cubic instead.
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

/// Mixing length on a linear shear field u = (gamma y, 0) in a periodic channel: at interior
/// particles (beyond one kernel support from the plates) nu_T = L_m^2 S with S the SPH
/// gradient's shear, which is gamma times the lattice's first moment |M_yy| (0.99674 for the
/// quartic at h = 1.3 dr, see tests/kernels.rs): checked to 1e-5 against that product.
#[test]
fn mixing_length_on_a_linear_shear_field() {
    use remous::case::{Case, Overrides};
    use remous::cpu::CpuSolver;
    use remous::geometry::FLUID;
    let src = shear_case("type = \"mixing-length\"\nl_m_m = 0.02");
    let case = Case::parse(&src, "shear.toml", &Overrides::default()).unwrap();
    let gamma = 2.0f32;
    let mut s = CpuSolver::new(&case);
    for i in 0..s.ps.len() {
        s.ps.vel[i] = [gamma * s.ps.pos[i][1], 0.0];
    }
    s.prepare(0.0);
    let m_yy = lattice_m_yy(&case);
    gradient(&mut s, false);
    remous::cpu::closure::closure(
        &s.cp,
        remous::cpu::closure::Inputs { grad: &s.grad, kind: &s.ps.kind, wall_y: None },
        &mut s.nu_k,
        &mut s.production,
    );
    let l = 0.02f32;
    let r = s.prm.radius;
    let mut n = 0;
    for i in 0..s.ps.len() {
        let y = s.ps.pos[i][1];
        if s.ps.kind[i] != FLUID || y < r || y > 0.4 - r {
            continue;
        }
        let want = l * l * gamma * m_yy;
        let got = s.nu_k[i][0];
        assert!((got - want).abs() <= 1e-5 * want, "particle {i} at y = {y}: nu_T = {got}, want {want}");
        n += 1;
    }
    println!("mixing length: |M_yy| = {m_yy}, {n} interior particles with nu_T = L^2 gamma |M_yy|");
    assert!(n > 500);
}

/// The smooth wall function on a log-law profile u = u* (ln(y u*/nu)/kappa + 5.2) over a flat
/// bed (periodic channel): first-layer particles (y = dr/2, y+ = 25) get k = u*^2/sqrt(C_mu)
/// and eps = u*^3/(kappa y) at the step's end; the others take the transport update.
#[test]
fn smooth_wall_function_recovers_the_friction_velocity() {
    use remous::case::{Case, Overrides};
    use remous::cpu::CpuSolver;
    use remous::geometry::FLUID;
    let src = r#"
[case]
version = 1
name = "loglaw"
t_end_s = 1.0
[domain]
min_m = [0.0, -0.005]
max_m = [0.02, 0.025]
periodic_x = true
[fluid]
c0_m_s = 10.0
nu0_m2_s = 1.0e-6
gravity_m_s2 = [0.0, 0.0]
[numerics]
dr_m = 0.001
[closure]
type = "k-epsilon"
[[fluid_block]]
min_m = [0.0, 0.0]
max_m = [0.02, 0.02]
hydrostatic = false
[[wall]]
type = "box"
min_m = [0.0, 0.0]
max_m = [0.02, 0.02]
faces = ["bottom"]
"#;
    let case = Case::parse(src, "loglaw.toml", &Overrides::default()).unwrap();
    let (u_star, nu, kappa) = (0.05f32, 1e-6f32, 0.41f32);
    let mut s = CpuSolver::new(&case);
    for i in 0..s.ps.len() {
        if s.ps.kind[i] == FLUID {
            let y = s.ps.pos[i][1];
            s.ps.vel[i] = [u_star * ((y * u_star / nu).ln() / kappa + 5.2), 0.0];
        }
    }
    s.prepare(0.0);
    // the wall function is taken in the step's first forces loop and set by turbulence_update
    s.rates(false, true);
    s.closure_update(1e-7);
    let (k_w, first_layer) = (s.dturb.clone(), s.first_layer.clone());
    let (mut first, mut others) = (0, 0);
    for i in 0..s.ps.len() {
        if s.ps.kind[i] != FLUID {
            continue;
        }
        let y = s.ps.pos[i][1];
        if y < 0.001 {
            let k = u_star * u_star / 0.09f32.sqrt();
            let eps = u_star.powi(3) / (kappa * y);
            assert!((s.nu_k[i][2] - k).abs() <= 1e-4 * k, "k = {} want {k}", s.nu_k[i][2]);
            assert!((s.nu_k[i][3] - eps).abs() <= 1e-4 * eps, "eps = {} want {eps}", s.nu_k[i][3]);
            assert!(first_layer[i] && k_w[i] == [s.nu_k[i][2], s.nu_k[i][3]]);
            first += 1;
        } else {
            assert!(!first_layer[i], "a particle beyond the first layer took the wall function");
            others += 1;
        }
    }
    println!("wall function: {first} first-layer particles at y+ = {}, {others} untouched", 0.0005 * u_star / nu);
    assert_eq!(first, 20);
    // the viscous sublayer: at y+ < 11.06, u* = sqrt(nu u_t / y)
    let (u_t, y) = (0.01f32, 0.0005f32);
    let u = remous::cpu::wall_function::friction_velocity_smooth(u_t, y, nu);
    assert!((u - (nu * u_t / y).sqrt()).abs() < 1e-9 && y * u / nu < 11.06);
}

/// The velocity-gradient pass on a solver's state; with `wall_law`, walls with the wall law's
/// slip velocity.
fn gradient(s: &mut remous::cpu::CpuSolver, wall_law: bool) {
    use remous::cpu::velocity_gradient::velocity_gradient;
    let ps = &s.ps;
    let wall = wall_law.then_some(ps.vel.as_slice());
    velocity_gradient(&s.prm, &s.grid, ps, &s.uw, wall, &mut s.grad);
}

/// The mixing length is a physical length, by default the paper's 1 mm, which `--dr` does not
/// rescale; `l_m = "dr"` keeps the spacing; run.json records it with every constant in force.
#[test]
fn the_mixing_length_does_not_change_with_dr() {
    use remous::case::Overrides;
    use remous::cpu::closure::ClosureParams;
    for kind in [ClosureKind::MixingLength, ClosureKind::OneEquation] {
        for dr in [0.008, 0.004, 0.002] {
            let ov = Overrides { dr_m: Some(dr), closure: Some(kind), ..Default::default() };
            let case = common::load("janosi_d38", ov.clone());
            assert_eq!(ClosureParams::new(&case).l_m, 0.001, "{kind:?} at dr = {dr}");
            assert_eq!(case.closure.in_force(&case)["l_m_m"], 0.001);
            let src = std::fs::read_to_string(common::case_path("janosi_d38"))
                .unwrap()
                .replace("[closure]\n", "[closure]\nl_m = \"dr\"\n");
            let by_dr = remous::case::Case::parse(&src, "dr.toml", &ov).unwrap();
            assert_eq!(ClosureParams::new(&by_dr).l_m, dr as f32, "{kind:?} with l_m = \"dr\"");
            assert_eq!(by_dr.closure.in_force(&by_dr)["l_m_rule"], "dr");
        }
    }
    // both ways at once is refused
    let src = std::fs::read_to_string(common::case_path("janosi_d38"))
        .unwrap()
        .replace("[closure]\n", "[closure]\nl_m = \"dr\"\nl_m_m = 0.002\n");
    let e = remous::case::Case::parse(&src, "both.toml", &Default::default()).unwrap_err().to_string();
    assert!(e.contains("closure.l_m") && e.contains("not both"), "{e}");
}

/// The non-linear model's initial eps and its wall function use its own C_mu: 1/3 at rest
/// (so that its initial nu_T is 10 nu0, as for k-epsilon), 0.0872 in equilibrium shear.
#[test]
fn the_nonlinear_model_uses_its_own_c_mu() {
    use remous::case::Overrides;
    use remous::closure::nonlinear::{c_mu_at_rest, c_mu_equilibrium};
    let c = Constants::default();
    assert!((c_mu_at_rest(0.8, 8.0 / 15.0) - 1.0 / 3.0).abs() < 1e-12);
    let eq = c_mu_equilibrium(0.8, 4.0 / 9.0, 8.0 / 15.0);
    // the model itself in equilibrium simple shear: tau^2 S^2 = 1 / C_mu, Omega = S
    let x = (1.0 / eq) as f32;
    let (c_mu, _, pp) = coefficients(c, 1.0, x.sqrt(), x.sqrt());
    assert!((c_mu as f64 - eq).abs() < 1e-5 && (pp - 1.0).abs() < 1e-4, "{c_mu} {pp} against {eq}");
    assert!((eq - 0.0872).abs() < 1e-4, "{eq}");
    let case = common::load("janosi_d38", Overrides { closure: Some(ClosureKind::Nonlinear), ..Default::default() });
    let (k0, eps0) =
        (case.closure.k0(case.fluid.c0_m_s), case.closure.eps0(case.fluid.c0_m_s, case.fluid.nu0_m2_s, 0.001));
    let nu_t0 = c_mu_at_rest(0.8, 8.0 / 15.0) * k0 * k0 / eps0;
    assert!((nu_t0 / case.fluid.nu0_m2_s - 10.0).abs() < 1e-9, "initial nu_T = {nu_t0}");
    let cp = remous::cpu::closure::ClosureParams::new(&case);
    assert_eq!(cp.c_mu_wall, eq as f32);
    let ke = common::load("janosi_d38", Overrides { closure: Some(ClosureKind::KEpsilon), ..Default::default() });
    assert_eq!(remous::cpu::closure::ClosureParams::new(&ke).c_mu_wall, 0.09);
}

/// sps (Dalrymple & Rogers 2006): Smagorinsky's nu_T = (C_s dr)^2 S and the isotropic SPS
/// stress as k = C_I dr^2 S^2, from the shear rate; on a linear shear field in the solver,
/// with the gradient the lattice gives (gamma |M_yy|, as the mixing length's test above).
#[test]
fn sps_is_smagorinsky_with_the_isotropic_stress_as_k() {
    use remous::case::{Case, Overrides};
    use remous::cpu::CpuSolver;
    use remous::geometry::FLUID;
    let g = 3.0f32;
    let o = remous::closure::sps::sps(invariants([0.0, g, 0.0, 0.0]), 0.12 * 0.01, 0.0066 * 1e-4);
    assert!((o.nu_iso - 1.44e-6 * g).abs() < 1e-12 && (o.k - 0.66e-6 * g * g).abs() < 1e-12);
    assert!((o.production - o.nu_iso * g * g).abs() < 1e-12 && o.nu_anti == 0.0);
    let src = shear_case("type = \"sps\"");
    let case = Case::parse(&src, "shear.toml", &Overrides::default()).unwrap();
    assert_eq!((case.closure.c_s, case.closure.c_i), (0.12, 0.0066));
    let gamma = 2.0f32;
    let mut s = CpuSolver::new(&case);
    for i in 0..s.ps.len() {
        s.ps.vel[i] = [gamma * s.ps.pos[i][1], 0.0];
    }
    s.prepare(0.0);
    gradient(&mut s, false);
    remous::cpu::closure::closure(
        &s.cp,
        remous::cpu::closure::Inputs { grad: &s.grad, kind: &s.ps.kind, wall_y: None },
        &mut s.nu_k,
        &mut s.production,
    );
    let (dr, r) = (0.01f32, s.prm.radius);
    let m_yy = lattice_m_yy(&case);
    let mut n = 0;
    for i in 0..s.ps.len() {
        let y = s.ps.pos[i][1];
        if s.ps.kind[i] != FLUID || y < r || y > 0.4 - r {
            continue;
        }
        // the shear rate the lattice gives, from the reference kernel (not the solver's gradient)
        let shear = gamma * m_yy;
        let (nu, k) = ((0.12 * dr) * (0.12 * dr) * shear, 0.0066 * dr * dr * shear * shear);
        assert!(
            (s.nu_k[i][0] - nu).abs() <= 1e-5 * nu && (s.nu_k[i][2] - k).abs() <= 2e-5 * k,
            "particle {i}: nu_T {} k {} against {nu} {k}",
            s.nu_k[i][0],
            s.nu_k[i][2]
        );
        n += 1;
    }
    assert!(n > 500);
    // and its constants in run.json's record of them
    let m = case.closure.in_force(&case);
    assert_eq!(
        (m["c_s"].as_f64(), m["c_i"].as_f64(), m["filter_width_m"].as_f64()),
        (Some(0.12), Some(0.0066), Some(0.01))
    );
}

/// |M_yy| = |sum_b V_b (y_a - y_b) d/dy w_ab| at a site of the case's full lattice, from the
/// kernel written again from its definition (tests/common `reference_kernel`, in f64): the
/// factor by which the SPH gradient of a linear shear field reads the shear rate. 0.99674 for
/// the quartic at h = 1.3 dr (the shear case's kernel), checked here.
fn lattice_m_yy(case: &remous::case::Case) -> f32 {
    let h = case.numerics.h_over_dr;
    let (_, _, m) = common::reference_lattice_sums(case.numerics.kernel, h, [0.0, 0.0]);
    if case.numerics.kernel == remous::kernel::KernelKind::Quartic && (h - 1.3).abs() < 1e-12 {
        assert!((m[1][1].abs() - 0.99674).abs() < 5e-6, "|M_yy| = {}", m[1][1].abs());
    }
    m[1][1].abs() as f32
}

/// A periodic tank of fluid between a bottom and a top wall, dr = 1 cm, no gravity, with the
/// given `[closure]` lines: the linear shear field of the closures' solver tests.
fn shear_case(closure: &str) -> String {
    format!(
        r#"
[case]
version = 1
name = "shear"
t_end_s = 1.0
[domain]
min_m = [0.0, -0.05]
max_m = [0.4, 0.45]
periodic_x = true
[fluid]
c0_m_s = 10.0
gravity_m_s2 = [0.0, 0.0]
[numerics]
dr_m = 0.01
[closure]
{closure}
[[fluid_block]]
min_m = [0.0, 0.0]
max_m = [0.4, 0.4]
hydrostatic = false
[[wall]]
type = "box"
min_m = [0.0, 0.0]
max_m = [0.4, 0.4]
faces = ["bottom", "top"]
"#
    )
}

/// The eddy viscosity damped towards walls (`closure.wall = "damped"`): van Driest's factor and
/// the length clipped to kappa y, with their values at y+ = A+ and their limit far from walls.
#[test]
fn wall_damping_has_its_closed_form_and_vanishes_far_from_walls() {
    use remous::case::ClosureKind;
    use remous::closure::wall_damping;
    let (nu0, u_star, l) = (1e-6f32, 0.05f32, 0.001f32);
    // y+ = y u*/nu0 = 26: D = 1 - 1/e
    let y = 26.0 * nu0 / u_star;
    let d = 1.0 - (-1.0f32).exp();
    let r = (0.41 * y).min(l) / l * d;
    for (kind, want) in [
        (ClosureKind::Constant, d * d),
        (ClosureKind::KEpsilon, d * d),
        (ClosureKind::Nonlinear, d * d),
        (ClosureKind::MixingLength, r * r),
        (ClosureKind::Sps, r * r),
        (ClosureKind::OneEquation, r),
        (ClosureKind::Laminar, 1.0),
    ] {
        let f = wall_damping(kind.entry().damping, l, y, u_star, nu0);
        assert!((f - want).abs() <= 1e-6 * want, "{kind:?} at y+ = 26: {f} against {want}");
        // no wall in the support, and far from the wall: undamped
        assert_eq!(wall_damping(kind.entry().damping, l, -1.0, u_star, nu0), 1.0, "{kind:?} with no wall");
        let far = wall_damping(kind.entry().damping, l, 0.05, u_star, nu0);
        assert!((far - 1.0).abs() < 1e-6, "{kind:?} 5 cm from the wall: {far}");
        // it grows with the distance
        let mut last = 0.0;
        for i in 1..200 {
            let f = wall_damping(kind.entry().damping, l, i as f32 * 1e-5, u_star, nu0);
            assert!(f >= last && f <= 1.0, "{kind:?}: {f} after {last} at y = {} m", i as f32 * 1e-5);
            last = f;
        }
    }
    // the clipped length alone where van Driest's factor is 1: (kappa y / L)^2 below L/kappa
    let f = wall_damping(ClosureKind::MixingLength.entry().damping, l, 0.0005, 10.0, nu0);
    assert!((f - (0.41f32 * 0.0005 / l).powi(2)).abs() < 1e-6, "{f}");
}

/// RNG k-epsilon (Yakhot, Orszag, Thangam, Gatski & Speziale 1992): C_eps1* = C_eps1 at eta = 0
/// and eta = eta0, below it between and above it beyond; on P = nu_T S^2 the eps source it
/// gives is their C_eps1 eps P/k - R, R = C_mu eta^3 (1 - eta/eta0)/(1 + beta eta^3) eps^2/k;
/// finite for any eta f32 can hold.
#[test]
fn rng_c_eps1_is_yakhot_et_al_s_r_term_on_the_production() {
    use remous::closure::rng_k_epsilon::{c_eps1, BETA, ETA0};
    assert_eq!((ETA0, BETA), (4.38, 0.012));
    assert_eq!(c_eps1(1.42, 0.0, 1.0, 1.0), 1.42);
    let (k, eps, c_mu) = (0.01f64, 0.002f64, 0.0845f64);
    for eta in [0.25f64, 1.0, 2.0, 3.0, 4.38, 6.0, 10.0, 100.0] {
        let s = eta * eps / k;
        let want = 1.42 - eta * (1.0 - eta / 4.38) / (1.0 + 0.012 * eta.powi(3));
        let got = c_eps1(1.42, s as f32, k as f32, eps as f32) as f64;
        assert!((got - want).abs() < 2e-6, "eta {eta}: {got} against {want}");
        assert_eq!(got < 1.42 - 1e-6, eta < 4.38 - 1e-6, "eta {eta}: {got}");
        let p = c_mu * k * k / eps * s * s;
        let r = c_mu * eta.powi(3) * (1.0 - eta / 4.38) / (1.0 + 0.012 * eta.powi(3)) * eps * eps / k;
        let source = 1.42 * eps * p / k;
        assert!(((source - r) - want * eps * p / k).abs() <= 1e-12 * source, "eta {eta}");
    }
    // the deepest dip, 0.43 near eta = 2, stays positive; a huge eta stays finite
    assert!((0.0..1.42).contains(&c_eps1(1.42, 2.0, 1.0, 1.0)));
    assert!(c_eps1(1.42, 1e30, 1.0, 1e-10).is_finite());
}

/// RNG k-epsilon takes its own constants unless the case file gives them, shares k-epsilon's
/// eddy viscosity and production, and alone among the closures varies C_eps1.
#[test]
fn rng_k_epsilon_takes_its_own_constants_and_k_epsilon_s_viscosity() {
    use remous::case::{Case, Overrides};
    use remous::cpu::closure::ClosureParams;
    let ov = Overrides { closure: Some(ClosureKind::RngKEpsilon), ..Default::default() };
    let rng = common::load("janosi_d38", ov.clone());
    let c = &rng.closure;
    assert_eq!((c.c_mu, c.sigma_k, c.sigma_eps, c.c_eps1, c.c_eps2), (0.0845, 0.7194, 0.7194, 1.42, 1.68));
    let ke = common::load("janosi_d38", Overrides { closure: Some(ClosureKind::KEpsilon), ..Default::default() });
    let c = &ke.closure;
    assert_eq!((c.c_mu, c.sigma_k, c.sigma_eps, c.c_eps1, c.c_eps2), (0.09, 1.0, 1.3, 1.44, 1.92));
    // a given constant holds, the others are the closure's own
    let src = std::fs::read_to_string(common::root().join("cases/janosi_d38.toml"))
        .unwrap()
        .replace("[closure]\n", "[closure]\nc_mu = 0.09\n");
    let given = Case::parse(&src, "janosi_d38.toml", &ov).unwrap();
    assert_eq!((given.closure.c_mu, given.closure.c_eps2), (0.09, 1.68));
    assert!(given.warnings.is_empty(), "{:?}", given.warnings);
    // the same nu_T and P as k-epsilon's with the same constants; C_eps1* only in its own
    let (mut a, mut b) = (ClosureParams::new(&rng), ClosureParams::new(&ke));
    (a.c_mu, b.c_mu) = (0.09, 0.09);
    let g = [0.3, 2.0, -0.5, -0.3];
    assert_eq!(a.eval(g, 0.01, 0.002), b.eval(g, 0.01, 0.002));
    assert_eq!(b.c_eps1_at(g, 0.01, 0.002), 1.44);
    let s = invariants(g).s;
    assert_eq!(a.c_eps1_at(g, 0.01, 0.002), remous::closure::rng_k_epsilon::c_eps1(1.42, s, 0.01, 0.002));
    for e in remous::closure::REGISTRY {
        assert_eq!(e.eps_source.is_some(), e.kind == ClosureKind::RngKEpsilon, "{}", e.name);
    }
}
