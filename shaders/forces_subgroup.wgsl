// forces for CPU adapters (lavapipe): the same sums in the same order, with the neighbour
// loads shared by a subgroup: the batched walk of common/subgroup_batch.wgsl (subgroup_walk),
// for which this file gives what one lane loads of a candidate (walk_load: pv, rpm, uw, the
// right side uw[n + b], and with a closure nu_k, its divisions done) and the pair on it
// (walk_take). The pair is common/forces_pair.wgsl, as in forces.wgsl, and so are the overrides
// and their pipelines (suffix _subgroup). Needs the SUBGROUP feature.
// The partials of the time step one per subgroup (common/dt_partial_subgroup.wgsl), with the
// same maxima as forces.wgsl's one per workgroup. Twin: src/cpu/forces.rs
// forces_subgroup (= forces), and dt_reduce.rs dt_reduce for the partials
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/subgroup_batch.wgsl"
#include "common/closure.wgsl"
#include "common/dt_partial_subgroup.wgsl"
#include "common/forces_pair.wgsl"

// b's data beyond pv and rpm, loaded only where forces_pair reads it: uw[b] for a wall (its
// velocity) or, with the continuity equation and Fourtakas diffusion, for every candidate (its
// hydrostatic density); the right side for a two-sided wall. A load a lane skips costs a CPU
// adapter a mask test, a load it makes about ten instructions per component.
fn nb_of(b: u32, rb: vec4<f32>, turb: bool) -> FNb {
    var tb = vec4<f32>(0.0);
    if (turb) {
        tb = nu_k[b];
    }
    var uwb = vec4<f32>(0.0);
    if (kind_of(rb.w) == WALL || (WITH_DENSITY && DIFFUSION == 2u)) {
        uwb = uw[b];
    }
    var right = vec4<f32>(0.0);
    if (two_sided_of(rb.w)) {
        right = uw[prm.n_particles + b];
    }
    return FNb(uwb, right, tb);
}

// b's own divisions, done once by the lane that loaded b (FNb in common/forces_pair.wgsl)
fn candidate_terms(rb: ptr<function, vec4<f32>>, nb: ptr<function, FNb>) {
    // two phases: none; the pairs read p_b undivided, and a wall's uw.zw (its g - a_w)
    if (TWO_PHASE) {
        return;
    }
    let r = *rb;
    if ((WITH_DENSITY && DIFFUSION != 0u) || closure_k_term() || cp.wall_law == 1u) {
        (*nb).uwb.w = r.z / r.x;
    }
    (*rb).y = r.y / (r.x * r.x);
    if (two_sided_of(r.w)) {
        let s = (*nb).right;
        (*nb).right.x = s.x / (s.y * s.y);
    }
}

// what one lane loads of candidate b for the batch: pv, rpm and FNb's three vectors in x0..x2,
// its own divisions done (nb_of, candidate_terms)
fn walk_load(o: FOwn, b: u32) -> Candidate {
    var c = no_candidate();
    c.b = b;
    c.pb = pv[b];
    var rb = rpm[b];
    var nb = nb_of(b, rb, o.turb);
    candidate_terms(&rb, &nb);
    c.rb = rb;
    c.x0 = nb.uwb;
    c.x1 = nb.right;
    c.x2 = nb.tb;
    c.col = batch_column(c.pb.xy);
    return c;
}

fn walk_take(o: FOwn, c: Candidate, acc: ptr<function, FAcc>) {
    forces_pair(o, c.b, c.pb, c.rb, FNb(c.x0, c.x1, c.x2), true, acc);
}

// lane l's particle's forces, and the subgroup's partial of the time step
// (common/dt_partial_subgroup.wgsl; the entry point is common/walk_entry_subgroup.wgsl)
fn walk_lane(l: Lane) {
    let a = l.a;
    let ra4 = rpm[a];
    let fluid = l.on && kind_of(ra4.w) == FLUID;
    let o = forces_own(a, ra4);
    var acc = forces_acc();
    subgroup_walk(o, fluid, o.pa.xy, l, &acc);
    var m = vec3<f32>(0.0);
    if (l.on) {
        if (fluid) {
            m = forces_finish(o, acc);
        } else {
            forces_not_fluid(a);
        }
    }
    dt_partial_subgroup(l.wg, l.nwg, l.sg_index, l.lane, m);
}

#include "common/walk_entry_subgroup.wgsl"
