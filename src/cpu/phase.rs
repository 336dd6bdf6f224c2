//! Twins of the two-phase passes (docs/physics.md section 7): each fluid particle's pressure on
//! its phase's equation of state after an integrator's update, and the walls' values of two
//! phases after wall_extrapolation. The phases' constants are crate::phase's.

use super::gate_motion::body_acc;
use crate::geometry::{Particles, FLUID, WALL};
use crate::layout::{GpuMotion, SimParams};
use crate::phase::Phases;

/// Twin of the two-phase equation of state after an integrator's update: p of every fluid
/// particle from its density on its phase's equation of state (the integrators' p is water's).
pub fn phase_eos(ph: &Phases, ps: &mut Particles) {
    let Particles { kind, rho, p, phase, .. } = ps;
    for i in 0..rho.len() {
        if kind[i] == FLUID {
            p[i] = ph.eos(phase[i], rho[i]);
        }
    }
}

/// What [`phase_walls`] writes.
pub struct PhaseWalls<'a> {
    /// fourtakas: each fluid particle's hydrostatic density
    pub rho_h: &'a mut [f32],
    /// g - a_w of each wall particle at time t (0 for fluid)
    pub wall_g: &'a mut [[f32; 2]],
}

/// Twin of the two-phase wall values after wall_extrapolation (shaders/common/wall_pair.wgsl
/// with TWO_PHASE): each wall particle's g - a_w at time t, and (fourtakas) each fluid
/// particle's hydrostatic density on its own phase's equation of state. The walls' densities
/// stay wall_extrapolation's, from their pressures on water's equation of state.
pub fn phase_walls(ph: &Phases, prm: &SimParams, (motions, t): (&[GpuMotion], f32), ps: &Particles, out: PhaseWalls) {
    let PhaseWalls { rho_h, wall_g } = out;
    let Particles { kind, phase, pos, body, .. } = ps;
    for i in 0..kind.len() {
        if kind[i] == WALL {
            let a = body_acc(motions, body[i], t);
            wall_g[i] = [prm.gx - a[0], prm.gy - a[1]];
        } else {
            wall_g[i] = [0.0; 2];
            if prm.diffusion == 2 {
                rho_h[i] = ph.rho_hydro(phase[i], prm.gy, prm.y_ref, pos[i][1]);
            }
        }
    }
}
