// Closure constants and the shared formulas of the closures. Keep in sync with
// src/layout.rs (GpuClosure) and src/closure/*.rs.

struct ClosureP {
    kind: u32,
    nu_t: f32,
    l_m: f32,
    c_mu: f32,
    sigma_k: f32,
    sigma_eps: f32,
    c_eps1: f32,
    c_eps2: f32,
    // 0 plain, 1 limited
    production: u32,
    b0: f32,
    b1: f32,
    b3: f32,
    k0: f32,
    eps0: f32,
    // 0 smooth, 1 rough, 2 none
    wall_function: u32,
    k_s: f32,
    // 1 / sigma_k and 1 / sigma_eps, taken once on the host (both paths multiply by them)
    inv_sigma_k: f32,
    inv_sigma_eps: f32,
    // C_mu of the wall function's k (the non-linear model's own in equilibrium shear)
    c_mu_wall: f32,
    // 0 transport, 1 zero: k and eps held at their floors on free-surface particles
    free_surface: u32,
    // sps: C_I dr^2 (k = C_I dr^2 S^2)
    c_i_dr2: f32,
    // 1: walls act through the wall law's stress (the wall treatment gives this closure the law)
    wall_law: u32,
    // 1: nu_T damped towards walls (wall = "damped"; wall_y holds y and u*)
    damped: u32,
}

const EPS_FLOOR: f32 = 1e-10;
const K_FLOOR: f32 = 1e-10;
// The free-surface criterion div r < SURFACE_DIV (Lee et al. 2008). Twin: closure::SURFACE_DIV.
const SURFACE_DIV: f32 = 1.5;

// (S, Omega, omega12) of G = (G11, G12, G21, G22). Twin: closure::invariants.
fn invariants(g: vec4<f32>) -> vec3<f32> {
    let s12 = 0.5 * (g.y + g.z);
    let w12 = 0.5 * (g.y - g.z);
    let ss = g.x * g.x + g.w * g.w + 2.0 * s12 * s12;
    return vec3<f32>(sqrt(2.0 * ss), sqrt(2.0 * 2.0 * w12 * w12), w12);
}

// One neighbour's term of the velocity-gradient sum, before the factor -1/rho_a:
// m_b (u_a - u_b)_i (grad_a w_ab)_j as (G11, G12, G21, G22); u_b of a wall under the wall law is
// the fluid's extrapolated velocity 2 u_wall - u_w (the callers choose it). Shared by
// velocity_gradient and the forces loop. Twin: cpu::velocity_gradient::gradient_term.
fn gradient_term(m: f32, ua: vec2<f32>, ub: vec2<f32>, gx: f32, gy: f32) -> vec4<f32> {
    let du = ua.x - ub.x;
    let dv = ua.y - ub.y;
    return vec4<f32>(m * du * gx, m * du * gy, m * dv * gx, m * dv * gy);
}

// Twin: closure::production.
fn production_of(cp: ClosureP, nu_t: f32, k: f32, eps: f32, s: f32) -> f32 {
    if (cp.production == 0u) {
        return nu_t * s * s;
    }
    return min(sqrt(cp.c_mu), cp.c_mu * k * s / max(eps, 1e-30)) * k * s;
}

// The log law of the wall function (docs/physics.md 4.1). Twin: cpu::wall_function.
const KAPPA: f32 = 0.41;

fn friction_velocity_smooth(u_t: f32, y: f32, nu: f32) -> f32 {
    let lam = sqrt(nu * u_t / y);
    if (y * lam / nu < 11.06) {
        return lam;
    }
    var u = lam;
    for (var i = 0; i < 30; i = i + 1) {
        let l = log(y * u / nu) / KAPPA + 5.2;
        let g = u * l - u_t;
        let dg = l + 1.0 / KAPPA;
        let step = g / dg;
        u = u - step;
        if (abs(step) <= 1e-7 * u) {
            break;
        }
    }
    return u;
}

// Friction velocity by the case's law: smooth, rough (k_s) or none. Twin:
// cpu::wall_function::friction_velocity.
fn friction_velocity(cp: ClosureP, u_t: f32, y: f32, nu: f32) -> f32 {
    if (cp.wall_function == 0u) {
        return friction_velocity_smooth(u_t, y, nu);
    }
    if (cp.wall_function == 1u) {
        let den = log(y / cp.k_s) + 8.5 * KAPPA;
        if (den > 0.0) {
            return KAPPA * u_t / den;
        }
    }
    return 0.0;
}

// The part of a velocity along the wall, n the unit wall normal. Twin:
// cpu::wall_function::along_wall.
fn along_wall(u: vec2<f32>, n: vec2<f32>) -> vec2<f32> {
    let un = u.x * n.x + u.y * n.y;
    return vec2<f32>(u.x - un * n.x, u.y - un * n.y);
}

// Van Driest's A+ (twin: layout::A_PLUS).
const A_PLUS: f32 = 26.0;

// The factor on nu_T at distance y from the wall whose friction velocity there is u*
// (closure.wall = "damped"): D = 1 - exp(-y u*/(nu0 A+)); the mixing length and sps
// (min(kappa y, l) D / l)^2, one-equation min(kappa y, l) D / l, the others D^2; 1 where y < 0
// (no wall in the support). Twin: closure::wall_damping.
fn wall_damping(l: f32, y: f32, u_star: f32, nu0: f32) -> f32 {
    if (y <= 0.0) {
        return 1.0;
    }
    let d = 1.0 - exp(-y * u_star / (nu0 * A_PLUS));
    if (closure_damped_length_squared()) {
        let r = min(KAPPA * y, l) / l * d;
        return r * r;
    }
    if (closure_damped_length()) {
        return min(KAPPA * y, l) / l * d;
    }
    if (closure_undamped()) {
        return 1.0;
    }
    return d * d;
}
