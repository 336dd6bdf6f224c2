//! A validation run interrupted (SIGINT during a batch, and during an output's analysis) goes on
//! from its checkpoint when the suite runs again, and its record is the uninterrupted run's
//! (wall time aside). One test in its own binary: it sets REMOUS_FAULT and the signal flag of
//! this process.

use remous::case::{Case, Overrides};
use remous::validate::{Options, Runner, Suite, Visit};
use remous::{Backend, RunError};
use std::path::Path;

fn opts(dir: &Path) -> Options {
    Options {
        suite: Suite::Quick,
        backend: Backend::Cpu,
        closures: vec![],
        out_dir: dir.to_path_buf(),
        fresh: false,
        report_only: false,
        progress: false,
        from: None,
        emit_sweep: None,
        choices: None,
        runs: None,
    }
}

fn case() -> Case {
    let ov = Overrides { dr_m: Some(0.008), t_end_s: Some(0.12), ..Default::default() };
    Case::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/janosi_d38.toml"), &ov).expect("case")
}

const TIMES: [f64; 6] = [0.02, 0.04, 0.06, 0.08, 0.1, 0.12];
const KEEP: [f64; 2] = [0.06, 0.1];

fn without_wall_time(r: &remous::validate::Record) -> serde_json::Value {
    let mut v = serde_json::to_value(r).expect("record");
    v["wall_time_s"] = serde_json::Value::Null;
    v
}

#[test]
fn an_interrupted_validation_run_resumes_to_the_same_record() {
    remous::signals::install();
    let a = tempfile::tempdir().expect("tempdir");
    // the measure visitors write, as the suite's do: one per output
    let visit = |v: Visit| v.rec.measures.push((format!("t{}", v.h.t), v.h.ps.pos[0][1] as f64));
    let reference = Runner::new(opts(a.path())).unwrap().simulate("gate", case(), &TIMES, &KEEP, visit).unwrap();
    assert!(reference.times.len() >= TIMES.len() && reference.ok(), "{:?}", reference.times);

    for how in ["batch", "output"] {
        let b = tempfile::tempdir().expect("tempdir");
        let mut r = Runner::new(opts(b.path())).unwrap();
        if how == "batch" {
            std::env::set_var("REMOUS_FAULT", "INT@step:200");
        }
        let got = r.simulate("gate", case(), &TIMES, &KEEP, |v: Visit| {
            if how == "output" && (v.h.t - 0.06).abs() < 1e-9 {
                unsafe { libc::kill(libc::getpid(), libc::SIGINT) };
            }
            visit(v)
        });
        std::env::remove_var("REMOUS_FAULT");
        match got {
            Err(RunError::Interrupted { signal, step, .. }) => {
                assert_eq!(signal, libc::SIGINT);
                assert!(step > 0, "{how}");
            }
            other => panic!("{how}: not interrupted: {:?}", other.map(|r| r.status)),
        }
        remous::signals::clear();
        assert!(b.path().join("runs/gate.checkpoint").exists(), "{how}: the checkpoint is there");
        assert!(!b.path().join("runs/gate.json.gz").exists(), "{how}: no record of an unfinished run");
        let mut r = Runner::new(opts(b.path())).unwrap();
        let resumed = r.simulate("gate", case(), &TIMES, &KEEP, visit).unwrap();
        assert_eq!(r.resumed, 1, "{how}: went on from the checkpoint");
        assert_eq!(without_wall_time(&resumed), without_wall_time(&reference), "{how}");
        assert!(!b.path().join("runs/gate.checkpoint").exists(), "{how}: the checkpoint goes with the record");
    }
}
