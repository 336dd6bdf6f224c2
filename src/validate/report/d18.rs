//! The 18 mm bed: Stoker's bore, and the paper's claims as relative measures between the closures.

use super::*;

/// Times of the d18 profile figures.
pub(crate) const D18_FIGURE_TIMES: [f64; 4] = [0.186, 0.31, 0.434, 0.558];

/// Stoker's depth profile at t, sampled as a polyline over the comparison window.
pub(crate) fn stoker_profile(dam: &Dam, t: f64) -> Profile {
    let [a, b] = experiment::WINDOW_M;
    let mut points = vec![];
    let xb = dam.front(t);
    for i in 0..=260 {
        let x = a + (b - a) * i as f64 / 260.0;
        points.push([x, dam.depth(t, x)]);
        if x < xb && x + (b - a) / 260.0 >= xb {
            // the bore as a vertical step
            let (h2, ..) = dam.bore();
            points.push([xb, h2]);
            points.push([xb, dam.bed_m]);
        }
    }
    Profile { t, points }
}

/// janosi_d18 against Stoker: fronts, front speed, surface distance to Stoker's profile.
pub fn d18_section(r: &Runner, d18: &[Record]) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    let dam = Dam::shipped("janosi_d18");
    let s18 = dam.bore().2;
    let dr = d18.first().map_or(0.0, |g| g.dr_m);
    let _ = writeln!(md, "## Gate opening onto an 18 mm wet bed (janosi_d18, dr = {}) against Stoker\n", mm(dr));
    let _ = writeln!(
        md,
        "No experimental profile exists for 18 mm. Stoker's shallow-water solution (instant dam, \
         bore speed {s18:.3} m/s) is the reference: the front minus Stoker's bore position in cm, \
         the fitted front speed, and the surface distance E_S(t) to Stoker's depth profile (the \
         E(t) measure with Stoker's profile as the polyline; shallow-water theory has no \
         overturning jet, so E_S measures the departure from it, not an error).\n"
    );
    let times: Vec<f64> = D18_TIMES.to_vec();
    let _ = writeln!(
        md,
        "| closure | quantity | {} | speed (m/s) |\n|---|---|{}---|",
        times.iter().map(|t| format!("{t:.3} s")).collect::<Vec<_>>().join(" | "),
        "---|".repeat(times.len())
    );
    for g in d18 {
        let df: Vec<String> = times.iter().map(|&t| fmt(g.front_at(t).map(|f| f - dam.front(t)), 100.0, 1)).collect();
        let es: Vec<Option<f64>> = times
            .iter()
            .map(|&t| {
                g.surface_at(t).and_then(|s| experiment::surface_error(&stoker_profile(&dam, t), &pts64(&s.points)))
            })
            .collect();
        let speed = front_speed(g);
        let _ = writeln!(md, "| {} | front - Stoker (cm) | {} | {} |", g.closure, df.join(" | "), fmt(speed, 1.0, 3));
        let _ =
            writeln!(md, "| | E_S (cm) | {} | |", es.iter().map(|x| fmt(*x, 100.0, 2)).collect::<Vec<_>>().join(" | "));
        let item = format!("d18 {} {}", g.closure, mm(g.dr_m));
        checks.extend(integrity(g, &item));
        checks.push(Check::new(
            &item,
            "front speed - Stoker bore speed",
            speed.map_or(f64::NAN, |s| s - s18),
            "m/s",
            None,
            Kind::Info,
        ));
    }
    let (s, c) = d18_claims(d18);
    md.push_str(&s);
    checks.extend(c);
    let mut figs = vec![];
    for &t in &D18_FIGURE_TIMES {
        let mut plot = Plot::new(
            &format!("d18 free surface at t = {t:.3} s, dr = {}", mm(dr)),
            "x (m)",
            "y (m)",
            [0.3, 1.1],
            [0.0, 0.16],
        );
        let st = stoker_profile(&dam, t);
        for (i, g) in d18.iter().enumerate() {
            if let Some(s) = g.surface_at(t) {
                plot.dots(Some(&g.closure), pts64(&s.points), colour(i), 3);
            }
        }
        plot.line(Some("Stoker (instant dam)"), st.points, BLACK, 2);
        let name = format!("d18_profile_t{t:.3}.png");
        if plot.save(&r.figures_dir.join(&name)).is_ok() {
            figs.push(name);
        }
    }
    let mut fp = Plot::new("d18 front position", "t (s)", "x (m)", [0.0, 0.62], [0.35, 1.15]);
    for (i, g) in d18.iter().enumerate() {
        let f: Vec<[f64; 2]> = g.times.iter().zip(&g.fronts).filter_map(|(t, x)| x.map(|x| [*t, x])).collect();
        fp.line(Some(&g.closure), f, colour(i), 2);
    }
    fp.line(Some("Stoker bore"), (0..=62).map(|i| i as f64 * 0.01).map(|t| [t, dam.front(t)]).collect(), BLACK, 1);
    if fp.save(&r.figures_dir.join("d18_front.png")).is_ok() {
        figs.push("d18_front.png".into());
    }
    let _ = writeln!(md);
    for f in figs {
        let _ = writeln!(md, "![{f}](figures/{f})\n");
    }
    (md, checks)
}

