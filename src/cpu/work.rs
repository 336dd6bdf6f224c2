//! The arithmetic of the neighbour passes, for `remous bench`'s achieved fraction of the
//! machine's peak: floating-point operations counted from the source of each pass's pair terms
//! (an add, a multiply, a division or a square root counts one; comparisons, selects and loads
//! none), times the candidates and neighbours each pass visits at the state measured. Per-particle
//! work outside the loops over neighbours is left out (under a tenth of a pass).

use super::Grid;
use crate::geometry::{FLUID, WALL};
use crate::kernel::KernelKind;
use crate::layout::SimParams;

/// Separation and distance of a candidate: dx, dy, dx^2 + dy^2.
pub const WALK: f64 = 5.0;

/// What the particles of one kind visit in a loop over neighbours, summed over them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Visits {
    /// particles in the cells walked (the distance test's count)
    pub candidates: f64,
    /// neighbours within the support, the particle itself left out, by the neighbour's kind
    pub fluid: f64,
    pub wall: f64,
}

/// The visits of every binned particle of kind `of`.
pub fn visits(prm: &SimParams, grid: &Grid, pos: &[[f32; 2]], kind: &[u32], of: u32) -> Visits {
    let mut v = Visits::default();
    for a in 0..pos.len() {
        let c = grid.cell[a];
        if kind[a] != of || c == u32::MAX {
            continue;
        }
        for oy in -(prm.reach_y as i32)..=prm.reach_y as i32 {
            for (first, end) in Grid::row_runs(prm, c, oy) {
                v.candidates += (grid.start[end as usize] - grid.start[first as usize]) as f64;
            }
        }
        grid.for_neighbours(prm, pos, a, |b, _, _, _| match kind[b] {
            FLUID if b != a => v.fluid += 1.0,
            WALL if b != a => v.wall += 1.0,
            _ => {}
        });
    }
    v
}

/// grad_a w_ab's factor from r^2: the square root and kernel::grad_factor.
pub fn grad_factor(k: KernelKind) -> f64 {
    1.0 + match k {
        KernelKind::Quartic => 18.0,
        KernelKind::WendlandC2 => 6.0,
        KernelKind::Cubic => 11.0,
    }
}

/// w(r) from r^2: the square root and kernel::w.
pub fn w(k: KernelKind) -> f64 {
    1.0 + match k {
        KernelKind::Quartic => 15.0,
        KernelKind::WendlandC2 => 9.0,
        KernelKind::Cubic => 11.0,
    }
}

/// Density diffusion of a fluid pair: F_ab, then m_b / rho_b (rho_a - rho_b) F_ab (Fourtakas:
/// less the hydrostatic part).
fn diffusion(prm: &SimParams) -> f64 {
    match prm.diffusion {
        0 => 0.0,
        1 => 10.0,
        _ => 12.0,
    }
}

/// density_rate: the gradient and the velocity term per neighbour, diffusion per fluid pair.
pub fn density_rate_flops(prm: &SimParams, v: Visits) -> f64 {
    let k = prm.kernel().kind;
    WALK * v.candidates + (grad_factor(k) + 9.0) * (v.fluid + v.wall) + diffusion(prm) * v.fluid
}

/// velocity_gradient: the gradient and the four terms of m_b u_ab (x) grad_a w_ab.
pub fn velocity_gradient_flops(prm: &SimParams, v: Visits) -> f64 {
    let k = prm.kernel().kind;
    WALK * v.candidates + (grad_factor(k) + 16.0) * (v.fluid + v.wall)
}

/// wall_extrapolation: w and the five Shepard sums of every fluid neighbour of a wall particle.
pub fn wall_extrapolation_flops(prm: &SimParams, v: Visits) -> f64 {
    let k = prm.kernel().kind;
    WALK * v.candidates + (w(k) + 13.0) * v.fluid
}

