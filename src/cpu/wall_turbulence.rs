//! Dummy walls carry the Shepard average of the fluid's (nu_iso, nu_anti, k, eps)
//! (docs/physics.md 4.1; the wall function itself is in wall_function.rs).

use super::Grid;
use crate::geometry::{FLUID, WALL};
use crate::layout::SimParams;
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
