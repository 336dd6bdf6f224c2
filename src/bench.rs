//! `remous bench`: cost per step of a case on a backend, after a warm-up.

use crate::backend::Backend;
use crate::case::{Case, ClosureKind};
use crate::engine::Engine;
use crate::error::RunError;
use std::time::Instant;

#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchRow {
    pub case: String,
    pub backend: Backend,
    pub adapter: String,
    pub closure: String,
    pub kernel: String,
    pub integrator: String,
    /// numerics.cell_reach: cells of R / cell_reach.
    pub cell_reach: u32,
    /// Cells per support along y (numerics.cell_reach_y, else cell_reach).
    pub cell_reach_y: u32,
    pub particles: usize,
    /// Two phases: the fluid particles of the air (the others of `particles` are water and walls).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_particles: Option<usize>,
    pub steps: u64,
    pub ms_per_step: f64,
    pub particle_steps_per_second: f64,
    pub bytes_per_particle: f64,
    /// ms per step relative to laminar on the same backend: `remous bench` times a laminar row
    /// just before each other row for it (else the table's laminar row); with repeats, the
    /// median of the rounds' ratios, each round timing every row once.
    pub cost_vs_laminar: Option<f64>,
    /// Rounds timed (`--repeat`); ms_per_step is their median.
    pub repeats: usize,
    /// ms per step of every round, in the order run.
    pub ms_per_step_rounds: Vec<f64>,
    /// (pass, ms per step): timestamp queries on the GPU (empty where the adapter has none), the
    /// wall clock around each pass on the CPU.
    pub passes: Vec<(String, f64)>,
    /// CPU path: (neighbour pass, flop per step) as cpu::work counts them from the source, the
    /// median over the profiled steps; with `peak_gflops` the achieved fraction of the peak.
    pub pass_flops: Vec<(String, f64)>,
    /// The machine's f32 peak (cpu::work::peak_gflops) on the CPU path.
    pub peak_gflops: Option<f64>,
}

/// Profiled steps (timestamps, or on the CPU the wall clock, around every pass) after the timed
/// ones; each pass reports its median over them.
pub const PROFILE_STEPS: usize = 9;

/// Warm up, then time `steps` steps. Output times do not apply: the run is not capped.
pub fn bench(case: &Case, backend: Backend, steps: u64, warmup: u64) -> Result<BenchRow, RunError> {
    let backend = backend.resolve_for(case, false)?.backend;
    let mut engine = Engine::new(case, backend)?;
    let mut pass_flops = vec![];
    let (ms, bytes, passes) = match &mut engine {
        Engine::Cpu(c) => {
            for _ in 0..warmup {
                c.advance(f64::MAX);
            }
            let t0 = Instant::now();
            for _ in 0..steps {
                c.advance(f64::MAX);
            }
            let ms = t0.elapsed().as_secs_f64() * 1e3 / steps as f64;
            let profiles: Vec<_> = (0..PROFILE_STEPS)
                .map(|_| {
                    c.clock = Some(vec![]);
                    c.flops.clear();
                    c.advance(f64::MAX);
                    (c.clock.take().unwrap_or_default(), std::mem::take(&mut c.flops))
                })
                .collect();
            let (profiles, flops): (Vec<_>, Vec<_>) = profiles.into_iter().unzip();
            pass_flops = pass_medians(&flops);
            let mut passes = pass_medians(&profiles);
            // the wrap is a no-op (timed, but not work) where the domain is not periodic
            if !case.domain.periodic_x {
                passes.retain(|(name, _)| name != "periodic_wrap");
            }
            (ms, c.bytes() as f64 / c.ps.len() as f64, passes)
        }
        Engine::Gpu(g) => {
            g.set_t_out(1e30);
            g.advance_batch(warmup as u32);
            let t0 = Instant::now();
            let mut left = steps;
            while left > 0 {
                let k = left.min(200);
                g.advance_batch(k as u32);
                left -= k;
            }
            let ms = t0.elapsed().as_secs_f64() * 1e3 / steps as f64;
            // one profiled step is as noisy as the machine: the median of PROFILE_STEPS per pass
            let profiles: Vec<_> = (0..PROFILE_STEPS).map_while(|_| g.profile_step()).collect();
            (ms, g.bytes_per_particle(), pass_medians(&profiles))
        }
    };
    let n = engine.particles();
    let air_particles = engine.air_particles();
    Ok(BenchRow {
        case: case.case.name.clone(),
        backend,
        adapter: engine.adapter(),
        closure: case.closure.kind.name().into(),
        kernel: case.numerics.kernel.name().into(),
        integrator: case.numerics.integrator.name().into(),
        cell_reach: case.numerics.cell_reach,
        cell_reach_y: case.numerics.reach_y(),
        particles: n,
        air_particles,
        steps,
        ms_per_step: ms,
        particle_steps_per_second: n as f64 / (ms * 1e-3),
        bytes_per_particle: bytes,
        cost_vs_laminar: None,
        repeats: 1,
        ms_per_step_rounds: vec![ms],
        passes,
        pass_flops,
        peak_gflops: (backend == Backend::Cpu).then(crate::cpu::work::peak_gflops).flatten(),
    })
}

