// The body of the velocity-gradient loop, shared by velocity_gradient.wgsl (one lane, one
// particle) and velocity_gradient_subgroup.wgsl (neighbour loads shared by a subgroup): one pair
// (vg_pair) and what follows the loop (vg_finish). See velocity_gradient.wgsl for the terms.
// Declares the pass's own bindings (particles_read.wgsl the shared ones); needs params.wgsl,
// kernel.wgsl and closure.wgsl; gives the walk its pair
// (neighbour_walk.wgsl).
#include "common/neighbour_walk.wgsl"

// the bindings of the pass, the same in its two forms
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(19) var<storage, read_write> grad: array<vec4<f32>>;
// cp in invocation-private memory, copied at main's start, as prm is (common/params.wgsl)
@group(0) @binding(22) var<uniform> cp_u: ClosureP;
var<private> cp: ClosureP;

// the pass's uniforms into invocation-private memory, at its entry point's start
fn walk_uniforms() {
    prm = prm_u;
    cp = cp_u;
}

alias WalkOwn = VgOwn;
alias WalkAcc = VgAcc;

// the one-lane loop's pair: b's rpm and u_w loaded where the pair needs them
fn walk_pair(o: VgOwn, b: u32, acc: ptr<function, VgAcc>) {
    vg_pair(o, b, pv[b], vec4<f32>(0.0), vec2<f32>(0.0), false, acc);
}

// particle a, as the loop sees it
struct VgOwn {
    a: u32,
    pa: vec4<f32>,
    ua: vec2<f32>,
    // the wall law of the k-models: walls with the fluid's extrapolated (slip) velocity
    slip: bool,
    // rho_a (two phases: each neighbour weighed by its volume)
    ra: f32,
}

// the loop's sum
struct VgAcc {
    g: vec4<f32>,
}

fn vg_own(a: u32, ra: f32) -> VgOwn {
    // a fluid particle's u_w is its velocity (wall_extrapolation)
    let pa = pv[a];
    return VgOwn(a, pa, pa.zw, cp.wall_law == 1u, ra);
}

fn vg_acc() -> VgAcc {
    return VgAcc(vec4<f32>(0.0));
}

// the pair (a, b): b's rpm and uw.xy are arguments when `loaded`, else the pair loads them
// where it needs them, as the one-lane loop does
fn vg_pair(o: VgOwn, b: u32, pb: vec4<f32>, rb4_in: vec4<f32>, uwb: vec2<f32>, loaded: bool,
           acc: ptr<function, VgAcc>) {
    if (b == o.a) {
        return;
    }
    let d = separation(prm, o.pa.xy, pb.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let rb4 = rpm_of(b, rb4_in, loaded);
    let kb = kind_of(rb4.w);
    if (!(kb == FLUID || kb == WALL)) {
        return;
    }
    let gf = kernel_grad_factor(prm, sqrt(r2));
    let gx = gf * d.x;
    let gy = gf * d.y;
    // u_w of a fluid particle is its velocity (wall_extrapolation): uw for walls only
    var ub = uwb;
    if (!loaded) {
        ub = pb.zw;
        if (kb == WALL) {
            ub = uw[b].xy;
        }
    }
    if (o.slip && kb == WALL) {
        ub = 2.0 * pb.zw - ub;
    }
    // two phases: G_a = -sum_b V_b u_ab (x) grad_a w_ab once vg_finish takes -1/rho_a
    // (cpu::velocity_gradient::velocity_gradient_phases)
    var m = rb4.z;
    if (TWO_PHASE) {
        m = o.ra * rb4.z / rb4.x;
    }
    (*acc).g += gradient_term(m, o.ua, ub, gx, gy);
}

// after the loop, for a fluid particle of density rho_a: the gradient
fn vg_finish(o: VgOwn, rho_a: f32, acc: VgAcc) {
    let g = acc.g;
    let inv = -1.0 / rho_a;
    grad[o.a] = vec4<f32>(g.x * inv, g.y * inv, g.z * inv, g.w * inv);
}
