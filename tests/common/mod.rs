#![allow(dead_code)]
//! Helpers shared by the integration tests.

use remous::case::{Case, Overrides};
use std::path::{Path, PathBuf};

/// The repository's root: REMOUS_ROOT where set (a test binary run from another checkout, as
/// scripts/device-check.sh runs the ones scripts/device-pack.sh built), else the crate's folder.
pub fn root() -> PathBuf {
    match std::env::var_os("REMOUS_ROOT") {
        Some(r) => PathBuf::from(r),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")),
    }
}

/// The sections a test case begins with: `[case]` (version 1, its name and end time) and
/// `[domain]` from `min` to `max`; the fluid, numerics, blocks and walls follow.
pub fn case_head(name: &str, t_end_s: f64, min: [f64; 2], max: [f64; 2]) -> String {
    format!(
        "[case]\nversion = 1\nname = \"{name}\"\nt_end_s = {t_end_s:?}\n[domain]\nmin_m = {min:?}\nmax_m = {max:?}\n"
    )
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

/// A GPU update against its CPU twin by what the update changed: the increments g - x0 and
/// c - x0 from the state before, to `tol` of the largest increment, beyond two roundings of
/// each stored value (2 f32::EPSILON |c|, which an FMA or an order of operations may take).
/// Held to the field's own scale instead, a 1e-6 tolerance on rho (about 1e-3 kg/m^3) would let
/// an increment of 1e-2 kg/m^3 be off by a tenth.
pub fn assert_increment(what: &str, g: &[f32], c: &[f32], x0: &[f32], tol: f32) {
    assert!(g.len() == c.len() && c.len() == x0.len(), "{what}: lengths");
    let scale = c.iter().zip(x0).fold(0f32, |m, (c, x)| m.max((c - x).abs()));
    assert!(scale > 0.0, "{what}: nothing changed");
    let mut worst = (0f32, 0usize);
    for i in 0..c.len() {
        let e = ((g[i] - c[i]).abs() - 2.0 * f32::EPSILON * c[i].abs()).max(0.0);
        if e > worst.0 {
            worst = (e, i);
        }
    }
    let e = worst.0 / scale;
    println!("{what}: increment difference {e:.3e} of the largest increment {scale:.3e}");
    assert!(
        e <= tol,
        "{what}: GPU and CPU increments differ by {e:.3e} of the largest (tolerance {tol:.0e}), at {}: {} against {} from {}",
        worst.1,
        g[worst.1],
        c[worst.1],
        x0[worst.1]
    );
}

/// Component k of the first n vec4 entries.
pub fn col(v: &[[f32; 4]], k: usize, n: usize) -> Vec<f32> {
    v[..n].iter().map(|x| x[k]).collect()
}

/// The CPU side of binning and wall extrapolation at time t, as the GPU's `prepare` does it:
/// the grid, u_w, the right-side values and the hydrostatic densities (p and rho of the walls
/// are written into `ps`); with two phases (prm.two_phase) after cpu::phase::phase_walls, with
/// each wall's g - a_w.
pub struct Prepared {
    pub grid: remous::cpu::Grid,
    pub uw: Vec<[f32; 2]>,
    pub right: Vec<[f32; 4]>,
    pub rho_h: Vec<f32>,
    pub wall_g: Vec<[f32; 2]>,
}

pub fn cpu_prepare(
    prm: &remous::layout::SimParams,
    motions: &[remous::layout::GpuMotion],
    t: f32,
    ps: &mut remous::geometry::Particles,
) -> Prepared {
    let n = ps.len();
    let mut grid = remous::cpu::Grid::default();
    remous::cpu::bin::bin(prm, &ps.pos, &ps.kind, &mut grid);
    let (mut uw, mut right, mut rho_h) = (vec![[0f32; 2]; n], vec![[0f32; 4]; n], vec![0f32; n]);
    let out = remous::cpu::wall_extrapolation::WallValues { uw: &mut uw, right: &mut right, rho_h: &mut rho_h };
    remous::cpu::wall_extrapolation::wall_extrapolation(prm, &grid, motions, t, ps, out);
    let mut wall_g = vec![[0f32; 2]; n];
    if let Some(ph) = remous::phase::Phases::of_params(prm) {
        let out = remous::cpu::phase::PhaseWalls { rho_h: &mut rho_h, wall_g: &mut wall_g };
        remous::cpu::phase::phase_walls(&ph, prm, (motions, t), ps, out);
    }
    Prepared { grid, uw, right, rho_h, wall_g }
}

/// Why a check is skipped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Skip {
    /// A tool the check needs is missing here (an adapter, VTK, root): an error under
    /// REMOUS_NO_SKIP=1, as in CI.
    Missing,
    /// The check does not apply to this machine (a real GPU where a software adapter is tested),
    /// or REMOUS_SKIP_GPU=1 asked for it.
    Here,
}

