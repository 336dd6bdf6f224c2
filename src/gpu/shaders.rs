//! The WGSL sources, compiled into the binary, and the small include step: a line
//! `#include "common/x.wgsl"` is replaced by that file, once per shader.

// SHADERS (every compute shader of shaders/) and COMMON (every include of shaders/common),
// listed by build.rs from the folder
include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// Shaders that use subgroup operations: built only on adapters with the SUBGROUP feature,
/// where they replace the pass of the same name without the suffix.
pub const SUBGROUP_SHADERS: &[&str] = &[
    "density_rate_subgroup",
    "velocity_gradient_subgroup",
    "forces_subgroup",
    "bin_scan_subgroup",
    "bin_count_subgroup",
    "bin_scatter_subgroup",
    "wall_extrapolation_subgroup",
];

/// A pipeline made from a shader of SHADERS with pipeline-overridable constants set:
/// (pipeline name, shader name, constants).
pub type Variant = (&'static str, &'static str, &'static [(&'static str, f64)]);

pub const VARIANTS: &[Variant] = &[
    // after bin_reorder: the cells and the identity cell list, no counts
    ("bin_cells", "bin_count", &[("CELLS_ONLY", 1.0)]),
    // forces and the continuity equation in one neighbour loop (the predictor-corrector step)
    ("forces_density", "forces", &[("WITH_DENSITY", 1.0)]),
    // dt, then the step's times: time_advance (symplectic Euler) or time_half (predictor-corrector)
    ("dt_final_advance", "dt_final", &[("ADVANCE", 1.0)]),
    ("dt_final_half", "dt_final", &[("ADVANCE", 2.0)]),
    // ... and the diffusion of k and eps (k-models, once per step)
    ("forces_diffusion", "forces", &[("WITH_TURB_DIFFUSION", 1.0)]),
    ("forces_density_diffusion", "forces", &[("WITH_DENSITY", 1.0), ("WITH_TURB_DIFFUSION", 1.0)]),
    // the same with neighbour loads shared by a subgroup (SUBGROUP_SHADERS)
    ("forces_density_subgroup", "forces_subgroup", &[("WITH_DENSITY", 1.0)]),
    ("forces_diffusion_subgroup", "forces_subgroup", &[("WITH_TURB_DIFFUSION", 1.0)]),
    ("forces_density_diffusion_subgroup", "forces_subgroup", &[("WITH_DENSITY", 1.0), ("WITH_TURB_DIFFUSION", 1.0)]),
];

/// The shader a pipeline is made from (itself, or the base of a variant).
pub fn shader_of(pipeline: &str) -> &str {
    VARIANTS.iter().find(|v| v.0 == pipeline).map_or(pipeline, |v| v.1)
}

/// The text of a shared file of shaders/common ("common/params.wgsl"), without its includes.
pub fn common(name: &str) -> Option<&'static str> {
    COMMON.iter().find(|c| c.0 == name).map(|c| c.1)
}

/// The source of shader `name` with its includes resolved; None for an unknown name.
pub fn source(name: &str) -> Option<String> {
    let src = SHADERS.iter().find(|s| s.0 == name)?.1;
    let mut seen = vec![];
    Some(resolve(src, &mut seen))
}

/// The entry-point parameter the shaders take their index in the workgroup by.
pub const LOCAL_INDEX: &str = "@builtin(local_invocation_index) lid: u32) {";

/// What [`source_for`] puts in its place where the adapter has subgroups: the index from the
/// subgroup's (a bijection onto the workgroup whenever the workgroup is a whole number of
/// subgroups, as every workgroup of shaders/ is on lavapipe's 8 lanes and GPUs' 32 or 64).
/// Through lavapipe the local index costs each SIMD batch two integer divisions per lane and
/// more: a pass over 100 000 particles took 2.4-3.8 ms with it and 0.16-0.27 ms without, both
/// cores busy (a probe shader that did nothing else).
pub const SUBGROUP_INDEX: &str = "@builtin(subgroup_id) sg_index: u32, @builtin(subgroup_invocation_id) sg_lane: u32,
        @builtin(subgroup_size) sg_width: u32) {
    let lid = sg_index * sg_width + sg_lane;";

/// [`source`] for an adapter: with `subgroup_ids`, the local index taken from the subgroup's
/// ([`SUBGROUP_INDEX`]); the subgroup forms of SUBGROUP_SHADERS do so themselves.
pub fn source_for(name: &str, subgroup_ids: bool) -> Option<String> {
    let src = source(name)?;
    Some(if subgroup_ids { src.replace(LOCAL_INDEX, SUBGROUP_INDEX) } else { src })
}

/// A WGSL text with its includes resolved (as [`source`] does for a shader of SHADERS).
pub fn resolve_includes(src: &str) -> String {
    resolve(src, &mut vec![])
}

/// The include that the closure registry writes (crate::closure::wgsl): the closure codes
/// and the predicates the shaders branch on.
pub const GENERATED_CLOSURE: &str = "generated/closure.wgsl";

fn resolve(src: &str, seen: &mut Vec<String>) -> String {
    let mut out = String::with_capacity(src.len() * 2);
    for line in src.lines() {
        if let Some(rest) = line.trim().strip_prefix("#include") {
            let name = rest.trim().trim_matches('"').to_string();
            if name == GENERATED_CLOSURE {
                if !seen.contains(&name) {
                    out.push_str(&crate::closure::wgsl());
                    seen.push(name);
                }
            } else if !seen.contains(&name) {
                let inc = COMMON
                    .iter()
                    .find(|c| c.0 == name)
                    .unwrap_or_else(|| panic!("shader include {name} is not in gpu::shaders::COMMON"))
                    .1;
                seen.push(name);
                out.push_str(&resolve(inc, seen));
            }
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// The binding numbers a shader declares (for building its bind group).
pub fn bindings(src: &str) -> Vec<u32> {
    let mut v: Vec<u32> = src
        .match_indices("@binding(")
        .filter_map(|(i, m)| {
            let rest = &src[i + m.len()..];
            rest[..rest.find(')')?].trim().parse().ok()
        })
        .collect();
    v.sort();
    v.dedup();
    v
}
