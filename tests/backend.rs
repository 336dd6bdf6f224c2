//! `--backend auto`: a real GPU when there is one; between the CPU path and a software adapter,
//! the faster for the run at hand, from figures cached per adapter, driver and machine or a short
//! probe; `--backend cpu|gpu` force a path whatever the figures say.

mod common;
use assert_cmd::Command;
use remous::auto::{self, AdapterFacts, Basis, Cache, Decision, Entry, Figure, Key, RunFacts};
use remous::case::Overrides;
use remous::{choose_auto, Backend};
use std::path::Path;
use wgpu::DeviceType;

const SETTINGS: &str = "quartic symplectic laminar cells 2x2";

fn adapter(t: DeviceType, name: &str) -> AdapterFacts {
    AdapterFacts { device_type: t, name: name.into(), driver: "llvmpipe Mesa 25.0.7".into() }
}

fn lavapipe() -> AdapterFacts {
    adapter(DeviceType::Cpu, "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu; Mesa 25.0.7)")
}

fn fig(n: usize, cpu: f64, gpu: f64) -> Figure {
    Figure { settings: SETTINGS.into(), particles: n, cpu_ms_per_step: cpu, gpu_ms_per_step: gpu }
}

fn entry(figures: Vec<Figure>, setup: Option<f64>) -> Entry {
    let key = Key { adapter: lavapipe().name, driver: lavapipe().driver, machine: "m".into(), version: "v".into() };
    Entry { key, gpu_setup_s: setup, figures }
}

fn run(n: usize, steps: u64) -> RunFacts {
    RunFacts { particles: n, settings: SETTINGS.into(), steps_estimate: steps }
}

fn taken(d: Decision) -> remous::BackendChoice {
    match d {
        Decision::Take(c) => *c,
        Decision::Probe => panic!("a probe where a choice was expected"),
    }
}

fn basis(c: &remous::BackendChoice) -> &Basis {
    c.basis.as_ref().expect("a basis")
}

#[test]
fn no_adapter_takes_the_cpu_path_and_a_real_gpu_the_gpu_path() {
    let r = run(95_038, 27_693);
    let c = taken(auto::decide(None, None, &r, true));
    assert_eq!((c.backend, c.requested), (Backend::Cpu, Backend::Auto));
    assert!(c.reason.contains("no GPU adapter"), "{}", c.reason);
    // a real GPU wins whatever the cache says
    let slow = entry(vec![fig(95_038, 1.0, 100.0)], Some(0.5));
    for t in [DeviceType::DiscreteGpu, DeviceType::IntegratedGpu, DeviceType::VirtualGpu] {
        let c = taken(auto::decide(Some(&adapter(t, "NVIDIA H100")), Some(&slow), &r, true));
        assert_eq!(c.backend, Backend::Gpu, "{t:?}");
        assert!(c.reason.contains("NVIDIA H100"), "{}", c.reason);
    }
    // knowing no run, a software adapter is the CPU path's, and says that runs may differ
    assert_eq!(choose_auto(None).backend, Backend::Cpu);
    for t in [DeviceType::Cpu, DeviceType::Other] {
        let c = choose_auto(Some(&adapter(t, "llvmpipe")));
        assert_eq!(c.backend, Backend::Cpu, "{t:?}");
        assert!(c.reason.contains("software") && c.reason.contains("per run"), "{}", c.reason);
    }
    assert_eq!(choose_auto(Some(&adapter(DeviceType::DiscreteGpu, "X"))).backend, Backend::Gpu);
    // cpu and gpu stay as asked
    assert_eq!(Backend::Gpu.resolve().backend, Backend::Gpu);
    assert_eq!(Backend::Cpu.resolve().backend, Backend::Cpu);
}

