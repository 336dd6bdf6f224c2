//! Twin of shaders/gate_motion.wgsl and of the wall motion inside the integrators
//! (shaders/common/move_wall.wgsl): moving walls follow their prescribed motion,
//! pos = pos0 + displacement(t), vel = velocity(t), in closed form from the motion's start,
//! stop time, initial velocity, acceleration and the time its top speed is reached (f32, as the
//! shader computes it).

use crate::case::Motion;
use crate::geometry::{Particles, NO_BODY, WALL};
use crate::layout::SimParams;

use crate::layout::GpuMotion;

impl GpuMotion {
    pub fn from_case(m: &Motion) -> GpuMotion {
        let t_stop = m.stop_time();
        GpuMotion {
            start: m.start_s as f32,
            t_stop: if t_stop.is_finite() { t_stop as f32 } else { f32::MAX },
            v0: [m.velocity_m_s[0] as f32, m.velocity_m_s[1] as f32],
            a: [m.acceleration_m_s2[0] as f32, m.acceleration_m_s2[1] as f32],
            t_top: if m.top_time().is_finite() { m.top_time() as f32 } else { f32::MAX },
            _pad: 0.0,
        }
    }

    /// (displacement, velocity, acceleration) at time t.
    #[inline]
    pub fn at(&self, t: f32) -> [[f32; 2]; 3] {
        if t <= self.start {
            return [[0.0; 2]; 3];
        }
        let tau = t.min(self.t_stop) - self.start;
        if tau > self.t_top {
            // at the top speed since t_top
            let ta = self.t_top;
            let v = [self.v0[0] + self.a[0] * ta, self.v0[1] + self.a[1] * ta];
            let d = [0, 1].map(|i| self.v0[i] * ta + 0.5 * self.a[i] * ta * ta + v[i] * (tau - ta));
            if t >= self.t_stop {
                return [d, [0.0; 2], [0.0; 2]];
            }
            return [d, v, [0.0; 2]];
        }
        let d = [self.v0[0] * tau + 0.5 * self.a[0] * tau * tau, self.v0[1] * tau + 0.5 * self.a[1] * tau * tau];
        if t >= self.t_stop {
            return [d, [0.0; 2], [0.0; 2]];
        }
        [d, [self.v0[0] + self.a[0] * tau, self.v0[1] + self.a[1] * tau], self.a]
    }
}

/// Acceleration of a wall particle's body at time t (zero for fixed walls).
#[inline]
pub fn body_acc(motions: &[GpuMotion], body: u32, t: f32) -> [f32; 2] {
    if body == NO_BODY {
        [0.0, 0.0]
    } else {
        motions[body as usize].at(t)[2]
    }
}

pub fn gate_motion(prm: &SimParams, motions: &[GpuMotion], t: f32, ps: &mut Particles) {
    let Particles { pos0, kind, body, pos, vel, .. } = ps;
    for i in 0..pos.len() {
        if kind[i] != WALL || body[i] == NO_BODY {
            continue;
        }
        let [d, v, _] = motions[body[i] as usize].at(t);
        let mut x = pos0[i][0] + d[0];
        if prm.periodic != 0 {
            let (x0, l) = (prm.domain_min[0], prm.period());
            x -= l * ((x - x0) / l).floor();
        }
        pos[i] = [x, pos0[i][1] + d[1]];
        vel[i] = v;
    }
}
