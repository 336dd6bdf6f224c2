//! `--backend auto`: a real GPU when there is one, else the CPU path; `--backend gpu` forces the
//! shaders whatever the adapter.

mod common;
use assert_cmd::Command;
use remous::{choose_auto, Backend};
use wgpu::DeviceType;

#[test]
fn auto_takes_the_cpu_path_on_software_adapters_and_a_gpu_when_there_is_one() {
    assert_eq!(choose_auto(None).backend, Backend::Cpu);
    for t in [DeviceType::Cpu, DeviceType::Other] {
        let c = choose_auto(Some((t, "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)")));
        assert_eq!(c.backend, Backend::Cpu, "{t:?}");
        assert!(c.reason.contains("software") && c.reason.contains("llvmpipe"), "{}", c.reason);
    }
    for t in [DeviceType::DiscreteGpu, DeviceType::IntegratedGpu, DeviceType::VirtualGpu] {
        let c = choose_auto(Some((t, "NVIDIA H100")));
        assert_eq!(c.backend, Backend::Gpu, "{t:?}");
        assert!(c.reason.contains("NVIDIA H100"), "{}", c.reason);
    }
    assert_eq!(choose_auto(None).requested, Backend::Auto);
    // cpu and gpu stay as asked
    assert_eq!(Backend::Gpu.resolve().backend, Backend::Gpu);
    assert_eq!(Backend::Cpu.resolve().backend, Backend::Cpu);
}

/// On this machine (or CI), whose only adapters are software ones: `auto` runs on the CPU path
/// and says why in run.json; `--backend gpu` still runs the shaders on the software adapter.
#[test]
fn auto_on_this_machine_and_gpu_forced() {
    let best = remous::gpu::context::best_adapter().map(|a| a.get_info());
    let software = best.as_ref().is_none_or(remous::gpu::context::is_software);
    let tmp = tempfile::tempdir().unwrap();
    let run = |backend: Option<&str>, out: &str| {
        let mut cmd = Command::cargo_bin("remous").unwrap();
        cmd.arg("run").arg(common::case_path("hydrostatic")).args(["--dr", "0.05", "--t-end", "0.01", "-q"]);
        if let Some(b) = backend {
            cmd.args(["--backend", b]);
        }
        cmd.arg("--out").arg(tmp.path().join(out)).assert().success();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(tmp.path().join(out).join("run.json")).unwrap()).unwrap();
        json
    };
    let auto = run(None, "auto");
    assert_eq!(auto["backend_requested"], "auto");
    if software {
        assert_eq!(auto["backend"], "cpu", "{auto}");
        assert_eq!(auto["adapter"], "cpu");
        assert!(auto["backend_reason"].as_str().unwrap().len() > 10);
    } else {
        assert_eq!(auto["backend"], "gpu", "{auto}");
    }
    if best.is_some() {
        let gpu = run(Some("gpu"), "gpu");
        assert_eq!(gpu["backend"], "gpu");
        assert_eq!(gpu["backend_requested"], "gpu");
    } else if std::env::var_os("REMOUS_SKIP_GPU").is_none() {
        panic!("no adapter: set REMOUS_SKIP_GPU=1 to skip the GPU tests");
    }
    // remous info says what auto takes
    let info = Command::cargo_bin("remous").unwrap().arg("info").output().unwrap();
    let text = String::from_utf8_lossy(&info.stdout);
    let want =
        if software { "--backend auto (the default) takes: cpu" } else { "--backend auto (the default) takes: gpu" };
    assert!(text.contains(want), "{text}");
}
