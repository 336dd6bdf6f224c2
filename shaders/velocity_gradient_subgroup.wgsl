// velocity_gradient for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup, as density_rate_subgroup does it. The 8 lanes of a SIMD
// batch, taking particles of one row of cells, walk the unions of their runs of the cell list,
// row after row, in batches of 8 that may straddle two rows: lane j loads the walk's next
// candidate but j, and every lane takes the 8 by subgroupBroadcast, keeping those whose cell
// column is in its reach. Where the lanes span two rows of cells, a
// periodic seam, or a subgroup is not 8 wide, each lane loops over its own runs. The loop body
// and what follows it are velocity_gradient's (common/velocity_gradient_pair.wgsl).
// Needs the SUBGROUP feature.
// Twin: src/cpu/velocity_gradient.rs velocity_gradient_subgroup (= velocity_gradient)
#include "common/params.wgsl"
#include "common/kernel.wgsl"
#include "common/subgroup_batch.wgsl"
#include "common/closure.wgsl"
#include "common/velocity_gradient_pair.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm and cp in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(19) var<storage, read_write> grad: array<vec4<f32>>;
@group(0) @binding(22) var<uniform> cp_u: ClosureP;
var<private> cp: ClosureP;

// candidate j of a batch, from the lane that loaded it; kept when its column cb is in the
// lane's reach [cx0, cx1]
fn take(o: VgOwn, on: bool, cb: i32, cx0: i32, cx1: i32, b: u32, pb: vec4<f32>, rb: vec4<f32>, ub: vec2<f32>,
          acc: ptr<function, VgAcc>) {
    if (on && cb >= cx0 && cb <= cx1) {
        vg_pair(o, b, pb, rb, ub, true, acc);
    }
}

// the 8 candidates of a batch in turn
fn take_all(o: VgOwn, on: bool, cb: i32, cx0: i32, cx1: i32, b: u32, pb: vec4<f32>, rb: vec4<f32>, ub: vec2<f32>,
            acc: ptr<function, VgAcc>) {
    take(o, on, subgroupBroadcast(cb, 0u), cx0, cx1, subgroupBroadcast(b, 0u), subgroupBroadcast(pb, 0u),
           subgroupBroadcast(rb, 0u), subgroupBroadcast(ub, 0u), acc);
    take(o, on, subgroupBroadcast(cb, 1u), cx0, cx1, subgroupBroadcast(b, 1u), subgroupBroadcast(pb, 1u),
           subgroupBroadcast(rb, 1u), subgroupBroadcast(ub, 1u), acc);
    take(o, on, subgroupBroadcast(cb, 2u), cx0, cx1, subgroupBroadcast(b, 2u), subgroupBroadcast(pb, 2u),
           subgroupBroadcast(rb, 2u), subgroupBroadcast(ub, 2u), acc);
    take(o, on, subgroupBroadcast(cb, 3u), cx0, cx1, subgroupBroadcast(b, 3u), subgroupBroadcast(pb, 3u),
           subgroupBroadcast(rb, 3u), subgroupBroadcast(ub, 3u), acc);
    take(o, on, subgroupBroadcast(cb, 4u), cx0, cx1, subgroupBroadcast(b, 4u), subgroupBroadcast(pb, 4u),
           subgroupBroadcast(rb, 4u), subgroupBroadcast(ub, 4u), acc);
    take(o, on, subgroupBroadcast(cb, 5u), cx0, cx1, subgroupBroadcast(b, 5u), subgroupBroadcast(pb, 5u),
           subgroupBroadcast(rb, 5u), subgroupBroadcast(ub, 5u), acc);
    take(o, on, subgroupBroadcast(cb, 6u), cx0, cx1, subgroupBroadcast(b, 6u), subgroupBroadcast(pb, 6u),
           subgroupBroadcast(rb, 6u), subgroupBroadcast(ub, 6u), acc);
    take(o, on, subgroupBroadcast(cb, 7u), cx0, cx1, subgroupBroadcast(b, 7u), subgroupBroadcast(pb, 7u),
           subgroupBroadcast(rb, 7u), subgroupBroadcast(ub, 7u), acc);
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(subgroup_id) sg_index: u32, @builtin(subgroup_size) sgs: u32,
        @builtin(subgroup_invocation_id) lane: u32) {
    // the index in the workgroup from the subgroup's (gpu::shaders::SUBGROUP_INDEX says why)
    let lid = sg_index * sgs + lane;
    prm = prm_u;
    cp = cp_u;
    // no early return: every lane takes part in the subgroup operations
    let i = flat_index(wg, nwg, lid, 128u);
    let a = batch_particle(i);
    let ra4 = rpm[a];
    let fluid = i < prm.n_particles && kind_of(ra4.w) == FLUID;
    let o = vg_own(a);
    var c = cell_of(prm, o.pa.xy);
    let on = fluid && c != NONE;
    if (!on) {
        c = 0u;
    }
    let cxy = cell_xy(prm, c);
    let batched = batch_together(on, cxy, sgs);
    var acc = vg_acc();
    let cx0 = cxy.x - i32(prm.reach);
    let cx1 = cxy.x + i32(prm.reach);
    // the batch being filled: lanes below `held` hold a candidate (uniform over the subgroup)
    var held = 0u;
    var b = 0u;
    var pb = vec4<f32>(0.0);
    var rb = vec4<f32>(0.0);
    var ub = vec2<f32>(0.0);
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
                    // u_w of a fluid particle is its velocity (wall_extrapolation): uw for walls only
                    ub = pb.zw;
                    if (kind_of(rb.w) == WALL) {
                        ub = uw[b].xy;
                    }
                    cb = batch_column(pb.xy);
                }
                if (batch_fill(&held, &k, kmax)) {
                    take_all(o, on, cb, cx0, cx1, b, pb, rb, ub, &acc);
                    held = 0u;
                    cb = BATCH_NO_COLUMN;
                }
            }
        } else if (on) {
            for (var q = 0; q < 2; q = q + 1) {
                let kend = start[runs[q].y];
                for (var k = start[runs[q].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    vg_pair(o, b, pv[b], vec4<f32>(0.0), vec2<f32>(0.0), false, &acc);
                }
            }
        }
    }
    if (held > 0u) {
        take_all(o, on, cb, cx0, cx1, b, pb, rb, ub, &acc);
    }
    if (i >= prm.n_particles) {
        return;
    }
    if (!fluid) {
        grad[a] = vec4<f32>(0.0);
        return;
    }
    vg_finish(o, ra4.x, acc);
}