#[test]
fn a_software_adapter_is_weighed_by_its_figures() {
    let a = lavapipe();
    // the lavapipe figure at 1 mm: 94 ms against 58 ms a step, 0.75 s of set-up
    let e = entry(vec![fig(95_038, 94.0, 58.0), fig(7_250, 8.0, 8.4)], Some(0.75));
    let c = taken(auto::decide(Some(&a), Some(&e), &run(95_038, 27_693), true));
    assert_eq!(c.backend, Backend::Gpu, "{}", c.reason);
    let b = basis(&c);
    assert_eq!((b.source.as_str(), b.from.len()), ("cache", 1));
    assert!((b.gpu_estimate_s.unwrap() - (0.75 + 27_693.0 * 0.058)).abs() < 1e-9, "{b:?}");
    assert!((b.cpu_estimate_s.unwrap() - 27_693.0 * 0.094).abs() < 1e-9, "{b:?}");
    // the same figure, but a run so short that the set-up outweighs the faster steps
    let c = taken(auto::decide(Some(&a), Some(&e), &run(95_038, 20), true));
    assert_eq!(c.backend, Backend::Cpu, "{}", c.reason);
    // where the CPU path is faster, the CPU path
    let c = taken(auto::decide(Some(&a), Some(&e), &run(7_500, 8_240), true));
    assert_eq!((c.backend, basis(&c).source.as_str()), (Backend::Cpu, "cache"), "{}", c.reason);
    // between two figures: interpolated, with both named
    let c = taken(auto::decide(Some(&a), Some(&e), &run(25_685, 16_000), true));
    assert_eq!(basis(&c).source, "interpolated");
    assert_eq!(basis(&c).from.len(), 2);
    assert!(c.reason.contains("7250") && c.reason.contains("95038"), "{}", c.reason);
    // other settings have no figures: a long run probes, a short one takes the CPU path
    let other = RunFacts { settings: "quartic symplectic k-epsilon cells 2x2".into(), ..run(95_038, 27_693) };
    assert_eq!(auto::decide(Some(&a), Some(&e), &other, true), Decision::Probe);
    // beyond the figures (one side only): a probe
    assert_eq!(auto::decide(Some(&a), Some(&e), &run(364_844, 924), true), Decision::Probe);
    let short = taken(auto::decide(Some(&a), Some(&e), &run(364_844, 100), true));
    assert_eq!((short.backend, basis(&short).source.as_str()), (Backend::Cpu, "rule"));
    assert!(short.reason.contains("too short"), "{}", short.reason);
    // no figures at all: the same; and without leave to probe (bench, info) never a probe
    assert_eq!(auto::decide(Some(&a), None, &run(95_038, 27_693), true), Decision::Probe);
    let no = taken(auto::decide(Some(&a), None, &run(95_038, 27_693), false));
    assert_eq!(no.backend, Backend::Cpu);
    assert!(no.reason.contains("may probe"), "{}", no.reason);
    // a cached figure without a measured set-up counts the prior against the adapter
    let c = taken(auto::decide(Some(&a), Some(&entry(vec![fig(95_038, 94.0, 58.0)], None)), &run(95_038, 30), true));
    assert_eq!(basis(&c).gpu_setup_s, Some(auto::SETUP_PRIOR_S));
    assert_eq!(c.backend, Backend::Cpu, "{}", c.reason);
}

#[test]
fn a_stale_entry_is_not_used_and_is_replaced() {
    let here = entry(vec![], None).key;
    let stale = Key {
        driver: "llvmpipe Mesa 22.3.6".into(),
        adapter: here.adapter.replace("25.0.7", "22.3.6"),
        ..here.clone()
    };
    let other_version = Key { version: "0.0.9".into(), ..here.clone() };
    let other_machine = Key { machine: "another".into(), ..here.clone() };
    let mut cache = Cache::default();
    for k in [&stale, &other_version, &other_machine] {
        cache.record(k, Some(1.0), Some(fig(95_038, 94.0, 10.0)));
    }
    // none of them is this adapter's, driver's, machine's and version's
    assert!(cache.entry(&here).is_none());
    assert_eq!(auto::decide(Some(&lavapipe()), cache.entry(&here), &run(95_038, 27_693), true), Decision::Probe);
    // measured again: the new figure replaces the stale driver's and the other version's, not
    // the other machine's
    cache.record(&here, Some(0.7), Some(fig(95_038, 94.0, 58.0)));
    let keys: Vec<&Key> = cache.entries.iter().map(|e| &e.key).collect();
    assert_eq!(keys, vec![&other_machine, &here]);
    // a second figure at another size joins it; one of the same size and settings replaces it
    cache.record(&here, None, Some(fig(7_250, 8.0, 8.4)));
    cache.record(&here, None, Some(fig(95_038, 90.0, 60.0)));
    let e = cache.entry(&here).unwrap();
    assert_eq!(e.figures, vec![fig(7_250, 8.0, 8.4), fig(95_038, 90.0, 60.0)]);
    assert_eq!(e.gpu_setup_s, Some(0.7));
    // and it comes back from its file as it was written; a file that does not parse is empty
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sub").join(auto::CACHE_FILE);
    cache.save(&path).unwrap();
    assert_eq!(Cache::load(&path), cache);
    std::fs::write(&path, "{ not json").unwrap();
    assert_eq!(Cache::load(&path), Cache::default());
}

/// The adapter a run would use here, where it is a software one (else None, and the tests that
/// need one say why they stop).
fn software_here() -> Option<AdapterFacts> {
    match AdapterFacts::best() {
        Some(a)
            if remous::gpu::context::best_adapter()
                .is_some_and(|x| remous::gpu::context::is_software(&x.get_info())) =>
        {
            Some(a)
        }
        Some(_) => {
            common::skip(common::Skip::Here, "auto between software paths", "a real GPU is here, so auto takes it");
            None
        }
        None if common::skip_gpu() => {
            common::skip(common::Skip::Here, "auto between software paths", "no adapter (REMOUS_SKIP_GPU=1)");
            None
        }
        None => panic!("no adapter: set REMOUS_SKIP_GPU=1 to skip the GPU tests"),
    }
}

