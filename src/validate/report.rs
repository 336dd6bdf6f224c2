//! The sections of the validation report: tables, checks and figures per group of cases.

use super::experiment::{self, Profile};
use super::plot::{Plot, BLACK, PALETTE};
use super::{analytic, mm, shipped, Check, Dam, Kind, Made, Plan, Record, Role, Runner, Visit};
use crate::case::Overrides;
use crate::engine::HostState;
use crate::error::RunError;
use crate::geometry::FLUID;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Output times of the d18 comparison (the paper's interval, 0.062 s).
pub const D18_TIMES: [f64; 9] = [0.062, 0.124, 0.186, 0.248, 0.31, 0.372, 0.434, 0.496, 0.558];
/// Times of the d18 profile figures.
const D18_FIGURE_TIMES: [f64; 4] = [0.186, 0.31, 0.434, 0.558];
/// Window of the front-speed fit (s), as docs/physics.md quotes the experiment's toe speed.
const SPEED_WINDOW: [f64; 2] = [0.28, 0.6];

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |err| RunError::Io { path: path.to_path_buf(), err }
}

/// Text for a markdown table cell (| escaped).
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn pts64(s: &[[f32; 2]]) -> Vec<[f64; 2]> {
    s.iter().map(|p| [p[0] as f64, p[1] as f64]).collect()
}

fn fmt(v: Option<f64>, scale: f64, decimals: usize) -> String {
    v.map_or("-".into(), |x| format!("{:.*}", decimals, x * scale))
}

/// E(t) (m) of a record at each profile time.
pub fn errors(rec: &Record, profiles: &[Profile]) -> Vec<Option<f64>> {
    profiles.iter().map(|p| rec.surface_at(p.t).and_then(|s| experiment::surface_error(p, &pts64(&s.points)))).collect()
}

/// Front speed (m/s): least-squares slope of the front (the bore's toe) over the fit window.
pub fn front_speed(rec: &Record) -> Option<f64> {
    speed_of(&rec.times, &rec.fronts)
}

/// The same slope of the front that counts splashes landed ahead of the bore (None for a
/// record that did not keep it).
pub fn front_speed_any(rec: &Record) -> Option<f64> {
    speed_of(&rec.times, &rec.fronts_any)
}

fn speed_of(times: &[f64], fronts: &[Option<f64>]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = times
        .iter()
        .zip(fronts)
        .filter(|(t, _)| **t >= SPEED_WINDOW[0] - 1e-9 && **t <= SPEED_WINDOW[1] + 1e-9)
        .filter_map(|(t, f)| f.map(|x| (*t, x)))
        .collect();
    experiment::slope(&pts)
}

fn max_of(v: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let mut m: Option<f64> = Some(f64::NEG_INFINITY);
    for x in v {
        m = match (m, x) {
            (Some(a), Some(b)) => Some(a.max(b)),
            _ => None,
        };
    }
    m.filter(|x| x.is_finite())
}

/// Checks every run shares: it completed; k and eps stayed finite and positive (k-models).
pub(crate) fn integrity(rec: &Record, item: &str) -> Vec<Check> {
    let mut v = vec![Check::new(
        item,
        "run completed (0 = yes)",
        if rec.ok() { 0.0 } else { 1.0 },
        "",
        Some(0.0),
        Kind::Tolerance,
    )];
    // reported, not held: a droplet thrown over the top of the domain box leaves it legitimately
    if let Some(n) = rec.escaped {
        v.push(Check::new(item, "particles that left the domain box", n as f64, "", None, Kind::Info));
    }
    // a transported k and eps stay at or above their floors; a model's algebraic k (sps:
    // C_I dr^2 S^2) is 0 where the fluid is at rest, and must not be negative
    let algebraic = crate::case::ClosureKind::ALL
        .iter()
        .find(|c| c.name() == rec.closure)
        .is_some_and(|c| crate::closure::registry(*c).k_algebraic);
    for (name, m) in [("min k", rec.k_min), ("min eps", rec.eps_min)] {
        if let Some(m) = m {
            let floor = if algebraic && name == "min k" { 0.0 } else { 1e-10 };
            let mut c = Check::new(item, &format!("{name} over the run"), m, "", Some(floor), Kind::Tolerance);
            c.at_least = true;
            v.push(c);
        }
    }
    v
}

fn colour(i: usize) -> [u8; 3] {
    PALETTE[i % PALETTE.len()]
}

/// What the gate section measures of each closure's run: E(t) at the profile times, the front
/// against the experiment's toe, the front speeds.
struct GateMetrics {
    /// E(t) (m) of each run at each profile time.
    e: Vec<Vec<Option<f64>>>,
    /// Max E over the early times, and over every time.
    early: Vec<Option<f64>>,
    all: Vec<Option<f64>>,
    /// The experiment's toe at each profile time, the (t, x) of those found, its fitted speed.
    toes: Vec<Option<f64>>,
    toe_pts: Vec<(f64, f64)>,
    toe_speed: Option<f64>,
    /// Front - toe (m) of each run at each profile time, its max |.|, and the front speeds
    /// (the bore's toe; with splashes).
    front_minus_toe: Vec<Vec<Option<f64>>>,
    worst_front: Vec<Option<f64>>,
    speed: Vec<Option<f64>>,
    speed_any: Vec<Option<f64>>,
}

fn gate_metrics(dam: &Dam, lim: &super::GateLimits, profiles: &[Profile], gate: &[Record]) -> GateMetrics {
    let e: Vec<Vec<Option<f64>>> = gate.iter().map(|g| errors(g, profiles)).collect();
    let early = e
        .iter()
        .map(|e| max_of(profiles.iter().zip(e).filter(|(p, _)| p.t <= lim.early_t_s + 1e-9).map(|(_, x)| *x)))
        .collect();
    let all = e.iter().map(|e| max_of(e.iter().copied())).collect();
    let toes: Vec<Option<f64>> = profiles.iter().map(|p| experiment::toe(p, dam.bed_m)).collect();
    let toe_pts: Vec<(f64, f64)> = profiles.iter().zip(&toes).filter_map(|(p, x)| x.map(|x| (p.t, x))).collect();
    let fit: Vec<(f64, f64)> = toe_pts.iter().copied().filter(|p| p.0 >= SPEED_WINDOW[0]).collect();
    let toe_speed = experiment::slope(&fit);
    let front_minus_toe: Vec<Vec<Option<f64>>> = gate
        .iter()
        .map(|g| {
            profiles
                .iter()
                .zip(&toes)
                .map(|(p, toe)| match (g.front_at(p.t), toe) {
                    (Some(f), Some(x)) => Some(f - x),
                    _ => None,
                })
                .collect()
        })
        .collect();
    let worst_front = front_minus_toe.iter().map(|d| max_of(d.iter().map(|x| x.map(f64::abs)))).collect();
    GateMetrics {
        e,
        early,
        all,
        toes,
        toe_pts,
        toe_speed,
        front_minus_toe,
        worst_front,
        speed: gate.iter().map(front_speed).collect(),
        speed_any: gate.iter().map(front_speed_any).collect(),
    }
}

