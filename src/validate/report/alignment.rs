//! The alignment: E at the paper's alignment and at each closure's Delta*, and the splash-up.

use super::*;

/// The times of the splash-up comparison (s): after the jet has plunged.
pub const SPLASH_TIMES: [f64; 3] = [0.468, 0.531, 0.593];

/// The breaking point (m): the splash-up is the highest surface point past it (about where the
/// experiment's jet lands, its toe at 0.343 s).
pub const BREAKING_X_M: f64 = 0.68;

/// The splash-up's height (m) at each of SPLASH_TIMES: the experiment's highest point past the
/// breaking point, and a run's highest outer-outline surface particle past it at the paper's
/// alignment (drops in the air and the walls of enclosed air left out).
pub fn splash_heights(rec: Option<&Record>, profiles: &[Profile]) -> Vec<Option<f64>> {
    SPLASH_TIMES
        .iter()
        .map(|&t| match rec {
            None => profiles
                .iter()
                .find(|p| (p.t - t).abs() < 1e-9)
                .and_then(|p| p.points.iter().filter(|q| q[0] >= BREAKING_X_M).map(|q| q[1]).reduce(f64::max)),
            Some(r) => {
                r.surface_at(crate::validate::align::shifted(t, crate::validate::align::PAPER_SHIFT_S)).and_then(|s| {
                    let outer: Vec<[f32; 2]> =
                        s.points.iter().zip(&s.outer).filter(|(_, o)| **o).map(|(q, _)| *q).collect();
                    crate::analysis::highest_past(&outer, BREAKING_X_M)
                })
            }
        })
        .collect()
}

/// Timing told apart from shape: each closure's E and toe at equal times, at the paper's
/// alignment and at its best single shift; E with d2 over the outer outline; the splash-up;
/// the profiles overlaid at the paper's alignment.
pub fn alignment_section(r: &Runner, plan: &Plan, profiles: &[Profile], gate: &[Record]) -> (String, Vec<Check>) {
    use crate::validate::align::align;
    let lim = plan.gate_limits;
    // the quick suite's coarse runs report these figures without holding them
    let kind = if lim.kind == Kind::Tolerance { Kind::Info } else { Kind::Target };
    let mut md = String::new();
    let mut checks = vec![];
    let aligned: Vec<crate::validate::align::Alignment> = gate.iter().map(|g| align(g, profiles)).collect();
    let x = Aligned { plan, profiles, gate, aligned: &aligned, lim, kind };
    alignment_tables(&x, &mut md);
    alignment_toes(&x, &mut md, &mut checks);
    alignment_splash(&x, &mut md, &mut checks);
    alignment_figures(r, &x, &mut md);
    (md, checks)
}

/// What the parts of the alignment section read: the runs, their alignments and the limits.
#[derive(Clone, Copy)]
pub(crate) struct Aligned<'a> {
    pub(crate) plan: &'a Plan,
    pub(crate) profiles: &'a [Profile],
    pub(crate) gate: &'a [Record],
    pub(crate) aligned: &'a [crate::validate::align::Alignment],
    pub(crate) lim: crate::validate::GateLimits,
    /// Target, or Info where the suite's coarse runs report the figures without holding them.
    pub(crate) kind: Kind,
}

impl Aligned<'_> {
    /// The largest E up to the early time.
    pub(crate) fn early(&self, e: &[Option<f64>]) -> Option<f64> {
        let v: Vec<Option<f64>> =
            self.profiles.iter().zip(e).filter(|(p, _)| p.t <= self.lim.early_t_s + 1e-9).map(|(_, x)| *x).collect();
        max_of(v.into_iter())
    }

    /// The head and rule of a table with a column per experimental time.
    pub(crate) fn header(&self) -> (String, String) {
        let mut head = "| closure |".to_string();
        let mut rule = "|---|".to_string();
        for p in self.profiles {
            let _ = write!(head, " {:.3} s |", p.t);
            rule.push_str("---|");
        }
        (head, rule)
    }
}

