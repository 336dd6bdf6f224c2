// (G_a)_ij = du_i/dx_j = -(1/rho_a) sum_b m_b (u_a - u_b)_i (grad_a w_ab)_j over fluid and wall
// neighbours, walls with u_w; with the momentum wall function, walls with the fluid's
// extrapolated velocity 2 u_wall - u_w, and the same loop gives the log-law wall function
// (PHYSICS.md 4.1; first-layer fluid particles get k = u*^2/sqrt(C_mu), eps = u*^3/(kappa y);
// exact form in src/cpu/wall_function.rs). Twin: src/cpu/velocity_gradient.rs
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(19) var<storage, read_write> grad: array<vec4<f32>>;
@group(0) @binding(20) var<storage, read_write> nu_k: array<vec4<f32>>;
@group(0) @binding(22) var<uniform> cp: ClosureP;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let a = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (a >= prm.n_particles) {
        return;
    }
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        grad[a] = vec4<f32>(0.0);
        return;
    }
    let pa = pv[a];
    let ua = uw[a].xy;
    var g = vec4<f32>(0.0);
    // the wall law of the k-models: slip walls in the gradient, and the wall function
    let slip = prm.closure >= 3u && cp.wall_function != 2u;
    var r2min = 3.4e38;
    var wall_u = vec2<f32>(0.0);
    var n = vec2<f32>(0.0);
    let r2max = prm.radius * prm.radius;
    let c = cell_of(prm, pa.xy);
    if (c != NONE) {
        for (var oy = -i32(prm.reach); oy <= i32(prm.reach); oy = oy + 1) {
            let runs = row_runs(prm, c, oy);
            for (var q = 0; q < 2; q = q + 1) {
                let kend = start[runs[q].y];
                for (var k = start[runs[q].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    if (b == a) {
                        continue;
                    }
                    let d = separation(prm, pa.xy, pv[b].xy);
                    let r2 = dot(d, d);
                    if (r2 >= r2max) {
                        continue;
                    }
                    let rb4 = rpm[b];
                    let kb = kind_of(rb4.w);
                    if (!(kb == FLUID || kb == WALL)) {
                        continue;
                    }
                    let gf = kernel_grad_factor(prm, sqrt(r2));
                    let gx = gf * d.x;
                    let gy = gf * d.y;
                    var ub = uw[b].xy;
                    if (slip && kb == WALL) {
                        let vb = pv[b].zw;
                        ub = 2.0 * vb - ub;
                        n.x -= gf * d.x;
                        n.y -= gf * d.y;
                        if (r2 < r2min) {
                            r2min = r2;
                            wall_u = vb;
                        }
                    }
                    let du = ua.x - ub.x;
                    let dv = ua.y - ub.y;
                    g.x += rb4.z * du * gx;
                    g.y += rb4.z * du * gy;
                    g.z += rb4.z * dv * gx;
                    g.w += rb4.z * dv * gy;
                }
            }
        }
    }
    let inv = -1.0 / ra4.x;
    grad[a] = vec4<f32>(g.x * inv, g.y * inv, g.z * inv, g.w * inv);
    if (!slip || r2min == 3.4e38) {
        return;
    }
    let y = max(sqrt(r2min) - 0.5 * prm.dr, 0.1 * prm.dr);
    let nn = sqrt(n.x * n.x + n.y * n.y);
    if (y >= prm.dr || nn <= 0.0) {
        return;
    }
    let tv = along_wall(pa.zw - wall_u, n / nn);
    let u_t = sqrt(tv.x * tv.x + tv.y * tv.y);
    let u_star = friction_velocity(cp, u_t, y, prm.nu0);
    var t = nu_k[a];
    t.z = max(u_star * u_star / sqrt(cp.c_mu), K_FLOOR);
    if (cp.kind == 4u || cp.kind == 5u) {
        t.w = max(u_star * u_star * u_star / (KAPPA * y), EPS_FLOOR);
    }
    nu_k[a] = t;
}
