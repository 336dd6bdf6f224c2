// Momentum: gravity, pressure and Morris viscous terms; with a closure the eddy viscosity
// (nu_iso I + nu_anti J, J = [[0, 1], [-1, 0]]), the (2/3) rho k term of the k-models, and the
// ratio |F_turbulent| / |F_pressure| in ad.w. A fluid particle right of a two-sided wall
// particle takes that particle's right-side (p, rho, u_w). With a wall law (k-models), wall
// pairs keep only the wall-normal part of their viscous terms; the log-law wall stress acts
// along the wall, spread by the gradient of the wall's volume fraction (see
// src/cpu/forces.rs for the exact form). With WITH_DENSITY (pipelines "forces_density*",
// for an integrator that takes both at the same state) the same neighbour loop also gives
// d rho/dt in ad.z, term for term as density_rate does; with WITH_TURB_DIFFUSION
// ("*_diffusion", k-models, once per step) the diffusion of k and eps in prod.yz.
// Twin: src/cpu/forces.rs (its `Also` for the variants; density_rate.rs for the continuity terms)
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
// uw[a]: (u_w, v_w, rho_h, 0); uw[n + a]: the right side (p, rho, u_w, v_w) of a two-sided wall
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(20) var<storage, read> nu_k: array<vec4<f32>>;
@group(0) @binding(22) var<uniform> cp: ClosureP;

