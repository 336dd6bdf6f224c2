//! Measures of the two-phase cases (docs/physics.md section 7): two layers at rest, and the
//! growth rate of the Rayleigh-Taylor instability against linear theory.

use super::experiment::{self, Profile};
use super::report::integrity;
use super::{align, splash_heights, Check, Kind, Made, Measures, Record, Role, SPLASH_TIMES};
use crate::case::Case;
use crate::cpu::CpuSolver;
use crate::geometry::{Particles, FLUID, OUT};
use crate::phase::{AIR, WATER};
use std::fmt::Write;

/// Two layers at rest (cases/two_layers.toml) after the case's time.
#[derive(Clone, Copy, Debug)]
pub struct TwoLayers {
    /// the largest speed of either phase over sqrt(g h), h the water's depth
    pub speed: f64,
    /// the mean |p - p_exact| of the water particles 2 h or more below the interface, over
    /// rho_w g h
    pub water_pressure: f64,
    /// the mean |p - p_exact| of the air particles 2 h or more from the interface and the lid,
    /// over rho_a g (H - h), the air column's own weight
    pub air_pressure: f64,
    /// particles more than 2 dr on the other phase's side of the interface, or out of the domain
    pub crossed: usize,
}

/// [`TwoLayers`] of a state of a case of one water block under one air block reaching the lid:
/// p_exact = rho_a g (H - y) in the air and rho_a g (H - h) + rho_w g (h - y) in the water,
/// h the water block's top, H the air block's.
pub fn two_layers(case: &Case, ps: &Particles) -> TwoLayers {
    let g = case.fluid.gravity_m_s2[1].abs();
    let top = |phase| case.fluid_block.iter().filter(|b| b.phase == phase).map(|b| b.max_m[1]).fold(f64::MIN, f64::max);
    let (h, lid) = (top(crate::case::Phase::Water), top(crate::case::Phase::Air));
    let rho_w = case.fluid.rho0_kg_m3;
    let rho_a = case.air.as_ref().map_or(0.0, |a| a.rho0_kg_m3);
    let (sm, dr) = (case.h(), case.numerics.dr_m);
    let (mut umax, mut ew, mut nw, mut ea, mut na, mut crossed) = (0f64, 0f64, 0usize, 0f64, 0usize, 0usize);
    for i in 0..ps.len() {
        if ps.kind[i] == OUT {
            crossed += 1;
        }
        if ps.kind[i] != FLUID {
            continue;
        }
        let y = ps.pos[i][1] as f64;
        let p = ps.p[i] as f64;
        umax = umax.max((ps.vel[i][0] as f64).hypot(ps.vel[i][1] as f64));
        match ps.phase[i] {
            WATER => {
                crossed += (y > h + 2.0 * dr) as usize;
                if y < h - 2.0 * sm {
                    ew += (p - rho_a * g * (lid - h) - rho_w * g * (h - y)).abs();
                    nw += 1;
                }
            }
            _ => {
                crossed += (y < h - 2.0 * dr) as usize;
                if y > h + 2.0 * sm && y < lid - 2.0 * sm {
                    ea += (p - rho_a * g * (lid - y)).abs();
                    na += 1;
                }
            }
        }
    }
    TwoLayers {
        speed: umax / (g * h).sqrt(),
        water_pressure: ew / nw.max(1) as f64 / (rho_w * g * h),
        air_pressure: ea / na.max(1) as f64 / (rho_a * g * (lid - h)),
        crossed,
    }
}

/// The Rayleigh-Taylor case's linear theory: (the viscous growth rate, the inviscid one) in
/// 1/s, for the heavy fluid (the case's `[fluid]`) over the light (`[air]`), each `depth` deep,
/// one wavelength across the periodic domain, equal kinematic viscosities nu:
/// n = sqrt(A g k tanh(k d) + nu^2 k^4) - nu k^2 (the approximation of Duff, Harlow & Hirt 1962,
/// Phys. Fluids 5:417, to Chandrasekhar's dispersion relation for equal kinematic viscosities),
/// A = (rho_h - rho_l) / (rho_h + rho_l), k = 2 pi / L.
pub fn rayleigh_taylor_theory(case: &Case, depth: f64) -> (f64, f64) {
    let (rh, rl) = (case.fluid.rho0_kg_m3, case.air.as_ref().map_or(0.0, |a| a.rho0_kg_m3));
    let a = (rh - rl) / (rh + rl);
    let g = case.fluid.gravity_m_s2[1].abs();
    let k = 2.0 * std::f64::consts::PI / (case.domain.max_m[0] - case.domain.min_m[0]);
    let nu = case.fluid.nu0_m2_s;
    let inviscid = a * g * k * (k * depth).tanh();
    ((inviscid + nu * nu * k.powi(4)).sqrt() - nu * k * k, inviscid.sqrt())
}

