//! `constant` (docs/physics.md 4a): nu_T the same everywhere and always.

use super::ClosureOut;

pub fn constant(nu_t: f32) -> ClosureOut {
    ClosureOut { nu_iso: nu_t, ..Default::default() }
}