/// Says that a check is skipped, where `cargo test` shows it: written to the process's stderr
/// itself, past the harness's capture of a passing test's output, and appended to the file
/// REMOUS_SKIP_LOG names (`.ci/run` lists it at the end). Under REMOUS_NO_SKIP=1 a skip for a
/// missing tool fails the test instead.
pub fn skip(kind: Skip, check: &str, why: &str) {
    use std::io::Write;
    if kind == Skip::Missing && std::env::var("REMOUS_NO_SKIP").as_deref() == Ok("1") {
        panic!("{check}: {why} (REMOUS_NO_SKIP=1: a missing tool is an error here)");
    }
    let bin = std::env::current_exe().ok().and_then(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()));
    // the test binary's name without cargo's hash
    let bin = bin.map(|b| b.rsplit_once('-').map_or(b.clone(), |(n, _)| n.to_string())).unwrap_or_default();
    let line = format!("SKIPPED [{bin}] {check}: {why}\n");
    let _ = std::io::stderr().write_all(line.as_bytes());
    if let Some(log) = std::env::var_os("REMOUS_SKIP_LOG") {
        if let Ok(mut f) = std::fs::OpenOptions::new().create(true).append(true).open(log) {
            let _ = f.write_all(line.as_bytes());
        }
    }
}

/// Whether REMOUS_SKIP_GPU asks to skip the GPU tests: the value 1, and only it.
pub fn skip_gpu() -> bool {
    std::env::var("REMOUS_SKIP_GPU").as_deref() == Ok("1")
}

/// The GPU context of a GPU test; without an adapter the test fails, unless REMOUS_SKIP_GPU=1
/// says to skip it (then None, and the skip is reported by [`skip`]).
pub fn gpu_context() -> Option<remous::gpu::context::GpuContext> {
    match remous::gpu::context::GpuContext::new() {
        Ok(c) => Some(c),
        Err(e) if skip_gpu() => {
            skip(Skip::Here, "a GPU test", &format!("{e} (REMOUS_SKIP_GPU=1)"));
            None
        }
        Err(e) => panic!("{e} (set REMOUS_SKIP_GPU=1 to skip the GPU tests)"),
    }
}

/// A random valid state of a case given as TOML: fluid positions jittered by 0.3 dr, random
/// velocities (|u_i| < 0.5 m/s) and densities (within 1 % of rho0), pressures from the EOS.
/// Then, so that the neighbour loops meet what a run meets and the jitter alone never makes:
/// one fluid particle in 23 moved to 0.1-0.2 dr from another (the kernels' small-r branches,
/// q < 0.5), and one in 29 put on an interior cell border in x (one in 58 in y too).
pub fn random_state(
    src: &str,
    seed: u64,
) -> (remous::case::Case, remous::layout::SimParams, remous::geometry::Particles, Vec<remous::layout::GpuMotion>) {
    use remous::geometry;
    let case = remous::case::Case::parse(src, "random.toml", &remous::case::Overrides::default()).unwrap();
    let mut ps = geometry::build(&case);
    let mut rng = Rng(seed);
    let dr = case.numerics.dr_m as f32;
    let prm = remous::layout::SimParams::new(&case, ps.len(), 0.3);
    // two phases: each particle's density about its phase's rho0, p on its phase's equation
    let phases = remous::phase::Phases::of_params(&prm);
    for i in 0..ps.len() {
        if ps.kind[i] == geometry::FLUID {
            ps.pos[i][0] += 0.3 * dr * rng.sym();
            ps.pos[i][1] += 0.3 * dr * rng.sym();
            ps.vel[i] = [0.5 * rng.sym(), 0.5 * rng.sym()];
            let x = 1.0 + 0.01 * rng.sym();
            match &phases {
                Some(ph) => {
                    let k = ps.phase[i];
                    ps.rho[i] = ph.rho0[k as usize] * x;
                    ps.p[i] = ph.eos(k, ps.rho[i]);
                }
                None => {
                    ps.rho[i] = prm.rho0 * x;
                    ps.p[i] = prm.eos(ps.rho[i]);
                }
            }
        }
    }
    let fluid: Vec<usize> = (0..ps.len()).filter(|&i| ps.kind[i] == geometry::FLUID).collect();
    // two phases: one fluid particle in 31 of the other phase, so that pairs cross the
    // interface within each phase too, not only along it
    if let Some(ph) = &phases {
        for &i in fluid.iter().skip(5).step_by(31) {
            let k = 1 - ps.phase[i];
            ps.phase[i] = k;
            ps.rho[i] = ph.rho0[k as usize] * (1.0 + 0.01 * rng.sym());
            ps.p[i] = ph.eos(k, ps.rho[i]);
            // its volume dr^2, as geometry::build gives a particle of its phase
            ps.mass[i] = ph.rho0[k as usize] * dr * dr;
        }
    }
    for w in fluid.windows(2).step_by(23) {
        let (a, b) = (w[0], w[1]);
        let (d, angle) = ((0.1 + 0.1 * rng.f()) * dr, std::f32::consts::TAU * rng.f());
        ps.pos[a] = [ps.pos[b][0] + d * angle.cos(), ps.pos[b][1] + d * angle.sin()];
    }
    let (lo, cell, ncell) = (prm.domain_min, prm.cell_size, prm.ncell);
    let border = |x: f32, k: usize| lo[k] + ((x - lo[k]) / cell[k]).round().clamp(1.0, ncell[k] as f32 - 1.0) * cell[k];
    for (j, &i) in fluid.iter().enumerate().skip(11).step_by(29) {
        ps.pos[i][0] = border(ps.pos[i][0], 0);
        if j % 2 == 0 {
            ps.pos[i][1] = border(ps.pos[i][1], 1);
        }
    }
    let motions = geometry::moving_walls(&case).iter().map(remous::layout::GpuMotion::from_case).collect();
    (case, prm, ps, motions)
}

