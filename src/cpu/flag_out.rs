//! Twin of the out-of-domain flag, the first part of shaders/bin_count.wgsl: fluid particles that leave the domain box are flagged OUT and
//! excluded from every later pass. A non-finite position is left alone for the NaN check.

use crate::geometry::{FLUID, OUT};
use crate::layout::SimParams;

/// Returns how many particles were flagged by this call.
pub fn flag_out(prm: &SimParams, pos: &[[f32; 2]], kind: &mut [u32]) -> usize {
    let mut n = 0;
    for (p, k) in pos.iter().zip(kind.iter_mut()) {
        if *k != FLUID || !(p[0].is_finite() && p[1].is_finite()) {
            continue;
        }
        let inside = p[0] >= prm.domain_min[0]
            && p[0] <= prm.domain_max[0]
            && p[1] >= prm.domain_min[1]
            && p[1] <= prm.domain_max[1];
        if !inside {
            *k = OUT;
            n += 1;
        }
    }
    n
}