/// The gate section's checks: each run's integrity and early E, the best closure's E, each
/// run's front and front speed.
fn gate_checks(plan: &Plan, gate: &[Record], m: &GateMetrics) -> Vec<Check> {
    let lim = plan.gate_limits;
    let mut checks = vec![];
    let mut best: Option<(f64, usize)> = None;
    for (i, g) in gate.iter().enumerate() {
        let item = format!("d38 {} {}", g.closure, mm(g.dr_m));
        checks.extend(integrity(g, &item));
        checks.push(Check::new(
            &item,
            &format!("max E(t), t <= {} s", lim.early_t_s),
            m.early[i].map_or(f64::NAN, |x| x * 100.0),
            "cm",
            Some(lim.e_early_m * 100.0),
            lim.kind,
        ));
        if let Some(a) = m.all[i] {
            if best.is_none_or(|b| a < b.0) {
                best = Some((a, i));
            }
        }
    }
    if let Some((a, i)) = best {
        checks.push(Check::new(
            &format!("d38 best closure ({}) {}", gate[i].closure, mm(gate[i].dr_m)),
            "max E(t), every time",
            a * 100.0,
            "cm",
            Some(lim.e_best_m * 100.0),
            lim.kind,
        ));
    }
    for (i, g) in gate.iter().enumerate() {
        let item = format!("d38 {} {}", g.closure, mm(g.dr_m));
        checks.push(Check::new(
            &item,
            "max |front - toe|",
            m.worst_front[i].map_or(f64::NAN, |x| x * 100.0),
            "cm",
            Some(lim.front_m * 100.0),
            lim.kind,
        ));
        checks.push(Check::new(
            &item,
            "|front speed - 1.2| (target 1.0-1.4 m/s)",
            m.speed[i].map_or(f64::NAN, |s| (s - 1.2).abs()),
            "m/s",
            Some(0.2),
            plan.speed_kind,
        ));
        if let Some(v) = m.speed_any[i] {
            checks.push(Check::new(&item, "front speed with splashes", v, "m/s", None, Kind::Info));
        }
    }
    checks
}

/// The gate section's text and tables.
fn gate_markdown(dam: &Dam, plan: &Plan, profiles: &[Profile], gate: &[Record], m: &GateMetrics) -> String {
    let lim = plan.gate_limits;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## Gate opening onto a {:.0} mm wet bed (janosi_d38, dr = {}) against the experiment\n",
        dam.bed_m * 1e3,
        mm(plan.gate_dr)
    );
    let _ = writeln!(
        md,
        "Free-surface error E(t) = (d1 + d2)/2 (docs/physics.md section 5) in cm, against the digitised \
         profiles of Janosi et al. (2004), which carry about +-0.5 cm of digitising error. Surface \
         particles: div r < 1.5 (wall particles counted, docs/physics.md section 5). Gate lifted at 1.5 m/s.\n"
    );
    let mut head = "| closure |".to_string();
    let mut rule = "|---|".to_string();
    for p in profiles {
        let _ = write!(head, " {:.3} s |", p.t);
        rule.push_str("---|");
    }
    let _ = writeln!(md, "{head} max t <= {} s | max |\n{rule}---|---|", lim.early_t_s);
    for (i, g) in gate.iter().enumerate() {
        let cells: Vec<String> = m.e[i].iter().map(|x| fmt(*x, 100.0, 2)).collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            g.closure,
            cells.join(" | "),
            fmt(m.early[i], 100.0, 2),
            fmt(m.all[i], 100.0, 2)
        );
    }
    let _ = writeln!(
        md,
        "\nFront (the bore's toe: the end of the unbroken run of 2 dr columns where fluid stands \
         1 cm above the layer) minus the experiment's toe, in cm; front speed fitted over \
         {}-{} s (experiment's toe: {} m/s; Stoker's bore: {:.3} m/s). The last column is the \
         same fit to the largest x standing 1 cm above the layer, which also counts a splash \
         landed ahead of the bore.\n",
        SPEED_WINDOW[0],
        SPEED_WINDOW[1],
        fmt(m.toe_speed, 1.0, 3),
        dam.bore().2
    );
    let _ = writeln!(md, "{head} max abs | speed (m/s) | with splashes (m/s) |\n{rule}---|---|---|");
    let _ = writeln!(
        md,
        "| experiment's toe (m) | {} | | {} | |",
        m.toes.iter().map(|x| fmt(*x, 1.0, 3)).collect::<Vec<_>>().join(" | "),
        fmt(m.toe_speed, 1.0, 3)
    );
    for (i, g) in gate.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            g.closure,
            m.front_minus_toe[i].iter().map(|x| fmt(*x, 100.0, 1)).collect::<Vec<_>>().join(" | "),
            fmt(m.worst_front[i], 100.0, 1),
            fmt(m.speed[i], 1.0, 3),
            fmt(m.speed_any[i], 1.0, 3)
        );
    }
    md
}

/// The gate section's figures (written to `dir`): the profiles with Stoker's and the runs'
/// surfaces, E(t), the fronts; their file names.
fn gate_figures(
    dir: &Path,
    dam: &Dam,
    plan: &Plan,
    profiles: &[Profile],
    gate: &[Record],
    m: &GateMetrics,
) -> Vec<String> {
    let mut figs = vec![];
    for (k, p) in profiles.iter().enumerate() {
        let mut plot = Plot::new(
            &format!("d38 free surface at t = {:.3} s, dr = {}", p.t, mm(plan.gate_dr)),
            "x (m)",
            "y (m)",
            [0.3, 1.1],
            [0.0, 0.16],
        );
        let st: Vec<[f64; 2]> =
            (0..=400).map(|i| 0.3 + 0.8 * i as f64 / 400.0).map(|x| [x, dam.depth(p.t, x)]).collect();
        plot.line(Some("Stoker (instant dam)"), st, [170, 170, 170], 1);
        for (i, g) in gate.iter().enumerate() {
            if let Some(s) = g.surface_at(p.t) {
                plot.dots(Some(&g.closure), pts64(&s.points), colour(i), 3);
            }
        }
        plot.line(Some("experiment"), p.points.clone(), BLACK, 2);
        let name = format!("d38_profile_{}.png", k + 1);
        if plot.save(&dir.join(&name)).is_ok() {
            figs.push(name);
        }
    }
    let mut ep = Plot::new("d38 free-surface error E(t)", "t (s)", "E (cm)", [0.1, 0.62], [0.0, 4.0]);
    let mut fp = Plot::new("d38 front position", "t (s)", "x (m)", [0.0, 0.62], [0.35, 1.15]);
    for (i, (g, e)) in gate.iter().zip(&m.e).enumerate() {
        let pts: Vec<[f64; 2]> =
            profiles.iter().zip(e).filter_map(|(p, x)| x.map(|x| [p.t, (x * 100.0).min(4.0)])).collect();
        ep.line(Some(&g.closure), pts, colour(i), 2);
        let f: Vec<[f64; 2]> = g.times.iter().zip(&g.fronts).filter_map(|(t, x)| x.map(|x| [*t, x])).collect();
        fp.line(Some(&g.closure), f, colour(i), 2);
    }
    fp.line(
        Some("Stoker bore"),
        (0..=62).map(|i| i as f64 * 0.01).map(|t| [t, dam.front(t)]).collect(),
        [170, 170, 170],
        1,
    );
    fp.dots(Some("experiment's toe"), m.toe_pts.iter().map(|(t, x)| [*t, *x]).collect(), BLACK, 7);
    for (plot, name) in [(ep, "d38_error.png"), (fp, "d38_front.png")] {
        if plot.save(&dir.join(name)).is_ok() {
            figs.push(name.into());
        }
    }
    figs
}

/// janosi_d38 against the experiment: E(t) per closure, fronts against the toe, figures.
pub fn gate_section(r: &Runner, plan: &Plan, profiles: &[Profile], gate: &[Record]) -> (String, Vec<Check>) {
    let dam = Dam::shipped("janosi_d38");
    let m = gate_metrics(&dam, &plan.gate_limits, profiles, gate);
    let checks = gate_checks(plan, gate, &m);
    let mut md = gate_markdown(&dam, plan, profiles, gate, &m);
    let dir = &r.figures_dir;
    let figs = gate_figures(dir, &dam, plan, profiles, gate, &m);
    let _ = writeln!(md);
    for f in &figs {
        let _ = writeln!(md, "![{f}](figures/{f})\n");
    }
    let ratio: Vec<String> = super::RATIO_TIMES
        .iter()
        .map(|t| format!("ratio_k-epsilon_t{t:.3}.png"))
        .filter(|f| dir.join(f).exists())
        .collect();
    if !ratio.is_empty() {
        let _ = writeln!(
            md,
            "Ratio of the Reynolds-stress force to the pressure force per particle, k-epsilon \
             (the paper's Fig. 5 quantity; `stress_ratio`, docs/physics.md 4.2), colour scale 0 to 1:\n"
        );
        for f in ratio {
            let _ = writeln!(md, "![{f}](figures/{f})\n");
        }
    }
    (md, checks)
}

