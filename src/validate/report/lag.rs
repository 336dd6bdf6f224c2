//! The lifted gate against instant removal: the front's lag.

use super::*;

/// Time lag between the lifted gate and the instant removal, from the fronts.
pub fn lag_section(
    r: &Runner,
    profiles: &[Profile],
    lifted: Option<&Record>,
    instant: &Record,
) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = integrity(instant, &format!("d38 instant {} {}", instant.closure, mm(instant.dr_m)));
    let _ = writeln!(
        md,
        "## Gate removed at once (janosi_d38 without the gate, {}, dr = {})\n",
        instant.closure,
        mm(instant.dr_m)
    );
    let e_inst = errors(instant, profiles);
    let lag = lifted.and_then(|l| front_lag(l, instant, LAG_WINDOW));
    let lag_early = lifted.and_then(|l| front_lag(l, instant, LAG_EARLY));
    if let Some(l) = lifted {
        let e_l = errors(l, profiles);
        let _ = writeln!(
            md,
            "| E(t) (cm) | {} |",
            profiles.iter().map(|p| format!("{:.3} s", p.t)).collect::<Vec<_>>().join(" | ")
        );
        let _ = writeln!(md, "|---|{}", "---|".repeat(profiles.len()));
        let _ = writeln!(
            md,
            "| gate lifted at 1.5 m/s | {} |",
            e_l.iter().map(|x| fmt(*x, 100.0, 2)).collect::<Vec<_>>().join(" | ")
        );
        let _ = writeln!(
            md,
            "| gate removed at once | {} |\n",
            e_inst.iter().map(|x| fmt(*x, 100.0, 2)).collect::<Vec<_>>().join(" | ")
        );
        let _ = writeln!(
            md,
            "Lag of the lifted-gate run behind the instant removal (its time at a front position \
             less the time the instant run's front reached the same x), mean over the outputs of \
             {}-{} s: **{} ms**; over {}-{} s: {} ms. The paper reports its instant-removal \
             snapshots about 43 ms ahead of the experiment.\n",
            LAG_WINDOW[0],
            LAG_WINDOW[1],
            fmt(lag, 1e3, 0),
            LAG_EARLY[0],
            LAG_EARLY[1],
            fmt(lag_early, 1e3, 0)
        );
        checks.push(Check::new(
            &format!("d38 gate lag {}", mm(instant.dr_m)),
            &format!("lifted-gate lag behind instant removal, {}-{} s", LAG_WINDOW[0], LAG_WINDOW[1]),
            lag.map_or(f64::NAN, |x| x * 1e3),
            "ms",
            None,
            Kind::Info,
        ));
        let mut plot = Plot::new(
            "d38 front: lifted gate, instant removal, experiment",
            "t (s)",
            "x (m)",
            [0.0, 0.62],
            [0.35, 1.15],
        );
        for (i, (rec, name)) in [(l, "gate lifted"), (instant, "gate removed at once")].iter().enumerate() {
            let f: Vec<[f64; 2]> = rec.times.iter().zip(&rec.fronts).filter_map(|(t, x)| x.map(|x| [*t, x])).collect();
            plot.line(Some(name), f, colour(i), 2);
        }
        let bed = Dam::shipped("janosi_d38").bed_m;
        let toes: Vec<[f64; 2]> = profiles.iter().filter_map(|p| experiment::toe(p, bed).map(|x| [p.t, x])).collect();
        plot.dots(Some("experiment's toe"), toes, BLACK, 7);
        if plot.save(&r.figures_dir.join("d38_lag.png")).is_ok() {
            let _ = writeln!(md, "![d38_lag.png](figures/d38_lag.png)\n");
        }
    } else {
        let _ = writeln!(md, "(no lifted-gate run at the same spacing to compare with)\n");
    }
    (md, checks)
}

pub(crate) const LAG_WINDOW: [f64; 2] = [0.1, 0.6];

pub(crate) const LAG_EARLY: [f64; 2] = [0.1, 0.3];

/// Mean over the outputs t in `window` of t - tau(x(t)), tau the time the other run's front
/// reached x.
pub fn front_lag(lifted: &Record, instant: &Record, window: [f64; 2]) -> Option<f64> {
    let inst: Vec<(f64, f64)> =
        instant.times.iter().zip(&instant.fronts).filter_map(|(t, x)| x.map(|x| (*t, x))).collect();
    let mut lags = vec![];
    for (t, x) in lifted.times.iter().zip(&lifted.fronts) {
        let (Some(x), true) = (x, *t >= window[0] - 1e-9 && *t <= window[1] + 1e-9) else { continue };
        // first crossing of x by the instant run's front
        if let Some(w) = inst.windows(2).find(|w| w[0].1 <= *x && w[1].1 >= *x && w[1].1 > w[0].1) {
            let tau = w[0].0 + (w[1].0 - w[0].0) * (x - w[0].1) / (w[1].1 - w[0].1);
            lags.push(t - tau);
        }
    }
    (!lags.is_empty()).then(|| lags.iter().sum::<f64>() / lags.len() as f64)
}
