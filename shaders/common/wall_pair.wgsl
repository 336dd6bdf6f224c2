// The sums of wall_extrapolation, shared by wall_extrapolation.wgsl (one lane, one wall
// particle) and wall_extrapolation_subgroup.wgsl (neighbour loads shared by a subgroup): what a
// fluid neighbour adds (wall_add) and the extrapolated state from the sums (finish). Needs
// params.wgsl and kernel.wgsl.

// w, p w, rho dx w, rho dy w, u w, v w
struct Sums {
    w: f32,
    pw: f32,
    rx: f32,
    ry: f32,
    ux: f32,
    uy: f32,
}

fn finish(s: Sums, g: vec2<f32>, u_wall: vec2<f32>) -> vec4<f32> {
    if (s.w > 0.0) {
        let pw = (s.pw + g.x * s.rx + g.y * s.ry) / s.w;
        return vec4<f32>(pw, eos_inv(prm, pw), 2.0 * u_wall.x - s.ux / s.w, 2.0 * u_wall.y - s.uy / s.w);
    }
    return vec4<f32>(0.0, prm.rho0, u_wall.x, u_wall.y);
}

// fluid particle f (rpm rf, pv pf) at d = r_w - r_f, r2 = |d|^2 < R^2 from the wall particle:
// into the left sums, or for a two-sided particle with the fluid on its right (d.x < 0) the right
fn wall_add(split: bool, d: vec2<f32>, r2: f32, rf: vec4<f32>, pf: vec4<f32>, sl: ptr<function, Sums>,
            sr: ptr<function, Sums>) {
    let wf = kernel_w(prm, sqrt(r2));
    if (split && d.x < 0.0) {
        (*sr).w += wf;
        (*sr).pw += rf.y * wf;
        (*sr).rx += rf.x * d.x * wf;
        (*sr).ry += rf.x * d.y * wf;
        (*sr).ux += pf.z * wf;
        (*sr).uy += pf.w * wf;
    } else {
        (*sl).w += wf;
        (*sl).pw += rf.y * wf;
        (*sl).rx += rf.x * d.x * wf;
        (*sl).ry += rf.x * d.y * wf;
        (*sl).ux += pf.z * wf;
        (*sl).uy += pf.w * wf;
    }
}
