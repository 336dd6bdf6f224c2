//! `mixing-length` (docs/physics.md 4b, the paper's eq. 4): nu_T = L_m^2 S.

use super::{entry, ClosureKind, ClosureOut, Constants, Damping, Entry, Invariants, Length};

pub const ENTRY: Entry = Entry {
    needs_gradient: true,
    length: Length::Mixing,
    damping: Damping::LengthSquared,
    ..entry(ClosureKind::MixingLength, "mixing-length", "CLOSURE_MIXING_LENGTH", Some("closure_mixing_length"), eval)
};

fn eval(c: &Constants, inv: Invariants, _: f32, _: f32) -> ClosureOut {
    mixing_length(inv, c.l_m)
}


pub fn mixing_length(inv: Invariants, l_m: f32) -> ClosureOut {
    let nu = l_m * l_m * inv.s;
    ClosureOut { nu_iso: nu, production: nu * inv.s * inv.s, ..Default::default() }
}
