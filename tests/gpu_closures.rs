//! The closure passes on the GPU against their CPU twins, every closure, on random but valid
//! states (jittered fluid, random velocities, k and eps; a tank with a moving gate): velocity
//! gradient, the closure, wall values, k/eps diffusion, forces with the eddy viscosity and the
//! k term, the k/eps update and the time step. Relative 1e-5 of each field's largest value.
//! Needs a GPU adapter (lavapipe in CI); REMOUS_SKIP_GPU=1 skips.

mod common;
use common::{assert_close as check, col, Rng};
use remous::case::{ClosureKind, Integrator};
use remous::cpu;
use remous::cpu::closure::ClosureParams;
use remous::geometry::{FLUID, WALL};
use remous::gpu::context::GpuContext;
use remous::gpu::solver::{bind, GpuSolver};
use remous::layout::GpuState;

/// The random states' tank (tests/common TANK) with the closures' molecular viscosity, no
/// density diffusion, and the gate at constant speed.
fn tank() -> String {
    let tank = common::TANK
        .replace("nu0_m2_s = 1.0e-3", "nu0_m2_s = 1.0e-6")
        .replace("density_diffusion = \"fourtakas\"\n", "")
        .replace(", acceleration_m_s2 = [0.0, 2.0], stop_after_m = 1.0", "");
    assert!(!tank.contains("fourtakas") && !tank.contains("acceleration") && tank.contains("1.0e-6"));
    tank
}

#[test]
fn every_closure_pass_matches_its_cpu_twin() {
    if common::gpu_context().is_none() {
        return;
    }
    // every closure under each wall treatment that changes its terms: "k-models" (the law for
    // the k-models, the mirror for the others), "law" for the others, "mirror" for the k-models,
    // "damped" for all; and the k-models again with k and eps held at their floors on the free
    // surface (the top of the tank's water)
    let turbulent = || ClosureKind::ALL.into_iter().filter(|k| *k != ClosureKind::Laminar);
    let runs = turbulent().map(|k| (k, "transport", "k-models"));
    let law = turbulent().filter(|k| !k.has_k()).map(|k| (k, "transport", "law"));
    let mirror = turbulent().filter(|k| k.has_k()).map(|k| (k, "transport", "mirror"));
    let damped = turbulent().map(|k| (k, "transport", "damped"));
    let zero = turbulent().filter(|k| k.has_k()).map(|k| (k, "zero", "k-models"));
    for (kind, surface, wall) in runs.chain(law).chain(mirror).chain(damped).chain(zero) {
        twins(&tank(), kind, surface, wall, 42 + kind.code() as u64);
    }
}

/// The closure passes across a periodic seam: a channel periodic in x between a bed and a
/// moving lid (cases/open_channel.toml runs k-epsilon so), every closure with an eddy viscosity
/// under the default wall law.
#[test]
fn closure_passes_match_their_twins_across_a_periodic_seam() {
    if common::gpu_context().is_none() {
        return;
    }
    for kind in ClosureKind::ALL.into_iter().filter(|k| *k != ClosureKind::Laminar) {
        // the channel of the pass tests with water's viscosity, so that nu_T is not lost beside nu0
        let channel = common::CHANNEL.replace("nu0_m2_s = 1.0e-3", "nu0_m2_s = 1.0e-6");
        assert!(channel.contains("1.0e-6"));
        twins(&channel, kind, "transport", "law", 77 + kind.code() as u64);
    }
}

/// The closure passes against walls at any angle (a 30 degree bed, a moving cylinder of 16
/// sides: tests/common SLOPES), every closure with an eddy viscosity under the wall law, whose
/// normal comes from the wall particles, and mixing length against the no-slip mirror.
#[test]
fn closure_passes_match_their_twins_against_polygon_walls() {
    if common::gpu_context().is_none() {
        return;
    }
    let slopes = common::SLOPES.replace("nu0_m2_s = 1.0e-3", "nu0_m2_s = 1.0e-6");
    assert!(slopes.contains("1.0e-6"));
    for kind in ClosureKind::ALL.into_iter().filter(|k| *k != ClosureKind::Laminar) {
        twins(&slopes, kind, "transport", "law", 91 + kind.code() as u64);
    }
    twins(&slopes, ClosureKind::MixingLength, "transport", "mirror", 99);
}

