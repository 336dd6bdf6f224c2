// Session 9 (notes/2026-12-13-session-9.md). Not built with the crate: copy it to examples/ and
// run `cargo run --release --example per_lane_probe` (N particles, REPS timed dispatches).
// K = 1, 4: particles per invocation with the local index; 101, 104: the same with the index
// from the subgroup's.
// Probe: a simple per-particle pass (x += dt u on vec4 pv, rho from rpm) with K particles per
// invocation, through this adapter. N particles, REPS timed dispatches per variant.
use std::time::Instant;
use wgpu::util::DeviceExt;

fn src(k_in: u32) -> String {
    let sg = k_in > 100;
    let k = k_in % 100;
    let (sig, idx) = if sg {
        ("@builtin(subgroup_id) sid: u32, @builtin(subgroup_invocation_id) lane: u32, @builtin(subgroup_size) sgs: u32", "let lid = sid * sgs + lane;")
    } else {
        ("@builtin(local_invocation_index) lid: u32", "")
    };
    format!(r#"
@group(0) @binding(0) var<storage, read_write> pv: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> rpm: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> ad: array<vec4<f32>>;
struct P {{ n: u32, dt: f32, a: u32, b: u32 }}
@group(0) @binding(3) var<uniform> prm: P;
const K: u32 = {k}u;
@compute @workgroup_size(128)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        {sig}) {{
    {idx}
    let base = (wg.y * nwg.x + wg.x) * 128u * K + lid;
    for (var q = 0u; q < K; q = q + 1u) {{
        let i = base + q * 128u;
        if (i >= prm.n) {{
            return;
        }}
        let r = rpm[i];
        if (r.w != 0.0) {{
            continue;
        }}
        let dt = prm.dt;
        let p = pv[i];
        pv[i] = vec4<f32>(p.x + dt * p.z, p.y + dt * p.w, p.z, p.w);
        let rho = r.x + dt * ad[i].z;
        rpm[i] = vec4<f32>(rho, 7.0 * rho, r.z, r.w);
    }}
}}
"#)
}

fn main() {
    let n: u32 = std::env::var("N").ok().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let reps: usize = std::env::var("REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(100);
    let ctx = remous::gpu::context::GpuContext::new().unwrap();
    let (dev, queue) = (&ctx.device, &ctx.queue);
    let v4 = |f: f32| -> Vec<[f32; 4]> { (0..n).map(|i| [i as f32 * f, 1.0, 2.0, if i % 9 == 0 { 1.0 } else { 0.0 }]).collect() };
    let buf = |d: &Vec<[f32; 4]>| dev.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents: bytemuck::cast_slice(d), usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC });
    let (pv, rpm, ad) = (buf(&v4(0.001)), buf(&v4(0.002)), buf(&v4(0.003)));
    let prm = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents: bytemuck::cast_slice(&[n, 0x3a83126f, 0, 0]), usage: wgpu::BufferUsages::UNIFORM });
    let ks = [1u32, 4, 101, 104];
    let mut setups = vec![];
    for &k in &ks {
        let m = dev.create_shader_module(wgpu::ShaderModuleDescriptor { label: None, source: wgpu::ShaderSource::Wgsl(src(k).into()) });
        let p = dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor { label: None, layout: None, module: &m, entry_point: Some("main"), compilation_options: Default::default(), cache: None });
        let bg = dev.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout: &p.get_bind_group_layout(0), entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: pv.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: rpm.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: ad.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 3, resource: prm.as_entire_binding() },
        ]});
        setups.push((k, p, bg));
    }
    // correctness: one dispatch of each variant on fresh buffers, compared
    for (k, p, _) in &setups {
        let pv2 = buf(&v4(0.001));
        let rpm2 = buf(&v4(0.002));
        let bg = dev.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout: &p.get_bind_group_layout(0), entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: pv2.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: rpm2.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: ad.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 3, resource: prm.as_entire_binding() },
        ]});
        let rd = dev.create_buffer(&wgpu::BufferDescriptor { label: None, size: 16 * n as u64, usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST, mapped_at_creation: false });
        let mut enc = dev.create_command_encoder(&Default::default());
        {
            let mut cp = enc.begin_compute_pass(&Default::default());
            cp.set_pipeline(p);
            cp.set_bind_group(0, &bg, &[]);
            cp.dispatch_workgroups(n.div_ceil(128 * (k % 100)), 1, 1);
        }
        enc.copy_buffer_to_buffer(&rpm2, 0, &rd, 0, 16 * n as u64);
        queue.submit([enc.finish()]);
        rd.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        dev.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        let got: Vec<[f32; 4]> = bytemuck::cast_slice(&rd.slice(..).get_mapped_range().unwrap()).to_vec();
        let changed = got.iter().filter(|r| r[1] != 1.0).count();
        let want = (0..n).filter(|i| i % 9 != 0).count();
        eprintln!("K = {k}: {changed} particles updated of {want}");
    }
    for round in 0..3 {
        for (k, p, bg) in &setups {
            let groups = n.div_ceil(128 * k);
            let t = Instant::now();
            let mut enc = dev.create_command_encoder(&Default::default());
            for _ in 0..reps {
                let mut cp = enc.begin_compute_pass(&Default::default());
                cp.set_pipeline(p);
                cp.set_bind_group(0, bg, &[]);
                cp.dispatch_workgroups(groups, 1, 1);
            }
            queue.submit([enc.finish()]);
            dev.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            eprintln!("round {round} K = {k}: {:.3} ms per dispatch (N = {n})", t.elapsed().as_secs_f64() * 1e3 / reps as f64);
        }
    }
}
