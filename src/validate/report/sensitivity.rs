//! The sensitivity suite: what each numerical choice does to the front.

use super::*;

/// One run of the sensitivity study, measured.
pub struct SensitivityRow {
    pub closure: crate::case::ClosureKind,
    pub choice: &'static str,
    pub dr: f64,
    pub rec: Record,
    pub align: crate::validate::align::Alignment,
    /// The toe speed (m/s) fitted over the fine sampling (0.02 s) of the window.
    pub speed: Option<f64>,
}

impl SensitivityRow {
    pub fn new(
        closure: crate::case::ClosureKind,
        choice: &'static str,
        dr: f64,
        rec: Record,
        profiles: &[Profile],
    ) -> SensitivityRow {
        let align = crate::validate::align::align(&rec, profiles);
        let speed = front_speed(&rec);
        SensitivityRow { closure, choice, dr, rec, align, speed }
    }

    /// The toe at the paper's alignment at the experimental times after 0.281 s (the late toe).
    fn late_toes(&self) -> Vec<Option<f64>> {
        let exp = crate::validate::experiment::janosi_d38();
        exp.iter().zip(&self.align.paper.toe).filter(|(p, _)| p.t > 0.281 + 1e-9).map(|(_, t)| *t).collect()
    }

    /// Whether this run's aligned E or late toe differs from `base`'s by more than the round-off.
    pub fn moved_beyond_roundoff(&self, base: &SensitivityRow) -> bool {
        let de = match (self.align.paper.mean_e(), base.align.paper.mean_e()) {
            (Some(a), Some(b)) => (a - b).abs() > crate::validate::ROUNDOFF_E_M,
            _ => true,
        };
        let dt = self.late_toes().iter().zip(base.late_toes()).any(|(a, b)| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() > crate::validate::ROUNDOFF_TOE_M,
            _ => true,
        });
        de || dt || !self.rec.ok()
    }
}

/// The experimental times at which the gate's sheet is counted (s): before the jet lands.
pub const SHEET_TIMES: [f64; 4] = [0.156, 0.219, 0.281, 0.343];

/// The gate's sheet (analysis::gate_sheet) of a run at each of SHEET_TIMES, at equal times
/// (None where the run kept no surface then).
pub fn sheet_counts(rec: &Record) -> Vec<Option<usize>> {
    SHEET_TIMES
        .iter()
        .map(|&t| rec.surfaces.iter().find(|s| (s.t - t).abs() < 1e-6).map(|s| crate::analysis::gate_sheet(&s.points)))
        .collect()
}

