//! Twin of shaders/dt_reduce.wgsl: the adaptive time step of PHYSICS.md section 2.2,
//! dt = min(C h/(c0 + max|u|), 0.25 sqrt(h/max|a|), 0.125 h^2/max nu, dt_max).

use crate::geometry::FLUID;
use crate::params::SimParams;

/// (dt, max |u|, max |a|) over fluid particles; `nu_max` is the largest total viscosity.
pub fn dt_reduce(
    prm: &SimParams,
    vel: &[[f32; 2]],
    acc: &[[f32; 2]],
    kind: &[u32],
    nu_max: f32,
) -> (f32, f32, f32) {
    let (mut umax2, mut amax2) = (0f32, 0f32);
    for i in 0..vel.len() {
        if kind[i] != FLUID {
            continue;
        }
        let (u, a) = (vel[i], acc[i]);
        umax2 = umax2.max(u[0] * u[0] + u[1] * u[1]);
        amax2 = amax2.max(a[0] * a[0] + a[1] * a[1]);
    }
    let (umax, amax) = (umax2.sqrt(), amax2.sqrt());
    let mut dt = prm.cfl * prm.h / (prm.c0 + umax);
    if amax > 0.0 {
        dt = dt.min(0.25 * (prm.h / amax).sqrt());
    }
    if nu_max > 0.0 {
        dt = dt.min(0.125 * prm.h * prm.h / nu_max);
    }
    (dt.min(prm.dt_max), umax, amax)
}
