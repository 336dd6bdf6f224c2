//! Hostile case files: every case of cases/ mutated thousands of times (byte flips, truncation at
//! every length, deleted and duplicated lines, keys and tables, wrong types, huge and tiny
//! numbers, NaN and infinities, non-UTF-8 bytes, very long lines). The case reader never panics
//! and answers each with a checked case or an error that names the file (and, for a bad value,
//! `file:line: key: message`); a sample goes through the binary, which exits 0, 1 (a run that
//! failed, with its message) or 2 (a bad case), never with a panic. Runs too large for the
//! machine's memory are refused before anything is built.

mod common;
use common::Rng;
use remous::case::{Case, CaseError, Overrides};
use std::panic::{catch_unwind, AssertUnwindSafe};

fn cases() -> Vec<(String, Vec<u8>)> {
    let dir = common::root().join("cases");
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().to_string(), std::fs::read(&p).unwrap()))
        .collect();
    v.sort();
    v
}

/// The mutants of one case file.
fn mutants(src: &[u8], rng: &mut Rng) -> Vec<Vec<u8>> {
    let text = String::from_utf8_lossy(src).to_string();
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<Vec<u8>> = vec![];
    // truncation at every length
    for n in 0..src.len() {
        out.push(src[..n].to_vec());
    }
    // byte flips, one to four at a time, any byte value (non-UTF-8 included)
    for _ in 0..600 {
        let mut m = src.to_vec();
        for _ in 0..1 + (rng.f() * 4.0) as usize {
            let i = (rng.f() * m.len() as f32) as usize % m.len();
            m[i] = (rng.f() * 256.0) as u8;
        }
        out.push(m);
    }
    // every line deleted, and every line duplicated (keys twice, tables twice)
    for i in 0..lines.len() {
        let mut del = lines.clone();
        del.remove(i);
        out.push(del.join("\n").into_bytes());
        let mut dup = lines.clone();
        dup.insert(i, lines[i]);
        out.push(dup.join("\n").into_bytes());
    }
    // every value replaced by a wrong type or an extreme number
    let values = [
        "\"text\"",
        "[1, 2, 3]",
        "true",
        "{ a = 1 }",
        "1e400",
        "-1e400",
        "1e-320",
        "-1e-320",
        "nan",
        "+inf",
        "-inf",
        "1e30",
        "-1e30",
        "0",
        "-0.0",
        "-1",
        "18446744073709551616",
        "[]",
        "[nan, inf]",
        "\"\"",
    ];
    for (i, l) in lines.iter().enumerate() {
        let Some(eq) = l.find('=') else { continue };
        if l.trim_start().starts_with('#') {
            continue;
        }
        for v in values {
            let mut m = lines.clone();
            let new = format!("{} = {v}", &l[..eq].trim_end());
            m[i] = &new;
            out.push(m.join("\n").into_bytes());
        }
    }
    // very long lines: a comment, a key, a number
    for long in [
        "# ".to_string() + &"x".repeat(200_000),
        "k".repeat(100_000) + " = 1",
        "t_end_s = 1".to_string() + &"0".repeat(5000),
    ] {
        let mut m = lines.clone();
        m.insert(lines.len() / 2, &long);
        out.push(m.join("\n").into_bytes());
    }
    // non-UTF-8 and NUL bytes in the middle
    let mut bad = src.to_vec();
    bad.splice(src.len() / 2..src.len() / 2, [0xff, 0xfe, 0x00, 0xc3]);
    out.push(bad);
    out
}

/// Where a mutant is read as if it lay: beside the shipped cases, so that the files they name
/// (a polygon's vertices) are found.
fn mutant_file() -> String {
    common::root().join("cases").join("mutant.toml").display().to_string()
}

/// What the binary does with a case file: its reader first (read_to_string, then parse).
fn read(bytes: &[u8]) -> Result<Case, CaseError> {
    match std::str::from_utf8(bytes) {
        Ok(s) => Case::parse(s, &mutant_file(), &Overrides::default()),
        Err(e) => Err(CaseError::Parse { file: mutant_file(), message: e.to_string() }),
    }
}

