// The exclusive scan of the cell counts on a CPU adapter with subgroups (lavapipe), after
// bin_count, which sums each block's total as it counts (`sums`): each block of 4096 values sums
// the totals of the blocks before it, then scans itself in rounds of 8 consecutive values
// (subgroupInclusiveAdd and a carry), writing start and cursor, the scatter's copy of it (in a
// block of empty cells start only, and the total's cursor). One
// workgroup of 8 invocations, one SIMD batch and so no barrier, per block. Against
// bin_scan_local + bin_scan_add and the copy to cursor: one dispatch for four, and loads of
// consecutive values (lavapipe's 64 values per lane of bin_scan_local are gathered one lane at a
// time). Twin: src/cpu/bin.rs bin_scan_subgroup (= bin_scan). Needs the SUBGROUP feature and
// subgroups 8 wide.
#include "common/scan.wgsl"

@group(0) @binding(12) var<storage, read_write> cursor: array<u32>;
@group(0) @binding(15) var<storage, read_write> data: array<u32>;
@group(0) @binding(16) var<storage, read> sums: array<u32>;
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
    var before = 0u;
    for (var b = lane; b < block; b = b + 8u) {
        before += sums[b];
    }
    var carry = subgroupAdd(before);
    let end = min(first + BLOCK, sp.n);
    // a block of empty cells (most of a domain box above the water): every start is the carry,
    // with nothing to load, and no cursor is taken by the scatter but the total's (the last
    // value, the slot of the particles outside every cell)
    if (sums[block] == 0u) {
        for (var base = first; base < end; base = base + 8u) {
            let i = base + lane;
            if (i < end) {
                data[i] = carry;
            }
        }
        if (lane == 0u && end == sp.n) {
            cursor[end - 1u] = carry;
        }
        return;
    }
    for (var base = first; base < end; base = base + 8u) {
        let i = base + lane;
        var v = 0u;
        if (i < end) {
            v = data[i];
        }
        let incl = subgroupInclusiveAdd(v);
        if (i < end) {
            let s = carry + incl - v;
            data[i] = s;
            cursor[i] = s;
        }
        carry += subgroupBroadcast(incl, 7u);
    }
}
