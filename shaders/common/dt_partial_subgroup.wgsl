// The subgroup forms' partials of the time step (common/dt_partial.wgsl), one per subgroup and
// no workgroup barrier. Needs params.wgsl, the private `prm`, the SUBGROUP feature and the `ad`
// binding.

// Partials per workgroup of a subgroup form: 128 / the adapter's smallest subgroup size (set by
// the host; a slot of a wider subgroup's workgroup stays 0, as the buffer was made)
override DT_PARTIALS_PER_GROUP: u32 = 16u;

// The subgroup forms' partial, in place of dt_partial_add and dt_partial_write: the subgroup's
// maxima of every lane's terms `m` (0 for a lane without a fluid particle) to its own slot,
// ad[n + workgroup index * DT_PARTIALS_PER_GROUP + subgroup index]. Every lane calls it.
fn dt_partial_subgroup(wg: vec3<u32>, nwg: vec3<u32>, sg_index: u32, lane: u32, m: vec3<f32>) {
    let s = vec3<f32>(subgroupMax(m.x), subgroupMax(m.y), subgroupMax(m.z));
    if (lane == 0u) {
        ad[prm.n_particles + (wg.y * nwg.x + wg.x) * DT_PARTIALS_PER_GROUP + sg_index] = vec4<f32>(s, 0.0);
    }
}
