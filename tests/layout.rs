//! The structs and constants the host and the shaders share are written on both sides; here the
//! WGSL side, read through naga, is held to the Rust side: every member's name and offset and
//! the struct's size against `offset_of!` and `size_of`, and the shared constants' values. A
//! field added to one side only fails here.

use remous::layout::{GpuClosure, GpuMotion, GpuState, SimParams};

/// (member name, offset) of a WGSL struct and its size, from a shader that declares it.
fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    let ty = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name} in the shader"))
        .1;
    match &ty.inner {
        naga::TypeInner::Struct { members, span } => {
            (members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect(), *span)
        }
        other => panic!("{name} is not a struct: {other:?}"),
    }
}

/// (field name, offset) of a Rust struct and its size.
macro_rules! rust_layout {
    ($t:ty; $($f:ident),* $(,)?) => {
        (vec![$((stringify!($f).to_string(), std::mem::offset_of!($t, $f) as u32)),*], std::mem::size_of::<$t>() as u32)
    };
}

fn module() -> naga::Module {
    // a shader that includes params.wgsl, state.wgsl and closure.wgsl
    let src = remous::gpu::shaders::source("turbulence_update").unwrap();
    naga::front::wgsl::parse_str(&src).unwrap()
}

fn same(wgsl: (Vec<(String, u32)>, u32), rust: (Vec<(String, u32)>, u32), what: &str) {
    assert_eq!(wgsl.0, rust.0, "{what}: members (name, offset), WGSL against Rust");
    assert_eq!(wgsl.1, rust.1, "{what}: size, WGSL against Rust (a field on one side only?)");
}

#[test]
fn the_shared_structs_have_one_layout() {
    let m = module();
    same(
        wgsl_layout(&m, "Params"),
        rust_layout!(SimParams; h, inv_h, radius, kernel, rho0, b_eos, gamma, c0, gx, gy, nu0, eta2, dr, diff_coef,
            diffusion, y_ref, domain_min, domain_max, cell_size, ncell, periodic, n_particles, cfl, dt_max, n_bodies,
            nu_max, n_cells, closure, reach, sigma, grad_c, reach_y, two_phase, rho0_air, b_air, gamma_air, nu0_air, nu_art,
            _pad),
        "Params / SimParams",
    );
    same(
        wgsl_layout(&m, "State"),
        rust_layout!(GpuState; t_hi, t_lo, dt, t_out, t_eval, step, escaped, nan, umax, amax, dt_min, dt_max),
        "State / GpuState",
    );
    same(wgsl_layout(&m, "Motion"), rust_layout!(GpuMotion; start, t_stop, v0, a, t_top, _pad), "Motion / GpuMotion");
    same(
        wgsl_layout(&m, "ClosureP"),
        rust_layout!(GpuClosure; kind, nu_t, l_m, c_mu, sigma_k, sigma_eps, c_eps1, c_eps2, production, b0, b1, b3,
            k0, eps0, wall_function, k_s, inv_sigma_k, inv_sigma_eps, c_mu_wall, free_surface, c_i_dr2, wall_law, damped),
        "ClosureP / GpuClosure",
    );
}

/// The value of a WGSL `const` (a literal).
fn constant(m: &naga::Module, name: &str) -> f64 {
    let (_, c) =
        m.constants.iter().find(|(_, c)| c.name.as_deref() == Some(name)).unwrap_or_else(|| panic!("no const {name}"));
    match m.global_expressions[c.init] {
        naga::Expression::Literal(naga::Literal::F32(v)) => v as f64,
        naga::Expression::Literal(naga::Literal::U32(v)) => v as f64,
        naga::Expression::Literal(naga::Literal::I32(v)) => v as f64,
        ref e => panic!("{name} is not a literal: {e:?}"),
    }
}

#[test]
fn the_shared_constants_have_one_value() {
    let m = module();
    let forces = naga::front::wgsl::parse_str(&remous::gpu::shaders::source("forces").unwrap()).unwrap();
    for (name, rust) in [
        ("K_FLOOR", remous::layout::K_FLOOR as f64),
        ("EPS_FLOOR", remous::layout::EPS_FLOOR as f64),
        ("SURFACE_DIV", remous::layout::SURFACE_DIV as f64),
        ("FLUID", remous::layout::FLUID as f64),
        ("WALL", remous::layout::WALL as f64),
        ("OUT", remous::layout::OUT as f64),
        ("A_PLUS", remous::layout::A_PLUS as f64),
    ] {
        assert_eq!(constant(&m, name), rust, "{name}");
    }
    assert_eq!(constant(&forces, "KAPPA"), remous::layout::KAPPA as f64, "KAPPA");
}
