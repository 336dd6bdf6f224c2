//! k and eps updated from production, dissipation and diffusion. The diffusion terms D_k, D_eps
//! are summed in the forces loop (src/cpu/forces.rs, `Diffusion`). The free surface gets no
//! condition (the paper's choice).

use crate::cpu::closure::ClosureParams;
use crate::geometry::FLUID;
use rayon::prelude::*;

/// What the update of k and eps reads besides them.
#[derive(Clone, Copy)]
pub struct Sources<'a> {
    /// The production P of each particle.
    pub production: &'a [f32],
    /// The velocity gradient (read where the closure's C_eps1 varies, `Entry::eps_source`).
    pub grad: &'a [[f32; 4]],
    /// D_k and D_eps, or a first-layer particle's wall-function k and eps.
    pub d: &'a [[f32; 2]],
    pub first_layer: &'a [bool],
}

/// Positivity-preserving update of k (and eps for the two-equation models) over dt, with the
/// closure's C_eps1 from the velocity gradient `grad` where it varies (RNG k-epsilon); a
/// first-layer particle takes the wall function's (k_w, eps_w) in `d` instead (the forces loop's
/// `Diffusion`). Twin of shaders/turbulence_update.wgsl.
pub fn turbulence_update(cp: &ClosureParams, dt: f32, kind: &[u32], src: Sources, nu_k: &mut [[f32; 4]]) {
    let Sources { production, grad, d, first_layer } = src;
    let (has_eps, eps_source) = (cp.kind.has_eps(), cp.kind.entry().eps_source.is_some());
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
        if has_eps {
            // the closure's C_eps1 where it varies (its gradient's S), else the constant
            let c1 = if eps_source { cp.c_eps1_at(grad[a], k, eps) } else { cp.c_eps1 };
            t[3] = crate::closure::update_eps(k, eps, production[a], d[a][1], dt, c1, cp.c_eps2);
        }
    });
}
