// wall_extrapolation for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup: the batched walk of common/subgroup_batch.wgsl
// (subgroup_walk) over the wall lanes, for which this file gives what one lane loads of a
// candidate (walk_load: a fluid one's pv and rpm; a wall candidate, which no wall sums, is given
// no column) and the pair on it (walk_take). The pair and what follows the loop are
// wall_extrapolation's (common/wall_pair.wgsl). Needs the SUBGROUP feature.
// Twin: src/cpu/wall_extrapolation.rs wall_extrapolation_subgroup (= wall_extrapolation)
#include "common/params.wgsl"
#include "common/state.wgsl"
#include "common/kernel.wgsl"
#include "common/wall_pair.wgsl"
#include "common/subgroup_batch.wgsl"

// candidate j of a batch, from the lane that loaded it; kept when its column cb is in the
// lane's reach [cx0, cx1]
// what one lane loads of candidate f for the batch: pv and rpm of a fluid particle (no other
// candidate is taken)
fn walk_load(o: WallOwn, f: u32) -> Candidate {
    var c = no_candidate();
    let r = rpm[f];
    if (kind_of(r.w) == FLUID) {
        c.pb = pv[f];
        c.rb = r;
        c.col = batch_column(c.pb.xy);
    }
    return c;
}

fn walk_take(o: WallOwn, c: Candidate, acc: ptr<function, WallAcc>) {
    wall_pair(o, c.pb, c.rb.xy, acc);
}

// lane l's particle w: a wall's values, a fluid particle's hydrostatic density (the entry point
// is common/walk_entry_subgroup.wgsl)
fn walk_lane(l: Lane) {
    let w = l.a;
    // the flags only (a wall's rho and p are this pass's to write, its mass is left)
    let fw = rpm[w].w;
    let pw4 = pv[w];
    let wall = l.on && kind_of(fw) == WALL;
    if (l.on && !wall) {
        fluid_rho_h(w, fw, pw4.y);
    }
    let split = two_sided_of(fw);
    var acc = WallAcc(sums_zero(), sums_zero());
    subgroup_walk(WallOwn(pw4.xy, split), wall, pw4.xy, l, &acc);
    if (wall) {
        wall_write(w, fw, pw4, split, acc);
    }
}

#include "common/walk_entry_subgroup.wgsl"
