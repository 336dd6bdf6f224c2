//! Twin of shaders/forces.wgsl: momentum (PHYSICS.md section 2), pressure and Morris viscous
//! terms, gravity. du_a/dt = g - sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a w_ab
//!                        - sum_b m_b (2/3)(k_a/rho_a + k_b/rho_b) grad_a w_ab   (k-models)
//!                        + sum_b m_b [(mu_E,a + mu_E,b) . u_ab]/(rho_a rho_b) F_ab,
//! mu_E = rho (nu0 I + nu_iso I + nu_anti J), J = [[0, 1], [-1, 0]] (nu_anti: non-linear model).
//! With a closure it also gives, per particle, the ratio |F_turbulent| / |F_pressure| of the
//! Reynolds-stress force (eddy-viscous part plus the k term) to the pressure force.

use super::Grid;
use crate::geometry::{FLUID, OUT};
use crate::params::SimParams;
use rayon::prelude::*;

/// The closure's state as forces reads it: per particle (nu_iso, nu_anti, k, eps), and whether
/// the (2/3) rho k pressure applies (the k-models).
#[derive(Clone, Copy)]
pub struct Turbulence<'a> {
    pub nu_k: &'a [[f32; 4]],
    pub k_term: bool,
}

/// Acceleration of every fluid particle (0 for the others). `uw` is the viscous-term velocity
/// (the Adami no-slip extrapolation for walls, u for fluid); a fluid particle right of a
/// two-sided wall particle takes that particle's `right` (p, rho, uw) instead.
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
    acc: &mut [[f32; 2]],
    ratio: &mut [f32],
) {
    let k = prm.kernel();
    let zero = [0f32; 4];
    acc.par_iter_mut().zip(ratio.par_iter_mut()).enumerate().for_each(|(a, (out, ratio))| {
        if kind[a] != FLUID {
            *out = [0.0, 0.0];
            *ratio = 0.0;
            return;
        }
        let ta = turb.map_or(zero, |t| t.nu_k[a]);
        let k_term = turb.is_some_and(|t| t.k_term);
        let (mut tx, mut ty, mut px, mut py) = (0f32, 0f32, 0f32, 0f32);
        let (ua, ra) = (uw[a], rho[a]);
        let pa = p[a] / (ra * ra);
        let mua = ra * prm.nu0;
        let (mut ax, mut ay) = (prm.gx, prm.gy);
        grid.for_neighbours(prm, pos, a, |b, dx, dy, r2| {
            if b == a || kind[b] == OUT {
                return;
            }
            let gf = k.grad_factor(r2.sqrt());
            let (gx, gy) = (gf * dx, gf * dy);
            let (pb, rb, ub) = if two_sided[b] != 0 && dx > 0.0 {
                let r = right[b];
                (r[0], r[1], [r[2], r[3]])
            } else {
                (p[b], rho[b], uw[b])
            };
            let pt = mass[b] * (pa + pb / (rb * rb));
            let fab = (dx * gx + dy * gy) / (r2 + prm.eta2);
            let vis = mass[b] * (mua + rb * prm.nu0) / (ra * rb) * fab;
            let (ux, uy) = (ua[0] - ub[0], ua[1] - ub[1]);
            ax += -pt * gx + vis * ux;
            ay += -pt * gy + vis * uy;
            if let Some(t) = turb {
                let tb = t.nu_k[b];
                let c = mass[b] / (ra * rb) * fab;
                let iso = c * (ra * ta[0] + rb * tb[0]);
                let anti = c * (ra * ta[1] + rb * tb[1]);
                // eddy-viscous force, J u = (u_y, -u_x)
                let (mut fx, mut fy) = (iso * ux + anti * uy, iso * uy - anti * ux);
                if k_term {
                    let kt = mass[b] * (2.0 / 3.0) * (ta[2] / ra + tb[2] / rb);
                    fx -= kt * gx;
                    fy -= kt * gy;
                }
                tx += fx;
                ty += fy;
                px -= pt * gx;
                py -= pt * gy;
            }
        });
        if turb.is_some() {
            ax += tx;
            ay += ty;
            *ratio = (tx * tx + ty * ty).sqrt() / (px * px + py * py).sqrt().max(1e-30);
        }
        *out = [ax, ay];
    });
}
