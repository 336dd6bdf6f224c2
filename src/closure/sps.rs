//! The sub-particle-scale (SPS) closure of Dalrymple and Rogers (2006), as DualSPHysics and
//! GPUSPH offer it (docs/physics.md 4g): Smagorinsky's eddy viscosity nu_T = (C_s dr)^2 S and
//! the isotropic part of the SPS stress, -(2/3) C_I dr^2 S^2 delta_ij, which enters the momentum
//! equation as the k-models' (2/3) rho k does, with k = C_I dr^2 S^2 algebraic (not
//! transported).

use super::{entry, ClosureKind, ClosureOut, Constants, Damping, Entry, Invariants, Length};

pub const ENTRY: Entry = Entry {
    needs_gradient: true,
    k_algebraic: true,
    length: Length::Filter,
    damping: Damping::LengthSquared,
    keys: &["c_s", "c_i", "filter_width_m"],
    ..entry(ClosureKind::Sps, "sps", "CLOSURE_SPS", Some("closure_sps"), eval)
};

fn eval(c: &Constants, inv: Invariants, _: f32, _: f32) -> ClosureOut {
    sps(inv, c.l_m, c.c_i_dr2)
}


/// (C_s dr)^2 S, C_I dr^2 S^2 as k, production nu_T S^2; `l_s` = C_s dr, `c_i_dr2` = C_I dr^2.
pub fn sps(inv: Invariants, l_s: f32, c_i_dr2: f32) -> ClosureOut {
    let nu = l_s * l_s * inv.s;
    ClosureOut { nu_iso: nu, nu_anti: 0.0, production: nu * inv.s * inv.s, eps: 0.0, k: c_i_dr2 * inv.s * inv.s }
}