/// The interface's displacement a of the mode cos(k x) about the height y0, from the volumes
/// that crossed it: a = (2 / L) [sum of the light fluid above y0 - sum of the heavy below]
/// of V cos(k x), V = dr^2 (a particle's area). For an interface y0 + a cos(k x) this is a.
pub fn mode_amplitude(ps: &Particles, y0: f64, k: f64, width: f64, dr: f64) -> f64 {
    let mut s = 0.0;
    for i in 0..ps.len() {
        if ps.kind[i] != FLUID {
            continue;
        }
        let (x, y) = (ps.pos[i][0] as f64, ps.pos[i][1] as f64);
        if ps.phase[i] == AIR && y > y0 {
            s += (k * x).cos();
        } else if ps.phase[i] == WATER && y < y0 {
            s -= (k * x).cos();
        }
    }
    2.0 / width * s * dr * dr
}

/// The growth of the interface's mode cos(k x) since the start, from the fluid's displacements:
/// the least-squares fit of the linear mode's vertical displacement,
/// xi_y = da cos(k x0) e^(-k |y0_i - y0|), to every fluid particle's y - y_i0 (x0, y0_i its
/// start; y0 the interface's mean height). Smooth where the volumes crossing y0
/// ([`mode_amplitude`]) move by whole particles.
pub fn mode_growth(ps: &Particles, y0: f64, k: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..ps.len() {
        if ps.kind[i] != FLUID {
            continue;
        }
        let [x0, yi0] = [ps.pos0[i][0] as f64, ps.pos0[i][1] as f64];
        let shape = (k * x0).cos() * (-k * (yi0 - y0).abs()).exp();
        num += (ps.pos[i][1] as f64 - yi0) * shape;
        den += shape * shape;
    }
    num / den
}

