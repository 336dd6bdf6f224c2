// Shared declarations. Keep in sync with src/layout.rs (SimParams, GpuState, GpuMotion, the
// kinds): tests/layout.rs compares them.

// The neighbour passes bind the uniform as prm_u and copy it into a private `prm` (and `cp`)
// at main's start: lavapipe reads a uniform's field in a loop as a bounds-checked scalar load
// each time, where a private copy stays in registers.
struct Params {
    h: f32,
    inv_h: f32,
    radius: f32,
    kernel: u32,
    rho0: f32,
    b_eos: f32,
    gamma: f32,
    c0: f32,
    gx: f32,
    gy: f32,
    nu0: f32,
    eta2: f32,
    dr: f32,
    diff_coef: f32,
    diffusion: u32,
    y_ref: f32,
    domain_min: vec2<f32>,
    domain_max: vec2<f32>,
    cell_size: vec2<f32>,
    ncell: vec2<u32>,
    periodic: u32,
    n_particles: u32,
    cfl: f32,
    dt_max: f32,
    n_bodies: u32,
    nu_max: f32,
    n_cells: u32,
    // ClosureKind code: 0 laminar, 1 constant, 2 mixing-length, 3 one-equation, 4 k-epsilon,
    // 5 nonlinear
    closure: u32,
    // cells per support radius along x: a row's run around a cell holds 2 reach + 1 cells
    reach: u32,
    // the kernel's normalisation (src/kernel.rs Kernel::sigma), computed once on the host
    sigma: f32,
    // Wendland C2's gradient constant -5 sigma / h^2 (src/kernel.rs Kernel::grad_c)
    grad_c: f32,
    // cells per support radius along y: neighbour loops visit rows -reach_y..=reach_y
    reach_y: u32,
    // two phases (the pipelines' TWO_PHASE): 1; the air's rho0, Tait B, gamma, nu0 and its
    // artificial viscosity alpha h c0 / 8 (src/phase.rs Phases; the water's are rho0, b_eos,
    // gamma and nu0 above)
    two_phase: u32,
    rho0_air: f32,
    b_air: f32,
    gamma_air: f32,
    nu0_air: f32,
    nu_art: f32,
    _pad: vec2<u32>,
}

// Pipeline constants the host sets from prm (GpuSolver::with_context, with KERNEL of
// kernel.wgsl): prm.periodic, prm.diffusion, prm.closure. A pipeline then carries only its
// case's branches; with the parameters in private memory, a branch on a field of prm is one a
// CPU adapter masks lane by lane.
override PERIODIC: u32 = 0u;
override DIFFUSION: u32 = 0u;
override CLOSURE: u32 = 0u;
// two phases, water and air (prm.two_phase; docs/physics.md section 7): the passes' two-phase
// branches, which a single-phase pipeline does not carry
override TWO_PHASE: bool = false;
// CLOSURE_<NAME> and closure_has_k(), closure_has_eps(), closure_production_in_forces(),
// closure_turbulent(): generated from the closure registry (src/closure/mod.rs)
#include "generated/closure.wgsl"

// Prescribed motion of a moving wall (closed form; t_stop precomputed on the host).
struct Motion {
    start: f32,
    t_stop: f32,
    v0: vec2<f32>,
    a: vec2<f32>,
    // time after the start at which the acceleration ends (the top speed reached)
    t_top: f32,
    _pad: f32,
}

const FLUID: u32 = 0u;
const WALL: u32 = 1u;
const OUT: u32 = 2u;
const NO_BODY: u32 = 0xffffffu;
const NONE: u32 = 0xffffffffu;
// set in cell[i] by the scatter for the one particle of a cell of two or more that sorts it
// (bin_sort_cells, which clears it); cell indices stay below 2^23 (gpu::solver refuses wider
// grids)
const SORTER: u32 = 0x80000000u;

// rpm.w carries the particle's flags as an exactly representable number (not as bits: GPUs
// may flush denormals and canonicalise NaNs): kind + 4 two_sided + 8 (body + 1) + 2^22 phase,
// body + 1 = 0 for a fixed wall or fluid (below 2^19), phase 1 for air. Twin: src/gpu/solver.rs
// flags().
//
// The bits of the flags. small_u32: an integer n in [0, 2^23) is the mantissa of n + 2^23
// exactly, so a bitcast gives u32(n) without an f32 -> u32 conversion, which lavapipe makes one
// scalar, clamped conversion per lane (neighbour loops test a candidate's kind).
fn small_u32(x: f32) -> u32 {
    return bitcast<u32>(x + 8388608.0) & 0x7fffffu;
}
// u32(x) of an integer x in [0, 2^24) (a particle index carried in an f32), in two halves
fn index_u32(x: f32) -> u32 {
    let hi = x >= 8388608.0;
    return small_u32(select(x, x - 8388608.0, hi)) + select(0u, 8388608u, hi);
}
fn flag_bits(flags: f32) -> u32 {
    return small_u32(flags);
}
fn kind_of(flags: f32) -> u32 {
    return flag_bits(flags) & 3u;
}
fn two_sided_of(flags: f32) -> bool {
    return ((flag_bits(flags) >> 2u) & 1u) != 0u;
}
fn body_of(flags: f32) -> u32 {
    let b = (flag_bits(flags) >> 3u) & 0x7ffffu;
    if (b == 0u) {
        return NO_BODY;
    }
    return b - 1u;
}
// the phase of a fluid particle: WATER 0, AIR 1 (src/phase.rs)
const WATER: u32 = 0u;
const AIR: u32 = 1u;
fn phase_of(flags: f32) -> u32 {
    return (flag_bits(flags) >> 22u) & 1u;
}
fn with_kind(flags: f32, k: u32) -> f32 {
    return f32((flag_bits(flags) & ~3u) | k);
}

