// density_rate for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup: the batched walk of common/subgroup_batch.wgsl
// (subgroup_walk), for which this file gives what one lane loads of a candidate (walk_load: pv,
// rpm with m_b / rho_b, the hydrostatic density) and the pair on it (walk_take). The pair is
// density_rate's (common/density_pair.wgsl). Needs the SUBGROUP feature.
// Twin: src/cpu/density_rate.rs density_rate_subgroup (= density_rate)
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/kernel.wgsl"
#include "common/density_pair.wgsl"
#include "common/subgroup_batch.wgsl"

// b's hydrostatic density, which dr_pair reads for a fluid neighbour with Fourtakas diffusion
fn rh_of(b: u32, rb: vec4<f32>) -> f32 {
    if (DIFFUSION == 2u && kind_of(rb.w) == FLUID) {
        return uw[b].z;
    }
    return 0.0;
}

// what one lane loads of candidate b for the batch: pv, rpm with m_b / rho_b in place of p_b
// (common/density_pair.wgsl), and the hydrostatic density in x0.x
fn walk_load(o: DrOwn, b: u32) -> Candidate {
    var c = no_candidate();
    c.b = b;
    c.pb = pv[b];
    c.rb = rpm[b];
    c.x0.x = rh_of(b, c.rb);
    c.rb.y = c.rb.z / c.rb.x;
    c.col = batch_column(c.pb.xy);
    return c;
}

fn walk_take(o: DrOwn, c: Candidate, acc: ptr<function, vec2<f32>>) {
    dr_pair(o, c.b, c.pb, c.rb, c.x0.x, true, acc);
}

// lane l's particle's d rho/dt (the entry point is common/walk_entry_subgroup.wgsl)
fn walk_lane(l: Lane) {
    let a = l.a;
    let ra4 = rpm[a];
    let o = DrOwn(a, pv[a], ra4.x, uw[a].z, phase_of(ra4.w));
    let fluid = l.on && kind_of(ra4.w) == FLUID;
    var acc = vec2<f32>(0.0);
    subgroup_walk(o, fluid, o.pa.xy, l, &acc);
    if (l.on) {
        if (fluid) {
            ad[a].z = acc.x + prm.diff_coef * 2.0 * acc.y;
        } else {
            ad[a].z = 0.0;
        }
    }
}

#include "common/walk_entry_subgroup.wgsl"