/// The growth rate of a sampled growth da(t) of the amplitude: the n of the least-squares fit
/// da(t) = C e^(n t) + D e^(-n t) + E (the growing and the decaying mode of the linear stage,
/// which absorb the start from rest; E the start's amplitude less), over the samples given.
pub fn growth_rate(samples: &[(f64, f64)]) -> f64 {
    let residual = |n: f64| -> f64 {
        // normal equations of (C, D, E)
        let mut m = [[0.0f64; 3]; 3];
        let mut r = [0.0f64; 3];
        for &(t, a) in samples {
            let f = [(n * t).exp(), (-n * t).exp(), 1.0];
            for i in 0..3 {
                for j in 0..3 {
                    m[i][j] += f[i] * f[j];
                }
                r[i] += f[i] * a;
            }
        }
        let c = solve3(m, r);
        samples.iter().map(|&(t, a)| (c[0] * (n * t).exp() + c[1] * (-n * t).exp() + c[2] - a).powi(2)).sum()
    };
    // a scan, then golden-section refinement around the best
    let (mut best, mut lo) = (f64::MAX, 0.1);
    let mut n = 0.1;
    while n < 100.0 {
        let r = residual(n);
        if r < best {
            best = r;
            lo = n;
        }
        n *= 1.02;
    }
    let (mut a, mut b) = (lo / 1.02, lo * 1.02);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, d) = (b - phi * (b - a), a + phi * (b - a));
        if residual(c) < residual(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// The solution of a 3 x 3 system (Cramer's rule).
fn solve3(m: [[f64; 3]; 3], r: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    let mut x = [0.0; 3];
    for (c, xc) in x.iter_mut().enumerate() {
        let mut mc = m;
        for row in 0..3 {
            mc[row][c] = r[row];
        }
        *xc = det(mc) / d;
    }
    x
}

/// A Rayleigh-Taylor run on the CPU path: the amplitude a0 + da every `every` seconds to the
/// case's end (a0 the lattice's, [`mode_amplitude`] at the start; da [`mode_growth`]), and the
/// growth rate fitted to da over the linear stage, while k a < 0.5.
#[derive(Clone, Debug)]
pub struct RayleighTaylor {
    /// (t, a)
    pub samples: Vec<(f64, f64)>,
    pub fitted: Vec<(f64, f64)>,
    pub growth: f64,
    pub theory: f64,
    pub inviscid: f64,
    pub escaped: usize,
}

pub fn rayleigh_taylor(case: &Case, every: f64) -> RayleighTaylor {
    let mut s = CpuSolver::new(case);
    let mode = RtMode::of(case);
    let a0 = mode.start(&s.ps);
    let mut samples = vec![(0.0, a0)];
    let steps = (case.case.t_end_s / every).round() as usize;
    for i in 1..=steps {
        let t = i as f64 * every;
        s.run_to(t);
        samples.push((t, mode.at(&s.ps, a0)));
    }
    let (fitted, growth) = mode.fit(&samples);
    let (theory, inviscid) = rayleigh_taylor_theory(case, mode.depth);
    RayleighTaylor { samples, fitted, growth, theory, inviscid, escaped: s.escaped }
}

/// The Rayleigh-Taylor case's interface mode: its mean height y0, the wavenumber k = 2 pi / L
/// of one wavelength across the periodic domain, L, the spacing, and the layers' depth.
#[derive(Clone, Copy, Debug)]
pub struct RtMode {
    pub y0: f64,
    pub k: f64,
    pub width: f64,
    pub dr: f64,
    pub depth: f64,
}

impl RtMode {
    pub fn of(case: &Case) -> RtMode {
        let width = case.domain.max_m[0] - case.domain.min_m[0];
        let k = 2.0 * std::f64::consts::PI / width;
        // the interface's mean height: the light fluid's top of the lattice's bounding box less
        // the displacement, i.e. the middle of the two blocks' vertical overlap
        let light_top = case.fluid_block.iter().filter(|b| b.phase == crate::case::Phase::Air).map(|b| b.max_m[1]);
        let heavy_bottom = case.fluid_block.iter().filter(|b| b.phase == crate::case::Phase::Water).map(|b| b.min_m[1]);
        let y0 = 0.5 * (light_top.fold(f64::MIN, f64::max) + heavy_bottom.fold(f64::MAX, f64::min));
        let depth = y0 - case.fluid_block.iter().map(|b| b.min_m[1]).fold(f64::MAX, f64::min);
        RtMode { y0, k, width, dr: case.numerics.dr_m, depth }
    }

    /// The start's amplitude a0 ([`mode_amplitude`] of the lattice).
    pub fn start(&self, ps: &Particles) -> f64 {
        mode_amplitude(ps, self.y0, self.k, self.width, self.dr)
    }

    /// The amplitude of a later state: a0 + [`mode_growth`].
    pub fn at(&self, ps: &Particles, a0: f64) -> f64 {
        a0 + mode_growth(ps, self.y0, self.k)
    }

    /// The samples (t, a) of the linear stage (from the start while k a < 0.5) and the growth
    /// rate fitted to their growth a - a0 (NaN with fewer than five).
    pub fn fit(&self, samples: &[(f64, f64)]) -> (Vec<(f64, f64)>, f64) {
        let a0 = samples.first().map_or(0.0, |s| s.1);
        let fitted: Vec<(f64, f64)> = samples.iter().copied().take_while(|&(_, a)| self.k * a.abs() < 0.5).collect();
        let da: Vec<(f64, f64)> = fitted.iter().map(|&(t, a)| (t, a - a0)).collect();
        let growth = if fitted.len() >= 5 { growth_rate(&da) } else { f64::NAN };
        (fitted, growth)
    }
}

/// The dry dam break's column at the left wall: the highest water within `band` (m) of the
/// wall at `x_wall`, None where there is none.
pub fn column_height(ps: &Particles, x_wall: f64, band: f64) -> Option<f64> {
    (0..ps.len())
        .filter(|&i| ps.is_water(i) && (ps.pos[i][0] as f64) < x_wall + band)
        .map(|i| ps.pos[i][1] as f64)
        .reduce(f64::max)
}

/// The band of the dam break's column: the highest water within it of the left wall (m).
pub const COLUMN_BAND_M: f64 = 0.02;

/// The two-layer case's tolerances after 1 s, wide of what was measured (tests/two_phase.rs at
/// 2 cm: 0.069 sqrt(g h), 0.72 % and 11.5 %): they catch an interface that mixes or a phase that
/// pushes the other. The targets are the goals the case is held to.
pub const LAYERS_SPEED_TOLERANCE: f64 = 0.15;
pub const LAYERS_WATER_PRESSURE_TOLERANCE: f64 = 0.015;
pub const LAYERS_AIR_PRESSURE_TOLERANCE: f64 = 0.25;
pub const LAYERS_SPEED_TARGET: f64 = 1e-3;
pub const LAYERS_PRESSURE_TARGET: f64 = 0.01;

/// The band behind the experiment's toe over which the bore body's height is compared (m):
/// from 15 to 3 cm behind it, in columns 1 cm wide.
pub const BODY_BAND_M: [f64; 2] = [0.15, 0.03];

/// The bore body's height against the experiment's behind its toe, at a run's `shift`: for each
/// experimental time whose band lies past x = 0.45 m, the mean over the band's 1 cm columns of
/// the run's highest outer-outline point less the experiment's highest point; (per time, the
/// mean over the times that have one). None at a time whose band does not lie past the gate or
/// where the run has no surface.
pub fn bore_body(rec: &Record, profiles: &[Profile], shift: f64, layer_depth: f64) -> (Vec<Option<f64>>, Option<f64>) {
    let per: Vec<Option<f64>> = profiles
        .iter()
        .map(|p| {
            let toe = experiment::toe(p, layer_depth)?;
            let (x0, x1) = (toe - BODY_BAND_M[0], toe - BODY_BAND_M[1]);
            if x0 < 0.45 {
                return None;
            }
            let s = rec.surface_at(align::shifted(p.t, shift))?;
            let outer: Vec<[f64; 2]> =
                s.points.iter().zip(&s.outer).filter(|(_, o)| **o).map(|(q, _)| [q[0] as f64, q[1] as f64]).collect();
            let exp = experiment::resample(&p.points, 0.002);
            let top = |pts: &[[f64; 2]], xc: f64| {
                pts.iter().filter(|q| (q[0] - xc).abs() <= 0.005).map(|q| q[1]).reduce(f64::max)
            };
            let n = ((x1 - x0) / 0.01).round() as usize;
            let diffs: Vec<f64> = (0..n)
                .filter_map(|i| {
                    let xc = x0 + (i as f64 + 0.5) * 0.01;
                    Some(top(&outer, xc)? - top(&exp, xc)?)
                })
                .collect();
            (!diffs.is_empty()).then(|| diffs.iter().sum::<f64>() / diffs.len() as f64)
        })
        .collect();
    let some: Vec<f64> = per.iter().flatten().copied().collect();
    let mean = (!some.is_empty()).then(|| some.iter().sum::<f64>() / some.len() as f64);
    (per, mean)
}

/// The two-phase suite's section and its checks (docs/validation.md "Water and air").
pub fn two_phase_section(made: &Made, profiles: &[Profile]) -> (String, Vec<Check>) {
    let mut md = String::from("## Water and air\n\nThe two-phase model of docs/physics.md section 7.\n\n");
    let mut checks = vec![];
    for rec in made.of(Role::TwoLayers) {
        let item = rec.label.clone();
        checks.extend(integrity(&rec, &item));
        let m = |name: &str| rec.measure(name).unwrap_or(f64::NAN);
        let (u, pw, pa, crossed) = (m("speed"), m("water pressure"), m("air pressure"), m("crossed"));
        let _ = writeln!(
            md,
            "### Two layers at rest\n\ncases/two_layers.toml (0.2 m of water under 0.2 m of air in a closed tank) at dr = \
             {:.0} mm after {:.1} s: the largest speed of either phase over sqrt(g h), the mean pressure error of the \
             water (2 h or more below the interface, over rho_w g h) and of the air (2 h or more from the interface \
             and the lid, over its own column's weight rho_a g (H - h)), and the particles more than 2 dr on the other \
             phase's side or out of the domain.\n\n\
             | largest speed / sqrt(g h) | water pressure error (%) | air pressure error (%) | crossed | wall time (s) |\n\
             |---|---|---|---|---|\n\
             | {u:.3e} | {:.2} | {:.1} | {crossed:.0} | {:.0} |\n",
            rec.dr_m * 1e3,
            rec.times.last().copied().unwrap_or(0.0),
            100.0 * pw,
            100.0 * pa,
            rec.wall_time_s
        );
        checks.push(Check::new(&item, "particles that crossed the interface", crossed, "", Some(0.0), Kind::Tolerance));
        for (kind, lu, lw, la) in [
            (Kind::Tolerance, LAYERS_SPEED_TOLERANCE, LAYERS_WATER_PRESSURE_TOLERANCE, LAYERS_AIR_PRESSURE_TOLERANCE),
            (Kind::Target, LAYERS_SPEED_TARGET, LAYERS_PRESSURE_TARGET, LAYERS_PRESSURE_TARGET),
        ] {
            checks.push(Check::new(&item, "max |u| / sqrt(g h) after 1 s", u, "", Some(lu), kind));
            checks.push(Check::new(&item, "water pressure error after 1 s", 100.0 * pw, "%", Some(100.0 * lw), kind));
            checks.push(Check::new(&item, "air pressure error after 1 s", 100.0 * pa, "%", Some(100.0 * la), kind));
        }
    }
    for rec in made.of(Role::RayleighTaylor) {
        let item = rec.label.clone();
        checks.extend(integrity(&rec, &item));
        let case =
            super::shipped("rayleigh_taylor", &crate::case::Overrides { dr_m: Some(rec.dr_m), ..Default::default() });
        let mode = RtMode::of(&case);
        let samples: Vec<(f64, f64)> = rec
            .curves
            .iter()
            .find(|c| c.0 == "amplitude")
            .map_or(vec![], |c| c.1.iter().map(|p| (p[0], p[1])).collect());
        let (fitted, growth) = mode.fit(&samples);
        let (theory, inviscid) = rayleigh_taylor_theory(&case, mode.depth);
        let off = 100.0 * (growth / theory - 1.0);
        let _ = writeln!(
            md,
            "### The Rayleigh-Taylor instability\n\ncases/rayleigh_taylor.toml (1800 over 1000 kg/m^3, one wavelength \
             of 0.2 m across a periodic channel, the interface displaced by 5 mm) at dr = {:.0} mm: the growth rate of \
             the interface's mode, fitted over the linear stage (k a < 0.5: {} outputs of {} to t = {:.3} s), \
             against linear theory for equal kinematic viscosities (Duff, Harlow & Hirt 1962).\n\n\
             | growth (1/s) | linear theory (1/s) | inviscid (1/s) | difference | wall time (s) |\n\
             |---|---|---|---|---|\n\
             | {growth:.3} | {theory:.3} | {inviscid:.3} | {off:+.1} % | {:.0} |\n",
            rec.dr_m * 1e3,
            fitted.len(),
            samples.len(),
            fitted.last().map_or(0.0, |f| f.0),
            rec.wall_time_s
        );
        let mut c = Check::new(&item, "|growth / linear theory - 1|", off.abs(), "%", Some(10.0), Kind::Target);
        c.at_least = false;
        checks.push(c);
    }
    dam_break(made, &mut md, &mut checks);
    gate_pairs(made, profiles, &mut md, &mut checks);
    (md, checks)
}

/// The dry dam break with and without air: the front and the column at the left wall.
fn dam_break(made: &Made, md: &mut String, checks: &mut Vec<Check>) {
    let runs = made.of(Role::DamBreak);
    let (Some(one), Some(two)) =
        (runs.iter().find(|r| r.case == "dam_break_dry"), runs.iter().find(|r| r.case == "dam_break_dry_air"))
    else {
        return;
    };
    for rec in [one, two] {
        checks.extend(integrity(rec, &rec.label));
    }
    let column = |rec: &Record, t: f64| {
        rec.curves
            .iter()
            .find(|c| c.0 == "column")
            .and_then(|c| c.1.iter().find(|p| (p[0] - t).abs() < 1e-9))
            .map(|p| p[1])
    };
    let m = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.3}"));
    let _ = writeln!(
        md,
        "### The dry dam break under air\n\ncases/dam_break_dry_air.toml against cases/dam_break_dry.toml (a water \
         column 0.3 m wide and 0.6 m high at the left of a tank 1.6 m long; under air up to a lid at 0.9 m, as \
         Colagrossi & Landrini 2003 ran it) at dr = {:.0} mm: the front (the water's furthest point along the bed) \
         and the column at the left wall (the highest water within {:.0} cm of it), in m.\n\n\
         | t (s) | front, water alone | front, under air | column, water alone | column, under air |\n\
         |---|---|---|---|---|",
        one.dr_m * 1e3,
        100.0 * COLUMN_BAND_M
    );
    for &t in &[0.1, 0.2, 0.3, 0.35, 0.4, 0.5] {
        let _ = writeln!(
            md,
            "| {t:.2} | {} | {} | {} | {} |",
            m(one.front_at(t)),
            m(two.front_at(t)),
            m(column(one, t)),
            m(column(two, t))
        );
        if let (Some(a), Some(b)) = (one.front_at(t), two.front_at(t)) {
            let q = format!("front at {t:.2} s, under air less alone");
            checks.push(Check::new("dam break", &q, b - a, "m", None, Kind::Info));
        }
    }
    let _ = writeln!(
        md,
        "\nParticles that left the domain: {} alone, {} under air. Wall time {:.0} s and {:.0} s.\n",
        one.escaped.unwrap_or(0),
        two.escaped.unwrap_or(0),
        one.wall_time_s,
        two.wall_time_s
    );
}

