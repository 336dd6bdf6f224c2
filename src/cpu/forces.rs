//! Twin of shaders/forces.wgsl: momentum (docs/physics.md section 2), pressure and Morris viscous
//! terms, gravity. du_a/dt = g - sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a w_ab
//!                        - sum_b m_b (2/3)(k_a/rho_a + k_b/rho_b) grad_a w_ab   (k-models)
//!                        + sum_b m_b [(mu_E,a + mu_E,b) . u_ab]/(rho_a rho_b) F_ab,
//! mu_E = rho (nu0 I + nu_iso I + nu_anti J), J = [[0, 1], [-1, 0]] (nu_anti: non-linear model).
//! With a closure it also gives, per particle, the ratio |F_turbulent| / |F_pressure| of the
//! Reynolds-stress force (eddy-viscous part plus the k term) to the pressure force.
//!
//! Wall function, momentum side (k-models with a wall law, docs/physics.md 4.1): fluid particles keep
//! only the wall-normal part (along n) of the viscous (laminar and eddy) terms of their wall
//! neighbours; along the wall, the wall acts on them through the log-law wall stress, spread over the particles within the kernel support of the
//! wall by the gradient of the wall's volume fraction, n = -sum_w V_w grad_a w_aw (on a flat
//! wall, |n| integrates to 1/2 across the fluid side):
//!   a_a += -u*_a^2 (2 |n|) t_a,
//! with t_a the direction of u_a relative to the nearest wall particle, along the wall (normal
//! n/|n|), and u*_a from that speed at y_a (nearest dummy distance less dr/2, at least 0.1 dr) by
//! the case's law (src/cpu/wall_function.rs). Summed over the fluid this is rho u*^2 per unit
//! wall length. Pressure and k terms of wall pairs are kept. Without it, no-slip terms with
//! nu0 + nu_T hold the flow far below the log law (measured on cases/open_channel.toml).

use super::velocity_gradient::gradient_term;
use super::wall_function::{along_wall, friction_velocity, wall_function};
use super::Grid;
use crate::cpu::closure::ClosureParams;
use crate::geometry::{FLUID, OUT, WALL};
use crate::params::SimParams;
use rayon::prelude::*;

/// The closure's state as forces reads it: per particle (nu_iso, nu_anti, k, eps), and whether
/// the (2/3) rho k pressure applies (the k-models).
#[derive(Clone, Copy)]
pub struct Turbulence<'a> {
    pub nu_k: &'a [[f32; 4]],
    pub k_term: bool,
    /// The non-linear model's antisymmetric eddy viscosity nu_anti (0 in the other closures).
    pub nonlinear: bool,
    /// Wall law for the wall stress: (code 0 smooth / 1 rough, k_s); None: no-slip walls.
    pub wall_law: Option<(u32, f32)>,
    /// Particle velocities (the wall particles' own, for the relative tangential speed).
    pub vel: &'a [[f32; 2]],
}

/// The continuity equation of [`density_rate`](super::density_rate::density_rate), summed in
/// the forces loop (the predictor-corrector step takes both at the same state).
pub struct Continuity<'a> {
    /// particle velocities (walls: their own), not the viscous-term u_w
    pub vel: &'a [[f32; 2]],
    /// hydrostatic density of each fluid particle (fourtakas diffusion)
    pub rho_h: &'a [f32],
    /// out: d rho/dt, 0 for non-fluid particles
    pub drho: &'a mut [f32],
}

/// What k and eps take from the step's first forces loop (k-models), with the closure state
/// of `Turbulence`:
/// - their diffusion, summed over the fluid and wall neighbours:
///   D_k = sum_b m_b (mu_k,a + mu_k,b)/(rho_a rho_b) (k_a - k_b) F_ab, mu_k = rho (nu0 + nu_T/sigma_k),
///   D_eps likewise with sigma_eps (rho_b a wall's own, also right of a gate). F_ab is the
///   viscous terms' r_ab . grad_a w_ab / (r_ab^2 + eta^2), and 1/sigma the f32 reciprocal
///   that the shaders get (GpuClosure::inv_sigma_k);
/// - with a wall law, the wall function of first-layer particles (src/cpu/wall_function.rs),
///   from the nearest wall particle, wall normal and friction velocity of the wall stress;
/// - for the closures whose eddy viscosity needs no gradient (`ClosureKind::production_in_forces`:
///   one-equation, k-epsilon), the velocity gradient, summed as velocity_gradient sums it (walls
///   with the wall law's slip velocity), and from it the production.
///
/// - with `free_surface_turbulence = "zero"`, div r (as analysis::position_divergence sums it),
///   and on a free-surface particle (div r < 1.5) outside the first layer the floors of k and
///   eps in place of the diffusion.
///
/// Twin of the shaders' prod = (P, D_k, D_eps, 0), or (P, k_w, eps_w, 1) where k and eps are
/// imposed (the wall function of a first-layer particle, or the floors on the free surface;
/// turbulence_update then sets k and eps to them).
pub struct Diffusion<'a> {
    pub cp: &'a ClosureParams,
    /// out: (D_k, D_eps), or the imposed (k, eps) where `first_layer`; 0 for non-fluid particles
    pub d: &'a mut [[f32; 2]],
    /// out: whether k and eps are imposed, by the wall function or at the free surface (false
    /// for non-fluid particles)
    pub first_layer: &'a mut [bool],
    /// out (production_in_forces only, else untouched): the production, 0 for non-fluid particles
    pub production: &'a mut [f32],
}