#[test]
fn mutated_cases_never_panic_and_are_answered() {
    let mut rng = Rng(20261218);
    let (mut tried, mut accepted, mut refused) = (0usize, 0usize, 0usize);
    let mut sample: Vec<Vec<u8>> = vec![];
    for (name, src) in cases() {
        for m in mutants(&src, &mut rng) {
            tried += 1;
            let r = catch_unwind(AssertUnwindSafe(|| read(&m)));
            match r {
                Err(_) => panic!("{name}: the case reader panicked on a mutant: {:?}", String::from_utf8_lossy(&m)),
                Ok(Ok(case)) => {
                    accepted += 1;
                    // what a run builds first must not panic either
                    assert!(catch_unwind(AssertUnwindSafe(|| case.particle_estimate())).is_ok(), "{name}");
                }
                Ok(Err(e)) => {
                    refused += 1;
                    let msg = e.to_string();
                    let file = mutant_file();
                    assert!(msg.starts_with(&file), "{name}: {msg}");
                    if let CaseError::Invalid { line, key, .. } = &e {
                        assert!(*line >= 1 && !key.is_empty(), "{name}: {msg}");
                        assert!(msg.starts_with(&format!("{file}:{line}: `{key}`: ")), "{name}: {msg}");
                    }
                }
            }
            if rng.f() < 0.004 {
                sample.push(m);
            }
        }
    }
    println!("{tried} mutants: {accepted} accepted, {refused} refused, 0 panics; {} through the binary", sample.len());
    assert!(tried > 5000 && refused > tried / 2, "{tried} {refused}");
    // a sample through the binary: exit 0, 1 or 2, never a panic (a run to a short end time)
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("mutant.toml");
    let mut codes = [0usize; 3];
    for (k, m) in sample.iter().enumerate() {
        std::fs::write(&file, m).unwrap();
        let o = assert_cmd::Command::cargo_bin("remous")
            .unwrap()
            .arg("run")
            .arg(&file)
            .args(["--backend", "cpu", "--t-end", "0.002", "-q", "--force", "--out"])
            .arg(tmp.path().join(format!("out{k}")))
            .timeout(std::time::Duration::from_secs(60))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "a panic: {err}");
        let code = o.status.code().unwrap_or(-1);
        assert!(matches!(code, 0..=2), "exit {code}: {err}");
        if code != 0 {
            assert!(err.contains("error: "), "exit {code} without a message: {err}");
        }
        codes[code as usize] += 1;
    }
    println!("binary: {} exit 0, {} exit 1, {} exit 2", codes[0], codes[1], codes[2]);
}

/// The particle count estimated from the case matches what is built, so the memory check refuses
/// what would not fit before any allocation.
#[test]
fn particle_estimates_bound_the_built_particles() {
    for (name, src) in cases() {
        let path = common::root().join("cases").join(&name).display().to_string();
        let case = Case::parse(std::str::from_utf8(&src).unwrap(), &path, &Overrides::default()).unwrap();
        let built = remous::geometry::build(&case).len() as f64;
        let est = case.particle_estimate();
        assert!(est >= built && est <= 1.6 * built, "{name}: estimate {est} for {built} built");
    }
    // a run of 1e8 particles on a machine with 24 GiB available
    let mut case = common::load("janosi_d38", Overrides { dr_m: Some(0.004), ..Default::default() });
    case.numerics.dr_m = 4e-5;
    let e = case.check_memory(Some(24 << 30)).unwrap_err();
    assert_eq!(e.0, "numerics.dr_m");
    assert!(e.1.contains("particles fit"), "{}", e.1);
    assert!(case.check_memory(Some(1 << 40)).is_ok());
}

