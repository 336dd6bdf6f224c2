// One level of the reduce-then-scan prefix sum: exclusive scan of each block of 256 values in
// place, block totals to `sums`. Twin: src/cpu/bin.rs bin_scan_local
struct ScanParams {
    n: u32,
    _p0: u32,
    _p1: u32,
    _p2: u32,
}

@group(0) @binding(15) var<storage, read_write> data: array<u32>;
@group(0) @binding(16) var<storage, read_write> sums: array<u32>;
@group(0) @binding(17) var<uniform> sp: ScanParams;

var<workgroup> buf: array<u32, 256>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let block = wg.y * nwg.x + wg.x;
    let i = block * 256u + lid;
    var v = 0u;
    if (i < sp.n) {
        v = data[i];
    }
    buf[lid] = v;
    workgroupBarrier();
    // Hillis-Steele inclusive scan
    for (var off = 1u; off < 256u; off = off * 2u) {
        var add = 0u;
        if (lid >= off) {
            add = buf[lid - off];
        }
        workgroupBarrier();
        buf[lid] = buf[lid] + add;
        workgroupBarrier();
    }
    if (i < sp.n) {
        data[i] = buf[lid] - v;
    }
    if (lid == 255u) {
        sums[block] = buf[255];
    }
}