/// Fluid particles coloured by the stress ratio at one time.
pub fn ratio_figure(dir: &Path, h: &HostState) -> std::io::Result<()> {
    let Some((_, ratio)) = h.fields.iter().find(|f| f.0 == "stress_ratio") else { return Ok(()) };
    let mut plot = Plot::new(
        &format!("k-epsilon: |F_Reynolds| / |F_pressure| at t = {:.3} s", h.t),
        "x (m)",
        "y (m)",
        [0.0, 1.2],
        [0.0, 0.2],
    );
    plot.equal_aspect = true;
    plot.colorbar = Some(("stress ratio".into(), 0.0, 1.0, crate::output::png::ramp));
    let size = ((h.prm.dr / 1.2 * 810.0).ceil() as i64).max(1);
    let pts = (0..h.ps.len())
        .filter(|&i| h.ps.kind[i] == FLUID)
        .map(|i| ([h.ps.pos[i][0] as f64, h.ps.pos[i][1] as f64], crate::output::png::ramp(ratio[i])))
        .collect();
    plot.colored_dots(pts, size);
    plot.save(&dir.join(format!("ratio_k-epsilon_t{:.3}.png", h.t)))
}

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

const LAG_WINDOW: [f64; 2] = [0.1, 0.6];
const LAG_EARLY: [f64; 2] = [0.1, 0.3];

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

