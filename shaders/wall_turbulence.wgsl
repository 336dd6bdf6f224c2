// Dummy walls carry the Shepard average of the fluid's (nu_iso, nu_anti, k, eps); a wall
// particle with no fluid near gets zeros and the floors. Twin: src/cpu/turbulence.rs
#include "common/params.wgsl"
#include "common/particles_read.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"
#include "common/neighbour_walk.wgsl"

@group(0) @binding(20) var<storage, read_write> nu_k: array<vec4<f32>>;

// the Shepard sums: of the kernel, and of its product with the fluid's nu_k
struct WtAcc {
    sw: f32,
    s: vec4<f32>,
}

alias WalkOwn = vec2<f32>;
alias WalkAcc = WtAcc;

// the pass's uniforms into invocation-private memory, at its entry point's start
fn walk_uniforms() {
    prm = prm_u;
}

// fluid neighbours f of the wall at pw
fn walk_pair(pw: vec2<f32>, f: u32, acc: ptr<function, WtAcc>) {
    if (kind_of(rpm[f].w) != FLUID) {
        return;
    }
    let d = separation(prm, pw, pv[f].xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let wf = kernel_w(prm, sqrt(r2));
    (*acc).sw += wf;
    let t = nu_k[f];
    (*acc).s.x += wf * t.x;
    (*acc).s.y += wf * t.y;
    (*acc).s.z += wf * t.z;
    (*acc).s.w += wf * t.w;
}

// wall w's average (the entry point is common/walk_entry.wgsl)
fn walk_particle(w: u32) {
    if (kind_of(rpm[w].w) != WALL) {
        return;
    }
    let pw = pv[w].xy;
    var acc = WtAcc(0.0, vec4<f32>(0.0));
    neighbour_walk(pw, pw, &acc);
    let sw = acc.sw;
    let s = acc.s;
    if (sw > 0.0) {
        nu_k[w] = vec4<f32>(s.x / sw, s.y / sw, s.z / sw, s.w / sw);
    } else {
        nu_k[w] = vec4<f32>(0.0, 0.0, K_FLOOR, EPS_FLOOR);
    }
}

#include "common/walk_entry.wgsl"
