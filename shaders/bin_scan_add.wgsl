// Second half of a scan level: add the scanned block totals back to each block of 4096 values
// (one invocation per value). Twin: src/cpu/bin.rs bin_scan_add
struct ScanParams {
    n: u32,
    _p0: u32,
    _p1: u32,
    _p2: u32,
}

@group(0) @binding(15) var<storage, read_write> data: array<u32>;
@group(0) @binding(16) var<storage, read_write> sums: array<u32>;
@group(0) @binding(17) var<uniform> sp: ScanParams;

// = src/cpu/bin.rs SCAN_BLOCK (tests/gpu_passes.rs scans two levels against it)
const BLOCK: u32 = 4096u;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = (wg.y * nwg.x + wg.x) * 256u + lid;
    if (i < sp.n) {
        data[i] = data[i] + sums[i / BLOCK];
    }
}
