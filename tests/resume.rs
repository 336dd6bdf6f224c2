//! Interrupted runs: SIGINT, SIGTERM and SIGKILL during a batch, during a snapshot's writing and
//! during a checkpoint's (raised by the run itself at those points through REMOUS_FAULT), then
//! `remous run --resume`; every output file must be byte-identical to an uninterrupted run's
//! (run.json aside). Bad checkpoints and changed cases are refused with exit 2 and nothing
//! overwritten; a disk that fills mid-run gives exit 1, a message naming the file, and a folder
//! that resumes. The GPU cases need an adapter (lavapipe in CI); REMOUS_SKIP_GPU=1 skips them.

mod common;
use std::collections::BTreeMap;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The gate case at 8 mm to 0.15 s: 2 369 particles, three output times.
const ARGS: [&str; 5] = ["--dr", "0.008", "--t-end", "0.15", "-q"];

fn case_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/janosi_d38.toml")
}

fn remous() -> Command {
    Command::new(env!("CARGO_BIN_EXE_remous"))
}

fn run(case: &Path, backend: &str, out: &Path, fault: Option<&str>) -> Output {
    let mut c = remous();
    c.arg("run").arg(case).args(ARGS).args(["--backend", backend, "--out"]).arg(out);
    if let Some(f) = fault {
        c.env("REMOUS_FAULT", f);
    }
    c.output().expect("remous runs")
}

fn resume(dir: &Path, extra: &[&str]) -> Output {
    remous().args(["run", "-q", "--resume"]).arg(dir).args(extra).output().expect("remous runs")
}

/// Every file of a folder but run.json: name -> bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for e in std::fs::read_dir(dir).expect("folder") {
        let p = e.expect("entry").path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name != "run.json" {
            m.insert(name, std::fs::read(&p).expect("file"));
        }
    }
    m
}

fn status(o: &Output) -> String {
    match (o.status.code(), o.status.signal()) {
        (Some(c), _) => format!("exit {c}"),
        (None, Some(s)) => format!("signal {s}"),
        _ => "?".into(),
    }
}

fn run_json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).expect("run.json")).expect("json")
}

/// The uninterrupted run's files, once per backend.
fn reference(backend: &str) -> &'static BTreeMap<String, Vec<u8>> {
    static CPU: OnceLock<BTreeMap<String, Vec<u8>>> = OnceLock::new();
    static GPU: OnceLock<BTreeMap<String, Vec<u8>>> = OnceLock::new();
    let cell = if backend == "cpu" { &CPU } else { &GPU };
    cell.get_or_init(|| {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("ref");
        let o = run(&case_file(), backend, &out, None);
        assert!(o.status.success(), "reference run: {}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(run_json(&out)["status"], "completed");
        let f = files(&out);
        assert!(!f.contains_key("checkpoint.bin"), "a complete run keeps no checkpoint");
        f
    })
}

fn same_as_reference(dir: &Path, backend: &str, what: &str) {
    let got = files(dir);
    let want = reference(backend);
    let names = |m: &BTreeMap<String, Vec<u8>>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(&got), names(want), "{what}: the files of the resumed run");
    for (name, bytes) in want {
        assert!(got[name] == *bytes, "{what}: {name} differs from the uninterrupted run's");
    }
}

/// Interrupt by `fault`, expect `expect` ("exit 130", "signal 9"), resume, compare.
fn interrupt_and_resume(backend: &str, fault: &str, expect: &str, signals_recorded: usize) {
    // a stop by one signal rewrites run.json; a kill, or a second signal, leaves it running
    let stopped = expect.starts_with("exit") && signals_recorded > 0;
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("run");
    let o = run(&case_file(), backend, &out, Some(fault));
    assert_eq!(status(&o), expect, "{fault}: {}", String::from_utf8_lossy(&o.stderr));
    if fault.starts_with("INT2") {
        let msg = String::from_utf8_lossy(&o.stderr);
        assert!(msg.contains("second signal: stopped at once, without a checkpoint"), "{fault}: says so: {msg}");
    }
    let js = run_json(&out);
    if stopped {
        assert_eq!(js["status"], "interrupted", "{fault}");
        let msg = String::from_utf8_lossy(&o.stderr);
        assert!(msg.contains("remous run --resume"), "{fault}: says how to resume: {msg}");
    } else {
        // killed: the folder says it did not finish
        assert_eq!(js["status"], "running", "{fault}");
    }
    let o = resume(&out, &[]);
    assert!(o.status.success(), "{fault}: resume: {}", String::from_utf8_lossy(&o.stderr));
    let js = run_json(&out);
    assert_eq!(js["status"], "completed", "{fault}");
    // a kill, or a second signal, is found at the resume and recorded as a hard stop
    let hard = usize::from(!stopped);
    let list = js["interruptions"].as_array().expect("interruptions");
    assert_eq!(list.len(), signals_recorded + hard, "{fault}: {js}");
    if hard == 1 {
        let last = &list[list.len() - 1];
        assert!(last["signal"].as_str().unwrap().starts_with("hard stop"), "{fault}: {last}");
    }
    same_as_reference(&out, backend, fault);
}

