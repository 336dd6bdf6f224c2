//! The gate case janosi_d38 at dr = 4 mm, laminar, to t = 0.6 s: the bore's front advances at
//! 1.0 to 1.4 m/s between 0.3 and 0.6 s (Stoker 1.14 m/s, experiment about 1.2 m/s), and no
//! fluid particle crosses a wall.

mod common;
use remous::case::Overrides;
use remous::cpu::CpuSolver;
use remous::geometry::FLUID;

#[test]
fn janosi_d38_front_speed_and_no_leak() {
    let ov = Overrides { dr_m: Some(0.004), ..Default::default() };
    let case = common::load("janosi_d38", ov);
    let mut s = CpuSolver::new(&case);
    let mut fronts = vec![];
    for t in [0.3, 0.4, 0.5, 0.6] {
        s.run_to(t);
        let (_, front) = remous::surface_and_front(&case, &s.prm, &s.grid, &s.ps);
        fronts.push((t, front.expect("a front exists")));
    }
    // least-squares slope of x_front(t)
    let n = fronts.len() as f64;
    let (mt, mx) = (fronts.iter().map(|f| f.0).sum::<f64>() / n, fronts.iter().map(|f| f.1).sum::<f64>() / n);
    let num: f64 = fronts.iter().map(|f| (f.0 - mt) * (f.1 - mx)).sum();
    let den: f64 = fronts.iter().map(|f| (f.0 - mt).powi(2)).sum();
    let speed = num / den;
    println!("janosi_d38 dr = 4 mm: fronts {fronts:?}, speed {speed:.3} m/s, escaped {}", s.escaped);
    assert!((1.0..=1.4).contains(&speed), "front speed {speed} m/s");
    // nothing left the domain box, and no fluid particle passed the first layer of dummy
    // particles (their centres stand dr/2 behind the tank's inner faces x = 0, x = 1.18, y = 0;
    // a particle centre may sit a little past the face itself)
    assert_eq!(s.escaped, 0, "particles left the domain");
    let half = 0.5 * case.numerics.dr_m as f32;
    for i in 0..s.ps.len() {
        if s.ps.kind[i] == FLUID {
            let p = s.ps.pos[i];
            assert!(p[0] >= -half && p[0] <= 1.18 + half && p[1] >= -half, "fluid particle {i} inside a wall at {p:?}");
        }
    }
}
