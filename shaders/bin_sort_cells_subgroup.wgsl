// bin_sort_cells on a CPU adapter with subgroups (lavapipe): the same sort of every cell of two
// or more particles by one of them (common/sort_cell.wgsl), the sorter chosen by one atomic per
// run of consecutive lanes in the cell (common/subgroup_runs.wgsl): the run whose add to the
// cell's cursor, which the scatter left at the cell's end, returns that end sorts it, by its
// head lane. Twin: src/cpu/bin.rs bin_sort_cells_subgroup (= bin_sort_cells). Needs the
// SUBGROUP feature.
#include "common/params.wgsl"
#include "common/sort_cell.wgsl"
#include "common/subgroup_runs.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(9) var<storage, read> p0: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> cell: array<u32>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(12) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;

fn one_particle(i: u32, lane: u32, sgs: u32) {
    let c = cell[i];
    var s = 0u;
    var e = 0u;
    if (c != NONE) {
        s = start[c];
        e = start[c + 1u];
    }
    // a cell to sort, or NONE (every lane takes part in the runs)
    let key = select(NONE, c, c != NONE && e > s + 1u);
    let run = run_of(key, lane, sgs);
    if (run.head && key != NONE && atomicAdd(&cursor[c], run.len) == e) {
        sort_cell(s, e);
    }
}

#include "common/per_particle_subgroup.wgsl"
