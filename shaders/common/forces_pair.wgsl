// The body of the forces loop, shared by forces.wgsl (one lane, one particle) and
// forces_subgroup.wgsl (neighbour loads shared by a subgroup): what particle a brings
// (forces_own), one pair (forces_pair), and what follows the loop (forces_finish). See
// forces.wgsl for the terms. Declares the pass's own bindings (particles_read.wgsl the shared
// ones) and its overrides WITH_DENSITY and WITH_TURB_DIFFUSION; needs params.wgsl, kernel.wgsl
// and closure.wgsl; gives the walk its pair (neighbour_walk.wgsl).
//
// With WITH_TURB_DIFFUSION (the step's first evaluation, k-models) the loop also gives what k
// and eps need from the neighbours: their diffusion; the wall function of first-layer
// particles (from the same nearest wall particle, wall normal and friction velocity as the wall
// stress); and, for the models whose eddy viscosity needs no gradient (one-equation,
// k-epsilon: production_in_forces), the velocity gradient (velocity_gradient's sum, walls with
// the wall law's slip velocity) and from it the production. prod of a fluid particle is then
// (P, D_k, D_eps, 0), or (P, k_w, eps_w, 1) for a first-layer particle, whose k and eps
// turbulence_update sets to the wall function's. With free_surface_turbulence = "zero" the loop
// also sums div r, and a free-surface particle (div r < SURFACE_DIV) outside the first layer
// gets (P, K_FLOOR, EPS_FLOOR, 1): k and eps held at their floors.

// the bindings of the pass, the same in its two forms
// uw[a]: (u_w, v_w, 0, 0) of a wall, (-, -, rho_h, -) of a fluid particle; uw[n + a]: the
// right side (p, rho, u_w, v_w) of a two-sided wall
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;
@group(0) @binding(20) var<storage, read> nu_k: array<vec4<f32>>;
// cp in invocation-private memory, copied at main's start, as prm is (common/params.wgsl)
@group(0) @binding(22) var<uniform> cp_u: ClosureP;
var<private> cp: ClosureP;

// the pass's uniforms into invocation-private memory, at its entry point's start
fn walk_uniforms() {
    prm = prm_u;
    cp = cp_u;
}

// also the continuity equation in the same loop (see density_rate.wgsl for its terms)
override WITH_DENSITY: bool = false;
// also the diffusion of k and eps (k-models) into prod.yz:
// D_k = sum_b m_b (mu_k,a + mu_k,b)/(rho_a rho_b) (k_a - k_b) F_ab, mu_k = rho (nu0 + nu_T/sigma_k),
// D_eps likewise with sigma_eps, over fluid and wall neighbours (a wall's own rho)
override WITH_TURB_DIFFUSION: bool = false;
@group(0) @binding(21) var<storage, read_write> prod: array<vec4<f32>>;

#include "common/neighbour_walk.wgsl"

alias WalkOwn = FOwn;
alias WalkAcc = FAcc;

// the one-lane loop's pair: what forces_pair reads of b beyond pv loaded where it needs it
fn walk_pair(o: FOwn, b: u32, acc: ptr<function, FAcc>) {
    forces_pair(o, b, pv[b], vec4<f32>(0.0), FNb(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0)), false, acc);
}

// the velocity gradient and the production in the forces loop (see above)
fn production_in_forces() -> bool {
    return closure_production_in_forces();
}

// particle a, as the loop sees it
struct FOwn {
    a: u32,
    pa: vec4<f32>,
    uwa: vec4<f32>,
    ra4: vec4<f32>,
    ta: vec4<f32>,
    // mu_k and mu_eps of a (sigma_k, sigma_eps are set for the k-models only)
    mk_a: f32,
    me_a: f32,
    // k_a / rho_a of the (2/3) rho k term
    ka: f32,
    pra: f32,
    mua: f32,
    turb: bool,
    k_term: bool,
    law: bool,
    // k and eps held at their floors on the free surface (the sum of div r)
    fs: bool,
    // two phases: a's phase, its p and its phase's nu0 (one phase: 0, p, nu0)
    ph: u32,
    p: f32,
    nua: f32,
}