/// Stoker's depth profile at t, sampled as a polyline over the comparison window.
fn stoker_profile(dam: &Dam, t: f64) -> Profile {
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

/// Bins of width dr from the bed: (y of the bin centre, mean u) of the fluid particles.
fn u_profile(h: &HostState, dr: f64, depth: f64) -> Vec<(f64, f64, usize)> {
    let nb = (depth / dr).round() as usize;
    let mut s = vec![(0f64, 0usize); nb];
    for i in 0..h.ps.len() {
        if h.ps.kind[i] != FLUID {
            continue;
        }
        let b = (h.ps.pos[i][1] as f64 / dr).floor();
        if b >= 0.0 && (b as usize) < nb {
            s[b as usize].0 += h.ps.vel[i][0] as f64;
            s[b as usize].1 += 1;
        }
    }
    s.iter().enumerate().map(|(b, (u, n))| ((b as f64 + 0.5) * dr, u / (*n).max(1) as f64, *n)).collect()
}

/// The open channel's averaging: its last 2 s.
pub const CHANNEL_AVERAGE_S: f64 = 2.0;

/// What the open channel keeps of an output state from `t_avg` on: the running sums of u by
/// layers of one dr live in the record (curve u_sum, measure u_samples), so that a resumed run
/// goes on with them; curve "u" is their mean so far.
pub fn channel_visit(v: Visit, dr: f64, depth: f64, t_avg: f64) {
    if v.h.t < t_avg - 1e-9 {
        return;
    }
    let prof = u_profile(v.h, dr, depth);
    if v.rec.curves.len() < 2 {
        let zero = prof.iter().map(|p| [p.0, 0.0]).collect::<Vec<_>>();
        v.rec.curves = vec![("u".into(), vec![]), ("u_sum".into(), zero)];
    }
    for (k, p) in prof.iter().enumerate() {
        v.rec.curves[1].1[k][1] += p.1;
    }
    let samples = v.rec.measure("u_samples").unwrap_or(0.0) + 1.0;
    v.rec.measures.retain(|m| m.0 != "u_samples");
    v.rec.measures.push(("u_samples".into(), samples));
    v.rec.curves[0].1 = v.rec.curves[1].1.iter().map(|a| [a[0], a[1] / samples]).collect();
}

/// The open channel's (y+, u+) by layers of one dr, the mean its record keeps.
fn channel_profile(rec: &Record, u_star: f64, nu: f64) -> Vec<(f64, f64)> {
    rec.curves.first().map_or(vec![], |c| c.1.iter().map(|p| (p[0] * u_star / nu, p[1] / u_star)).collect())
}

/// Hydrostatic, Poiseuille, Couette, k-epsilon decay, open channel: from the records of the
/// analytic runs.
pub fn analytic_section(r: &Runner, plan: &Plan, made: &Made) -> (String, Vec<Check>) {
    let mut md =
        String::from("## Analytic cases\n\n| case | quantity | value | limit | result |\n|---|---|---|---|---|\n");
    let mut checks = vec![];
    let missing = |name: &str| Record { label: name.into(), status: "not planned".into(), ..Record::default() };
    // hydrostatic tank
    let rec = made.first(Role::Hydrostatic).cloned().unwrap_or_else(|| missing("hydrostatic"));
    checks.extend(integrity(&rec, "hydrostatic"));
    checks.push(Check::new(
        "hydrostatic",
        "mean |p - rho0 g (H - y)| / (rho0 g H)",
        rec.measure("pressure").unwrap_or(f64::NAN) * 100.0,
        "%",
        Some(2.0),
        Kind::Tolerance,
    ));
    checks.push(Check::new(
        "hydrostatic",
        "max |u| / sqrt(g H)",
        rec.measure("speed").unwrap_or(f64::NAN) * 100.0,
        "%",
        Some(1.0),
        Kind::Tolerance,
    ));
    // Poiseuille and Couette start-up
    for (name, role) in [("poiseuille", Role::Poiseuille), ("couette", Role::Couette)] {
        let rec = made.first(role).cloned().unwrap_or_else(|| missing(name));
        checks.extend(integrity(&rec, name));
        for (q, e) in &rec.measures {
            checks.push(Check::new(name, &format!("relative {q}"), e * 100.0, "%", Some(3.0), Kind::Tolerance));
        }
    }
    // k-epsilon decay
    let (worst, hist) = analytic::k_epsilon_decay(1e-2, 1e-2, 0.09, 1.44, 1.92);
    checks.push(Check::new(
        "k-epsilon decay",
        "worst relative error of k over two decades",
        worst * 100.0,
        "%",
        Some(1.0),
        Kind::Tolerance,
    ));
    let n = 1.0 / (1.92f64 - 1.0);
    let t_scale = n * 1.0;
    let mut plot = Plot::new("k-epsilon homogeneous decay", "log10(1 + t/T)", "log10(k/k0)", [0.0, 1.0], [-2.2, 0.0]);
    plot.line(
        Some("k0 (1 + t/T)^-1.087"),
        (0..=100).map(|i| i as f64 / 100.0).map(|x| [x, -n * x]).collect(),
        BLACK,
        1,
    );
    plot.dots(
        Some("remous"),
        hist.iter().step_by(5).map(|(t, k)| [(1.0 + t / t_scale).log10(), (k / 1e-2).log10()]).collect(),
        PALETTE[1],
        4,
    );
    let _ = plot.save(&r.figures_dir.join("k_epsilon_decay.png"));
    // open channel
    let case = shipped("open_channel", &Overrides { dr_m: Some(plan.channel_dr), ..Default::default() });
    let depth = case.fluid_block[0].max_m[1];
    let nu = case.fluid.nu0_m2_s;
    let u_star = (case.fluid.gravity_m_s2[0] * depth).sqrt();
    let t_end = case.case.t_end_s;
    let t_avg = t_end - CHANNEL_AVERAGE_S;
    let dr = plan.channel_dr;
    let own = case.closure.kind.name();
    let channel = |d: f64| {
        made.runs
            .iter()
            .find(|(p, rec)| p.role == Role::Channel && (rec.dr_m - d).abs() < 1e-12 && rec.closure == own)
            .map(|x| x.1.clone())
            .unwrap_or_else(|| missing(&format!("open-channel-{}mm", d * 1e3)))
    };
    let rec = channel(dr);
    let prof = channel_profile(&rec, u_star, nu);
    checks.extend(integrity(&rec, "open channel"));
    let h_plus = u_star * depth / nu;
    let in_range: Vec<&(f64, f64)> = prof.iter().filter(|p| p.0 > 30.0 && p.0 < 0.2 * h_plus).collect();
    let worst = in_range
        .iter()
        .map(|(yp, up)| {
            let l = crate::geometry::log_law_u_plus(*yp);
            (up - l).abs() / l
        })
        .fold(f64::NAN, f64::max);
    let item = format!("open channel {}", mm(dr));
    checks.push(Check::new(
        &item,
        &format!("max |u+ - log law| / log law, 30 < y+ < {:.0} ({} bins)", 0.2 * h_plus, in_range.len()),
        worst * 100.0,
        "%",
        Some(10.0),
        Kind::Target,
    ));
    // the other two-equation closures of the suite at the same spacing
    for (_, rec) in made.runs.iter().filter(|(p, rec)| p.role == Role::Channel && rec.closure != own) {
        let p = channel_profile(rec, u_star, nu);
        checks.extend(integrity(rec, &format!("open channel {} {}", mm(dr), rec.closure)));
        let range: Vec<&(f64, f64)> = p.iter().filter(|q| q.0 > 30.0 && q.0 < 0.2 * h_plus).collect();
        let worst = range
            .iter()
            .map(|(yp, up)| {
                let l = crate::geometry::log_law_u_plus(*yp);
                (up - l).abs() / l
            })
            .fold(f64::NAN, f64::max);
        checks.push(Check::new(
            &format!("open channel {} {}", mm(dr), rec.closure),
            &format!("max |u+ - log law| / log law, 30 < y+ < {:.0} ({} bins)", 0.2 * h_plus, range.len()),
            worst * 100.0,
            "%",
            Some(10.0),
            Kind::Target,
        ));
    }
    let mut plot = Plot::new(
        &format!("open channel, k-epsilon + wall function, dr = {}", mm(dr)),
        "log10(y+)",
        "u+",
        [1.0, 3.4],
        [0.0, 28.0],
    );
    plot.line(
        Some("log law ln(y+)/0.41 + 5.2"),
        (0..=100)
            .map(|i| 1.0 + 2.4 * i as f64 / 100.0)
            .map(|x| [x, crate::geometry::log_law_u_plus(10f64.powf(x))])
            .collect(),
        BLACK,
        1,
    );
    plot.dots(
        Some(&format!("remous, mean over t = {t_avg}-{t_end} s")),
        prof.iter().map(|(yp, up)| [yp.log10(), *up]).collect(),
        PALETTE[0],
        7,
    );
    let _ = plot.save(&r.figures_dir.join("open_channel_profile.png"));
    // the departure by layer at every spacing run: where it sits, and how it goes with dr
    let mut study = vec![(dr, prof.clone())];
    for &d in &plan.channel_study_drs {
        let rec = channel(d);
        let p = channel_profile(&rec, u_star, nu);
        checks.extend(integrity(&rec, &format!("open channel {}", mm(d))));
        study.push((d, p));
    }
    study.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut channel_md = String::new();
    if study.len() > 1 {
        let _ = writeln!(
            channel_md,
            "\nThe open channel's departure from the log law, (u+ - law) / law, by particle layer from the bed \
             (layer n holds y between (n - 1) dr and n dr), over 30 < y+ < {:.0}, at every spacing run:\n\n\
             | dr | layers in range: y+ and departure | largest | its layer |\n|---|---|---|---|",
            0.2 * h_plus
        );
        for (d, p) in &study {
            let rows: Vec<(usize, f64, f64)> = p
                .iter()
                .enumerate()
                .filter(|(_, q)| q.0 > 30.0 && q.0 < 0.2 * h_plus)
                .map(|(i, q)| {
                    let l = crate::geometry::log_law_u_plus(q.0);
                    (i + 1, q.0, (q.1 - l) / l)
                })
                .collect();
            let worst = rows.iter().max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
            let _ = writeln!(
                channel_md,
                "| {} | {} | {} | {} |",
                mm(*d),
                rows.iter()
                    .map(|(n, yp, e)| format!("{n}: y+ {yp:.0} {:+.1} %", e * 100.0))
                    .collect::<Vec<_>>()
                    .join(", "),
                worst.map_or("-".into(), |w| format!("{:+.1} %", w.2 * 100.0)),
                worst.map_or("-".into(), |w| w.0.to_string())
            );
            if let Some(w) = worst {
                checks.push(Check::new(
                    &format!("open channel {}", mm(*d)),
                    "largest |u+ - log law| / log law, 30 < y+ < 0.2 h+",
                    w.2.abs() * 100.0,
                    "%",
                    None,
                    Kind::Info,
                ));
                checks.push(Check::new(
                    &format!("open channel {}", mm(*d)),
                    "layer of the largest departure",
                    w.0 as f64,
                    "",
                    None,
                    Kind::Info,
                ));
            }
        }
    }
    for c in &checks {
        let _ =
            writeln!(md, "| {} | {} | {} | {} | {} |", c.item, c.quantity, c.value_text(), c.limit_text(), c.verdict());
    }
    let _ = writeln!(
        md,
        "\nOpen channel: periodic, H = {depth} m, u* = sqrt(g S0 H) = {u_star} m/s (h+ = {h_plus:.0}), \
         started on the log law and averaged over its last 2 s; bins of one dr from the bed. Its own closure \
         ({own}) runs at every spacing; every other closure of the suite that transports eps at {}.\n",
        mm(dr)
    );
    md.push_str(&channel_md);
    for f in ["open_channel_profile.png", "k_epsilon_decay.png"] {
        if r.figures_dir.join(f).exists() {
            let _ = writeln!(md, "![{f}](figures/{f})\n");
        }
    }
    (md, checks)
}

/// Write report.md and checks.json.
pub fn write(r: &Runner, plan: &Plan, sections: &[String], checks: &[Check], wall: f64) -> Result<PathBuf, RunError> {
    let mut md = String::new();
    let o = &r.opts;
    // the distinct non-empty values of a field of the records, sorted
    let distinct = |field: fn(&Record) -> &str| {
        let mut v: Vec<&str> = r.records.iter().map(field).filter(|s| !s.is_empty()).collect();
        v.sort();
        v.dedup();
        v
    };
    let (adapters, machines) = (distinct(|x| &x.adapter), distinct(|x| &x.machine));
    let _ = writeln!(md, "# remous validation report: suite `{}`\n", o.suite.name());
    let _ = writeln!(
        md,
        "remous {}; backend {} ({}){}; closures {}; {} at dr = {}. The runs of the suite \
         took {:.0} s of wall time in all (each run's own time and machine are in the last \
         table); this invocation took {:.0} s, reusing {} of {} runs recorded earlier.\n",
        env!("CARGO_PKG_VERSION"),
        BackendName(o.backend),
        adapters.join(", "),
        if machines.is_empty() { String::new() } else { format!(" on {}", machines.join("; ")) },
        o.closures.iter().map(|c| c.name()).collect::<Vec<_>>().join(", "),
        if o.suite == super::Suite::Geometry { "the ramp's runs" } else { "gate case" },
        mm(plan.gate_dr),
        r.records.iter().map(|x| x.wall_time_s).sum::<f64>(),
        wall,
        r.reused,
        r.records.len()
    );
    let failed = checks.iter().filter(|c| c.kind == Kind::Tolerance && c.passed() == Some(false)).count();
    let unmet = checks.iter().filter(|c| c.kind == Kind::Target && c.passed() == Some(false)).count();
    let _ = writeln!(
        md,
        "**{} tolerance checks, {failed} failed; {} targets, {unmet} not met.** Tolerances fail the \
         suite; targets are goals reported as met or not. Quick-suite tolerances were set from \
         measured runs with a margin; they are listed with every check below.\n",
        checks.iter().filter(|c| c.kind == Kind::Tolerance).count(),
        checks.iter().filter(|c| c.kind == Kind::Target).count()
    );
    for s in sections {
        md.push_str(s);
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "## Every check\n\n| item | quantity | value | limit | kind | result |\n|---|---|---|---|---|---|"
    );
    for c in checks {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:?} | {} |",
            c.item,
            cell(&c.quantity),
            c.value_text(),
            c.limit_text(),
            c.kind,
            c.verdict()
        );
    }
    let _ = writeln!(
        md,
        "\n## Runs\n\n| run | path | particles | steps | wall time (s) | adapter | machine | status |\n|---|---|---|---|---|---|---|---|"
    );
    for x in &r.records {
        let machine = match (x.machine.as_str(), x.ok()) {
            (_, false) => "-",
            ("", true) => "not recorded (an older record)",
            (m, true) => m,
        };
        let adapter = if x.adapter.is_empty() { "-" } else { x.adapter.as_str() };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.1} | {adapter} | {machine} | {} |",
            x.label,
            if x.ok() { x.backend.name() } else { "-" },
            x.particles,
            x.steps,
            x.wall_time_s,
            x.status
        );
    }
    let path = o.out_dir.join("report.md");
    crate::atomic::write_atomic(&path, md.as_bytes()).map_err(io(&path))?;
    let cj = o.out_dir.join("checks.json");
    crate::atomic::write_atomic(
        &cj,
        (serde_json::to_string_pretty(checks).expect("checks serialise") + "\n").as_bytes(),
    )
    .map_err(io(&cj))?;
    Ok(path)
}

