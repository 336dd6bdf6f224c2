// Continuity with optional density diffusion (fluid-fluid pairs):
// d rho_a/dt = sum_b m_b u_ab . grad_a w_ab + delta h c0 2 sum_b V_b (rho_a - rho_b [- hydro]) F_ab.
// Twin: src/cpu/density_rate.rs
#include "common/params.wgsl"
#include "common/cell_order.wgsl"
#include "common/kernel.wgsl"

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
// uw.z: hydrostatic density of fluid particles (wall_extrapolation)
@group(0) @binding(5) var<storage, read> uw: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> ad: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let a = particle_in_cell_order(flat_index(wg, nwg, lid, 128u));
    if (a >= prm.n_particles) {
        return;
    }
    let ra4 = rpm[a];
    if (kind_of(ra4.w) != FLUID) {
        ad[a].z = 0.0;
        return;
    }
    let pa = pv[a];
    let ra = ra4.x;
    let rha = uw[a].z;
    var s = 0.0;
    var dsum = 0.0;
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
                    let pb = pv[b];
                    let d = separation(prm, pa.xy, pb.xy);
                    let r2 = dot(d, d);
                    if (r2 >= r2max) {
                        continue;
                    }
                    let rb4 = rpm[b];
                    let gf = kernel_grad_factor(prm, sqrt(r2));
                    let gx = gf * d.x;
                    let gy = gf * d.y;
                    s += rb4.z * ((pa.z - pb.z) * gx + (pa.w - pb.w) * gy);
                    if (prm.diffusion != 0u && kind_of(rb4.w) == FLUID) {
                        let fab = (d.x * gx + d.y * gy) / (r2 + prm.eta2);
                        var drab = ra - rb4.x;
                        if (prm.diffusion == 2u) {
                            drab -= rha - uw[b].z;
                        }
                        dsum += rb4.z / rb4.x * drab * fab;
                    }
                }
            }
        }
    }
    ad[a].z = s + prm.diff_coef * 2.0 * dsum;
}
