//! Sweep files: expansion (product, zip, set, dotted keys), the errors of a bad file, a local
//! sweep whose runs match `remous run`'s byte for byte and are skipped when run again, the
//! status table, and the Slurm job-array script.

use std::path::{Path, PathBuf};
use std::process::Command;

fn remous() -> Command {
    Command::new(env!("CARGO_BIN_EXE_remous"))
}

fn gate() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/janosi_d38.toml").display().to_string()
}

fn write(dir: &Path, body: &str) -> PathBuf {
    let p = dir.join("s.toml");
    std::fs::write(&p, format!("[sweep]\nversion = 1\nname = \"t\"\nbackend = \"cpu\"\n{body}")).unwrap();
    p
}

#[test]
fn a_sweep_file_expands_into_named_checked_runs() {
    let d = tempfile::tempdir().unwrap();
    let body = format!(
        "[[group]]\ncase = \"{}\"\nvary = {{ closure = [\"laminar\", \"k-epsilon\"], dr = [0.01, 0.008] }}\n\
         set = {{ \"case.t_end_s\" = 0.05 }}\n\
         [[group]]\ncase = \"{}\"\nname = \"zipped\"\nmode = \"zip\"\n\
         vary = {{ \"numerics.kernel\" = [\"wendland-c2\", \"cubic\"], \"wall.1.motion.velocity_m_s\" = [[0.0, 1.0], [0.0, 2.0]] }}\n",
        gate(),
        gate()
    );
    let p = remous::sweep::plan(&write(d.path(), &body)).unwrap();
    let names: Vec<&str> = p.runs.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "janosi_d38_closure-laminar_dr-0.01",
            "janosi_d38_closure-laminar_dr-0.008",
            "janosi_d38_closure-k-epsilon_dr-0.01",
            "janosi_d38_closure-k-epsilon_dr-0.008",
            "zipped_kernel-wendland-c2_velocity_m_s-0.0x1.0",
            "zipped_kernel-cubic_velocity_m_s-0.0x2.0",
        ]
    );
    let c = p.runs[3].case.as_ref().unwrap();
    assert_eq!((c.numerics.dr_m, c.case.t_end_s, c.closure.kind.name()), (0.008, 0.05, "k-epsilon"));
    let z = p.runs[5].case.as_ref().unwrap();
    assert_eq!(z.numerics.kernel.name(), "cubic");
    assert_eq!(z.wall[1].motion.as_ref().unwrap().velocity_m_s, [0.0, 2.0]);
    // cost: the particles the case builds, steps at the acoustic limit
    assert_eq!(p.runs[0].particles, remous::geometry::build(p.runs[0].case.as_ref().unwrap()).len());
    assert!(p.runs[1].particles > p.runs[0].particles && p.runs[1].steps_estimate > p.runs[0].steps_estimate);
    let out = remous().args(["sweep", "--plan"]).arg(d.path().join("s.toml")).output().unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && table.contains("6 runs") && table.contains("zipped_kernel-cubic"), "{table}");
}

#[test]
fn a_bad_sweep_file_is_refused_with_what_is_wrong() {
    let d = tempfile::tempdir().unwrap();
    let g = gate();
    for (body, says) in [
        (
            format!(
                "[[group]]\ncase = \"{g}\"\nmode = \"zip\"\nvary = {{ closure = [\"laminar\"], dr = [0.01, 0.02] }}"
            ),
            "has 2 values, not 1",
        ),
        (format!("[[group]]\ncase = \"{g}\"\nvary = {{ \"numerics.spacing\" = [0.01] }}"), "spacing"),
        (format!("[[group]]\ncase = \"{g}\"\nvary = {{ dr = [-0.01] }}"), "dr_m"),
        (format!("[[group]]\ncase = \"{g}\"\nvary = {{ dr = [] }}"), "a non-empty list"),
        (format!("[[group]]\ncase = \"{g}\"\n[[group]]\ncase = \"{g}\""), "two runs are named"),
        (format!("[[group]]\ncase = \"{g}\"\nvary = {{ \"wall.9.x_m\" = [0.1] }}"), "index 9 past"),
        ("[[group]]\ncase = \"nowhere.toml\"".to_string(), "nowhere.toml"),
        (String::new(), "nothing to run"),
    ] {
        let p = write(d.path(), &body);
        let out = remous().args(["sweep", "--plan"]).arg(&p).output().unwrap();
        let msg = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {msg}");
        assert!(msg.contains(says) && msg.contains("s.toml"), "{body}: says `{says}`: {msg}");
    }
    std::fs::write(d.path().join("v.toml"), "[sweep]\nversion = 2\nname = \"t\"\n").unwrap();
    let out = remous().args(["sweep", "--plan"]).arg(d.path().join("v.toml")).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("version 1"));
}

