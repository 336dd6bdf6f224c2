// The reorder of the particle arrays into the cell order of the binning just done: one
// per-particle field, dst[offset + i] = src[sorted[i]], so that particle i of the step is the
// i-th of the cell lists and neighbours sit near each other in memory. The host runs it once
// per field into scratch that the step rewrites before reading it (uw, ad, sn), copies the
// scratch back, and then bin_cells makes the cell list the identity. p0.z carries each
// particle's original index, so snapshots go back to the input order.
// Twin: src/cpu/bin.rs bin_reorder
#include "common/params.wgsl"

struct ReorderParams {
    offset: u32,
    _p0: u32,
    _p1: u32,
    _p2: u32,
}

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(23) var<storage, read> src: array<vec4<f32>>;
@group(0) @binding(24) var<storage, read_write> dst: array<vec4<f32>>;
@group(0) @binding(25) var<uniform> rp: ReorderParams;

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    dst[rp.offset + i] = src[sorted[i]];
}

#include "common/per_particle.wgsl"
