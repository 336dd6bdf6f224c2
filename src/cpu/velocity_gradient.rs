//! Velocity gradient (PHYSICS.md section 4, the paper's eq. 5, SPARTACUS gradvit.f), over fluid
//! and wall neighbours (walls with their no-slip velocity u_w):
//! (G_a)_ij = du_i/dx_j = -(1/rho_a) sum_b m_b (u_a - u_b)_i (grad_a w_ab)_j.
//! With the momentum wall function (k-models with a wall law, see src/cpu/forces.rs) the walls
//! take the fluid's extrapolated velocity 2 u_wall - u_w (the Adami Shepard average) instead:
//! the no-slip mirror would put a shear of u/(y) into the second and third layers, whose
//! production then drives k there to several times the log-law equilibrium.
//! With a wall law the same loop gathers what the log-law wall function needs (the nearest
//! wall particle, the wall normal) and applies it to k and eps (src/cpu/wall_function.rs).
//! Twin of shaders/velocity_gradient.wgsl.

use super::wall_function::wall_function;
use super::Grid;
use crate::cpu::closure::ClosureParams;
use crate::geometry::{FLUID, WALL};
use crate::params::SimParams;
use rayon::prelude::*;

/// The wall law of a k-model run: walls enter the gradient with the fluid's extrapolated
/// velocity, and first-layer fluid particles get the wall function's k and eps in `nu_k`.
pub struct WallLaw<'a> {
    pub cp: &'a ClosureParams,
    /// particle velocities (the walls' own)
    pub vel: &'a [[f32; 2]],
    pub nu_k: &'a mut [[f32; 4]],
}

/// [G11, G12, G21, G22] of every fluid particle (zeros elsewhere).
#[allow(clippy::too_many_arguments)]
pub fn velocity_gradient(
    prm: &SimParams,
    grid: &Grid,
    pos: &[[f32; 2]],
    uw: &[[f32; 2]],
    rho: &[f32],
    mass: &[f32],
    kind: &[u32],
    wall: Option<WallLaw>,
    grad: &mut [[f32; 4]],
) {
    let k = prm.kernel();
    // the wall function applies where the closure has a wall law (the k-models)
    let (law, nu_k) = match wall {
        Some(w) => (Some((w.cp, w.vel, w.cp.wall_law())), Some(w.nu_k)),
        None => (None, None),
    };
    // without a wall law, a scratch column keeps one loop shape
    let mut scratch = vec![];
    let nu_k: &mut [[f32; 4]] = match nu_k {
        Some(n) => n,
        None => {
            scratch.resize(grad.len(), [0.0; 4]);
            &mut scratch
        }
    };
    grad.par_iter_mut().zip(nu_k.par_iter_mut()).enumerate().for_each(|(a, (out, t))| {
        *out = [0.0; 4];
        if kind[a] != FLUID {
            return;
        }
        let ua = uw[a];
        let mut g = [0f32; 4];
        // wall function: nearest wall particle, its velocity, the wall normal
        let (mut r2min, mut wall_u, mut n) = (f32::MAX, [0f32; 2], [0f32; 2]);
        grid.for_neighbours(prm, pos, a, |b, dx, dy, r2| {
            if b == a || !(kind[b] == FLUID || kind[b] == WALL) {
                return;
            }
            let gf = k.grad_factor(r2.sqrt());
            let (gx, gy) = (gf * dx, gf * dy);
            let ub = match law {
                Some((_, vel, _)) if kind[b] == WALL => {
                    n[0] -= gf * dx;
                    n[1] -= gf * dy;
                    if r2 < r2min {
                        r2min = r2;
                        wall_u = vel[b];
                    }
                    [2.0 * vel[b][0] - uw[b][0], 2.0 * vel[b][1] - uw[b][1]]
                }
                _ => uw[b],
            };
            let (du, dv) = (ua[0] - ub[0], ua[1] - ub[1]);
            g[0] += mass[b] * du * gx;
            g[1] += mass[b] * du * gy;
            g[2] += mass[b] * dv * gx;
            g[3] += mass[b] * dv * gy;
        });
        let inv = -1.0 / rho[a];
        *out = [g[0] * inv, g[1] * inv, g[2] * inv, g[3] * inv];
        if let Some((cp, vel, Some(code_ks))) = law {
            wall_function(prm, cp, code_ks, vel[a], r2min, wall_u, n, t);
        }
    });
}

/// Twin of shaders/velocity_gradient_subgroup.wgsl: velocity_gradient's sums in its order, and
/// its wall function (the shader shares neighbour loads across a subgroup; what it sums is the
/// same).
#[allow(clippy::too_many_arguments)]
pub fn velocity_gradient_subgroup(
    prm: &SimParams,
    grid: &Grid,
    pos: &[[f32; 2]],
    uw: &[[f32; 2]],
    rho: &[f32],
    mass: &[f32],
    kind: &[u32],
    wall: Option<WallLaw>,
    grad: &mut [[f32; 4]],
) {
    velocity_gradient(prm, grid, pos, uw, rho, mass, kind, wall, grad)
}