// the loop's sums
struct FAcc {
    a: vec2<f32>,
    // turbulent and pressure forces (the ratio)
    t: vec2<f32>,
    p: vec2<f32>,
    // continuity: velocity term, diffusion term; k and eps diffusion
    s: f32,
    dsum: f32,
    dk: f32,
    de: f32,
    // the velocity gradient sum (production_in_forces)
    g: vec4<f32>,
    // the wall law: nearest wall particle, wall normal, the viscous terms of wall pairs (laminar,
    // eddy), of which only the wall-normal part is kept
    r2min: f32,
    wall_u: vec2<f32>,
    n: vec2<f32>,
    wl: vec2<f32>,
    we: vec2<f32>,
    // div r = -sum_b V_b r_ab . grad_a w_ab (fs)
    divr: f32,
}

// b's data that the pair may read beyond pv: rpm[b] (an argument of its own), uw[b], uw[n + b]
// (the right side of a two-sided wall) and nu_k[b]; with `loaded` false the pair loads them
// itself where it needs them, as the one-lane loop does. What is b's alone comes loaded with
// the divisions done (forces_subgroup, candidate_terms): rpm.y holds p_b / rho_b^2, right.x the
// right side's p / rho^2, and uwb.w m_b / rho_b; the lane that loaded b divides once for the
// batch instead of every lane for itself, with the same operands, so the same bits
struct FNb {
    uwb: vec4<f32>,
    right: vec4<f32>,
    tb: vec4<f32>,
}

fn forces_own(a: u32, ra4: vec4<f32>) -> FOwn {
    let turb = closure_turbulent();
    var ta = vec4<f32>(0.0);
    if (turb) {
        ta = nu_k[a];
    }
    var ph = WATER;
    var nua = prm.nu0;
    if (TWO_PHASE) {
        ph = phase_of(ra4.w);
        nua = phase_nu0(prm, ph);
    }
    var mk_a = 0.0;
    var me_a = 0.0;
    if (WITH_TURB_DIFFUSION) {
        mk_a = ra4.x * (nua + ta.x * cp.inv_sigma_k);
        me_a = ra4.x * (nua + ta.x * cp.inv_sigma_eps);
    }
    let ka = ta.z / ra4.x;
    let ra = ra4.x;
    let k_term = closure_k_term();
    // a fluid particle's u_w is its velocity (wall_extrapolation)
    let pa = pv[a];
    return FOwn(a, pa, vec4<f32>(pa.zw, uw[a].z, 0.0), ra4, ta, mk_a, me_a, ka, ra4.y / (ra * ra), ra * nua, turb, k_term,
                cp.wall_law == 1u, WITH_TURB_DIFFUSION && closure_has_k() && cp.free_surface == 1u, ph, ra4.y, nua);
}

fn forces_acc() -> FAcc {
    return FAcc(vec2<f32>(prm.gx, prm.gy), vec2<f32>(0.0), vec2<f32>(0.0), 0.0, 0.0, 0.0, 0.0, vec4<f32>(0.0), 3.4e38,
                vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0), 0.0);
}

