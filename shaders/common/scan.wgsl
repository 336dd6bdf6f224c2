// Shared by the scan passes (bin_scan_local, bin_scan_add, bin_scan_subgroup) and bin_count
// (which adds up the block totals of bin_scan_subgroup): the level's length and the block each workgroup takes.
struct ScanParams {
    n: u32,
    _p0: u32,
    _p1: u32,
    _p2: u32,
}

// values per block = src/cpu/bin.rs SCAN_BLOCK (tests/gpu_passes.rs scans two levels against it)
const BLOCK: u32 = 4096u;

// the block of workgroup wg (a dispatch of more than 65 535 blocks has a second dimension)
fn scan_block(wg: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return wg.y * nwg.x + wg.x;
}
