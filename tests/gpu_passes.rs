//! Every shader pass against its CPU twin on random but valid particle states: fluid with
//! jittered positions, random velocities and densities, a tank, a moving (accelerating)
//! two-sided gate, and a periodic channel whose fluid straddles the seam. Binning must agree
//! exactly; float fields to a relative 1e-5 of each field's largest magnitude.
//!
//! These tests need a GPU adapter (lavapipe in CI). Without one they fail, unless
//! REMOUS_SKIP_GPU=1 says to skip them.

mod common;
use common::{assert_close, col, Rng, CHANNEL, TANK};
use remous::case::{Case, Integrator, Overrides};
use remous::cpu::bin::{bin, bin_scan};
use remous::cpu::{self, Grid};
use remous::geometry::{Particles, FLUID, OUT, WALL};
use remous::gpu::context::GpuContext;
use remous::gpu::solver::{bind, GpuSolver};
use remous::layout::GpuMotion;
use remous::layout::{GpuState, SimParams};
use remous::phase::{AIR, WATER};

fn context() -> Option<GpuContext> {
    common::gpu_context()
}

use common::random_state;

/// Laminar closure constants (the closure passes are tested in tests/gpu_closures.rs).
fn laminar() -> remous::cpu::closure::ClosureParams {
    let case = Case::parse(TANK, "t.toml", &Overrides::default()).unwrap();
    remous::cpu::closure::ClosureParams::new(&case)
}

fn solver(ctx: GpuContext, prm: SimParams, ps: &Particles, motions: &[GpuMotion]) -> GpuSolver {
    GpuSolver::with_context(ctx, prm, ps, motions, Integrator::Symplectic, laminar()).unwrap()
}

fn state_with_time(t: f32, dt: f32) -> GpuState {
    GpuState { t_hi: t, t_eval: t, dt, t_out: 10.0, ..GpuState::initial() }
}

/// The GPU's binning (the forms `g` takes) against the CPU twin's on the particles as the GPU's
/// buffers hold them (input indices from p0.z, so each cell lists its particles in input
/// order): cells, cell starts, cell lists, and bin_count's block totals where the subgroup scan
/// starts from them. Returns the twin's grid.
fn binning_matches(g: &mut GpuSolver, ctx: &GpuContext, prm: &SimParams, what: &str) -> Grid {
    let n = g.n;
    let pv: Vec<[f32; 4]> = g.read_buffer(bind::PV);
    let rpm: Vec<[f32; 4]> = g.read_buffer(bind::RPM);
    let p0: Vec<[f32; 4]> = g.read_buffer(bind::P0);
    let pos: Vec<[f32; 2]> = pv[..n].iter().map(|v| [v[0], v[1]]).collect();
    let kind: Vec<u32> = rpm[..n].iter().map(|r| remous::gpu::solver::kind_of_flags(r[3])).collect();
    let mut slot = vec![0u32; n];
    for (i, q) in p0[..n].iter().enumerate() {
        slot[q[2] as usize] = i as u32;
    }
    g.run_pass("bin");
    let mut grid = Grid::default();
    cpu::bin::bin_reordered(prm, &pos, &kind, &slot, &mut grid);
    let cell: Vec<u32> = g.read_buffer(bind::CELL);
    let start: Vec<u32> = g.read_buffer(bind::START);
    let sorted: Vec<u32> = g.read_buffer(bind::SORTED);
    assert_eq!(&cell[..n], &grid.cell[..], "cells ({what})");
    assert_eq!(&start[..grid.start.len()], &grid.start[..], "cell starts ({what})");
    let binned = *grid.start.last().unwrap() as usize;
    assert_eq!(&sorted[..binned], &grid.sorted[..binned], "sorted indices ({what})");
    // the particles outside the cells follow, in the order of the GPU's atomics
    let mut tail = sorted[binned..n].to_vec();
    tail.sort_unstable();
    let mut want = grid.sorted[binned..].to_vec();
    want.sort_unstable();
    assert_eq!(tail, want, "particles outside the cells ({what})");
    if ctx.subgroup_scan() {
        // bin_count's block totals, which the subgroup scan starts from, against the twin's
        let counts: Vec<u32> = grid.start.windows(2).map(|w| w[1] - w[0]).chain([0]).collect();
        let mut sums = vec![0; counts.len().div_ceil(remous::cpu::bin::SCAN_BLOCK)];
        remous::cpu::bin::bin_block_totals(&counts, &mut sums);
        assert_eq!(&g.scan_sums()[..sums.len()], &sums[..], "block totals of bin_count ({what})");
    }
    grid
}

