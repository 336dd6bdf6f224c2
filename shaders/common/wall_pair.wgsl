// The body of wall_extrapolation, shared by wall_extrapolation.wgsl (one lane, one particle) and
// wall_extrapolation_subgroup.wgsl (neighbour loads shared by a subgroup): a fluid particle's
// hydrostatic density, a wall particle's sums over its fluid neighbours (a two-sided one's left
// and right of it apart), and what the wall writes from them. See wall_extrapolation.wgsl for
// the terms. Needs its bindings, params.wgsl, state.wgsl and kernel.wgsl.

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
fn fluid_rho_h(w: u32, y: f32) {
    var rh = 0.0;
    if (DIFFUSION == 2u) {
        rh = rho_hydro(prm, y);
    }
    uw[w].z = rh;
}

// the pair (wall at pw, fluid neighbour with pv pf and rpm rf); a two-sided wall (`split`) sums
// the fluid right of it (x_f > x_w) into sr, the rest into sl
fn wall_pair(pw: vec2<f32>, split: bool, pf: vec4<f32>, rf: vec2<f32>, sl: ptr<function, Sums>,
             sr: ptr<function, Sums>) {
    let d = separation(prm, pw, pf.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let wf = kernel_w(prm, sqrt(r2));
    if (split && d.x < 0.0) {
        sums_add(sr, wf, d, pf, rf);
    } else {
        sums_add(sl, wf, d, pf, rf);
    }
}

// one fluid neighbour's terms (kernel value wf, separation d, pv pf, rho and p rf) into s
fn sums_add(s: ptr<function, Sums>, wf: f32, d: vec2<f32>, pf: vec4<f32>, rf: vec2<f32>) {
    (*s).w += wf;
    (*s).pw += rf.y * wf;
    (*s).rx += rf.x * d.x * wf;
    (*s).ry += rf.x * d.y * wf;
    (*s).ux += pf.z * wf;
    (*s).uy += pf.w * wf;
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
// through lavapipe every component stored costs per lane), u_w, the right side
fn wall_write(w: u32, flags: f32, pw4: vec4<f32>, split: bool, sl: Sums, sr: Sums) {
    let g = wall_g(flags);
    let l = finish(sl, g, pw4.zw);
    var r = l;
    if (split) {
        r = finish(sr, g, pw4.zw);
    }
    rpm[w].x = l.y;
    rpm[w].y = l.x;
    uw[w] = vec4<f32>(l.z, l.w, 0.0, 0.0);
    uw[prm.n_particles + w] = r;
}
