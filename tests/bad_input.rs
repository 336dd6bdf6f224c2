//! The corpus of bad case files in tests/bad_cases/: each states on its first lines the message
//! it must produce (`# expect: ...`) and the line it must name (`# line: N`).

mod common;
use remous::case::{Case, Overrides};

#[test]
fn every_bad_case_fails_with_its_message_and_line() {
    let dir = common::root().join("tests/bad_cases");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().and_then(|x| x.to_str()) != Some("toml") {
            continue;
        }
        let src = std::fs::read_to_string(&path).unwrap();
        let field = |tag: &str| {
            src.lines()
                .find_map(|l| l.strip_prefix(tag))
                .map(str::trim)
                .unwrap_or_else(|| panic!("{path:?} lacks {tag}"))
        };
        let expect = field("# expect:");
        let line: usize = field("# line:").parse().unwrap();
        let err = match Case::parse(&src, "case.toml", &Overrides::default()) {
            Ok(_) => panic!("{path:?} parsed, but should fail with {expect:?}"),
            Err(e) => e.to_string(),
        };
        assert!(err.contains(expect), "{path:?}: got {err:?}, want {expect:?}");
        let names_line = err.contains(&format!("case.toml:{line}:")) || err.contains(&format!("at line {line},"));
        assert!(names_line, "{path:?}: the message should name line {line}: {err}");
        n += 1;
    }
    assert!(n >= 15, "only {n} bad cases");
}

#[test]
fn every_shipped_case_is_valid() {
    for e in std::fs::read_dir(common::root().join("cases")).unwrap() {
        let p = e.unwrap().path();
        // the case files (a folder beside them holds the files they name)
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        Case::load(&p, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn the_line_locator_finds_nested_and_array_keys() {
    let src = "[case]\nversion = 1\n\n[[wall]]\ntype = \"box\"\n\n[[wall]]\ntype = \"gate\"\nx_m = 0.3\n[wall.motion]\nstart_s = 0.1\n";
    assert_eq!(remous::case::locate(src, "case.version"), Some(2));
    assert_eq!(remous::case::locate(src, "wall[1].x_m"), Some(9));
    assert_eq!(remous::case::locate(src, "wall[0].type"), Some(5));
    assert_eq!(remous::case::locate(src, "wall[1].motion.start_s"), Some(11));
}