#[test]
fn binning_and_scan_are_exact() {
    let Some(ctx) = context() else { return };
    // the tank in a domain box of about 68 000 cells: a scan of two levels (4096 per block)
    let big_box = TANK.replace("max_m = [1.05, 0.6]", "max_m = [12.0, 6.0]");
    assert_ne!(big_box, TANK);
    let mut blocks = 0;
    let mut subgroup_scans = 0;
    let mut subgroup_forms = 0;
    for src in [TANK, CHANNEL, big_box.as_str()] {
        let (_, prm, ps, motions) = random_state(src, 7);
        // the plain passes, then (on a CPU adapter with subgroups) their subgroup forms, which
        // add a run of lanes in one cell at a time
        for sub in [false, true] {
            let mut g = solver(ctx_clone_or_new(&ctx), prm, &ps, &motions);
            if g.set_subgroup_binning(sub) != sub {
                continue;
            }
            subgroup_forms += usize::from(sub);
            let form = if sub { "subgroup forms" } else { "plain passes" };
            // the particles in random order: runs of a lane or two
            let grid = binning_matches(&mut g, &ctx, &prm, &format!("{form}, input order"));
            // bin_sort_cells on its own (one pass for both forms, so with the plain ones only):
            // every cell's run reversed (an order an atomic scatter may leave; lavapipe's often
            // leaves them in order), and each cell of two or more marked for sorting (SORTER)
            // at its last particle, as the scatter marks one
            if !sub {
                let binned = *grid.start.last().unwrap() as usize;
                let ncell = prm.n_cells as usize;
                let sorted: Vec<u32> = g.read_buffer(bind::SORTED);
                let mut shuffled = sorted[..ps.len()].to_vec();
                let mut cells = grid.cell.clone();
                for c in 0..ncell {
                    let (s, e) = (grid.start[c] as usize, grid.start[c + 1] as usize);
                    shuffled[s..e].reverse();
                    if e > s + 1 {
                        cells[grid.sorted[e - 1] as usize] |= 1 << 31;
                    }
                }
                assert_ne!(&shuffled[..binned], &grid.sorted[..binned], "no cell holds two particles");
                g.write_buffer(bind::SORTED, &shuffled);
                g.write_buffer(bind::CELL, &cells);
                g.run_pass("bin_sort_cells");
                let resorted: Vec<u32> = g.read_buffer(bind::SORTED);
                assert_eq!(&resorted[..binned], &grid.sorted[..binned], "{form}: bin_sort_cells on reversed cells");
                let cleared: Vec<u32> = g.read_buffer(bind::CELL);
                assert_eq!(&cleared[..ps.len()], &grid.cell[..], "{form}: bin_sort_cells leaves the marks");
            }
            // in cell order (the reorder of a submission's first step): runs of whole cells
            g.run_pass("bin");
            g.run_pass("reorder");
            binning_matches(&mut g, &ctx, &prm, &format!("{form}, cell order"));
            // then a third of the fluid moved by up to 0.7 cells, as between two reorders:
            // cells whose particles come from several runs, and out of input order
            let mut pv: Vec<[f32; 4]> = g.read_buffer(bind::PV);
            let rpm: Vec<[f32; 4]> = g.read_buffer(bind::RPM);
            let mut rng = Rng(5);
            for (v, r) in pv.iter_mut().zip(&rpm).take(ps.len()) {
                if remous::gpu::solver::kind_of_flags(r[3]) == FLUID && rng.f() < 0.33 {
                    for (k, x) in v.iter_mut().take(2).enumerate() {
                        let moved = *x + (rng.f() * 2.0 - 1.0) * 0.7 * prm.cell_size[k];
                        *x = moved.clamp(prm.domain_min[k], prm.domain_max[k]);
                    }
                }
            }
            g.write_buffer(bind::PV, &pv);
            binning_matches(&mut g, &ctx, &prm, &format!("{form}, cell order, then moved"));
            if sub {
                continue;
            }
            // the scan on random counts; ncell + 1 is no multiple of a block
            let n = prm.n_cells as usize + 1;
            const SCAN: usize = remous::cpu::bin::SCAN_BLOCK;
            assert!(!n.is_multiple_of(remous::cpu::bin::SCAN_BLOCK));
            let mut rng = Rng(99);
            let mut counts: Vec<u32> = (0..n).map(|_| (rng.f() * 20.0) as u32).collect();
            // the last block of empty cells, as above the water: its cursors are not written,
            // but the total's, the last value's (the slot of the particles outside every cell)
            let empty = (n - 1) / SCAN * SCAN..n;
            if n > SCAN {
                counts[empty.clone()].iter_mut().for_each(|c| *c = 0);
            }
            g.write_buffer(bind::START, &counts);
            g.write_buffer(bind::CURSOR, &vec![u32::MAX; n]);
            // the subgroup scan starts from bin_count's block totals; the plain scan writes its own
            let mut sums = vec![0; n.div_ceil(remous::cpu::bin::SCAN_BLOCK)];
            remous::cpu::bin::bin_block_totals(&counts, &mut sums);
            if ctx.subgroup_scan() {
                g.write_scan_sums(&sums);
            }
            g.run_pass("bin_scan");
            let got: Vec<u32> = g.read_buffer(bind::START);
            let mut want = vec![];
            bin_scan(&counts[..n - 1], &mut want);
            assert_eq!(&got[..n - 1], &want[..n - 1], "scan");
            if ctx.subgroup_scan() {
                // bin_scan_subgroup writes the cursors too (no copy after it)
                let cursor: Vec<u32> = g.read_buffer(bind::CURSOR);
                for i in 0..n {
                    let expect = if n > SCAN && empty.contains(&i) && i < n - 1 { u32::MAX } else { want[i] };
                    assert_eq!(cursor[i], expect, "cursor {i} of the subgroup scan");
                }
                subgroup_scans += 1;
            }
            blocks = blocks.max(n.div_ceil(remous::cpu::bin::SCAN_BLOCK));
        }
    }
    assert!(blocks > 1, "no case scanned more than one block");
    if ctx.shared_neighbour_loads() {
        assert_eq!(subgroup_forms, 3, "the subgroup forms of the binning were not run");
    }
    eprintln!("{subgroup_scans} of 3 scans by bin_scan_subgroup; subgroup binning in {subgroup_forms} of 3 cases");
}

/// The binning's passes one at a time, plain and subgroup forms, against their own twins:
/// bin_count (after it the out-of-domain flags of flag_out, the cells and counts of bin_count,
/// the block totals of bin_block_totals) and bin_scatter (each cell's particles, as a set: the
/// order inside a cell is its atomics' until bin_sort_cells, tested above).
#[test]
fn binning_passes_one_at_a_time_match_their_twins() {
    let Some(ctx) = context() else { return };
    let mut forms = 0;
    for src in [TANK, CHANNEL] {
        let (_, prm, mut ps, motions) = random_state(src, 11);
        // a few fluid particles pushed out of the domain box, for the flags
        let mut rng = Rng(3);
        for i in 0..ps.len() {
            if ps.kind[i] == FLUID && rng.f() < 0.01 {
                ps.pos[i][1] = prm.domain_max[1] + 0.05;
            }
        }
        for sub in [false, true] {
            let mut g = solver(ctx_clone_or_new(&ctx), prm, &ps, &motions);
            if g.set_subgroup_binning(sub) != sub {
                continue;
            }
            forms += 1;
            let (count, scatter) =
                if sub { ("bin_count_subgroup", "bin_scatter_subgroup") } else { ("bin_count", "bin_scatter") };
            let n = g.n;
            let ncell = prm.n_cells as usize;
            let pv: Vec<[f32; 4]> = g.read_buffer(bind::PV);
            let rpm: Vec<[f32; 4]> = g.read_buffer(bind::RPM);
            let pos: Vec<[f32; 2]> = pv[..n].iter().map(|v| [v[0], v[1]]).collect();
            let mut kind: Vec<u32> = rpm[..n].iter().map(|r| remous::gpu::solver::kind_of_flags(r[3])).collect();
            let escaped = cpu::flag_out::flag_out(&prm, &pos, &mut kind);
            assert!(escaped > 0, "no particle outside the domain box");
            let (mut cell, mut counts) = (vec![0u32; n], vec![0u32; ncell]);
            let mut sums = vec![0u32; (ncell + 1).div_ceil(remous::cpu::bin::SCAN_BLOCK)];
            if sub {
                cpu::bin::bin_count_subgroup(&prm, &pos, &kind, &mut cell, &mut counts, &mut sums);
            } else {
                cpu::bin::bin_count(&prm, &pos, &kind, &mut cell, &mut counts);
                cpu::bin::bin_block_totals(&counts, &mut sums);
            }
            g.write_buffer(bind::START, &vec![0u32; ncell + 1]);
            g.write_scan_sums(&vec![0u32; sums.len()]);
            g.run_pass(count);
            let flagged: Vec<[f32; 4]> = g.read_buffer(bind::RPM);
            let gk: Vec<u32> = flagged[..n].iter().map(|r| remous::gpu::solver::kind_of_flags(r[3])).collect();
            assert_eq!(gk, kind, "{count}: the out-of-domain flags");
            let gc: Vec<u32> = g.read_buffer(bind::CELL);
            assert_eq!(&gc[..n], &cell[..], "{count}: cells");
            let gn: Vec<u32> = g.read_buffer(bind::START);
            assert_eq!(&gn[..ncell], &counts[..], "{count}: counts");
            assert_eq!(&g.scan_sums()[..sums.len()], &sums[..], "{count}: block totals");
            // the scatter from the scan of those counts
            let mut start = vec![];
            bin_scan(&counts, &mut start);
            let mut sorted = vec![];
            if sub {
                cpu::bin::bin_scatter_subgroup(&cell, &start, &mut sorted);
            } else {
                cpu::bin::bin_scatter(&cell, &start, &mut sorted);
            }
            g.write_buffer(bind::START, &start);
            g.write_buffer(bind::CURSOR, &start);
            g.write_buffer(bind::SORTED, &vec![u32::MAX; n]);
            g.run_pass(scatter);
            let gs: Vec<u32> = g.read_buffer(bind::SORTED);
            for c in 0..=ncell {
                let end = if c < ncell { start[c + 1] as usize } else { n };
                let mut got = gs[start[c] as usize..end].to_vec();
                got.sort_unstable();
                let mut want = sorted[start[c] as usize..end].to_vec();
                want.sort_unstable();
                assert_eq!(got, want, "{scatter}: the particles of cell {c}");
            }
        }
    }
    assert!(forms >= 2, "neither form of the binning ran");
}

