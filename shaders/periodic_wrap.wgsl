// Wrap x into the period, every particle (moving walls too). Twin: src/cpu/periodic_wrap.rs
#include "common/params.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read_write> pv: array<vec4<f32>>;

// one particle (the entry point, common/per_particle.wgsl, takes PER_INVOCATION an invocation)
fn one_particle(i: u32) {
    if (PERIODIC == 0u) {
        return;
    }
    var p = pv[i];
    let x0 = prm.domain_min.x;
    let l = period(prm);
    if (p.x < x0 || p.x >= x0 + l) {
        var x = p.x - l * floor((p.x - x0) / l);
        if (x >= x0 + l) {
            x = x - l;
        }
        p.x = x;
        pv[i] = p;
    }
}

#include "common/per_particle.wgsl"