fn run_json(cache: &Path, backend: Option<&str>, out: &Path) -> serde_json::Value {
    let mut cmd = Command::cargo_bin("remous").unwrap();
    cmd.env("REMOUS_CACHE_DIR", cache).timeout(std::time::Duration::from_secs(120));
    cmd.arg("run").arg(common::case_path("hydrostatic")).args(["--dr", "0.05", "--t-end", "0.01", "-q"]);
    if let Some(b) = backend {
        cmd.args(["--backend", b]);
    }
    cmd.arg("--out").arg(out).assert().success();
    serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap()
}

/// On this machine's software adapter: `auto` follows the cached figure for the run's size
/// either way and says so in run.json; `--backend cpu|gpu` force their path against it.
#[test]
fn auto_follows_the_cache_here_and_cpu_and_gpu_force_a_path() {
    let Some(a) = software_here() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let case = common::load("hydrostatic", Overrides { dr_m: Some(0.05), t_end_s: Some(0.01), ..Default::default() });
    let facts = RunFacts::of(&case);
    let cache_file = tmp.path().join(auto::CACHE_FILE);
    let write = |cpu: f64, gpu: f64| {
        let mut c = Cache::default();
        let f = Figure {
            settings: facts.settings.clone(),
            particles: facts.particles,
            cpu_ms_per_step: cpu,
            gpu_ms_per_step: gpu,
        };
        c.record(&Key::here(&a), Some(0.0), Some(f));
        c.save(&cache_file).unwrap();
    };
    let mut k = 0;
    let mut out = || {
        k += 1;
        tmp.path().join(format!("run{k}"))
    };
    write(10.0, 1.0);
    let j = run_json(tmp.path(), None, &out());
    assert_eq!((j["backend"].as_str(), j["backend_requested"].as_str()), (Some("gpu"), Some("auto")), "{j}");
    assert_eq!(j["backend_basis"]["source"], "cache", "{j}");
    assert!(j["backend_reason"].as_str().unwrap().contains("cached figure"), "{j}");
    assert_eq!(run_json(tmp.path(), Some("cpu"), &out())["backend"], "cpu");
    write(1.0, 10.0);
    let j = run_json(tmp.path(), None, &out());
    assert_eq!((j["backend"].as_str(), j["adapter"].as_str()), (Some("cpu"), Some("cpu")), "{j}");
    assert_eq!(run_json(tmp.path(), Some("gpu"), &out())["backend"], "gpu");
    // remous info shows the figures, and for a case the path auto takes for it
    let info = Command::cargo_bin("remous")
        .unwrap()
        .env("REMOUS_CACHE_DIR", tmp.path())
        .arg("info")
        .arg(common::case_path("hydrostatic"))
        .args(["--dr", "0.05", "--t-end", "0.01"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(text.contains("auto's figures for this adapter"), "{text}");
    assert!(text.contains(&format!("--backend auto for hydrostatic ({} particles): cpu", facts.particles)), "{text}");
}

/// A long run with no figures probes both paths (within its budget), caches what it measured and
/// takes the faster; the next run of that size reads the cache; figures of another driver are
/// measured again.
#[test]
fn a_probe_measures_caches_and_is_measured_again_for_another_driver() {
    let Some(a) = software_here() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join(auto::CACHE_FILE);
    // 30 s of the gate case at 8 mm: about 173 000 steps, long enough for a probe of the adapter
    let case = common::load("janosi_d38", Overrides { dr_m: Some(0.008), t_end_s: Some(30.0), ..Default::default() });
    let facts = RunFacts::of(&case);
    let first = auto::choose_with(&case, true, Some(path.clone())).unwrap();
    let b = basis(&first);
    assert_eq!(b.source, "probe", "{}", first.reason);
    let f = b.figure.clone().expect("the probe measured both paths");
    assert!(f.cpu_ms_per_step > 0.0 && f.gpu_ms_per_step > 0.0, "{f:?}");
    assert!(b.probe_s.unwrap() <= auto::PROBE_SHARE * b.cpu_estimate_s.unwrap(), "{b:?}");
    let faster = if b.gpu_estimate_s < b.cpu_estimate_s { Backend::Gpu } else { Backend::Cpu };
    assert_eq!(first.backend, faster);
    let cache = Cache::load(&path);
    let e = cache.entry(&Key::here(&a)).expect("the probe's entry");
    assert_eq!(e.figures, vec![f.clone()]);
    assert!(e.gpu_setup_s.is_some());
    // again: from the cache, no probe
    let again = auto::choose_with(&case, true, Some(path.clone())).unwrap();
    assert_eq!((basis(&again).source.as_str(), again.backend), ("cache", first.backend), "{}", again.reason);
    // the cached driver is another: measured again, and the stale entry replaced
    let mut stale = cache.clone();
    stale.entries[0].key.driver.push_str(" (older)");
    stale.save(&path).unwrap();
    let third = auto::choose_with(&case, true, Some(path.clone())).unwrap();
    assert_eq!(basis(&third).source, "probe", "{}", third.reason);
    let after = Cache::load(&path);
    assert_eq!(after.entries.len(), 1);
    assert_eq!(after.entries[0].key, Key::here(&a));
    assert_eq!(after.entries[0].figures[0].particles, facts.particles);
}