// also the continuity equation in the same loop (see density_rate.wgsl for its terms)
override WITH_DENSITY: bool = false;
// also the diffusion of k and eps (k-models) into prod.yz:
// D_k = sum_b m_b (mu_k,a + mu_k,b)/(rho_a rho_b) (k_a - k_b) F_ab, mu_k = rho (nu0 + nu_T/sigma_k),
// D_eps likewise with sigma_eps, over fluid and wall neighbours (a wall's own rho)
override WITH_TURB_DIFFUSION: bool = false;
@group(0) @binding(21) var<storage, read_write> prod: array<vec4<f32>>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let a = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (a >= prm.n_particles) {
        return;
    }
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        if (WITH_DENSITY) {
            ad[a] = vec4<f32>(0.0);
        } else {
            ad[a] = vec4<f32>(0.0, 0.0, ad[a].z, 0.0);
        }
        if (WITH_TURB_DIFFUSION) {
            prod[a] = vec4<f32>(prod[a].x, 0.0, 0.0, 0.0);
        }
        return;
    }
    let turb = prm.closure != 0u;
    let k_term = prm.closure >= 3u;
    var ta = vec4<f32>(0.0);
    if (turb) {
        ta = nu_k[a];
    }
    // mu_k and mu_eps of a (sigma_k, sigma_eps are set for the k-models only)
    var mk_a = 0.0;
    var me_a = 0.0;
    if (WITH_TURB_DIFFUSION) {
        mk_a = ra4.x * (prm.nu0 + ta.x * cp.inv_sigma_k);
        me_a = ra4.x * (prm.nu0 + ta.x * cp.inv_sigma_eps);
    }
    // k_a / rho_a of the (2/3) rho k term
    let ka = ta.z / ra4.x;
    var dk = 0.0;
    var de = 0.0;
    var tx = 0.0;
    var ty = 0.0;
    var px = 0.0;
    var py = 0.0;
    let pa = pv[a];
    let uwa = uw[a];
    let ua = uwa.xy;
    // continuity sums: velocity term, diffusion term
    var s = 0.0;
    var dsum = 0.0;
    let ra = ra4.x;
    let pra = ra4.y / (ra * ra);
    let mua = ra * prm.nu0;
    var ax = prm.gx;
    var ay = prm.gy;
    let law = k_term && cp.wall_function != 2u;
    var r2min = 3.4e38;
    var wall_u = vec2<f32>(0.0);
    var n = vec2<f32>(0.0);
    // viscous terms of wall pairs (laminar, eddy): only their wall-normal part is kept
    var wl = vec2<f32>(0.0);
    var we = vec2<f32>(0.0);
    let r2max = prm.radius * prm.radius;
    let c = cell_of(prm, pa.xy);
    if (c != NONE) {
        for (var oy = -i32(prm.reach); oy <= i32(prm.reach); oy = oy + 1) {
            let runs = row_runs(prm, c, oy);
            for (var g = 0; g < 2; g = g + 1) {
                let kend = start[runs[g].y];
                for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    if (b == a) {
                        continue;
                    }
                    let pb4 = pv[b];
                    let d = separation(prm, pa.xy, pb4.xy);
                    let r2 = dot(d, d);
                    if (r2 >= r2max) {
                        continue;
                    }
                    let rb4 = rpm[b];
                    if (kind_of(rb4.w) == OUT) {
                        continue;
                    }
                    let gf = kernel_grad_factor(prm, sqrt(r2));
                    let gx = gf * d.x;
                    let gy = gf * d.y;
                    let fab = (d.x * gx + d.y * gy) / (r2 + prm.eta2);
                    if (WITH_DENSITY) {
                        // b's own velocity and density, as in density_rate
                        s += rb4.z * ((pa.z - pb4.z) * gx + (pa.w - pb4.w) * gy);
                        if (prm.diffusion != 0u && kind_of(rb4.w) == FLUID) {
                            var drab = ra - rb4.x;
                            if (prm.diffusion == 2u) {
                                drab -= uwa.z - uw[b].z;
                            }
                            dsum += rb4.z / rb4.x * drab * fab;
                        }
                    }
                    var pb = rb4.y;
                    var rb = rb4.x;
                    // u_w of a fluid particle is its velocity (wall_extrapolation): load uw only for walls
                    var ub = pb4.zw;
                    if (kind_of(rb4.w) == WALL) {
                        ub = uw[b].xy;
                    }
                    let right_side = two_sided_of(rb4.w) && d.x > 0.0;
                    if (right_side) {
                        let r = uw[prm.n_particles + b];
                        pb = r.x;
                        rb = r.y;
                        ub = r.zw;
                    }
                    let pt = rb4.z * (pra + pb / (rb * rb));
                    let vis = rb4.z * (mua + rb * prm.nu0) / (ra * rb) * fab;
                    let ux = ua.x - ub.x;
                    let uy = ua.y - ub.y;
                    let wall_pair = law && kind_of(rb4.w) == WALL;
                    if (wall_pair) {
                        wl += vec2<f32>(vis * ux, vis * uy);
                        n -= rb4.z / rb4.x * vec2<f32>(gx, gy);
                        if (r2 < r2min) {
                            r2min = r2;
                            wall_u = pb4.zw;
                        }
                        ax -= pt * gx;
                        ay -= pt * gy;
                    } else {
                        ax += -pt * gx + vis * ux;
                        ay += -pt * gy + vis * uy;
                    }
                    if (turb) {
                        let tb = nu_k[b];
                        // m_b F_ab / (rho_a rho_b): b's own density (diffusion, also right of a
                        // gate), the right side's for the eddy terms
                        let c_own = rb4.z / (ra * rb4.x) * fab;
                        var cc = c_own;
                        if (right_side) {
                            cc = rb4.z / (ra * rb) * fab;
                        }
                        if (WITH_TURB_DIFFUSION) {
                            dk += c_own * (mk_a + rb4.x * (prm.nu0 + tb.x * cp.inv_sigma_k)) * (ta.z - tb.z);
                            de += c_own * (me_a + rb4.x * (prm.nu0 + tb.x * cp.inv_sigma_eps)) * (ta.w - tb.w);
                        }
                        let iso = cc * (ra * ta.x + rb * tb.x);
                        let anti = cc * (ra * ta.y + rb * tb.y);
                        var fx = iso * ux + anti * uy;
                        var fy = iso * uy - anti * ux;
                        if (wall_pair) {
                            we += vec2<f32>(fx, fy);
                            fx = 0.0;
                            fy = 0.0;
                        }
                        if (k_term) {
                            let kt = rb4.z * (2.0 / 3.0) * (ka + tb.z / rb);
                            fx -= kt * gx;
                            fy -= kt * gy;
                        }
                        tx += fx;
                        ty += fy;
                        px -= pt * gx;
                        py -= pt * gy;
                    }
                }
            }
        }
    }
    if (law) {
        let y = max(sqrt(r2min) - 0.5 * prm.dr, 0.1 * prm.dr);
        let nn = sqrt(n.x * n.x + n.y * n.y);
        if (r2min < 3.4e38 && nn > 0.0) {
            let nx = n.x / nn;
            let ny = n.y / nn;
            let l = wl.x * nx + wl.y * ny;
            let e = we.x * nx + we.y * ny;
            ax += l * nx;
            ay += l * ny;
            tx += e * nx;
            ty += e * ny;
            let sv = along_wall(ua - wall_u, vec2<f32>(nx, ny));
            let u_t = sqrt(sv.x * sv.x + sv.y * sv.y);
            if (u_t > 0.0) {
                let u_star = friction_velocity(cp, u_t, y, prm.nu0);
                let cw = u_star * u_star * 2.0 * nn / u_t;
                tx -= cw * sv.x;
                ty -= cw * sv.y;
            }
        }
    }
    var ratio = 0.0;
    if (turb) {
        ax += tx;
        ay += ty;
        ratio = sqrt(tx * tx + ty * ty) / max(sqrt(px * px + py * py), 1e-30);
    }
    if (WITH_TURB_DIFFUSION) {
        prod[a] = vec4<f32>(prod[a].x, dk, de, 0.0);
    }
    if (WITH_DENSITY) {
        ad[a] = vec4<f32>(ax, ay, s + prm.diff_coef * 2.0 * dsum, ratio);
    } else {
        ad[a] = vec4<f32>(ax, ay, ad[a].z, ratio);
    }
}