/// The paper's claims of its sections 3.1-3.2, made on the 18 mm bed, as relative measures
/// between the closures (no experimental profile exists for 18 mm): the breaking time (constant
/// and mixing length break before the k-models at 0.343 s), the air under the jet (their void
/// differs from the k-models'), the level upstream of the breaking at 0.468 s (mixing length's
/// the lowest) and at 0.531 s (the non-linear model's above the other k-models').
pub(crate) fn d18_claims(d18: &[Record]) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    let ok: Vec<&Record> = d18.iter().filter(|g| g.ok()).collect();
    let _ = writeln!(
        md,
        "\n### The paper's claims on their own bed\n\nThe paper's sections 3.1-3.2 and figures 2-5 are this \
         18 mm bed (only its figure 6 is the 38 mm one). Without data its claims are tested as \
         relative measures between the closures, at equal times: the breaking time (the first \
         output, every 0.02 s, from which at least {:.0} mm^2 of air is enclosed past x = {:.2} m at \
         nine outputs in ten for {:.0} ms), \
         the air under water past there (the mean over {:?} s) and the level of the water over \
         x = {:.2}-{:.2} m (docs/validation.md). There is no round-off run at this spacing: a \
         difference under the 38 mm bed's round-off spreads is not resolved.\n",
        BREAKING_AREA_M2 * 1e6,
        crate::analysis::CAVITY_FROM_M,
        BREAKING_HOLD_S * 1e3,
        CAVITY_TIMES,
        crate::analysis::UPSTREAM_BAND_M[0],
        crate::analysis::UPSTREAM_BAND_M[1]
    );
    let _ = writeln!(
        md,
        "| closure | breaking time (s) | air under water (cm^2) | level near 0.468 s (cm) | level near 0.531 s (cm) |\n|---|---|---|---|---|"
    );
    let m: Vec<(&Record, Measures)> = ok.iter().map(|g| (*g, Measures::of(g))).collect();
    for (g, x) in &m {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            g.closure,
            fmt(x.breaking_s, 1.0, 3),
            fmt(x.air_m2, 1e4, 2),
            fmt(level_at(g, 0.468), 100.0, 2),
            fmt(level_at(g, 0.531), 100.0, 2)
        );
        let item = format!("d18 {} {}", g.closure, mm(g.dr_m));
        checks.push(Check::new(&item, "breaking time", x.breaking_s.unwrap_or(f64::NAN), "s", None, Kind::Info));
    }
    let of = |name: &str| m.iter().find(|(g, _)| g.closure == name);
    let k_models = ["one-equation", "k-epsilon", "nonlinear"];
    let breaking = |name: &str| of(name).and_then(|x| x.1.breaking_s);
    let k_first = k_models.iter().filter_map(|k| breaking(k)).reduce(f64::min);
    let verdict = |v: Option<bool>| match v {
        Some(true) => "holds",
        Some(false) => "does not hold",
        None => "cannot be tested (a closure or its measure is missing)",
    };
    let early = ["constant", "mixing-length"]
        .iter()
        .map(|c| breaking(c).zip(k_first).map(|(b, k)| b < k))
        .collect::<Option<Vec<bool>>>();
    let level468 = |name: &str| of(name).and_then(|x| level_at(x.0, 0.468));
    let ml_lowest = level468("mixing-length").map(|ml| {
        m.iter().filter(|(g, _)| g.closure != "mixing-length").all(|(g, _)| level_at(g, 0.468).is_none_or(|l| ml < l))
    });
    let level531 = |name: &str| of(name).and_then(|x| level_at(x.0, 0.531));
    let nl_higher = level531("nonlinear").and_then(|nl| {
        let others: Vec<f64> = ["one-equation", "k-epsilon"].iter().filter_map(|k| level531(k)).collect();
        (!others.is_empty()).then(|| others.iter().all(|&o| nl > o))
    });
    let _ = writeln!(
        md,
        "\n- Constant viscosity and mixing length break before the k-models (their breaking time before \
         every k-model's): {}.\n- Mixing length's level upstream of the breaking at 0.468 s is the \
         lowest: {}.\n- The non-linear model's level upstream of the splash-up at 0.531 s is above \
         the other k-models': {}.\n",
        verdict(early.map(|v| v.iter().all(|&b| b))),
        verdict(ml_lowest),
        verdict(nl_higher)
    );
    (md, checks)
}