// Linear index of an invocation in a (possibly 2D) dispatch of workgroups of WG threads.
fn flat_index(wg: vec3<u32>, nwg: vec3<u32>, lid: u32, wg_size: u32) -> u32 {
    return (wg.y * nwg.x + wg.x) * wg_size + lid;
}

// Particles per invocation of the simple per-particle passes (workgroups of 128; = src/gpu/solver.rs
// PER_INVOCATION): through lavapipe each SIMD batch of an invocation's workgroup begins with two
// integer divisions per lane (its local invocation id from the linear one), as much as such a
// pass's own work; four particles share them. Invocation lid of a workgroup takes particles
// lid, lid + 128, lid + 256, lid + 384 of the workgroup's 512 (consecutive lanes, consecutive
// particles, as a GPU wants them).
const PER_INVOCATION: u32 = 4u;

// particle q (0 .. PER_INVOCATION) of invocation lid of workgroup wg, workgroups of 128
fn particle_index(wg: vec3<u32>, nwg: vec3<u32>, lid: u32, q: u32) -> u32 {
    return ((wg.y * nwg.x + wg.x) * PER_INVOCATION + q) * 128u + lid;
}

// Tait's p = B [(rho / rho0)^gamma - 1] (gamma 7 as products) and its inverse, guarded
// against p <= -B (twins: src/params.rs SimParams::eos, eos_inv; src/phase.rs Phases)
fn tait(rho: f32, rho0: f32, b: f32, gamma: f32) -> f32 {
    let x = rho / rho0;
    var xg: f32;
    if (gamma == 7.0) {
        let x2 = x * x;
        xg = x2 * x2 * x2 * x;
    } else {
        xg = pow(x, gamma);
    }
    return b * (xg - 1.0);
}

fn tait_inv(p: f32, rho0: f32, b: f32, gamma: f32) -> f32 {
    return rho0 * pow(max(p / b + 1.0, 1e-3), 1.0 / gamma);
}

// the water's (one phase's)
fn eos(prm: Params, rho: f32) -> f32 {
    return tait(rho, prm.rho0, prm.b_eos, prm.gamma);
}

fn eos_inv(prm: Params, p: f32) -> f32 {
    return tait_inv(p, prm.rho0, prm.b_eos, prm.gamma);
}

fn rho_hydro(prm: Params, y: f32) -> f32 {
    return eos_inv(prm, prm.rho0 * abs(prm.gy) * (prm.y_ref - y));
}

// Two phases (twins: src/phase.rs Phases): a phase's rho0, B, gamma, nu0
fn phase_rho0(prm: Params, ph: u32) -> f32 {
    return select(prm.rho0, prm.rho0_air, ph == AIR);
}
fn phase_nu0(prm: Params, ph: u32) -> f32 {
    return select(prm.nu0, prm.nu0_air, ph == AIR);
}

// p of a particle of phase ph (Phases::eos)
fn eos_phase(prm: Params, ph: u32, rho: f32) -> f32 {
    if (ph == AIR) {
        return tait(rho, prm.rho0_air, prm.b_air, prm.gamma_air);
    }
    return eos(prm, rho);
}

// p of a fluid particle with flags `flags`: on its phase's equation of state with two phases
// (the CPU twin: cpu::phase::phase_eos after the integrator's water p), else on the one
fn eos_of(prm: Params, flags: f32, rho: f32) -> f32 {
    if (TWO_PHASE) {
        return eos_phase(prm, phase_of(flags), rho);
    }
    return eos(prm, rho);
}

// Phases::eos_inv
fn eos_inv_phase(prm: Params, ph: u32, p: f32) -> f32 {
    if (ph == AIR) {
        return tait_inv(p, prm.rho0_air, prm.b_air, prm.gamma_air);
    }
    return eos_inv(prm, p);
}

// Phases::rho_hydro: each phase's own rho0 g (y_ref - y) on its own equation of state
fn rho_hydro_phase(prm: Params, ph: u32, y: f32) -> f32 {
    return eos_inv_phase(prm, ph, phase_rho0(prm, ph) * abs(prm.gy) * (prm.y_ref - y));
}

// Phases::mu_sum: mu_a + mu_b within a phase, 4 mu_a mu_b / (mu_a + mu_b) across the interface
fn mu_sum(mu_a: f32, mu_b: f32, cross: bool) -> f32 {
    if (cross) {
        let s = mu_a + mu_b;
        if (s > 0.0) {
            return 4.0 * mu_a * mu_b / s;
        }
        return 0.0;
    }
    return mu_a + mu_b;
}