/// One run of the sensitivity study, measured.
pub struct SensitivityRow {
    pub closure: crate::case::ClosureKind,
    pub choice: &'static str,
    pub dr: f64,
    pub rec: Record,
    pub align: super::align::Alignment,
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
        let align = super::align::align(&rec, profiles);
        let speed = front_speed(&rec);
        SensitivityRow { closure, choice, dr, rec, align, speed }
    }

    /// The toe at the paper's alignment at the experimental times after 0.281 s (the late toe).
    fn late_toes(&self) -> Vec<Option<f64>> {
        let exp = super::experiment::janosi_d38();
        exp.iter().zip(&self.align.paper.toe).filter(|(p, _)| p.t > 0.281 + 1e-9).map(|(_, t)| *t).collect()
    }

    /// Whether this run's aligned E or late toe differs from `base`'s by more than the round-off.
    pub fn moved_beyond_roundoff(&self, base: &SensitivityRow) -> bool {
        let de = match (self.align.paper.mean_e(), base.align.paper.mean_e()) {
            (Some(a), Some(b)) => (a - b).abs() > super::ROUNDOFF_E_M,
            _ => true,
        };
        let dt = self.late_toes().iter().zip(base.late_toes()).any(|(a, b)| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() > super::ROUNDOFF_TOE_M,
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
    let _ = writeln!(
        md,
        "## What the numerics do to the front (janosi_d38 at dr = {}, one choice changed at a time)\n",
        mm(plan.gate_dr)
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
        (super::align::PAPER_SHIFT_S * 1e3).round(),
        super::ROUNDOFF_E_M * 100.0,
        super::ROUNDOFF_TOE_M * 100.0
    );
    let _ = writeln!(
        md,
        "| closure | dr | choice | toe speed (m/s) | mean E, equal times | mean E, aligned | best shift (ms) | mean E, best shift | late toe - experiment (cm) | | sheet, 0.156-0.343 s | wall time (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let exp = super::experiment::janosi_d38();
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
            Some(r) => r.surface_at(super::align::shifted(t, super::align::PAPER_SHIFT_S)).and_then(|s| {
                let outer: Vec<[f32; 2]> =
                    s.points.iter().zip(&s.outer).filter(|(_, o)| **o).map(|(q, _)| *q).collect();
                crate::analysis::highest_past(&outer, BREAKING_X_M)
            }),
        })
        .collect()
}