fn forces_pair(o: FOwn, b: u32, pb4: vec4<f32>, rb4_in: vec4<f32>, nb: FNb, loaded: bool, acc: ptr<function, FAcc>) {
    if (b == o.a) {
        return;
    }
    let d = separation(prm, o.pa.xy, pb4.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let rb4 = rpm_of(b, rb4_in, loaded);
    if (kind_of(rb4.w) == OUT) {
        return;
    }
    let ra = o.ra4.x;
    let gf = kernel_grad_factor(prm, sqrt(r2));
    let gx = gf * d.x;
    let gy = gf * d.y;
    let fab = (d.x * gx + d.y * gy) / (r2 + prm.eta2);
    // two phases: b's phase (a wall takes a's), whether the pair crosses the interface, and
    // b's phase's nu0 (a wall's: a's); cpu::forces Fields::pair_phase
    let fluid_b = kind_of(rb4.w) == FLUID;
    var phb = o.ph;
    var cross = false;
    var nub = o.nua;
    if (TWO_PHASE && fluid_b) {
        phb = phase_of(rb4.w);
        cross = phb != o.ph;
        nub = phase_nu0(prm, phb);
    }
    if (o.fs) {
        // m_b / rho_b (FNb: loaded with the division done), b's own density
        var vb = nb.uwb.w;
        if (!loaded || TWO_PHASE) {
            vb = rb4.z / rb4.x;
        }
        (*acc).divr -= vb * gf * r2;
    }
    if (WITH_DENSITY) {
        // b's own velocity and density, as in density_rate; two phases: rho_a V_b, the
        // water's over water and walls alone, the diffusion within a phase
        var mc = rb4.z;
        if (TWO_PHASE) {
            if (cross && o.ph == WATER) {
                mc = 0.0;
            } else {
                mc = ra * rb4.z / rb4.x;
            }
        }
        (*acc).s += mc * ((o.pa.z - pb4.z) * gx + (o.pa.w - pb4.w) * gy);
        if (DIFFUSION != 0u && fluid_b && !cross) {
            var drab = ra - rb4.x;
            if (DIFFUSION == 2u) {
                var rhb = nb.uwb.z;
                if (!loaded) {
                    rhb = uw[b].z;
                }
                drab -= o.uwa.z - rhb;
            }
            var mrb = nb.uwb.w;
            if (!loaded || TWO_PHASE) {
                mrb = rb4.z / rb4.x;
            }
            (*acc).dsum += mrb * drab * fab;
        }
    }
    // p_b / rho_b^2 (FNb: loaded with the division done)
    var pq = rb4.y;
    if (!loaded) {
        pq = rb4.y / (rb4.x * rb4.x);
    }
    var rb = rb4.x;
    // u_w of a fluid particle is its velocity (wall_extrapolation): load uw only for walls
    var ub = pb4.zw;
    if (kind_of(rb4.w) == WALL) {
        ub = nb.uwb.xy;
        if (!loaded) {
            ub = uw[b].xy;
        }
    }
    if (WITH_TURB_DIFFUSION && production_in_forces()) {
        // velocity_gradient's sum: b's own u_w (not the right side's); with the wall law, walls
        // take the fluid's extrapolated velocity 2 u_wall - u_w
        var ug = ub;
        if (o.law && kind_of(rb4.w) == WALL) {
            ug = 2.0 * pb4.zw - ub;
        }
        // two phases: rho_a V_b
        var mg = rb4.z;
        if (TWO_PHASE) {
            mg = ra * rb4.z / rb4.x;
        }
        (*acc).g += gradient_term(mg, o.uwa.xy, ug, gx, gy);
    }
    // two phases: b's p as a sees it (the loads keep it undivided)
    var pb = rb4.y;
    let right_side = two_sided_of(rb4.w) && d.x > 0.0;
    if (right_side) {
        var r = nb.right;
        if (!loaded) {
            r = uw[prm.n_particles + b];
            pq = r.x / (r.y * r.y);
        } else {
            pq = r.x;
        }
        pb = r.x;
        rb = r.y;
        ub = r.zw;
    }
    var pt = 0.0;
    var vis = 0.0;
    if (TWO_PHASE) {
        // m_b (p_a + p*) / (rho_a rho_b): p* b's pressure within a phase, across the interface
        // 2 (rho_b p_a + rho_a p_b) / (rho_a + rho_b) - p_a, of a wall a's own extrapolated to
        // it with the wall's g - a_w (uw.zw); across, the harmonic sum of mu; the air's
        // artificial viscosity between air particles (docs/physics.md section 7)
        let c = rb4.z / (ra * rb);
        var sum = o.p + pb;
        if (kind_of(rb4.w) == WALL) {
            var gw = nb.uwb.zw;
            if (!loaded) {
                gw = uw[b].zw;
            }
            sum = 2.0 * o.p - ra * (gw.x * d.x + gw.y * d.y);
        } else if (cross) {
            sum = 2.0 * (rb * o.p + ra * pb) / (ra + rb);
        }
        var mu = mu_sum(o.mua, rb * nub, cross);
        if (o.ph == AIR && phb == AIR && fluid_b) {
            mu += (ra + rb) * prm.nu_art;
        }
        pt = c * sum;
        vis = c * mu * fab;
    } else {
        pt = rb4.z * (o.pra + pq);
        vis = rb4.z * (o.mua + rb * prm.nu0) / (ra * rb) * fab;
    }
    let ux = o.uwa.x - ub.x;
    let uy = o.uwa.y - ub.y;
    let wall_pair = o.law && kind_of(rb4.w) == WALL;
    if (wall_pair) {
        (*acc).wl += vec2<f32>(vis * ux, vis * uy);
        var mrb = nb.uwb.w;
        if (!loaded || TWO_PHASE) {
            mrb = rb4.z / rb4.x;
        }
        (*acc).n -= mrb * vec2<f32>(gx, gy);
        if (r2 < (*acc).r2min) {
            (*acc).r2min = r2;
            (*acc).wall_u = pb4.zw;
        }
        (*acc).a.x -= pt * gx;
        (*acc).a.y -= pt * gy;
    } else {
        (*acc).a.x += -pt * gx + vis * ux;
        (*acc).a.y += -pt * gy + vis * uy;
    }
    if (o.turb) {
        var tb = nb.tb;
        if (!loaded) {
            tb = nu_k[b];
        }
        let ta = o.ta;
        // m_b F_ab / (rho_a rho_b): b's own density (diffusion, also right of a gate), the
        // right side's for the eddy terms
        let c_own = rb4.z / (ra * rb4.x) * fab;
        var cc = c_own;
        if (right_side) {
            cc = rb4.z / (ra * rb) * fab;
        }
        if (WITH_TURB_DIFFUSION) {
            if (TWO_PHASE) {
                // across the interface the harmonic sums
                (*acc).dk += c_own * mu_sum(o.mk_a, rb4.x * (nub + tb.x * cp.inv_sigma_k), cross) * (ta.z - tb.z);
                (*acc).de += c_own * mu_sum(o.me_a, rb4.x * (nub + tb.x * cp.inv_sigma_eps), cross) * (ta.w - tb.w);
            } else {
                (*acc).dk += c_own * (o.mk_a + rb4.x * (prm.nu0 + tb.x * cp.inv_sigma_k)) * (ta.z - tb.z);
                (*acc).de += c_own * (o.me_a + rb4.x * (prm.nu0 + tb.x * cp.inv_sigma_eps)) * (ta.w - tb.w);
            }
        }
        var iso = 0.0;
        if (TWO_PHASE) {
            iso = cc * mu_sum(ra * ta.x, rb * tb.x, cross);
        } else {
            iso = cc * (ra * ta.x + rb * tb.x);
        }
        var fx = iso * ux;
        var fy = iso * uy;
        // the antisymmetric part: a tensor eddy viscosity's only (nu_anti = 0 in the others)
        if (closure_tensor()) {
            let anti = cc * (ra * ta.y + rb * tb.y);
            fx = iso * ux + anti * uy;
            fy = iso * uy - anti * ux;
        }
        if (wall_pair) {
            (*acc).we += vec2<f32>(fx, fy);
            fx = 0.0;
            fy = 0.0;
        }
        if (o.k_term) {
            // two phases: m_b (2/3) (rho_a k_a + rho_b k_b) / (rho_a rho_b)
            var kt = 0.0;
            if (TWO_PHASE) {
                kt = rb4.z * (2.0 / 3.0) * (ta.z / rb + tb.z / ra);
            } else {
                kt = rb4.z * (2.0 / 3.0) * (o.ka + tb.z / rb);
            }
            fx -= kt * gx;
            fy -= kt * gy;
        }
        (*acc).t.x += fx;
        (*acc).t.y += fy;
        (*acc).p.x -= pt * gx;
        (*acc).p.y -= pt * gy;
    }
}

// (|u|^2, |a|^2, nu) of a fluid particle, 0 for the others: its terms of the time step, which
// the pass reduces to partials (common/dt_partial.wgsl, or dt_partial_subgroup.wgsl)
fn dt_terms(u: vec2<f32>, a: vec2<f32>, nu: f32) -> vec3<f32> {
    return vec3<f32>(dot(u, u), dot(a, a), nu);
}

// after the loop: the wall law, the turbulent force and its ratio, the outputs of particle a;
// returns its terms of the time step (common/dt_partial.wgsl)
fn forces_finish(o: FOwn, acc_in: FAcc) -> vec3<f32> {
    var acc = acc_in;
    let a = o.a;
    var ax = acc.a.x;
    var ay = acc.a.y;
    var tx = acc.t.x;
    var ty = acc.t.y;
    // with WITH_TURB_DIFFUSION, the wall function of a first-layer particle: k_w, eps_w
    // (turbulence_update sets them)
    var first_layer = false;
    var kw = 0.0;
    var ew = 0.0;
    if (o.law) {
        let y = max(sqrt(acc.r2min) - 0.5 * prm.dr, 0.1 * prm.dr);
        let n = acc.n;
        let nn = sqrt(n.x * n.x + n.y * n.y);
        if (acc.r2min < 3.4e38 && nn > 0.0) {
            let nx = n.x / nn;
            let ny = n.y / nn;
            let l = acc.wl.x * nx + acc.wl.y * ny;
            let e = acc.we.x * nx + acc.we.y * ny;
            ax += l * nx;
            ay += l * ny;
            tx += e * nx;
            ty += e * ny;
            let sv = along_wall(o.uwa.xy - acc.wall_u, vec2<f32>(nx, ny));
            let u_t = sqrt(sv.x * sv.x + sv.y * sv.y);
            // 0 where u_t is 0
            let u_star = friction_velocity(cp, u_t, y, o.nua);
            if (u_t > 0.0) {
                let cw = u_star * u_star * 2.0 * nn / u_t;
                tx -= cw * sv.x;
                ty -= cw * sv.y;
            }
            if (WITH_TURB_DIFFUSION && y < prm.dr) {
                first_layer = true;
                kw = max(u_star * u_star / sqrt(cp.c_mu_wall), K_FLOOR);
                ew = o.ta.w;
                if (closure_has_eps()) {
                    ew = max(u_star * u_star * u_star / (KAPPA * y), EPS_FLOOR);
                }
            }
        }
    }
    // a free-surface particle outside the first layer: k and eps held at their floors
    if (o.fs && !first_layer && acc.divr < SURFACE_DIV) {
        first_layer = true;
        kw = K_FLOOR;
        ew = EPS_FLOOR;
    }
    var ratio = 0.0;
    if (o.turb) {
        ax += tx;
        ay += ty;
        let px = acc.p.x;
        let py = acc.p.y;
        ratio = sqrt(tx * tx + ty * ty) / max(sqrt(px * px + py * py), 1e-30);
    }
    if (WITH_TURB_DIFFUSION) {
        var pr = prod[a].x;
        if (production_in_forces()) {
            let inv = -1.0 / o.ra4.x;
            let s = invariants(vec4<f32>(acc.g.x * inv, acc.g.y * inv, acc.g.z * inv, acc.g.w * inv)).x;
            pr = production_of(cp, o.ta.x, o.ta.z, o.ta.w, s);
        }
        if (first_layer) {
            prod[a] = vec4<f32>(pr, kw, ew, 1.0);
        } else {
            prod[a] = vec4<f32>(pr, acc.dk, acc.de, 0.0);
        }
    }
    if (WITH_DENSITY) {
        ad[a] = vec4<f32>(ax, ay, acc.s + prm.diff_coef * 2.0 * acc.dsum, ratio);
    } else {
        // ad.z stays (the components stored one by one: a CPU adapter loads and stores each
        // component of each lane on its own)
        ad[a].x = ax;
        ad[a].y = ay;
        ad[a].w = ratio;
    }
    // laminar: no eddy viscosity
    var nu = 0.0;
    if (o.turb) {
        nu = abs(o.ta.x) + abs(o.ta.y);
    }
    return dt_terms(o.pa.zw, vec2<f32>(ax, ay), nu);
}

// a particle that is not fluid: zero outputs
fn forces_not_fluid(a: u32) {
    if (WITH_DENSITY) {
        ad[a] = vec4<f32>(0.0);
    } else {
        ad[a].x = 0.0;
        ad[a].y = 0.0;
        ad[a].w = 0.0;
    }
    if (WITH_TURB_DIFFUSION) {
        prod[a] = vec4<f32>(0.0);
    }
}
