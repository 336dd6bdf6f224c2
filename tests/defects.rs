//! What a demanding user tried and found wrong, kept fixed: a folder that is not this case's run
//! is never overwritten by `--continue`, `--resume` takes no `--out`, a sweep folder is not
//! re-planned by another sweep file, a sweep's name stays one path component, command-line values
//! are blamed as such (negative ones included), not on the case file's lines.
//! Every command writes into a temporary folder and is bounded in time.

mod common;
use assert_cmd::Command;
use std::path::Path;
use std::time::Duration;

fn remous() -> Command {
    let mut c = Command::cargo_bin("remous").unwrap();
    c.timeout(Duration::from_secs(120));
    c
}

/// `remous run` of a shipped case at `dr` for 0.01 s, on the CPU path, into `out`, with `extra`.
fn run_case(case: &str, dr: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    remous()
        .arg("run")
        .arg(common::case_path(case))
        .args(["--dr", dr, "--t-end", "0.01", "-q", "--backend", "cpu", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

/// The hydrostatic tank at 5 cm.
fn tank(out: &Path, extra: &[&str]) -> std::process::Output {
    run_case("hydrostatic", "0.05", out, extra)
}

/// The gate case at 2 cm.
fn gate(out: &Path, extra: &[&str]) -> std::process::Output {
    run_case("janosi_d38", "0.02", out, extra)
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn continue_refuses_a_folder_that_is_not_this_cases_run() {
    let tmp = tempfile::tempdir().unwrap();
    // a user's file in the folder: refused, and the file is as it was
    let u = tmp.path().join("u");
    std::fs::create_dir(&u).unwrap();
    std::fs::write(u.join("particles_0005.vtu"), "x").unwrap();
    let o = gate(&u, &["--continue"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--continue refuses") && stderr(&o).contains("particles_0005.vtu"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(u.join("particles_0005.vtu")).unwrap(), "x");
    // a completed run of another case: refused, the run left as it is
    let other = tmp.path().join("other");
    assert!(tank(&other, &[]).status.success());
    let before = std::fs::read(other.join("run.json")).unwrap();
    let o = gate(&other, &["--continue"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("another case") && stderr(&o).contains("hydrostatic"), "{}", stderr(&o));
    assert_eq!(std::fs::read(other.join("run.json")).unwrap(), before);
    // --force with --continue starts afresh where --continue refuses
    let o = gate(&u, &["--continue", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let js: serde_json::Value = serde_json::from_slice(&std::fs::read(u.join("run.json")).unwrap()).unwrap();
    assert_eq!(js["status"], "completed");
    // this case's completed run: nothing to do; an empty folder: a run
    let o = gate(&u, &["--continue"]);
    assert!(o.status.success() && stderr(&o).contains("complete already"), "{}", stderr(&o));
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    assert!(tank(&empty, &["--continue"]).status.success());
    assert!(empty.join("run.json").exists());
}

#[test]
fn continue_refuses_another_cases_checkpoint() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("long");
    // a long run of the tank, interrupted once its first checkpoint is there
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_remous"))
        .arg("run")
        .arg(common::case_path("hydrostatic"))
        .args(["--dr", "0.05", "--t-end", "1000", "-q", "--backend", "cpu", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let ck = out.join(remous::checkpoint::FILE_NAME);
    let start = std::time::Instant::now();
    while !ck.exists() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(50));
    }
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let _ = child.wait();
    assert!(ck.exists(), "the interrupted run left its checkpoint");
    let before = std::fs::read(&ck).unwrap();
    let o = gate(&out, &["--continue"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a checkpoint of another case (`hydrostatic`"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&ck).unwrap(), before);
}

#[test]
fn continue_starts_over_this_cases_unfinished_run_without_a_checkpoint() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    assert!(tank(&out, &[]).status.success());
    // as a run killed before its first checkpoint leaves it
    let path = out.join("run.json");
    let mut js: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    js["status"] = "running".into();
    std::fs::write(&path, serde_json::to_string(&js).unwrap()).unwrap();
    let _ = std::fs::remove_file(out.join(remous::checkpoint::FILE_NAME));
    let o = tank(&out, &["--continue"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let js: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(js["status"], "completed");
}

#[test]
fn resume_takes_no_out() {
    let tmp = tempfile::tempdir().unwrap();
    let m2 = tmp.path().join("m2");
    assert!(tank(&m2, &[]).status.success());
    let other = tmp.path().join("other");
    let o = remous().args(["run", "-q", "--resume"]).arg(&m2).arg("--out").arg(&other).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("takes no --out"), "{}", stderr(&o));
    assert!(!other.exists());
}

fn sweep_file(dir: &Path, file: &str, name: &str, dr: &str) -> std::path::PathBuf {
    let p = dir.join(file);
    let body = format!(
        "[sweep]\nversion = 1\nname = {name:?}\nbackend = \"cpu\"\n[[group]]\ncase = {:?}\nvary = {{ dr = [{dr}] }}\n\
         set = {{ \"case.t_end_s\" = 0.01 }}\n",
        common::case_path("hydrostatic").display().to_string()
    );
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn a_sweep_folder_is_not_replanned_by_another_sweep_file() {
    let tmp = tempfile::tempdir().unwrap();
    let a = sweep_file(tmp.path(), "a.toml", "s", "0.05");
    let b = sweep_file(tmp.path(), "b.toml", "s", "0.04");
    let dir = tmp.path().join("out");
    // --slurm plans the folder and writes the job script without running anything
    let plan = |f: &Path, extra: &[&str]| {
        remous().arg("sweep").arg(f).arg("--out").arg(&dir).arg("--slurm").args(extra).output().unwrap()
    };
    let o = plan(&a, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(dir.join("plan.json")).unwrap();
    // the same file again: fine
    assert!(plan(&a, &[]).status.success());
    let o = plan(&b, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("a.toml") && e.contains("b.toml") && e.contains("--force"), "{e}");
    assert_eq!(std::fs::read(dir.join("plan.json")).unwrap(), before, "plan.json untouched");
    let o = plan(&b, &["--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(std::fs::read(dir.join("plan.json")).unwrap(), before);
}

#[test]
fn a_sweep_name_is_one_safe_path_component() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, hint) in [("../../escape", None), ("a b/c", Some("a_b_c")), ("..", None), ("", None)] {
        let f = sweep_file(tmp.path(), "n.toml", name, "0.05");
        let o = remous().current_dir(tmp.path()).arg("sweep").arg(&f).arg("--slurm").output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{name:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("one path component"), "{}", stderr(&o));
        if let Some(h) = hint {
            assert!(stderr(&o).contains(h), "{}", stderr(&o));
        }
        assert!(!tmp.path().join("escape").exists() && !tmp.path().join("sweeps").exists());
    }
}

#[test]
fn command_line_values_are_blamed_as_such_negative_ones_too() {
    let tmp = tempfile::tempdir().unwrap();
    let case = common::case_path("janosi_d38");
    let refuse = |args: &[&str], want: &[&str]| {
        let o = remous().arg("run").arg(&case).args(args).arg("--out").arg(tmp.path().join("x")).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for w in want {
            assert!(e.contains(w), "{args:?}: wants {w:?} in {e}");
        }
        // never a line of the case file
        assert!(!e.contains("janosi_d38.toml:"), "{args:?}: {e}");
        assert!(!tmp.path().join("x").exists());
    };
    refuse(&["--t-end", "0"], &["--t-end 0", "case.t_end_s", "must be > 0"]);
    refuse(&["--t-end", "-1"], &["--t-end -1", "must be > 0"]);
    refuse(&["--dr", "-1"], &["--dr -1", "numerics.dr_m", "must be > 0"]);
    refuse(&["--cell-reach", "0"], &["--cell-reach 0", "numerics.cell_reach"]);
    refuse(&["--cell-reach-y", "9"], &["--cell-reach-y 9"]);
    // the memory (or cell-count) refusal of a too small spacing names --dr
    refuse(&["--dr", "1e-6"], &["--dr 0.000001", "numerics.dr_m"]);
    refuse(&["--checkpoint-every", "-3"], &["--checkpoint-every", "positive"]);
    // and the case file is still blamed by line where it is at fault
    let bad = tmp.path().join("bad.toml");
    let text = std::fs::read_to_string(&case).unwrap().replace("t_end_s = 0.6", "t_end_s = -0.6");
    std::fs::write(&bad, text).unwrap();
    let o = remous().arg("run").arg(&bad).arg("--out").arg(tmp.path().join("y")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bad.toml:") && stderr(&o).contains("case.t_end_s"), "{}", stderr(&o));
}

/// A sweep file of one group over the hydrostatic tank with `group` as the group's other lines.
fn sweep_with(dir: &Path, group: &str) -> std::path::PathBuf {
    let p = dir.join("g.toml");
    let body = format!(
        "[sweep]\nversion = 1\nname = \"g\"\nbackend = \"cpu\"\n\n[[group]]\ncase = {:?}\n{group}\n",
        common::case_path("hydrostatic").display().to_string()
    );
    std::fs::write(&p, body).unwrap();
    p
}

fn sweep_plan(file: &Path) -> std::process::Output {
    remous().arg("sweep").arg(file).arg("--plan").output().unwrap()
}

#[test]
fn sweep_errors_name_the_sweep_files_own_line_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    // the key's line in the sweep file (`set` on line 8, `vary` on 9), never a line of the
    // generated case
    for (group, want) in [
        ("set = { \"case.t_end_s\" = 0.01 }\nvary = { dr = [\"a\"] }", vec!["line 9", "`vary.dr` = \"a\"", "expected"]),
        (
            "set = { \"case.t_end_s\" = 0.01 }\nvary = { \"numerics.nope\" = [1] }",
            vec!["line 9", "`vary.numerics.nope`", "unknown field"],
        ),
        (
            "set = { \"case.t_end_s\" = 0.01 }\nvary = { dr = [0.05, -0.01] }",
            vec!["line 9", "`vary.dr` = -0.01", "must be > 0"],
        ),
        ("set = { \"case.t_end_s\" = -1.0 }", vec!["line 8", "`set.case.t_end_s` = -1.0", "must be > 0"]),
    ] {
        let f = sweep_with(tmp.path(), group);
        let o = sweep_plan(&f);
        assert_eq!(o.status.code(), Some(2), "{group}: {}", stderr(&o));
        let e = stderr(&o);
        for w in &want {
            assert!(e.contains(w), "{group}: wants {w:?} in {e}");
        }
        assert!(!e.contains("line 1, column 1") && !e.contains("TOML parse error at line"), "{e}");
    }
    // a fault of the base case itself names the base case file and its line
    let bad = tmp.path().join("bad.toml");
    let text =
        std::fs::read_to_string(common::case_path("hydrostatic")).unwrap().replace("c0_m_s = 20.0", "c0_m_s = -20.0");
    std::fs::write(&bad, text).unwrap();
    let p = tmp.path().join("b.toml");
    std::fs::write(
        &p,
        format!("[sweep]\nversion = 1\nname = \"b\"\n[[group]]\ncase = {:?}\n", bad.display().to_string()),
    )
    .unwrap();
    let o = sweep_plan(&p);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("the base case") && stderr(&o).contains("bad.toml:"), "{}", stderr(&o));
}

#[test]
fn silent_no_ops_are_said() {
    let tmp = tempfile::tempdir().unwrap();
    // a closure constant the closure does not use: a warning naming its line
    let case = tmp.path().join("lam.toml");
    let text = std::fs::read_to_string(common::case_path("hydrostatic")).unwrap()
        + "\n[closure]\ntype = \"laminar\"\nc_mu = 0.09\n";
    std::fs::write(&case, &text).unwrap();
    let o = remous()
        .arg("run")
        .arg(&case)
        .args(["--dr", "0.05", "--t-end", "0.01", "-q", "--backend", "cpu", "--out"])
        .arg(tmp.path().join("r"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let line = text.lines().position(|l| l.starts_with("c_mu")).unwrap() + 1;
    assert!(
        stderr(&o).contains(&format!("lam.toml:{line}: `closure.c_mu`: the laminar closure does not use it")),
        "{}",
        stderr(&o)
    );
    // a sweep varying it would plan the same run twice: refused
    let f = sweep_with(tmp.path(), "vary = { \"closure.c_mu\" = [0.09, 0.1] }");
    let o = sweep_plan(&f);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("would be the same run") && stderr(&o).contains("closure.c_mu"), "{}", stderr(&o));
    // ... but not where the closure uses it
    let f = sweep_with(tmp.path(), "set = { closure = \"k-epsilon\" }\nvary = { \"closure.c_mu\" = [0.09, 0.1] }");
    assert!(sweep_plan(&f).status.success());
    // vary = {}: one run, said so
    let f = sweep_with(tmp.path(), "vary = {}");
    let o = sweep_plan(&f);
    assert!(o.status.success() && stderr(&o).contains("varies nothing"), "{}", stderr(&o));
    // one key both set and varied: refused
    let f = sweep_with(tmp.path(), "set = { dr = 0.05 }\nvary = { \"numerics.dr_m\" = [0.05, 0.04] }");
    let o = sweep_plan(&f);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("both set and varied"), "{}", stderr(&o));
}

#[test]
fn validate_says_when_there_is_nothing_to_report_or_no_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let o = remous().args(["validate", "--report-only", "--out"]).arg(tmp.path().join("v")).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no runs recorded"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("FAIL"), "{}", stderr(&o));
    let o = remous()
        .args(["validate", "--from"])
        .arg(tmp.path().join("nonexist"))
        .arg("--out")
        .arg(tmp.path().join("w"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no such folder"), "{}", stderr(&o));
}

#[test]
fn a_run_records_its_mach_number_warns_past_a_tenth_and_writes_the_initial_front() {
    let tmp = tempfile::tempdir().unwrap();
    let slow = tmp.path().join("slow.toml");
    let text =
        std::fs::read_to_string(common::case_path("janosi_d38")).unwrap().replace("c0_m_s = 24.0", "c0_m_s = 8.0");
    std::fs::write(&slow, text).unwrap();
    let run = |case: &Path, out: &str| {
        let o = remous()
            .arg("run")
            .arg(case)
            .args(["--dr", "0.02", "--t-end", "0.2", "-q", "--backend", "cpu", "--out"])
            .arg(tmp.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let js: serde_json::Value =
            serde_json::from_slice(&std::fs::read(tmp.path().join(out).join("run.json")).unwrap()).unwrap();
        (js, stderr(&o))
    };
    let (js, e) = run(&slow, "slow");
    let mach = js["mach_max"].as_f64().unwrap();
    assert!(mach > 0.1, "{js}");
    assert!(e.contains("warning: the largest Mach number"), "{e}");
    let (js, e) = run(&common::case_path("janosi_d38"), "ok");
    let mach = js["mach_max"].as_f64().unwrap();
    assert!(mach > 0.0 && mach < 0.1, "{js}");
    assert!(!e.contains("Mach"), "{e}");
    // front.csv's first row: the front at t = 0 (the reservoir's face, behind the gate), not nan
    let front = std::fs::read_to_string(tmp.path().join("ok").join("front.csv")).unwrap();
    let first = front.lines().nth(1).unwrap();
    let x: f64 = first.split(',').nth(1).unwrap().parse().unwrap();
    assert!(first.starts_with("0.000000,") && x > 0.3 && x < 0.4, "{front}");
}

#[test]
fn flags_that_did_nothing_or_misled_are_refused_or_mended() {
    let tmp = tempfile::tempdir().unwrap();
    let f = sweep_with(tmp.path(), "set = { \"case.t_end_s\" = 0.01, dr = 0.05 }");
    let sweep = |extra: &[&str]| {
        remous().arg("sweep").arg(&f).arg("--out").arg(tmp.path().join("s")).args(extra).output().unwrap()
    };
    for extra in [&["--slurm", "--jobs", "2"][..], &["--plan", "--slurm"][..]] {
        let o = sweep(extra);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
    }
    let o = sweep(&["--jobs", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("at least 1") && !stderr(&o).contains("18446744073709551615"), "{}", stderr(&o));
    // -q: one line per run, at its end
    let o = sweep(&["-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<&str> = std::str::from_utf8(&o.stderr).unwrap().lines().filter(|l| l.starts_with("[1/1]")).collect();
    assert_eq!(lines.len(), 1, "{}", stderr(&o));
    assert!(lines[0].contains("completed"), "{lines:?}");
    // --out naming a file: exit 2 for run, sweep and validate
    let file = tmp.path().join("file");
    std::fs::write(&file, "x").unwrap();
    for args in [
        vec!["run".to_string(), common::case_path("hydrostatic").display().to_string()],
        vec!["sweep".to_string(), f.display().to_string()],
        vec!["validate".to_string()],
    ] {
        let o = remous().args(&args).arg("--out").arg(&file).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("a file, not a folder"), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    // bench: --json into a missing folder refused before any timing; the header names the path
    let gate = common::case_path("janosi_d38");
    let o = remous()
        .arg("bench")
        .arg(&gate)
        .args(["--dr", "0.02", "--backend", "cpu", "--steps", "2", "--warmup", "1", "--json", "/nonexistent/b.json"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "timed before refusing: {}", String::from_utf8_lossy(&o.stdout));
    let o = remous()
        .arg("bench")
        .arg(&gate)
        .args(["--dr", "0.02", "--backend", "cpu", "--steps", "2", "--warmup", "1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("cpu path:") && !out.contains("Cpu: cpu"), "{out}");
    assert!(!out.contains("periodic_wrap"), "a wrap row for a case that is not periodic: {out}");
    if out.contains("% of") {
        assert!(out.contains("Gflop/s peak"), "{out}");
    }
    // every command's --help shows an example
    for cmd in ["run", "validate", "bench", "info", "sweep"] {
        let o = remous().args([cmd, "--help"]).output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.contains("Examples:\n  remous "), "{cmd}: {text}");
    }
}

#[test]
fn slurm_options_are_checked_and_the_script_throttles_and_sizes_its_tasks() {
    // the time limit's forms, checked as Slurm reads them
    use remous::sweep::slurm_seconds as secs;
    assert_eq!(secs("90"), Ok(5400));
    assert_eq!(secs("10:30"), Ok(630));
    assert_eq!(secs("02:00:00"), Ok(7200));
    assert_eq!(secs("1-12"), Ok(129_600));
    assert_eq!(secs("1-00:30"), Ok(88_200));
    assert_eq!(secs("2-01:02:03"), Ok(176_523));
    // (a number too large for the seconds, as the fuzzed command lines found: refused, no panic)
    for bad in ["abc", "99:99:99", "1:60", "1-24", "0", "", "1::2", "-5", "1:2:3:4", "18446744073709551616"] {
        assert!(secs(bad).is_err(), "{bad:?}");
    }
    let tmp = tempfile::tempdir().unwrap();
    let f = sweep_with(tmp.path(), "set = { \"case.t_end_s\" = 0.01 }\nvary = { dr = [0.05, 0.04] }");
    let sweep = |extra: &[&str]| {
        remous()
            .arg("sweep")
            .arg(&f)
            .arg("--out")
            .arg(tmp.path().join("s"))
            .arg("--slurm")
            .args(extra)
            .output()
            .unwrap()
    };
    for (extra, want) in [
        (&["--time", "abc"][..], "--time \"abc\""),
        (&["--time", "99:99:99"][..], "minutes and seconds run to 59"),
        (&["--cpus-per-task", "0"][..], "at least 1"),
        (&["--max-parallel", "0"][..], "at least 1"),
    ] {
        let o = sweep(extra);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{extra:?}: {}", stderr(&o));
        assert!(!tmp.path().join("s").join("sweep.sbatch").exists(), "{extra:?} wrote the script");
    }
    // no --time: one from the plan, said so; the memory from the largest run; the throttle
    let o = sweep(&["--max-parallel", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("no --time: each task gets 0:10:00"), "{}", stderr(&o));
    let script = std::fs::read_to_string(tmp.path().join("s").join("sweep.sbatch")).unwrap();
    for line in
        ["#SBATCH --array=0-1%3", "#SBATCH --time=0:10:00", "#SBATCH --mem=1024M", "#SBATCH --signal=B:USR1@120"]
    {
        assert!(script.contains(line), "{line}: {script}");
    }
    // GPUs asked for runs on the CPU path: said so
    let o = sweep(&["--gpus-per-task", "1", "--time", "5"]);
    assert!(o.status.success() && stderr(&o).contains("warning: --gpus-per-task with the CPU path"), "{}", stderr(&o));
    let script = std::fs::read_to_string(tmp.path().join("s").join("sweep.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --time=5\n") && script.contains("--signal=B:USR1@75"), "{script}");
    assert!(std::process::Command::new("bash")
        .arg("-n")
        .arg(tmp.path().join("s").join("sweep.sbatch"))
        .status()
        .unwrap()
        .success());
}

#[test]
fn a_killed_run_is_told_alike_by_the_sweep_and_its_status() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("k.toml");
    let body = format!(
        "[sweep]\nversion = 1\nname = \"k\"\nbackend = \"cpu\"\n[[group]]\ncase = {:?}\nset = {{ dr = 0.01, \"case.t_end_s\" = 0.3 }}\n",
        common::case_path("janosi_d38").display().to_string()
    );
    std::fs::write(&p, body).unwrap();
    let dir = tmp.path().join("s");
    // the run is killed (SIGKILL) after its first checkpoints
    let o =
        remous().arg("sweep").arg(&p).arg("--out").arg(&dir).env("REMOUS_FAULT", "KILL@step:1500").output().unwrap();
    let e = stderr(&o);
    assert!(e.contains("interrupted (killed by signal 9; its checkpoint resumes)"), "{e}");
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("1 interrupted") && table.contains("0 failed"), "{table}");
    let st = remous().args(["sweep", "status"]).arg(&dir).output().unwrap();
    let table = String::from_utf8_lossy(&st.stdout);
    assert!(table.contains("1 interrupted") && table.contains("0 failed"), "{table}");
    // the same command goes on, and run.json records the hard stop
    let o = remous().arg("sweep").arg(&p).arg("--out").arg(&dir).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let run = std::fs::read_dir(&dir).unwrap().flatten().find(|e| e.path().join("run.json").exists()).unwrap().path();
    let js: serde_json::Value = serde_json::from_slice(&std::fs::read(run.join("run.json")).unwrap()).unwrap();
    assert_eq!(js["status"], "completed");
    assert!(js["interruptions"][0]["signal"].as_str().unwrap().starts_with("hard stop"), "{js}");
}

#[test]
fn memory_limits_are_weighed_and_a_failed_allocation_ends_with_a_message() {
    // an address-space limit MemAvailable does not show: refused before anything is allocated
    let sh = |limit_kib: u64, args: &str| {
        let o = std::process::Command::new("bash")
            .arg("-c")
            .arg(format!("ulimit -v {limit_kib} && exec {} {args}", env!("CARGO_BIN_EXE_remous")))
            .output()
            .unwrap();
        (o.status.code(), stderr(&o))
    };
    let case = common::case_path("janosi_d38").display().to_string();
    let out = tempfile::tempdir().unwrap();
    let (code, e) = sh(6_000_000, &format!("run {case} --dr 1e-4 --backend cpu -q --out {}/a", out.path().display()));
    assert_eq!(code, Some(2), "{e}");
    assert!(e.contains("--dr 0.0001") && e.contains("ulimits"), "{e}");
    // a limit the estimate passes but the run's allocations do not: a message and exit 1, never
    // the allocator's abort and backtrace
    let (code, e) = sh(
        350_000,
        &format!("run {case} --dr 0.0005 --t-end 0.00005 --backend cpu -q --out {}/b", out.path().display()),
    );
    assert!(matches!(code, Some(1) | Some(2)), "{code:?}: {e}");
    assert!(e.starts_with("error: "), "{e}");
    assert!(!e.contains("memory allocation of") && !e.contains("backtrace"), "{e}");
}