/// The sensitivity table: every run's toe speed, aligned E and best shift against its baseline.
pub fn sensitivity_section(plan: &Plan, rows: &[SensitivityRow]) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    // the spacings of the rows: the gate's, then a second stage's
    let mut drs = vec![plan.gate_dr];
    for x in rows {
        if !drs.iter().any(|d| (d - x.dr).abs() < 1e-12) {
            drs.push(x.dr);
        }
    }
    let drs: Vec<String> = drs.into_iter().map(mm).collect();
    let _ = writeln!(
        md,
        "## What the numerics do to the front (janosi_d38 at dr = {}, one choice changed at a time)\n",
        drs.join(" and ")
    );
    let _ = writeln!(
        md,
        "Each run changes one choice of the shipped gate case (quartic kernel, h = 1.3 dr, c0 = 24 m/s, \
         Fourtakas density diffusion with delta = 0.1, the predictor-corrector, the gate lifted at \
         1.5 m/s, the smooth wall function). Toe speed: the fit over 0.28-0.6 s of the toe sampled \
         every 0.02 s (the experiment's toe: 1.204 m/s). Mean E over the eight experimental times, in \
         cm: at equal times, at the paper's alignment (the simulation {} ms earlier) and at the run's \
         best single shift. Late toe: the toe minus the experiment's at the paper's alignment, the \
         largest over the times after 0.281 s. A change is marked **moved** where it moves the \
         aligned E by more than {:.2} cm or the late toe by more than {:.0} cm against the baseline of \
         the same closure and spacing: the spreads that reordering the sums alone gives \
         (docs/validation.md, round-off); smaller changes are not resolved by one run each.\n",
        (crate::validate::align::PAPER_SHIFT_S * 1e3).round(),
        crate::validate::ROUNDOFF_E_M * 100.0,
        crate::validate::ROUNDOFF_TOE_M * 100.0
    );
    let _ = writeln!(
        md,
        "| closure | dr | choice | toe speed (m/s) | mean E, equal times | mean E, aligned | best shift (ms) | mean E, best shift | late toe - experiment (cm) | | sheet, 0.156-0.343 s | wall time (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let exp = crate::validate::experiment::janosi_d38();
    let bed = Dam::shipped("janosi_d38").bed_m;
    let exp_toes: Vec<Option<f64>> = exp.iter().map(|p| experiment::toe(p, bed)).collect();
    for x in rows {
        let base = rows.iter().find(|b| b.closure == x.closure && b.dr == x.dr && b.choice == "baseline");
        let late = exp
            .iter()
            .zip(&exp_toes)
            .zip(&x.align.paper.toe)
            .filter(|((p, _), _)| p.t > 0.281 + 1e-9)
            .filter_map(|((_, e), s)| match (e, s) {
                (Some(e), Some(s)) => Some(s - e),
                _ => None,
            })
            .max_by(|a, b| a.abs().total_cmp(&b.abs()));
        let moved = match base {
            Some(b) if x.choice != "baseline" && x.moved_beyond_roundoff(b) => "**moved**",
            _ => "",
        };
        let status = if x.rec.ok() { String::new() } else { format!(" ({})", cell(&x.rec.status)) };
        let sheet = sheet_counts(&x.rec);
        let sheet_cell =
            sheet.iter().map(|c| c.map_or("-".to_string(), |c| c.to_string())).collect::<Vec<_>>().join(", ");
        let _ = writeln!(
            md,
            "| {} | {} | {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0} |",
            x.closure.name(),
            mm(x.dr),
            x.choice,
            status,
            fmt(x.speed, 1.0, 3),
            fmt(x.align.equal.mean_e(), 100.0, 2),
            fmt(x.align.paper.mean_e(), 100.0, 2),
            fmt(x.align.best.shift, 1000.0, 0),
            fmt(x.align.best.mean_e(), 100.0, 2),
            fmt(late, 100.0, 1),
            moved,
            sheet_cell,
            x.rec.wall_time_s
        );
        let item = format!("sensitivity {} {} {}", x.closure.name(), mm(x.dr), x.choice);
        checks.push(Check::new(
            &item,
            "run completed (0 = yes)",
            if x.rec.ok() { 0.0 } else { 1.0 },
            "",
            Some(0.0),
            Kind::Tolerance,
        ));
        for (q, v, unit, scale) in [
            ("toe speed", x.speed, "m/s", 1.0),
            ("mean E, equal times", x.align.equal.mean_e(), "cm", 100.0),
            ("mean E, aligned (-43 ms)", x.align.paper.mean_e(), "cm", 100.0),
            ("best shift", x.align.best.shift, "ms", 1000.0),
            ("mean E, best shift", x.align.best.mean_e(), "cm", 100.0),
            ("late toe - experiment, aligned", late, "cm", 100.0),
        ] {
            checks.push(Check::new(&item, q, v.map_or(f64::NAN, |v| v * scale), unit, None, Kind::Info));
        }
        for (t, c) in SHEET_TIMES.iter().zip(&sheet) {
            let q = format!("sheet at {t} s");
            checks.push(Check::new(&item, &q, c.map_or(f64::NAN, |c| c as f64), "particles", None, Kind::Info));
        }
    }
    (md, checks)
}