/// Per pass, in the order of the first profiled step (a pass run twice in a step, as forces
/// in the predictor-corrector, listed once): the median over the profiled steps of its ms in a step.
fn pass_medians<S: AsRef<str>>(profiles: &[Vec<(S, f64)>]) -> Vec<(String, f64)> {
    let Some(first) = profiles.first() else { return vec![] };
    let mut names: Vec<&str> = vec![];
    for (name, _) in first {
        if !names.contains(&name.as_ref()) {
            names.push(name.as_ref());
        }
    }
    names
        .iter()
        .map(|name| {
            let ms: Vec<f64> =
                profiles.iter().map(|p| p.iter().filter(|q| q.0.as_ref() == *name).map(|q| q.1).sum()).collect();
            (name.to_string(), median(&ms))
        })
        .collect()
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// `remous bench`'s rounds: every closure on every backend, `repeat` times, each row timed by
/// [`bench()`], then combined ([`combine_rounds`]). With laminar among the closures, each other
/// row's cost relative to laminar comes from a laminar row timed just before it on the same
/// backend (the machine's speed moves in phases longer than a row).
pub fn rounds(
    case: &Case,
    closures: &[ClosureKind],
    backends: &[Backend],
    repeat: u64,
    steps: u64,
    warmup: u64,
) -> Result<Vec<BenchRow>, RunError> {
    let mut rounds = vec![];
    for round in 0..repeat {
        if repeat > 1 {
            eprintln!("round {} of {}", round + 1, repeat);
        }
        let mut rows: Vec<BenchRow> = vec![];
        let paired = closures.contains(&ClosureKind::Laminar);
        let mut lam = case.clone();
        lam.closure.set_kind(ClosureKind::Laminar);
        for &c in closures {
            let mut cc = case.clone();
            cc.closure.set_kind(c);
            for b in backends {
                let reference = if paired && c != ClosureKind::Laminar {
                    Some(bench(&lam, *b, steps, warmup)?.ms_per_step)
                } else {
                    None
                };
                let mut r = bench(&cc, *b, steps, warmup)?;
                r.cost_vs_laminar = reference.map(|l| r.ms_per_step / l);
                rows.push(r);
            }
        }
        rounds.push(rows);
    }
    Ok(combine_rounds(rounds))
}

/// Rounds of the same rows (every round times each row once, so that the rows of one round
/// share the machine's state of that moment) into one table: per row the median ms per step
/// (the pass timings of the round nearest it) and the median of the rounds' ratios to laminar.
pub fn combine_rounds(mut rounds: Vec<Vec<BenchRow>>) -> Vec<BenchRow> {
    for r in rounds.iter_mut() {
        relate_to_laminar(r);
    }
    let Some(first) = rounds.first() else { return vec![] };
    (0..first.len())
        .map(|i| {
            let ms: Vec<f64> = rounds.iter().map(|r| r[i].ms_per_step).collect();
            let med = median(&ms);
            let near = (0..ms.len()).min_by(|&a, &b| (ms[a] - med).abs().total_cmp(&(ms[b] - med).abs())).unwrap();
            let mut row = rounds[near][i].clone();
            let ratios: Vec<f64> = rounds.iter().filter_map(|r| r[i].cost_vs_laminar).collect();
            row.cost_vs_laminar = (!ratios.is_empty()).then(|| median(&ratios));
            row.ms_per_step = med;
            row.particle_steps_per_second = row.particles as f64 / (med * 1e-3);
            row.repeats = ms.len();
            row.ms_per_step_rounds = ms;
            row
        })
        .collect()
}

/// Fill in each row's cost relative to the laminar row of its backend, where it is not set
/// already (`remous bench` sets it from a laminar row timed just before the row).
pub fn relate_to_laminar(rows: &mut [BenchRow]) {
    let base: Vec<(Backend, f64)> =
        rows.iter().filter(|r| r.closure == "laminar").map(|r| (r.backend, r.ms_per_step)).collect();
    for r in rows.iter_mut() {
        if r.cost_vs_laminar.is_none() {
            r.cost_vs_laminar = base.iter().find(|b| b.0 == r.backend).map(|b| r.ms_per_step / b.1);
        }
    }
}

/// Two phases against one: for each two-phase row the row of the same closure and backend
/// without the air, and the lines `remous bench` prints under the tables: each phase's
/// particles, and the cost per step and per particle-step over the single-phase run's.
pub fn against_single_phase(two: &[BenchRow], one: &[BenchRow]) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    for r in two {
        let Some(s) = one.iter().find(|s| s.closure == r.closure && s.backend == r.backend) else { continue };
        let air = r.air_particles.unwrap_or(0);
        let _ = writeln!(
            o,
            "{} {}: {} air and {} other particles ({} without the air): {:.2} times the ms per step, {:.2} times the \
             cost per particle-step",
            format!("{:?}", r.backend).to_lowercase(),
            r.closure,
            air,
            r.particles - air,
            s.particles,
            r.ms_per_step / s.ms_per_step,
            s.particle_steps_per_second / r.particle_steps_per_second,
        );
    }
    o
}