/// The mean E on each basis, and E(t) at the paper's alignment and at each closure's Delta*.
pub(crate) fn alignment_tables(x: &Aligned, md: &mut String) {
    use crate::validate::align::PAPER_SHIFT_S;
    let Aligned { gate, aligned, lim, .. } = *x;
    let paper_ms = (PAPER_SHIFT_S * 1e3).round();
    let _ = writeln!(
        md,
        "### Timing and shape\n\nE at equal times mixes the bore's timing with its shape. Each run keeps its \
         surface every 4 ms over the 100 ms before each experimental time, so that it is also compared \
         at the paper's alignment (the simulation {paper_ms} ms earlier than the experiment: the paper \
         shows its t = 0.176 s against the experiment's 0.219 s) and at its best single shift Delta*, \
         the shift that minimises its mean E over the eight times. \"Outer\" takes d2 over the surface \
         particles of the outer outline only (the bulk's surface next to the air connected to the sky: \
         no drops in the air, no walls of air enclosed in the bulk). Mean E in cm:\n"
    );
    let _ = writeln!(
        md,
        "| closure | equal times | aligned (-{paper_ms} ms) | Delta* (ms) | at Delta* | outer, equal | outer, aligned | outer, at Delta* |\n|---|---|---|---|---|---|---|---|"
    );
    for (g, a) in gate.iter().zip(aligned) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            g.closure,
            fmt(a.equal.mean_e(), 100.0, 2),
            fmt(a.paper.mean_e(), 100.0, 2),
            fmt(a.best.shift, 1000.0, 0),
            fmt(a.best.mean_e(), 100.0, 2),
            fmt(a.equal.mean_e_outer(), 100.0, 2),
            fmt(a.paper.mean_e_outer(), 100.0, 2),
            fmt(a.best.mean_e_outer(), 100.0, 2)
        );
    }
    let (head, rule) = x.header();
    let _ = writeln!(md, "\nE(t) in cm at the paper's alignment, and at each closure's Delta*:\n\n{head} max t <= {} s | max |\n{rule}---|---|", lim.early_t_s);
    for (g, a) in gate.iter().zip(aligned) {
        for (label, b) in [("aligned", &a.paper), ("Delta*", &a.best)] {
            let cells: Vec<String> = b.e.iter().map(|x| fmt(*x, 100.0, 2)).collect();
            let _ = writeln!(
                md,
                "| {} {label} | {} | {} | {} |",
                g.closure,
                cells.join(" | "),
                fmt(x.early(&b.e), 100.0, 2),
                fmt(max_of(b.e.iter().copied()), 100.0, 2)
            );
        }
    }
}

/// The toe on the three bases, with the best closure by its aligned E held to the data's error.
pub(crate) fn alignment_toes(x: &Aligned, md: &mut String, checks: &mut Vec<Check>) {
    let Aligned { profiles, gate, aligned, lim, .. } = *x;
    let kind = x.kind;
    let (head, rule) = x.header();
    // the toe on the three bases
    let bed = Dam::shipped("janosi_d38").bed_m;
    let toes: Vec<Option<f64>> = profiles.iter().map(|p| experiment::toe(p, bed)).collect();
    let speed_on = |toe: &[Option<f64>]| {
        let pts: Vec<(f64, f64)> = profiles
            .iter()
            .zip(toe)
            .filter(|(p, _)| p.t >= SPEED_WINDOW[0])
            .filter_map(|(p, x)| x.map(|x| (p.t, x)))
            .collect();
        experiment::slope(&pts)
    };
    let exp_speed = speed_on(&toes);
    let _ = writeln!(
        md,
        "\nThe toe minus the experiment's, in cm, at the paper's alignment; the toe speed (m/s) fitted to \
         the toe at the experimental times from {} s on, on each basis (the experiment's: {}):\n\n{head} max abs | speed, equal | aligned | at Delta* |\n{rule}---|---|---|---|",
        SPEED_WINDOW[0],
        fmt(exp_speed, 1.0, 3)
    );
    for (g, a) in gate.iter().zip(aligned) {
        let d: Vec<Option<f64>> = a
            .paper
            .toe
            .iter()
            .zip(&toes)
            .map(|(s, e)| match (s, e) {
                (Some(s), Some(e)) => Some(s - e),
                _ => None,
            })
            .collect();
        let worst = max_of(d.iter().map(|x| x.map(f64::abs)));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            g.closure,
            d.iter().map(|x| fmt(*x, 100.0, 1)).collect::<Vec<_>>().join(" | "),
            fmt(worst, 100.0, 1),
            fmt(speed_on(&a.equal.toe), 1.0, 3),
            fmt(speed_on(&a.paper.toe), 1.0, 3),
            fmt(speed_on(&a.best.toe), 1.0, 3)
        );
        let item = format!("d38 {} {}", g.closure, mm(g.dr_m));
        checks.push(Check::new(
            &item,
            "max |toe - experiment's|, aligned",
            worst.map_or(f64::NAN, |x| x * 100.0),
            "cm",
            Some(3.0),
            kind,
        ));
        checks.push(Check::new(
            &item,
            &format!("max aligned E(t), t <= {} s", lim.early_t_s),
            x.early(&a.paper.e).map_or(f64::NAN, |x| x * 100.0),
            "cm",
            Some(1.0),
            kind,
        ));
        for (q, v, unit, scale) in [
            ("mean E, equal times", a.equal.mean_e(), "cm", 100.0),
            ("mean E, aligned (-43 ms)", a.paper.mean_e(), "cm", 100.0),
            ("best shift Delta*", a.best.shift, "ms", 1000.0),
            ("mean E at Delta*", a.best.mean_e(), "cm", 100.0),
            ("mean E outer outline, equal times", a.equal.mean_e_outer(), "cm", 100.0),
            ("mean E outer outline, aligned", a.paper.mean_e_outer(), "cm", 100.0),
            ("mean E outer outline, at Delta*", a.best.mean_e_outer(), "cm", 100.0),
            ("toe speed, equal times", speed_on(&a.equal.toe), "m/s", 1.0),
            ("toe speed, aligned", speed_on(&a.paper.toe), "m/s", 1.0),
            ("toe speed, at Delta*", speed_on(&a.best.toe), "m/s", 1.0),
        ] {
            checks.push(Check::new(&item, q, v.map_or(f64::NAN, |v| v * scale), unit, None, Kind::Info));
        }
    }
    // the best closure by its aligned E, held at every time to the data's own error
    if let Some((i, a)) = aligned
        .iter()
        .enumerate()
        .filter(|(_, a)| a.paper.mean_e().is_some())
        .min_by(|x, y| x.1.paper.mean_e().unwrap_or(f64::MAX).total_cmp(&y.1.paper.mean_e().unwrap_or(f64::MAX)))
    {
        checks.push(Check::new(
            &format!("d38 best closure by aligned E ({}) {}", gate[i].closure, mm(gate[i].dr_m)),
            "max aligned E(t), every time",
            max_of(a.paper.e.iter().copied()).map_or(f64::NAN, |x| x * 100.0),
            "cm",
            Some(0.5),
            kind,
        ));
    }
}

