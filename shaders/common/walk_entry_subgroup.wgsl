// The entry point of the subgroup forms of the neighbour passes: after the pass's
// walk_uniforms(), every lane of every subgroup (no early return: every lane takes part in the
// subgroup operations) hands its Lane to the pass's walk_lane(l). Included last; needs
// params.wgsl and subgroup_batch.wgsl.

// a lane: its index in the dispatch, its particle (in cell order; past the end, the last
// particle: batch_particle), whether it is inside the dispatch (`on`), its place in the
// subgroup and the subgroup's in the dispatch
struct Lane {
    i: u32,
    a: u32,
    on: bool,
    lane: u32,
    sgs: u32,
    sg_index: u32,
    wg: vec3<u32>,
    nwg: vec3<u32>,
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(subgroup_id) sg_index: u32, @builtin(subgroup_size) sgs: u32,
        @builtin(subgroup_invocation_id) lane: u32) {
    walk_uniforms();
    let i = batch_index(wg, nwg, sg_index, sgs, lane);
    walk_lane(Lane(i, batch_particle(i), i < prm.n_particles, lane, sgs, sg_index, wg, nwg));
}
