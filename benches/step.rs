//! Cost of one CPU time step of the gate case at small sizes (`cargo bench`). The full table
//! at the sizes the goals name comes from `remous bench` (GPU path issue).

use criterion::{criterion_group, criterion_main, Criterion};
use remous::case::{Case, Integrator, Overrides};
use remous::cpu::CpuSolver;

fn step(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/janosi_d38.toml");
    let mut g = c.benchmark_group("cpu_step_janosi_d38");
    g.sample_size(10);
    for dr in [0.008, 0.004] {
        for integ in [Integrator::SymplecticEuler, Integrator::Symplectic] {
            let ov = Overrides { dr_m: Some(dr), integrator: Some(integ), ..Default::default() };
            let case = Case::load(path.as_ref(), &ov).unwrap();
            let mut s = CpuSolver::new(&case);
            s.run_to(0.02); // past the start-up
            let name = format!("dr{}mm_{}_{}particles", dr * 1000.0, integ.name(), s.ps.len());
            g.bench_function(name, |b| b.iter(|| s.advance(1.0)));
        }
    }
    g.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