/// The closure passes with water under air ([air], one particle in 31 of the other phase:
/// tests/common two_phase): the closures whose terms two phases change (the harmonic sums across
/// the interface, the k term, the volumes of the velocity gradient), under the wall law and
/// with k and eps held at their floors on the free surface.
#[test]
fn closure_passes_match_their_twins_with_water_and_air() {
    if common::gpu_context().is_none() {
        return;
    }
    let two = common::two_phase(&tank());
    twins(&two, ClosureKind::KEpsilon, "transport", "k-models", 401);
    twins(&two, ClosureKind::Nonlinear, "transport", "k-models", 402);
    twins(&two, ClosureKind::MixingLength, "transport", "law", 403);
    twins(&two, ClosureKind::OneEquation, "zero", "k-models", 404);
}

/// The closure passes with the other two kernels and other cell reaches (the tank's are the
/// quartic at 2 x 2 cells a support): mixing length with Wendland C2 at 1 x 1 cells, k-epsilon
/// with the cubic at 3 x 3, the non-linear model with the quartic at 4 x 1.
#[test]
fn closure_passes_match_their_twins_with_other_kernels_and_reaches() {
    if common::gpu_context().is_none() {
        return;
    }
    let grids = [
        ("wendland-c2", 1, 1, ClosureKind::MixingLength),
        ("cubic", 3, 3, ClosureKind::KEpsilon),
        ("quartic", 4, 1, ClosureKind::Nonlinear),
    ];
    for (i, (kernel, reach, reach_y, kind)) in grids.into_iter().enumerate() {
        let tank = tank().replace(
            "[numerics]\n",
            &format!("[numerics]\nkernel = \"{kernel}\"\ncell_reach = {reach}\ncell_reach_y = {reach_y}\n"),
        );
        assert!(tank.contains(kernel));
        twins(&tank, kind, "transport", "law", 300 + i as u64);
    }
}