/// A sweep file over a shipped case, as a user writes one; every run of it is short (a mutated
/// command line may run it here, and a sweep's runs outlive a sweep stopped at the bound).
fn sweep_source(case: &std::path::Path) -> String {
    format!(
        "[sweep]\nversion = 1\nname = \"fuzz\"\nbackend = \"cpu\"\n\n[[group]]\ncase = {:?}\nname = \"g\"\nmode = \"product\"\n\
         vary = {{ closure = [\"laminar\", \"k-epsilon\"], dr = [0.02, 0.01] }}\nset = {{ \"case.t_end_s\" = 0.01, \"output.interval_s\" = 0.005 }}\n\n\
         [[group]]\ncase = {:?}\nmode = \"zip\"\nvary = {{ \"numerics.kernel\" = [\"wendland-c2\", \"cubic\"], \"wall.1.motion.velocity_m_s\" = [[0.0, 1.0], [0.0, 2.0]] }}\n\
         set = {{ dr = 0.03, \"case.t_end_s\" = 0.01 }}\n",
        case.display().to_string(),
        case.display().to_string()
    )
}

/// Sweep files mutated thousands of times (truncations, byte flips, lines deleted and doubled,
/// values of every wrong type and size): `sweep::plan` never panics, and each refusal names the
/// sweep file.
#[test]
fn mutated_sweep_files_never_panic_and_are_answered() {
    let tmp = tempfile::tempdir().unwrap();
    // two sweep files (the gate case's two groups; the open channel's one), two seeds each
    let sources = [
        sweep_source(&common::case_path("janosi_d38")),
        format!(
            "[sweep]\nversion = 1\nname = \"oc\"\n[[group]]\ncase = {:?}\nvary = {{ \"closure.c_mu\" = [0.09, 0.1], t_end = [0.01] }}\nset = {{ closure = \"k-epsilon\", dr = 0.02 }}\n",
            common::case_path("open_channel").display().to_string()
        ),
    ];
    let file = tmp.path().join("fuzz.toml");
    let mut rng = Rng(20261224);
    let (mut tried, mut refused) = (0usize, 0usize);
    let all: Vec<Vec<u8>> = sources
        .iter()
        .flat_map(|s| [mutants(s.as_bytes(), &mut rng), mutants(s.as_bytes(), &mut rng)])
        .flatten()
        .collect();
    for m in all {
        std::fs::write(&file, &m).unwrap();
        tried += 1;
        match catch_unwind(AssertUnwindSafe(|| remous::sweep::plan(&file))) {
            Err(_) => panic!("sweep::plan panicked on a mutant: {:?}", String::from_utf8_lossy(&m)),
            Ok(Ok(_)) => {}
            Ok(Err(e)) => {
                refused += 1;
                let msg = e.to_string();
                assert!(msg.starts_with(&file.display().to_string()), "{msg}");
                // a line cited is the sweep file's own (never one of a generated case's)
                let lines = String::from_utf8_lossy(&m).lines().count().max(1);
                for (at, _) in msg.match_indices("line ") {
                    let n: String = msg[at + 5..].chars().take_while(|c| c.is_ascii_digit()).collect();
                    if let Ok(n) = n.parse::<usize>() {
                        assert!(n <= lines + 1, "line {n} of a {lines}-line file: {msg}");
                    }
                }
            }
        }
    }
    println!("{tried} sweep-file mutants: {refused} refused, 0 panics");
    assert!(tried > 1500 && refused > tried / 2, "{tried} {refused}");
}

