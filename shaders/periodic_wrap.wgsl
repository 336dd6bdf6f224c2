// Wrap x into the period, every particle (moving walls too). Twin: src/cpu/periodic_wrap.rs
#include "common/params.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read_write> pv: array<vec4<f32>>;

// one particle (PER_INVOCATION of them per invocation: common/params.wgsl particle_index)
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

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    for (var q = 0u; q < PER_INVOCATION; q = q + 1u) {
        let i = particle_index(wg, nwg, lid, q);
        if (i >= prm.n_particles) {
            return;
        }
        one_particle(i);
    }
}