/// Contexts cannot be cloned; every solver opens its own.
fn ctx_clone_or_new(_ctx: &GpuContext) -> GpuContext {
    GpuContext::new().unwrap()
}

/// Bin on both sides and run wall_extrapolation, density_rate and forces; compare each.
fn neighbour_passes(src: &str, seed: u64) {
    let Some(ctx) = context() else { return };
    let (_, prm, mut ps, motions) = random_state(src, seed);
    let t = 0.05f32;
    let mut g = solver(ctx, prm, &ps, &motions);
    g.write_state(&state_with_time(t, 1e-4));
    g.run_pass("gate_motion");
    cpu::gate_motion::gate_motion(&prm, &motions, t, &mut ps);
    let pv: Vec<[f32; 4]> = g.read_buffer(bind::PV);
    let n = ps.len();
    assert_close("gate_motion x", &col(&pv, 0, n), &ps.pos.iter().map(|p| p[0]).collect::<Vec<_>>(), 1e-6);
    assert_close("gate_motion y", &col(&pv, 1, n), &ps.pos.iter().map(|p| p[1]).collect::<Vec<_>>(), 1e-6);
    assert_close("gate_motion v", &col(&pv, 3, n), &ps.vel.iter().map(|p| p[1]).collect::<Vec<_>>(), 1e-6);

    g.run_pass("bin");
    // uw is the reorder's scratch between steps: NaN wherever wall_extrapolation writes nothing,
    // so that a pass reading what it did not write fails here (the upload fills it with u)
    g.write_buffer(bind::UW, &vec![[f32::NAN; 4]; 2 * n]);
    g.run_pass("wall_extrapolation");
    let common::Prepared { grid, uw, right, rho_h, wall_g } = common::cpu_prepare(&prm, &motions, t, &mut ps);
    // two phases: the water's and the air's constants, each wall's g - a_w in uw.zw
    let phases = remous::phase::Phases::of_params(&prm);
    let rpm: Vec<[f32; 4]> = g.read_buffer(bind::RPM);
    let guw: Vec<[f32; 4]> = g.read_buffer(bind::UW);
    // the right sides of two-sided walls follow the n u_w entries
    let gwr = guw[n..].to_vec();
    let walls: Vec<usize> = (0..n).filter(|&i| ps.kind[i] == WALL).collect();
    let pick = |v: &[f32]| walls.iter().map(|&i| v[i]).collect::<Vec<f32>>();
    assert_close("wall pressure", &pick(&col(&rpm, 1, n)), &pick(&ps.p), 1e-5);
    assert_close("wall density", &pick(&col(&rpm, 0, n)), &pick(&ps.rho), 1e-5);
    // (a fluid particle's u_w is its velocity, which the GPU passes take from pv)
    assert_close("wall u_w", &pick(&col(&guw, 0, n)), &pick(&uw.iter().map(|u| u[0]).collect::<Vec<_>>()), 1e-5);
    assert_close("wall v_w", &pick(&col(&guw, 1, n)), &pick(&uw.iter().map(|u| u[1]).collect::<Vec<_>>()), 1e-5);
    if phases.is_some() {
        let fluid: Vec<usize> = (0..n).filter(|&i| ps.kind[i] == FLUID).collect();
        let of = |v: &[f32], set: &[usize]| set.iter().map(|&i| v[i]).collect::<Vec<f32>>();
        assert_close("hydrostatic density", &of(&col(&guw, 2, n), &fluid), &of(&rho_h, &fluid), 1e-6);
        for k in 0..2 {
            let want: Vec<f32> = wall_g.iter().map(|g| g[k]).collect();
            assert_close(&format!("wall g - a_w {k}"), &pick(&col(&guw, 2 + k, n)), &pick(&want), 1e-6);
        }
        assert!(wall_g.iter().any(|g| g[1] != -9.81 && g[1] != 0.0), "no moving wall's acceleration under test");
    } else {
        assert_close("hydrostatic density", &col(&guw, 2, n), &rho_h, 1e-6);
    }
    for k in 0..4 {
        assert_close(
            &format!("wall right side {k}"),
            &pick(&col(&gwr, k, n)),
            &pick(&right.iter().map(|r| r[k]).collect::<Vec<_>>()),
            1e-5,
        );
    }
    // the form with loads shared across a subgroup: the same sums in the same order, and
    // nothing written that the plain pass leaves (it reads only the fluid's rpm, which neither
    // writes, so it runs on the same input)
    if g.ctx.shared_neighbour_loads() {
        g.write_buffer(bind::UW, &vec![[f32::NAN; 4]; 2 * n]);
        g.run_pass("wall_extrapolation_subgroup");
        let bits = |v: &[[f32; 4]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<u32>>();
        let (srpm, suw): (Vec<[f32; 4]>, Vec<[f32; 4]>) = (g.read_buffer(bind::RPM), g.read_buffer(bind::UW));
        assert_eq!(bits(&srpm), bits(&rpm), "wall_extrapolation_subgroup against wall_extrapolation: rpm");
        assert_eq!(bits(&suw), bits(&guw), "wall_extrapolation_subgroup against wall_extrapolation: uw");
    }

    g.run_pass("density_rate");
    common::run_forces_checking_subgroup_form(&mut g, "forces");
    let mut drho = vec![0f32; n];
    let mut acc = vec![[0f32; 2]; n];
    cpu::density_rate::density_rate_phases(&prm, &grid, &ps, phases.as_ref(), &rho_h, &mut drho);
    let mut ratio = vec![0f32; n];
    let two = phases.map(|ph| cpu::forces::TwoPhase { phase: &ps.phase, ph, wall_g: &wall_g });
    cpu::forces::forces(
        &cpu::forces::Fields::of(&prm, &grid, &ps, &uw, &right).with_phases(two),
        None,
        Default::default(),
        &mut acc,
        &mut ratio,
    );
    // with two phases each phase to its own largest value (the air's rates across the interface
    // are far above the water's)
    let sets: Vec<(&str, Vec<usize>)> = match &phases {
        None => vec![("", (0..n).collect())],
        Some(_) => [(" (water)", WATER), (" (air)", AIR)]
            .into_iter()
            .map(|(name, k)| (name, (0..n).filter(|&i| ps.kind[i] == FLUID && ps.phase[i] == k).collect()))
            .collect(),
    };
    let close = |what: &str, g: &[f32], c: &[f32]| {
        for (name, set) in &sets {
            assert!(set.len() > 50, "{what}{name}: {} particles", set.len());
            let of = |v: &[f32]| set.iter().map(|&i| v[i]).collect::<Vec<f32>>();
            assert_close(&format!("{what}{name}"), &of(g), &of(c), 1e-5);
        }
    };
    let ad: Vec<[f32; 4]> = g.read_buffer(bind::AD);
    close("density rate", &col(&ad, 2, n), &drho);
    // the form with loads shared across a subgroup: the same sums in the same order
    if g.ctx.shared_neighbour_loads() {
        g.write_buffer(bind::AD, &vec![[f32::NAN; 4]; n]);
        g.run_pass("density_rate_subgroup");
        let sub: Vec<[f32; 4]> = g.read_buffer(bind::AD);
        assert_eq!(col(&sub, 2, n), col(&ad, 2, n), "density_rate_subgroup against density_rate");
        g.write_buffer(bind::AD, &ad);
    }
    close("acceleration x", &col(&ad, 0, n), &acc.iter().map(|a| a[0]).collect::<Vec<_>>());
    close("acceleration y", &col(&ad, 1, n), &acc.iter().map(|a| a[1]).collect::<Vec<_>>());
    // the fused pipeline of the predictor-corrector step gives both from one neighbour loop
    g.write_buffer(bind::AD, &vec![[f32::NAN; 4]; n]);
    common::run_forces_checking_subgroup_form(&mut g, "forces_density");
    let fused: Vec<[f32; 4]> = g.read_buffer(bind::AD);
    close("forces_density: density rate", &col(&fused, 2, n), &drho);
    close("forces_density: acceleration x", &col(&fused, 0, n), &acc.iter().map(|a| a[0]).collect::<Vec<_>>());
    close("forces_density: acceleration y", &col(&fused, 1, n), &acc.iter().map(|a| a[1]).collect::<Vec<_>>());
    assert_eq!(col(&fused, 3, n), col(&ad, 3, n), "forces_density: stress ratio");

    // dt reduction: the partials written by the forces pass just run (forces_density)
    g.run_pass("dt_final");
    let st = g.state();
    let (dt, umax, amax) = cpu::dt_final::dt_final(
        &prm,
        &[cpu::dt_final::dt_reduce(&ps.vel, &acc, &ps.kind, &vec![[0.0; 4]; n])],
        st.t_out - st.t_hi - st.t_lo,
        st.t_out,
        1.0,
    );
    assert_close("dt", &[st.dt], &[dt], 1e-5);
    assert_close("max |u|", &[st.umax], &[umax], 1e-6);
    assert_close("max |a|", &[st.amax], &[amax], 1e-5);
}

/// dt_final on the GPU against its twin and against its formula written out here, with the
/// partials (|u|^2, |a|^2, eddy viscosity) and the parameters chosen so that each limit wins in
/// turn: the acoustic C h/(c0 + |u|), the acceleration 0.25 sqrt(h/|a|), the viscous
/// 0.125 h^2/nu with nu0, the same with the eddy viscosity over sigma_min (0.5 here, so that
/// dropping the division shows), dt_max, the time left to the output, and none left (dt = 0).
/// The particles' own entries hold NaN: the pass reads only the partials after them, and
/// their largest values sit in one slot among smaller ones.
#[test]
fn dt_final_matches_its_twin_and_formula_whichever_limit_wins() {
    let Some(ctx) = context() else { return };
    let (_, prm0, ps, motions) = random_state(TANK, 5);
    let n = ps.len();
    let cp = remous::cpu::closure::ClosureParams { sigma_k: 0.5, ..laminar() };
    struct Limit {
        name: &'static str,
        u2: f32,
        a2: f32,
        nt: f32,
        nu0: f32,
        dt_max: f32,
        left: f32,
    }
    let base = Limit { name: "", u2: 0.25, a2: 1.0, nt: 0.0, nu0: 1e-6, dt_max: 1.0, left: 1.0 };
    let limits = [
        Limit { name: "acoustic", ..base },
        Limit { name: "acceleration", a2: 1e10, ..base },
        Limit { name: "viscous", nu0: 1.0, ..base },
        Limit { name: "eddy viscosity", nt: 0.5, ..base },
        Limit { name: "dt_max", dt_max: 1e-5, ..base },
        Limit { name: "time left", left: 3e-6, ..base },
        Limit { name: "no time left", left: 0.0, ..base },
    ];
    let mut ctx = Some(ctx);
    let mut rng = Rng(99);
    for l in limits {
        let prm = SimParams { nu0: l.nu0, nu_max: l.nu0, dt_max: l.dt_max, ..prm0 };
        // a solver per parameter set (the parameters are its uniform), on the one context
        let c = ctx.take().unwrap();
        let mut gs = GpuSolver::with_context(c, prm, &ps, &motions, Integrator::Symplectic, cp).unwrap();
        let mut ad: Vec<[f32; 4]> = gs.read_buffer(bind::AD);
        let n_partial = ad.len() - n;
        assert!(n_partial > 1, "{n_partial} partial slots");
        for x in ad[..n].iter_mut() {
            *x = [f32::NAN; 4];
        }
        let top = n + (rng.f() * n_partial as f32) as usize % n_partial;
        for (i, x) in ad.iter_mut().enumerate().skip(n) {
            let f = if i == top { 1.0 } else { 0.5 * rng.f() };
            *x = [f * l.u2, f * l.a2, f * l.nt, 0.0];
        }
        gs.write_buffer(bind::AD, &ad);
        let (t, t_out) = (0.25f32, 0.25 + l.left);
        gs.write_state(&GpuState { t_hi: t, t_eval: t, dt: 0.0, t_out, ..GpuState::initial() });
        gs.run_pass("dt_final");
        let st = gs.state();
        let partials: Vec<[f32; 3]> = ad[n..].iter().map(|a| [a[0], a[1], a[2]]).collect();
        let remaining = st.t_out - st.t_hi - st.t_lo;
        let (want, umax, amax) = cpu::dt_final::dt_final(&prm, &partials, remaining, st.t_out, cp.sigma_min());
        // the formula, in f64
        let (h, c0, cfl) = (prm.h as f64, prm.c0 as f64, prm.cfl as f64);
        let terms = [
            ("acoustic", cfl * h / (c0 + (l.u2 as f64).sqrt())),
            ("acceleration", 0.25 * (h / (l.a2 as f64).sqrt()).sqrt()),
            ("viscous", if l.nt > 0.0 { f64::MAX } else { 0.125 * h * h / l.nu0 as f64 }),
            ("eddy viscosity", if l.nt > 0.0 { 0.125 * h * h / (l.nu0 as f64 + l.nt as f64 / 0.5) } else { f64::MAX }),
            ("dt_max", l.dt_max as f64),
            ("time left", if l.left > 0.0 { remaining as f64 } else { f64::MAX }),
        ];
        let (winner, formula) = terms.iter().fold(("", f64::MAX), |m, t| if t.1 < m.1 { *t } else { m });
        let formula = if l.left == 0.0 { 0.0 } else { formula };
        println!("{}: dt GPU {:.6e}, twin {want:.6e}, formula {formula:.6e} ({winner})", l.name, st.dt);
        if l.left > 0.0 {
            assert_eq!(winner, l.name, "the intended limit is the smallest");
        }
        assert_close(&format!("{}: dt against the twin", l.name), &[st.dt], &[want], 1e-6);
        assert!(
            (st.dt as f64 - formula).abs() <= 1e-5 * formula,
            "{}: dt {} against the formula's {formula}",
            l.name,
            st.dt
        );
        assert_eq!((st.umax, st.amax), (umax, amax), "{}: max |u|, max |a|", l.name);
        ctx = Some(gs.ctx);
    }
}

#[test]
fn wall_density_force_and_dt_passes_match_in_a_tank_with_a_gate() {
    neighbour_passes(TANK, 11);
}

/// The kernel is a pipeline constant (common/kernel.wgsl KERNEL) and the cell reach sets the
/// runs: the other two kernels, at the other two reaches, and cells 4 to a support along x and 1
/// along y, and 1 and 3 (the rows' loop bound differs from the runs' width; a loop over too few
/// rows misses neighbours at 1 x 3).
#[test]
fn neighbour_passes_match_with_the_wendland_and_cubic_kernels_at_reach_1_and_3() {
    let reaches = [("wendland-c2", 1, 1, 13), ("cubic", 3, 3, 17), ("wendland-c2", 4, 1, 19), ("quartic", 1, 3, 29)];
    for (kernel, reach, reach_y, seed) in reaches {
        let case = TANK.replace(
            "[numerics]\n",
            &format!("[numerics]\nkernel = \"{kernel}\"\ncell_reach = {reach}\ncell_reach_y = {reach_y}\n"),
        );
        assert!(case.contains(kernel));
        neighbour_passes(&case, seed);
    }
}

/// Walls at any angle (a 30 degree bed, a moving cylinder of 16 sides): the wall pressure, the
/// no-slip mirror and the forces take each wall's direction from its particles.
/// Water under air ([air]: 1.205 kg/m^3 against 1000, one particle in 31 of the other phase,
/// tests/common random_state), the gate accelerating: the wall values with each wall's g - a_w,
/// the hydrostatic density per phase, the continuity and forces of two phases
/// (docs/physics.md section 7).
#[test]
fn wall_density_force_and_dt_passes_match_with_water_and_air() {
    neighbour_passes(&common::two_phase(TANK), 37);
}

#[test]
fn wall_density_force_and_dt_passes_match_against_polygon_walls() {
    neighbour_passes(common::SLOPES, 31);
}

#[test]
fn wall_density_force_and_dt_passes_match_across_a_periodic_seam() {
    neighbour_passes(CHANNEL, 23);
}

#[test]
fn integrators_wrap_flag_time_and_nan_passes_match() {
    let Some(ctx) = context() else { return };
    let (_, prm, ps, motions) = random_state(CHANNEL, 5);
    let n = ps.len();
    let mut rng = Rng(3);
    let acc: Vec<[f32; 2]> = (0..n).map(|_| [rng.sym() * 5.0, rng.sym() * 5.0]).collect();
    let drho: Vec<f32> = (0..n).map(|_| rng.sym() * 50.0).collect();
    let ad: Vec<[f32; 4]> = (0..n).map(|i| [acc[i][0], acc[i][1], drho[i], 0.0]).collect();
    let dt = 2e-4f32;
    let mut g = solver(ctx, prm, &ps, &motions);
    let fields =
        |g: &GpuSolver| -> (Vec<[f32; 4]>, Vec<[f32; 4]>) { (g.read_buffer(bind::PV), g.read_buffer(bind::RPM)) };
    // the fluid by its increments from the state before the step (common::assert_increment);
    // the walls, which the motion places, by their values
    let fluid: Vec<usize> = (0..n).filter(|&i| ps.kind[i] == FLUID).collect();
    let walls: Vec<usize> = (0..n).filter(|&i| ps.kind[i] != FLUID).collect();
    let compare = |what: &str, g: &GpuSolver, c: &Particles| {
        let (pv, rpm) = fields(g);
        let cols = [
            (
                "x",
                col(&pv, 0, n),
                c.pos.iter().map(|x| x[0]).collect::<Vec<_>>(),
                ps.pos.iter().map(|x| x[0]).collect(),
            ),
            ("y", col(&pv, 1, n), c.pos.iter().map(|x| x[1]).collect(), ps.pos.iter().map(|x| x[1]).collect()),
            ("u", col(&pv, 2, n), c.vel.iter().map(|x| x[0]).collect(), ps.vel.iter().map(|x| x[0]).collect()),
            ("v", col(&pv, 3, n), c.vel.iter().map(|x| x[1]).collect(), ps.vel.iter().map(|x| x[1]).collect()),
            ("rho", col(&rpm, 0, n), c.rho.clone(), ps.rho.clone()),
            ("p", col(&rpm, 1, n), c.p.clone(), ps.p.clone()),
        ];
        for (name, gv, cv, x0) in cols {
            let pick = |v: &[f32], set: &[usize]| set.iter().map(|&i| v[i]).collect::<Vec<f32>>();
            let (gf, cf, xf) = (pick(&gv, &fluid), pick(&cv, &fluid), pick(&x0, &fluid));
            common::assert_increment(&format!("{what} fluid {name}"), &gf, &cf, &xf, 1e-4);
            if name != "rho" && name != "p" {
                assert_close(&format!("{what} walls {name}"), &pick(&gv, &walls), &pick(&cv, &walls), 1e-6);
            }
        }
    };
    // the integrators also move the walls (the moving top wall, across the seam): to t_eval, and
    // the corrector to the step's end as time_advance sums it
    let st0 = state_with_time(0.1, dt);
    let move_walls = |c: &mut Particles, t: f32| cpu::gate_motion::gate_motion(&prm, &motions, t, c);
    let t_end = {
        let mut st = st0;
        cpu::time_advance::time_advance(&mut st);
        st.t_eval
    };
    assert!(t_end > st0.t_eval);
    let after = |c: &mut Particles, stage: Stage| {
        move_walls(c, if stage == Stage::Corrector { t_end } else { st0.t_eval });
        assert!(c.pos != ps.pos, "the walls moved");
    };
    integrator_steps(&mut g, &ps, &prm, &ad, st0, &after, &compare);
    // periodic wrap and the out-of-domain flag, on particles pushed across the seam and out
    let mut c = ps.clone();
    for i in (0..n).step_by(13) {
        c.pos[i][0] += if i % 2 == 0 { 0.61 } else { -0.6 };
    }
    for i in (0..n).step_by(101) {
        if c.kind[i] == FLUID {
            c.pos[i][1] = 0.5; // above the domain box
        }
    }
    g.upload(&c);
    g.run_pass("periodic_wrap");
    // the out-of-domain flag is bin_count's first part
    g.run_pass("bin");
    cpu::periodic_wrap::periodic_wrap(&prm, &mut c.pos);
    let flagged = cpu::flag_out::flag_out(&prm, &c.pos, &mut c.kind);
    assert!(flagged > 0);
    let (pv, rpm) = fields(&g);
    assert_close("wrapped x", &col(&pv, 0, n), &c.pos.iter().map(|p| p[0]).collect::<Vec<_>>(), 1e-6);
    let kinds: Vec<u32> = rpm[..n].iter().map(|r| remous::gpu::solver::kind_of_flags(r[3])).collect();
    assert_eq!(kinds, c.kind, "flags");
    assert!(kinds.contains(&OUT));
    assert_eq!(g.state().escaped as usize, flagged);
    // time passes
    let mut st = state_with_time(0.3, 1.7e-4);
    st.t_lo = 3e-9;
    g.write_state(&st);
    for _ in 0..3 {
        g.run_pass("time_advance");
        cpu::time_advance::time_advance(&mut st);
    }
    assert_eq!(g.state(), st, "time_advance");
    // dt_final's variants go on to the step's times: dt_final, then time_half or time_advance
    // (the partials of the time step, which the forces pass writes: the CPU's reduction in the
    // first, zeros in the others)
    g.upload(&ps);
    let mut with_partials: Vec<[f32; 4]> = g.read_buffer(bind::AD);
    with_partials[n..].fill([0.0; 4]);
    let m = cpu::dt_final::dt_reduce(&ps.vel, &acc, &ps.kind, &vec![[0.0; 4]; n]);
    with_partials[n] = [m[0], m[1], m[2], 0.0];
    g.write_buffer(bind::AD, &with_partials);
    let dt0 = st.dt;
    for pass in ["dt_final_half", "dt_final_advance", "dt_final_advance", "dt_final_half"] {
        g.write_state(&st);
        g.run_pass("dt_final");
        let mut want = g.state();
        assert!(want.dt > 0.0 && want.dt != dt0, "dt_final set dt: {want:?}");
        if pass == "dt_final_half" {
            cpu::time_advance::time_half(&mut want);
        } else {
            cpu::time_advance::time_advance(&mut want);
        }
        g.write_state(&st);
        g.run_pass(pass);
        assert_eq!(g.state(), want, "{pass}");
        st = want;
    }
    assert_eq!(st.step, 5, "two dt_final_advance after three time_advance");
    // nan check
    let mut c = ps.clone();
    let k = (0..n).find(|&i| c.kind[i] == FLUID && i > 100).unwrap();
    c.rho[k] = f32::NAN;
    c.vel[k + 3][1] = f32::INFINITY;
    g.upload(&c);
    g.write_state(&state_with_time(0.1, dt));
    g.run_pass("nan_check");
    let want = cpu::nan_check::nan_check(&c);
    assert_eq!(g.state().nan, want);
    assert_eq!(want >> 28, 2, "velocity is reported before density");
}

/// With two phases the integrators' p is each particle's on its phase's equation of state (the
/// CPU twin: the integrators, then cpu::phase::phase_eos), each phase held to its own increments.
#[test]
fn integrators_take_each_phases_equation_of_state() {
    let Some(ctx) = context() else { return };
    let (_, prm, ps, motions) = random_state(&common::two_phase(TANK), 41);
    let ph = remous::phase::Phases::of_params(&prm).expect("two phases");
    let n = ps.len();
    let mut rng = Rng(9);
    let acc: Vec<[f32; 2]> = (0..n).map(|_| [rng.sym() * 5.0, rng.sym() * 5.0]).collect();
    // d rho/dt of each particle about its own density, 1 % over 0.2 ms at most
    let drho: Vec<f32> = (0..n).map(|i| rng.sym() * 50.0 * ps.rho[i]).collect();
    let ad: Vec<[f32; 4]> = (0..n).map(|i| [acc[i][0], acc[i][1], drho[i], 0.0]).collect();
    let dt = 2e-4f32;
    let mut g = solver(ctx, prm, &ps, &motions);
    let phase = |k: u32| (0..n).filter(|&i| ps.kind[i] == FLUID && ps.phase[i] == k).collect::<Vec<usize>>();
    let sets = [("water", phase(WATER)), ("air", phase(AIR))];
    assert!(sets.iter().all(|s| s.1.len() > 100), "particles of each phase");
    let compare = |what: &str, g: &GpuSolver, c: &Particles| {
        let rpm: Vec<[f32; 4]> = g.read_buffer(bind::RPM);
        for (name, set) in &sets {
            let of = |v: &[f32]| set.iter().map(|&i| v[i]).collect::<Vec<f32>>();
            for (k, field, cv, x0) in [(0, "rho", &c.rho, &ps.rho), (1, "p", &c.p, &ps.p)] {
                let label = format!("{what} {name} {field}");
                common::assert_increment(&label, &of(&col(&rpm, k, n)), &of(cv), &of(x0), 1e-4);
            }
        }
    };
    let after = |c: &mut Particles, _: Stage| remous::cpu::phase::phase_eos(&ph, c);
    integrator_steps(&mut g, &ps, &prm, &ad, state_with_time(0.1, dt), &after, &compare);
}

/// Which integrator update [`integrator_steps`] has just made.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Stage {
    Euler,
    Predictor,
    Corrector,
}

