// The batched walk of the subgroup forms of the neighbour passes (density_rate_subgroup,
// velocity_gradient_subgroup, forces_subgroup, wall_extrapolation_subgroup): the 8 lanes of a
// SIMD batch take particles in cell order; where they lie in one row of cells, they walk the
// union of their runs of the cell list together (subgroup_walk), each pass with its own
// particle, sum, load and pair (the hooks of neighbour_walk.wgsl). Needs params.wgsl and the
// SUBGROUP feature.
// The 8 candidates of a batch go to the pass's pair in 8 written-out calls (take_all): WGSL
// wants subgroupBroadcast's lane as a constant, and a loop over the lanes with a switch per
// broadcast measured 1.4 times the time of forces_density_subgroup and of
// density_rate_subgroup on lavapipe. A candidate's fields a pass does not read are broadcast
// and then dropped by the compiler.
#include "common/neighbour_walk.wgsl"

// the invocation's index in the dispatch, its index in the workgroup taken from its
// subgroup's (gpu::shaders::SUBGROUP_INDEX says why); workgroups of 128
fn batch_index(wg: vec3<u32>, nwg: vec3<u32>, sg_index: u32, sgs: u32, lane: u32) -> u32 {
    return flat_index(wg, nwg, sg_index * sgs + lane, 128u);
}

// invocation i's particle: sorted[i], or the last particle past the end (such a lane still
// takes part in the subgroup operations, with nothing of its own to sum)
fn batch_particle(i: u32) -> u32 {
    return select(prm.n_particles - 1u, sorted[min(i, prm.n_particles - 1u)], i < prm.n_particles);
}

// whether the lanes walk together: every active lane (`on`, in the cell of column and row cxy)
// in one row of cells, no lane's runs wrapping a periodic seam, and a subgroup 8 lanes wide
fn batch_together(on: bool, cxy: vec2<i32>, sgs: u32) -> bool {
    let cy = select(0xffffffffu, u32(cxy.y), on);
    let cy_lo = subgroupMin(cy);
    let cy_hi = subgroupMax(select(0u, cy, on));
    var wraps = false;
    if (on && PERIODIC != 0u) {
        let cx = cxy.x;
        wraps = cx < i32(prm.reach) || cx + i32(prm.reach) >= i32(prm.ncell.x);
    }
    return sgs == 8u && cy_lo == cy_hi && !subgroupAny(wraps);
}

// the union [kmin, kmax) of the active lanes' runs [lo, hi) in one row of neighbour cells
fn batch_union(on: bool, lo: u32, hi: u32) -> vec2<u32> {
    let kmin = subgroupMin(select(0xffffffffu, lo, on && hi > lo));
    let kmax = subgroupMax(select(0u, hi, on && hi > lo));
    return vec2<u32>(kmin, kmax);
}

// The column of a candidate's cell, as cell_of finds it (the candidate is in the cell list, so
// inside the grid): the lanes of a batch keep a candidate by its column, which holds for every
// row, so one batch may take candidates of two rows (the streamed walk of the subgroup forms:
// the rows' unions follow one another, and only the last batch of all is partly filled)
fn batch_column(p: vec2<f32>) -> i32 {
    let fx = (p.x - prm.domain_min.x) / prm.cell_size.x;
    var cx = small_u32(floor(min(fx, 8388607.0)));
    if (cx == prm.ncell.x && p.x <= prm.domain_max.x) {
        cx = cx - 1u;
    }
    return i32(cx);
}

// The streamed walk through a row's union [k, kmax) with the lanes below `held` holding
// candidates already: the index in the cell list that lane `lane` loads next (the lanes from
// `held` on load the row's next candidates), or BATCH_NONE
const BATCH_NONE: u32 = 0xffffffffu;
fn batch_next(lane: u32, held: u32, k: u32, kmax: u32) -> u32 {
    if (lane >= held && k + (lane - held) < kmax) {
        return k + (lane - held);
    }
    return BATCH_NONE;
}

// after the loads: the walk moves on by what the row gave; true when the batch is full (the
// caller takes its 8 candidates and starts the next with held = 0)
fn batch_fill(held: ptr<function, u32>, k: ptr<function, u32>, kmax: u32) -> bool {
    let got = min(8u - *held, kmax - *k);
    *held = *held + got;
    *k = *k + got;
    return *held == 8u;
}

// candidate c of a batch, kept when its column is in the lane's reach [cx0, cx1]
fn take(o: WalkOwn, on: bool, c: Candidate, cx0: i32, cx1: i32, acc: ptr<function, WalkAcc>) {
    if (on && c.col >= cx0 && c.col <= cx1) {
        walk_take(o, c, acc);
    }
}

