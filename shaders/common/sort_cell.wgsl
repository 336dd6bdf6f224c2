// The insertion sort of bin_sort_cells and bin_sort_cells_subgroup: one cell's slots [s, e) of
// `sorted` into ascending input index (p0.z). Needs the p0 and sorted bindings.

// the input index of the particle in slot k (an integer-valued float, exact below 2^24;
// index_u32: without lavapipe's scalar conversion per lane)
fn id_of(k: u32) -> u32 {
    return index_u32(p0[k].z);
}

// the cell [s, e) (one invocation sorts it)
fn sort_cell(s: u32, e: u32) {
    // the largest key so far: a cell left in order by the last reorder costs one key load per
    // particle
    var top = id_of(sorted[s]);
    for (var a = s + 1u; a < e; a = a + 1u) {
        let v = sorted[a];
        let key = id_of(v);
        if (key >= top) {
            top = key;
            continue;
        }
        var b = a;
        loop {
            if (b <= s || id_of(sorted[b - 1u]) <= key) {
                break;
            }
            sorted[b] = sorted[b - 1u];
            b = b - 1u;
        }
        sorted[b] = v;
    }
}