/// The integrators on both sides from `ps` with the rates `ad` (acceleration, d rho/dt) over
/// st0's dt: symplectic Euler's two halves, then the predictor and the corrector from a fresh
/// upload. `after` finishes the CPU side of each update (its walls moved, its phases' p),
/// `compare` holds the GPU's state against it.
fn integrator_steps(
    g: &mut GpuSolver,
    ps: &Particles,
    prm: &SimParams,
    ad: &[[f32; 4]],
    st0: GpuState,
    after: &dyn Fn(&mut Particles, Stage),
    compare: &dyn Fn(&str, &GpuSolver, &Particles),
) {
    use remous::cpu::integrate::*;
    let dt = st0.dt;
    let acc: Vec<[f32; 2]> = ad.iter().map(|a| [a[0], a[1]]).collect();
    let drho: Vec<f32> = ad.iter().map(|a| a[2]).collect();
    let (acc, drho) = (acc.as_slice(), drho.as_slice());
    let mut c = ps.clone();
    g.upload(ps);
    g.write_buffer(bind::AD, ad);
    g.write_state(&st0);
    g.run_pass("integrate_euler_velocity");
    g.run_pass("integrate_euler_position");
    integrate_euler_velocity(dt, &c.kind, acc, &mut c.vel);
    integrate_euler_position(prm, dt, drho, &mut c);
    after(&mut c, Stage::Euler);
    compare("symplectic Euler", g, &c);
    let mut c = ps.clone();
    g.upload(ps);
    g.run_pass("integrate_predictor");
    let (vel_n, rho_n) = (c.vel.clone(), c.rho.clone());
    integrate_predictor(prm, dt, acc, drho, &mut c);
    after(&mut c, Stage::Predictor);
    compare("predictor", g, &c);
    g.run_pass("integrate_corrector");
    integrate_corrector(prm, dt, acc, drho, (&vel_n, &rho_n), &mut c);
    after(&mut c, Stage::Corrector);
    compare("corrector", g, &c);
}

