//! Which closure: the ranking of the closures by mean aligned E with their spreads.

use super::*;

/// Which closure, stated with its uncertainty: each closure's mean E at the paper's alignment
/// with its spread over the round-off (the same run on cells of 4 x 1) and over the grids (the
/// other spacings run), the pairs that differ beyond the larger spread of the two, and whether
/// each of the paper's conclusions holds here.
pub fn ranking_section(
    plan: &Plan,
    profiles: &[Profile],
    gate: &[Record],
    roundoff: &[Record],
    grids: &[Record],
) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    let rows = rank_rows(profiles, gate, roundoff, grids);
    let mut order: Vec<&RankRow> = rows.iter().filter(|r| r.e.is_some()).collect();
    order.sort_by(|a, b| a.e.unwrap().total_cmp(&b.e.unwrap()));
    ranking_table(plan, profiles, (roundoff, grids), &order, &mut md, &mut checks);
    paper_claims(plan, profiles, gate, &order, &mut md, &mut checks);
    (md, checks)
}

/// A closure's mean aligned E with its spreads over the round-off and the grids.
pub(crate) struct RankRow {
    pub(crate) closure: String,
    pub(crate) e: Option<f64>,
    pub(crate) roundoff: Option<f64>,
    pub(crate) grid: Option<f64>,
}

impl RankRow {
    /// The larger of its two spreads (0 where neither was run).
    pub(crate) fn spread(&self) -> f64 {
        self.roundoff.into_iter().chain(self.grid).fold(0.0f64, f64::max)
    }
}

/// Each gate run's row: its mean aligned E, the 4 x 1 run against the 2 x 2 run of its own
/// spacing, and the largest difference to its other spacings.
pub(crate) fn rank_rows(profiles: &[Profile], gate: &[Record], roundoff: &[Record], grids: &[Record]) -> Vec<RankRow> {
    use crate::validate::align::align;
    let e_of = |r: &Record| align(r, profiles).paper.mean_e();
    gate.iter()
        .map(|g| {
            let e = e_of(g);
            let spread = |a: Option<f64>, b: Option<f64>| a.zip(b).map(|(a, b)| (a - b).abs());
            // the 4 x 1 run against the 2 x 2 run of its own spacing
            let ro = roundoff.iter().find(|x| x.closure == g.closure).and_then(|x| {
                let same = std::iter::once(g)
                    .chain(grids.iter())
                    .find(|y| y.closure == x.closure && (y.dr_m - x.dr_m).abs() < 1e-12);
                spread(e_of(x), same.and_then(e_of))
            });
            let gr: Vec<f64> = grids.iter().filter(|x| x.closure == g.closure).filter_map(e_of).collect();
            let spread = |other: Option<f64>| e.zip(other).map(|(a, b)| (a - b).abs());
            let grid = gr.iter().map(|&x| spread(Some(x))).fold(None, |m: Option<f64>, x| match (m, x) {
                (Some(a), Some(b)) => Some(a.max(b)),
                (None, x) => x,
                (m, None) => m,
            });
            RankRow { closure: g.closure.clone(), e, roundoff: ro, grid }
        })
        .collect()
}

/// The ranking's table, best first, with the data's floor, and the pairs apart beyond their
/// spreads; `others` the round-off runs and the grid runs.
pub(crate) fn ranking_table(
    plan: &Plan,
    profiles: &[Profile],
    others: (&[Record], &[Record]),
    order: &[&RankRow],
    md: &mut String,
    checks: &mut Vec<Check>,
) {
    use crate::validate::align::PAPER_SHIFT_S;
    let (roundoff, grids) = others;
    let other_drs: Vec<String> = {
        let mut v: Vec<f64> = grids.iter().map(|g| g.dr_m).collect();
        v.sort_by(|a, b| a.total_cmp(b));
        v.dedup();
        v.iter().map(|d| mm(*d)).collect()
    };
    let _ = writeln!(
        md,
        "## Which closure\n\nMean free-surface error over the eight experimental times at the paper's alignment \
         (the simulation {} ms earlier; section \"Timing and shape\"), gate case at dr = {}, best first, in cm, \
         with its spread over the round-off (the same run on cells of 4 x 1 against 2 x 2 at {}: every sum in \
         another order){}:\n",
        (PAPER_SHIFT_S * 1e3).round(),
        mm(plan.gate_dr),
        roundoff.first().map_or("-".to_string(), |x| mm(x.dr_m)),
        if other_drs.is_empty() {
            String::new()
        } else {
            format!(" and over the grids (the same closure at {})", other_drs.join(", "))
        }
    );
    // the data's floor (floor_section): the least mean E any run can score
    let depth = Dam::shipped("janosi_d38").bed_m;
    let floor = crate::validate::align::mean(
        &profiles.iter().map(|p| experiment::floor(p, depth).map(|f| f.e_floor_m)).collect::<Vec<_>>(),
    );
    let _ = writeln!(
        md,
        "| closure | mean aligned E | above the data's floor ({} cm) | round-off spread | grid spread |\n|---|---|---|---|---|",
        fmt(floor, 100.0, 2)
    );
    for r in order {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            r.closure,
            fmt(r.e, 100.0, 2),
            fmt(r.e.zip(floor).map(|(e, f)| e - f), 100.0, 2),
            fmt(r.roundoff, 100.0, 2),
            fmt(r.grid, 100.0, 2)
        );
        let item = format!("ranking {} {}", r.closure, mm(plan.gate_dr));
        for (q, v) in [
            ("mean aligned E", r.e),
            ("round-off spread of the mean aligned E", r.roundoff),
            ("grid spread of the mean aligned E", r.grid),
        ] {
            checks.push(Check::new(&item, q, v.map_or(f64::NAN, |v| v * 100.0), "cm", None, Kind::Info));
        }
    }
    // pairs that differ beyond the larger spread of the two
    let mut apart = vec![];
    for (i, a) in order.iter().enumerate() {
        for b in &order[i + 1..] {
            let d = b.e.unwrap() - a.e.unwrap();
            if d > a.spread().max(b.spread()) {
                apart.push(format!("{} < {} (by {:.2})", a.closure, b.closure, d * 100.0));
            }
        }
    }
    let _ = writeln!(
        md,
        "\nClosures apart beyond the larger spread of the two: {}.\n",
        if apart.is_empty() { "none".to_string() } else { apart.join("; ") }
    );
}

