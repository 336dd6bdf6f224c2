// SPH kernels in 2D; twin of src/kernel.rs. Needs params.wgsl (Params).

// The kernel, KernelKind::code() (0 quartic, 1 Wendland C2, 2 cubic): a pipeline constant the
// host sets from prm.kernel, so that a pipeline carries one kernel's code (with the parameters
// in private memory, a branch on prm.kernel is one a CPU adapter masks lane by lane).
override KERNEL: u32 = 0u;

fn pos_part(x: f32) -> f32 {
    return max(x, 0.0);
}

// the normalisation, 96 / (1199 pi h^2) (quartic), 7 / (4 pi h^2) (Wendland C2) or 10 / (7 pi h^2)
// (cubic), in f32 on the host as the twin computes it: a division per pair less
fn kernel_sigma(prm: Params) -> f32 {
    return prm.sigma;
}

fn kernel_w(prm: Params, r: f32) -> f32 {
    let q = r * prm.inv_h;
    let s = kernel_sigma(prm);
    if (KERNEL == 0u) {
        let a = pos_part(2.5 - q);
        let b = pos_part(1.5 - q);
        let c = pos_part(0.5 - q);
        let a2 = a * a;
        let b2 = b * b;
        let c2 = c * c;
        return s * (a2 * a2 - 5.0 * (b2 * b2) + 10.0 * (c2 * c2));
    }
    if (KERNEL == 1u) {
        if (q >= 2.0) {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        return s * (t2 * t2) * (2.0 * q + 1.0);
    }
    let a = pos_part(2.0 - q);
    let b = pos_part(1.0 - q);
    return s * 0.25 * (a * a * a - 4.0 * (b * b * b));
}

fn kernel_dwdr(prm: Params, r: f32) -> f32 {
    let q = r * prm.inv_h;
    let s = kernel_sigma(prm) * prm.inv_h;
    if (KERNEL == 0u) {
        let a = pos_part(2.5 - q);
        let b = pos_part(1.5 - q);
        let c = pos_part(0.5 - q);
        return -4.0 * s * (a * a * a - 5.0 * (b * b * b) + 10.0 * (c * c * c));
    }
    if (KERNEL == 1u) {
        if (q >= 2.0) {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        return -5.0 * s * q * (t * t * t);
    }
    let a = pos_part(2.0 - q);
    let b = pos_part(1.0 - q);
    return -0.75 * s * (a * a - 4.0 * (b * b));
}

// grad_a w_ab = kernel_grad_factor(r) * r_ab. Wendland C2's dw/dr / r is grad_c (1 - q/2)^3
// (r cancels): no division per pair, finite at r = 0 (where r_ab is 0)
fn kernel_grad_factor(prm: Params, r: f32) -> f32 {
    if (KERNEL == 1u) {
        let t = pos_part(1.0 - 0.5 * (r * prm.inv_h));
        return prm.grad_c * (t * t * t);
    }
    if (r > 1e-12 * prm.h) {
        return kernel_dwdr(prm, r) / r;
    }
    return 0.0;
}
