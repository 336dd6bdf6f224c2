// Ascending input index (p0.z) inside every cell (insertion sort, one thread per cell): makes
// the cell lists, and so every sum over neighbours, deterministic, and the same whatever the
// order of the particle arrays in memory (bin_reorder moves them; sums then still take the
// neighbours in the order of the input). Dispatched over the particles, not the cells (most
// cells are empty, and a CPU adapter pays for every invocation): of a cell's particles, the
// first to add to the cell's cursor, which bin_scatter left at the cell's end, sorts it; the
// others read nothing of `sorted`. Twin: src/cpu/bin.rs bin_sort_cells
#include "common/params.wgsl"
#include "common/sort_cell.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(9) var<storage, read> p0: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> cell: array<u32>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(12) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    let c = cell[i];
    if (c == NONE) {
        return;
    }
    let s = start[c];
    let e = start[c + 1u];
    if (e <= s + 1u) {
        return;
    }
    // one sorter per cell: atomicAdd returns the cell's end to exactly one of its particles
    if (atomicAdd(&cursor[c], 1u) != e) {
        return;
    }
    sort_cell(s, e);
}

#include "common/per_particle.wgsl"
