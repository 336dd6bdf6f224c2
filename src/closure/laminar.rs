//! `laminar`: no closure, the molecular viscosity only (docs/physics.md 4).

use super::{entry, ClosureKind, ClosureOut, Constants, Damping, Entry, Invariants};

pub const ENTRY: Entry =
    Entry { damping: Damping::None, ..entry(ClosureKind::Laminar, "laminar", "CLOSURE_LAMINAR", None, eval) };

fn eval(_: &Constants, _: Invariants, _: f32, _: f32) -> ClosureOut {
    ClosureOut::default()
}
