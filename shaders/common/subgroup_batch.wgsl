// The batched walk of the subgroup forms of the neighbour passes (density_rate_subgroup,
// velocity_gradient_subgroup, forces_subgroup): the 8 lanes of a SIMD batch take particles in
// cell order; where they lie in one row of cells, they walk the union of their runs of the
// cell list together. Needs params.wgsl, the `sorted` binding and the SUBGROUP feature.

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
