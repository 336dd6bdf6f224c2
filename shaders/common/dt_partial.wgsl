// The first stage of the time-step reduction, done at the end of the forces pass, which holds
// each fluid particle's u, a and eddy viscosity already (a dispatch of its own re-read them and
// cost about 0.1 ms through lavapipe however little it did): each workgroup's max of the terms
// (dt_terms in common/forces_pair.wgsl: |u|^2, |a|^2, |nu_iso| + |nu_anti|) over its fluid
// particles to ad[n + its index] (after the particles' entries: a binding of its own would be
// the pass's ninth storage buffer); dt_final reduces the partials. The maxima are taken on the
// bits (non-negative floats order as their bits), so the result is exact and does not depend on
// the order. The subgroup forms write one partial per subgroup instead
// (common/dt_partial_subgroup.wgsl), with no workgroup barrier: through lavapipe a barrier
// makes the whole shader run as coroutines switching through the workgroup's SIMD batches.
// Twin: src/cpu/dt_reduce.rs dt_reduce. Needs params.wgsl, the private `prm` and the `ad`
// binding.

var<workgroup> dt_wmax: array<atomic<u32>, 3>;

// an invocation's terms (or with subgroups, its subgroup's maxima) into the workgroup's
fn dt_partial_add(m: vec3<f32>) {
    if (m.x > 0.0) {
        atomicMax(&dt_wmax[0], bitcast<u32>(m.x));
    }
    if (m.y > 0.0) {
        atomicMax(&dt_wmax[1], bitcast<u32>(m.y));
    }
    if (m.z > 0.0) {
        atomicMax(&dt_wmax[2], bitcast<u32>(m.z));
    }
}

// after every invocation's dt_partial_add (uniform control flow): the workgroup's partial
fn dt_partial_write(wg: vec3<u32>, nwg: vec3<u32>, lid: u32) {
    workgroupBarrier();
    if (lid == 0u) {
        let m = vec3<f32>(bitcast<f32>(atomicLoad(&dt_wmax[0])), bitcast<f32>(atomicLoad(&dt_wmax[1])),
                          bitcast<f32>(atomicLoad(&dt_wmax[2])));
        ad[prm.n_particles + wg.y * nwg.x + wg.x] = vec4<f32>(m, 0.0);
    }
}

