//! Twin of the time-step reduction: its first stage, which the forces pass writes per workgroup
//! (shaders/common/dt_partial.wgsl), and dt_final.wgsl: the adaptive time step of docs/physics.md
//! section 2.2, dt = min(C h/(c0 + max|u|), 0.25 sqrt(h/max|a|), 0.125 h^2/max nu, dt_max).

use crate::geometry::FLUID;
use crate::layout::SimParams;

/// First stage: (max |u|^2, max |a|^2, max |nu_iso| + |nu_anti|) over the fluid particles of a
/// range; `nu_k` holds (nu_iso, nu_anti, k, eps) per particle.
pub fn dt_reduce(vel: &[[f32; 2]], acc: &[[f32; 2]], kind: &[u32], nu_k: &[[f32; 4]]) -> [f32; 3] {
    let (mut u2, mut a2, mut nt) = (0f32, 0f32, 0f32);
    for i in 0..vel.len() {
        if kind[i] != FLUID {
            continue;
        }
        let (u, a) = (vel[i], acc[i]);
        u2 = u2.max(u[0] * u[0] + u[1] * u[1]);
        a2 = a2.max(a[0] * a[0] + a[1] * a[1]);
        nt = nt.max(nu_k[i][0].abs() + nu_k[i][1].abs());
    }
    [u2, a2, nt]
}

/// Second stage: reduce the partials and form dt, capped by `remaining` (time to the next
/// output); 0 once that is reached. The viscous limit takes the larger of prm.nu_max and
/// nu0 + max eddy viscosity / sigma_min (sigma_min = min(sigma_k, sigma_eps, 1), the k and eps
/// diffusivities). Returns (dt, max|u|, max|a|).
pub fn dt_final(prm: &SimParams, partials: &[[f32; 3]], remaining: f32, t_out: f32, sigma_min: f32) -> (f32, f32, f32) {
    let (mut u2, mut a2, mut nt) = (0f32, 0f32, 0f32);
    for p in partials {
        u2 = u2.max(p[0]);
        a2 = a2.max(p[1]);
        nt = nt.max(p[2]);
    }
    let (umax, amax) = (u2.sqrt(), a2.sqrt());
    let mut dt = prm.cfl * prm.h / (prm.c0 + umax);
    if amax > 0.0 {
        dt = dt.min(0.25 * (prm.h / amax).sqrt());
    }
    let nu = prm.nu_max.max(prm.nu0 + nt / sigma_min);
    if nu > 0.0 {
        dt = dt.min(0.125 * prm.h * prm.h / nu);
    }
    dt = dt.min(prm.dt_max);
    if remaining <= 1e-9 * t_out.max(1.0) {
        dt = 0.0;
    } else {
        dt = dt.min(remaining);
    }
    (dt, umax, amax)
}

/// The uncapped step of the current state (both stages over all particles).
pub fn dt_step(
    prm: &SimParams,
    vel: &[[f32; 2]],
    acc: &[[f32; 2]],
    kind: &[u32],
    nu_k: &[[f32; 4]],
    sigma_min: f32,
) -> f32 {
    dt_final(prm, &[dt_reduce(vel, acc, kind, nu_k)], f32::MAX, 1.0, sigma_min).0
}
