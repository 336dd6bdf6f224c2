// Second half of a scan level: add the scanned block totals back to each block of 4096 values
// (one workgroup per block; invocation l takes values l, l + 256, ...). Twin: src/cpu/bin.rs
// bin_scan_add
#include "common/scan.wgsl"

@group(0) @binding(15) var<storage, read_write> data: array<u32>;
@group(0) @binding(16) var<storage, read_write> sums: array<u32>;
@group(0) @binding(17) var<uniform> sp: ScanParams;

// BLOCK / 256 invocations
const PER_LANE: u32 = 16u;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let block = scan_block(wg, nwg);
    let add = sums[block];
    for (var j = 0u; j < PER_LANE; j = j + 1u) {
        let i = block * BLOCK + j * 256u + lid;
        if (i < sp.n) {
            data[i] = data[i] + add;
        }
    }
}
