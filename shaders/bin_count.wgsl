// Cell of every particle and the number of particles per cell (counts cleared before).
// Twin: src/cpu/bin.rs bin_count
// The pipeline bin_cells (CELLS_ONLY) follows bin_reorder: the particles are then in cell
// order, so it writes the cells and the identity cell list, and leaves the counts (whose scan,
// start, is unchanged by the reorder). Twin: src/cpu/bin.rs bin_cells
#include "common/params.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> cell: array<u32>;
@group(0) @binding(11) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(13) var<storage, read_write> sorted: array<u32>;

override CELLS_ONLY: bool = false;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = flat_index(wg, nwg, lid, 128u);
    if (i >= prm.n_particles) {
        return;
    }
    var c = NONE;
    if (kind_of(rpm[i].w) != OUT) {
        c = cell_of(prm, pv[i].xy);
    }
    cell[i] = c;
    if (CELLS_ONLY) {
        sorted[i] = i;
        return;
    }
    if (c != NONE) {
        atomicAdd(&counts[c], 1u);
    }
}
