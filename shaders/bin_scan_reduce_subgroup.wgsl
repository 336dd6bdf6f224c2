// The exclusive scan of the cell counts on a CPU adapter with subgroups (lavapipe), first of two
// passes: the total of each block of 4096 values to `sums`. One workgroup of 8 invocations, one
// SIMD batch and so no barrier, per block; lane l reads values l, l + 8, ... Twin: src/cpu/bin.rs
// bin_scan_reduce_subgroup. Needs the SUBGROUP feature and subgroups 8 wide (the host takes
// bin_scan_local and bin_scan_add otherwise).
#include "common/scan.wgsl"

@group(0) @binding(15) var<storage, read> data: array<u32>;
@group(0) @binding(16) var<storage, read_write> sums: array<u32>;
@group(0) @binding(17) var<uniform> sp: ScanParams;

@compute @workgroup_size(8)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(subgroup_invocation_id) lane: u32) {
    let block = scan_block(wg, nwg);
    let first = block * BLOCK;
    // a workgroup past the last block (the dispatch's second dimension) has nothing to do
    if (first >= sp.n) {
        return;
    }
    let end = min(first + BLOCK, sp.n);
    var total = 0u;
    for (var i = first + lane; i < end; i = i + 8u) {
        total += data[i];
    }
    total = subgroupAdd(total);
    if (lane == 0u) {
        sums[block] = total;
    }
}
