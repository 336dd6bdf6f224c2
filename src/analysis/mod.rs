//! Post-processing at output times: free surface, front position, energy, probes, and the
//! shallow-water (Stoker) reference.

pub mod stoker;

use crate::cpu::Grid;
use crate::geometry::{Particles, FLUID, WALL};
use crate::params::SimParams;
use rayon::prelude::*;

/// Position divergence div r_a = -sum_b V_b r_ab . grad_a w_ab over fluid and wall neighbours
/// (about 2 inside the fluid in 2D). PHYSICS.md counts fluid neighbours only; counting the wall
/// particles too keeps fluid next to a wall from reading as free surface (see README).
pub fn position_divergence(prm: &SimParams, grid: &Grid, ps: &Particles) -> Vec<f32> {
    let k = prm.kernel();
    (0..ps.len())
        .into_par_iter()
        .map(|a| {
            if ps.kind[a] != FLUID {
                return 0.0;
            }
            let mut s = 0f32;
            grid.for_neighbours(prm, &ps.pos, a, |b, dx, dy, r2| {
                if b == a || !(ps.kind[b] == FLUID || ps.kind[b] == WALL) {
                    return;
                }
                let gf = k.grad_factor(r2.sqrt());
                s -= ps.mass[b] / ps.rho[b] * gf * (dx * dx + dy * dy);
            });
            s
        })
        .collect()
}

/// Threshold of the free-surface criterion (Lee et al. 2008).
pub const SURFACE_DIV: f32 = 1.5;

/// Indices of the fluid particles of the largest connected cluster (pairs closer than 1.5 dr),
/// so that splashes and droplets do not count as the bulk.
pub fn bulk_cluster(prm: &SimParams, grid: &Grid, ps: &Particles) -> Vec<bool> {
    let n = ps.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let lim2 = (1.5 * prm.dr) * (1.5 * prm.dr);
    for a in 0..n {
        if ps.kind[a] != FLUID {
            continue;
        }
        let mut nb = vec![];
        grid.for_neighbours(prm, &ps.pos, a, |b, _, _, r2| {
            if b > a && ps.kind[b] == FLUID && r2 < lim2 {
                nb.push(b);
            }
        });
        for b in nb {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                parent[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    let mut size = vec![0usize; n];
    for i in 0..n {
        if ps.kind[i] == FLUID {
            let r = find(&mut parent, i);
            size[r] += 1;
        }
    }
    let root = (0..n).max_by_key(|&i| (size[i], std::cmp::Reverse(i))).unwrap_or(0);
    (0..n).map(|i| ps.kind[i] == FLUID && find(&mut parent, i) == root).collect()
}

/// Front position (PHYSICS.md section 5): on a wet bed of depth d, the largest x of a bulk
/// fluid particle standing more than 1 cm above the layer; on a dry bed the largest x of the
/// bulk. Only x >= x_min counts. None when nothing qualifies.
pub fn front_position(ps: &Particles, bulk: &[bool], layer_depth: Option<f64>, x_min: Option<f64>) -> Option<f64> {
    let ymin = layer_depth.map(|d| d + 0.01);
    let mut best: Option<f64> = None;
    for i in 0..ps.len() {
        if !bulk[i] {
            continue;
        }
        let (x, y) = (ps.pos[i][0] as f64, ps.pos[i][1] as f64);
        if matches!(ymin, Some(m) if y <= m) || matches!(x_min, Some(m) if x < m) {
            continue;
        }
        best = Some(best.map_or(x, |b: f64| b.max(x)));
    }
    best
}

/// Kinetic energy, potential energy (relative to y = 0 along gravity) and mass of the fluid.
pub fn energy(prm: &SimParams, ps: &Particles) -> (f64, f64, f64) {
    let (mut ek, mut ep, mut m) = (0f64, 0f64, 0f64);
    for i in 0..ps.len() {
        if ps.kind[i] != FLUID {
            continue;
        }
        let mi = ps.mass[i] as f64;
        let (u, x) = (ps.vel[i], ps.pos[i]);
        ek += 0.5 * mi * (u[0] as f64 * u[0] as f64 + u[1] as f64 * u[1] as f64);
        ep -= mi * (prm.gx as f64 * x[0] as f64 + prm.gy as f64 * x[1] as f64);
        m += mi;
    }
    (ek, ep, m)
}

/// Shepard-interpolated pressure and velocity of the fluid at a point; None with no fluid
/// within the kernel support.
pub fn probe(prm: &SimParams, ps: &Particles, point: [f64; 2]) -> Option<(f64, [f64; 2])> {
    let k = prm.kernel();
    let (mut sw, mut sp, mut su, mut sv) = (0f64, 0f64, 0f64, 0f64);
    for i in 0..ps.len() {
        if ps.kind[i] != FLUID {
            continue;
        }
        let mut dx = point[0] as f32 - ps.pos[i][0];
        if prm.periodic != 0 {
            dx = crate::cpu::min_image(dx, prm.period());
        }
        let dy = point[1] as f32 - ps.pos[i][1];
        let r = (dx * dx + dy * dy).sqrt();
        if r < prm.radius {
            let w = (k.w(r) * ps.mass[i] / ps.rho[i]) as f64;
            sw += w;
            sp += w * ps.p[i] as f64;
            su += w * ps.vel[i][0] as f64;
            sv += w * ps.vel[i][1] as f64;
        }
    }
    (sw > 0.0).then(|| (sp / sw, [su / sw, sv / sw]))
}
