// wall_extrapolation for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup, as density_rate_subgroup does it. The wall lanes of a
// SIMD batch, where they lie in one row of cells, walk the unions of their runs of the cell
// list, row after row, in batches of 8 that may straddle two rows: lane j loads the walk's next
// candidate but j, and every wall lane takes the 8 by subgroupBroadcast, keeping the fluid ones
// whose cell column is in its reach (a wall candidate, which no wall sums, is given no column).
// Where the wall lanes span two rows of cells, a periodic seam, or a subgroup is not 8 wide,
// each wall lane loops over its own runs as wall_extrapolation does; a batch without a wall
// lane walks nothing. The pair and what follows the loop are wall_extrapolation's
// (common/wall_pair.wgsl). Needs the SUBGROUP feature.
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
        fluid_rho_h(w, pw4.y);
    }
    let split = two_sided_of(fw);
    var acc = WallAcc(sums_zero(), sums_zero());
    subgroup_walk(WallOwn(pw4.xy, split), wall, pw4.xy, l, &acc);
    if (wall) {
        wall_write(w, fw, pw4, split, acc);
    }
}

#include "common/walk_entry_subgroup.wgsl"
