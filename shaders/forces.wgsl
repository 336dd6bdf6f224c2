// Momentum: gravity, pressure and Morris viscous terms; with a closure the eddy viscosity
// (nu_iso I + nu_anti J, J = [[0, 1], [-1, 0]]), the (2/3) rho k term of the k-models, and the
// ratio |F_turbulent| / |F_pressure| in ad.w. A fluid particle right of a two-sided wall
// particle takes that particle's right-side (p, rho, u_w). Twin: src/cpu/forces.rs
#include "common/params.wgsl"
#include "common/kernel.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> wr: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(20) var<storage, read> nu_k: array<vec4<f32>>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let a = flat_index(wg, nwg, lid, 128u);
    if (a >= prm.n_particles) {
        return;
    }
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        ad[a] = vec4<f32>(0.0, 0.0, ad[a].z, 0.0);
        return;
    }
    let turb = prm.closure != 0u;
    let k_term = prm.closure >= 3u;
    var ta = vec4<f32>(0.0);
    if (turb) {
        ta = nu_k[a];
    }
    var tx = 0.0;
    var ty = 0.0;
    var px = 0.0;
    var py = 0.0;
    let pa = pv[a];
    let ua = uw[a].xy;
    let ra = ra4.x;
    let pra = ra4.y / (ra * ra);
    let mua = ra * prm.nu0;
    var ax = prm.gx;
    var ay = prm.gy;
    let r2max = prm.radius * prm.radius;
    let c = cell_of(prm, pa.xy);
    if (c != NONE) {
        for (var oy = -1; oy <= 1; oy = oy + 1) {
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
                    var pb = rb4.y;
                    var rb = rb4.x;
                    var ub = uw[b].xy;
                    if (two_sided_of(rb4.w) && d.x > 0.0) {
                        let r = wr[b];
                        pb = r.x;
                        rb = r.y;
                        ub = r.zw;
                    }
                    let gf = kernel_grad_factor(prm, sqrt(r2));
                    let gx = gf * d.x;
                    let gy = gf * d.y;
                    let pt = rb4.z * (pra + pb / (rb * rb));
                    let fab = (d.x * gx + d.y * gy) / (r2 + prm.eta2);
                    let vis = rb4.z * (mua + rb * prm.nu0) / (ra * rb) * fab;
                    let ux = ua.x - ub.x;
                    let uy = ua.y - ub.y;
                    ax += -pt * gx + vis * ux;
                    ay += -pt * gy + vis * uy;
                    if (turb) {
                        let tb = nu_k[b];
                        let cc = rb4.z / (ra * rb) * fab;
                        let iso = cc * (ra * ta.x + rb * tb.x);
                        let anti = cc * (ra * ta.y + rb * tb.y);
                        var fx = iso * ux + anti * uy;
                        var fy = iso * uy - anti * ux;
                        if (k_term) {
                            let kt = rb4.z * (2.0 / 3.0) * (ta.z / ra + tb.z / rb);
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
    var ratio = 0.0;
    if (turb) {
        ax += tx;
        ay += ty;
        ratio = sqrt(tx * tx + ty * ty) / max(sqrt(px * px + py * py), 1e-30);
    }
    ad[a] = vec4<f32>(ax, ay, ad[a].z, ratio);
}