#[test]
fn a_run_too_large_for_the_adapter_is_refused_with_the_count_that_fits() {
    let Some(mut ctx) = context() else { return };
    let (_, prm, ps, motions) = random_state(TANK, 1);
    // pretend the adapter allows 16 KiB per storage binding: 512 particles (uw holds two vec4
    // per particle)
    ctx.limits.max_storage_buffer_binding_size = 16 * 1024;
    let err = match GpuSolver::with_context(ctx, prm, &ps, &motions, Integrator::Symplectic, laminar()) {
        Ok(_) => panic!("a too-large run started"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("at most about 512 particles would fit"), "{err}");
}

/// small_u32 and index_u32 (common/params.wgsl), which the shaders use in place of u32(f32)
/// (lavapipe converts one lane at a time), equal Rust's `as u32` on integers: at the ends of
/// their ranges and at random in them.
#[test]
fn the_shaders_float_to_integer_conversions_are_exact() {
    let Some(ctx) = context() else { return };
    let mut xs: Vec<f32> = vec![0.0, 1.0, 2.0, 3.0, 8388606.0, 8388607.0, 8388608.0, 8388609.0, 16777214.0, 16777215.0];
    let mut rng = Rng(7);
    xs.extend((0..4000).map(|_| (rng.f() * 16777216.0).floor().min(16777215.0)));
    let src = format!(
        "{}\n{}",
        remous::gpu::shaders::resolve_includes(remous::gpu::shaders::common("common/params.wgsl").unwrap()),
        r#"
@group(0) @binding(0) var<storage, read> xin: array<f32>;
@group(0) @binding(1) var<storage, read_write> out: array<vec2<u32>>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) g: vec3<u32>) {
    let i = g.x;
    if (i >= arrayLength(&xin)) {
        return;
    }
    let x = xin[i];
    out[i] = vec2<u32>(index_u32(x), select(0xffffffffu, small_u32(x), x < 8388608.0));
}
"#
    );
    use wgpu::util::DeviceExt;
    let dev = &ctx.device;
    let module = dev.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(src.into()),
    });
    let pipeline = dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: None,
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let input = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: bytemuck::cast_slice(&xs),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = 8 * xs.len() as u64;
    let output = dev.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let staging = dev.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bg = dev.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
        ],
    });
    let mut enc = dev.create_command_encoder(&Default::default());
    {
        let mut cp = enc.begin_compute_pass(&Default::default());
        cp.set_pipeline(&pipeline);
        cp.set_bind_group(0, &bg, &[]);
        cp.dispatch_workgroups((xs.len() as u32).div_ceil(64), 1, 1);
    }
    enc.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
    ctx.queue.submit([enc.finish()]);
    staging.slice(..).map_async(wgpu::MapMode::Read, |r| r.unwrap());
    dev.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let got: Vec<[u32; 2]> = bytemuck::cast_slice(&staging.slice(..).get_mapped_range().unwrap()).to_vec();
    for (x, g) in xs.iter().zip(&got) {
        assert_eq!(g[0], *x as u32, "index_u32({x})");
        let small = if *x < 8388608.0 { *x as u32 } else { u32::MAX };
        assert_eq!(g[1], small, "small_u32({x})");
    }
}

