//! The distance to the wall and the wall's friction velocity of every fluid particle, for the
//! eddy viscosity damped towards walls (`closure.wall = "damped"`, docs/physics.md 4.1). Twin of
//! shaders/wall_distance.wgsl.
//!
//! Over the wall neighbours of fluid particle a (within the kernel support): the nearest wall
//! particle w, y = max(|r_aw| - dr/2, 0.1 dr) as the wall function takes it, the wall normal
//! n = -sum_w V_w grad_a w_aw, u_t the speed of u_a - u_w along the wall (normal n/|n|; the
//! whole relative speed where n is 0), and u* from u_t at y by the smooth log law
//! (src/cpu/wall_function.rs; the rough law where the case has it). Out: (y, u*), or
//! (-1, 0) where no wall particle is within the support; (0, 0) off the fluid.
//! [`crate::closure::wall_damping`] turns them into the factor on nu_T.

use super::wall_function::{along_wall, friction_velocity};
use super::Grid;
use crate::cpu::closure::ClosureParams;
use crate::geometry::{Particles, FLUID, WALL};
use crate::layout::SimParams;
use rayon::prelude::*;

pub use crate::closure::A_PLUS;

/// (y, u*) of every fluid particle, see the module's text.
pub fn wall_distance(prm: &SimParams, grid: &Grid, ps: &Particles, cp: &ClosureParams, out: &mut [[f32; 2]]) {
    let (pos, vel, rho, mass, kind) = (&ps.pos, &ps.vel, &ps.rho, &ps.mass, &ps.kind);
    let k = prm.kernel();
    // the law of the case's wall function; smooth where it has none
    let code = match cp.wall_function_code() {
        2 => 0,
        c => c,
    };
    out.par_iter_mut().enumerate().for_each(|(a, o)| {
        *o = [0.0; 2];
        if kind[a] != FLUID {
            return;
        }
        let mut r2min = f32::MAX;
        let mut wall_u = [0f32; 2];
        let mut n = [0f32; 2];
        grid.for_neighbours(prm, pos, a, |b, dx, dy, r2| {
            if b == a || kind[b] != WALL {
                return;
            }
            let gf = k.grad_factor(r2.sqrt());
            let vb = mass[b] / rho[b];
            n[0] -= vb * gf * dx;
            n[1] -= vb * gf * dy;
            if r2 < r2min {
                r2min = r2;
                wall_u = vel[b];
            }
        });
        if r2min == f32::MAX {
            *o = [-1.0, 0.0];
            return;
        }
        let y = (r2min.sqrt() - 0.5 * prm.dr).max(0.1 * prm.dr);
        let rel = [vel[a][0] - wall_u[0], vel[a][1] - wall_u[1]];
        let nn = (n[0] * n[0] + n[1] * n[1]).sqrt();
        let s = if nn > 0.0 { along_wall(rel, [n[0] / nn, n[1] / nn]) } else { rel };
        let u_t = (s[0] * s[0] + s[1] * s[1]).sqrt();
        *o = [y, friction_velocity(code, cp.k_s, u_t, y, prm.nu0)];
    });
}
