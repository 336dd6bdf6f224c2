//! The CPU path's fused neighbour loop (forces_density, used by the predictor-corrector step)
//! gives exactly what the separate passes give: density_rate's d rho/dt and forces'
//! accelerations and stress ratios, bit for bit, laminar and with a k-model and wall law.

mod common;
use common::random_state;
use remous::cpu;
use remous::cpu::forces::{Continuity, Turbulence};

const TANK: &str = r#"
[case]
version = 1
name = "fused"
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

#[test]
fn forces_density_equals_density_rate_and_forces() {
    let (_, prm, mut ps, motions) = random_state(TANK, 5);
    let t = 0.05f32;
    cpu::gate_motion::gate_motion(&prm, &motions, t, &ps.pos0, &ps.kind, &ps.body, &mut ps.pos, &mut ps.vel);
    let common::Prepared { grid, uw, right, rho_h } = common::cpu_prepare(&prm, &motions, t, &mut ps);
    let n = ps.len();
    let mut rng = common::Rng(3);
    let nu_k: Vec<[f32; 4]> =
        (0..n).map(|_| [1e-4 * rng.f(), 0.0, 1e-3 * (0.1 + rng.f()), 1e-2 * (0.1 + rng.f())]).collect();
    let k_eps = Turbulence { nu_k: &nu_k, k_term: true, wall_law: Some((0, 0.0)), vel: &ps.vel };
    let mut checked = 0;
    for turb in [None, Some(k_eps)] {
        let mut drho = vec![0f32; n];
        cpu::density_rate::density_rate(&prm, &grid, &ps.pos, &ps.vel, &ps.rho, &ps.mass, &ps.kind, &rho_h, &mut drho);
        let (mut acc, mut ratio) = (vec![[0f32; 2]; n], vec![0f32; n]);
        cpu::forces::forces(
            &prm,
            &grid,
            &ps.pos,
            &uw,
            &ps.rho,
            &ps.p,
            &ps.mass,
            &ps.kind,
            &ps.two_sided,
            &right,
            turb,
            &mut acc,
            &mut ratio,
        );
        let mut fused_drho = vec![f32::NAN; n];
        // forces leaves the ratio of laminar runs as it was: start both from 0
        let (mut fused_acc, mut fused_ratio) = (vec![[f32::NAN; 2]; n], vec![0f32; n]);
        let cont = Continuity { vel: &ps.vel, rho_h: &rho_h, drho: &mut fused_drho };
        cpu::forces::forces_density(
            &prm,
            &grid,
            &ps.pos,
            &uw,
            &ps.rho,
            &ps.p,
            &ps.mass,
            &ps.kind,
            &ps.two_sided,
            &right,
            turb,
            cont,
            &mut fused_acc,
            &mut fused_ratio,
        );
        assert!(drho.iter().any(|&d| d != 0.0) && acc.iter().any(|a| a[0] != 0.0), "a trivial state");
        same("d rho/dt", &fused_drho, &drho);
        same("accelerations", &fused_acc, &acc);
        same("stress ratios", &fused_ratio, &ratio);
        checked += 1;
    }
    assert_eq!(checked, 2);
}

/// Bit-for-bit equality, naming the first particle that differs.
fn same<T: PartialEq + std::fmt::Debug>(what: &str, got: &[T], want: &[T]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    if let Some(i) = (0..got.len()).find(|&i| got[i] != want[i]) {
        panic!("{what}: particle {i} gives {:?}, the separate passes {:?}", got[i], want[i]);
    }
}
