//! The CPU path's fused neighbour loop (forces with `Also`, the twin of the forces pipelines) gives
//! what the separate sums give: density_rate's d rho/dt and forces' accelerations and stress
//! ratios bit for bit, laminar and with a k-model and wall law; and the diffusion of k and eps
//! the all-pairs sum of its formula gives; with k-epsilon, the production of velocity_gradient's
//! gradient bit for bit.

mod common;
use common::{random_state, TANK};
use remous::cpu;
use remous::cpu::forces::{Also, Continuity, Diffusion, Turbulence};

#[test]
fn the_forces_loop_gives_density_rate_forces_and_diffusion() {
    let (case, prm, mut ps, motions) = random_state(TANK, 5);
    let mut cp = remous::cpu::closure::ClosureParams::new(&case);
    cp.kind = remous::case::ClosureKind::KEpsilon;
    let t = 0.05f32;
    cpu::gate_motion::gate_motion(&prm, &motions, t, &mut ps);
    let common::Prepared { grid, uw, right, rho_h, .. } = common::cpu_prepare(&prm, &motions, t, &mut ps);
    let n = ps.len();
    let mut rng = common::Rng(3);
    let nu_k: Vec<[f32; 4]> =
        (0..n).map(|_| [1e-4 * rng.f(), 0.0, 1e-3 * (0.1 + rng.f()), 1e-2 * (0.1 + rng.f())]).collect();
    let k_eps = Turbulence { nu_k: &nu_k, k_term: true, nonlinear: false, wall_law: Some((0, 0.0)), vel: &ps.vel };
    let mut checked = 0;
    for turb in [None, Some(k_eps)] {
        let mut drho = vec![0f32; n];
        cpu::density_rate::density_rate(&prm, &grid, &ps, &rho_h, &mut drho);
        // the separate sums, then the one loop
        let forces = |also: Also<'_>, acc: &mut [[f32; 2]], ratio: &mut [f32]| {
            cpu::forces::forces(&cpu::forces::Fields::of(&prm, &grid, &ps, &uw, &right), turb, also, acc, ratio)
        };
        let (mut acc, mut ratio) = (vec![[0f32; 2]; n], vec![0f32; n]);
        forces(Also::default(), &mut acc, &mut ratio);
        let mut fused_drho = vec![f32::NAN; n];
        // forces leaves the ratio of laminar runs as it was: start both from 0
        let (mut fused_acc, mut fused_ratio) = (vec![[f32::NAN; 2]; n], vec![0f32; n]);
        let mut dturb = vec![[f32::NAN; 2]; n];
        let (mut first_layer, mut production) = (vec![false; n], vec![f32::NAN; n]);
        let also = Also {
            continuity: Some(Continuity { vel: &ps.vel, rho_h: &rho_h, drho: &mut fused_drho }),
            diffusion: turb.map(|_| Diffusion {
                cp: &cp,
                d: &mut dturb,
                first_layer: &mut first_layer,
                production: &mut production,
            }),
        };
        forces(also, &mut fused_acc, &mut fused_ratio);
        if turb.is_some() {
            // k-epsilon's production: the gradient summed in this loop is velocity_gradient's
            // (walls with the slip velocity of the wall law), bit for bit
            let mut grad = vec![[0f32; 4]; n];
            let slip = Some(ps.vel.as_slice());
            cpu::velocity_gradient::velocity_gradient(&prm, &grid, &ps, &uw, slip, &mut grad);
            let want_p: Vec<f32> = (0..n)
                .map(|i| {
                    if ps.kind[i] != remous::geometry::FLUID {
                        return 0.0;
                    }
                    let s = remous::closure::invariants(grad[i]).s;
                    let t = nu_k[i];
                    remous::closure::production(cp.production, cp.c_mu, t[0], t[2], t[3], s)
                })
                .collect();
            assert!(want_p.iter().any(|&p| p > 0.0));
            same("production", &production, &want_p);
            // first-layer particles carry the wall function's k and eps instead of the diffusion
            let n_first = first_layer.iter().filter(|&&f| f).count();
            assert!(n_first > 0, "no first-layer particle");
            let want = diffusion_all_pairs(&prm, &cp, &ps, &nu_k);
            let scale = want.iter().flat_map(|d| d.iter()).fold(0f32, |m, x| m.max(x.abs()));
            assert!(scale > 0.0);
            let err = (0..n)
                .filter(|&i| !first_layer[i])
                .flat_map(|i| (0..2).map(move |c| (i, c)))
                .fold(0f32, |m, (i, c)| m.max((dturb[i][c] - want[i][c]).abs()));
            println!("k and eps diffusion: largest difference {:.2e} of {scale:.2e}", err);
            assert!(err <= 1e-5 * scale, "diffusion differs from the all-pairs sum by {err:e} (scale {scale:e})");
        }
        assert!(drho.iter().any(|&d| d != 0.0) && acc.iter().any(|a| a[0] != 0.0), "a trivial state");
        same("d rho/dt", &fused_drho, &drho);
        same("accelerations", &fused_acc, &acc);
        same("stress ratios", &fused_ratio, &ratio);
        checked += 1;
    }
    assert_eq!(checked, 2);
}

/// Bit-for-bit equality, naming the first particle that differs.
fn same<T: PartialEq + std::fmt::Debug>(what: &str, got: &[T], want: &[T]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    if let Some(i) = (0..got.len()).find(|&i| got[i] != want[i]) {
        panic!("{what}: particle {i} gives {:?}, the separate passes {:?}", got[i], want[i]);
    }
}

/// D_k, D_eps of every fluid particle by their formula, over all pairs closer than the support
/// radius (fluid and wall neighbours; a wall's own density): the reference for the loop.
fn diffusion_all_pairs(
    prm: &remous::layout::SimParams,
    cp: &remous::cpu::closure::ClosureParams,
    ps: &remous::geometry::Particles,
    nu_k: &[[f32; 4]],
) -> Vec<[f32; 2]> {
    use remous::geometry::{FLUID, WALL};
    let k = prm.kernel();
    let n = ps.len();
    let r2max = prm.radius * prm.radius;
    (0..n)
        .map(|a| {
            if ps.kind[a] != FLUID {
                return [0.0; 2];
            }
            let (mut dk, mut de) = (0f64, 0f64);
            for b in 0..n {
                if b == a || !(ps.kind[b] == FLUID || ps.kind[b] == WALL) {
                    continue;
                }
                let (dx, dy) = (ps.pos[a][0] - ps.pos[b][0], ps.pos[a][1] - ps.pos[b][1]);
                let r2 = dx * dx + dy * dy;
                if r2 >= r2max {
                    continue;
                }
                let f = k.grad_factor(r2.sqrt()) * r2 / (r2 + prm.eta2);
                let c = ps.mass[b] / (ps.rho[a] * ps.rho[b]) * f;
                let (ta, tb) = (nu_k[a], nu_k[b]);
                let mu = |s: f32| (ps.rho[a] * (prm.nu0 + ta[0] / s), ps.rho[b] * (prm.nu0 + tb[0] / s));
                let (ka, kb) = mu(cp.sigma_k);
                let (ea, eb) = mu(cp.sigma_eps);
                dk += (c * (ka + kb) * (ta[2] - tb[2])) as f64;
                de += (c * (ea + eb) * (ta[3] - tb[3])) as f64;
            }
            [dk as f32, de as f32]
        })
        .collect()
}