/// The paper's claims on the closures it compared, as measured here: its figure 6 on this bed,
/// and its conclusions of the 18 mm bed.
pub(crate) fn paper_claims(
    plan: &Plan,
    profiles: &[Profile],
    gate: &[Record],
    order: &[&RankRow],
    md: &mut String,
    checks: &mut Vec<Check>,
) {
    use crate::validate::align::PAPER_SHIFT_S;
    // the paper's conclusions
    let find = |name: &str| order.iter().find(|r| r.closure == name).copied();
    let k_models: Vec<&RankRow> = ["one-equation", "k-epsilon", "nonlinear"].iter().filter_map(|n| find(n)).collect();
    let simple: Vec<&RankRow> = ["constant", "mixing-length"].iter().filter_map(|n| find(n)).collect();
    let better = !k_models.is_empty()
        && !simple.is_empty()
        && k_models.iter().all(|k| simple.iter().all(|s| s.e.unwrap() - k.e.unwrap() > k.spread().max(s.spread())));
    // breaking too early: the aligned toe at 0.343 s ahead of the experiment's
    let t_break = 0.343;
    let bed = Dam::shipped("janosi_d38").bed_m;
    let exp_toe = profiles.iter().find(|p| (p.t - t_break).abs() < 1e-9).and_then(|p| experiment::toe(p, bed));
    let ahead = |name: &str| {
        gate.iter().find(|g| g.closure == name).and_then(|g| {
            g.front_at(crate::validate::align::shifted(t_break, PAPER_SHIFT_S)).zip(exp_toe).map(|(s, e)| s - e)
        })
    };
    let early: Vec<String> = ["constant", "mixing-length"]
        .iter()
        .filter(|n| find(n).is_some())
        .map(|n| format!("{n} {} cm", fmt(ahead(n), 100.0, 1)))
        .collect();
    let k_ahead: Vec<String> = ["one-equation", "k-epsilon", "nonlinear"]
        .iter()
        .filter(|n| find(n).is_some())
        .map(|n| format!("{n} {} cm", fmt(ahead(n), 100.0, 1)))
        .collect();
    let early_holds = ["constant", "mixing-length"].iter().all(|n| ahead(n).is_some_and(|x| x > 0.0))
        && ["constant", "mixing-length"].iter().all(|s| {
            ["one-equation", "k-epsilon", "nonlinear"].iter().all(|k| match (ahead(s), ahead(k)) {
                (Some(a), Some(b)) => a > b,
                _ => false,
            })
        });
    let exp_splash = splash_heights(None, profiles);
    let over: Vec<(String, Option<f64>)> = gate
        .iter()
        .map(|g| {
            let d: Vec<Option<f64>> = splash_heights(Some(g), profiles)
                .iter()
                .zip(&exp_splash)
                .map(|(s, e)| s.zip(*e).map(|(s, e)| s - e))
                .collect();
            (g.closure.clone(), crate::validate::align::mean(&d))
        })
        .collect();
    let over_holds = over.iter().all(|(_, d)| d.is_some_and(|d| d > 0.0));
    let verdict = |b: bool| if b { "holds" } else { "does not hold" };
    let (fig6_e, fig6_splash) = figure6(profiles, gate, md);
    let _ = writeln!(
        md,
        "The paper's conclusions of its sections 3.1-3.2 were made on the 18 mm bed (its figures 2-5; \
         they are tested on their own bed, as relative measures, in the 18 mm section), and are \
         measured here on the 38 mm data, which is a different flow:\n\
         - *Constant viscosity and mixing length break too early at 0.343 s* (their aligned toe at 0.343 s ahead \
         of the experiment's and of every k-model's): {}. Aligned toe minus the experiment's: {}; the k-models: {}.\n\
         - *The k-models predict the breaking better* (every k-model's mean aligned E below constant's and \
         mixing length's by more than the larger spread): {}.\n\
         - *Every closure overestimates the splash-up* (its mean aligned height past x = {BREAKING_X_M} m at {} \
         above the experiment's): {}. Mean difference in cm: {}.\n",
        verdict(early_holds),
        if early.is_empty() { "-".into() } else { early.join(", ") },
        if k_ahead.is_empty() { "-".into() } else { k_ahead.join(", ") },
        verdict(better),
        SPLASH_TIMES.iter().map(|t| format!("{t:.3}")).collect::<Vec<_>>().join(", "),
        verdict(over_holds),
        over.iter().map(|(c, d)| format!("{c} {}", fmt(*d, 100.0, 1))).collect::<Vec<_>>().join(", ")
    );
    for (q, b) in [
        ("paper, figure 6: aligned E at 0.531-0.593 s falls with complexity (1 = holds)", fig6_e.unwrap_or(false)),
        ("paper, figure 6: the splash-up's error falls with complexity (1 = holds)", fig6_splash.unwrap_or(false)),
        ("paper: constant and mixing length break too early at 0.343 s (1 = holds)", early_holds),
        ("paper: the k-models predict the breaking better (1 = holds)", better),
        ("paper: every closure overestimates the splash-up (1 = holds)", over_holds),
    ] {
        checks.push(Check::new(&format!("ranking {}", mm(plan.gate_dr)), q, b as u8 as f64, "", None, Kind::Info));
    }
}

