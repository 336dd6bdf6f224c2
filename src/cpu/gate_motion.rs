//! Twin of shaders/gate_motion.wgsl: moving walls follow their prescribed motion,
//! pos = pos0 + displacement(t) (closed form), vel = velocity(t).

use crate::case::Motion;
use crate::geometry::{NO_BODY, WALL};
use crate::params::SimParams;

/// Per-body displacement, velocity and acceleration at time t, in f32 as the shaders get them.
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct BodyState {
    pub disp: [f32; 2],
    pub vel: [f32; 2],
    pub acc: [f32; 2],
    pub _pad: [f32; 2],
}

pub fn body_states(motions: &[Motion], t: f64) -> Vec<BodyState> {
    motions
        .iter()
        .map(|m| {
            let (d, v) = m.at(t);
            let moving = v[0] != 0.0 || v[1] != 0.0;
            let a = if moving && t >= m.start_s {
                m.acceleration_m_s2
            } else {
                [0.0, 0.0]
            };
            BodyState {
                disp: [d[0] as f32, d[1] as f32],
                vel: [v[0] as f32, v[1] as f32],
                acc: [a[0] as f32, a[1] as f32],
                _pad: [0.0; 2],
            }
        })
        .collect()
}

pub fn gate_motion(
    prm: &SimParams,
    bodies: &[BodyState],
    pos0: &[[f32; 2]],
    kind: &[u32],
    body: &[u32],
    pos: &mut [[f32; 2]],
    vel: &mut [[f32; 2]],
) {
    for i in 0..pos.len() {
        if kind[i] != WALL || body[i] == NO_BODY {
            continue;
        }
        let b = bodies[body[i] as usize];
        let mut x = pos0[i][0] + b.disp[0];
        if prm.periodic != 0 {
            let (x0, l) = (prm.domain_min[0], prm.period());
            x -= l * ((x - x0) / l).floor();
        }
        pos[i] = [x, pos0[i][1] + b.disp[1]];
        vel[i] = b.vel;
    }
}