#[test]
fn cpu_sigint_during_a_batch() {
    interrupt_and_resume("cpu", "INT@step:150", "exit 130", 1);
}

#[test]
fn cpu_sigterm_during_a_snapshot_write() {
    interrupt_and_resume("cpu", "TERM@particles_:2", "exit 143", 1);
}

#[test]
fn cpu_sigint_during_a_checkpoint_write() {
    interrupt_and_resume("cpu", "INT@checkpoint.bin:2", "exit 130", 1);
}

#[test]
fn cpu_second_sigint_exits_at_once() {
    // the second signal: out at once, before any checkpoint of the stop; the last one serves
    interrupt_and_resume("cpu", "INT2@step:400", "exit 130", 0);
}

#[test]
fn cpu_sigkill_at_every_kind_of_point() {
    for fault in
        ["KILL@step:300", "KILL@particles_:2", "KILL@checkpoint.bin:2", "KILL@particles.pvd:3", "KILL@run.json:2"]
    {
        interrupt_and_resume("cpu", fault, "signal 9", 0);
    }
}

#[test]
fn gpu_interrupts_resume_bit_for_bit() {
    if common::gpu_context().is_none() {
        return;
    }
    interrupt_and_resume("gpu", "INT@step:150", "exit 130", 1);
    interrupt_and_resume("gpu", "TERM@frame_:2", "exit 143", 1);
    interrupt_and_resume("gpu", "KILL@checkpoint.bin:2", "signal 9", 0);
}

#[test]
fn a_wall_time_checkpoint_every_step_resumes_bit_for_bit() {
    // --checkpoint-every 1e-9: a checkpoint after every step of the CPU path
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("run");
    let mut c = remous();
    c.arg("run").arg(case_file()).args(ARGS).args(["--backend", "cpu", "--checkpoint-every", "1e-9", "--out"]);
    let o = c.arg(&out).env("REMOUS_FAULT", "KILL@step:500").output().expect("runs");
    assert_eq!(status(&o), "signal 9");
    let o = resume(&out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_as_reference(&out, "cpu", "--checkpoint-every");
}

/// An interrupted CPU run's folder, for the refusals.
fn interrupted(case: &Path) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("run");
    let o = run(case, "cpu", &out, Some("INT@step:400"));
    assert_eq!(status(&o), "exit 130", "{}", String::from_utf8_lossy(&o.stderr));
    (dir, out)
}

fn refused(out: &Path, extra: &[&str], says: &str) {
    let before = files(out);
    let json = std::fs::read(out.join("run.json")).unwrap();
    let o = resume(out, extra);
    let msg = String::from_utf8_lossy(&o.stderr);
    assert_eq!(status(&o), "exit 2", "{says}: {msg}");
    assert!(msg.contains(says), "the message says `{says}`: {msg}");
    assert!(
        files(out) == before && std::fs::read(out.join("run.json")).unwrap() == json,
        "{says}: nothing overwritten"
    );
}