// the 8 candidates of a batch in turn, each from the lane that loaded it (subgroupBroadcast
// wants its lane as a constant)
fn take_all(o: WalkOwn, on: bool, c: Candidate, cx0: i32, cx1: i32, acc: ptr<function, WalkAcc>) {
    take(o, on, Candidate(subgroupBroadcast(c.b, 0u), subgroupBroadcast(c.col, 0u), subgroupBroadcast(c.pb, 0u), subgroupBroadcast(c.rb, 0u),
                          subgroupBroadcast(c.x0, 0u), subgroupBroadcast(c.x1, 0u), subgroupBroadcast(c.x2, 0u)), cx0, cx1, acc);
    take(o, on, Candidate(subgroupBroadcast(c.b, 1u), subgroupBroadcast(c.col, 1u), subgroupBroadcast(c.pb, 1u), subgroupBroadcast(c.rb, 1u),
                          subgroupBroadcast(c.x0, 1u), subgroupBroadcast(c.x1, 1u), subgroupBroadcast(c.x2, 1u)), cx0, cx1, acc);
    take(o, on, Candidate(subgroupBroadcast(c.b, 2u), subgroupBroadcast(c.col, 2u), subgroupBroadcast(c.pb, 2u), subgroupBroadcast(c.rb, 2u),
                          subgroupBroadcast(c.x0, 2u), subgroupBroadcast(c.x1, 2u), subgroupBroadcast(c.x2, 2u)), cx0, cx1, acc);
    take(o, on, Candidate(subgroupBroadcast(c.b, 3u), subgroupBroadcast(c.col, 3u), subgroupBroadcast(c.pb, 3u), subgroupBroadcast(c.rb, 3u),
                          subgroupBroadcast(c.x0, 3u), subgroupBroadcast(c.x1, 3u), subgroupBroadcast(c.x2, 3u)), cx0, cx1, acc);
    take(o, on, Candidate(subgroupBroadcast(c.b, 4u), subgroupBroadcast(c.col, 4u), subgroupBroadcast(c.pb, 4u), subgroupBroadcast(c.rb, 4u),
                          subgroupBroadcast(c.x0, 4u), subgroupBroadcast(c.x1, 4u), subgroupBroadcast(c.x2, 4u)), cx0, cx1, acc);
    take(o, on, Candidate(subgroupBroadcast(c.b, 5u), subgroupBroadcast(c.col, 5u), subgroupBroadcast(c.pb, 5u), subgroupBroadcast(c.rb, 5u),
                          subgroupBroadcast(c.x0, 5u), subgroupBroadcast(c.x1, 5u), subgroupBroadcast(c.x2, 5u)), cx0, cx1, acc);
    take(o, on, Candidate(subgroupBroadcast(c.b, 6u), subgroupBroadcast(c.col, 6u), subgroupBroadcast(c.pb, 6u), subgroupBroadcast(c.rb, 6u),
                          subgroupBroadcast(c.x0, 6u), subgroupBroadcast(c.x1, 6u), subgroupBroadcast(c.x2, 6u)), cx0, cx1, acc);
    take(o, on, Candidate(subgroupBroadcast(c.b, 7u), subgroupBroadcast(c.col, 7u), subgroupBroadcast(c.pb, 7u), subgroupBroadcast(c.rb, 7u),
                          subgroupBroadcast(c.x0, 7u), subgroupBroadcast(c.x1, 7u), subgroupBroadcast(c.x2, 7u)), cx0, cx1, acc);
}

// The walk of lane l (common/walk_entry_subgroup.wgsl), its particle at p taking part where
// `taking` and p is in the grid: the rows' unions streamed in batches of 8 where the lanes
// walk together (batch_together), lane j loading the walk's next candidate but j (walk_load)
// and every lane taking the 8 in turn; else each active lane its own rows (walk_row). Every
// lane of the subgroup calls it; a subgroup with no lane taking part walks nothing.
fn subgroup_walk(o: WalkOwn, taking: bool, p: vec2<f32>, l: Lane, acc: ptr<function, WalkAcc>) {
    var cell = cell_of(prm, p);
    let on = taking && cell != NONE;
    if (!subgroupAny(on)) {
        return;
    }
    if (!on) {
        cell = 0u;
    }
    let cxy = cell_xy(prm, cell);
    let batched = batch_together(on, cxy, l.sgs);
    let cx0 = cxy.x - i32(prm.reach);
    let cx1 = cxy.x + i32(prm.reach);
    // the batch being filled: lanes below `held` hold a candidate (uniform over the subgroup)
    var held = 0u;
    var c = no_candidate();
    for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
        if (batched) {
            let runs = row_runs(prm, cxy, oy);
            let u = batch_union(on, start[runs[0].x], start[runs[0].y]);
            var k = u.x;
            let kmax = u.y;
            while (k < kmax) {
                let kk = batch_next(l.lane, held, k, kmax);
                if (kk != BATCH_NONE) {
                    c = walk_load(o, sorted[kk]);
                }
                if (batch_fill(&held, &k, kmax)) {
                    take_all(o, on, c, cx0, cx1, acc);
                    held = 0u;
                    c.col = BATCH_NO_COLUMN;
                }
            }
        } else if (on) {
            walk_row(o, cxy, oy, acc);
        }
    }
    if (held > 0u) {
        take_all(o, on, c, cx0, cx1, acc);
    }
}
