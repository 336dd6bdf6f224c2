//! The gate case with and without its air (cases/janosi_d38_air.toml against
//! cases/janosi_d38.toml, docs/physics.md section 7), on the CPU path or another, through the validation
//! suite's runner: the mean E against the experiment at equal times, at the paper's alignment
//! and at the best shift, the best shift Delta*, the outer-outline E, the splash-up at the
//! paper's alignment, the breaking time, the air under the water (the cavity) and the upstream
//! level, as the validation report takes them. Records go to OUT/runs and are reused by a later
//! call.
//!
//!     cargo run --release --example two_phase_gate -- DR_M OUT [CLOSURES...] [cpu|gpu|auto]
//!
//! The closures default to laminar and k-epsilon, the path to the CPU's (the two-phase suite's
//! records are the CPU path's: a run on another path is a study of its own, or states the spread
//! between the paths).

use remous::case::{Case, ClosureKind, Overrides};
use remous::validate::{
    align, experiment, gate_times, splash_heights, Measures, Options, Planned, Role, Runner, Suite,
};
use remous::Backend;
use std::path::{Path, PathBuf};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dr: f64 = args.first().and_then(|a| a.parse().ok()).expect("DR_M");
    let out = PathBuf::from(args.get(1).expect("OUT"));
    let backend = match args.iter().skip(2).find(|a| ["cpu", "gpu", "auto"].contains(&a.as_str())).map(|a| a.as_str()) {
        Some("gpu") => Backend::Gpu,
        Some("auto") => Backend::Auto,
        _ => Backend::Cpu,
    };
    let named: Vec<ClosureKind> = args
        .iter()
        .skip(2)
        .filter(|a| !["cpu", "gpu", "auto"].contains(&a.as_str()))
        .map(|a| ClosureKind::ALL.into_iter().find(|k| k.name() == a).unwrap_or_else(|| panic!("no closure `{a}`")))
        .collect();
    let closures = if named.is_empty() { vec![ClosureKind::Laminar, ClosureKind::KEpsilon] } else { named };
    let opts = Options {
        suite: Suite::Closures,
        backend,
        closures: vec![],
        out_dir: out.clone(),
        fresh: false,
        report_only: false,
        progress: true,
        from: None,
        emit_sweep: None,
        choices: None,
        runs: None,
    };
    let mut runner = Runner::new(opts).unwrap_or_else(|e| panic!("{e}"));
    let profiles = experiment::janosi_d38();
    let exp_times: Vec<f64> = profiles.iter().map(|p| p.t).collect();
    let keep = align::window_times(&exp_times);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let splash = |v: &[Option<f64>]| {
        v.iter().map(|h| h.map_or("-".into(), |h| format!("{:.1}", 100.0 * h))).collect::<Vec<_>>().join(" / ")
    };
    println!(
        "experiment's splash-up at {:?} s: {} cm",
        remous::validate::SPLASH_TIMES,
        splash(&splash_heights(None, &profiles))
    );
    println!("| case | closure | dr (mm) | particles | steps | wall (s) | E equal (cm) | E aligned (cm) | Delta* (ms) | E best (cm) | E outer best (cm) | splash-up (cm) | breaking (s) | air under water (cm^2) | upstream level (cm) |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for c in closures {
        for name in ["janosi_d38", "janosi_d38_air"] {
            let ov = Overrides { dr_m: Some(dr), closure: Some(c), ..Default::default() };
            let case = Case::load(&root.join(format!("{name}.toml")), &ov).unwrap_or_else(|e| panic!("{e}"));
            let times = gate_times(&keep, case.case.t_end_s);
            let label = format!("{}-{}-{}mm", name.replace('_', "-"), c.name(), dr * 1e3);
            let p = Planned { label: label.clone(), case, times, keep: keep.clone(), role: Role::Gate };
            let rec = runner.run(&p).unwrap_or_else(|e| panic!("{label}: {e}"));
            let a = align::align(&rec, &profiles);
            let cm = |v: Option<f64>| v.map_or("-".into(), |v| format!("{:.2}", 100.0 * v));
            let m = Measures::of(&rec);
            println!(
                "| {name} | {} | {} | {} | {} | {:.0} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                c.name(),
                dr * 1e3,
                rec.particles,
                rec.steps,
                rec.wall_time_s,
                cm(a.equal.mean_e()),
                cm(a.paper.mean_e()),
                a.best.shift.map_or("-".into(), |s| format!("{:.0}", 1e3 * s)),
                cm(a.best.mean_e()),
                cm(a.best.mean_e_outer()),
                splash(&splash_heights(Some(&rec), &profiles)),
                m.breaking_s.map_or("-".into(), |t| format!("{t:.3}")),
                m.air_m2.map_or("-".into(), |a| format!("{:.1}", a * 1e4)),
                m.level_m.map_or("-".into(), |l| format!("{:.2}", 100.0 * l)),
            );
        }
    }
}