/// Timing told apart from shape: each closure's E and toe at equal times, at the paper's
/// alignment and at its best single shift; E with d2 over the outer outline; the splash-up;
/// the profiles overlaid at the paper's alignment.
pub fn alignment_section(r: &Runner, plan: &Plan, profiles: &[Profile], gate: &[Record]) -> (String, Vec<Check>) {
    use super::align::{align, mean, PAPER_SHIFT_S};
    let lim = plan.gate_limits;
    // the quick suite's coarse runs report these figures without holding them
    let kind = if lim.kind == Kind::Tolerance { Kind::Info } else { Kind::Target };
    let mut md = String::new();
    let mut checks = vec![];
    let paper_ms = (PAPER_SHIFT_S * 1e3).round();
    let aligned: Vec<super::align::Alignment> = gate.iter().map(|g| align(g, profiles)).collect();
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
    for (g, a) in gate.iter().zip(&aligned) {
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
    let mut head = "| closure |".to_string();
    let mut rule = "|---|".to_string();
    for p in profiles {
        let _ = write!(head, " {:.3} s |", p.t);
        rule.push_str("---|");
    }
    let _ = writeln!(md, "\nE(t) in cm at the paper's alignment, and at each closure's Delta*:\n\n{head} max t <= {} s | max |\n{rule}---|---|", lim.early_t_s);
    let early = |e: &[Option<f64>]| {
        let v: Vec<Option<f64>> =
            profiles.iter().zip(e).filter(|(p, _)| p.t <= lim.early_t_s + 1e-9).map(|(_, x)| *x).collect();
        max_of(v.into_iter())
    };
    for (g, a) in gate.iter().zip(&aligned) {
        for (label, b) in [("aligned", &a.paper), ("Delta*", &a.best)] {
            let cells: Vec<String> = b.e.iter().map(|x| fmt(*x, 100.0, 2)).collect();
            let _ = writeln!(
                md,
                "| {} {label} | {} | {} | {} |",
                g.closure,
                cells.join(" | "),
                fmt(early(&b.e), 100.0, 2),
                fmt(max_of(b.e.iter().copied()), 100.0, 2)
            );
        }
    }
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
    for (g, a) in gate.iter().zip(&aligned) {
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
            early(&a.paper.e).map_or(f64::NAN, |x| x * 100.0),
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
        if let Some(m) = mean(&d) {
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
    // figures: the profiles at the paper's alignment, E against the shift
    let dir = &r.figures_dir;
    let _ = writeln!(md);
    for (k, p) in profiles.iter().enumerate() {
        let ts = super::align::shifted(p.t, PAPER_SHIFT_S);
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
    for (i, (g, a)) in gate.iter().zip(&aligned).enumerate() {
        let pts: Vec<[f64; 2]> =
            a.curve.iter().filter_map(|(s, e)| e.map(|e| [s * 1e3, (e * 100.0).min(4.0)])).collect();
        sp.line(Some(&g.closure), pts, colour(i), 2);
    }
    if sp.save(&dir.join("d38_shift.png")).is_ok() {
        let _ = writeln!(md, "![d38_shift.png](figures/d38_shift.png)\n");
    }
    (md, checks)
}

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
    use super::align::{align, PAPER_SHIFT_S};
    let mut md = String::new();
    let mut checks = vec![];
    let e_of = |r: &Record| align(r, profiles).paper.mean_e();
    struct Row {
        closure: String,
        e: Option<f64>,
        roundoff: Option<f64>,
        grid: Option<f64>,
    }
    let rows: Vec<Row> = gate
        .iter()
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
            Row { closure: g.closure.clone(), e, roundoff: ro, grid }
        })
        .collect();
    let spread = |r: &Row| r.roundoff.into_iter().chain(r.grid).fold(0.0f64, f64::max);
    let mut order: Vec<&Row> = rows.iter().filter(|r| r.e.is_some()).collect();
    order.sort_by(|a, b| a.e.unwrap().total_cmp(&b.e.unwrap()));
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
    let floor = super::align::mean(
        &profiles.iter().map(|p| experiment::floor(p, depth).map(|f| f.e_floor_m)).collect::<Vec<_>>(),
    );
    let _ = writeln!(
        md,
        "| closure | mean aligned E | above the data's floor ({} cm) | round-off spread | grid spread |\n|---|---|---|---|---|",
        fmt(floor, 100.0, 2)
    );
    for r in &order {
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
            if d > spread(a).max(spread(b)) {
                apart.push(format!("{} < {} (by {:.2})", a.closure, b.closure, d * 100.0));
            }
        }
    }
    let _ = writeln!(
        md,
        "\nClosures apart beyond the larger spread of the two: {}.\n",
        if apart.is_empty() { "none".to_string() } else { apart.join("; ") }
    );
    // the paper's conclusions
    let find = |name: &str| order.iter().find(|r| r.closure == name).copied();
    let k_models: Vec<&Row> = ["one-equation", "k-epsilon", "nonlinear"].iter().filter_map(|n| find(n)).collect();
    let simple: Vec<&Row> = ["constant", "mixing-length"].iter().filter_map(|n| find(n)).collect();
    let better = !k_models.is_empty()
        && !simple.is_empty()
        && k_models.iter().all(|k| simple.iter().all(|s| s.e.unwrap() - k.e.unwrap() > spread(k).max(spread(s))));
    // breaking too early: the aligned toe at 0.343 s ahead of the experiment's
    let t_break = 0.343;
    let bed = Dam::shipped("janosi_d38").bed_m;
    let exp_toe = profiles.iter().find(|p| (p.t - t_break).abs() < 1e-9).and_then(|p| experiment::toe(p, bed));
    let ahead = |name: &str| {
        gate.iter()
            .find(|g| g.closure == name)
            .and_then(|g| g.front_at(super::align::shifted(t_break, PAPER_SHIFT_S)).zip(exp_toe).map(|(s, e)| s - e))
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
            (g.closure.clone(), super::align::mean(&d))
        })
        .collect();
    let over_holds = over.iter().all(|(_, d)| d.is_some_and(|d| d > 0.0));
    let verdict = |b: bool| if b { "holds" } else { "does not hold" };
    // figure 6, the paper's one claim on this 38 mm bed: constant, one-equation, non-linear at
    // 0.531 and 0.593 s, "increasing the complexity slightly improves the prediction of breaking
    // and splash-up": the aligned E there and the splash-up's error, in that order of the three
    let fig6 = ["constant", "one-equation", "nonlinear"];
    let late: Vec<usize> = profiles.iter().enumerate().filter(|(_, p)| p.t > 0.5).map(|(i, _)| i).collect();
    let e_late = |name: &str| {
        gate.iter().find(|g| g.closure == name).and_then(|g| {
            let e = super::align::align(g, profiles).paper.e;
            super::align::mean(&late.iter().map(|&i| e.get(i).copied().flatten()).collect::<Vec<_>>())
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
            super::align::mean(&d)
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
    (md, checks)
}

/// The suite's backend in the report's first line: as the older reports print `cpu` and `gpu`
/// (`Cpu`, `Gpu`), and `auto` as settled per run.
struct BackendName(crate::backend::Backend);

impl std::fmt::Display for BackendName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            crate::backend::Backend::Auto => write!(f, "auto, per run (the path of each in the last table)"),
            b => write!(f, "{b:?}"),
        }
    }
}

/// The data's floor (docs/validation.md): per experimental time, the still layer ahead of the
/// bore as digitised against the nominal depth, and the E of the ideal profile; then, where the
/// suite has gate runs, each closure's aligned E above that floor.
pub fn floor_section(profiles: &[Profile], gate: &[Record]) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    let depth = Dam::shipped("janosi_d38").bed_m;
    let _ = writeln!(md, "## The data's floor\n");
    let _ = writeln!(
        md,
        "Ahead of the bore the layer is still and {:.1} cm deep, but the digitised profiles do not \
         read it so. Per experimental time: the digitised points more than {:.0} cm past the \
         experiment's toe, their mean height above the nominal depth, and the E of the ideal \
         profile (the experiment's own curve up to there, then the flat layer at {:.1} cm, both \
         sampled every millimetre): the least E any run can score at that time. Each closure's \
         aligned E (the paper's alignment) is then given above that floor; the target is the \
         best closure within 0.2 cm of it at every time.\n",
        depth * 100.0,
        experiment::STILL_PAST_TOE_M * 100.0,
        depth * 100.0
    );
    let floors: Vec<Option<experiment::Floor>> = profiles.iter().map(|p| experiment::floor(p, depth)).collect();
    let closures: Vec<&Record> = gate.iter().filter(|g| g.ok()).collect();
    let aligned: Vec<Vec<Option<f64>>> =
        closures.iter().map(|g| super::align::align(g, profiles).paper.e.clone()).collect();
    let mut head = "| t (s) | still points | still layer - depth (cm) | floor E (cm) |".to_string();
    let mut rule = "|---|---|---|---|".to_string();
    for g in &closures {
        head.push_str(&format!(" {} aligned E - floor |", g.closure));
        rule.push_str("---|");
    }
    let _ = writeln!(md, "{head}\n{rule}");
    for (i, (p, f)) in profiles.iter().zip(&floors).enumerate() {
        let mut row = match f {
            Some(f) => format!(
                "| {:.3} | {} | {:+.2} | {:.2} |",
                p.t,
                f.still_points,
                f.still_offset_m * 100.0,
                f.e_floor_m * 100.0
            ),
            None => format!("| {:.3} | 0 | - | - |", p.t),
        };
        for e in &aligned {
            let above = match (e.get(i).copied().flatten(), f) {
                (Some(e), Some(f)) => Some(e - f.e_floor_m),
                _ => None,
            };
            row.push_str(&format!(" {} |", fmt(above, 100.0, 2)));
        }
        let _ = writeln!(md, "{row}");
        if let Some(f) = f {
            let item = format!("data floor t = {:.3} s", p.t);
            checks.push(Check::new(&item, "floor E", f.e_floor_m * 100.0, "cm", None, Kind::Info));
            checks.push(Check::new(&item, "still layer - depth", f.still_offset_m * 100.0, "cm", None, Kind::Info));
            // the best closure at this time, against the floor
            let best = aligned.iter().filter_map(|e| e.get(i).copied().flatten()).reduce(f64::min);
            if let Some(b) = best {
                checks.push(Check::new(
                    &item,
                    "best aligned E - floor",
                    (b - f.e_floor_m) * 100.0,
                    "cm",
                    Some(0.2),
                    Kind::Target,
                ));
            }
        }
    }
    let mean_floor = super::align::mean(&floors.iter().map(|f| f.map(|f| f.e_floor_m)).collect::<Vec<_>>());
    let _ = writeln!(
        md,
        "\nThe best mean E any run could reach over the eight times: {} cm (the mean floor).\n",
        fmt(mean_floor, 100.0, 2)
    );
    (md, checks)
}

