//! The `remous` binary: outputs of a run, run.json, the .pvd index, bad input, folder safety.

mod common;
use assert_cmd::Command;
use std::path::Path;

fn remous() -> Command {
    Command::cargo_bin("remous").unwrap()
}

fn small_run(out: &Path) {
    remous()
        .args([
            "run",
            common::case_path("janosi_d38").to_str().unwrap(),
            "--backend",
            "cpu",
            "--dr",
            "0.01",
            "--t-end",
            "0.02",
        ])
        .arg("--out")
        .arg(out)
        .assert()
        .success();
}

#[test]
fn run_writes_every_output() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    small_run(&out);
    for f in [
        "particles_0000.vtu",
        "particles_0001.vtu",
        "particles.pvd",
        "frame_0000.png",
        "frame_0001.png",
        "surface_0000.csv",
        "surface_0001.csv",
        "front.csv",
        "energy.csv",
        "probes.csv",
        "run.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    for key in [
        "case",
        "version",
        "backend",
        "adapter",
        "closure",
        "particles",
        "steps",
        "dt_min",
        "dt_max",
        "wall_time_s",
        "particle_steps_per_second",
        "escaped_particles",
    ] {
        assert!(json.get(key).is_some(), "run.json lacks {key}");
    }
    assert_eq!(json["case"], "janosi_d38");
    assert_eq!(json["backend"], "cpu");
    assert_eq!(json["status"], "completed");
    assert!(json["steps"].as_u64().unwrap() > 0);
    // the grid sets the order of every sum: the case's default, 2 x 2
    assert_eq!((json["cell_reach"].as_u64(), json["cell_reach_y"].as_u64()), (Some(2), Some(2)));
    assert!(json["dt_min"].as_f64().unwrap() > 0.0 && json["dt_min"].as_f64() <= json["dt_max"].as_f64());
    // the machine it ran on: the processor, the threads of the CPU path and the system
    let machine = json["machine"].as_str().unwrap();
    assert!(machine.contains(" logical CPUs, ") && machine.contains(std::env::consts::OS), "{machine}");
    // the .pvd lists every .vtu, in time order
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    let mut vtus: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".vtu"))
        .collect();
    vtus.sort();
    assert_eq!(vtus.len(), 2);
    for v in &vtus {
        assert!(pvd.contains(&format!("file=\"{v}\"")), "{v} not in the .pvd");
    }
    // front.csv: header, then t and x as the first two columns at every output time
    let front = std::fs::read_to_string(out.join("front.csv")).unwrap();
    let mut lines = front.lines();
    assert!(lines.next().unwrap().starts_with("t_s,front_x_m"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2);
    assert!(rows[1].starts_with("0.020000,"));
    // the PNG decodes
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(out.join("frame_0001.png")).unwrap()));
    let info = dec.read_info().unwrap();
    assert_eq!(info.info().width, 1000);
}

#[test]
fn identical_runs_give_identical_snapshots() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    small_run(&a);
    small_run(&b);
    for f in ["particles_0001.vtu", "surface_0001.csv", "front.csv", "energy.csv", "frame_0001.png"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
}

#[test]
fn a_bad_case_exits_2_names_key_and_line_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let bad = common::root().join("tests/bad_cases/negative_dr.toml");
    remous()
        .args(["run", bad.to_str().unwrap(), "--out"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicates::str::contains("negative_dr.toml:16: `numerics.dr_m`: particle spacing must be > 0 m"));
    assert!(!out.exists(), "a bad case must write nothing");
}

#[test]
fn a_non_empty_output_folder_is_refused_without_force() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let case = common::case_path("janosi_d38");
    let args = ["run", case.to_str().unwrap(), "--backend", "cpu", "--dr", "0.01", "--t-end", "0.005", "--out"];
    remous().args(args).arg(&out).assert().code(2).stderr(predicates::str::contains("--force"));
    assert!(!out.join("run.json").exists());
    remous().args(args).arg(&out).arg("--force").assert().success();
    assert!(out.join("run.json").exists());
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "mine", "--force only replaces remous outputs");
}

