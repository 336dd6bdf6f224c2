// The entry point of the subgroup forms of the per-particle binning passes, as
// common/per_particle.wgsl with the index from the subgroup's: each invocation of a workgroup of
// 128 takes PER_INVOCATION particles, consecutive lanes consecutive particles, calling the
// including shader's one_particle(i, lane, sgs). A lane past the last particle leaves, so such
// lanes are the tail of their subgroup. Included last; needs params.wgsl, the `prm` uniform and
// the SUBGROUP feature.

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(subgroup_id) sg_index: u32, @builtin(subgroup_invocation_id) lane: u32,
        @builtin(subgroup_size) sgs: u32) {
    let lid = sg_index * sgs + lane;
    for (var q = 0u; q < PER_INVOCATION; q = q + 1u) {
        let i = particle_index(wg, nwg, lid, q);
        if (i >= prm.n_particles) {
            return;
        }
        one_particle(i, lane, sgs);
    }
}
