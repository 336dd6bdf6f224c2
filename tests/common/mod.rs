#![allow(dead_code)]
//! Helpers shared by the integration tests.

use remous::case::{Case, Overrides};
use std::path::{Path, PathBuf};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn case_path(name: &str) -> PathBuf {
    root().join("cases").join(format!("{name}.toml"))
}

pub fn load(name: &str, ov: Overrides) -> Case {
    Case::load(&case_path(name), &ov).unwrap_or_else(|e| panic!("{e}"))
}

pub fn load_path(p: &Path) -> Case {
    Case::load(p, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Small deterministic generator (xorshift), so the tests need no extra crate.
pub struct Rng(pub u64);

impl Rng {
    pub fn f(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    pub fn sym(&mut self) -> f32 {
        2.0 * self.f() - 1.0
    }
}

/// max |g - c| / max |c| over a field.
pub fn rel(g: &[f32], c: &[f32]) -> f32 {
    let scale = c.iter().fold(0f32, |m, x| m.max(x.abs())).max(1e-30);
    g.iter().zip(c).fold(0f32, |m, (a, b)| m.max((a - b).abs())) / scale
}

/// GPU field against CPU field, relative to the CPU field's largest magnitude.
pub fn assert_close(what: &str, g: &[f32], c: &[f32], tol: f32) {
    assert_eq!(g.len(), c.len(), "{what}: lengths");
    let e = rel(g, c);
    println!("{what}: relative difference {e:.3e}");
    assert!(e <= tol, "{what}: GPU and CPU differ by {e:.3e} (tolerance {tol:.0e})");
}

/// Component k of the first n vec4 entries.
pub fn col(v: &[[f32; 4]], k: usize, n: usize) -> Vec<f32> {
    v[..n].iter().map(|x| x[k]).collect()
}

/// The CPU side of binning and wall extrapolation at time t, as the GPU's `prepare` does it:
/// the grid, u_w, the right-side values and the hydrostatic densities (p and rho of the walls
/// are written into `ps`).
pub struct Prepared {
    pub grid: remous::cpu::Grid,
    pub uw: Vec<[f32; 2]>,
    pub right: Vec<[f32; 4]>,
    pub rho_h: Vec<f32>,
}

pub fn cpu_prepare(
    prm: &remous::params::SimParams,
    motions: &[remous::cpu::gate_motion::GpuMotion],
    t: f32,
    ps: &mut remous::geometry::Particles,
) -> Prepared {
    let n = ps.len();
    let mut grid = remous::cpu::Grid::default();
    remous::cpu::bin::bin(prm, &ps.pos, &ps.kind, &mut grid);
    let (mut uw, mut right, mut rho_h) = (vec![[0f32; 2]; n], vec![[0f32; 4]; n], vec![0f32; n]);
    remous::cpu::wall_extrapolation::wall_extrapolation(
        prm,
        &grid,
        motions,
        t,
        &ps.pos,
        &ps.vel,
        &ps.kind,
        &ps.body,
        &ps.two_sided,
        &mut ps.p,
        &mut ps.rho,
        &mut uw,
        &mut right,
        &mut rho_h,
    );
    Prepared { grid, uw, right, rho_h }
}