/// The sheet of water the gate drags up (analysis::gate_sheet): surface particles just
/// downstream of the gate above 0.10 m at the first four experimental times, per closure, with
/// the target each closure within twice laminar's count plus 10 at every frame.
pub fn sheet_section(gate: &[Record]) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    let _ = writeln!(md, "## The sheet on the gate\n");
    let _ = writeln!(
        md,
        "Surface particles in {:.2} <= x < {:.2} m, y > {:.2} m (just downstream of the gate, where \
         the experiment has no water until the jet lands), at equal times. A closure whose eddy \
         viscosity meets the moving gate without a wall law drags a sheet of water up it; the target \
         is every closure within twice laminar's count plus 10 particles at every frame.\n",
        crate::analysis::SHEET_X_M[0],
        crate::analysis::SHEET_X_M[1],
        crate::analysis::SHEET_Y_M
    );
    let times: Vec<String> = SHEET_TIMES.iter().map(|t| format!("{t:.3} s")).collect();
    let _ = writeln!(md, "| closure | dr | {} |\n|---|---|{}", times.join(" | "), "---|".repeat(times.len()));
    let laminar: Vec<(f64, Vec<Option<usize>>)> =
        gate.iter().filter(|g| g.ok() && g.closure == "laminar").map(|g| (g.dr_m, sheet_counts(g))).collect();
    for g in gate.iter().filter(|g| g.ok()) {
        let c = sheet_counts(g);
        let cells: Vec<String> = c.iter().map(|x| x.map_or("-".into(), |x| x.to_string())).collect();
        let _ = writeln!(md, "| {} | {} | {} |", g.closure, mm(g.dr_m), cells.join(" | "));
        let lam = laminar.iter().find(|l| (l.0 - g.dr_m).abs() < 1e-12).map(|l| &l.1);
        let item = format!("sheet {} {}", g.closure, mm(g.dr_m));
        for (k, (t, x)) in SHEET_TIMES.iter().zip(&c).enumerate() {
            let limit = lam.and_then(|l| l[k]).filter(|_| g.closure != "laminar").map(|l| 2.0 * l as f64 + 10.0);
            let kind = if limit.is_some() { Kind::Target } else { Kind::Info };
            let q = format!("sheet at {t:.3} s");
            checks.push(Check::new(&item, &q, x.map_or(f64::NAN, |x| x as f64), "particles", limit, kind));
        }
    }
    (md, checks)
}

/// The least enclosed air that counts as the jet having closed on the water ahead (m^2): four
/// cells of 2 mm, an area, so that the measure does not tighten as the spacing shrinks.
pub const BREAKING_AREA_M2: f64 = 16e-6;
/// How long that air must stay enclosed (s), and at what share of the outputs in that time:
/// the cavity a landed jet traps is carried by the bore for a hundred milliseconds and more,
/// while the pockets the water folds over by the gate before the jet lands close within 70 ms
/// (constant viscosity at 1 mm: 0.143-0.213 s); at coarse spacings the cavity flickers by a
/// cell, so one output in ten may miss it.
pub const BREAKING_HOLD_S: f64 = 0.08;
pub const BREAKING_HELD_SHARE: f64 = 0.9;

/// The breaking time: the first output from which at least BREAKING_AREA_M2 of air is
/// enclosed at BREAKING_HELD_SHARE of the outputs for BREAKING_HOLD_S (`times` and
/// `cavity_m2` of one run, in step). None when no pocket holds that long within the run.
pub fn breaking_time(times: &[f64], cavity_m2: &[f64]) -> Option<f64> {
    let n = times.len().min(cavity_m2.len());
    (0..n).filter(|&i| cavity_m2[i] >= BREAKING_AREA_M2).find_map(|i| {
        let end = times[i] + BREAKING_HOLD_S;
        let (outputs, held) = (i..n)
            .take_while(|&j| times[j] <= end + 1e-9)
            .fold((0usize, 0usize), |(o, h), j| (o + 1, h + usize::from(cavity_m2[j] >= BREAKING_AREA_M2)));
        // the run must reach past the hold to confirm it
        (times[n - 1] > end + 1e-9 && held as f64 >= BREAKING_HELD_SHARE * outputs as f64).then_some(times[i])
    })
}

/// The times of the cavity comparison (s): the jet overturned and landing.
pub const CAVITY_TIMES: [f64; 3] = [0.343, 0.406, 0.468];

/// A gate run's measures that may tell the closures apart (docs/validation.md): the breaking
/// time ([`breaking_time`], of the air enclosed past the gate), the
/// air under water at the outputs nearest CAVITY_TIMES (mean), the upstream level (mean over the output times from
/// 0.281 to 0.468 s) and the peak nu_T / nu0 (largest over the outputs, with its place). None
/// where the record does not carry them.
#[derive(Clone, Copy, Debug, Default)]
pub struct Measures {
    pub breaking_s: Option<f64>,
    pub air_m2: Option<f64>,
    pub level_m: Option<f64>,
    pub nu_peak: Option<[f64; 3]>,
}

impl Measures {
    pub fn of(rec: &Record) -> Measures {
        if rec.cavity_m2.len() != rec.times.len() || rec.times.is_empty() {
            return Measures::default();
        }
        let breaking_s = breaking_time(&rec.times, &rec.cavity_m2);
        let at = |t: f64| nearest_output(rec, t);
        let air: Vec<Option<f64>> =
            CAVITY_TIMES.iter().map(|&t| at(t).and_then(|i| rec.air_under_m2.get(i).copied())).collect();
        let level: Vec<Option<f64>> = rec
            .times
            .iter()
            .zip(&rec.upstream_level_m)
            .filter(|(t, _)| **t >= 0.281 - 1e-9 && **t <= 0.468 + 1e-9)
            .map(|(_, l)| *l)
            .collect();
        let nu_peak = rec.nu_t_peak.iter().flatten().copied().max_by(|a, b| a[0].total_cmp(&b[0]));
        Measures { breaking_s, air_m2: super::align::mean(&air), level_m: super::align::mean(&level), nu_peak }
    }

    fn values(&self) -> [Option<f64>; 4] {
        [self.breaking_s, self.air_m2, self.level_m, self.nu_peak.map(|p| p[0])]
    }
}