/// The splash-up against the experiment's, at the paper's alignment.
pub(crate) fn alignment_splash(x: &Aligned, md: &mut String, checks: &mut Vec<Check>) {
    let Aligned { profiles, gate, kind, .. } = *x;
    // the splash-up
    let exp_splash = splash_heights(None, profiles);
    let _ = writeln!(
        md,
        "\nThe splash-up: the highest point of the surface past x = {BREAKING_X_M} m (about where the \
         experiment's jet lands), in cm above the bed, the runs at the paper's alignment (outer outline \
         only: drops in the air left out):\n\n| | {} | max abs difference |\n|---|---|---|---|---|",
        SPLASH_TIMES.iter().map(|t| format!("{t:.3} s")).collect::<Vec<_>>().join(" | ")
    );
    let _ = writeln!(
        md,
        "| experiment | {} | |",
        exp_splash.iter().map(|x| fmt(*x, 100.0, 1)).collect::<Vec<_>>().join(" | ")
    );
    for g in gate {
        let h = splash_heights(Some(g), profiles);
        let d: Vec<Option<f64>> = h.iter().zip(&exp_splash).map(|(s, e)| s.zip(*e).map(|(s, e)| s - e)).collect();
        let worst = max_of(d.iter().map(|x| x.map(f64::abs)));
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            g.closure,
            h.iter()
                .zip(&d)
                .map(|(x, dd)| format!("{} ({})", fmt(*x, 100.0, 1), fmt(*dd, 100.0, 1)))
                .collect::<Vec<_>>()
                .join(" | "),
            fmt(worst, 100.0, 1)
        );
        let item = format!("d38 {} {}", g.closure, mm(g.dr_m));
        checks.push(Check::new(
            &item,
            "max |splash-up height - experiment's|, aligned",
            worst.map_or(f64::NAN, |x| x * 100.0),
            "cm",
            Some(1.0),
            kind,
        ));
        if let Some(m) = crate::validate::align::mean(&d) {
            checks.push(Check::new(
                &item,
                "mean splash-up height - experiment's, aligned",
                m * 100.0,
                "cm",
                None,
                Kind::Info,
            ));
        }
    }
}

/// The figures: the profiles at the paper's alignment, E against the shift.
pub(crate) fn alignment_figures(r: &Runner, x: &Aligned, md: &mut String) {
    use crate::validate::align::PAPER_SHIFT_S;
    let Aligned { plan, profiles, gate, aligned, .. } = *x;
    let dir = &r.figures_dir;
    let _ = writeln!(md);
    for (k, p) in profiles.iter().enumerate() {
        let ts = crate::validate::align::shifted(p.t, PAPER_SHIFT_S);
        let mut plot = Plot::new(
            &format!(
                "d38 free surface, experiment at t = {:.3} s, runs at t = {ts:.3} s (aligned), dr = {}",
                p.t,
                mm(plan.gate_dr)
            ),
            "x (m)",
            "y (m)",
            [0.3, 1.1],
            [0.0, 0.16],
        );
        for (i, g) in gate.iter().enumerate() {
            if let Some(s) = g.surface_at(ts) {
                plot.dots(Some(&g.closure), pts64(&s.points), colour(i), 3);
            }
        }
        plot.line(Some("experiment"), p.points.clone(), BLACK, 2);
        let name = format!("d38_aligned_{}.png", k + 1);
        if plot.save(&dir.join(&name)).is_ok() {
            let _ = writeln!(md, "![{name}](figures/{name})\n");
        }
    }
    let mut sp = Plot::new(
        "d38 mean E against the shift (the simulation earlier)",
        "shift (ms)",
        "mean E (cm)",
        [0.0, 100.0],
        [0.0, 4.0],
    );
    for (i, (g, a)) in gate.iter().zip(aligned).enumerate() {
        let pts: Vec<[f64; 2]> =
            a.curve.iter().filter_map(|(s, e)| e.map(|e| [s * 1e3, (e * 100.0).min(4.0)])).collect();
        sp.line(Some(&g.closure), pts, colour(i), 2);
    }
    if sp.save(&dir.join("d38_shift.png")).is_ok() {
        let _ = writeln!(md, "![d38_shift.png](figures/d38_shift.png)\n");
    }
}
