// Runs of equal keys over consecutive lanes of a subgroup, for the atomics of the binning
// passes' subgroup forms: the lane heading a run adds the run's length at once, for all of it.
// Consecutive lanes take consecutive particles, which come in cell order after the reorder of
// every submission's first step, so most runs are a whole cell (bin_count_subgroup,
// bin_scatter_subgroup). Equal keys in lanes that are not consecutive
// make runs of their own: fewer lanes per atomic, the same sums. Needs the SUBGROUP feature;
// every lane of a subgroup calls it, except lanes past the dispatch's end, which are the tail
// of their subgroup (common/per_particle_subgroup.wgsl).

struct Run {
    // this lane heads its run
    head: bool,
    // the run's length, on its head lane
    len: u32,
    // the lane heading this lane's run
    first: u32,
}

fn run_of(key: u32, lane: u32, sgs: u32) -> Run {
    // the ballots below hold 32 lanes: a wider subgroup takes one lane per run
    if (sgs > 32u) {
        return Run(true, 1u, lane);
    }
    let prev = subgroupShuffleUp(key, 1u);
    let head = lane == 0u || prev != key;
    let heads = subgroupBallot(head).x;
    let lanes_on = countOneBits(subgroupBallot(true).x);
    // the lanes up to this one
    let upto = select((2u << lane) - 1u, 0xffffffffu, lane >= 31u);
    let later = heads & ~upto;
    var next = lanes_on;
    if (later != 0u) {
        next = countTrailingZeros(later);
    }
    return Run(head, next - lane, 31u - countLeadingZeros(heads & upto));
}
