// Particle indices grouped by cell through atomic cursors (copied from the scan); the order
// inside a cell is fixed afterwards by bin_sort_cells. Twin: src/cpu/bin.rs bin_scatter
#include "common/params.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(10) var<storage, read> cell: array<u32>;
@group(0) @binding(12) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = flat_index(wg, nwg, lid, 128u);
    if (i >= prm.n_particles) {
        return;
    }
    let c = cell[i];
    if (c != NONE) {
        let k = atomicAdd(&cursor[c], 1u);
        sorted[k] = i;
    }
}