/// What one call of the forces loop sums (forces::Also and forces::Turbulence).
#[derive(Clone, Copy, Debug, Default)]
pub struct ForcesShape {
    pub continuity: bool,
    /// a closure (eddy-viscous terms and the ratio's pressure part)
    pub turbulence: bool,
    pub k_term: bool,
    pub nonlinear: bool,
    /// k and eps diffusion
    pub diffusion: bool,
    /// the velocity gradient in the loop (one-equation, k-epsilon)
    pub gradient: bool,
    /// div r (free_surface_turbulence = "zero")
    pub surface_zero: bool,
}

/// forces: per neighbour the gradient, F_ab (5), the pressure and viscous terms (20), and what
/// the shape adds: continuity (7), the eddy-viscous terms (15), the k term (8), nu_anti (8), k
/// and eps diffusion (16), the velocity gradient (14), div r (4); density diffusion per fluid pair.
pub fn forces_flops(prm: &SimParams, s: ForcesShape, v: Visits) -> f64 {
    let k = prm.kernel().kind;
    let on = |b: bool, n: f64| if b { n } else { 0.0 };
    let pair = grad_factor(k)
        + 2.0
        + 5.0
        + 20.0
        + on(s.continuity, 7.0)
        + on(s.turbulence, 15.0)
        + on(s.turbulence && s.k_term, 8.0)
        + on(s.turbulence && s.nonlinear, 8.0)
        + on(s.diffusion, 16.0)
        + on(s.gradient, 14.0)
        + on(s.surface_zero, 4.0);
    // F_ab is in the pair terms already: density diffusion adds its own 5 less
    let dens = on(s.continuity, (diffusion(prm) - 5.0).max(0.0));
    WALK * v.candidates + pair * (v.fluid + v.wall) + dens * v.fluid
}

/// The machine's arithmetic peak in Gflop/s for f32: the threads of the pool, at the nominal
/// clock of /proc/cpuinfo, times the operations a core can start per cycle (2 fused
/// multiply-add units of 8 lanes with AVX2 and FMA: 32; AVX-512: 64; AVX: 16; else 8). None
/// where the clock is not known.
pub fn peak_gflops() -> Option<f64> {
    let mhz: f64 = cpuinfo("cpu MHz")?.parse().ok()?;
    Some(rayon::current_num_threads() as f64 * mhz * 1e-3 * per_cycle())
}

/// The first value of a key of /proc/cpuinfo ("model name", "cpu MHz"), trimmed; None where
/// there is no such file or key.
pub fn cpuinfo(key: &str) -> Option<String> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    Some(info.lines().find(|l| l.starts_with(key))?.split_once(':')?.1.trim().to_string())
}

fn per_cycle() -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return 64.0;
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            return 32.0;
        }
        if std::arch::is_x86_feature_detected!("avx") {
            return 16.0;
        }
    }
    8.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::cpu::CpuSolver;

    /// The visits of the gate case's fluid at rest: at 8 mm, quartic, cells of R / 2, every
    /// candidate lies in the 5 x 5 cells around a particle, and an interior particle has the
    /// lattice's 36 neighbours within 2.5 h = 3.25 dr; those near the free surface have fewer,
    /// those near walls as many (fluid and wall).
    #[test]
    fn visits_count_the_lattice_neighbours() {
        let ov = crate::case::Overrides { dr_m: Some(0.008), ..Default::default() };
        let case =
            Case::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/janosi_d38.toml"), &ov).unwrap();
        let s = CpuSolver::new(&case);
        let v = visits(&s.prm, &s.grid, &s.ps.pos, &s.ps.kind, FLUID);
        let n = s.ps.kind.iter().filter(|&&k| k == FLUID).count() as f64;
        let per = (v.fluid + v.wall) / n;
        assert!(per > 15.0 && per <= 36.0, "{per} neighbours a fluid particle");
        assert!(v.candidates > v.fluid + v.wall, "{v:?}");
        // the distance test takes about pi R^2 of the (5 R / 2)^2 walked: a half, with the walls
        let share = (v.fluid + v.wall) / v.candidates;
        assert!(share > 0.3 && share < 0.6, "{share}");
        assert!(density_rate_flops(&s.prm, v) > WALK * v.candidates);
    }
}