/// The measures that may tell the closures apart, per closure with its round-off spread (the
/// same run on cells of 4 x 1) and grid spread (the other spacings run), and which pairs of
/// closures each separates beyond the larger spread of the two.
pub fn measures_section(
    profiles: &[Profile],
    gate: &[Record],
    roundoff: &[Record],
    grids: &[Record],
) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    const NAMES: [(&str, &str, f64, usize); 4] = [
        ("breaking time", "s", 1.0, 3),
        ("air under water, 0.343-0.468 s", "cm^2", 1e4, 2),
        ("upstream level, 0.281-0.468 s", "cm", 100.0, 2),
        ("peak nu_T / nu0", "", 1.0, 0),
    ];
    let _ = writeln!(md, "## Measures that may tell the closures apart\n");
    let exp_air: Vec<Option<f64>> = CAVITY_TIMES
        .iter()
        .map(|&t| profiles.iter().find(|p| (p.t - t).abs() < 1e-6).map(experiment::air_under_fold))
        .collect();
    let _ = writeln!(
        md,
        "At equal times. Breaking time: the first output (every 4 ms) from which at least {:.0} mm^2 \
         of air is enclosed by the water past x = {:.2} m at nine outputs in ten for {:.0} ms (the jet \
         closed on the water ahead; the pockets folded over by the gate before it close within \
         70 ms). \
         Air under water: past that x, the air with water above it in the same column, the mean over {:?} s (the experiment's outline, the air between its second and third \
         crossings of each vertical: {} cm^2). Upstream level: the mean height of the water over \
         x = {:.2}-{:.2} m from 0.281 to 0.468 s. Peak nu_T / nu0: the largest over the fluid and the \
         outputs, where it was. Spreads: round-off (the same run on cells of 4 x 1) and grid (the \
         other spacings run), in the measure's unit; a pair of closures is told apart by a measure \
         where they differ by more than the larger spread of the two.\n",
        BREAKING_AREA_M2 * 1e6,
        crate::analysis::CAVITY_FROM_M,
        BREAKING_HOLD_S * 1e3,
        CAVITY_TIMES,
        fmt(super::align::mean(&exp_air), 1e4, 2),
        crate::analysis::UPSTREAM_BAND_M[0],
        crate::analysis::UPSTREAM_BAND_M[1],
    );
    let _ = writeln!(
        md,
        "| closure | dr | breaking time (s) | air under water (cm^2) | upstream level (cm) | peak nu_T / nu0 | at (x, y) m | spreads (round-off; grid) |\n|---|---|---|---|---|---|---|---|"
    );
    struct Row {
        closure: String,
        m: [Option<f64>; 4],
        spread: [Option<f64>; 4],
    }
    let mut rows = vec![];
    for g in gate.iter().filter(|g| g.ok()) {
        let m = Measures::of(g);
        let v = m.values();
        let same_dr = |x: &Record| {
            std::iter::once(g).chain(grids.iter()).find(|y| y.closure == x.closure && (y.dr_m - x.dr_m).abs() < 1e-12)
        };
        let ro = roundoff.iter().find(|x| x.closure == g.closure && x.ok()).map(|x| {
            let (a, b) = (Measures::of(x).values(), same_dr(x).map(|y| Measures::of(y).values()).unwrap_or_default());
            [0, 1, 2, 3].map(|k| a[k].zip(b[k]).map(|(a, b)| (a - b).abs()))
        });
        let gr = grids.iter().filter(|x| x.closure == g.closure && x.ok() && (x.dr_m - g.dr_m).abs() > 1e-12).fold(
            [None; 4],
            |acc: [Option<f64>; 4], x| {
                let o = Measures::of(x).values();
                [0, 1, 2, 3].map(|k| match (acc[k], v[k].zip(o[k]).map(|(a, b)| (a - b).abs())) {
                    (Some(a), Some(b)) => Some(a.max(b)),
                    (a, b) => a.or(b),
                })
            },
        );
        let spread = [0, 1, 2, 3].map(|k| match (ro.and_then(|r| r[k]), gr[k]) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        });
        let sp: Vec<String> = (0..4)
            .map(|k| {
                format!(
                    "{}; {}",
                    fmt(ro.and_then(|r| r[k]), NAMES[k].2, NAMES[k].3),
                    fmt(gr[k], NAMES[k].2, NAMES[k].3)
                )
            })
            .collect();
        let place = m.nu_peak.map_or("-".to_string(), |p| format!("({:.3}, {:.3})", p[1], p[2]));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            g.closure,
            mm(g.dr_m),
            fmt(v[0], 1.0, 3),
            fmt(v[1], 1e4, 2),
            fmt(v[2], 100.0, 2),
            fmt(v[3], 1.0, 0),
            place,
            sp.join(" / ")
        );
        for (k, (name, unit, scale, _)) in NAMES.iter().enumerate() {
            let item = format!("measures {} {}", g.closure, mm(g.dr_m));
            checks.push(Check::new(&item, name, v[k].map_or(f64::NAN, |x| x * scale), unit, None, Kind::Info));
        }
        rows.push(Row { closure: g.closure.clone(), m: v, spread });
    }
    let _ = writeln!(md);
    for (k, (name, _, _, _)) in NAMES.iter().enumerate() {
        let mut pairs = vec![];
        for (i, a) in rows.iter().enumerate() {
            for b in &rows[i + 1..] {
                if let (Some(x), Some(y)) = (a.m[k], b.m[k]) {
                    let s = a.spread[k].unwrap_or(f64::INFINITY).max(b.spread[k].unwrap_or(f64::INFINITY));
                    if (x - y).abs() > s {
                        pairs.push(format!("{} / {}", a.closure, b.closure));
                    }
                }
            }
        }
        let what = if rows.iter().all(|r| r.m[k].is_none()) {
            "not measured (records made before these measures were kept)".to_string()
        } else if pairs.is_empty() {
            "separates no pair of closures beyond the spreads".to_string()
        } else {
            format!("separates {}", pairs.join(", "))
        };
        let _ = writeln!(md, "- {name}: {what}.");
    }
    let _ = writeln!(md);
    (md, checks)
}

/// The index of a record's output nearest to `t`, within 0.011 s (the 18 mm runs' outputs are
/// every 0.02 s and at their own times, not at the 38 mm experiment's).
fn nearest_output(rec: &Record, t: f64) -> Option<usize> {
    (0..rec.times.len())
        .filter(|&i| (rec.times[i] - t).abs() <= 0.011)
        .min_by(|&a, &b| (rec.times[a] - t).abs().total_cmp(&(rec.times[b] - t).abs()))
}

/// A record's upstream level (m) at its output nearest to `t`.
fn level_at(rec: &Record, t: f64) -> Option<f64> {
    nearest_output(rec, t).and_then(|i| rec.upstream_level_m.get(i).copied().flatten())
}

/// The paper's claims of its sections 3.1-3.2, made on the 18 mm bed, as relative measures
/// between the closures (no experimental profile exists for 18 mm): the breaking time (constant
/// and mixing length break before the k-models at 0.343 s), the air under the jet (their void
/// differs from the k-models'), the level upstream of the breaking at 0.468 s (mixing length's
/// the lowest) and at 0.531 s (the non-linear model's above the other k-models').
fn d18_claims(d18: &[Record]) -> (String, Vec<Check>) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn breaking_time_is_the_first_pocket_that_holds() {
        // outputs every 4 ms to 0.6 s; a pocket of 20 mm^2 from 0.14 to 0.2 s (closes within
        // the hold), one of 10 mm^2 held from 0.22 s (too small), the jet's 400 mm^2 from 0.332 s
        // with one output in ten missing it
        let times: Vec<f64> = (0..=150).map(|i| i as f64 * 0.004).collect();
        let cavity: Vec<f64> = times
            .iter()
            .enumerate()
            .map(|(i, &t)| match t {
                t if (0.14 - 1e-9..=0.2 + 1e-9).contains(&t) => 20e-6,
                t if t >= 0.332 - 1e-9 && i % 10 == 5 => 0.0,
                t if t >= 0.332 - 1e-9 => 400e-6,
                t if t >= 0.22 - 1e-9 => 10e-6,
                _ => 0.0,
            })
            .collect();
        let b = breaking_time(&times, &cavity).unwrap();
        assert!((b - 0.332).abs() < 1e-9, "breaking at {b}");
        // the first pocket held past the hold counts
        let long: Vec<f64> =
            times.iter().zip(&cavity).map(|(&t, &a)| if (0.14..0.23).contains(&t) { 20e-6 } else { a }).collect();
        assert!((breaking_time(&times, &long).unwrap() - 0.14).abs() < 1e-9);
        // the jet's cavity missing at two outputs in ten does not hold
        let sparse: Vec<f64> = times
            .iter()
            .enumerate()
            .map(|(i, &t)| if t >= 0.332 - 1e-9 && i % 5 == 0 { 0.0 } else { cavity[i] })
            .collect();
        assert_eq!(breaking_time(&times, &sparse), None);
        // a pocket the run ends inside cannot be confirmed
        let end = times.iter().position(|&t| t > 0.4).unwrap();
        assert_eq!(breaking_time(&times[..end], &cavity[..end]), None);
        assert_eq!(breaking_time(&[], &[]), None);
    }
}
