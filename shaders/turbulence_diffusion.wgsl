// D_k = sum_b m_b (mu_k,a + mu_k,b)/(rho_a rho_b) (k_a - k_b) F_ab, mu_k = rho (nu0 + nu_T/sigma_k),
// and D_eps with sigma_eps, over fluid and wall neighbours, into prod.yz.
// Twin: src/cpu/turbulence.rs turbulence_diffusion
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(20) var<storage, read> nu_k: array<vec4<f32>>;
@group(0) @binding(21) var<storage, read_write> prod: array<vec4<f32>>;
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
        prod[a] = vec4<f32>(prod[a].x, 0.0, 0.0, 0.0);
        return;
    }
    let pa = pv[a].xy;
    let ta = nu_k[a];
    let ra = ra4.x;
    let mk_a = ra * (prm.nu0 + ta.x / cp.sigma_k);
    let me_a = ra * (prm.nu0 + ta.x / cp.sigma_eps);
    var dk = 0.0;
    var de = 0.0;
    let r2max = prm.radius * prm.radius;
    let c = cell_of(prm, pa);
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
                    let d = separation(prm, pa, pv[b].xy);
                    let r2 = dot(d, d);
                    if (r2 >= r2max) {
                        continue;
                    }
                    let rb4 = rpm[b];
                    let kb = kind_of(rb4.w);
                    if (!(kb == FLUID || kb == WALL)) {
                        continue;
                    }
                    let tb = nu_k[b];
                    let gf = kernel_grad_factor(prm, sqrt(r2));
                    let fab = gf * (d.x * d.x + d.y * d.y) / (r2 + prm.eta2);
                    let cc = rb4.z / (ra * rb4.x) * fab;
                    dk += cc * (mk_a + rb4.x * (prm.nu0 + tb.x / cp.sigma_k)) * (ta.z - tb.z);
                    de += cc * (me_a + rb4.x * (prm.nu0 + tb.x / cp.sigma_eps)) * (ta.w - tb.w);
                }
            }
        }
    }
    prod[a] = vec4<f32>(prod[a].x, dk, de, 0.0);
}
