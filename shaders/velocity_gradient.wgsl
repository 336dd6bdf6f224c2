// (G_a)_ij = du_i/dx_j = -(1/rho_a) sum_b m_b (u_a - u_b)_i (grad_a w_ab)_j over fluid and wall
// neighbours, walls with u_w; with the momentum wall function, walls with the fluid's
// extrapolated velocity 2 u_wall - u_w. Twin: src/cpu/velocity_gradient.rs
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
    let slip = prm.closure >= 3u && cp.wall_function != 2u;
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
                        ub = 2.0 * pv[b].zw - ub;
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
}
