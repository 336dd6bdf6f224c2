//! The closure registry (src/closure/mod.rs REGISTRY) is the one list of closures: every
//! registered closure has its shader (naga-valid, in the shader table), its CPU twin in the
//! architecture table, its code and predicates in the generated WGSL, a row of `remous bench
//! --closures all` and a run in the closures suite; no shader branches on a bare closure code.
//! (Its twin test, tests/gpu_closures.rs, walks ClosureKind::ALL, which is the registry.)

use remous::case::ClosureKind;
use remous::closure::REGISTRY;
use std::process::Command;

fn remous() -> Command {
    Command::new(env!("CARGO_BIN_EXE_remous"))
}

#[test]
fn every_registered_closure_has_its_shader_twin_and_code() {
    assert_eq!(ClosureKind::ALL.to_vec(), REGISTRY.iter().map(|e| e.kind).collect::<Vec<_>>());
    let arch = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/architecture.md")).unwrap();
    let params = remous::gpu::shaders::source("turbulence_update").unwrap();
    let module = naga::front::wgsl::parse_str(&params).unwrap();
    for (i, e) in REGISTRY.iter().enumerate() {
        assert_eq!(e.kind.code(), i as u32);
        assert_eq!(e.kind.name(), e.name);
        // the generated constant of its code
        let c = module.constants.iter().find(|(_, c)| c.name.as_deref() == Some(e.wgsl));
        let (_, c) = c.unwrap_or_else(|| panic!("no WGSL constant {}", e.wgsl));
        assert!(
            matches!(module.global_expressions[c.init], naga::Expression::Literal(naga::Literal::U32(v)) if v == i as u32)
        );
        let Some(pass) = e.pass else { continue };
        let src = remous::gpu::shaders::source(pass).unwrap_or_else(|| panic!("{}: no shader {pass}", e.name));
        let m = naga::front::wgsl::parse_str(&src).unwrap_or_else(|err| panic!("{pass}: {}", err.emit_to_string(&src)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(&m)
            .unwrap_or_else(|err| panic!("{pass}: {err:?}"));
        assert!(
            arch.contains(&format!("| `{pass}` | `src/cpu/closure.rs::closure` |")),
            "{pass}: its twin in docs/architecture.md"
        );
    }
    // the predicates name the registry's flags
    let gen = remous::closure::wgsl();
    for e in REGISTRY.iter().filter(|e| e.has_k) {
        let line = gen.lines().skip_while(|l| !l.starts_with("fn closure_has_k")).nth(1).unwrap();
        assert!(line.contains(e.wgsl), "closure_has_k names {}: {line}", e.wgsl);
    }
}

/// Whether a line of WGSL compares the word CLOSURE with a number, on either side and with or
/// without spaces: `CLOSURE == 3u`, `CLOSURE==3u`, `2u != CLOSURE`.
fn compares_closure_with_a_number(code: &str) -> bool {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let ops = |c: char| "=!<>".contains(c);
    code.match_indices("CLOSURE").any(|(i, w)| {
        let (before, after) = (&code[..i], &code[i + w.len()..]);
        if before.ends_with(ident) || after.starts_with(ident) {
            return false;
        }
        let rest = after.trim_start();
        let op_end = rest.find(|c: char| !ops(c)).unwrap_or(rest.len());
        let right = op_end > 0 && rest[op_end..].trim_start().starts_with(|c: char| c.is_ascii_digit());
        let head = before.trim_end();
        let op_start = head.rfind(|c: char| !ops(c)).map_or(0, |j| j + 1);
        let left = op_start < head.len()
            && head[..op_start].trim_end().ends_with(|c: char| c.is_ascii_alphanumeric())
            && head[..op_start]
                .trim_end()
                .rsplit(|c: char| !ident(c))
                .next()
                .is_some_and(|t| t.starts_with(|c: char| c.is_ascii_digit()));
        right || left
    })
}

#[test]
fn the_bare_code_check_sees_every_spelling() {
    for bad in ["if (CLOSURE == 3u) {", "if (CLOSURE==3u) {", "x = select(a, b, 2u != CLOSURE);", "CLOSURE >= 1u"] {
        assert!(compares_closure_with_a_number(bad), "{bad}");
    }
    for good in
        ["if (CLOSURE == CLOSURE_K_EPSILON) {", "closure_has_k(CLOSURE)", "MY_CLOSURE == 3u", "let c = CLOSURE;"]
    {
        assert!(!compares_closure_with_a_number(good), "{good}");
    }
}

#[test]
fn no_shader_branches_on_a_bare_closure_code() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders");
    let mut files = vec![];
    for d in [dir.to_string(), format!("{dir}/common")] {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "wgsl") {
                files.push(p);
            }
        }
    }
    for p in files {
        let text = std::fs::read_to_string(&p).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap();
            assert!(!compares_closure_with_a_number(code), "{}:{}: a bare closure code: {line}", p.display(), n + 1);
            // the closure parameters' code is for the host: the shaders branch on CLOSURE
            assert!(
                !code.contains("cp.kind") && !code.contains("cp_u.kind"),
                "{}:{}: a branch on the uniform's closure code: {line}",
                p.display(),
                n + 1
            );
        }
    }
}

#[test]
fn bench_and_validate_take_every_registered_closure() {
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/hydrostatic.toml");
    let out = remous()
        .args(["bench", case, "--dr", "0.02", "--closures", "all", "--steps", "1", "--warmup", "0", "--backend", "cpu"])
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("closures.toml");
    let o = remous()
        .args(["validate", "--suite", "closures", "--backend", "cpu", "--emit-sweep"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sweep = std::fs::read_to_string(&file).unwrap();
    for e in REGISTRY {
        assert!(table.lines().any(|l| l.split_whitespace().any(|w| w == e.name)), "bench row of {}: {table}", e.name);
        assert!(sweep.contains(&format!("name = \"d38-{}-", e.name)), "closures suite run of {}: {sweep}", e.name);
    }
}
