//! `mixing-length` (docs/physics.md 4b, the paper's eq. 4): nu_T = L_m^2 S.

use super::{ClosureOut, Invariants};

pub fn mixing_length(inv: Invariants, l_m: f32) -> ClosureOut {
    let nu = l_m * l_m * inv.s;
    ClosureOut { nu_iso: nu, production: nu * inv.s * inv.s, ..Default::default() }
}