#[test]
fn an_unknown_name_lists_the_valid_ones() {
    let case = common::case_path("janosi_d38");
    remous()
        .args(["run", case.to_str().unwrap(), "--kernel", "gauss"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("quartic").and(predicates::str::contains("wendland-c2")));
    remous()
        .args(["run", case.to_str().unwrap(), "--closure", "k-omega"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("laminar"));
}

#[test]
fn info_lists_backends_and_models() {
    remous()
        .arg("info")
        .assert()
        .success()
        .stdout(predicates::str::contains("cpu").and(predicates::str::contains("quartic")));
}

use predicates::prelude::PredicateBooleanExt;

/// A run that turns non-finite stops with the step, the time and the field, exit status 1,
/// and leaves the last good snapshot; on both paths. c0 = 1e20 m/s overflows the f32
/// equation of state (B = rho0 c0^2 / 7 > f32::MAX) within the first steps.
#[test]
fn a_run_that_blows_up_names_step_time_and_field_and_keeps_the_last_good_state() {
    let src = std::fs::read_to_string(common::case_path("hydrostatic"))
        .unwrap()
        .replace("c0_m_s = 20.0", "c0_m_s = 1.0e20")
        .replace("dr_m = 0.01", "dr_m = 0.05");
    assert!(src.contains("1.0e20"));
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("blow_up.toml");
    std::fs::write(&case, src).unwrap();
    let mut backends = vec!["cpu"];
    if common::gpu_context().is_some() {
        backends.push("gpu");
    }
    for b in backends {
        let out = tmp.path().join(b);
        let o = remous().arg("run").arg(&case).args(["--backend", b, "-q", "--out"]).arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{b}: {err}");
        assert!(err.contains("non-finite") && err.contains("at step") && err.contains("t = "), "{b}: {err}");
        assert!(err.contains("particles_last_good.vtu"), "{b}: {err}");
        let vtu = remous::output::vtu::read_vtu(&out.join("particles_last_good.vtu")).unwrap();
        assert!(vtu.time >= 0.0 && vtu.points > 0, "{b}");
        assert!(vtu.arrays.iter().all(|a| a.2.iter().all(|v| v.is_finite())), "{b}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        assert!(summary["status"].as_str().unwrap().starts_with("failed: non-finite"), "{b}");
        println!("{b}: {}", err.trim());
    }
}

/// An output folder that cannot be made fails the run with the path and its cause, named once.
#[test]
fn run_names_an_output_folder_it_cannot_make() {
    let case = common::case_path("janosi_d38");
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a_file");
    std::fs::write(&file, "").unwrap();
    let out = file.join("out");
    let got = remous()
        .args(["run", case.to_str().unwrap(), "--backend", "cpu", "--dr", "0.01", "--t-end", "0.001", "--out"])
        .arg(&out)
        .assert()
        .code(1)
        .get_output()
        .stderr
        .clone();
    let err = String::from_utf8(got).unwrap();
    assert!(err.contains("i/o error in") && err.contains("a_file"), "{err}");
    assert_eq!(err.matches("(os error").count(), 1, "{err}");
}

/// `remous bench --steps 0` is refused before anything runs: no steps cannot give a time per step.
#[test]
fn bench_refuses_zero_steps() {
    let case = common::case_path("janosi_d38");
    remous()
        .args(["bench", case.to_str().unwrap(), "--backend", "cpu", "--dr", "0.01", "--steps", "0"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--steps"))
        .stdout(predicates::str::is_empty());
}

/// `remous bench --json` writes one object per row with the keys docs/performance.md lists; with `--repeat` the
/// median of the rounds and every round's figure; laminar's cost relative to itself is 1.
#[test]
fn cell_reach_is_overridden_and_checked_from_the_command_line() {
    let case = common::case_path("janosi_d38");
    let tmp = tempfile::tempdir().unwrap();
    let json = tmp.path().join("bench.json");
    remous()
        .args(["bench", case.to_str().unwrap(), "--backend", "cpu", "--dr", "0.01", "--steps", "2", "--warmup", "0"])
        .args(["--cell-reach", "1", "--json"])
        .arg(&json)
        .assert()
        .success()
        .stdout(predicates::str::contains("cell reach 1"));
    let rows: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(rows[0]["cell_reach"], 1);
    remous()
        .args(["bench", case.to_str().unwrap(), "--backend", "cpu", "--dr", "0.01", "--steps", "2", "--warmup", "0"])
        .args(["--cell-reach", "4", "--cell-reach-y", "1", "--json"])
        .arg(&json)
        .assert()
        .success()
        .stdout(predicates::str::contains("cell reach 4 x 1"));
    let rows: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!((rows[0]["cell_reach"].as_u64(), rows[0]["cell_reach_y"].as_u64()), (Some(4), Some(1)));
    // short, bounded and into the temporary folder, should the refusal regress
    let out = tmp.path().join("refused");
    let bounded = ["--dr", "0.01", "--t-end", "0.001", "--out", out.to_str().unwrap()];
    remous()
        .args(["run", case.to_str().unwrap(), "--backend", "cpu", "--cell-reach", "5"])
        .args(bounded)
        .timeout(std::time::Duration::from_secs(120))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("numerics.cell_reach").and(predicates::str::contains("must be 1 to 4")));
    remous()
        .args(["run", case.to_str().unwrap(), "--backend", "cpu", "--cell-reach-y", "0"])
        .args(bounded)
        .timeout(std::time::Duration::from_secs(120))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("numerics.cell_reach_y").and(predicates::str::contains("must be 1 to 4")));
}

#[test]
fn bench_writes_its_table_as_json_with_repeats() {
    let tmp = tempfile::tempdir().unwrap();
    let json = tmp.path().join("bench.json");
    let out = remous()
        .args(["bench", common::case_path("janosi_d38").to_str().unwrap(), "--backend", "cpu", "--dr", "0.01"])
        .args(["--steps", "3", "--warmup", "1", "--closures", "laminar,k-epsilon", "--repeat", "3", "--json"])
        .arg(&json)
        .assert()
        .success();
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("median of 3 rounds"), "{stdout}");
    let rows: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(rows.len(), 2);
    for key in [
        "backend",
        "adapter",
        "closure",
        "particles",
        "steps",
        "ms_per_step",
        "particle_steps_per_second",
        "bytes_per_particle",
        "cell_reach",
    ] {
        assert!(rows.iter().all(|r| r.get(key).is_some()), "no key {key}");
    }
    for r in &rows {
        let rounds: Vec<f64> =
            r["ms_per_step_rounds"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(rounds.len(), 3);
        assert_eq!(r["repeats"], 3);
        let mut s = rounds.clone();
        s.sort_by(|a, b| a.total_cmp(b));
        assert_eq!(r["ms_per_step"].as_f64().unwrap(), s[1], "the median round");
        let n = r["particles"].as_f64().unwrap();
        let pss = r["particle_steps_per_second"].as_f64().unwrap();
        assert!((pss - n / (s[1] * 1e-3)).abs() <= 1e-9 * pss);
    }
    assert_eq!(rows[0]["closure"], "laminar");
    assert_eq!(rows[0]["cell_reach"], 2, "the case's default");
    assert_eq!(rows[0]["cost_vs_laminar"].as_f64(), Some(1.0));
    assert_eq!(rows[1]["closure"], "k-epsilon");
    assert!(rows[1]["cost_vs_laminar"].as_f64().unwrap() > 0.0);
    // the neighbour passes' arithmetic: forces (twice a step) and wall_extrapolation, counted;
    // k-epsilon's forces loop sums more per pair than laminar's on the same particles
    let flops = |r: &serde_json::Value, pass: &str| {
        r["pass_flops"].as_array().unwrap().iter().find(|p| p[0] == pass).map(|p| p[1].as_f64().unwrap())
    };
    for r in &rows {
        assert!(flops(r, "forces").unwrap() > 0.0 && flops(r, "wall_extrapolation").unwrap() > 0.0, "{r}");
        assert_eq!(flops(r, "bin"), None, "not a neighbour pass");
    }
    assert!(flops(&rows[1], "forces").unwrap() > 1.2 * flops(&rows[0], "forces").unwrap());
    assert!(stdout.contains("Gflop/s"), "{stdout}");
    if std::path::Path::new("/proc/cpuinfo").exists() {
        assert!(stdout.contains("% of"), "the fraction of the peak: {stdout}");
    }
}

/// `validate --choices` names the sensitivity suite's choices: an unknown one is refused with the
/// list, and the flag is refused beside another suite, before anything runs.
#[test]
fn validate_choices_are_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("v");
    remous()
        .args(["validate", "--suite", "sensitivity", "--backend", "cpu", "--choices", "wall law,no such choice"])
        .arg("--out")
        .arg(&out)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .code(2)
        .stderr(
            predicates::str::contains("no choice `no such choice`")
                .and(predicates::str::contains("gate one frame late")),
        );
    remous()
        .args(["validate", "--suite", "quick", "--backend", "cpu", "--choices", "wall law"])
        .arg("--out")
        .arg(&out)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--choices is for the sensitivity suite"));
    assert!(!out.join("runs").exists(), "a refused validate ran something");
}

#[test]
fn validate_runs_only_the_runs_named() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("v");
    remous()
        .args(["validate", "--suite", "quick", "--backend", "cpu", "--runs", "hydrostatic,no-such-run"])
        .arg("--out")
        .arg(&out)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("no run `no-such-run`").and(predicates::str::contains("d38-laminar-8mm")));
    assert!(!out.join("runs").exists(), "a refused validate ran something");
    let a = remous()
        .args(["validate", "--suite", "quick", "--backend", "cpu", "-q", "--runs", "hydrostatic"])
        .arg("--out")
        .arg(&out)
        .timeout(std::time::Duration::from_secs(600))
        .assert();
    let err = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(err.contains("d38-laminar-8mm: no record, not run (not in --runs)"), "{err}");
    let runs: Vec<String> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(runs, ["hydrostatic.json.gz"], "only the run named was made");
    assert!(std::fs::read_to_string(out.join("report.md")).unwrap().contains("hydrostatic"));
}