/// What the forces loop also gives: the twins of the forces pipelines' variants
/// (forces.wgsl with WITH_DENSITY and WITH_TURB_DIFFUSION).
#[derive(Default)]
pub struct Also<'a> {
    pub continuity: Option<Continuity<'a>>,
    pub diffusion: Option<Diffusion<'a>>,
}

/// Acceleration of every fluid particle (0 for the others). `uw` is the viscous-term velocity
/// (the Adami no-slip extrapolation for walls, u for fluid); a fluid particle right of a
/// two-sided wall particle takes that particle's `right` (p, rho, uw) instead. In the same
/// loop over neighbours, what `also` asks for, term for term as the separate sums give it
/// (`Also::default()`: nothing). Diffusion needs `turb`.
#[allow(clippy::too_many_arguments)]
pub fn forces(
    prm: &SimParams,
    grid: &Grid,
    pos: &[[f32; 2]],
    uw: &[[f32; 2]],
    rho: &[f32],
    p: &[f32],
    mass: &[f32],
    kind: &[u32],
    two_sided: &[u32],
    right: &[[f32; 4]],
    turb: Option<Turbulence>,
    also: Also,
    acc: &mut [[f32; 2]],
    ratio: &mut [f32],
) {
    // the loop specialised (monomorphised) to what it sums: the gradient (one-equation,
    // k-epsilon) and nu_anti (nonlinear) cost the other closures nothing
    let in_forces = also.diffusion.as_ref().is_some_and(|d| d.cp.kind.production_in_forces());
    let nonlinear = turb.is_some_and(|t| t.nonlinear);
    match (in_forces, nonlinear) {
        (false, false) => forces_with::<false, false>(
            prm, grid, pos, uw, rho, p, mass, kind, two_sided, right, turb, also, acc, ratio,
        ),
        (true, false) => {
            forces_with::<true, false>(prm, grid, pos, uw, rho, p, mass, kind, two_sided, right, turb, also, acc, ratio)
        }
        (false, true) => {
            forces_with::<false, true>(prm, grid, pos, uw, rho, p, mass, kind, two_sided, right, turb, also, acc, ratio)
        }
        (true, true) => {
            forces_with::<true, true>(prm, grid, pos, uw, rho, p, mass, kind, two_sided, right, turb, also, acc, ratio)
        }
    }
}

