//! Every shader parses and validates with naga (no GPU needed), declares at most 8 storage
//! buffers, and has a CPU twin of the same name in src/cpu/.

mod common;
use remous::gpu::shaders::{self, bindings, source, SHADERS, SUBGROUP_SHADERS};

#[test]
fn every_shader_parses_and_validates() {
    for (name, _) in SHADERS {
        let src = source(name).unwrap();
        let module =
            naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&src)));
        // the subgroup shaders need the SUBGROUP feature (built only where the adapter has it)
        let sub = SUBGROUP_SHADERS.contains(name);
        let caps = if sub { naga::valid::Capabilities::SUBGROUP } else { naga::valid::Capabilities::empty() };
        let mut v = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps);
        if sub {
            v.subgroup_stages(naga::valid::ShaderStages::COMPUTE)
                .subgroup_operations(naga::valid::SubgroupOperationSet::all());
        }
        v.validate(&module).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let entries: Vec<_> = module.entry_points.iter().map(|e| e.name.clone()).collect();
        assert_eq!(entries, vec!["main".to_string()], "{name}: one compute entry point named main");
        let storage = src.matches("var<storage").count();
        assert!(storage <= 8, "{name}: {storage} storage buffers (at most 8)");
        assert!(!bindings(&src).is_empty());
    }
}

/// On an adapter with subgroups the shaders take their index in the workgroup from the
/// subgroup's (gpu::shaders::source_for): that form validates too, and every shader that had
/// the local index lost it.
#[test]
fn every_shader_validates_with_its_index_from_the_subgroup() {
    use remous::gpu::shaders::{source_for, LOCAL_INDEX};
    let mut changed = 0;
    for (name, _) in SHADERS {
        let plain = source(name).unwrap();
        let src = source_for(name, true).unwrap();
        assert!(!src.contains("local_invocation_index"), "{name} keeps the local index");
        changed += usize::from(plain.contains(LOCAL_INDEX));
        let module =
            naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&src)));
        let mut v =
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::SUBGROUP);
        v.subgroup_stages(naga::valid::ShaderStages::COMPUTE)
            .subgroup_operations(naga::valid::SubgroupOperationSet::all());
        v.validate(&module).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    }
    assert!(changed >= 20, "only {changed} shaders took the local index");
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
    // every registered closure's pass has one twin, the shared loop `closure` of src/cpu/closure.rs
    // with the model of the closure's entry (closure::Entry::eval)
    let closure_twin = std::fs::read_to_string(common::root().join("src/cpu/closure.rs")).unwrap();
    let closure_passes: Vec<&str> = remous::closure::REGISTRY.iter().filter_map(|e| e.pass).collect();
    for name in files {
        assert!(
            cpu.contains(&format!("pub fn {name}("))
                || cpu.contains(&format!("pub fn {name}<"))
                // a pass whose sums are another's (a subgroup form): `pub use other as name;`
                || cpu.contains(&format!(" as {name};"))
                || (closure_passes.contains(&name.as_str()) && closure_twin.contains("pub fn closure(")),
            "shader {name} has no CPU twin `pub fn {name}` (or `pub use ... as {name}`) in src/cpu/"
        );
    }
}

#[test]
fn includes_resolve_once() {
    let src = source("wall_extrapolation").unwrap();
    assert_eq!(src.matches("struct Params").count(), 1);
    assert!(!src.contains("#include"));
}

/// A pipeline variant names a listed shader and only constants that shader declares as
/// `override`, with a value its type takes (bool: 0 or 1).
#[test]
fn every_pipeline_variant_sets_declared_overrides() {
    use remous::gpu::shaders::VARIANTS;
    for (pipeline, shader, constants) in VARIANTS {
        assert!(SHADERS.iter().all(|s| s.0 != *pipeline), "{pipeline}: variant named like a shader");
        let src = source(shader).unwrap_or_else(|| panic!("{pipeline}: no shader {shader}"));
        let module = naga::front::wgsl::parse_str(&src).unwrap();
        for (name, value) in constants.iter() {
            let o = module
                .overrides
                .iter()
                .find(|(_, o)| o.name.as_deref() == Some(*name))
                .unwrap_or_else(|| panic!("{pipeline}: {shader} declares no override {name}"))
                .1;
            if module.types[o.ty].inner == naga::TypeInner::Scalar(naga::Scalar::BOOL) {
                assert!(*value == 0.0 || *value == 1.0, "{pipeline}: {name} = {value} is no bool");
            }
        }
    }
}

/// The host dispatches the simple per-particle passes for PER_INVOCATION particles per
/// invocation; the shaders must take as many (fewer would leave particles out).
#[test]
fn the_host_and_the_shaders_agree_on_particles_per_invocation() {
    let params = remous::gpu::shaders::common("common/params.wgsl").unwrap();
    let want = format!("const PER_INVOCATION: u32 = {}u;", remous::gpu::solver::PER_INVOCATION);
    assert!(params.contains(&want), "common/params.wgsl lacks `{want}`");
}

/// The solver holds its pipelines by typed handle (gpu::pipe::Pipe): every shader and every
/// variant is the pipeline of exactly one handle, every handle's pipeline is one of them, and a
/// handle needs subgroups exactly where its shader is a subgroup form.
#[test]
fn every_pipeline_has_one_typed_handle() {
    use remous::gpu::pipe::Pipe;
    let pipes = Pipe::every();
    let names: Vec<&str> = pipes.iter().map(|p| p.name()).collect();
    let listed: Vec<&str> = shaders::SHADERS.iter().map(|s| s.0).chain(shaders::VARIANTS.iter().map(|v| v.0)).collect();
    for n in &listed {
        assert_eq!(names.iter().filter(|m| *m == n).count(), 1, "pipeline {n}: one handle");
    }
    for (p, n) in pipes.iter().zip(&names) {
        assert!(listed.contains(n), "{p:?}: {n} is no shader or variant");
        assert_eq!(Pipe::named(n), Some(*p));
        assert_eq!(p.needs_subgroups(), shaders::SUBGROUP_SHADERS.contains(&shaders::shader_of(n)), "{n}");
    }
    assert_eq!(names.len(), listed.len());
}