#[test]
fn bad_checkpoints_are_refused_and_nothing_is_overwritten() {
    let (_d, out) = interrupted(&case_file());
    let ck = out.join("checkpoint.bin");
    let good = std::fs::read(&ck).unwrap();
    for cut in [0, 5, 11, 40, good.len() / 2, good.len() - 1] {
        std::fs::write(&ck, &good[..cut]).unwrap();
        refused(&out, &[], if cut < 8 { "not a remous checkpoint" } else { "truncated" });
    }
    let mut bad = good.clone();
    bad[good.len() * 2 / 3] ^= 0x10;
    std::fs::write(&ck, &bad).unwrap();
    refused(&out, &[], "corrupted");
    let mut other = good.clone();
    other[8..12].copy_from_slice(&99u32.to_le_bytes());
    std::fs::write(&ck, &other).unwrap();
    refused(&out, &[], "format 99");
    std::fs::write(&ck, b"not a checkpoint at all").unwrap();
    refused(&out, &[], "not a remous checkpoint");
    std::fs::remove_file(&ck).unwrap();
    refused(&out, &[], "no checkpoint.bin");
    // put back, it resumes
    std::fs::write(&ck, &good).unwrap();
    let o = resume(&out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    refused(&out, &[], "the run is complete");
}

#[test]
fn a_changed_case_file_is_refused_unless_forced() {
    let dir = tempfile::tempdir().expect("tempdir");
    let case = dir.path().join("gate.toml");
    let src = std::fs::read_to_string(case_file()).unwrap();
    std::fs::write(&case, &src).unwrap();
    let (_d, out) = interrupted(&case);
    // a comment changes nothing
    std::fs::write(&case, format!("# edited\n{src}")).unwrap();
    let o = resume(&out, &["--backend", "cpu"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_d, out) = interrupted(&case);
    let changed = src.replacen("nu0_m2_s = 1.0e-6", "nu0_m2_s = 2.0e-6", 1);
    assert_ne!(changed, src);
    std::fs::write(&case, &changed).unwrap();
    refused(&out, &[], "fluid.nu0_m2_s");
    refused(&out, &["--backend", "gpu"], "fluid.nu0_m2_s");
    let o = resume(&out, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the recorded case ran: the outputs are the unchanged case's
    same_as_reference(&out, "cpu", "--force");
    // and another backend than the checkpoint's is refused
    let (_d, out) = interrupted(&case_file());
    refused(&out, &["--backend", "gpu"], "resumes on that path only");
}

#[test]
fn case_options_with_resume_are_refused() {
    let (_d, out) = interrupted(&case_file());
    refused(&out, &["--dr", "0.004"], "takes no case options");
}

/// A tmpfs too small for the run: it fills mid-run. Needs root (CI runs as root); elsewhere
/// the test says so and passes.
#[test]
fn a_full_disk_stops_the_run_with_the_file_named_and_the_folder_resumable() {
    let want = reference("cpu");
    let total: usize = want.values().map(|b| b.len()).sum();
    let dir = tempfile::tempdir().expect("tempdir");
    let mnt = dir.path().join("small");
    std::fs::create_dir(&mnt).unwrap();
    // 1.3 times the uninterrupted run's outputs (two snapshots of 150 kB, a checkpoint of
    // 173 kB at 8 mm): the first output and its checkpoint fit, not the last output beside it
    let size = format!("size={}k", total * 13 / 10 / 1024);
    let m = Command::new("mount").args(["-t", "tmpfs", "-o", &size, "tmpfs"]).arg(&mnt).output();
    if !m.as_ref().is_ok_and(|m| m.status.success()) {
        assert!(unsafe { libc::geteuid() } != 0, "root, and mount -t tmpfs failed: {m:?}");
        common::skip(common::Skip::Missing, "the full disk", "mounting a tmpfs needs root");
        return;
    }
    struct Unmount(PathBuf);
    impl Drop for Unmount {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(&self.0).status();
        }
    }
    let _guard = Unmount(mnt.clone());
    let out = mnt.join("run");
    let o = run(&case_file(), "cpu", &out, None);
    let msg = String::from_utf8_lossy(&o.stderr);
    assert_eq!(status(&o), "exit 1", "{msg}");
    assert!(msg.contains(&out.display().to_string()) && msg.contains("No space left"), "names the file: {msg}");
    // nothing half-written: every output there is the uninterrupted run's, the checkpoint reads
    let got = files(&out);
    for (name, bytes) in &got {
        if name == "checkpoint.bin" {
            continue;
        }
        assert!(!name.ends_with(".tmp"), "a temporary file left: {name}");
        let w = &want[name];
        if name == "particles.pvd" {
            // the index of the snapshots written so far, whole
            assert!(bytes.ends_with(b"</VTKFile>\n") && w.starts_with(&bytes[..bytes.len() - 25]), "{name}");
            continue;
        }
        let series = name == "front.csv" || name == "energy.csv" || name == "probes.csv";
        assert!(if series { w.starts_with(bytes) } else { w == bytes }, "{name} is not the uninterrupted run's");
    }
    assert!(got.contains_key("checkpoint.bin"), "the last good checkpoint is there: {:?}", got.keys());
    // moved where there is room, it resumes to the uninterrupted run's files
    let room = dir.path().join("room");
    std::fs::create_dir(&room).unwrap();
    for name in got.keys().chain(std::iter::once(&"run.json".to_string())) {
        std::fs::copy(out.join(name), room.join(name)).unwrap();
    }
    let o = resume(&room, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same_as_reference(&room, "cpu", "after a full disk");
}

#[test]
fn an_unwritable_output_folder_is_named_with_exit_1() {
    let d = tempfile::tempdir().expect("tempdir");
    let file = d.path().join("a-file");
    std::fs::write(&file, b"not a folder").unwrap();
    let out = file.join("run");
    let o = run(&case_file(), "cpu", &out, None);
    let msg = String::from_utf8_lossy(&o.stderr);
    assert_eq!(status(&o), "exit 1", "{msg}");
    assert!(msg.contains(&out.display().to_string()), "names the folder: {msg}");
    assert_eq!(std::fs::read(&file).unwrap(), b"not a folder");
}

#[test]
fn a_running_runs_json_says_how_far_it_got() {
    // outputs at 0, 0.156 and 0.2 s; killed between the last two: run.json is the one of the
    // output at 0.156 s
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("run");
    let mut c = remous();
    c.arg("run").arg(case_file()).args(["--dr", "0.008", "--t-end", "0.2", "-q", "--backend", "cpu", "--out"]);
    let o = c.arg(&out).env("REMOUS_FAULT", "KILL@step:1200").output().expect("runs");
    assert_eq!(status(&o), "signal 9");
    let js = run_json(&out);
    assert_eq!(js["status"], "running", "{js}");
    assert!((js["t_reached_s"].as_f64().unwrap() - 0.156).abs() < 1e-6, "{js}");
    assert!(js["steps"].as_u64().unwrap() > 0 && js["wall_time_s"].as_f64().unwrap() > 0.0, "{js}");
}