/// [`forces`] with IN_FORCES (the gradient and production in the loop) and NONLINEAR (nu_anti)
/// fixed.
#[allow(clippy::too_many_arguments)]
fn forces_with<const IN_FORCES: bool, const NONLINEAR: bool>(
    prm: &SimParams,
    grid: &Grid,
    pos: &[[f32; 2]],
    uw: &[[f32; 2]],
    rho: &[f32],
    p: &[f32],
    mass: &[f32],
    kind: &[u32],
    two_sided: &[u32],
    right: &[[f32; 4]],
    turb: Option<Turbulence>,
    also: Also,
    acc: &mut [[f32; 2]],
    ratio: &mut [f32],
) {
    assert!(also.diffusion.is_none() || turb.is_some(), "k and eps diffusion needs the closure state");
    let cont = also.continuity.as_ref().map(|c| (c.vel, c.rho_h));
    let dcp = also.diffusion.as_ref().map(|d| d.cp);
    // with diffusion and `free_surface_turbulence = "zero"`: div r, to hold k and eps at their
    // floors on free-surface particles
    let surface_zero = dcp.is_some_and(|cp| cp.surface_zero());
    // the velocity gradient and the production in this loop
    let in_forces = IN_FORCES;
    // outputs not asked for go to scratch columns, so that the loop keeps one shape
    let (mut s1, mut s2, mut s3, mut s4) = (vec![], vec![], vec![], vec![]);
    let drho: &mut [f32] = match also.continuity {
        Some(c) => c.drho,
        None => {
            s1.resize(acc.len(), 0.0);
            &mut s1
        }
    };
    let (dturb, first, prod): (&mut [[f32; 2]], &mut [bool], &mut [f32]) = match also.diffusion {
        Some(d) => (d.d, d.first_layer, d.production),
        None => {
            s2.resize(acc.len(), [0.0; 2]);
            s3.resize(acc.len(), false);
            s4.resize(acc.len(), 0.0);
            (&mut s2, &mut s3, &mut s4)
        }
    };
    let k = prm.kernel();
    let zero = [0f32; 4];
    let outs = acc.par_iter_mut().zip(ratio.par_iter_mut()).zip(drho.par_iter_mut()).zip(dturb.par_iter_mut());
    let outs = outs.zip(first.par_iter_mut()).zip(prod.par_iter_mut());
    outs.enumerate().for_each(|(a, (((((out, ratio), drho), dturb), first), prod))| {
        if kind[a] != FLUID {
            *out = [0.0, 0.0];
            *ratio = 0.0;
            *drho = 0.0;
            *dturb = [0.0; 2];
            *first = false;
            if in_forces {
                *prod = 0.0;
            }
            return;
        }
        // continuity sums (velocity term, diffusion term), as in density_rate
        let (mut s, mut d) = (0f32, 0f32);
        let ta = turb.map_or(zero, |t| t.nu_k[a]);
        // k and eps diffusion: mu_k and mu_eps of a, the sums
        let (mut dk, mut de) = (0f32, 0f32);
        let (mk_a, me_a) = dcp.map_or((0.0, 0.0), |cp| {
            (rho[a] * (prm.nu0 + ta[0] * cp.inv_sigma_k()), rho[a] * (prm.nu0 + ta[0] * cp.inv_sigma_eps()))
        });
        // k_a / rho_a of the (2/3) rho k term
        let ka = ta[2] / rho[a];
        let k_term = turb.is_some_and(|t| t.k_term);
        let nonlinear = NONLINEAR;
        let (mut tx, mut ty, mut px, mut py) = (0f32, 0f32, 0f32, 0f32);
        let (ua, ra) = (uw[a], rho[a]);
        let pa = p[a] / (ra * ra);
        let mua = ra * prm.nu0;
        let (mut ax, mut ay) = (prm.gx, prm.gy);
        let law = turb.and_then(|t| t.wall_law);
        let (mut r2min, mut wall_u, mut n) = (f32::MAX, [0f32; 2], [0f32; 2]);
        // viscous terms of wall pairs (laminar, eddy): only their wall-normal part is kept
        let (mut wl, mut we) = ([0f32; 2], [0f32; 2]);
        // the velocity gradient sum (in_forces)
        let mut g = [0f32; 4];
        // div r = -sum_b V_b r_ab . grad_a w_ab (surface_zero), as analysis::position_divergence
        let mut divr = 0f32;
        grid.for_neighbours(prm, pos, a, |b, dx, dy, r2| {
            if b == a || kind[b] == OUT {
                return;
            }
            let gf = k.grad_factor(r2.sqrt());
            let (gx, gy) = (gf * dx, gf * dy);
            let fab = (dx * gx + dy * gy) / (r2 + prm.eta2);
            if surface_zero {
                divr -= mass[b] / rho[b] * gf * r2;
            }
            if let Some((vel, rho_h)) = cont {
                let va = vel[a];
                s += mass[b] * ((va[0] - vel[b][0]) * gx + (va[1] - vel[b][1]) * gy);
                if prm.diffusion != 0 && kind[b] == FLUID {
                    let mut drab = ra - rho[b];
                    if prm.diffusion == 2 {
                        drab -= rho_h[a] - rho_h[b];
                    }
                    d += mass[b] / rho[b] * drab * fab;
                }
            }
            if in_forces {
                // velocity_gradient's sum: b's own u_w (not the right side's); with the wall
                // law, walls take the fluid's extrapolated velocity 2 u_wall - u_w
                let ug = match turb {
                    Some(t) if law.is_some() && kind[b] == WALL => {
                        [2.0 * t.vel[b][0] - uw[b][0], 2.0 * t.vel[b][1] - uw[b][1]]
                    }
                    _ => uw[b],
                };
                let t = gradient_term(mass[b], ua, ug, gx, gy);
                (0..4).for_each(|c| g[c] += t[c]);
            }
            let right_side = two_sided[b] != 0 && dx > 0.0;
            let (pb, rb, ub) = if right_side {
                let r = right[b];
                (r[0], r[1], [r[2], r[3]])
            } else {
                (p[b], rho[b], uw[b])
            };
            let pt = mass[b] * (pa + pb / (rb * rb));
            let vis = mass[b] * (mua + rb * prm.nu0) / (ra * rb) * fab;
            let (ux, uy) = (ua[0] - ub[0], ua[1] - ub[1]);
            let wall_pair = law.is_some() && kind[b] == WALL;
            if wall_pair {
                wl[0] += vis * ux;
                wl[1] += vis * uy;
                let vb = mass[b] / rho[b];
                n[0] -= vb * gx;
                n[1] -= vb * gy;
                if r2 < r2min {
                    r2min = r2;
                    wall_u = turb.map_or([0.0; 2], |t| t.vel[b]);
                }
                ax -= pt * gx;
                ay -= pt * gy;
            } else {
                ax += -pt * gx + vis * ux;
                ay += -pt * gy + vis * uy;
            }
            if let Some(t) = turb {
                let tb = t.nu_k[b];
                // m_b F_ab / (rho_a rho_b) with b's own density (diffusion: also right of a
                // gate), and with the right side's density for the eddy terms
                let c_own = mass[b] / (ra * rho[b]) * fab;
                let c = if right_side { mass[b] / (ra * rb) * fab } else { c_own };
                if let Some(cp) = dcp {
                    let (sk, se) = (cp.inv_sigma_k(), cp.inv_sigma_eps());
                    dk += c_own * (mk_a + rho[b] * (prm.nu0 + tb[0] * sk)) * (ta[2] - tb[2]);
                    de += c_own * (me_a + rho[b] * (prm.nu0 + tb[0] * se)) * (ta[3] - tb[3]);
                }
                let iso = c * (ra * ta[0] + rb * tb[0]);
                // eddy-viscous force, J u = (u_y, -u_x); nu_anti is the non-linear model's only
                let (mut fx, mut fy) = (iso * ux, iso * uy);
                if nonlinear {
                    let anti = c * (ra * ta[1] + rb * tb[1]);
                    (fx, fy) = (iso * ux + anti * uy, iso * uy - anti * ux);
                }
                if wall_pair {
                    we[0] += fx;
                    we[1] += fy;
                    fx = 0.0;
                    fy = 0.0;
                }
                if k_term {
                    let kt = mass[b] * (2.0 / 3.0) * (ka + tb[2] / rb);
                    fx -= kt * gx;
                    fy -= kt * gy;
                }
                tx += fx;
                ty += fy;
                px -= pt * gx;
                py -= pt * gy;
            }
        });
        // with diffusion, the wall function of a first-layer particle: (k_w, eps_w)
        let mut wall_fn = None;
        if let Some((code, k_s)) = law {
            let y = (r2min.sqrt() - 0.5 * prm.dr).max(0.1 * prm.dr);
            let nn = (n[0] * n[0] + n[1] * n[1]).sqrt();
            if r2min < f32::MAX && nn > 0.0 {
                let (nx, ny) = (n[0] / nn, n[1] / nn);
                let (l, e) = (wl[0] * nx + wl[1] * ny, we[0] * nx + we[1] * ny);
                ax += l * nx;
                ay += l * ny;
                tx += e * nx;
                ty += e * ny;
                let [sx, sy] = along_wall([ua[0] - wall_u[0], ua[1] - wall_u[1]], [nx, ny]);
                let u_t = (sx * sx + sy * sy).sqrt();
                // 0 where u_t is 0
                let u_star = friction_velocity(code, k_s, u_t, y, prm.nu0);
                if u_t > 0.0 {
                    let c = u_star * u_star * 2.0 * nn / u_t;
                    tx -= c * sx;
                    ty -= c * sy;
                }
                if let Some(cp) = dcp.filter(|_| y < prm.dr) {
                    wall_fn = Some(wall_function(cp, u_star, y, ta[3]));
                }
            }
        }
        // a free-surface particle (not in the first layer): k and eps held at their floors
        if surface_zero && wall_fn.is_none() && divr < crate::analysis::SURFACE_DIV {
            wall_fn = Some([crate::closure::K_FLOOR, crate::closure::EPS_FLOOR]);
        }
        if turb.is_some() {
            ax += tx;
            ay += ty;
            *ratio = (tx * tx + ty * ty).sqrt() / (px * px + py * py).sqrt().max(1e-30);
        }
        *out = [ax, ay];
        *drho = s + prm.diff_coef * 2.0 * d;
        *dturb = wall_fn.unwrap_or([dk, de]);
        *first = wall_fn.is_some();
        if let Some(cp) = dcp.filter(|_| in_forces) {
            let inv = -1.0 / ra;
            let s = crate::closure::invariants([g[0] * inv, g[1] * inv, g[2] * inv, g[3] * inv]).s;
            *prod = crate::closure::production(cp.production, cp.c_mu, ta[0], ta[2], ta[3], s);
        }
    });
}

/// Twin of shaders/forces_subgroup.wgsl and its variants: forces' sums in forces' order (the
/// shader shares neighbour loads across a subgroup; what it sums is the same).
pub use forces as forces_subgroup;