/// Figure 6, the paper's one claim on this 38 mm bed, tested: whether the aligned E at 0.531
/// and 0.593 s and the splash-up's error there fall from constant to one-equation to non-linear
/// (None where a closure is missing), written into `md`.
fn figure6(profiles: &[Profile], gate: &[Record], md: &mut String) -> (Option<bool>, Option<bool>) {
    let exp_splash = splash_heights(None, profiles);
    let verdict = |b: bool| if b { "holds" } else { "does not hold" };
    // constant, one-equation, non-linear at
    // 0.531 and 0.593 s, "increasing the complexity slightly improves the prediction of breaking
    // and splash-up": the aligned E there and the splash-up's error, in that order of the three
    let fig6 = ["constant", "one-equation", "nonlinear"];
    let late: Vec<usize> = profiles.iter().enumerate().filter(|(_, p)| p.t > 0.5).map(|(i, _)| i).collect();
    let e_late = |name: &str| {
        gate.iter().find(|g| g.closure == name).and_then(|g| {
            let e = crate::validate::align::align(g, profiles).paper.e;
            crate::validate::align::mean(&late.iter().map(|&i| e.get(i).copied().flatten()).collect::<Vec<_>>())
        })
    };
    let splash_err = |name: &str| {
        gate.iter().find(|g| g.closure == name).and_then(|g| {
            let d: Vec<Option<f64>> = splash_heights(Some(g), profiles)
                .iter()
                .zip(&exp_splash)
                .zip(SPLASH_TIMES)
                .filter(|(_, t)| *t > 0.5)
                .map(|((s, e), _)| s.zip(*e).map(|(s, e)| (s - e).abs()))
                .collect();
            crate::validate::align::mean(&d)
        })
    };
    let ordered = |f: &dyn Fn(&str) -> Option<f64>| -> Option<bool> {
        let v: Option<Vec<f64>> = fig6.iter().map(|n| f(n)).collect();
        v.map(|v| v[0] > v[1] && v[1] > v[2])
    };
    let fig6_e = ordered(&e_late);
    let fig6_splash = ordered(&splash_err);
    let verdict_opt = |b: Option<bool>| b.map_or("cannot be tested (a closure is missing)", verdict);
    let list = |f: &dyn Fn(&str) -> Option<f64>| {
        fig6.iter().map(|n| format!("{n} {}", fmt(f(n), 100.0, 2))).collect::<Vec<_>>().join(", ")
    };
    let _ = writeln!(
        md,
        "The paper's one claim on this 38 mm bed (its figure 6: constant, one-equation and non-linear at \
         0.531 and 0.593 s, \"increasing the complexity slightly improves the prediction of breaking and \
         splash-up\"), in that order of the three at the paper's alignment:\n\
         - mean aligned E at 0.531 and 0.593 s falling from constant to one-equation to non-linear: {}. \
         In cm: {}.\n\
         - the splash-up's error at 0.531 and 0.593 s falling in that order: {}. In cm: {}.\n",
        verdict_opt(fig6_e),
        list(&e_late),
        verdict_opt(fig6_splash),
        list(&splash_err)
    );
    (fig6_e, fig6_splash)
}

/// The suite's backend in the report's first line: as the older reports print `cpu` and `gpu`
/// (`Cpu`, `Gpu`), and `auto` as settled per run.
pub(crate) struct BackendName(pub(crate) crate::backend::Backend);

impl std::fmt::Display for BackendName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            crate::backend::Backend::Auto => write!(f, "auto, per run (the path of each in the last table)"),
            b => write!(f, "{b:?}"),
        }
    }
}