/// A channel periodic in x between a bed and a lid moving at 0.3 m/s, molteni diffusion: the
/// random states of the passes across a periodic seam (tests/gpu_passes.rs, tests/gpu_closures.rs).
pub const CHANNEL: &str = r#"
[case]
version = 1
name = "random_periodic"
t_end_s = 1.0
[domain]
min_m = [0.0, -0.05]
max_m = [0.6, 0.35]
periodic_x = true
[fluid]
c0_m_s = 20.0
nu0_m2_s = 1.0e-3
gravity_m_s2 = [0.5, -9.81]
[numerics]
dr_m = 0.01
density_diffusion = "molteni"
[[fluid_block]]
min_m = [0.0, 0.0]
max_m = [0.6, 0.3]
[[wall]]
type = "box"
min_m = [0.0, 0.0]
max_m = [0.6, 0.3]
faces = ["bottom"]
[[wall]]
type = "box"
min_m = [0.0, 0.0]
max_m = [0.6, 0.3]
faces = ["top"]
motion = { velocity_m_s = [0.3, 0.0] }
"#;

/// A tank with a gate that opens with acceleration, fourtakas diffusion: the random states of
/// the pass tests (tests/gpu_passes.rs, tests/cpu_fused.rs).
pub const TANK: &str = r#"
[case]
version = 1
name = "random"
t_end_s = 1.0
[domain]
min_m = [-0.05, -0.05]
max_m = [1.05, 0.6]
[fluid]
c0_m_s = 20.0
nu0_m2_s = 1.0e-3
[numerics]
dr_m = 0.01
density_diffusion = "fourtakas"
[[fluid_block]]
min_m = [0.0, 0.0]
max_m = [0.8, 0.3]
[[wall]]
type = "box"
min_m = [0.0, 0.0]
max_m = [1.0, 0.5]
faces = ["left", "right", "bottom"]
[[wall]]
type = "gate"
x_m = 0.4
y_min_m = 0.02
y_max_m = 0.4
motion = { start_s = 0.0, velocity_m_s = [0.0, 0.5], acceleration_m_s2 = [0.0, 2.0], stop_after_m = 1.0 }
"#;

/// A case of tests/common with air above its water ([air] and an air block up to 0.45 m over
/// the tank's width): the random states of the two-phase passes.
#[allow(dead_code)]
pub fn two_phase(case: &str) -> String {
    assert!(case.contains("[[fluid_block]]\nmin_m = [0.0, 0.0]\nmax_m = [0.8, 0.3]\n"), "the tank's water");
    format!(
        "{case}\n[air]\nrho0_kg_m3 = 1.205\nnu0_m2_s = 1.5e-5\n\n[[fluid_block]]\nphase = \"air\"\nmin_m = [0.0, 0.3]\nmax_m = [0.95, 0.45]\n"
    )
}

