// The entry point of the one-lane neighbour passes: after the pass's walk_uniforms() (prm, and
// cp where it has one, copied into invocation-private memory: common/params.wgsl), invocation
// lid of a workgroup of 128 takes the particle in cell order (cell_order.wgsl) and hands it to
// the pass's walk_particle(a). Included last; needs params.wgsl and cell_order.wgsl.

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    walk_uniforms();
    let a = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (a < prm.n_particles) {
        walk_particle(a);
    }
}
