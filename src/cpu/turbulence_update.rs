//! k and eps updated from production, dissipation and diffusion. The diffusion terms D_k, D_eps
//! are summed in the forces loop (src/cpu/forces.rs, `Diffusion`). The free surface gets no
//! condition (the paper's choice).

use crate::cpu::closure::ClosureParams;
use crate::geometry::FLUID;
use rayon::prelude::*;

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
