// The pair of the continuity loop, shared by density_rate.wgsl (one lane, one particle) and
// density_rate_subgroup.wgsl (neighbour loads shared by a subgroup). See density_rate.wgsl for
// the terms. Declares the pass's own bindings (particles_read.wgsl the shared ones); needs
// params.wgsl and kernel.wgsl; gives the walk its pair
// (neighbour_walk.wgsl).
#include "common/neighbour_walk.wgsl"

// the bindings of the pass, the same in its two forms
// uw.z: hydrostatic density of fluid particles (wall_extrapolation)
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;

alias WalkOwn = DrOwn;
alias WalkAcc = vec2<f32>;

// the pass's uniforms into invocation-private memory, at its entry point's start
fn walk_uniforms() {
    prm = prm_u;
}

// the one-lane loop's pair: b's rpm and hydrostatic density loaded where the pair needs them
fn walk_pair(o: DrOwn, b: u32, acc: ptr<function, vec2<f32>>) {
    dr_pair(o, b, pv[b], vec4<f32>(0.0), 0.0, false, acc);
}

// particle a, as the loop sees it: its index, pv, rho, hydrostatic density (uw.z) and phase
struct DrOwn {
    a: u32,
    pa: vec4<f32>,
    ra: f32,
    rha: f32,
    ph: u32,
}

// the pair (a, b); acc = (velocity term, diffusion term). b's rpm and hydrostatic density are
// arguments when `loaded`, else the pair loads them where it needs them, as the one-lane loop does.
// A loaded rpm carries m_b / rho_b in .y (p_b, which the pair does not read), computed once by
// the lane that loaded b (density_rate_subgroup) instead of by every lane of the batch: the same
// division, so the same bits
fn dr_pair(o: DrOwn, b: u32, pb: vec4<f32>, rb4_in: vec4<f32>, rhb_in: f32, loaded: bool,
           acc: ptr<function, vec2<f32>>) {
    if (b == o.a) {
        return;
    }
    let d = separation(prm, o.pa.xy, pb.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let rb4 = rpm_of(b, rb4_in, loaded);
    let gf = kernel_grad_factor(prm, sqrt(r2));
    let gx = gf * d.x;
    let gy = gf * d.y;
    // two phases: rho_a sum_b V_b u_ab . grad_a w_ab, the water's over water and walls alone,
    // and the diffusion within a phase (cpu::density_rate::density_rate_phases)
    var m = rb4.z;
    var cross = false;
    if (TWO_PHASE) {
        cross = kind_of(rb4.w) == FLUID && phase_of(rb4.w) != o.ph;
        if (cross && o.ph == WATER) {
            m = 0.0;
        } else {
            m = o.ra * rb4.z / rb4.x;
        }
    }
    (*acc).x += m * ((o.pa.z - pb.z) * gx + (o.pa.w - pb.w) * gy);
    if (DIFFUSION != 0u && kind_of(rb4.w) == FLUID && !cross) {
        let fab = (d.x * gx + d.y * gy) / (r2 + prm.eta2);
        var drab = o.ra - rb4.x;
        if (DIFFUSION == 2u) {
            var rhb = rhb_in;
            if (!loaded) {
                rhb = uw[b].z;
            }
            drab -= o.rha - rhb;
        }
        var mrb = rb4.y;
        if (!loaded) {
            mrb = rb4.z / rb4.x;
        }
        (*acc).y += mrb * drab * fab;
    }
}
