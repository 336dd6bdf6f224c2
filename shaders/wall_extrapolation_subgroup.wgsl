// wall_extrapolation for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup, as density_rate_subgroup does it. The wall lanes of a
// SIMD batch, where they lie in one row of cells, walk the unions of their runs of the cell
// list, row after row, in batches of 8 that may straddle two rows: lane j loads the walk's next
// candidate but j, and every wall lane takes the 8 by subgroupBroadcast, keeping the fluid ones
// whose cell column is in its reach (a wall candidate, which no wall sums, is given no column).
// Where the wall lanes span two rows of cells, a periodic seam, or a subgroup is not 8 wide,
// each wall lane loops over its own runs as wall_extrapolation does; a batch without a wall
// lane walks nothing. The pair and what follows the loop are wall_extrapolation's
// (common/wall_pair.wgsl). Needs the SUBGROUP feature.
// Twin: src/cpu/wall_extrapolation.rs wall_extrapolation_subgroup (= wall_extrapolation)
#include "common/params.wgsl"
#include "common/state.wgsl"
#include "common/kernel.wgsl"
#include "common/wall_pair.wgsl"
#include "common/subgroup_batch.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(2) var<storage, read> motions: array<Motion>;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
// as in wall_extrapolation.wgsl
@group(0) @binding(5) var<storage, read_write> uw: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;

// candidate j of a batch, from the lane that loaded it; kept when its column cb is in the
// lane's reach [cx0, cx1]
fn take(on: bool, pw: vec2<f32>, split: bool, cb: i32, cx0: i32, cx1: i32, pf: vec4<f32>, rf: vec2<f32>,
        sl: ptr<function, Sums>, sr: ptr<function, Sums>) {
    if (on && cb >= cx0 && cb <= cx1) {
        wall_pair(pw, split, pf, rf, sl, sr);
    }
}

// the 8 candidates of a batch in turn
fn take_all(on: bool, pw: vec2<f32>, split: bool, cb: i32, cx0: i32, cx1: i32, pf: vec4<f32>, rf: vec2<f32>,
            sl: ptr<function, Sums>, sr: ptr<function, Sums>) {
    take(on, pw, split, subgroupBroadcast(cb, 0u), cx0, cx1, subgroupBroadcast(pf, 0u), subgroupBroadcast(rf, 0u), sl, sr);
    take(on, pw, split, subgroupBroadcast(cb, 1u), cx0, cx1, subgroupBroadcast(pf, 1u), subgroupBroadcast(rf, 1u), sl, sr);
    take(on, pw, split, subgroupBroadcast(cb, 2u), cx0, cx1, subgroupBroadcast(pf, 2u), subgroupBroadcast(rf, 2u), sl, sr);
    take(on, pw, split, subgroupBroadcast(cb, 3u), cx0, cx1, subgroupBroadcast(pf, 3u), subgroupBroadcast(rf, 3u), sl, sr);
    take(on, pw, split, subgroupBroadcast(cb, 4u), cx0, cx1, subgroupBroadcast(pf, 4u), subgroupBroadcast(rf, 4u), sl, sr);
    take(on, pw, split, subgroupBroadcast(cb, 5u), cx0, cx1, subgroupBroadcast(pf, 5u), subgroupBroadcast(rf, 5u), sl, sr);
    take(on, pw, split, subgroupBroadcast(cb, 6u), cx0, cx1, subgroupBroadcast(pf, 6u), subgroupBroadcast(rf, 6u), sl, sr);
    take(on, pw, split, subgroupBroadcast(cb, 7u), cx0, cx1, subgroupBroadcast(pf, 7u), subgroupBroadcast(rf, 7u), sl, sr);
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
    let w = batch_particle(i);
    // the flags only (a wall's rho and p are this pass's to write, its mass is left)
    let fw = rpm[w].w;
    let pw4 = pv[w];
    let wall = i < prm.n_particles && kind_of(fw) == WALL;
    if (i < prm.n_particles && !wall) {
        fluid_rho_h(w, pw4.y);
    }
    let split = two_sided_of(fw);
    var sl = sums_zero();
    var sr = sums_zero();
    var c = cell_of(prm, pw4.xy);
    let on = wall && c != NONE;
    if (!on) {
        c = 0u;
    }
    if (subgroupAny(on)) {
        let cxy = cell_xy(prm, c);
        let batched = batch_together(on, cxy, sgs);
        let cx0 = cxy.x - i32(prm.reach);
        let cx1 = cxy.x + i32(prm.reach);
        // the batch being filled: lanes below `held` hold a candidate (uniform over the subgroup)
        var held = 0u;
        var pf = vec4<f32>(0.0);
        var rf = vec2<f32>(0.0);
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
                        let f = sorted[kk];
                        let r = rpm[f];
                        cb = BATCH_NO_COLUMN;
                        if (kind_of(r.w) == FLUID) {
                            pf = pv[f];
                            rf = r.xy;
                            cb = batch_column(pf.xy);
                        }
                    }
                    if (batch_fill(&held, &k, kmax)) {
                        take_all(on, pw4.xy, split, cb, cx0, cx1, pf, rf, &sl, &sr);
                        held = 0u;
                        cb = BATCH_NO_COLUMN;
                    }
                }
            } else if (on) {
                for (var g = 0; g < 2; g = g + 1) {
                    let kend = start[runs[g].y];
                    for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
                        let f = sorted[k];
                        let r = rpm[f];
                        if (kind_of(r.w) != FLUID) {
                            continue;
                        }
                        wall_pair(pw4.xy, split, pv[f], r.xy, &sl, &sr);
                    }
                }
            }
        }
        if (held > 0u) {
            take_all(on, pw4.xy, split, cb, cx0, cx1, pf, rf, &sl, &sr);
        }
    }
    if (wall) {
        wall_write(w, fw, pw4, split, sl, sr);
    }
}