#[test]
fn a_grid_wider_than_the_shaders_index_is_refused() {
    let Some(ctx) = context() else { return };
    let (_, mut prm, ps, motions) = random_state(TANK, 1);
    prm.ncell[0] = 1 << 23;
    let err = match GpuSolver::with_context(ctx, prm, &ps, &motions, Integrator::Symplectic, laminar()) {
        Ok(_) => panic!("a grid of 2^23 columns was taken"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("8388608 x"), "{err}");
}

/// The reorder of the particle arrays (bin_reorder for every field, then bin_cells) equals its
/// CPU twin exactly on the binned particles, and the particles outside the cells (which follow
/// in the GPU's atomic order) as a set; afterwards the cell list is the identity, a fresh
/// binning of the reordered state (inside a cell by input index) gives the same on both paths,
/// and p0.z holds a permutation of the input indices.
#[test]
fn reorder_into_cell_order_is_exact() {
    let Some(_ctx) = context() else { return };
    for (src, seed) in [(TANK, 11u64), (CHANNEL, 12)] {
        let (_, prm, mut ps, motions) = random_state(src, seed);
        let n = ps.len();
        // some particles outside every cell
        let mut out = 0;
        for i in (5..n).step_by(97) {
            if ps.kind[i] == FLUID {
                ps.kind[i] = OUT;
                out += 1;
            }
        }
        assert!(out > 3);
        let mut cp = laminar();
        cp.kind = remous::case::ClosureKind::KEpsilon;
        let mut g = GpuSolver::with_context(GpuContext::new().unwrap(), prm, &ps, &motions, Integrator::Symplectic, cp)
            .unwrap();
        let mut rng = Rng(seed + 100);
        let mut nu_k: Vec<[f32; 4]> = (0..n).map(|_| [rng.f(), rng.f(), rng.f(), rng.f()]).collect();
        g.write_buffer(bind::NU_K, &nu_k);
        g.run_pass("bin");
        g.run_pass("reorder");
        let pv: Vec<[f32; 4]> = g.read_buffer(bind::PV);
        let rpm: Vec<[f32; 4]> = g.read_buffer(bind::RPM);
        let p0: Vec<[f32; 4]> = g.read_buffer(bind::P0);
        let gk: Vec<[f32; 4]> = g.read_buffer(bind::NU_K);
        let gcell: Vec<u32> = g.read_buffer(bind::CELL);
        let gsorted: Vec<u32> = g.read_buffer(bind::SORTED);

        // the CPU twin on the same input
        let mut grid = Grid::default();
        bin(&prm, &ps.pos, &ps.kind, &mut grid);
        let mut id: Vec<u32> = (0..n as u32).collect();
        cpu::bin::bin_reorder_particles(&grid.sorted, &mut ps);
        cpu::bin::bin_reorder(&grid.sorted, &mut id, &mut vec![]);
        cpu::bin::bin_reorder(&grid.sorted, &mut nu_k, &mut vec![]);
        cpu::bin::bin_cells(&prm, &ps.pos, &ps.kind, &mut grid);

        let binned = grid.start[prm.n_cells as usize] as usize;
        let moved = (0..n).filter(|&i| id[i] as usize != i).count();
        assert!(moved > n / 4, "the input order is far from cell order ({moved} of {n} particles move)");
        assert_eq!(n - binned, out, "the particles outside every cell follow the binned ones");
        for i in 0..binned {
            assert_eq!(p0[i][2], id[i] as f32, "input index of slot {i}");
            assert_eq!([pv[i][0], pv[i][1]], ps.pos[i], "position of slot {i}");
            assert_eq!([pv[i][2], pv[i][3]], ps.vel[i], "velocity of slot {i}");
            assert_eq!(rpm[i][0], ps.rho[i], "density of slot {i}");
            assert_eq!(gk[i], nu_k[i], "k, eps of slot {i}");
        }
        let mut gtail: Vec<u32> = p0[binned..n].iter().map(|q| q[2] as u32).collect();
        gtail.sort_unstable();
        assert_eq!(gtail, id[binned..].to_vec(), "the particles outside every cell");
        for i in binned..n {
            let j = p0[i][2] as usize;
            let c = id.iter().position(|&k| k as usize == j).unwrap();
            assert_eq!(gk[i], nu_k[c], "k, eps of particle {j} outside the cells");
            assert_eq!(remous::gpu::solver::kind_of_flags(rpm[i][3]), OUT);
        }
        let mut ids: Vec<u32> = p0[..n].iter().map(|q| q[2] as u32).collect();
        ids.sort_unstable();
        assert_eq!(ids, (0..n as u32).collect::<Vec<_>>(), "the input indices are a permutation");
        assert_eq!(&gcell[..n], &grid.cell[..], "cells after the reorder");
        assert_eq!(&gsorted[..n], &(0..n as u32).collect::<Vec<_>>()[..], "the cell list is the identity");
        assert_eq!(&grid.sorted[..], &gsorted[..n], "CPU cell list");
        // the reordered state is in cell order: binning it again changes nothing
        // (inside a cell by input index, on both paths)
        let mut slot = vec![0u32; n];
        id.iter().enumerate().for_each(|(i, &j)| slot[j as usize] = i as u32);
        let mut again = Grid::default();
        cpu::bin::bin_reordered(&prm, &ps.pos, &ps.kind, &slot, &mut again);
        assert_eq!(&again.sorted[..binned], &grid.sorted[..binned]);
        assert_eq!(again.cell, grid.cell);
        // the scatter by input index gives what the sort inside cells by input index gives
        let mut by_slot = Grid::default();
        bin(&prm, &ps.pos, &ps.kind, &mut by_slot);
        cpu::bin::bin_sort_cells(&by_slot.start, &id, &mut by_slot.sorted);
        assert_eq!(&by_slot.sorted[..binned], &again.sorted[..binned]);
        g.run_pass("bin");
        let gagain: Vec<u32> = g.read_buffer(bind::SORTED);
        assert_eq!(&gagain[..binned], &grid.sorted[..binned], "GPU binning of the reordered state");
        // and the snapshot goes back to the input order
        let back = g.download();
        let (_, _, orig, _) = random_state(src, seed);
        assert_eq!(back.pos, orig.pos, "download in the input order");
    }
}

/// gate_motion with a top speed (the acceleration ending at 1.5 m/s) against its twin, before,
/// across and after the top speed and the stop.
#[test]
fn gate_motion_with_a_top_speed_matches_its_twin() {
    let Some(ctx) = context() else { return };
    let src = TANK.replace(
        "motion = { start_s = 0.0, velocity_m_s = [0.0, 0.5], acceleration_m_s2 = [0.0, 2.0], stop_after_m = 1.0 }",
        "motion = { start_s = 0.03125, velocity_m_s = [0.0, 0.0], acceleration_m_s2 = [0.0, 20.0], top_speed_m_s = 1.5, stop_after_m = 0.3 }",
    );
    assert_ne!(src, TANK, "the tank's gate motion is not the one this test replaces");
    let (_, prm, mut ps, motions) = random_state(&src, 11);
    assert!(motions[0].t_top < 1.0, "no top speed in the motion");
    let n = ps.len();
    let mut g = solver(ctx, prm, &ps, &motions);
    for t in [0.02f32, 0.07, 0.2, 0.4] {
        g.write_state(&state_with_time(t, 1e-4));
        g.run_pass("gate_motion");
        cpu::gate_motion::gate_motion(&prm, &motions, t, &mut ps);
        let pv: Vec<[f32; 4]> = g.read_buffer(bind::PV);
        assert_close(
            &format!("t = {t}: gate y"),
            &col(&pv, 1, n),
            &ps.pos.iter().map(|p| p[1]).collect::<Vec<_>>(),
            1e-6,
        );
        assert_close(
            &format!("t = {t}: gate v"),
            &col(&pv, 3, n),
            &ps.vel.iter().map(|p| p[1]).collect::<Vec<_>>(),
            1e-6,
        );
    }
}
