//! The grid study: E against the spacing.

use super::*;

/// E(t) of one closure at several spacings.
pub fn grid_section(profiles: &[Profile], grid: &[Record]) -> String {
    let mut md = String::new();
    let Some(first) = grid.first() else { return md };
    let _ = writeln!(md, "## Grid convergence ({}, janosi_d38)\n", first.closure);
    let _ = writeln!(
        md,
        "| dr | particles | {} | mean E | wall time (s) |\n|---|---|{}---|---|",
        profiles.iter().map(|p| format!("{:.3} s", p.t)).collect::<Vec<_>>().join(" | "),
        "---|".repeat(profiles.len())
    );
    for g in grid {
        let e = errors(g, profiles);
        let got: Vec<f64> = e.iter().flatten().copied().collect();
        let mean = (got.len() == e.len()).then(|| got.iter().sum::<f64>() / got.len() as f64);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.0} |",
            mm(g.dr_m),
            g.particles,
            e.iter().map(|x| fmt(*x, 100.0, 2)).collect::<Vec<_>>().join(" | "),
            fmt(mean, 100.0, 2),
            g.wall_time_s
        );
    }
    let _ = writeln!(md, "\nE(t) in cm.\n");
    md
}
