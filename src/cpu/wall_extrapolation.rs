//! Twin of shaders/wall_extrapolation.wgsl: Adami et al. (2012) dummy-wall pressure and
//! density, and the no-slip velocity used by the viscous term (docs/physics.md section 3).
//!
//! p_w = [sum_f p_f w_wf + (g - a_w) . sum_f rho_f r_wf w_wf] / sum_f w_wf, rho_w = EOS^-1(p_w),
//! u_w = 2 u_wall - sum_f u_f w_wf / sum_f w_wf. A gate particle (two-sided) sums the fluid on
//! its left (x_f <= x_w) and on its right (x_f > x_w) separately, so the pressures of the two
//! faces of a thin plate do not mix; a fluid particle then sees the value of its own side.

use super::Grid;
use crate::cpu::gate_motion::body_acc;
use crate::geometry::{Particles, FLUID, WALL};
use crate::layout::GpuMotion;
use crate::layout::SimParams;
use rayon::prelude::*;

/// Per-side sums.
#[derive(Clone, Copy, Default)]
struct Sums {
    w: f32,
    pw: f32,
    rx: f32,
    ry: f32,
    ux: f32,
    uy: f32,
}

impl Sums {
    /// (p_w, rho_w, u_w); a side with no fluid keeps p = 0, rho = rho0, u_w = u_wall.
    fn finish(&self, prm: &SimParams, g: [f32; 2], u_wall: [f32; 2]) -> [f32; 4] {
        if self.w > 0.0 {
            let pw = (self.pw + g[0] * self.rx + g[1] * self.ry) / self.w;
            [pw, prm.eos_inv(pw), 2.0 * u_wall[0] - self.ux / self.w, 2.0 * u_wall[1] - self.uy / self.w]
        } else {
            [0.0, prm.rho0, u_wall[0], u_wall[1]]
        }
    }
}

/// The wall values written by [`wall_extrapolation`] besides the walls' p and rho.
pub struct WallValues<'a> {
    pub uw: &'a mut [[f32; 2]],
    pub right: &'a mut [[f32; 4]],
    pub rho_h: &'a mut [f32],
}

/// For every binned wall particle: p, rho and uw (left or only side) and `right` =
/// (p, rho, uw_x, uw_y) of the right side (a copy of the left for one-sided walls). For fluid
/// particles uw = u, and `rho_h` their hydrostatic density (fourtakas diffusion; 0 otherwise);
/// their `right` is left as it is (the forces read the right side of two-sided walls only).
pub fn wall_extrapolation(
    prm: &SimParams,
    grid: &Grid,
    motions: &[GpuMotion],
    t: f32,
    ps: &mut Particles,
    out: WallValues,
) {
    let WallValues { uw, right, rho_h } = out;
    let (pos, vel, kind, body, two_sided) = (&ps.pos, &ps.vel, &ps.kind, &ps.body, &ps.two_sided);
    let (p, rho) = (&mut ps.p, &mut ps.rho);
    let k = prm.kernel();
    let (p_in, rho_in): (&[f32], &[f32]) = (p, rho);
    let out: Vec<Option<([f32; 4], [f32; 4])>> = (0..pos.len())
        .into_par_iter()
        .map(|w| {
            if kind[w] != WALL {
                return None;
            }
            let acc = body_acc(motions, body[w], t);
            let g = [prm.gx - acc[0], prm.gy - acc[1]];
            let split = two_sided[w] != 0;
            let mut s = [Sums::default(); 2];
            grid.for_neighbours(prm, pos, w, |f, dx, dy, r2| {
                if kind[f] != FLUID {
                    return;
                }
                let side = (split && dx < 0.0) as usize;
                let wf = k.w(r2.sqrt());
                let t = &mut s[side];
                t.w += wf;
                t.pw += p_in[f] * wf;
                t.rx += rho_in[f] * dx * wf;
                t.ry += rho_in[f] * dy * wf;
                t.ux += vel[f][0] * wf;
                t.uy += vel[f][1] * wf;
            });
            let left = s[0].finish(prm, g, vel[w]);
            let rt = if split { s[1].finish(prm, g, vel[w]) } else { left };
            Some((left, rt))
        })
        .collect();
    for (i, o) in out.into_iter().enumerate() {
        match o {
            Some((l, r)) => {
                p[i] = l[0];
                rho[i] = l[1];
                uw[i] = [l[2], l[3]];
                right[i] = r;
            }
            None => {
                uw[i] = vel[i];
                rho_h[i] = if prm.diffusion == 2 { prm.rho_hydro(pos[i][1]) } else { 0.0 };
            }
        }
    }
}

/// Twin of shaders/wall_extrapolation_subgroup.wgsl: wall_extrapolation's sums in its order (the
/// shader shares neighbour loads across a subgroup; what it sums is the same).
pub use wall_extrapolation as wall_extrapolation_subgroup;