/// Walls at angles: a bed rising at 30 degrees from x = 0.5 m (a polyline run under the tank's
/// end wall), a cylinder of 16 sides moving through the water, the water a polygon shaped to the
/// bed and filled to 0.25 m (the random states of the passes against polygon walls).
#[allow(dead_code)]
pub const SLOPES: &str = r#"
[case]
version = 1
name = "random_slopes"
t_end_s = 1.0
[domain]
min_m = [-0.1, -0.1]
max_m = [1.1, 0.6]
[fluid]
c0_m_s = 20.0
nu0_m2_s = 1.0e-3
[numerics]
dr_m = 0.01
density_diffusion = "fourtakas"
[[fluid_block]]
vertices_m = [[0.0, 0.0], [0.5, 0.0], [0.95, 0.2598], [0.0, 0.2598]]
fill_to_m = 0.25
[[wall]]
type = "box"
min_m = [0.0, 0.0]
max_m = [1.0, 0.5]
faces = ["left", "right"]
[[wall]]
type = "polygon"
fluid_side = "left"
vertices_m = [[-0.06, 0.0], [0.5, 0.0], [1.06, 0.3233]]
[[wall]]
type = "polygon"
closed = true
fluid_side = "outside"
vertices_m = [[0.31000, 0.12000], [0.30543, 0.14296], [0.29243, 0.16243], [0.27296, 0.17543], [0.25000, 0.18000], [0.22704, 0.17543], [0.20757, 0.16243], [0.19457, 0.14296], [0.19000, 0.12000], [0.19457, 0.09704], [0.20757, 0.07757], [0.22704, 0.06457], [0.25000, 0.06000], [0.27296, 0.06457], [0.29243, 0.07757], [0.30543, 0.09704]]
motion = { start_s = 0.0, velocity_m_s = [0.1, 0.05] }
"#;

/// Runs the forces pipeline `pipeline`; on a CPU adapter with subgroups (where the solver uses
/// them) first checks that its `_subgroup` form gives the same ad (with the partials of the time
/// step that follow the particles' entries) and prod from the same inputs, bit for bit (the same
/// sums in the same order). Leaves the plain pipeline's results.
#[allow(dead_code)]
pub fn run_forces_checking_subgroup_form(g: &mut remous::gpu::solver::GpuSolver, pipeline: &str) {
    use remous::gpu::solver::bind;
    let bits = |v: Vec<[f32; 4]>| v.iter().flat_map(|x| x.map(f32::to_bits)).collect::<Vec<u32>>();
    let shared = g.ctx.shared_neighbour_loads();
    let (mut ad0, prod0): (Vec<[f32; 4]>, Vec<[f32; 4]>) = (g.read_buffer(bind::AD), g.read_buffer(bind::PROD));
    // NaN partials, so that one not written shows
    let n = g.n;
    ad0[n..].fill([f32::NAN; 4]);
    let sub = shared.then(|| {
        g.write_buffer(bind::AD, &ad0);
        g.run_pass(&format!("{pipeline}_subgroup"));
        let r = (bits(g.read_buffer(bind::AD)), bits(g.read_buffer(bind::PROD)));
        g.write_buffer(bind::PROD, &prod0);
        r
    });
    g.write_buffer(bind::AD, &ad0);
    g.run_pass(pipeline);
    // the plain pass writes a partial per workgroup of 128 (the first slots), the subgroup form
    // one per subgroup (every slot, subgroups 8 wide on lavapipe): the same maxima
    let groups = n.div_ceil(128);
    let max_of = |p: &[u32]| -> [u32; 4] {
        let mut m = [0u32; 4];
        for q in p.chunks(4) {
            for k in 0..4 {
                // non-negative floats order as their bits
                m[k] = m[k].max(q[k]);
            }
        }
        m
    };
    let plain = bits(g.read_buffer(bind::AD));
    if let Some((ad, prod)) = sub {
        assert!(ad[..4 * n] == plain[..4 * n], "{pipeline}_subgroup: ad differs from {pipeline}'s");
        let all = &ad[4 * n..];
        assert!(all.iter().all(|&x| f32::from_bits(x).is_finite()), "{pipeline}_subgroup: a partial not written");
        assert!(all.len() > 4 * groups, "{pipeline}_subgroup: no more partials than workgroups");
        assert_eq!(
            max_of(all),
            max_of(&plain[4 * n..4 * (n + groups)]),
            "{pipeline}_subgroup: the partials of the time step reduce otherwise than {pipeline}'s"
        );
        assert!(prod == bits(g.read_buffer(bind::PROD)), "{pipeline}_subgroup: prod differs from {pipeline}'s");
    }
    let written = &plain[4 * n..4 * (n + groups)];
    assert!(!written.is_empty(), "no partials after the particles' ad");
    assert!(written.iter().all(|&x| f32::from_bits(x).is_finite()), "{pipeline}: a partial not written");
}

