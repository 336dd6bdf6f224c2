//! docs/physics.md section 1: normalisation, zero gradient sum and first-moment consistency on a
//! full lattice, for every kernel.

mod common;
use remous::kernel::{Kernel, KernelKind};

fn lattice_sums(kind: KernelKind, h_over_dr: f32, offset: [f32; 2]) -> (f64, [f64; 2], [[f64; 2]; 2]) {
    let dr = 1.0f32;
    let k = Kernel::new(kind, h_over_dr * dr);
    let n = (k.radius / dr).ceil() as i32 + 2;
    let v = (dr * dr) as f64;
    let (mut s, mut g, mut m) = (0f64, [0f64; 2], [[0f64; 2]; 2]);
    for j in -n..=n {
        for i in -n..=n {
            // r_ab = r_a - r_b with particle a at `offset` from a lattice site
            let rab = [offset[0] - i as f32 * dr, offset[1] - j as f32 * dr];
            let r = (rab[0] * rab[0] + rab[1] * rab[1]).sqrt();
            s += v * k.w(r) as f64;
            let gf = k.grad_factor(r);
            let gr = [(gf * rab[0]) as f64, (gf * rab[1]) as f64];
            g[0] += v * gr[0];
            g[1] += v * gr[1];
            for a in 0..2 {
                for b in 0..2 {
                    m[a][b] += v * rab[a] as f64 * gr[b];
                }
            }
        }
    }
    (s, g, m)
}

fn check(kind: KernelKind, h: f32, off: [f32; 2], tol_sum: f64, tol_grad: f64, tol_moment: f64) {
    let (s, g, m) = lattice_sums(kind, h, off);
    let name = kind.name();
    assert!((s - 1.0).abs() < tol_sum, "{name} h/dr {h} {off:?}: sum V w = {s}");
    assert!(g[0].abs() < tol_grad && g[1].abs() < tol_grad, "{name} h/dr {h} {off:?}: sum V grad w = {g:?}");
    for a in 0..2 {
        for b in 0..2 {
            let want = if a == b { -1.0 } else { 0.0 };
            assert!((m[a][b] - want).abs() < tol_moment, "{name} h/dr {h} {off:?}: first moment {m:?}");
        }
    }
}

/// The kernels themselves: on a lattice fine against h (h = 4 dr) the sums converge to their
/// continuous values, which docs/physics.md asks to 1e-3.
#[test]
fn every_kernel_is_normalised_and_first_order_consistent() {
    for kind in KernelKind::ALL {
        for off in [[0.0, 0.0], [0.3, 0.1], [0.5, 0.5]] {
            check(kind, 4.0, off, 1e-3, 1e-3, 1e-3);
        }
    }
}

/// At the working h = 1.3 dr the lattice is a coarse quadrature: measured here, sum V w is
/// off by up to 1.05e-2 (Wendland C2) and the first moment by up to 2.6e-2 (Wendland C2),
/// 3.3e-3 for the quartic. The 1e-3 of docs/physics.md cannot hold at this spacing for any of the
/// three kernels, so this test pins the measured errors with a small margin instead: it fails
/// if a kernel formula drifts, not because of the quadrature.
#[test]
fn lattice_sums_at_the_working_spacing() {
    let tol = |k: KernelKind| match k {
        KernelKind::Quartic => (1e-3, 5e-3),
        KernelKind::WendlandC2 => (1.2e-2, 2.8e-2),
        KernelKind::Cubic => (1e-3, 1.2e-2),
    };
    for kind in KernelKind::ALL {
        let (ts, tm) = tol(kind);
        check(kind, 1.3, [0.0, 0.0], ts, 1e-5, tm);
    }
}

/// Off the lattice's sites, where no symmetry zeroes the gradient sum, the solver's sums at
/// h = 1.3 dr equal those of the kernels written again from their published definitions in f64
/// (tests/common `reference_kernel`): to 2e-6 of the sum's scale, the f32 rounding of
/// about 30 terms.
#[test]
fn lattice_sums_match_the_published_kernels_off_the_sites() {
    for kind in KernelKind::ALL {
        for off in [[0.3f32, 0.1], [0.5, 0.5], [0.37, 0.81], [0.05, 0.0]] {
            let (s, g, m) = lattice_sums(kind, 1.3, off);
            let (rs, rg, rm) = common::reference_lattice_sums(kind, 1.3, [off[0] as f64, off[1] as f64]);
            let name = kind.name();
            assert!((s - rs).abs() < 2e-6, "{name} {off:?}: sum V w {s} against {rs}");
            for a in 0..2 {
                assert!((g[a] - rg[a]).abs() < 2e-6, "{name} {off:?}: sum V grad w {g:?} against {rg:?}");
                for b in 0..2 {
                    assert!((m[a][b] - rm[a][b]).abs() < 2e-6, "{name} {off:?}: first moment {m:?} against {rm:?}");
                }
            }
            // and off the sites the gradient sum is not zero: the comparison sees its formula
            if off != [0.5, 0.5] {
                assert!(rg[0].abs().max(rg[1].abs()) > 1e-5, "{name} {off:?}: gradient sum {rg:?}");
            }
        }
    }
}

#[test]
fn kernels_vanish_at_their_support_and_decrease() {
    for kind in KernelKind::ALL {
        let k = Kernel::new(kind, 0.01);
        assert!(k.w(k.radius) < 1e-6 * k.w(0.0), "{}", kind.name());
        assert_eq!(k.dwdr(k.radius * 1.01), 0.0);
        let mut prev = k.w(0.0);
        for i in 1..100 {
            let r = k.radius * i as f32 / 100.0;
            let w = k.w(r);
            assert!(w <= prev && w >= 0.0, "{} not monotone at {r}", kind.name());
            assert!(k.dwdr(r) <= 0.0);
            prev = w;
        }
    }
}

#[test]
fn derivative_matches_finite_difference() {
    for kind in KernelKind::ALL {
        let k = Kernel::new(kind, 1.0);
        for i in 1..40 {
            let r = k.radius * i as f32 / 41.0;
            let e = 1e-3f32;
            let fd = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
            assert!(
                (fd - k.dwdr(r)).abs() < 1e-3 * k.w(0.0).max(1.0),
                "{} at r = {r}: {fd} vs {}",
                kind.name(),
                k.dwdr(r)
            );
        }
    }
}

/// The gradient factor is dw/dr / r (Wendland C2's is computed without the division, as
/// grad_c (1 - q/2)^3), zero past the support and at r = 0 for the kernels that divide.
#[test]
fn gradient_factor_is_the_derivative_over_r() {
    for kind in KernelKind::ALL {
        let k = Kernel::new(kind, 0.013);
        for i in 1..200 {
            let r = k.radius * i as f32 / 200.0;
            let want = k.dwdr(r) / r;
            let got = k.grad_factor(r);
            assert!(
                (got - want).abs() <= 1e-6 * want.abs().max(1e-3 * k.dwdr(0.5 * k.h).abs() / k.h),
                "{} at r = {r}: {got} vs {want}",
                kind.name()
            );
        }
        assert_eq!(k.grad_factor(k.radius * 1.001), 0.0, "{}", kind.name());
        assert_eq!(k.grad_factor(k.radius * 2.0), 0.0, "{}", kind.name());
    }
}
