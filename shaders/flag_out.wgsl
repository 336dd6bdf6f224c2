// Fluid particles outside the domain box are flagged OUT and counted. A non-finite position is
// left for nan_check. Twin: src/cpu/flag_out.rs
#include "common/params.wgsl"

struct StateAtomic {
    t_hi: f32, t_lo: f32, dt: f32, t_out: f32, t_eval: f32, step: u32,
    escaped: atomic<u32>,
    nan: atomic<u32>,
    umax: f32, amax: f32, dt_min: f32, dt_max: f32,
}

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read_write> st: StateAtomic;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;

fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = flat_index(wg, nwg, lid, 128u);
    if (i >= prm.n_particles) {
        return;
    }
    let r = rpm[i];
    let p = pv[i];
    if (kind_of(r.w) != FLUID || !(finite(p.x) && finite(p.y))) {
        return;
    }
    let inside = p.x >= prm.domain_min.x && p.x <= prm.domain_max.x
        && p.y >= prm.domain_min.y && p.y <= prm.domain_max.y;
    if (!inside) {
        rpm[i] = vec4<f32>(r.xyz, with_kind(r.w, OUT));
        atomicAdd(&st.escaped, 1u);
    }
}