/// Command lines mutated (each value replaced by a wrong or extreme one, options dropped,
/// doubled, unknown ones added) through the binary, in a folder of their own and bounded in
/// time: exit 0, 1 or 2, never a panic, and every refusal with a message.
#[test]
fn mutated_command_lines_never_panic_and_are_answered() {
    let tmp = tempfile::tempdir().unwrap();
    let case = common::case_path("janosi_d38").display().to_string();
    let sweep = tmp.path().join("s.toml");
    std::fs::write(&sweep, sweep_source(&common::case_path("janosi_d38"))).unwrap();
    let sweep = sweep.display().to_string();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<String>>();
    let bases = [
        s(&[
            "run",
            &case,
            "--dr",
            "0.03",
            "--t-end",
            "0.002",
            "--backend",
            "cpu",
            "-q",
            "--out",
            "o",
            "--checkpoint-every",
            "5",
        ]),
        s(&["bench", &case, "--dr", "0.03", "--backend", "cpu", "--steps", "1", "--warmup", "0", "--repeat", "1"]),
        s(&["sweep", &sweep, "--plan", "--jobs", "1"]),
        s(&[
            "sweep",
            &sweep,
            "--slurm",
            "--time",
            "01:00:00",
            "--cpus-per-task",
            "2",
            "--max-parallel",
            "2",
            "--out",
            "sw",
        ]),
        s(&["validate", "--suite", "quick", "--report-only", "--closures", "laminar", "--out", "v"]),
        s(&["info", &case, "--dr", "0.03"]),
    ];
    let values = [
        "-1",
        "0",
        "-0",
        "nan",
        "inf",
        "-inf",
        "1e400",
        "",
        "x",
        "--",
        "-q",
        "18446744073709551616",
        "0.5e-9",
        "1e9",
        "../..",
        "/dev/null",
    ];
    let mut rng = Rng(7);
    let mut lines: Vec<Vec<String>> = vec![];
    for b in &bases {
        lines.push(b.clone());
        for i in 1..b.len() {
            // without --report-only the quick suite runs (minutes): that option stays
            if b[i] == "--report-only" {
                continue;
            }
            for v in values {
                let mut m = b.clone();
                m[i] = v.to_string();
                lines.push(m);
            }
            let mut del = b.clone();
            del.remove(i);
            lines.push(del);
            let mut dup = b.clone();
            dup.insert(i, b[i].clone());
            lines.push(dup);
        }
        for _ in 0..20 {
            let mut m = b.clone();
            let at = 1 + (rng.f() * (m.len() - 1) as f32) as usize;
            m.insert(
                at.min(m.len()),
                ["--nope", "-Z", "--force", "--fresh", "--continue", "--resume", "--slurm"]
                    [(rng.f() * 7.0) as usize % 7]
                    .into(),
            );
            lines.push(m);
        }
    }
    // and two values at once, at random places of a random base
    while lines.len() < 2000 {
        let b = &bases[(rng.f() * bases.len() as f32) as usize % bases.len()];
        let mut m = b.clone();
        for _ in 0..2 {
            let i = 1 + (rng.f() * (m.len() - 1) as f32) as usize % (m.len() - 1);
            if m[i] != "--report-only" {
                m[i] = values[(rng.f() * values.len() as f32) as usize % values.len()].to_string();
            }
        }
        lines.push(m);
    }
    let mut codes = [0usize; 4];
    for (k, args) in lines.iter().enumerate() {
        let dir = tmp.path().join(format!("c{k}"));
        std::fs::create_dir(&dir).unwrap();
        let o = assert_cmd::Command::cargo_bin("remous")
            .unwrap()
            .args(args)
            .current_dir(&dir)
            .env("REMOUS_CACHE_DIR", tmp.path().join("cache"))
            .timeout(std::time::Duration::from_secs(10))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: a panic: {err}");
        match o.status.code() {
            Some(c @ 0..=2) => {
                if c != 0 {
                    assert!(err.contains("error"), "{args:?}: exit {c} without a message: {err}");
                }
                codes[c as usize] += 1;
            }
            // a run still going at the bound (a mutant that asked for more work), stopped by it
            None => codes[3] += 1,
            Some(c) => panic!("{args:?}: exit {c}: {err}"),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    println!(
        "{} command lines: {} exit 0, {} exit 1, {} exit 2, {} stopped at the bound",
        lines.len(),
        codes[0],
        codes[1],
        codes[2],
        codes[3]
    );
    assert!(lines.len() >= 2000 && codes[2] > lines.len() / 3, "{codes:?}");
}
