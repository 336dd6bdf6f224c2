// Cell order for the neighbour passes: invocation i handles particle sorted[i], so that
// neighbouring invocations (one SIMD batch on a CPU adapter, one warp on a GPU) take particles
// of the same cell, with the same neighbour cells and loop lengths. bin_scatter appends the
// particles outside every cell after the binned ones, so sorted holds every particle once.
// Needs the `prm` uniform and the `sorted` binding of the including shader.

// The particle of invocation i; n_particles (no particle) past the end.
fn particle_in_cell_order(i: u32) -> u32 {
    if (i >= prm.n_particles) {
        return prm.n_particles;
    }
    return sorted[i];
}
