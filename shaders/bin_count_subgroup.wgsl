// bin_count on a CPU adapter with subgroups (lavapipe): the same flags, cells and counts, each
// run of consecutive lanes in one cell adding its length to the cell's count in one atomic,
// and each run in one block of BLOCK cells to the block's total (common/subgroup_runs.wgsl).
// Through lavapipe every atomic is a locked operation per lane, and the block totals, a few
// dozen, are the same few addresses for both threads. bin_cells stays bin_count's (no atomics).
// Twin: src/cpu/bin.rs bin_count_subgroup (= bin_count and bin_block_totals). Needs the SUBGROUP
// feature.
#include "common/params.wgsl"
#include "common/state.wgsl"
#include "common/scan.wgsl"
#include "common/bin_cell.wgsl"
#include "common/subgroup_runs.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read_write> st: StateAtomic;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> cell: array<u32>;
@group(0) @binding(11) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(16) var<storage, read_write> block_sums: array<atomic<u32>>;

fn one_particle(i: u32, lane: u32, sgs: u32) {
    let c = flag_and_cell(i, true);
    let in_cell = run_of(c, lane, sgs);
    if (in_cell.head && c != NONE) {
        atomicAdd(&counts[c], in_cell.len);
    }
    // a lane without a cell breaks the runs of blocks
    let b = select(c / BLOCK, NONE, c == NONE);
    let in_block = run_of(b, lane, sgs);
    if (in_block.head && b != NONE) {
        atomicAdd(&block_sums[b], in_block.len);
    }
}

#include "common/per_particle_subgroup.wgsl"
