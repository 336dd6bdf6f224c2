// Each fluid particle's distance to the wall and the wall's friction velocity there, for the
// eddy viscosity damped towards walls (closure.wall = "damped", docs/physics.md 4.1): over its
// wall neighbours, the nearest wall particle w, y = max(|r_aw| - dr/2, 0.1 dr), the wall normal
// n = -sum_w V_w grad_a w_aw, u_t the speed of u_a - u_w along the wall (the whole relative
// speed where n is 0) and u* from u_t at y by the case's law (smooth where it has none).
// wall_y[a] = (y, u*), (-1, 0) with no wall particle in the support, (0, 0) off the fluid; the
// closure pass turns them into the factor on nu_T (wall_damping, common/closure.wgsl).
// Twin: src/cpu/wall_distance.rs
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"
#include "common/neighbour_walk.wgsl"

// cp in invocation-private memory, copied at main's start, as prm is (common/params.wgsl)
@group(0) @binding(22) var<uniform> cp_u: ClosureP;
var<private> cp: ClosureP;

// the pass's uniforms into invocation-private memory, at its entry point's start
fn walk_uniforms() {
    prm = prm_u;
    cp = cp_u;
}
@group(0) @binding(26) var<storage, read_write> wall_y: array<vec2<f32>>;

// particle a and its position as the walk sees them
struct WdOwn {
    a: u32,
    pa: vec2<f32>,
}

// the nearest wall particle's squared distance and velocity, and the sum for the wall normal
struct WdAcc {
    r2min: f32,
    wall_u: vec2<f32>,
    n: vec2<f32>,
}

alias WalkOwn = WdOwn;
alias WalkAcc = WdAcc;

// wall neighbours only
fn walk_pair(o: WdOwn, b: u32, acc: ptr<function, WdAcc>) {
    if (b == o.a) {
        return;
    }
    let pb = pv[b];
    let d = separation(prm, o.pa, pb.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let rb4 = rpm[b];
    if (kind_of(rb4.w) != WALL) {
        return;
    }
    let gf = kernel_grad_factor(prm, sqrt(r2));
    let vb = rb4.z / rb4.x;
    (*acc).n.x -= vb * gf * d.x;
    (*acc).n.y -= vb * gf * d.y;
    if (r2 < (*acc).r2min) {
        (*acc).r2min = r2;
        (*acc).wall_u = pb.zw;
    }
}

// particle a's wall distance and friction velocity (the entry point is common/walk_entry.wgsl)
fn walk_particle(a: u32) {
    if (kind_of(rpm[a].w) != FLUID) {
        wall_y[a] = vec2<f32>(0.0);
        return;
    }
    let pa = pv[a];
    var acc = WdAcc(3.4e38, vec2<f32>(0.0), vec2<f32>(0.0));
    neighbour_walk(WdOwn(a, pa.xy), pa.xy, &acc);
    let r2min = acc.r2min;
    let wall_u = acc.wall_u;
    let n = acc.n;
    if (r2min == 3.4e38) {
        wall_y[a] = vec2<f32>(-1.0, 0.0);
        return;
    }
    let y = max(sqrt(r2min) - 0.5 * prm.dr, 0.1 * prm.dr);
    let rel = pa.zw - wall_u;
    let nn = sqrt(n.x * n.x + n.y * n.y);
    var s = rel;
    if (nn > 0.0) {
        s = along_wall(rel, vec2<f32>(n.x / nn, n.y / nn));
    }
    let u_t = sqrt(s.x * s.x + s.y * s.y);
    var law = cp;
    if (law.wall_function == 2u) {
        law.wall_function = 0u;
    }
    wall_y[a] = vec2<f32>(y, friction_velocity(law, u_t, y, prm.nu0));
}

#include "common/walk_entry.wgsl"