/// The kernels written again from their published definitions, in f64, as the tests'
/// reference (not the solver's `remous::kernel`): with q = r/h,
/// - quartic M5 spline (Price 2012, J. Comput. Phys. 231, table 1, support 2.5 h):
///   w = 96/(1199 pi h^2) [(5/2 - q)^4 - 5 (3/2 - q)^4 + 10 (1/2 - q)^4], each term where positive;
/// - Wendland C2 (Wendland 1995; in 2D with support 2 h, Dehnen & Aly 2012):
///   w = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1);
/// - cubic M4 spline (Monaghan & Lattanzio 1985, support 2 h):
///   w = 10/(7 pi h^2) [1 - 3/2 q^2 + 3/4 q^3] on q < 1, 10/(7 pi h^2) (2 - q)^3/4 on 1 <= q < 2.
///
/// Returns (w, dw/dr) at r.
pub fn reference_kernel(kind: remous::kernel::KernelKind, h: f64, r: f64) -> (f64, f64) {
    use remous::kernel::KernelKind;
    use std::f64::consts::PI;
    let q = r / h;
    let p = |x: f64| x.max(0.0);
    match kind {
        KernelKind::Quartic => {
            let s = 96.0 / (1199.0 * PI * h * h);
            let w = s * (p(2.5 - q).powi(4) - 5.0 * p(1.5 - q).powi(4) + 10.0 * p(0.5 - q).powi(4));
            let d = -4.0 * s / h * (p(2.5 - q).powi(3) - 5.0 * p(1.5 - q).powi(3) + 10.0 * p(0.5 - q).powi(3));
            (w, d)
        }
        KernelKind::WendlandC2 => {
            let s = 7.0 / (4.0 * PI * h * h);
            if q >= 2.0 {
                return (0.0, 0.0);
            }
            let t = 1.0 - 0.5 * q;
            // d/dq: -2 t^3 (2q + 1) + 2 t^4
            (s * t.powi(4) * (2.0 * q + 1.0), s / h * (-2.0 * t.powi(3) * (2.0 * q + 1.0) + 2.0 * t.powi(4)))
        }
        KernelKind::Cubic => {
            let s = 10.0 / (7.0 * PI * h * h);
            if q < 1.0 {
                (s * (1.0 - 1.5 * q * q + 0.75 * q * q * q), s / h * (-3.0 * q + 2.25 * q * q))
            } else if q < 2.0 {
                (s * 0.25 * (2.0 - q).powi(3), -s / h * 0.75 * (2.0 - q).powi(2))
            } else {
                (0.0, 0.0)
            }
        }
    }
}

/// The lattice sums of the reference kernel for a particle at `offset` (in dr) from a site of a
/// full square lattice of spacing dr = 1 and h = h_over_dr: sum V w, sum V grad_a w and the first
/// moment sum V r_ab (x) grad_a w (ideally 1, 0 and -I).
pub fn reference_lattice_sums(
    kind: remous::kernel::KernelKind,
    h_over_dr: f64,
    offset: [f64; 2],
) -> (f64, [f64; 2], [[f64; 2]; 2]) {
    let n = (kind.support() as f64 * h_over_dr).ceil() as i32 + 2;
    let (mut s, mut g, mut m) = (0f64, [0f64; 2], [[0f64; 2]; 2]);
    for j in -n..=n {
        for i in -n..=n {
            let rab = [offset[0] - i as f64, offset[1] - j as f64];
            let r = (rab[0] * rab[0] + rab[1] * rab[1]).sqrt();
            let (w, d) = reference_kernel(kind, h_over_dr, r);
            s += w;
            if r > 0.0 {
                for a in 0..2 {
                    g[a] += d * rab[a] / r;
                    for b in 0..2 {
                        m[a][b] += rab[a] * d * rab[b] / r;
                    }
                }
            }
        }
    }
    (s, g, m)
}
