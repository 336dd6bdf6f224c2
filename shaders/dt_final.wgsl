// Second stage: reduce the partials and set dt = min(C h/(c0+|u|), 0.25 sqrt(h/|a|),
// 0.125 h^2/nu, dt_max), capped to land on t_out (0 once t_out is reached); nu is the larger of
// nu_max and nu0 + max eddy viscosity / min(sigma_k, sigma_eps, 1).
// With ADVANCE (pipeline constant) it goes on to the step's times, saving a dispatch of one
// invocation: 1 (dt_final_advance, the symplectic Euler step) does time_advance, t += dt and
// t_eval = t; 2 (dt_final_half, the predictor-corrector) does time_half, t_eval = t + dt/2. No
// other pass of the step reads t or t_eval before the walls are moved to t_eval.
// Twin: src/cpu/dt_reduce.rs dt_final (then src/cpu/time.rs time_advance or time_half)
#include "common/params.wgsl"
#include "common/state.wgsl"
#include "common/closure.wgsl"

struct ReduceParams {
    n_partial: u32,
    _p0: u32,
    _p1: u32,
    _p2: u32,
}

@group(0) @binding(0) var<uniform> prm: Params;
@group(0) @binding(1) var<storage, read_write> st: State;
// the partials of the forces pass, after the n particles' entries (common/dt_partial.wgsl)
@group(0) @binding(7) var<storage, read> ad: array<vec4<f32>>;
@group(0) @binding(18) var<uniform> rp: ReduceParams;
@group(0) @binding(22) var<uniform> cp: ClosureP;

override ADVANCE: u32 = 0u;

var<workgroup> bu: array<f32, 64>;
var<workgroup> ba: array<f32, 64>;
var<workgroup> bn: array<f32, 64>;

// 64 lanes: a CPU adapter runs a workgroup as batches of 8 lanes and switches through all of
// them at every barrier (as bin_scan_local)
@compute @workgroup_size(64)
fn main(@builtin(local_invocation_index) lid: u32) {
    var u2 = 0.0;
    var a2 = 0.0;
    var nt = 0.0;
    for (var i = lid; i < rp.n_partial; i = i + 64u) {
        let m = ad[prm.n_particles + i];
        u2 = max(u2, m.x);
        a2 = max(a2, m.y);
        nt = max(nt, m.z);
    }
    bu[lid] = u2;
    ba[lid] = a2;
    bn[lid] = nt;
    workgroupBarrier();
    for (var off = 32u; off > 0u; off = off / 2u) {
        if (lid < off) {
            bu[lid] = max(bu[lid], bu[lid + off]);
            ba[lid] = max(ba[lid], ba[lid + off]);
            bn[lid] = max(bn[lid], bn[lid + off]);
        }
        workgroupBarrier();
    }
    if (lid == 0u) {
        let umax = sqrt(bu[0]);
        let amax = sqrt(ba[0]);
        var dt = prm.cfl * prm.h / (prm.c0 + umax);
        if (amax > 0.0) {
            dt = min(dt, 0.25 * sqrt(prm.h / amax));
        }
        let nu = max(prm.nu_max, prm.nu0 + bn[0] / min(min(cp.sigma_k, cp.sigma_eps), 1.0));
        if (nu > 0.0) {
            dt = min(dt, 0.125 * prm.h * prm.h / nu);
        }
        dt = min(dt, prm.dt_max);
        let remaining = (st.t_out - st.t_hi) - st.t_lo;
        if (remaining <= 1e-9 * max(st.t_out, 1.0)) {
            dt = 0.0;
        } else {
            dt = min(dt, remaining);
        }
        var s = st;
        s.dt = dt;
        s.umax = umax;
        s.amax = amax;
        if (ADVANCE == 1u) {
            s = state_after(s, dt);
        } else if (ADVANCE == 2u) {
            s.t_eval = s.t_hi + (s.t_lo + 0.5 * dt);
        }
        st = s;
    }
}
