// The out-of-domain flag, then the cell of every particle and the number of particles per cell
// (counts cleared before): a fluid particle outside the domain box is flagged OUT and counted in
// escaped (a non-finite position is left for nan_check), and an OUT particle has no cell
// (common/bin_cell.wgsl). bin_count_subgroup adds the same counts a run of lanes at a time. Each
// particle in a cell also counts in its block of BLOCK cells (`block_sums`, the scan's first
// level, cleared before): the block totals that bin_scan_subgroup starts each block from, with no
// pass of their own (bin_scan_local, on adapters without subgroups, writes them over).
// Twin: src/cpu/flag_out.rs flag_out, then src/cpu/bin.rs bin_count and bin_block_totals
// The pipeline bin_cells (CELLS_ONLY) follows bin_reorder: the particles are then in cell
// order, so it writes the cells and the identity cell list, and leaves the flags and the counts
// (whose scan, start, is unchanged by the reorder). Twin: src/cpu/bin.rs bin_cells
#include "common/params.wgsl"
#include "common/state.wgsl"
#include "common/scan.wgsl"
#include "common/bin_cell.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read_write> st: StateAtomic;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> cell: array<u32>;
@group(0) @binding(11) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;
@group(0) @binding(16) var<storage, read_write> block_sums: array<atomic<u32>>;

override CELLS_ONLY: bool = false;

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    let c = flag_and_cell(i, !CELLS_ONLY);
    if (CELLS_ONLY) {
        sorted[i] = i;
        return;
    }
    if (c != NONE) {
        atomicAdd(&counts[c], 1u);
        atomicAdd(&block_sums[c / BLOCK], 1u);
    }
}

#include "common/per_particle.wgsl"
