// Particle indices grouped by cell through atomic cursors (copied from the scan); the order
// inside a cell is fixed afterwards by bin_sort_cells, by the particle that took the cell's
// first slot, which the scatter marks in cell[] (SORTER) where the cell holds two or more. Particles outside every cell (OUT) follow
// the binned ones, through cursor[n_cells] (the total of the scan), in no fixed order: the
// neighbour passes run over sorted in cell order (common/cell_order.wgsl) and never read them as
// neighbours. Twin: src/cpu/bin.rs bin_scatter
#include "common/params.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(10) var<storage, read_write> cell: array<u32>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(12) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    let c = cell[i];
    var slot = c;
    if (c == NONE) {
        slot = prm.n_cells;
    }
    let k = atomicAdd(&cursor[slot], 1u);
    sorted[k] = i;
    if (c != NONE && k == start[c] && start[c + 1u] > k + 1u) {
        cell[i] = c | SORTER;
    }
}

#include "common/per_particle.wgsl"
