// density_rate for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup. Invocations run in cell order, so the 8 lanes of a
// SIMD batch mostly take particles of one row of cells, whose neighbour cells in each row form
// one run of the cell list. The lanes then walk the unions of their runs, row after row, in
// batches of 8: lane j loads the walk's next candidate but j (one gather for 8 candidates
// instead of one per candidate and lane), and every lane takes the 8 candidates in turn by
// subgroupBroadcast, keeping those whose cell column is in its reach. A batch may straddle two
// rows (the candidates stream on; only the walk's last batch is partly filled). Where the lanes span two rows of cells, a periodic seam, or a subgroup is not 8 wide
// (GPUs), each lane loops over its own runs as density_rate does. The pair is density_rate's
// (common/density_pair.wgsl). Needs the SUBGROUP feature.
// Twin: src/cpu/density_rate.rs density_rate_subgroup (= density_rate)
#include "common/params.wgsl"
#include "common/kernel.wgsl"
#include "common/density_pair.wgsl"
#include "common/subgroup_batch.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
// uw.z: hydrostatic density of fluid particles (wall_extrapolation)
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;

// b's hydrostatic density, which dr_pair reads for a fluid neighbour with Fourtakas diffusion
fn rh_of(b: u32, rb: vec4<f32>) -> f32 {
    if (DIFFUSION == 2u && kind_of(rb.w) == FLUID) {
        return uw[b].z;
    }
    return 0.0;
}

// candidate j of a batch, from the lane that loaded it; kept when its column cb is in the
// lane's reach [cx0, cx1]
fn take(o: DrOwn, on: bool, cb: i32, cx0: i32, cx1: i32, b: u32, pb: vec4<f32>, rb: vec4<f32>, rh: f32,
          acc: ptr<function, vec2<f32>>) {
    if (on && cb >= cx0 && cb <= cx1) {
        dr_pair(o, b, pb, rb, rh, true, acc);
    }
}

// the 8 candidates of a batch in turn
fn take_all(o: DrOwn, on: bool, cb: i32, cx0: i32, cx1: i32, b: u32, pb: vec4<f32>, rb: vec4<f32>, rh: f32,
            acc: ptr<function, vec2<f32>>) {
    take(o, on, subgroupBroadcast(cb, 0u), cx0, cx1, subgroupBroadcast(b, 0u), subgroupBroadcast(pb, 0u),
           subgroupBroadcast(rb, 0u), subgroupBroadcast(rh, 0u), acc);
    take(o, on, subgroupBroadcast(cb, 1u), cx0, cx1, subgroupBroadcast(b, 1u), subgroupBroadcast(pb, 1u),
           subgroupBroadcast(rb, 1u), subgroupBroadcast(rh, 1u), acc);
    take(o, on, subgroupBroadcast(cb, 2u), cx0, cx1, subgroupBroadcast(b, 2u), subgroupBroadcast(pb, 2u),
           subgroupBroadcast(rb, 2u), subgroupBroadcast(rh, 2u), acc);
    take(o, on, subgroupBroadcast(cb, 3u), cx0, cx1, subgroupBroadcast(b, 3u), subgroupBroadcast(pb, 3u),
           subgroupBroadcast(rb, 3u), subgroupBroadcast(rh, 3u), acc);
    take(o, on, subgroupBroadcast(cb, 4u), cx0, cx1, subgroupBroadcast(b, 4u), subgroupBroadcast(pb, 4u),
           subgroupBroadcast(rb, 4u), subgroupBroadcast(rh, 4u), acc);
    take(o, on, subgroupBroadcast(cb, 5u), cx0, cx1, subgroupBroadcast(b, 5u), subgroupBroadcast(pb, 5u),
           subgroupBroadcast(rb, 5u), subgroupBroadcast(rh, 5u), acc);
    take(o, on, subgroupBroadcast(cb, 6u), cx0, cx1, subgroupBroadcast(b, 6u), subgroupBroadcast(pb, 6u),
           subgroupBroadcast(rb, 6u), subgroupBroadcast(rh, 6u), acc);
    take(o, on, subgroupBroadcast(cb, 7u), cx0, cx1, subgroupBroadcast(b, 7u), subgroupBroadcast(pb, 7u),
           subgroupBroadcast(rb, 7u), subgroupBroadcast(rh, 7u), acc);
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(subgroup_id) sg_index: u32, @builtin(subgroup_size) sgs: u32,
        @builtin(subgroup_invocation_id) lane: u32) {
    // the index in the workgroup from the subgroup's (gpu::shaders::SUBGROUP_INDEX says why)
    let lid = sg_index * sgs + lane;
    prm = prm_u;
    // no early return: every lane takes part in the subgroup operations
    let i = flat_index(wg, nwg, lid, 128u);
    let a = batch_particle(i);
    let ra4 = rpm[a];
    let o = DrOwn(a, pv[a], ra4.x, uw[a].z);
    var c = cell_of(prm, o.pa.xy);
    let on = i < prm.n_particles && kind_of(ra4.w) == FLUID && c != NONE;
    if (!on) {
        c = 0u;
    }
    let cxy = cell_xy(prm, c);
    let batched = batch_together(on, cxy, sgs);
    var acc = vec2<f32>(0.0);
    let cx0 = cxy.x - i32(prm.reach);
    let cx1 = cxy.x + i32(prm.reach);
    // the batch being filled: lanes below `held` hold a candidate (uniform over the subgroup)
    var held = 0u;
    var b = 0u;
    var pb = vec4<f32>(0.0);
    var rb = vec4<f32>(0.0);
    var rh = 0.0;
    var cb = BATCH_NO_COLUMN;
    for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
        let runs = row_runs(prm, cxy, oy);
        if (batched) {
            let u = batch_union(on, start[runs[0].x], start[runs[0].y]);
            var k = u.x;
            let kmax = u.y;
            while (k < kmax) {
                let kk = batch_next(lane, held, k, kmax);
                if (kk != BATCH_NONE) {
                    b = sorted[kk];
                    pb = pv[b];
                    rb = rpm[b];
                    rh = rh_of(b, rb);
                    // m_b / rho_b in place of p_b (common/density_pair.wgsl)
                    rb.y = rb.z / rb.x;
                    cb = batch_column(pb.xy);
                }
                if (batch_fill(&held, &k, kmax)) {
                    take_all(o, on, cb, cx0, cx1, b, pb, rb, rh, &acc);
                    held = 0u;
                    cb = BATCH_NO_COLUMN;
                }
            }
        } else if (on) {
            for (var g = 0; g < 2; g = g + 1) {
                let kend = start[runs[g].y];
                for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    dr_pair(o, b, pv[b], vec4<f32>(0.0), 0.0, false, &acc);
                }
            }
        }
    }
    if (held > 0u) {
        take_all(o, on, cb, cx0, cx1, b, pb, rb, rh, &acc);
    }
    if (i < prm.n_particles) {
        if (on) {
            ad[a].z = acc.x + prm.diff_coef * 2.0 * acc.y;
        } else {
            ad[a].z = 0.0;
        }
    }
}
