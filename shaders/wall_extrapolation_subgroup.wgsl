// wall_extrapolation for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup, as density_rate_subgroup does (common/subgroup_batch.wgsl:
// the 8 lanes of a SIMD batch walk the union of their runs together; lane j loads candidate
// base + j and every lane takes it by subgroupBroadcast). The lanes here are the wall particles
// of the batch; fluid lanes write their u_w and hydrostatic density as in wall_extrapolation and
// take part in the subgroup operations with nothing to sum. A candidate's pv is loaded only for
// fluid candidates, the only ones summed. Needs the SUBGROUP feature.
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
// uw[a]: (u_w, v_w, rho_h, 0); uw[n + a]: the right side (p, rho, u_w, v_w) of a two-sided wall
@group(0) @binding(5) var<storage, read_write> uw: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;

// candidate j of a batch, from the lane that loaded it; summed when k is in the lane's run and
// the candidate is fluid within the support
fn take(on: bool, k: u32, lo: u32, hi: u32, pw: vec2<f32>, split: bool, rf: vec4<f32>, pf: vec4<f32>,
        sl: ptr<function, Sums>, sr: ptr<function, Sums>) {
    if (on && k >= lo && k < hi && kind_of(rf.w) == FLUID) {
        let d = separation(prm, pw, pf.xy);
        let r2 = dot(d, d);
        if (r2 < prm.radius * prm.radius) {
            wall_add(split, d, r2, rf, pf, sl, sr);
        }
    }
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32, @builtin(subgroup_size) sgs: u32,
        @builtin(subgroup_invocation_id) lane: u32) {
    prm = prm_u;
    // no early return: every lane takes part in the subgroup operations
    let i = flat_index(wg, nwg, lid, 128u);
    let w = batch_particle(i);
    let rw = rpm[w];
    let pw4 = pv[w];
    let wall = i < prm.n_particles && kind_of(rw.w) == WALL;
    if (i < prm.n_particles && !wall) {
        // fluid: u_w = u, and the hydrostatic density for fourtakas diffusion, once per particle
        var rh = 0.0;
        if (DIFFUSION == 2u) {
            rh = rho_hydro(prm, pw4.y);
        }
        uw[w] = vec4<f32>(pw4.zw, rh, 0.0);
        uw[prm.n_particles + w] = vec4<f32>(rw.y, rw.x, pw4.z, pw4.w);
    }
    var acc = vec2<f32>(0.0);
    let body = body_of(rw.w);
    if (wall && body != NO_BODY) {
        acc = motion_at(motions[body], st.t_eval)[2];
    }
    let g = vec2<f32>(prm.gx, prm.gy) - acc;
    let split = two_sided_of(rw.w);
    var sl = Sums(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    var sr = Sums(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let r2max = prm.radius * prm.radius;
    var c = cell_of(prm, pw4.xy);
    let on = wall && c != NONE;
    if (!on) {
        c = 0u;
    }
    let cxy = cell_xy(prm, c);
    let batched = batch_together(on, cxy, sgs);
    for (var oy = -i32(prm.reach); oy <= i32(prm.reach); oy = oy + 1) {
        let runs = row_runs(prm, cxy, oy);
        if (batched) {
            let lo = start[runs[0].x];
            let hi = start[runs[0].y];
            let u = batch_union(on, lo, hi);
            let kmin = u.x;
            let kmax = u.y;
            for (var base = kmin; base < kmax; base = base + 8u) {
                // a lane past the union's end loads nothing; pv only for a fluid candidate
                var rf = vec4<f32>(0.0);
                var pf = vec4<f32>(0.0);
                if (base + lane < kmax) {
                    let f = sorted[base + lane];
                    rf = rpm[f];
                    if (kind_of(rf.w) == FLUID) {
                        pf = pv[f];
                    }
                }
                take(on, base, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 0u), subgroupBroadcast(pf, 0u), &sl, &sr);
                take(on, base + 1u, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 1u), subgroupBroadcast(pf, 1u), &sl, &sr);
                take(on, base + 2u, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 2u), subgroupBroadcast(pf, 2u), &sl, &sr);
                take(on, base + 3u, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 3u), subgroupBroadcast(pf, 3u), &sl, &sr);
                take(on, base + 4u, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 4u), subgroupBroadcast(pf, 4u), &sl, &sr);
                take(on, base + 5u, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 5u), subgroupBroadcast(pf, 5u), &sl, &sr);
                take(on, base + 6u, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 6u), subgroupBroadcast(pf, 6u), &sl, &sr);
                take(on, base + 7u, lo, hi, pw4.xy, split, subgroupBroadcast(rf, 7u), subgroupBroadcast(pf, 7u), &sl, &sr);
            }
        } else if (on) {
            for (var q = 0; q < 2; q = q + 1) {
                let kend = start[runs[q].y];
                for (var k = start[runs[q].x]; k < kend; k = k + 1u) {
                    let f = sorted[k];
                    let rf = rpm[f];
                    if (kind_of(rf.w) != FLUID) {
                        continue;
                    }
                    let pf = pv[f];
                    let d = separation(prm, pw4.xy, pf.xy);
                    let r2 = dot(d, d);
                    if (r2 >= r2max) {
                        continue;
                    }
                    wall_add(split, d, r2, rf, pf, &sl, &sr);
                }
            }
        }
    }
    if (!wall) {
        return;
    }
    let l = finish(sl, g, pw4.zw);
    var r = l;
    if (split) {
        r = finish(sr, g, pw4.zw);
    }
    rpm[w] = vec4<f32>(l.y, l.x, rw.z, rw.w);
    uw[w] = vec4<f32>(l.z, l.w, 0.0, 0.0);
    uw[prm.n_particles + w] = r;
}
