//! Still water against polygon walls, the shipped rest cases at a coarse spacing on the CPU
//! path: a trapezoidal basin (banks at 30 and 60 degrees) and a tank around a circular obstacle
//! (48 vertices). After 1 s the water is still at rest, the pressure of the dummy particles
//! next to the water is hydrostatic, and no fluid particle has passed a wall.

mod common;
use remous::case::{Case, Overrides};
use remous::cpu::CpuSolver;
use remous::geometry::FLUID;

/// After the case's 1 s: `remous::validate::analytic::rest_errors` of the state (the largest
/// speed over sqrt(g H), the wall pressure's error, the fluid past a wall or out of the domain).
pub fn rest(case: &Case) -> (f64, f64, usize) {
    let mut s = CpuSolver::new(case);
    s.run_to(case.case.t_end_s);
    let (u, p, through) = remous::validate::analytic::rest_errors(case, &s.ps);
    (u, p, through + s.escaped)
}

fn check(name: &str, dr: f64) {
    let case = common::load(name, Overrides { dr_m: Some(dr), ..Default::default() });
    let (u, p, through) = rest(&case);
    println!("{name} at dr = {dr} m, 1 s: largest speed {u:.3e} sqrt(g H), wall pressure error {:.3} %, {through} through a wall", 100.0 * p);
    // the rectangular tank beside it, for scale
    let mut tank = common::load("hydrostatic", Overrides { dr_m: Some(dr), ..Default::default() });
    tank.case.t_end_s = 1.0;
    let (ut, pt, _) = rest(&tank);
    println!(
        "hydrostatic (rectangular) at dr = {dr} m, 1 s: largest speed {ut:.3e} sqrt(g H), wall pressure error {:.3} %",
        100.0 * pt
    );
    assert_eq!(through, 0, "{name}: fluid particles behind a wall");
    assert!(u < U_MAX, "{name}: largest speed {u} sqrt(g H)");
    assert!(p < P_MAX, "{name}: wall pressure error {p}");
}

/// Tolerances, wide of what was measured (`cargo test --release --test polygon_rest --
/// --nocapture`; docs/geometry.md): at dr = 2 cm the basin's largest speed is 0.089 sqrt(g H)
/// and its wall pressure 2.4 % off, the obstacle's 0.078 and 1.4 % (the rectangular
/// hydrostatic tank's at the same spacing and time: 0.024 and 0.63 %). The fastest particles
/// stand next to the inclined walls, where the lattice of the water meets the layers unevenly
/// and settles. These bound a wall that leaks or pushes (which gives speeds of order sqrt(g H));
/// they are not the targets of 1e-3 sqrt(g H) and 2 %, which these runs do not meet,
/// nor does the rectangular tank at 1 s.
const U_MAX: f64 = 0.15;
const P_MAX: f64 = 0.04;

#[test]
fn still_water_in_a_trapezoidal_basin_stays_at_rest() {
    check("basin_trapezoid", 0.02);
}

#[test]
fn still_water_around_a_circular_obstacle_stays_at_rest() {
    check("cylinder_still", 0.02);
}

/// The gate case's bore running up a 1:2 slope (cases/janosi_d38_ramp.toml) at dr = 8 mm,
/// laminar, to 1.5 s: no water lost, none past the bed's first layer of dummy particles at any
/// hundredth of a second, and its run-up (the highest water touching the slope) on the slope,
/// above the still level and below the slope's top at the end wall.
#[test]
fn a_bore_runs_up_a_polygon_slope_and_none_of_it_leaks() {
    let case = common::load("janosi_d38_ramp", Overrides { dr_m: Some(0.008), ..Default::default() });
    let bed = case.wall.iter().find_map(|w| w.outline()).expect("a polygon bed");
    let dr = case.numerics.dr_m;
    let mut s = CpuSolver::new(&case);
    let fluid0 = s.ps.count(FLUID);
    let mut best = 0.0f64;
    for k in 1..=150 {
        s.run_to(k as f64 * 0.01);
        best = best.max(remous::analysis::run_up(&s.ps, &bed, 0.9, 1.5 * dr).unwrap_or(0.0));
        let behind = remous::validate::analytic::behind(&s.ps, &bed, dr);
        assert_eq!(behind, 0, "t = {:.2} s: fluid behind the bed", k as f64 * 0.01);
    }
    println!("janosi_d38_ramp at dr = 8 mm, laminar: run-up {best:.4} m");
    assert_eq!(s.ps.count(FLUID), fluid0, "water left the domain");
    assert_eq!(s.escaped, 0);
    assert!(best > 0.038 + 2.0 * dr && best < 0.55 - 2.0 * dr, "run-up {best} m: not on the slope");
}