/// One gate run's figures: aligned E (paper's shift), Delta*, E at it, E outer at it, the
/// splash-up, the bore body, the breaking, the air under the water, the upstream level.
struct GateRow {
    rec: Record,
    e_equal: Option<f64>,
    e_paper: Option<f64>,
    shift: Option<f64>,
    e_best: Option<f64>,
    e_outer: Option<f64>,
    splash: Vec<Option<f64>>,
    body: Option<f64>,
    m: Measures,
}

impl GateRow {
    fn of(rec: Record, profiles: &[Profile]) -> GateRow {
        let a = align::align(&rec, profiles);
        let body = a.best.shift.and_then(|s| bore_body(&rec, profiles, s, 0.038).1);
        GateRow {
            e_equal: a.equal.mean_e(),
            e_paper: a.paper.mean_e(),
            shift: a.best.shift,
            e_best: a.best.mean_e(),
            e_outer: a.best.mean_e_outer(),
            splash: splash_heights(Some(&rec), profiles),
            body,
            m: Measures::of(&rec),
            rec,
        }
    }
}

/// The gate case with and without its air, per closure and spacing, with the round-off spread,
/// the targets and the cost.
fn gate_pairs(made: &Made, profiles: &[Profile], md: &mut String, checks: &mut Vec<Check>) {
    let gate: Vec<GateRow> = made.of(Role::AirGate).into_iter().map(|r| GateRow::of(r, profiles)).collect();
    let roundoff: Vec<GateRow> = made.of(Role::AirRoundoff).into_iter().map(|r| GateRow::of(r, profiles)).collect();
    if gate.is_empty() {
        return;
    }
    let exp_splash = splash_heights(None, profiles);
    let cm = |v: Option<f64>| v.map_or("-".into(), |v| format!("{:.2}", 100.0 * v));
    let splash = |v: &[Option<f64>]| {
        v.iter().map(|h| h.map_or("-".into(), |h| format!("{:.1}", 100.0 * h))).collect::<Vec<_>>().join(" / ")
    };
    let _ = writeln!(
        md,
        "### The gate case with its air\n\ncases/janosi_d38_air.toml (the gate case's tank closed by a lid at 0.3 m, \
         filled with air above the water) beside cases/janosi_d38.toml. E: the mean distance of the surface to the \
         experiment's (docs/validation.md) at equal times, at the paper's alignment (43 ms) and at the run's best \
         shift Delta*, and at Delta* with the outer outline alone (no drops, no enclosed air); the splash-up (the \
         highest point of the outer outline past x = 0.68 m at {:?} s, the experiment's {} cm); the bore body (the \
         run's highest surface less the experiment's, 15 to 3 cm behind its toe, at Delta*, mean over the times); \
         the breaking time, the air under the water at 0.343-0.468 s and the upstream level, as the full report \
         takes them.\n\n\
         | case | closure | dr (mm) | particles | steps | E equal (cm) | E aligned (cm) | Delta* (ms) | E at Delta* (cm) | outer E at Delta* (cm) | splash-up (cm) | bore body (cm) | breaking (s) | air under water (cm^2) | upstream level (cm) | wall time (s) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        SPLASH_TIMES,
        splash(&exp_splash)
    );
    for g in gate.iter().chain(&roundoff) {
        checks.extend(integrity(&g.rec, &g.rec.label));
        if !g.rec.ok() {
            let _ = writeln!(md, "| {} | {} | {} | {} |", g.rec.label, g.rec.closure, g.rec.dr_m * 1e3, g.rec.status);
            continue;
        }
        let _ = writeln!(
            md,
            "| {} | {} | {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0} |",
            g.rec.case,
            g.rec.closure,
            g.rec.dr_m * 1e3,
            if g.rec.label.ends_with("cells4x1") { " (cells 4 x 1)" } else { "" },
            g.rec.particles,
            g.rec.steps,
            cm(g.e_equal),
            cm(g.e_paper),
            g.shift.map_or("-".into(), |s| format!("{:.0}", 1e3 * s)),
            cm(g.e_best),
            cm(g.e_outer),
            splash(&g.splash),
            cm(g.body),
            g.m.breaking_s.map_or("-".into(), |t| format!("{t:.3}")),
            g.m.air_m2.map_or("-".into(), |a| format!("{:.1}", a * 1e4)),
            cm(g.m.level_m),
            g.rec.wall_time_s
        );
    }
    // the round-off spread of the aligned E at the round-off spacing: each case's 2 x 2 run
    // against its 4 x 1 run, the larger of the two cases' per closure
    let find = |rows: &[GateRow], case: &str, closure: &str, dr: f64| -> Option<usize> {
        rows.iter().position(|g| g.rec.case == case && g.rec.closure == closure && (g.rec.dr_m - dr).abs() < 1e-12)
    };
    let _ = writeln!(
        md,
        "\nWith the air against without it: the aligned E (air less water alone; the target: below by more \
         than the round-off spread, the larger of the two cases' |E(2 x 2) - E(4 x 1)| at {} mm), the splash-up \
         against the experiment's (the target: within 1 cm at each time), and the cost per particle-step (wall \
         time over particles x steps; the runs shared this machine with other work, so it is a rough ratio; \
         `remous bench` times the step itself).\n\n\
         | closure | dr (mm) | aligned E, air less alone (cm) | round-off spread (cm) | Delta*, air less alone (ms) | splash-up less the experiment's (cm) | bore body, air less alone (cm) | cost per particle-step, air over alone |\n\
         |---|---|---|---|---|---|---|---|",
        roundoff.first().map_or(f64::NAN, |g| g.rec.dr_m * 1e3)
    );
    for air in gate.iter().filter(|g| g.rec.case == "janosi_d38_air") {
        let (closure, dr) = (air.rec.closure.as_str(), air.rec.dr_m);
        let Some(one) = find(&gate, "janosi_d38", closure, dr).map(|i| &gate[i]) else { continue };
        if !(air.rec.ok() && one.rec.ok()) {
            continue;
        }
        let spread_of = |case: &str| -> Option<f64> {
            let (a, b) = (
                find(&gate, case, closure, roundoff.first()?.rec.dr_m)?,
                find(&roundoff, case, closure, roundoff.first()?.rec.dr_m)?,
            );
            Some((gate[a].e_paper? - roundoff[b].e_paper?).abs())
        };
        let spread = match (spread_of("janosi_d38"), spread_of("janosi_d38_air")) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        let gain = match (air.e_paper, one.e_paper) {
            (Some(a), Some(b)) => Some(a - b),
            _ => None,
        };
        let splash_off: Vec<Option<f64>> =
            air.splash.iter().zip(&exp_splash).map(|(s, e)| Some(s.as_ref()? - e.as_ref()?)).collect();
        let per = |g: &GateRow| g.rec.wall_time_s / (g.rec.particles as f64 * g.rec.steps as f64);
        let cost = per(air) / per(one);
        let body = match (air.body, one.body) {
            (Some(a), Some(b)) => Some(a - b),
            _ => None,
        };
        let _ = writeln!(
            md,
            "| {closure} | {} | {} | {} | {} | {} | {} | {cost:.2} |",
            dr * 1e3,
            gain.map_or("-".into(), |g| format!("{:+.2}", 100.0 * g)),
            cm(spread),
            match (air.shift, one.shift) {
                (Some(a), Some(b)) => format!("{:+.0}", 1e3 * (a - b)),
                _ => "-".into(),
            },
            splash_off
                .iter()
                .map(|d| d.map_or("-".into(), |d| format!("{:+.1}", 100.0 * d)))
                .collect::<Vec<_>>()
                .join(" / "),
            body.map_or("-".into(), |b| format!("{:+.2}", 100.0 * b)),
        );
        let item = format!("{closure} at {} mm", dr * 1e3);
        if let (Some(g), Some(s)) = (gain, spread) {
            // met when the air's E is below the single phase's by more than the spread
            checks.push(Check::new(
                &item,
                "aligned E with air less alone, plus the round-off spread",
                100.0 * (g + s),
                "cm",
                Some(0.0),
                Kind::Target,
            ));
        }
        for (t, d) in SPLASH_TIMES.iter().zip(&splash_off) {
            if let Some(d) = d {
                checks.push(Check::new(
                    &item,
                    &format!("|splash-up - experiment| at {t} s, with air"),
                    100.0 * d.abs(),
                    "cm",
                    Some(1.0),
                    Kind::Target,
                ));
            }
        }
        // reported, not held: the runs' wall times share the machine with other work; the target
        // (1.5) is `remous bench`'s, which times the steps side by side (docs/validation.md)
        checks.push(Check::new(
            &item,
            "cost per particle-step, air over alone (wall times of a shared machine)",
            cost,
            "",
            None,
            Kind::Info,
        ));
        if let (Some(a), Some(b)) = (air.shift, one.shift) {
            checks.push(Check::new(&item, "Delta*, air less alone", 1e3 * (a - b), "ms", None, Kind::Info));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run whose outer outline is the experiment's profile raised by 1 cm stands 1 cm above it
    /// at every time whose band lies past the gate; points off the outer outline do not count.
    #[test]
    fn the_bore_body_of_a_raised_profile_is_its_rise() {
        use crate::validate::SurfaceAt;
        let profiles = experiment::janosi_d38();
        let shift = 0.04;
        let mut rec = Record::default();
        for p in &profiles {
            let pts = experiment::resample(&p.points, 0.002);
            let mut points: Vec<[f32; 2]> = pts.iter().map(|q| [q[0] as f32, (q[1] + 0.01) as f32]).collect();
            let mut outer = vec![true; points.len()];
            // a drop high above, inside the outline: not on it
            points.push([0.8, 0.5]);
            outer.push(false);
            rec.surfaces.push(SurfaceAt { t: align::shifted(p.t, shift), points, outer });
        }
        let (per, mean) = bore_body(&rec, &profiles, shift, 0.038);
        let some: Vec<f64> = per.iter().flatten().copied().collect();
        assert!(some.len() >= 4, "{per:?}");
        for d in &some {
            assert!((d - 0.01).abs() < 1e-6, "{per:?}");
        }
        assert!((mean.unwrap() - 0.01).abs() < 1e-6);
        // at another shift there is no surface to read
        assert!(bore_body(&rec, &profiles, 0.0, 0.038).1.is_none());
    }

    #[test]
    fn the_column_is_the_highest_water_by_the_wall() {
        let mut ps = Particles::default();
        for (x, y, phase) in [(0.005, 0.3, WATER), (0.015, 0.5, WATER), (0.025, 0.9, WATER), (0.01, 0.8, AIR)] {
            ps.pos.push([x, y]);
            ps.kind.push(FLUID);
            ps.phase.push(phase);
        }
        assert_eq!(column_height(&ps, 0.0, 0.02), Some(0.5f32 as f64));
        assert_eq!(column_height(&ps, -0.1, 0.02), None);
    }

    /// The suite's gate runs are examples/two_phase_gate.rs's (the same labels, cases and
    /// output times, so that either's records serve the other), with the round-off at 4 mm.
    #[test]
    fn the_suite_plans_the_examples_gate_runs() {
        use crate::case::ClosureKind;
        use crate::validate::{suite_runs, Plan, Suite};
        let runs = suite_runs(&Plan::of(Suite::TwoPhase), Suite::TwoPhase, &[ClosureKind::Laminar]);
        let labels: Vec<&str> = runs.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "two-layers",
                "rayleigh-taylor-5mm",
                "dam-break-dry",
                "dam-break-dry-air",
                "janosi-d38-laminar-4mm",
                "janosi-d38-laminar-4mm-cells4x1",
                "janosi-d38-air-laminar-4mm",
                "janosi-d38-air-laminar-4mm-cells4x1",
                "janosi-d38-laminar-2mm",
                "janosi-d38-air-laminar-2mm",
            ]
        );
        let air = runs.iter().find(|p| p.label == "janosi-d38-air-laminar-2mm").unwrap();
        assert!(air.case.two_phase() && air.case.numerics.dr_m == 0.002);
        let keep = align::window_times(&experiment::janosi_d38().iter().map(|p| p.t).collect::<Vec<_>>());
        assert_eq!(air.keep, keep);
        assert_eq!(air.times, crate::validate::gate_times(&keep, air.case.case.t_end_s));
        let cells = runs.iter().find(|p| p.label.ends_with("air-laminar-4mm-cells4x1")).unwrap();
        assert_eq!((cells.case.numerics.cell_reach, cells.case.numerics.reach_y()), (4, 1));
    }

    #[test]
    fn growth_rate_recovers_two_modes() {
        let samples: Vec<(f64, f64)> = (0..40)
            .map(|i| i as f64 * 0.01)
            .map(|t| (t, 0.3 * (7.0 * t).exp() + 0.7 * (-7.0 * t).exp() - 1.0))
            .collect();
        let n = growth_rate(&samples);
        assert!((n - 7.0).abs() < 1e-3, "{n}");
    }
}
