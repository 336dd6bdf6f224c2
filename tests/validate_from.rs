//! `remous validate --from`: a run made by a sweep (its VTU snapshots at the suite's output
//! times) gives the record the suite makes by running it itself, and a run of another case is
//! refused.

use remous::case::{Case, Overrides};
use remous::validate::{sweep_case, Options, Runner, Suite, Visit};
use remous::{Backend, RunOptions};
use std::path::Path;

fn opts(dir: &Path, from: Option<&Path>) -> Options {
    Options {
        suite: Suite::Quick,
        backend: Backend::Cpu,
        closures: vec![],
        out_dir: dir.to_path_buf(),
        fresh: false,
        report_only: false,
        progress: false,
        from: from.map(Path::to_path_buf),
        emit_sweep: None,
        choices: None,
        runs: None,
    }
}

fn case(closure: &str) -> Case {
    let ov = Overrides {
        dr_m: Some(0.008),
        t_end_s: Some(0.12),
        closure: Some(<remous::case::ClosureKind as clap::ValueEnum>::from_str(closure, false).unwrap()),
        ..Default::default()
    };
    Case::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/janosi_d38.toml"), &ov).expect("case")
}

const TIMES: [f64; 4] = [0.03, 0.06, 0.09, 0.12];
const KEEP: [f64; 2] = [0.06, 0.12];

fn comparable(r: &remous::validate::Record) -> serde_json::Value {
    let mut v = serde_json::to_value(r).expect("record");
    for k in ["wall_time_s", "adapter"] {
        v[k] = serde_json::Value::Null;
    }
    v
}

#[test]
fn a_sweep_run_gives_the_record_of_the_suite_run() {
    for closure in ["laminar", "k-epsilon"] {
        let d = tempfile::tempdir().unwrap();
        // the field a visitor reads, as the suite's ratio figures do
        let visit = |v: Visit| {
            let k = v.h.fields.iter().find(|f| f.0 == "k").map_or(0.0, |f| f.1.iter().sum::<f32>() as f64);
            v.rec.measures.push((format!("k at {}", v.h.t), k));
        };
        let direct = Runner::new(opts(&d.path().join("a"), None))
            .unwrap()
            .simulate("gate", case(closure), &TIMES, &KEEP, visit)
            .unwrap();
        // the run as a sweep makes it: the suite's case, its output times, VTU only
        let mut c = case(closure);
        c.output.times_s = TIMES.to_vec();
        c.output.interval_s = None;
        let sweep = d.path().join("sweep");
        remous::run(&sweep_case(&c), &RunOptions::new(sweep.join("gate"), Backend::Cpu)).unwrap();
        let from = Runner::new(opts(&d.path().join("b"), Some(&sweep)))
            .unwrap()
            .simulate("gate", case(closure), &TIMES, &KEEP, visit)
            .unwrap();
        assert!(direct.ok() && direct.surfaces.len() == 2, "{closure}");
        assert_eq!(comparable(&from), comparable(&direct), "{closure}");
        // another case: refused, naming the folder
        let other = Runner::new(opts(&d.path().join("c"), Some(&sweep))).unwrap().simulate(
            "gate",
            case(if closure == "laminar" { "constant" } else { "laminar" }),
            &TIMES,
            &KEEP,
            |_| {},
        );
        let msg = other.map(|r| r.status).unwrap_err().to_string();
        assert!(msg.contains("another case") && msg.contains("gate"), "{msg}");
    }
}

#[test]
fn a_run_the_sweep_has_not_completed_is_reported_as_not_run() {
    let d = tempfile::tempdir().unwrap();
    let sweep = d.path().join("sweep");
    std::fs::create_dir_all(sweep.join("gate")).unwrap();
    // not made yet: no folder for it
    let mut r = Runner::new(opts(&d.path().join("a"), Some(&sweep))).unwrap();
    let rec = r.simulate("other", case("laminar"), &TIMES, &KEEP, |_| {}).unwrap();
    assert!(!rec.ok() && rec.status.contains("not run"), "{}", rec.status);
    // under way (run.json "running")
    std::fs::write(sweep.join("gate/run.json"), r#"{"status": "running"}"#).unwrap();
    let rec = r.simulate("gate", case("laminar"), &TIMES, &KEEP, |_| {}).unwrap();
    assert!(!rec.ok() && rec.status.contains("not run"), "{}", rec.status);
    // a run.json that does not parse is an error, not a run to wait for
    std::fs::write(sweep.join("gate/run.json"), "{").unwrap();
    let mut r = Runner::new(opts(&d.path().join("b"), Some(&sweep))).unwrap();
    let err = r.simulate("gate", case("laminar"), &TIMES, &KEEP, |_| {}).map(|r| r.status).unwrap_err();
    assert!(err.to_string().contains("does not parse"), "{err}");
}

#[test]
fn the_full_suite_emits_a_sweep_file_that_reads() {
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("full.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_remous"))
        .args(["validate", "--suite", "full", "--backend", "cpu", "--emit-sweep"])
        .arg(&file)
        .arg("--out")
        .arg(d.path().join("v"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // every run once, under a name of its own (the grid study's runs are not the ranking's)
    let plan =
        std::process::Command::new(env!("CARGO_BIN_EXE_remous")).args(["sweep", "--plan"]).arg(&file).output().unwrap();
    let text = String::from_utf8_lossy(&plan.stdout);
    assert!(plan.status.success(), "{}{}", text, String::from_utf8_lossy(&plan.stderr));
    assert!(text.contains("d38-k-epsilon-4mm-grid") && text.contains("d38-sps-1mm"), "{text}");
    assert!(text.contains("51 runs"), "{text}");
}

#[test]
fn numbers_read_back_from_records_hold_every_digit() {
    // values of a quick suite's checks that serde_json's default float parser read back one
    // unit in the last place off: a report rendered from records then differed from the run's
    let v: Vec<f64> =
        vec![1.2157770256408928, 0.04033123185799847, 0.0061906723924047835, 1.2220160974702001, 0.1 + 0.2];
    let text = serde_json::to_string(&v).unwrap();
    let back: Vec<f64> = serde_json::from_str(&text).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&back), bits(&v), "{text}");
}
