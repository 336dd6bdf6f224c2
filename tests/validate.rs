//! `remous validate --suite quick` end to end (CPU path): every tolerance check of the suite
//! holds, the report and its figures are written, a second run reuses the records, and bad
//! arguments are refused. The quick suite's tolerances are in src/validate/mod.rs and docs/validation.md.

use assert_cmd::Command;

fn remous() -> Command {
    Command::cargo_bin("remous").unwrap()
}

#[test]
fn quick_suite_passes_and_writes_its_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("v");
    let run =
        remous().args(["validate", "--suite", "quick", "--backend", "cpu", "-q", "--out"]).arg(&out).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    println!("{stdout}");
    assert!(run.status.success(), "validate failed:\n{stdout}\n{}", String::from_utf8_lossy(&run.stderr));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for section in [
        "## Gate opening onto a 38 mm",
        "## Gate removed at once",
        "## Gate opening onto an 18 mm",
        "## Grid convergence",
        "## Analytic cases",
        "## Every check",
    ] {
        assert!(report.contains(section), "report lacks {section}");
    }
    // the last table names each run's wall time and machine
    assert!(report.contains("| run | path | particles | steps | wall time (s) | adapter | machine | status |"));
    let cpus = format!("{} logical CPUs", std::thread::available_parallelism().unwrap().get());
    assert!(report.lines().filter(|l| l.starts_with("| d38-") && l.contains(&cpus)).count() >= 6, "machines");
    let figures = out.join("figures");
    for k in 1..=8 {
        assert!(figures.join(format!("d38_profile_{k}.png")).exists());
    }
    for f in [
        "d38_error.png",
        "d38_front.png",
        "d38_lag.png",
        "d18_front.png",
        "ratio_k-epsilon_t0.343.png",
        "open_channel_profile.png",
        "k_epsilon_decay.png",
    ] {
        let meta = std::fs::metadata(figures.join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(meta.len() > 1000, "{f} is empty");
    }
    // every check is in checks.json; no tolerance failed; the five closures and laminar ran
    let checks: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("checks.json")).unwrap()).unwrap();
    let checks = checks.as_array().unwrap();
    // the quick suite fails on its tolerances: a report without one would pass whatever it says
    let tolerances = checks.iter().filter(|c| c["kind"] == "tolerance").count();
    assert!(tolerances >= 10, "{tolerances} tolerance checks in checks.json");
    for c in checks {
        if c["kind"] == "tolerance" {
            let (v, l) = (c["value"].as_f64(), c["limit"].as_f64().unwrap());
            let ok = v.is_some_and(|v| if c["at_least"].as_bool().unwrap() { v >= l } else { v <= l });
            assert!(ok, "tolerance check failed: {c}");
        }
    }
    for closure in ["laminar", "constant", "mixing-length", "one-equation", "k-epsilon", "nonlinear"] {
        let item = format!("d38 {closure} 8 mm");
        assert!(
            checks.iter().any(|c| c["item"] == item.as_str() && c["quantity"].as_str().unwrap().starts_with("max E")),
            "{item}"
        );
    }
    // a second run into the same folder reuses every record
    let again =
        remous().args(["validate", "--suite", "quick", "--backend", "cpu", "-q", "--out"]).arg(&out).output().unwrap();
    assert!(again.status.success());
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(!err.contains(" ...\n"), "nothing reruns:\n{err}");
    assert!(err.matches("reused").count() >= 15, "{err}");
    let gz = std::fs::read_dir(out.join("runs")).unwrap().flatten();
    assert!(gz.filter(|e| e.file_name().to_string_lossy().ends_with(".json.gz")).count() >= 15, "records gzipped");
}

#[test]
fn bad_validate_arguments_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    remous().args(["validate", "--closures", "k-omega", "--out"]).arg(tmp.path().join("a")).assert().code(2);
    // a folder holding something else is not overwritten
    let busy = tmp.path().join("busy");
    std::fs::create_dir_all(&busy).unwrap();
    std::fs::write(busy.join("notes.txt"), "mine").unwrap();
    let o = remous().args(["validate", "--backend", "cpu", "--out"]).arg(&busy).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("choose another --out"));
    assert_eq!(std::fs::read_dir(&busy).unwrap().count(), 1);
}
