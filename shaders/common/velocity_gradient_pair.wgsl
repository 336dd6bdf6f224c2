// The body of the velocity-gradient loop, shared by velocity_gradient.wgsl (one lane, one
// particle) and velocity_gradient_subgroup.wgsl (neighbour loads shared by a subgroup): one pair
// (vg_pair) and what follows the loop, the gradient and the wall function (vg_finish). See
// velocity_gradient.wgsl for the terms. Needs its bindings, params.wgsl, kernel.wgsl and
// closure.wgsl.

// particle a, as the loop sees it
struct VgOwn {
    a: u32,
    pa: vec4<f32>,
    ua: vec2<f32>,
    // the wall law of the k-models: slip walls in the gradient, and the wall function
    slip: bool,
}

// the loop's sums: the gradient, and for the wall function the wall normal and the nearest
// wall particle
struct VgAcc {
    g: vec4<f32>,
    n: vec2<f32>,
    r2min: f32,
    wall_u: vec2<f32>,
}

fn vg_own(a: u32) -> VgOwn {
    return VgOwn(a, pv[a], uw[a].xy, CLOSURE >= 3u && cp.wall_function != 2u);
}

fn vg_acc() -> VgAcc {
    return VgAcc(vec4<f32>(0.0), vec2<f32>(0.0), 3.4e38, vec2<f32>(0.0));
}

// the pair (a, b): b's rpm and uw.xy are arguments when `loaded`, else the pair loads them
// where it needs them, as the one-lane loop does
fn vg_pair(o: VgOwn, b: u32, pb: vec4<f32>, rb4_in: vec4<f32>, uwb: vec2<f32>, loaded: bool,
           acc: ptr<function, VgAcc>) {
    if (b == o.a) {
        return;
    }
    let d = separation(prm, o.pa.xy, pb.xy);
    let r2 = dot(d, d);
    if (r2 >= prm.radius * prm.radius) {
        return;
    }
    var rb4 = rb4_in;
    if (!loaded) {
        rb4 = rpm[b];
    }
    let kb = kind_of(rb4.w);
    if (!(kb == FLUID || kb == WALL)) {
        return;
    }
    let gf = kernel_grad_factor(prm, sqrt(r2));
    let gx = gf * d.x;
    let gy = gf * d.y;
    var ub = uwb;
    if (!loaded) {
        ub = uw[b].xy;
    }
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

// after the loop, for a fluid particle of density rho_a: the gradient, and with a wall law the
// wall function of first-layer particles
fn vg_finish(o: VgOwn, rho_a: f32, acc: VgAcc) {
    let a = o.a;
    let g = acc.g;
    let inv = -1.0 / rho_a;
    grad[a] = vec4<f32>(g.x * inv, g.y * inv, g.z * inv, g.w * inv);
    if (!o.slip || acc.r2min == 3.4e38) {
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
