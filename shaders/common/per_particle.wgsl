// The entry point of the simple per-particle passes: each invocation of a workgroup of 128 takes
// PER_INVOCATION particles (common/params.wgsl particle_index), calling the including shader's
// one_particle(i) for each. Included last; needs params.wgsl and the `prm` uniform.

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
