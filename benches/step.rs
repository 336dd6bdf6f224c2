//! Cost of one time step of the gate case at small sizes (`cargo bench`): the CPU path, and the
//! GPU path when an adapter is present (lavapipe here). The full table at the sizes the goals
//! name comes from `remous bench`.

use criterion::{criterion_group, criterion_main, Criterion};
use remous::case::{Case, Integrator, Overrides};
use remous::cpu::CpuSolver;
use remous::gpu::solver::GpuSolver;

fn load(dr: f64, integ: Integrator) -> Case {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/janosi_d38.toml");
    let ov = Overrides { dr_m: Some(dr), integrator: Some(integ), ..Default::default() };
    Case::load(path.as_ref(), &ov).unwrap()
}

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step_janosi_d38");
    g.sample_size(10);
    for dr in [0.008, 0.004] {
        for integ in [Integrator::SymplecticEuler, Integrator::Symplectic] {
            let case = load(dr, integ);
            let mut s = CpuSolver::new(&case);
            s.run_to(0.02); // past the start-up
            let name = format!("cpu_dr{}mm_{}_{}particles", dr * 1000.0, integ.name(), s.ps.len());
            g.bench_function(name, |b| b.iter(|| s.advance(1.0)));
            match GpuSolver::new(&case) {
                Ok(mut gs) => {
                    gs.set_t_out(1e30);
                    gs.advance_batch(20);
                    let name = format!("gpu_dr{}mm_{}_{}particles_10steps", dr * 1000.0, integ.name(), gs.n);
                    g.bench_function(name, |b| b.iter(|| gs.advance_batch(10)));
                }
                Err(e) => eprintln!("no GPU bench: {e}"),
            }
        }
    }
    g.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
