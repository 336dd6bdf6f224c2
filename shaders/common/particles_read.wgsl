// The bindings every neighbour pass that only reads the particles declares: the parameters
// (prm, in invocation-private memory, copied from prm_u at main's start: common/params.wgsl)
// and the particles' pv and rpm. Needs params.wgsl.

@group(0) @binding(0) var<uniform> prm_u: Params;
var<private> prm: Params;
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
