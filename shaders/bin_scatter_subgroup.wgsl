// bin_scatter on a CPU adapter with subgroups (lavapipe): each run of consecutive lanes with
// one cell (or none) takes its slots with one atomic on the cell's cursor, its head's, and its
// lanes fill them in lane order (common/subgroup_runs.wgsl). The cells come out grouped as
// bin_scatter leaves them, and bin_sort_cells fixes the order inside each, by the head of the
// run that took a cell's first slot, which it marks in cell[] (SORTER) as bin_scatter does.
// Twin: src/cpu/bin.rs bin_scatter_subgroup (= bin_scatter). Needs the SUBGROUP feature.
#include "common/params.wgsl"
#include "common/subgroup_runs.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(10) var<storage, read_write> cell: array<u32>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(12) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;

fn one_particle(i: u32, lane: u32, sgs: u32) {
    let c = cell[i];
    let slot = select(c, prm.n_cells, c == NONE);
    let run = run_of(slot, lane, sgs);
    var first = 0u;
    if (run.head) {
        first = atomicAdd(&cursor[slot], run.len);
        // the run that took the cell's first slot: its head sorts the cell (bin_sort_cells)
        if (c != NONE && first == start[c] && start[c + 1u] > first + 1u) {
            cell[i] = c | SORTER;
        }
    }
    sorted[subgroupShuffle(first, run.first) + lane - run.first] = i;
}

#include "common/per_particle_subgroup.wgsl"
