//! Twin of shaders/forces.wgsl: momentum (PHYSICS.md section 2), pressure and Morris viscous
//! terms, gravity. du_a/dt = g - sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a w_ab
//!                        + sum_b m_b (mu_a + mu_b)/(rho_a rho_b) F_ab u_ab, mu = rho nu0.

use super::Grid;
use crate::geometry::{FLUID, OUT};
use crate::params::SimParams;
use rayon::prelude::*;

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
    acc: &mut [[f32; 2]],
) {
    let k = prm.kernel();
    acc.par_iter_mut().enumerate().for_each(|(a, out)| {
        if kind[a] != FLUID {
            *out = [0.0, 0.0];
            return;
        }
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
            ax += -pt * gx + vis * (ua[0] - ub[0]);
            ay += -pt * gy + vis * (ua[1] - ub[1]);
        });
        *out = [ax, ay];
    });
}