#[test]
fn a_local_sweep_matches_remous_run_and_skips_what_is_done() {
    let d = tempfile::tempdir().unwrap();
    let body = format!(
        "[[group]]\ncase = \"{}\"\nvary = {{ closure = [\"laminar\", \"k-epsilon\"] }}\nset = {{ dr = 0.01, t_end = 0.06 }}\n",
        gate()
    );
    let s = write(d.path(), &body);
    let sw = d.path().join("sw");
    let status = || remous().args(["sweep", "status"]).arg(&sw).output().unwrap();
    let out = remous().arg("sweep").arg(&s).args(["--jobs", "2", "--out"]).arg(&sw).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let st = status();
    let table = String::from_utf8_lossy(&st.stdout);
    assert!(st.status.success() && table.contains("2 runs: 2 completed"), "{table}");
    // the sweep gave each run cores / 2 threads (at least one); the references run at one more,
    // so the comparison also says that a run's files do not depend on its number of threads
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = ((cores / 2).max(1) + 1).to_string();
    for name in ["janosi_d38_closure-laminar", "janosi_d38_closure-k-epsilon"] {
        let r = d.path().join(format!("ref-{name}"));
        let o = remous()
            .env("RAYON_NUM_THREADS", &threads)
            .arg("run")
            .arg(sw.join("cases").join(format!("{name}.toml")))
            .args(["--backend", "cpu", "-q", "--out"])
            .arg(&r)
            .output()
            .unwrap();
        assert!(o.status.success());
        for e in std::fs::read_dir(&r).unwrap() {
            let p = e.unwrap().path();
            let f = p.file_name().unwrap().to_owned();
            if f != "run.json" {
                assert!(std::fs::read(&p).unwrap() == std::fs::read(sw.join(name).join(&f)).unwrap(), "{name}/{f:?}");
            }
        }
    }
    let again = remous().arg("sweep").arg(&s).args(["--out"]).arg(&sw).output().unwrap();
    let msg = String::from_utf8_lossy(&again.stderr);
    assert!(again.status.success() && msg.matches("complete already").count() == 2, "{msg}");
    // a run whose process is gone, its run.json still saying running: interrupted, and the
    // status is not 0
    let js = sw.join("janosi_d38_closure-laminar/run.json");
    let text = std::fs::read_to_string(&js).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["status"] = "running".into();
    v["pid"] = 999_999_999u64.into();
    std::fs::write(&js, v.to_string()).unwrap();
    std::fs::write(sw.join("janosi_d38_closure-laminar/checkpoint.bin"), b"x").unwrap();
    let st = status();
    let table = String::from_utf8_lossy(&st.stdout);
    assert!(!st.status.success() && table.contains("1 interrupted"), "{table}");
}

#[test]
fn the_slurm_script_runs_one_task_per_run_that_resumes() {
    let d = tempfile::tempdir().unwrap();
    let body = format!("[[group]]\ncase = \"{}\"\nvary = {{ dr = [0.01, 0.008, 0.006] }}\n", gate());
    let s = write(d.path(), &body);
    let sw = d.path().join("sw");
    let out = remous()
        .arg("sweep")
        .arg(&s)
        .args([
            "--slurm",
            "--partition",
            "gpu",
            "--time",
            "02:00:00",
            "--gpus-per-task",
            "1",
            "--cpus-per-task",
            "4",
            "--out",
        ])
        .arg(&sw)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let script = std::fs::read_to_string(sw.join("sweep.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-2",
        "#SBATCH --requeue",
        "#SBATCH --signal=B:USR1@120",
        "#SBATCH --mem=1024M",
        "trap near_limit USR1",
        "scontrol requeue",
        "#SBATCH --partition='gpu'",
        "#SBATCH --time=02:00:00",
        "#SBATCH --gpus-per-task=1",
        "#SBATCH --cpus-per-task=4",
        "--continue",
    ] {
        assert!(script.contains(line), "{line}: {script}");
    }
    assert_eq!(std::fs::read_to_string(sw.join("runs.txt")).unwrap().lines().count(), 3);
    let syntax = Command::new("bash").arg("-n").arg(sw.join("sweep.sbatch")).status().unwrap();
    assert!(syntax.success());
}

/// The shipped sweep files plan as they say; the full study's is what `remous validate --suite
/// full --emit-sweep` writes now (so a sweep of it feeds `--from`); the closures' sweep runs
/// through at a coarse spacing.
#[test]
fn the_shipped_sweep_files_plan_and_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let closures = remous::sweep::plan(&root.join("sweeps/closures-4mm.toml")).unwrap();
    assert_eq!(closures.runs.len(), remous::case::ClosureKind::ALL.len());
    assert!(closures.runs.iter().all(|r| r.case.as_ref().unwrap().numerics.dr_m == 0.004));
    let full = remous::sweep::plan(&root.join("sweeps/full.toml")).unwrap();
    assert_eq!(full.runs.len(), 51);
    // emitted afresh: the same file and cases
    let d = tempfile::tempdir().unwrap();
    let o = remous()
        .args(["validate", "--suite", "full", "--emit-sweep"])
        .arg(d.path().join("full.toml"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shipped = std::fs::read_to_string(root.join("sweeps/full.toml")).unwrap();
    let fresh = std::fs::read_to_string(d.path().join("full.toml")).unwrap();
    let body = |t: &str| t.lines().skip_while(|l| l.starts_with('#')).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&shipped), body(&fresh), "sweeps/full.toml is stale: emit it again");
    for r in &full.runs {
        let a = std::fs::read(root.join("sweeps/full-cases").join(format!("{}.toml", r.name))).unwrap();
        let b = std::fs::read(d.path().join("full-cases").join(format!("{}.toml", r.name))).unwrap();
        assert!(a == b, "sweeps/full-cases/{}.toml is stale: emit the full suite's sweep again", r.name);
    }
    // the closures' sweep at 3 cm to 0.01 s, two at a time
    let text = std::fs::read_to_string(root.join("sweeps/closures-4mm.toml"))
        .unwrap()
        .replace("../cases/janosi_d38.toml", &gate())
        .replace("\"numerics.dr_m\" = 0.004", "\"numerics.dr_m\" = 0.03, \"case.t_end_s\" = 0.01");
    let f = d.path().join("c.toml");
    std::fs::write(&f, text).unwrap();
    let o =
        remous().arg("sweep").arg(&f).args(["--jobs", "2", "-q", "--out"]).arg(d.path().join("c")).output().unwrap();
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{table}{}", String::from_utf8_lossy(&o.stderr));
    assert!(table.contains("8 runs: 8 completed"), "{table}");
}
