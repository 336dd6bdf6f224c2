//! Every shader parses and validates with naga (no GPU needed), declares at most 8 storage
//! buffers, and has a CPU twin of the same name in src/cpu/.

mod common;
use remous::gpu::shaders::{bindings, source, SHADERS};

#[test]
fn every_shader_parses_and_validates() {
    for (name, _) in SHADERS {
        let src = source(name).unwrap();
        let module =
            naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&src)));
        let mut v =
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty());
        v.validate(&module).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let entries: Vec<_> = module.entry_points.iter().map(|e| e.name.clone()).collect();
        assert_eq!(entries, vec!["main".to_string()], "{name}: one compute entry point named main");
        let storage = src.matches("var<storage").count();
        assert!(storage <= 8, "{name}: {storage} storage buffers (at most 8)");
        assert!(!bindings(&src).is_empty());
    }
}

#[test]
fn every_shader_file_is_listed_and_has_a_cpu_twin() {
    let dir = common::root().join("shaders");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "wgsl").then(|| p.file_stem().unwrap().to_str().unwrap().to_string())
        })
        .collect();
    files.sort();
    let mut listed: Vec<String> = SHADERS.iter().map(|s| s.0.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed, "shaders/ and gpu::shaders::SHADERS differ");
    let cpu: String = std::fs::read_dir(common::root().join("src/cpu"))
        .unwrap()
        .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
        .collect();
    for name in files {
        assert!(cpu.contains(&format!("pub fn {name}(")), "shader {name} has no CPU twin `pub fn {name}` in src/cpu/");
    }
}

#[test]
fn includes_resolve_once() {
    let src = source("wall_extrapolation").unwrap();
    assert_eq!(src.matches("struct Params").count(), 1);
    assert!(!src.contains("#include"));
}
