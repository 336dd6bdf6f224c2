//! Twin of shaders/periodic_wrap.wgsl: wrap x into the period (all particles, moving walls too).

use crate::layout::SimParams;

pub fn periodic_wrap(prm: &SimParams, pos: &mut [[f32; 2]]) {
    if prm.periodic == 0 {
        return;
    }
    let (x0, l) = (prm.domain_min[0], prm.period());
    for p in pos.iter_mut() {
        if p[0] < x0 || p[0] >= x0 + l {
            let mut x = p[0] - l * ((p[0] - x0) / l).floor();
            if x >= x0 + l {
                x -= l;
            }
            p[0] = x;
        }
    }
}