/// Every closure pass of one closure on a random state of `base` (a case without its
/// `[closure]`), against its CPU twin.
fn twins(base: &str, kind: ClosureKind, surface: &str, wall: &str, seed: u64) {
    {
        println!("== {} (free_surface_turbulence = {surface}, wall = {wall})", kind.name());
        let src = format!(
            "{base}\n[closure]\ntype = \"{}\"\nl_m_m = 0.01\nfree_surface_turbulence = \"{surface}\"\nwall = \"{wall}\"\n",
            kind.name()
        );
        let (case, prm, mut ps, motions) = common::random_state(&src, seed);
        let n = ps.len();
        let cp = ClosureParams::new(&case);
        let mut rng = Rng(7 + kind.code() as u64);
        let nu_k: Vec<[f32; 4]> = (0..n)
            .map(|i| {
                if ps.kind[i] == FLUID {
                    [0.0, 0.0, 1e-3 * (0.1 + rng.f()), 1e-2 * (0.1 + rng.f())]
                } else {
                    [0.0; 4]
                }
            })
            .collect();
        let mut nu_k = nu_k;
        let ctx = GpuContext::new().unwrap();
        let mut g = GpuSolver::with_context(ctx, prm, &ps, &motions, Integrator::Symplectic, cp).unwrap();
        g.write_buffer(bind::NU_K, &nu_k);
        let t = 0.02f32;
        let dt = 1e-4f32;
        g.write_state(&GpuState { t_hi: t, t_eval: t, dt, t_out: 10.0, ..GpuState::initial() });
        // walls to t, bins, wall extrapolation on both sides
        g.run_pass("gate_motion");
        cpu::gate_motion::gate_motion(&prm, &motions, t, &mut ps);
        // uw is the reorder's scratch between steps: NaN wherever wall_extrapolation writes
        // nothing, so that a pass reading what it did not write fails here
        g.write_buffer(bind::UW, &vec![[f32::NAN; 4]; 2 * n]);
        g.run_pass("prepare");
        let common::Prepared { grid, uw, right, rho_h, wall_g } = common::cpu_prepare(&prm, &motions, t, &mut ps);
        // two phases: each phase's particles to their own largest value (the air's rates across
        // the interface are far above the water's)
        let phases = remous::phase::Phases::of_params(&prm);
        let sets: Vec<(&str, Vec<usize>)> = match &phases {
            None => vec![("", (0..n).collect())],
            Some(_) => [(" (water)", remous::phase::WATER), (" (air)", remous::phase::AIR)]
                .into_iter()
                .map(|(name, k)| (name, (0..n).filter(|&i| ps.kind[i] == FLUID && ps.phase[i] == k).collect()))
                .collect(),
        };
        let close = |what: &str, g: &[f32], c: &[f32]| {
            for (name, set) in &sets {
                let of = |v: &[f32]| set.iter().map(|&i| v[i]).collect::<Vec<f32>>();
                check(&format!("{what}{name}"), &of(g), &of(c), 1e-5);
            }
        };
        // velocity gradient (the closures whose eddy viscosity needs it; one-equation and
        // k-epsilon sum it in the forces loop, checked below)
        let mut grad = vec![[0f32; 4]; n];
        if kind != ClosureKind::Constant && !kind.production_in_forces() {
            // the form with loads shared across a subgroup first: the same sums in the same
            // order as velocity_gradient
            let sub = g.ctx.shared_neighbour_loads().then(|| {
                g.run_pass("velocity_gradient_subgroup");
                let r: Vec<[f32; 4]> = g.read_buffer(bind::GRAD);
                g.write_buffer(bind::GRAD, &vec![[f32::NAN; 4]; n]);
                r
            });
            g.run_pass("velocity_gradient");
            let gg: Vec<[f32; 4]> = g.read_buffer(bind::GRAD);
            if let Some(sg) = sub {
                assert_eq!(sg, gg, "{kind:?}: velocity_gradient_subgroup against velocity_gradient");
            }
            let slip = cp.wall_law().map(|_| ps.vel.as_slice());
            let two = phases.is_some();
            cpu::velocity_gradient::velocity_gradient_phases(&prm, &grid, &ps, &uw, slip, two, &mut grad);
            for c in 0..4 {
                close(&format!("velocity gradient {c}"), &col(&gg, c, n), &col(&grad, c, n));
            }
        }
        // damped: each fluid particle's distance to the wall and friction velocity there
        let mut wall_y = vec![[0f32; 2]; n];
        if cp.damped() {
            g.run_pass("wall_distance");
            let gy: Vec<[f32; 2]> = g.read_buffer(bind::WALL_Y);
            cpu::wall_distance::wall_distance(&prm, &grid, &ps, &cp, &mut wall_y);
            let near: Vec<usize> = (0..n).filter(|&i| wall_y[i][0] > 0.0).collect();
            let pick = |v: &[[f32; 2]], c: usize| near.iter().map(|&i| v[i][c]).collect::<Vec<f32>>();
            assert!(near.len() > 50, "{kind:?}: {} particles near a wall", near.len());
            assert_eq!(
                (0..n).filter(|&i| gy[i][0] > 0.0).count(),
                near.len(),
                "{kind:?}: the same particles near a wall"
            );
            check("wall distance y", &pick(&gy, 0), &pick(&wall_y, 0), 1e-5);
            check("wall distance u*", &pick(&gy, 1), &pick(&wall_y, 1), 1e-5);
            // and the GPU's own, so that the closure pass below reads the same inputs on both paths
            wall_y = gy;
        }
        // the closure
        let pass = format!("closure_{}", kind.name().replace('-', "_"));
        g.run_pass(&pass);
        let mut prod = vec![0f32; n];
        let wy = cp.damped().then_some((wall_y.as_slice(), prm.nu0));
        let inputs = cpu::closure::Inputs { grad: &grad, kind: &ps.kind, wall_y: wy };
        cpu::closure::closure(&cp, inputs, &mut nu_k, &mut prod);
        if cp.damped() {
            // the damping is under test: some particles' eddy viscosity is cut by half or more
            let undamped = ClosureParams { wall: remous::case::WallTreatment::KModels, ..cp };
            let mut nk = nu_k.clone();
            let mut pr = vec![0f32; n];
            let inputs = cpu::closure::Inputs { grad: &grad, kind: &ps.kind, wall_y: None };
            cpu::closure::closure(&undamped, inputs, &mut nk, &mut pr);
            let cut = (0..n).filter(|&i| ps.kind[i] == FLUID && nu_k[i][0] < 0.5 * nk[i][0]).count();
            assert!(cut > 10, "{kind:?}: the damping cut {cut} particles' nu_T by half");
        }
        let gk: Vec<[f32; 4]> = g.read_buffer(bind::NU_K);
        let gp: Vec<[f32; 4]> = g.read_buffer(bind::PROD);
        for (c, name) in [(0, "nu_iso"), (1, "nu_anti"), (2, "k"), (3, "eps")] {
            check(&format!("{pass} {name}"), &col(&gk, c, n), &col(&nu_k, c, n), 1e-5);
        }
        check(&format!("{pass} production"), &col(&gp, 0, n), &prod, 1e-5);
        // wall values
        g.run_pass("wall_turbulence");
        cpu::wall_turbulence::wall_turbulence(&prm, &grid, &ps.pos, &ps.kind, &mut nu_k);
        let gk: Vec<[f32; 4]> = g.read_buffer(bind::NU_K);
        let walls: Vec<usize> = (0..n).filter(|&i| ps.kind[i] == WALL).collect();
        for c in 0..4 {
            let pick = |v: &[[f32; 4]]| walls.iter().map(|&i| v[i][c]).collect::<Vec<f32>>();
            check(&format!("wall turbulence {c}"), &pick(&gk), &pick(&nu_k), 1e-5);
        }
        // forces with the eddy viscosity (and k term)
        common::run_forces_checking_subgroup_form(&mut g, "forces");
        let (mut acc, mut ratio) = (vec![[0f32; 2]; n], vec![0f32; n]);
        let turb = cpu::forces::Turbulence {
            nu_k: &nu_k,
            k_term: kind.k_term(),
            nonlinear: kind == ClosureKind::Nonlinear,
            wall_law: cp.wall_law(),
            vel: &ps.vel,
        };
        // with a k-model, also the diffusion of k and eps, the wall function and (one-equation,
        // k-epsilon) the production: the forces*_diffusion pipelines below
        let mut d = vec![[0f32; 2]; n];
        let mut first_layer = vec![false; n];
        let prod_closure = prod.clone();
        let also = cpu::forces::Also {
            diffusion: kind.has_k().then_some(cpu::forces::Diffusion {
                cp: &cp,
                d: &mut d,
                first_layer: &mut first_layer,
                production: &mut prod,
            }),
            ..Default::default()
        };
        let two = phases.map(|ph| cpu::forces::TwoPhase { phase: &ps.phase, ph, wall_g: &wall_g });
        cpu::forces::forces(
            &cpu::forces::Fields::of(&prm, &grid, &ps, &uw, &right).with_phases(two),
            Some(turb),
            also,
            &mut acc,
            &mut ratio,
        );
        let ad: Vec<[f32; 4]> = g.read_buffer(bind::AD);
        // the time step's first stage, written by the forces pass after the particles' entries:
        // its maxima against the twin's. On the GPU's own eddy viscosity (the pass's input) the
        // term |nu_iso| + |nu_anti| agrees bit for bit (maxima do not depend on order), on the
        // CPU's to its 1e-5; |u|^2 bit for bit; |a|^2 to the forces' 1e-5
        let stage = ad[n..].iter().fold([0f32; 3], |m, p| [m[0].max(p[0]), m[1].max(p[1]), m[2].max(p[2])]);
        let twin = cpu::dt_final::dt_reduce(&ps.vel, &acc, &ps.kind, &nu_k);
        let own = cpu::dt_final::dt_reduce(&ps.vel, &acc, &ps.kind, &g.read_buffer::<[f32; 4]>(bind::NU_K));
        assert!(twin[2] > 0.0, "{kind:?}: no eddy viscosity in the time step's terms");
        assert_eq!(stage[2], own[2], "{kind:?}: the eddy viscosity of the time step's first stage");
        check("eddy viscosity of the time step's first stage", &[stage[2]], &[twin[2]], 1e-5);
        assert_eq!(stage[0], twin[0], "{kind:?}: max |u|^2 of the time step's first stage");
        check("max |a|^2 of the time step's first stage", &[stage[1]], &[twin[1]], 1e-5);
        close("acceleration x", &col(&ad, 0, n), &acc.iter().map(|a| a[0]).collect::<Vec<_>>());
        close("acceleration y", &col(&ad, 1, n), &acc.iter().map(|a| a[1]).collect::<Vec<_>>());
        // the ratio divides by a pressure sum that can nearly cancel (|F_p| small), which
        // amplifies rounding: 1e-4 here, not 1e-5 (measured up to 1.4e-5); the forces it is made
        // of are held to 1e-5 just above
        check("stress ratio", &col(&ad, 3, n), &ratio, 1e-4);
        // the fused pipeline of the predictor-corrector step: the same forces, and d rho/dt
        common::run_forces_checking_subgroup_form(&mut g, "forces_density");
        let fused: Vec<[f32; 4]> = g.read_buffer(bind::AD);
        for c in [0, 1, 3] {
            assert_eq!(col(&fused, c, n), col(&ad, c, n), "{kind:?}: forces_density column {c}");
        }
        let mut drho = vec![0f32; n];
        cpu::density_rate::density_rate_phases(&prm, &grid, &ps, phases.as_ref(), &rho_h, &mut drho);
        close("forces_density: density rate", &col(&fused, 2, n), &drho);
        // with a k-model, the pipelines of a step's first evaluation add the diffusion of k and
        // eps, or the wall function's k and eps (prod.yzw), and for one-equation and k-epsilon
        // the production (prod.x); the rest unchanged
        if kind.has_k() {
            assert!(d.iter().any(|x| x[0] != 0.0 && x[1] != 0.0), "{kind:?}: no diffusion to compare");
            let n_first = first_layer.iter().filter(|&&f| f).count();
            if cp.wall_law().is_some() {
                assert!(n_first > 0, "{kind:?}: the wall function is not under test");
            } else {
                // the mirror and the damped eddy viscosity take no wall function
                assert_eq!(n_first, 0, "{kind:?}: k and eps imposed without a wall law");
            }
            // with "zero", the free surface's particles are imposed too: their floors
            let floors =
                (0..n).filter(|&i| first_layer[i] && d[i] == [remous::closure::K_FLOOR, remous::closure::EPS_FLOOR]);
            let n_surface = floors.count();
            if surface == "zero" {
                assert!(n_surface > 20, "{kind:?}: {n_surface} free-surface particles held at the floors");
            } else {
                assert_eq!(n_surface, 0, "{kind:?}: floors imposed without free_surface_turbulence = \"zero\"");
            }
            println!("{kind:?}: {n_first} particles with k and eps imposed, {n_surface} of them on the free surface");
            for pipeline in ["forces_diffusion", "forces_density_diffusion"] {
                // the production: the closure's, or NaN where the forces loop gives it
                let p_in = |p: f32| if kind.production_in_forces() { f32::NAN } else { p };
                g.write_buffer(
                    bind::PROD,
                    &prod_closure.iter().map(|&p| [p_in(p), f32::NAN, f32::NAN, 0.5]).collect::<Vec<_>>(),
                );
                common::run_forces_checking_subgroup_form(&mut g, pipeline);
                let gad: Vec<[f32; 4]> = g.read_buffer(bind::AD);
                for c in [0, 1, 3] {
                    assert_eq!(col(&gad, c, n), col(&ad, c, n), "{kind:?}: {pipeline} column {c}");
                }
                if pipeline == "forces_density_diffusion" {
                    assert_eq!(col(&gad, 2, n), col(&fused, 2, n), "{kind:?}: {pipeline} density rate");
                }
                let gp: Vec<[f32; 4]> = g.read_buffer(bind::PROD);
                if kind.production_in_forces() {
                    close(&format!("{pipeline}: production"), &col(&gp, 0, n), &prod);
                } else {
                    assert_eq!(col(&gp, 0, n), prod, "{kind:?}: {pipeline} kept the production");
                }
                let flags: Vec<f32> = first_layer.iter().map(|&f| if f { 1.0 } else { 0.0 }).collect();
                assert_eq!(col(&gp, 3, n), flags, "{kind:?}: {pipeline} first-layer flags");
                close(&format!("{pipeline}: D_k"), &col(&gp, 1, n), &d.iter().map(|x| x[0]).collect::<Vec<_>>());
                close(&format!("{pipeline}: D_eps"), &col(&gp, 2, n), &d.iter().map(|x| x[1]).collect::<Vec<_>>());
            }
        }
        // time step with the eddy viscosity: the partials of the forces pass just run
        g.run_pass("dt_final");
        let st = g.state();
        let (want, _, _) = cpu::dt_final::dt_final(
            &prm,
            &[cpu::dt_final::dt_reduce(&ps.vel, &acc, &ps.kind, &nu_k)],
            st.t_out - st.t_hi - st.t_lo,
            st.t_out,
            cp.sigma_min(),
        );
        check("dt", &[st.dt], &[want], 1e-5);
        // k and eps update over that dt
        if kind.has_k() {
            g.run_pass("turbulence_update");
            let src =
                cpu::turbulence_update::Sources { production: &prod, grad: &grad, d: &d, first_layer: &first_layer };
            cpu::turbulence_update::turbulence_update(&cp, st.dt, &ps.kind, src, &mut nu_k);
            let gk: Vec<[f32; 4]> = g.read_buffer(bind::NU_K);
            check("k update", &col(&gk, 2, n), &col(&nu_k, 2, n), 1e-5);
            check("eps update", &col(&gk, 3, n), &col(&nu_k, 3, n), 1e-5);
        }
    }
}
