// One level of the reduce-then-scan prefix sum: exclusive scan of each block of 4096 values
// (64 invocations x 64 consecutive values) in place, block totals to `sums`. Each invocation
// sums its 64 values serially, the workgroup scans the 64 sums, and each invocation writes its
// values back: the barriers of the workgroup scan are paid once per 4096 values, and a narrow
// workgroup pays few of them (llvmpipe, as far as we know, switches through every SIMD batch of
// the workgroup at each barrier: measured, a scan in workgroups of 256 took longer there).
// Twin: src/cpu/bin.rs bin_scan_local
#include "common/scan.wgsl"

@group(0) @binding(15) var<storage, read_write> data: array<u32>;
@group(0) @binding(16) var<storage, read_write> sums: array<u32>;
@group(0) @binding(17) var<uniform> sp: ScanParams;

// PER_LANE x WG = src/cpu/bin.rs SCAN_BLOCK (tests/gpu_passes.rs scans two levels against it)
const PER_LANE: u32 = 64u;
const WG: u32 = 64u;
var<workgroup> buf: array<u32, WG>;

@compute @workgroup_size(64)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let block = scan_block(wg, nwg);
    let first = (block * WG + lid) * PER_LANE;
    var total = 0u;
    for (var j = 0u; j < PER_LANE; j = j + 1u) {
        if (first + j < sp.n) {
            total += data[first + j];
        }
    }
    buf[lid] = total;
    workgroupBarrier();
    // Hillis-Steele inclusive scan of the lane totals
    for (var off = 1u; off < WG; off = off * 2u) {
        var add = 0u;
        if (lid >= off) {
            add = buf[lid - off];
        }
        workgroupBarrier();
        buf[lid] = buf[lid] + add;
        workgroupBarrier();
    }
    var acc = buf[lid] - total;
    for (var j = 0u; j < PER_LANE; j = j + 1u) {
        if (first + j < sp.n) {
            let v = data[first + j];
            data[first + j] = acc;
            acc += v;
        }
    }
    if (lid == WG - 1u) {
        sums[block] = buf[WG - 1u];
    }
}
