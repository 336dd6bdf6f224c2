//! The geometry suite's section of a report: still water against polygon walls, and the gate
//! case's bore running up a polygon slope per closure (docs/geometry.md).

use super::report::integrity;
use super::{Check, Kind, Made, Record, Role};
use std::fmt::Write;

/// The tolerances of the rest cases after 1 s, wide of what was measured at 1 cm
/// (docs/geometry.md): they catch a wall that leaks or pushes, which gives speeds of order
/// sqrt(g H). The targets are the goals the rest cases are held to.
pub const REST_SPEED_TOLERANCE: f64 = 0.15;
pub const REST_PRESSURE_TOLERANCE: f64 = 0.04;
pub const REST_SPEED_TARGET: f64 = 1e-3;
pub const REST_PRESSURE_TARGET: f64 = 0.02;

/// The section and its checks.
pub fn geometry_section(made: &Made) -> (String, Vec<Check>) {
    let mut md = String::from(
        "## Polygon walls\n\nStill water after 1 s (cases/basin_trapezoid.toml: banks at 30 and 60 degrees; \
         cases/cylinder_still.toml: a 48-sided cylinder): the largest speed over sqrt(g H), the mean error of the \
         wall particles' pressure against rho0 g (H - y) over rho0 g H (those next to the water, 2 h or more \
         below its surface), and the fluid particles past a wall's first layer of dummy particles or out of \
         the domain (docs/geometry.md).\n\n\
         | case | dr (mm) | particles | largest speed / sqrt(g H) | wall pressure error (%) | through a wall | wall time (s) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let mut checks = vec![];
    let num = |rec: &Record, name: &str| rec.measure(name).unwrap_or(f64::NAN);
    for rec in made.of(Role::Rest) {
        let item = rec.label.clone();
        checks.extend(integrity(&rec, &item));
        let (u, p, through) = (num(&rec, "speed"), num(&rec, "wall pressure"), num(&rec, "through"));
        let _ = writeln!(
            md,
            "| {} | {:.0} | {} | {u:.3e} | {:.2} | {through:.0} | {:.0} |",
            rec.label,
            rec.dr_m * 1e3,
            rec.particles,
            100.0 * p,
            rec.wall_time_s
        );
        checks.push(Check::new(&item, "fluid particles through a wall", through, "", Some(0.0), Kind::Tolerance));
        for (kind, (lu, lp)) in [
            (Kind::Tolerance, (REST_SPEED_TOLERANCE, REST_PRESSURE_TOLERANCE)),
            (Kind::Target, (REST_SPEED_TARGET, REST_PRESSURE_TARGET)),
        ] {
            checks.push(Check::new(&item, "max |u| / sqrt(g H) after 1 s", u, "", Some(lu), kind));
            checks.push(Check::new(&item, "wall pressure error after 1 s", 100.0 * p, "%", Some(100.0 * lp), kind));
        }
    }
    let (beach, ramp): (Vec<Record>, Vec<Record>) =
        made.of(Role::RunUp).into_iter().partition(|r| r.case == "solitary_beach");
    if let Some(first) = ramp.first() {
        let _ = writeln!(
            md,
            "\nThe gate case's dam break onto a 38 mm wet bed rising at 1:2 from x = 0.9 m (cases/janosi_d38_ramp.toml) \
             at dr = {:.0} mm to 1.5 s, sampled every 0.01 s: the run-up (the highest water within 1.5 dr of the \
             slope), when it was reached, the water lost (left the domain) and the most water at once past the \
             bed's first layer of dummy particles.\n\n\
             | closure | run-up (m) | at t (s) | above the still level (m) | particles lost | behind the bed | wall time (s) |\n\
             |---|---|---|---|---|---|---|",
            first.dr_m * 1e3
        );
    }
    for rec in &ramp {
        let item = format!("ramp {}", rec.closure);
        checks.extend(integrity(rec, &item));
        let (r, at, behind) = (num(rec, "run-up"), num(rec, "run-up at"), num(rec, "behind"));
        let lost = rec.escaped.map_or(f64::NAN, |n| n as f64);
        let _ = writeln!(
            md,
            "| {} | {r:.4} | {at:.2} | {:.4} | {lost:.0} | {behind:.0} | {:.0} |",
            rec.closure,
            r - 0.038,
            rec.wall_time_s
        );
        checks.push(Check::new(&item, "run-up", r, "m", None, Kind::Info));
        checks.push(Check::new(&item, "fluid behind the slope (most at once)", behind, "", Some(0.0), Kind::Target));
    }
    for rec in &beach {
        let item = "solitary wave on a 1:19.85 beach";
        checks.extend(integrity(rec, item));
        let (d, h) = (SOLITARY_DEPTH_M, SOLITARY_HEIGHT_M);
        let r = num(rec, "run-up") - d;
        let law = synolakis_breaking_run_up(h / d);
        let _ = writeln!(
            md,
            "\nA solitary wave of H/d = {:.2} on d = {d} m breaking on a beach of slope 1:19.85 \
             (cases/solitary_beach.toml, laminar, dr = {:.0} mm, to {:.1} s): its run-up R (the highest water within \
             1.5 dr of the beach, above the still level) against Synolakis's (1987) law for breaking waves \
             measured on that beach, R/d = 1.109 (H/d)^0.582.\n\n\
             | R/d measured | at t (s) | R/d, Synolakis | difference | behind the beach | wall time (s) |\n\
             |---|---|---|---|---|---|\n\
             | {:.3} | {:.2} | {law:.3} | {:+.1} % | {:.0} | {:.0} |",
            h / d,
            rec.dr_m * 1e3,
            rec.times.last().copied().unwrap_or(0.0),
            r / d,
            num(rec, "run-up at"),
            100.0 * (r / d - law) / law,
            num(rec, "behind"),
            rec.wall_time_s
        );
        let mut c = Check::new(
            item,
            "|R/d - Synolakis| / Synolakis",
            100.0 * ((r / d - law) / law).abs(),
            "%",
            Some(10.0),
            Kind::Target,
        );
        c.at_least = false;
        checks.push(c);
    }
    (md, checks)
}

/// cases/solitary_beach.toml's still depth and wave height (m).
pub const SOLITARY_DEPTH_M: f64 = 0.2;
pub const SOLITARY_HEIGHT_M: f64 = 0.06;

/// Synolakis's (1987, J. Fluid Mech. 185) run-up of breaking solitary waves on a 1:19.85
/// beach, fitted to his measurements: R/d = 1.109 (H/d)^0.582.
pub fn synolakis_breaking_run_up(h_over_d: f64) -> f64 {
    1.109 * h_over_d.powf(0.582)
}
