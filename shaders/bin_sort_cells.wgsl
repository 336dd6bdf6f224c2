// Ascending input index (p0.z) inside every cell (insertion sort, one thread per cell): makes
// the cell lists, and so every sum over neighbours, deterministic, and the same whatever the
// order of the particle arrays in memory (bin_reorder moves them; sums then still take the
// neighbours in the order of the input). Dispatched over the particles, not the cells (most
// cells are empty, and a CPU adapter pays for every invocation): of a cell of two or more, the
// particle the scatter marked (SORTER in cell[]: the one, or on lavapipe the run's head, that
// took the cell's first slot) sorts it and clears the mark; the others load their cell and
// leave. Twin: src/cpu/bin.rs bin_sort_cells
#include "common/params.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(9) var<storage, read> p0: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> cell: array<u32>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;

// the input index of the particle in slot k (an integer-valued float, exact below 2^24;
// index_u32: without lavapipe's scalar conversion per lane)
fn id_of(k: u32) -> u32 {
    return index_u32(p0[k].z);
}

// the cell [s, e) (one invocation sorts it)
fn sort_cell(s: u32, e: u32) {
    // the largest key so far: a cell left in order by the last reorder costs one key load per
    // particle
    var top = id_of(sorted[s]);
    for (var a = s + 1u; a < e; a = a + 1u) {
        let v = sorted[a];
        let key = id_of(v);
        if (key >= top) {
            top = key;
            continue;
        }
        var b = a;
        loop {
            if (b <= s || id_of(sorted[b - 1u]) <= key) {
                break;
            }
            sorted[b] = sorted[b - 1u];
            b = b - 1u;
        }
        sorted[b] = v;
    }
}

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    let c = cell[i];
    if (c == NONE || (c & SORTER) == 0u) {
        return;
    }
    let cc = c & ~SORTER;
    cell[i] = cc;
    sort_cell(start[cc], start[cc + 1u]);
}

#include "common/per_particle.wgsl"
