//! Twin of shaders/nan_check.wgsl: the first non-finite fluid field, as (code << 28) | index
//! with code 1 position, 2 velocity, 3 density, 4 pressure; the smallest wins, u32::MAX if none.

use crate::geometry::{Particles, FLUID};

pub fn nan_check(ps: &Particles) -> u32 {
    let mut best = u32::MAX;
    for i in 0..ps.len() {
        if ps.kind[i] != FLUID {
            continue;
        }
        let bad = |x: f32| !x.is_finite();
        let mut code = 0;
        if bad(ps.p[i]) {
            code = 4;
        }
        if bad(ps.rho[i]) {
            code = 3;
        }
        if bad(ps.vel[i][0]) || bad(ps.vel[i][1]) {
            code = 2;
        }
        if bad(ps.pos[i][0]) || bad(ps.pos[i][1]) {
            code = 1;
        }
        if code != 0 {
            best = best.min((code << 28) | (i as u32).min(0x0fff_ffff));
        }
    }
    best
}

/// The field name of a nan_check code.
pub fn field_name(code: u32) -> &'static str {
    match code >> 28 {
        1 => "position",
        2 => "velocity",
        3 => "density",
        _ => "pressure",
    }
}