fn min_image(dx: f32, period: f32) -> f32 {
    if (dx > 0.5 * period) {
        return dx - period;
    }
    if (dx < -0.5 * period) {
        return dx + period;
    }
    return dx;
}

fn period(prm: Params) -> f32 {
    return prm.domain_max.x - prm.domain_min.x;
}

// Cell of a position, NONE outside the grid (twin: src/cpu/bin.rs cell_of).
fn cell_of(prm: Params, p: vec2<f32>) -> u32 {
    let fx = (p.x - prm.domain_min.x) / prm.cell_size.x;
    let fy = (p.y - prm.domain_min.y) / prm.cell_size.y;
    if (!(fx >= 0.0 && fy >= 0.0)) {
        return NONE;
    }
    // u32(x) saturates like Rust's `as` for large values; clamped below 2^23 (far more cells
    // than a grid has, so such a position is outside it either way) and truncated by floor,
    // small_u32 gives the same cell without lavapipe's scalar conversion per lane
    var cx = small_u32(floor(min(fx, 8388607.0)));
    var cy = small_u32(floor(min(fy, 8388607.0)));
    if (cx == prm.ncell.x && p.x <= prm.domain_max.x) {
        cx = cx - 1u;
    }
    if (cy == prm.ncell.y && p.y <= prm.domain_max.y) {
        cy = cy - 1u;
    }
    if (cx >= prm.ncell.x || cy >= prm.ncell.y) {
        return NONE;
    }
    return cy * prm.ncell.x + cx;
}

// Column and row of cell c (not NONE). Computed once per particle: a division of a value per
// lane is one scalar division per lane on a CPU adapter.
fn cell_xy(prm: Params, c: u32) -> vec2<i32> {
    return vec2<i32>(i32(c % prm.ncell.x), i32(c / prm.ncell.x));
}

// The cells of row oy around cell cxy = cell_xy(c) (columns cx - reach ..= cx + reach) as up to
// two runs of consecutive cells, (first, last + 1) each, (0, 0) when empty; a run's particles are
// sorted[start[first]..start[last + 1]]. Wraps in x when periodic (the grid then has at least
// 2 reach + 1 columns). Twin: src/cpu/mod.rs Grid::row_runs.
fn row_runs(prm: Params, cxy: vec2<i32>, oy: i32) -> array<vec2<u32>, 2> {
    var runs = array<vec2<u32>, 2>(vec2<u32>(0u), vec2<u32>(0u));
    let ncx = i32(prm.ncell.x);
    let ncy = i32(prm.ncell.y);
    let reach = i32(prm.reach);
    let cx = cxy.x;
    let y = cxy.y + oy;
    if (y < 0 || y >= ncy) {
        return runs;
    }
    let row = u32(y * ncx);
    let x0 = cx - reach;
    let x1 = cx + reach;
    if (PERIODIC != 0u && x0 < 0) {
        runs[0] = vec2<u32>(row + u32(ncx + x0), row + u32(ncx));
        runs[1] = vec2<u32>(row, row + u32(x1 + 1));
    } else if (PERIODIC != 0u && x1 >= ncx) {
        runs[0] = vec2<u32>(row + u32(x0), row + u32(ncx));
        runs[1] = vec2<u32>(row, row + u32(x1 + 1 - ncx));
    } else {
        runs[0] = vec2<u32>(row + u32(max(x0, 0)), row + u32(min(x1, ncx - 1) + 1));
    }
    return runs;
}

// r_a - r_b with the minimum image across a periodic seam.
fn separation(prm: Params, pa: vec2<f32>, pb: vec2<f32>) -> vec2<f32> {
    var dx = pa.x - pb.x;
    if (PERIODIC != 0u) {
        dx = min_image(dx, period(prm));
    }
    return vec2<f32>(dx, pa.y - pb.y);
}

// Displacement, velocity and acceleration of a moving wall at time t (twin: gate_motion.rs).
fn motion_at(m: Motion, t: f32) -> array<vec2<f32>, 3> {
    if (t <= m.start) {
        return array<vec2<f32>, 3>(vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0));
    }
    let tau = min(t, m.t_stop) - m.start;
    if (tau > m.t_top) {
        // at the top speed since t_top
        let ta = m.t_top;
        let v = m.v0 + m.a * ta;
        let dt = m.v0 * ta + 0.5 * m.a * ta * ta + v * (tau - ta);
        if (t >= m.t_stop) {
            return array<vec2<f32>, 3>(dt, vec2<f32>(0.0), vec2<f32>(0.0));
        }
        return array<vec2<f32>, 3>(dt, v, vec2<f32>(0.0));
    }
    let d = m.v0 * tau + 0.5 * m.a * tau * tau;
    if (t >= m.t_stop) {
        return array<vec2<f32>, 3>(d, vec2<f32>(0.0), vec2<f32>(0.0));
    }
    return array<vec2<f32>, 3>(d, m.v0 + m.a * tau, m.a);
}