/// The table `remous bench` prints.
pub fn table(rows: &[BenchRow]) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<8} {:<14} {:<12} {:<17} {:>10} {:>10} {:>9} {:>16} {:>10}",
        "backend",
        "closure",
        "kernel",
        "integrator",
        "particles",
        "ms/step",
        "x laminar",
        "particle-steps/s",
        "B/particle"
    );
    let repeats = rows.iter().map(|r| r.repeats).max().unwrap_or(1);
    if repeats > 1 {
        let _ = writeln!(
            o,
            "(median of {repeats} rounds, each timing every row once; x laminar: median of the rounds' ratios)\n\
             (x laminar of a closure row: its ms over a laminar row's timed just before it)"
        );
    }
    for r in rows {
        let spread = if r.repeats > 1 {
            let lo = r.ms_per_step_rounds.iter().cloned().fold(f64::MAX, f64::min);
            let hi = r.ms_per_step_rounds.iter().cloned().fold(0.0, f64::max);
            format!("  ({lo:.3}-{hi:.3})")
        } else {
            String::new()
        };
        let _ = writeln!(
            o,
            "{:<8} {:<14} {:<12} {:<17} {:>10} {:>10.3} {:>9} {:>16.3e} {:>10.0}{spread}",
            format!("{:?}", r.backend).to_lowercase(),
            r.closure,
            r.kernel,
            r.integrator,
            r.particles,
            r.ms_per_step,
            r.cost_vs_laminar.map_or("-".to_string(), |c| format!("{c:.2}")),
            r.particle_steps_per_second,
            r.bytes_per_particle
        );
        if !r.passes.is_empty() {
            let total: f64 = r.passes.iter().map(|p| p.1).sum();
            let how = if r.backend == Backend::Cpu { "wall clock" } else { "timestamps" };
            let _ = writeln!(o, "  ms per pass ({how}, median of {PROFILE_STEPS} profiled steps; sum {total:.3} ms):");
            for (name, ms) in &r.passes {
                let flops = r.pass_flops.iter().find(|f| f.0 == *name).map(|f| f.1);
                let rate = match (flops, r.peak_gflops) {
                    (Some(f), peak) => {
                        let g = f / (ms * 1e6);
                        let of = peak
                            .map_or(String::new(), |p| format!(", {:.1} % of the {p:.0} Gflop/s peak", 100.0 * g / p));
                        format!("   {g:>6.2} Gflop/s{of}")
                    }
                    _ => String::new(),
                };
                let _ = writeln!(o, "    {name:<26} {ms:>9.3}{rate}");
            }
            if !r.pass_flops.is_empty() && r.peak_gflops.is_some() {
                let _ = writeln!(
                    o,
                    "  (neighbour passes: flop counted from the source per pair (cpu::work); peak: threads x \
                     nominal clock x f32 operations a cycle)"
                );
            }
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(closure: &str, ms: f64, ratio: Option<f64>) -> BenchRow {
        BenchRow {
            case: "c".into(),
            backend: Backend::Cpu,
            adapter: "a".into(),
            closure: closure.into(),
            kernel: "k".into(),
            integrator: "i".into(),
            cell_reach: 2,
            cell_reach_y: 2,
            particles: 100,
            air_particles: None,
            steps: 1,
            ms_per_step: ms,
            particle_steps_per_second: 0.0,
            bytes_per_particle: 0.0,
            cost_vs_laminar: ratio,
            repeats: 1,
            ms_per_step_rounds: vec![ms],
            passes: vec![],
            pass_flops: vec![],
            peak_gflops: None,
        }
    }

    /// A ratio measured against a laminar row timed beside it is kept; one not set comes from
    /// the table's laminar row; rounds combine into the median ratio.
    #[test]
    fn rounds_keep_paired_ratios_and_take_their_median() {
        let rounds = vec![
            vec![row("laminar", 2.0, None), row("k-epsilon", 3.0, Some(1.2)), row("nonlinear", 5.0, None)],
            vec![row("laminar", 4.0, None), row("k-epsilon", 5.0, Some(1.4)), row("nonlinear", 6.0, None)],
            vec![row("laminar", 3.0, None), row("k-epsilon", 9.0, Some(1.3)), row("nonlinear", 6.0, None)],
        ];
        let t = combine_rounds(rounds);
        assert_eq!(t[0].cost_vs_laminar, Some(1.0));
        assert_eq!(t[1].cost_vs_laminar, Some(1.3));
        assert_eq!(t[1].ms_per_step, 5.0);
        // nonlinear: 5/2, 6/4, 6/3 -> median 2.0
        assert_eq!(t[2].cost_vs_laminar, Some(2.0));
    }
}
