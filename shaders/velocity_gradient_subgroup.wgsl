// velocity_gradient for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup: the batched walk of common/subgroup_batch.wgsl
// (subgroup_walk), for which this file gives what one lane loads of a candidate (walk_load: pv,
// rpm, u_w) and the pair on it (walk_take). The pair and what follows the loop are
// velocity_gradient's (common/velocity_gradient_pair.wgsl). Needs the SUBGROUP feature.
// Twin: src/cpu/velocity_gradient.rs velocity_gradient_subgroup (= velocity_gradient)
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/kernel.wgsl"
#include "common/subgroup_batch.wgsl"
#include "common/closure.wgsl"
#include "common/velocity_gradient_pair.wgsl"

// what one lane loads of candidate b for the batch: pv, rpm, and u_w in x0.xy (a fluid
// particle's u_w is its velocity, wall_extrapolation: uw for walls only)
fn walk_load(o: VgOwn, b: u32) -> Candidate {
    var c = no_candidate();
    c.b = b;
    c.pb = pv[b];
    c.rb = rpm[b];
    c.x0 = vec4<f32>(c.pb.zw, 0.0, 0.0);
    if (kind_of(c.rb.w) == WALL) {
        c.x0 = vec4<f32>(uw[b].xy, 0.0, 0.0);
    }
    c.col = batch_column(c.pb.xy);
    return c;
}

fn walk_take(o: VgOwn, c: Candidate, acc: ptr<function, VgAcc>) {
    vg_pair(o, c.b, c.pb, c.rb, c.x0.xy, true, acc);
}

// lane l's particle's gradient (the entry point is common/walk_entry_subgroup.wgsl)
fn walk_lane(l: Lane) {
    let a = l.a;
    let ra4 = rpm[a];
    let fluid = l.on && kind_of(ra4.w) == FLUID;
    let o = vg_own(a, ra4.x);
    var acc = vg_acc();
    subgroup_walk(o, fluid, o.pa.xy, l, &acc);
    if (!l.on) {
        return;
    }
    if (!fluid) {
        grad[a] = vec4<f32>(0.0);
        return;
    }
    vg_finish(o, ra4.x, acc);
}

#include "common/walk_entry_subgroup.wgsl"
