// The body of wall_extrapolation, shared by wall_extrapolation.wgsl (one lane, one particle) and
// wall_extrapolation_subgroup.wgsl (neighbour loads shared by a subgroup): a fluid particle's
// hydrostatic density, a wall particle's sums over its fluid neighbours (a two-sided one's left
// and right of it apart), and what the wall writes from them. See wall_extrapolation.wgsl for
// the terms. Declares the pass's bindings; needs params.wgsl, state.wgsl and kernel.wgsl;
// gives the walk its pair (neighbour_walk.wgsl).
#include "common/neighbour_walk.wgsl"

// the bindings of the pass, the same in its two forms
@group(0) @binding(0) var<uniform> prm_u: Params;
// prm in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(1) var<storage, read> st: State;
@group(0) @binding(2) var<storage, read> motions: array<Motion>;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> rpm: array<vec4<f32>>;
// uw[a]: (u_w, v_w, 0, 0) of a wall, (-, -, rho_h, -) of a fluid particle; uw[n + a]: the
// right side (p, rho, u_w, v_w) of a two-sided wall
@group(0) @binding(5) var<storage, read_write> uw: array<vec4<f32>>;

// w, p w, rho dx w, rho dy w, u w, v w
struct Sums {
    w: f32,
    pw: f32,
    rx: f32,
    ry: f32,
    ux: f32,
    uy: f32,
}

fn sums_zero() -> Sums {
    return Sums(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
}

fn finish(s: Sums, g: vec2<f32>, u_wall: vec2<f32>) -> vec4<f32> {
    if (s.w > 0.0) {
        let pw = (s.pw + g.x * s.rx + g.y * s.ry) / s.w;
        return vec4<f32>(pw, eos_inv(prm, pw), 2.0 * u_wall.x - s.ux / s.w, 2.0 * u_wall.y - s.uy / s.w);
    }
    return vec4<f32>(0.0, prm.rho0, u_wall.x, u_wall.y);
}

// a fluid particle: its hydrostatic density for fourtakas diffusion, once per particle (no u_w,
// which the neighbour passes take from pv, and no right side: the forces read it of two-sided
// walls only)
// (two phases: on its own phase's equation of state, cpu::phase::phase_walls)
fn fluid_rho_h(w: u32, flags: f32, y: f32) {
    var rh = 0.0;
    if (DIFFUSION == 2u) {
        if (TWO_PHASE) {
            rh = rho_hydro_phase(prm, phase_of(flags), y);
        } else {
            rh = rho_hydro(prm, y);
        }
    }
    uw[w].z = rh;
}

// the wall as the walk sees it: its position, and whether it is two-sided
struct WallOwn {
    pw: vec2<f32>,
    split: bool,
}

// the sums left (or of a one-sided wall) and right of the wall
struct WallAcc {
    l: Sums,
    r: Sums,
}

alias WalkOwn = WallOwn;
alias WalkAcc = WallAcc;

// the pass's uniforms into invocation-private memory, at its entry point's start
fn walk_uniforms() {
    prm = prm_u;
}

// the pair (wall, fluid neighbour with pv pf and rpm rf); a two-sided wall sums the fluid right
// of it (x_f > x_w) into acc.r, the rest into acc.l
fn wall_pair(o: WallOwn, pf: vec4<f32>, rf: vec2<f32>, acc: ptr<function, WallAcc>) {
    let d = separation(prm, o.pw, pf.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let wf = kernel_w(prm, sqrt(r2));
    if (o.split && d.x < 0.0) {
        (*acc).r = sums_plus((*acc).r, wf, d, pf, rf);
    } else {
        (*acc).l = sums_plus((*acc).l, wf, d, pf, rf);
    }
}

// the one-lane loop's pair: fluid neighbours only
fn walk_pair(o: WallOwn, f: u32, acc: ptr<function, WallAcc>) {
    let rf = rpm[f];
    if (kind_of(rf.w) != FLUID) {
        return;
    }
    wall_pair(o, pv[f], rf.xy, acc);
}

// s with one fluid neighbour's terms (kernel value wf, separation d, pv pf, rho and p rf)
fn sums_plus(s: Sums, wf: f32, d: vec2<f32>, pf: vec4<f32>, rf: vec2<f32>) -> Sums {
    return Sums(s.w + wf, s.pw + rf.y * wf, s.rx + rf.x * d.x * wf, s.ry + rf.x * d.y * wf, s.ux + pf.z * wf,
                s.uy + pf.w * wf);
}

// gravity less the wall's acceleration (a moving body's at st.t_eval)
fn wall_g(flags: f32) -> vec2<f32> {
    var acc = vec2<f32>(0.0);
    let b = body_of(flags);
    if (b != NO_BODY) {
        acc = motion_at(motions[b], st.t_eval)[2];
    }
    return vec2<f32>(prm.gx, prm.gy) - acc;
}

// wall w (flags rpm.w, pv pw4) from its sums: p and rho (the components of rpm that change:
// through lavapipe every component stored costs per lane), u_w, the right side; with two
// phases also g - a_w in uw.zw, which the forces' wall pairs take (cpu::phase::phase_walls)
fn wall_write(w: u32, flags: f32, pw4: vec4<f32>, split: bool, acc: WallAcc) {
    let g = wall_g(flags);
    let l = finish(acc.l, g, pw4.zw);
    var r = l;
    if (split) {
        r = finish(acc.r, g, pw4.zw);
    }
    rpm[w].x = l.y;
    rpm[w].y = l.x;
    var gw = vec2<f32>(0.0);
    if (TWO_PHASE) {
        gw = g;
    }
    uw[w] = vec4<f32>(l.z, l.w, gw.x, gw.y);
    uw[prm.n_particles + w] = r;
}
