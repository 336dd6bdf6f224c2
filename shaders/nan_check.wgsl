// Flags the first non-finite fluid field: nan = 1 position, 2 velocity, 3 density, 4 pressure
// (the smallest code wins). Twin: src/cpu/nan_check.rs
#include "common/params.wgsl"
#include "common/state.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read_write> st: StateAtomic;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;

fn bad(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    let r = rpm[i];
    if (kind_of(r.w) != FLUID) {
        return;
    }
    let p = pv[i];
    var code = 0u;
    if (bad(r.y)) {
        code = 4u;
    }
    if (bad(r.x)) {
        code = 3u;
    }
    if (bad(p.z) || bad(p.w)) {
        code = 2u;
    }
    if (bad(p.x) || bad(p.y)) {
        code = 1u;
    }
    if (code != 0u) {
        // lowest code, then lowest particle index: (code << 28) | i, kept by atomicMin
        atomicMin(&st.nan, (code << 28u) | min(i, 0x0fffffffu));
    }
}

#include "common/per_particle.wgsl"
