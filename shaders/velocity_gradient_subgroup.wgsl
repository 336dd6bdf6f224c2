// velocity_gradient for CPU adapters (lavapipe): the same sums in the same order, with the
// neighbour loads shared by a subgroup, as density_rate_subgroup does it. The 8 lanes of a SIMD
// batch, taking particles of one row of cells, walk the union of their runs of the cell list in
// batches of 8: lane j loads candidate base + j, and every lane takes the 8 by
// subgroupBroadcast, keeping those of its own run. Where the lanes span two rows of cells, a
// periodic seam, or a subgroup is not 8 wide, each lane loops over its own runs. The wall
// function after the loop is velocity_gradient's. Needs the SUBGROUP feature.
// Twin: src/cpu/velocity_gradient.rs velocity_gradient_subgroup (= velocity_gradient)
#include "common/params.wgsl"
#include "common/kernel.wgsl"
#include "common/subgroup_batch.wgsl"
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

struct Own {
    a: u32,
    pa: vec4<f32>,
    ua: vec2<f32>,
    slip: bool,
}

// the sums of velocity_gradient's loop
struct Acc {
    g: vec4<f32>,
    n: vec2<f32>,
    r2min: f32,
    wall_u: vec2<f32>,
}

// the pair (a, b) of velocity_gradient's loop body
fn pair(o: Own, b: u32, pb: vec4<f32>, rb4: vec4<f32>, uwb: vec2<f32>, acc: ptr<function, Acc>) {
    if (b == o.a) {
        return;
    }
    let d = separation(prm, o.pa.xy, pb.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    let kb = kind_of(rb4.w);
    if (!(kb == FLUID || kb == WALL)) {
        return;
    }
    let gf = kernel_grad_factor(prm, sqrt(r2));
    let gx = gf * d.x;
    let gy = gf * d.y;
    var ub = uwb;
    if (o.slip && kb == WALL) {
        let vb = pb.zw;
        ub = 2.0 * vb - ub;
        (*acc).n.x -= gf * d.x;
        (*acc).n.y -= gf * d.y;
        if (r2 < (*acc).r2min) {
            (*acc).r2min = r2;
            (*acc).wall_u = vb;
        }
    }
    let du = o.ua.x - ub.x;
    let dv = o.ua.y - ub.y;
    (*acc).g.x += rb4.z * du * gx;
    (*acc).g.y += rb4.z * du * gy;
    (*acc).g.z += rb4.z * dv * gx;
    (*acc).g.w += rb4.z * dv * gy;
}

// candidate j of a batch, from the lane that loaded it; kept when k is in the lane's run
fn take(o: Own, on: bool, k: u32, lo: u32, hi: u32, b: u32, pb: vec4<f32>, rb: vec4<f32>, ub: vec2<f32>,
          acc: ptr<function, Acc>) {
    if (on && k >= lo && k < hi) {
        pair(o, b, pb, rb, ub, acc);
    }
}

@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32, @builtin(subgroup_size) sgs: u32,
        @builtin(subgroup_invocation_id) lane: u32) {
    // no early return: every lane takes part in the subgroup operations
    let i = flat_index(wg, nwg, lid, 128u);
    let a = batch_particle(i);
    let ra4 = rpm[a];
    let fluid = i < prm.n_particles && kind_of(ra4.w) == FLUID;
    // the wall law of the k-models: slip walls in the gradient, and the wall function
    let slip = prm.closure >= 3u && cp.wall_function != 2u;
    let o = Own(a, pv[a], uw[a].xy, slip);
    var c = cell_of(prm, o.pa.xy);
    let on = fluid && c != NONE;
    if (!on) {
        c = 0u;
    }
    let batched = batch_together(on, c, sgs);
    var acc = Acc(vec4<f32>(0.0), vec2<f32>(0.0), 3.4e38, vec2<f32>(0.0));
    for (var oy = -i32(prm.reach); oy <= i32(prm.reach); oy = oy + 1) {
        let runs = row_runs(prm, c, oy);
        if (batched) {
            let lo = start[runs[0].x];
            let hi = start[runs[0].y];
            let u = batch_union(on, lo, hi);
            let kmin = u.x;
            let kmax = u.y;
            for (var base = kmin; base < kmax; base = base + 8u) {
                let b = sorted[min(base + lane, kmax - 1u)];
                let pb = pv[b];
                let rb = rpm[b];
                let ub = uw[b].xy;
                take(o, on, base, lo, hi, subgroupBroadcast(b, 0u), subgroupBroadcast(pb, 0u),
                       subgroupBroadcast(rb, 0u), subgroupBroadcast(ub, 0u), &acc);
                take(o, on, base + 1u, lo, hi, subgroupBroadcast(b, 1u), subgroupBroadcast(pb, 1u),
                       subgroupBroadcast(rb, 1u), subgroupBroadcast(ub, 1u), &acc);
                take(o, on, base + 2u, lo, hi, subgroupBroadcast(b, 2u), subgroupBroadcast(pb, 2u),
                       subgroupBroadcast(rb, 2u), subgroupBroadcast(ub, 2u), &acc);
                take(o, on, base + 3u, lo, hi, subgroupBroadcast(b, 3u), subgroupBroadcast(pb, 3u),
                       subgroupBroadcast(rb, 3u), subgroupBroadcast(ub, 3u), &acc);
                take(o, on, base + 4u, lo, hi, subgroupBroadcast(b, 4u), subgroupBroadcast(pb, 4u),
                       subgroupBroadcast(rb, 4u), subgroupBroadcast(ub, 4u), &acc);
                take(o, on, base + 5u, lo, hi, subgroupBroadcast(b, 5u), subgroupBroadcast(pb, 5u),
                       subgroupBroadcast(rb, 5u), subgroupBroadcast(ub, 5u), &acc);
                take(o, on, base + 6u, lo, hi, subgroupBroadcast(b, 6u), subgroupBroadcast(pb, 6u),
                       subgroupBroadcast(rb, 6u), subgroupBroadcast(ub, 6u), &acc);
                take(o, on, base + 7u, lo, hi, subgroupBroadcast(b, 7u), subgroupBroadcast(pb, 7u),
                       subgroupBroadcast(rb, 7u), subgroupBroadcast(ub, 7u), &acc);
            }
        } else if (on) {
            for (var q = 0; q < 2; q = q + 1) {
                let kend = start[runs[q].y];
                for (var k = start[runs[q].x]; k < kend; k = k + 1u) {
                    let b = sorted[k];
                    pair(o, b, pv[b], rpm[b], uw[b].xy, &acc);
                }
            }
        }
    }
    if (i >= prm.n_particles) {
        return;
    }
    if (!fluid) {
        grad[a] = vec4<f32>(0.0);
        return;
    }
    let g = acc.g;
    let inv = -1.0 / ra4.x;
    grad[a] = vec4<f32>(g.x * inv, g.y * inv, g.z * inv, g.w * inv);
    if (!slip || acc.r2min == 3.4e38) {
        return;
    }
    let y = max(sqrt(acc.r2min) - 0.5 * prm.dr, 0.1 * prm.dr);
    let n = acc.n;
    let nn = sqrt(n.x * n.x + n.y * n.y);
    if (y >= prm.dr || nn <= 0.0) {
        return;
    }
    let tv = along_wall(o.pa.zw - acc.wall_u, n / nn);
    let u_t = sqrt(tv.x * tv.x + tv.y * tv.y);
    let u_star = friction_velocity(cp, u_t, y, prm.nu0);
    var t = nu_k[a];
    t.z = max(u_star * u_star / sqrt(cp.c_mu), K_FLOOR);
    if (cp.kind == 4u || cp.kind == 5u) {
        t.w = max(u_star * u_star * u_star / (KAPPA * y), EPS_FLOOR);
    }
    nu_k[a] = t;
}
