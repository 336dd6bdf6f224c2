//! CPU reference path: one file per shader pass, same names as `shaders/*.wgsl`, same loop
//! structure (a gather over the 3x3 cells around each particle), same f32 formulas.

pub mod bin;
pub mod density_rate;
pub mod dt_reduce;
pub mod flag_out;
pub mod forces;
pub mod gate_motion;
pub mod integrate;
pub mod nan_check;
pub mod periodic_wrap;
pub mod time;
pub mod wall_extrapolation;

mod solver;
pub use solver::CpuSolver;

use crate::params::SimParams;

/// Cell list built by the counting sort of `bin`: particle indices grouped by cell, ascending
/// index inside a cell (deterministic).
#[derive(Clone, Debug, Default)]
pub struct Grid {
    /// Cell of each particle; u32::MAX for particles not binned (out of the domain or flagged).
    pub cell: Vec<u32>,
    /// Exclusive scan of the counts: particles of cell c are sorted[start[c]..start[c + 1]].
    pub start: Vec<u32>,
    pub sorted: Vec<u32>,
}

impl Grid {
    /// Call `f(b, dx, dy, r2)` for every binned particle b with r2 = |r_a - r_b|^2 < R^2
    /// (b = a included, with r2 = 0). (dx, dy) = r_a - r_b, minimum image across a periodic seam.
    #[inline]
    pub fn for_neighbours(&self, prm: &SimParams, pos: &[[f32; 2]], a: usize, mut f: impl FnMut(usize, f32, f32, f32)) {
        let c = self.cell[a];
        if c == u32::MAX {
            return;
        }
        let ncx = prm.ncell[0] as i32;
        let ncy = prm.ncell[1] as i32;
        let cx = (c % prm.ncell[0]) as i32;
        let cy = (c / prm.ncell[0]) as i32;
        let r2max = prm.radius * prm.radius;
        let pa = pos[a];
        let period = prm.period();
        let periodic = prm.periodic != 0;
        for oy in -1..=1 {
            let y = cy + oy;
            if y < 0 || y >= ncy {
                continue;
            }
            for ox in -1..=1 {
                let mut x = cx + ox;
                if periodic {
                    x = (x + ncx) % ncx;
                } else if x < 0 || x >= ncx {
                    continue;
                }
                let cc = (y * ncx + x) as usize;
                let (s, e) = (self.start[cc] as usize, self.start[cc + 1] as usize);
                for &b in &self.sorted[s..e] {
                    let b = b as usize;
                    let pb = pos[b];
                    let mut dx = pa[0] - pb[0];
                    if periodic {
                        dx = min_image(dx, period);
                    }
                    let dy = pa[1] - pb[1];
                    let r2 = dx * dx + dy * dy;
                    if r2 < r2max {
                        f(b, dx, dy, r2);
                    }
                }
            }
        }
    }
}

/// Minimum image of a separation across a periodic seam of length `period`.
#[inline]
pub fn min_image(dx: f32, period: f32) -> f32 {
    if dx > 0.5 * period {
        dx - period
    } else if dx < -0.5 * period {
        dx + period
    } else {
        dx
    }
}
