// Dummy walls carry the Shepard average of the fluid's (nu_iso, nu_anti, k, eps); a wall
// particle with no fluid near gets zeros and the floors. Twin: src/cpu/turbulence.rs
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"
#include "common/closure.wgsl"

@group(0) @binding(0) var<uniform> prm_u: Params;
// prm in invocation-private memory, copied at main's start (common/params.wgsl)
var<private> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;
@group(0) @binding(20) var<storage, read_write> nu_k: array<vec4<f32>>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    prm = prm_u;
    let w = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (w >= prm.n_particles || kind_of(rpm[w].w) != WALL) {
        return;
    }
    let pw = pv[w].xy;
    var sw = 0.0;
    var s = vec4<f32>(0.0);
    let r2max = prm.radius * prm.radius;
    let c = cell_of(prm, pw);
    if (c != NONE) {
        let cxy = cell_xy(prm, c);
        for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
            let runs = row_runs(prm, cxy, oy);
            for (var q = 0; q < 2; q = q + 1) {
                let kend = start[runs[q].y];
                for (var k = start[runs[q].x]; k < kend; k = k + 1u) {
                    let f = sorted[k];
                    if (kind_of(rpm[f].w) != FLUID) {
                        continue;
                    }
                    let d = separation(prm, pw, pv[f].xy);
                    let r2 = dot(d, d);
                    if (r2 >= r2max) {
                        continue;
                    }
                    let wf = kernel_w(prm, sqrt(r2));
                    sw += wf;
                    let t = nu_k[f];
                    s.x += wf * t.x;
                    s.y += wf * t.y;
                    s.z += wf * t.z;
                    s.w += wf * t.w;
                }
            }
        }
    }
    if (sw > 0.0) {
        nu_k[w] = vec4<f32>(s.x / sw, s.y / sw, s.z / sw, s.w / sw);
    } else {
        nu_k[w] = vec4<f32>(0.0, 0.0, K_FLOOR, EPS_FLOOR);
    }
}
