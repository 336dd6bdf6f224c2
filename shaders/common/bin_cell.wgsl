// The out-of-domain flag and the cell of one particle, shared by bin_count and
// bin_count_subgroup: a fluid particle outside the domain box is flagged OUT and counted in
// escaped (a non-finite position is left for nan_check); an OUT particle has no cell (NONE).
// Writes cell[i]. Needs params.wgsl, state.wgsl and the st, pv, rpm and cell bindings.

fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// `flag`: whether to flag particles outside the domain box (not after the reorder, bin_cells)
fn flag_and_cell(i: u32, flag: bool) -> u32 {
    // the flags only (a particle flagged OUT keeps rho, p and mass)
    let f = rpm[i].w;
    let p = pv[i].xy;
    var kind = kind_of(f);
    if (flag && kind == FLUID && finite(p.x) && finite(p.y)) {
        let inside = p.x >= prm.domain_min.x && p.x <= prm.domain_max.x
            && p.y >= prm.domain_min.y && p.y <= prm.domain_max.y;
        if (!inside) {
            rpm[i].w = with_kind(f, OUT);
            atomicAdd(&st.escaped, 1u);
            kind = OUT;
        }
    }
    var c = NONE;
    if (kind != OUT) {
        c = cell_of(prm, p);
    }
    cell[i] = c;
    return c;
}
