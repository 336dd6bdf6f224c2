//! `constant` (docs/physics.md 4a): nu_T the same everywhere and always.

use super::{entry, ClosureKind, ClosureOut, Constants, Entry, Invariants};

pub const ENTRY: Entry = Entry {
    keys: &["nu_t_m2_s"],
    ..entry(ClosureKind::Constant, "constant", "CLOSURE_CONSTANT", Some("closure_constant"), eval)
};

fn eval(c: &Constants, _: Invariants, _: f32, _: f32) -> ClosureOut {
    constant(c.nu_t)
}


pub fn constant(nu_t: f32) -> ClosureOut {
    ClosureOut { nu_iso: nu_t, ..Default::default() }
}
