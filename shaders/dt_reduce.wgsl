// First stage of the time-step reduction: each workgroup's max |u|^2, |a|^2 and eddy
// viscosity |nu_iso| + |nu_anti| over fluid particles (grid-stride loop). Twin: src/cpu/dt_reduce.rs dt_reduce
#include "common/params.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ad: array<vec4<f32>>;
@group(0) @binding(14) var<storage, read_write> partial: array<vec4<f32>>;
@group(0) @binding(20) var<storage, read> nu_k: array<vec4<f32>>;

// = src/gpu/solver.rs REDUCE_WG: a narrow workgroup pays few barrier rounds on a CPU adapter
// (llvmpipe, as far as we know, switches through every SIMD batch of the workgroup at each;
// measured: notes/2026-12-12-session-7.md)
const WG: u32 = 64u;
var<workgroup> bu: array<f32, WG>;
var<workgroup> ba: array<f32, WG>;
var<workgroup> bn: array<f32, WG>;

@compute @workgroup_size(64)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    var u2 = 0.0;
    var a2 = 0.0;
    var nt = 0.0;
    let stride = nwg.x * WG;
    let turb = CLOSURE != 0u;
    for (var i = wg.x * WG + lid; i < prm.n_particles; i = i + stride) {
        if (kind_of(rpm[i].w) == FLUID) {
            let u = pv[i].zw;
            let a = ad[i].xy;
            u2 = max(u2, dot(u, u));
            a2 = max(a2, dot(a, a));
            // laminar: no eddy viscosity to read
            if (turb) {
                let t = nu_k[i];
                nt = max(nt, abs(t.x) + abs(t.y));
            }
        }
    }
    bu[lid] = u2;
    ba[lid] = a2;
    bn[lid] = nt;
    workgroupBarrier();
    for (var off = WG / 2u; off > 0u; off = off / 2u) {
        if (lid < off) {
            bu[lid] = max(bu[lid], bu[lid + off]);
            ba[lid] = max(ba[lid], ba[lid + off]);
            bn[lid] = max(bn[lid], bn[lid + off]);
        }
        workgroupBarrier();
    }
    if (lid == 0u) {
        partial[wg.x] = vec4<f32>(bu[0], ba[0], bn[0], 0.0);
    }
}
