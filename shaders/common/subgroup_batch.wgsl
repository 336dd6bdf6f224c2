// The batched walk of the subgroup forms of the neighbour passes (density_rate_subgroup,
// velocity_gradient_subgroup, forces_subgroup): the 8 lanes of a SIMD batch take particles in
// cell order; where they lie in one row of cells, they walk the union of their runs of the
// cell list together. Needs params.wgsl, the `sorted` binding and the SUBGROUP feature.
// Each pass hands the 8 candidates of a batch to its pair function in 8 written-out calls
// (take_all): WGSL wants subgroupBroadcast's lane as a constant, and a loop over the lanes with
// a switch per broadcast, which would share that code, measured 1.4 times the time of
// forces_density_subgroup and of density_rate_subgroup on lavapipe.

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

// the column of a lane holding no candidate: in no lane's reach
const BATCH_NO_COLUMN: i32 = -1048576;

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
