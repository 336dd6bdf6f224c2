//! Twin of shaders/wall_extrapolation.wgsl: Adami et al. (2012) dummy-wall pressure and
//! density, and the no-slip velocity used by the viscous term (PHYSICS.md section 3).

use super::Grid;
use crate::cpu::gate_motion::BodyState;
use crate::geometry::{FLUID, NO_BODY, WALL};
use crate::params::SimParams;
use rayon::prelude::*;

/// For every binned wall particle: p_w, rho_w and u_w (viscous-term velocity). For fluid
/// particles u_w = u. A wall particle with no fluid neighbour keeps p = 0, rho = rho0 and
/// u_w = its own velocity.
#[allow(clippy::too_many_arguments)]
pub fn wall_extrapolation(
    prm: &SimParams,
    grid: &Grid,
    bodies: &[BodyState],
    pos: &[[f32; 2]],
    vel: &[[f32; 2]],
    kind: &[u32],
    body: &[u32],
    p: &mut [f32],
    rho: &mut [f32],
    uw: &mut [[f32; 2]],
) {
    let k = prm.kernel();
    let (p_in, rho_in): (&[f32], &[f32]) = (p, rho);
    let out: Vec<Option<(f32, f32, [f32; 2])>> = (0..pos.len())
        .into_par_iter()
        .map(|w| {
            if kind[w] != WALL {
                return None;
            }
            let acc = if body[w] == NO_BODY { [0.0, 0.0] } else { bodies[body[w] as usize].acc };
            let (gx, gy) = (prm.gx - acc[0], prm.gy - acc[1]);
            let (mut sw, mut spw, mut srx, mut sry, mut sux, mut suy) = (0f32, 0f32, 0f32, 0f32, 0f32, 0f32);
            grid.for_neighbours(prm, pos, w, |f, dx, dy, r2| {
                if kind[f] != FLUID {
                    return;
                }
                let wf = k.w(r2.sqrt());
                sw += wf;
                spw += p_in[f] * wf;
                srx += rho_in[f] * dx * wf;
                sry += rho_in[f] * dy * wf;
                sux += vel[f][0] * wf;
                suy += vel[f][1] * wf;
            });
            if sw > 0.0 {
                let pw = (spw + gx * srx + gy * sry) / sw;
                let u = [2.0 * vel[w][0] - sux / sw, 2.0 * vel[w][1] - suy / sw];
                Some((pw, prm.eos_inv(pw), u))
            } else {
                Some((0.0, prm.rho0, vel[w]))
            }
        })
        .collect();
    for (i, o) in out.into_iter().enumerate() {
        match o {
            Some((pw, rw, u)) => {
                p[i] = pw;
                rho[i] = rw;
                uw[i] = u;
            }
            None => uw[i] = vel[i],
        }
    }
}
