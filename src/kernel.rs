//! SPH kernels in 2D (docs/physics.md section 1). Twin of `shaders/common/kernel.wgsl` (to come with
//! the GPU path): keep the formulas in sync, in f32.

use serde::{Deserialize, Serialize};

/// Kernel selector: case-file and CLI value in kebab-case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// Quartic spline M5, support 2.5h (the paper's "4th-order spline", the default).
    Quartic,
    /// Wendland C2, support 2h.
    WendlandC2,
    /// Cubic spline M4, support 2h.
    Cubic,
}

impl KernelKind {
    pub const ALL: [KernelKind; 3] = [KernelKind::Quartic, KernelKind::WendlandC2, KernelKind::Cubic];

    pub fn name(self) -> &'static str {
        match self {
            KernelKind::Quartic => "quartic",
            KernelKind::WendlandC2 => "wendland-c2",
            KernelKind::Cubic => "cubic",
        }
    }

    /// Support radius over h.
    pub fn support(self) -> f32 {
        match self {
            KernelKind::Quartic => 2.5,
            _ => 2.0,
        }
    }

    /// GPU-side integer code (keep in sync with shaders/common/kernel.wgsl).
    pub fn code(self) -> u32 {
        match self {
            KernelKind::Quartic => 0,
            KernelKind::WendlandC2 => 1,
            KernelKind::Cubic => 2,
        }
    }
}

/// A kernel bound to a smoothing length: precomputed 2D normalisation.
#[derive(Clone, Copy, Debug)]
pub struct Kernel {
    pub kind: KernelKind,
    pub h: f32,
    pub inv_h: f32,
    /// Support radius R = kappa h.
    pub radius: f32,
    sigma: f32,
    /// Wendland C2's dw/dr / r = grad_c (1 - q/2)^3, grad_c = -5 sigma / h^2 (r cancels): the
    /// gradient factor without a division (0 for the other kernels).
    grad_c: f32,
}

impl Kernel {
    pub fn new(kind: KernelKind, h: f32) -> Kernel {
        let pi = std::f32::consts::PI;
        let h2 = h * h;
        let sigma = match kind {
            KernelKind::Quartic => 96.0 / (1199.0 * pi * h2),
            KernelKind::WendlandC2 => 7.0 / (4.0 * pi * h2),
            KernelKind::Cubic => 10.0 / (7.0 * pi * h2),
        };
        let inv_h = 1.0 / h;
        let grad_c = match kind {
            KernelKind::WendlandC2 => -5.0 * (sigma * inv_h) * inv_h,
            _ => 0.0,
        };
        Kernel { kind, h, inv_h, radius: kind.support() * h, sigma, grad_c }
    }

    /// Wendland C2's constant of the gradient factor (see the field; 0 for the other kernels).
    pub fn grad_c(&self) -> f32 {
        self.grad_c
    }

    /// The 2D normalisation: w(r) = sigma f(r / h).
    pub fn sigma(&self) -> f32 {
        self.sigma
    }

    /// w(r).
    #[inline]
    pub fn w(&self, r: f32) -> f32 {
        let q = r * self.inv_h;
        match self.kind {
            KernelKind::Quartic => {
                let a = pos(2.5 - q);
                let b = pos(1.5 - q);
                let c = pos(0.5 - q);
                self.sigma * (pow4(a) - 5.0 * pow4(b) + 10.0 * pow4(c))
            }
            KernelKind::WendlandC2 => {
                if q >= 2.0 {
                    0.0
                } else {
                    let t = 1.0 - 0.5 * q;
                    self.sigma * pow4(t) * (2.0 * q + 1.0)
                }
            }
            KernelKind::Cubic => {
                let a = pos(2.0 - q);
                let b = pos(1.0 - q);
                self.sigma * 0.25 * (a * a * a - 4.0 * (b * b * b))
            }
        }
    }

    /// dw/dr (<= 0). The gradient with respect to r_a is dwdr * r_ab / r.
    #[inline]
    pub fn dwdr(&self, r: f32) -> f32 {
        let q = r * self.inv_h;
        let s = self.sigma * self.inv_h;
        match self.kind {
            KernelKind::Quartic => {
                let a = pos(2.5 - q);
                let b = pos(1.5 - q);
                let c = pos(0.5 - q);
                -4.0 * s * (a * a * a - 5.0 * (b * b * b) + 10.0 * (c * c * c))
            }
            KernelKind::WendlandC2 => {
                if q >= 2.0 {
                    0.0
                } else {
                    let t = 1.0 - 0.5 * q;
                    // d/dq [(1-q/2)^4 (2q+1)] = -5 q (1-q/2)^3
                    -5.0 * s * q * (t * t * t)
                }
            }
            KernelKind::Cubic => {
                let a = pos(2.0 - q);
                let b = pos(1.0 - q);
                -0.75 * s * (a * a - 4.0 * (b * b))
            }
        }
    }

    /// Gradient factor: grad_a w_ab = gradw_factor(r) * r_ab (zero at r = 0; Wendland C2's is
    /// finite there and is grad_c (1 - q/2)^3, without a division: kernel_grad_factor of
    /// shaders/common/kernel.wgsl, the same operations).
    #[inline]
    pub fn grad_factor(&self, r: f32) -> f32 {
        if self.kind == KernelKind::WendlandC2 {
            let t = pos(1.0 - 0.5 * (r * self.inv_h));
            return self.grad_c * (t * t * t);
        }
        if r > 1e-12 * self.h {
            self.dwdr(r) / r
        } else {
            0.0
        }
    }
}

#[inline]
fn pos(x: f32) -> f32 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}

#[inline]
fn pow4(x: f32) -> f32 {
    let x2 = x * x;
    x2 * x2
}
