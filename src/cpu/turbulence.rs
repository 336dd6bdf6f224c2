//! k and eps beyond the closure formula: dummy walls carry the Shepard average of the fluid's
//! (nu_iso, nu_anti, k, eps) (docs/physics.md 4.1; the wall function itself is in wall_function.rs),
//! and k and eps are updated from production, dissipation and diffusion. The diffusion terms
//! D_k, D_eps are summed in the forces loop (src/cpu/forces.rs, `Diffusion`). The free surface
//! gets no condition (the paper's choice).

use super::Grid;
use crate::cpu::closure::ClosureParams;
use crate::geometry::{FLUID, WALL};
use crate::params::SimParams;
use rayon::prelude::*;

/// Walls: Shepard average of the fluid's (nu_iso, nu_anti, k, eps); no fluid near: zeros with
/// the floors for k and eps.
pub fn wall_turbulence(prm: &SimParams, grid: &Grid, pos: &[[f32; 2]], kind: &[u32], nu_k: &mut [[f32; 4]]) {
    let k = prm.kernel();
    let src: &[[f32; 4]] = nu_k;
    let out: Vec<Option<[f32; 4]>> = (0..pos.len())
        .into_par_iter()
        .map(|w| {
            if kind[w] != WALL {
                return None;
            }
            let (mut sw, mut s) = (0f32, [0f32; 4]);
            grid.for_neighbours(prm, pos, w, |f, _, _, r2| {
                if kind[f] == FLUID {
                    let wf = k.w(r2.sqrt());
                    sw += wf;
                    for c in 0..4 {
                        s[c] += wf * src[f][c];
                    }
                }
            });
            Some(if sw > 0.0 {
                [s[0] / sw, s[1] / sw, s[2] / sw, s[3] / sw]
            } else {
                [0.0, 0.0, crate::closure::K_FLOOR, crate::closure::EPS_FLOOR]
            })
        })
        .collect();
    for (i, o) in out.into_iter().enumerate() {
        if let Some(v) = o {
            nu_k[i] = v;
        }
    }
}

/// Positivity-preserving update of k (and eps for the two-equation models) over dt; a
/// first-layer particle takes the wall function's (k_w, eps_w) in `d` instead (the forces loop's
/// `Diffusion`).
pub fn turbulence_update(
    cp: &ClosureParams,
    dt: f32,
    kind: &[u32],
    production: &[f32],
    d: &[[f32; 2]],
    first_layer: &[bool],
    nu_k: &mut [[f32; 4]],
) {
    nu_k.par_iter_mut().enumerate().for_each(|(a, t)| {
        if kind[a] != FLUID {
            return;
        }
        if first_layer[a] {
            t[2] = d[a][0];
            t[3] = d[a][1];
            return;
        }
        let (k, eps) = (t[2], t[3]);
        t[2] = crate::closure::update_k(k, eps, production[a], d[a][0], dt);
        if cp.kind.has_eps() {
            t[3] = crate::closure::update_eps(k, eps, production[a], d[a][1], dt, cp.c_eps1, cp.c_eps2);
        }
    });
}
