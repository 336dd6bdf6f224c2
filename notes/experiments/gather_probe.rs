// Session 4 (notes/2026-12-12-session-4.md), subgroup variant session 5. Not built with the
// crate: copy it to examples/ and run `cargo run --release --example gather_probe`;
// ONLY=buffer|texture|noload|subgroup|block picks one (block, session 6: workgroups of 8
// consecutive particles walking the union of their cells with workgroup-uniform loads)
// variant, REACH=1|2 the cell size (R/reach), REPS the timed passes. Instruction counts:
// LP_NUM_THREADS=0 valgrind --tool=callgrind --smc-check=all on REPS=12 minus REPS=2. The
// "position first" variant of the notes edited SRC_MAIN's loop (load pv[k].xy, test, then the
// rest); it is not in this copy.
// Probe: neighbour-sum cost on this adapter with storage-buffer loads vs textureLoad.
use wgpu::util::DeviceExt;

const SRC_COMMON: &str = r#"
struct P { n: u32, ncx: u32, ncy: u32, w: u32, cs: f32, r2: f32, pad0: f32, pad1: f32 }
@group(0) @binding(0) var<uniform> prm: P;
@group(0) @binding(1) var<storage, read> start: array<u32>;
@group(0) @binding(2) var<storage, read_write> outb: array<vec4<f32>>;
"#;

const SRC_BUF: &str = r#"
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
fn ld_pv(k: u32) -> vec4<f32> { return pv[k]; }
fn ld_rpm(k: u32) -> vec4<f32> { return rpm[k]; }
"#;
const SRC_TEX: &str = r#"
@group(0) @binding(3) var tpv: texture_2d<f32>;
@group(0) @binding(4) var trpm: texture_2d<f32>;
fn ld_pv(k: u32) -> vec4<f32> { return textureLoad(tpv, vec2<u32>(k & 4095u, k >> 12u), 0); }
fn ld_rpm(k: u32) -> vec4<f32> { return textureLoad(trpm, vec2<u32>(k & 4095u, k >> 12u), 0); }
"#;
const SRC_NOLOAD: &str = r#"
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;
fn ld_pv(k: u32) -> vec4<f32> { let f = f32(k); return pv[0] + vec4<f32>(f * 0.01 - 10.0 * floor(f * 0.001), f * 0.003, f, 1.0); }
fn ld_rpm(k: u32) -> vec4<f32> { let f = f32(k); return rpm[0] * f; }
"#;
const SRC_MAIN: &str = r#"
@compute @workgroup_size(128)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let a = gid.x;
    if (a >= prm.n) { return; }
    let pa = ld_pv(a);
    let cx = i32(pa.x / prm.cs);
    let cy = i32(pa.y / prm.cs);
    var s = 0.0;
    var t = 0.0;
    for (var oy = -RR; oy <= RR; oy++) {
        let y = cy + oy;
        if (y < 0 || y >= i32(prm.ncy)) { continue; }
        let x0 = max(cx - RR, 0);
        let x1 = min(cx + RR, i32(prm.ncx) - 1);
        let c0 = u32(y) * prm.ncx + u32(x0);
        let c1 = u32(y) * prm.ncx + u32(x1) + 1u;
        let kend = start[c1];
        for (var k = start[c0]; k < kend; k++) {
            if (k == a) { continue; }
            let pb = ld_pv(k);
            let d = pa.xy - pb.xy;
            let r2 = dot(d, d);
            if (r2 >= prm.r2) { continue; }
            let rb = ld_rpm(k);
            let q = sqrt(r2);
            let g = (1.0 - q) * (1.0 - q) * (1.0 - q);
            s += rb.z * g * dot(pa.zw - pb.zw, d);
            t += rb.z / rb.x * g * (pa.w - rb.y);
        }
    }
    outb[a] = vec4<f32>(s, t, 0.0, 0.0);
}
"#;


const SRC_SG: &str = r#"
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;

fn pair(pa: vec4<f32>, pb: vec4<f32>, rb: vec4<f32>, k: u32, a: u32, lo: u32, hi: u32, acc: ptr<function, vec2<f32>>) {
    if (k < lo || k >= hi || k == a) { return; }
    let d = pa.xy - pb.xy;
    let r2 = dot(d, d);
    if (r2 >= prm.r2) { return; }
    let q = sqrt(r2);
    let g = (1.0 - q) * (1.0 - q) * (1.0 - q);
    (*acc).x += rb.z * g * dot(pa.zw - pb.zw, d);
    (*acc).y += rb.z / rb.x * g * (pa.w - rb.y);
}

@compute @workgroup_size(128)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(subgroup_size) sgs: u32,
        @builtin(subgroup_invocation_id) lane: u32) {
    let a = gid.x;
    let ac = min(a, prm.n - 1u);
    let pa = pv[ac];
    let cx = i32(pa.x / prm.cs);
    let cy = i32(pa.y / prm.cs);
    var acc = vec2<f32>(0.0);
    let cy0 = subgroupBroadcastFirst(cy);
    let same = subgroupAll(cy == cy0);
    for (var oy = -RR; oy <= RR; oy++) {
        let y = cy + oy;
        if (y < 0 || y >= i32(prm.ncy)) { continue; }
        let x0 = max(cx - RR, 0);
        let x1 = min(cx + RR, i32(prm.ncx) - 1);
        let c0 = u32(y) * prm.ncx + u32(x0);
        let c1 = u32(y) * prm.ncx + u32(x1) + 1u;
        let lo = start[c0];
        let hi = start[c1];
        if (same && sgs == 8u) {
            let kmin = subgroupMin(lo);
            let kmax = subgroupMax(hi);
            for (var base = kmin; base < kmax; base += 8u) {
                let kk = min(base + lane, kmax - 1u);
                let pb = pv[kk];
                let rb = rpm[kk];
                pair(pa, subgroupBroadcast(pb, 0u), subgroupBroadcast(rb, 0u), base + 0u, a, lo, hi, &acc);
                pair(pa, subgroupBroadcast(pb, 1u), subgroupBroadcast(rb, 1u), base + 1u, a, lo, hi, &acc);
                pair(pa, subgroupBroadcast(pb, 2u), subgroupBroadcast(rb, 2u), base + 2u, a, lo, hi, &acc);
                pair(pa, subgroupBroadcast(pb, 3u), subgroupBroadcast(rb, 3u), base + 3u, a, lo, hi, &acc);
                pair(pa, subgroupBroadcast(pb, 4u), subgroupBroadcast(rb, 4u), base + 4u, a, lo, hi, &acc);
                pair(pa, subgroupBroadcast(pb, 5u), subgroupBroadcast(rb, 5u), base + 5u, a, lo, hi, &acc);
                pair(pa, subgroupBroadcast(pb, 6u), subgroupBroadcast(rb, 6u), base + 6u, a, lo, hi, &acc);
                pair(pa, subgroupBroadcast(pb, 7u), subgroupBroadcast(rb, 7u), base + 7u, a, lo, hi, &acc);
            }
        } else {
            for (var k = lo; k < hi; k++) {
                pair(pa, pv[k], rpm[k], k, a, lo, hi, &acc);
            }
        }
    }
    if (a < prm.n) {
        outb[a] = vec4<f32>(acc.x, acc.y, 0.0, 0.0);
    }
}
"#;

const SRC_BLK: &str = r#"
@group(0) @binding(3) var<storage, read> pv: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rpm: array<vec4<f32>>;

@compute @workgroup_size(8)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let first = wg.x * 8u;
    let last = min(first + 7u, prm.n - 1u);
    let a = first + lid;
    let ac = min(a, prm.n - 1u);
    let pa = pv[ac];
    let pf = pv[first];
    let pl = pv[last];
    let cx0 = i32(pf.x / prm.cs);
    let cy0 = i32(pf.y / prm.cs);
    let cx1 = i32(pl.x / prm.cs);
    let cy1 = i32(pl.y / prm.cs);
    var s = 0.0;
    var t = 0.0;
    if (cy0 == cy1) {
        for (var oy = -RR; oy <= RR; oy++) {
            let y = cy0 + oy;
            if (y < 0 || y >= i32(prm.ncy)) { continue; }
            let x0 = max(cx0 - RR, 0);
            let x1 = min(cx1 + RR, i32(prm.ncx) - 1);
            let c0 = u32(y) * prm.ncx + u32(x0);
            let c1 = u32(y) * prm.ncx + u32(x1) + 1u;
            let kend = start[c1];
            for (var k = start[c0]; k < kend; k++) {
                let pb = pv[k];
                let rb = rpm[k];
                let d = pa.xy - pb.xy;
                let r2 = dot(d, d);
                if (k != a && r2 < prm.r2) {
                    let q = sqrt(r2);
                    let g = (1.0 - q) * (1.0 - q) * (1.0 - q);
                    s += rb.z * g * dot(pa.zw - pb.zw, d);
                    t += rb.z / rb.x * g * (pa.w - rb.y);
                }
            }
        }
    } else {
        let cx = i32(pa.x / prm.cs);
        let cy = i32(pa.y / prm.cs);
        for (var oy = -RR; oy <= RR; oy++) {
            let y = cy + oy;
            if (y < 0 || y >= i32(prm.ncy)) { continue; }
            let x0 = max(cx - RR, 0);
            let x1 = min(cx + RR, i32(prm.ncx) - 1);
            let c0 = u32(y) * prm.ncx + u32(x0);
            let c1 = u32(y) * prm.ncx + u32(x1) + 1u;
            let kend = start[c1];
            for (var k = start[c0]; k < kend; k++) {
                let pb = pv[k];
                let d = pa.xy - pb.xy;
                let r2 = dot(d, d);
                if (k != a && r2 < prm.r2) {
                    let rb = rpm[k];
                    let q = sqrt(r2);
                    let g = (1.0 - q) * (1.0 - q) * (1.0 - q);
                    s += rb.z * g * dot(pa.zw - pb.zw, d);
                    t += rb.z / rb.x * g * (pa.w - rb.y);
                }
            }
        }
    }
    if (a < prm.n) {
        outb[a] = vec4<f32>(s, t, 0.0, 0.0);
    }
}
"#;

fn main() {
    let inst = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(inst.request_adapter(&wgpu::RequestAdapterOptions::default())).unwrap();
    println!("{:?}", adapter.get_info().name);
    let (dev, q) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: None,
        required_features: adapter.features() & wgpu::Features::SUBGROUP,
        required_limits: adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .unwrap();
    // lattice 260 x 95, dr = 1, h = 1.3, R = 2.6, cells R/2
    let dr = 1.0f32;
    let rr = 2.6 * dr;
    let reach: i32 = std::env::var("REACH").ok().and_then(|s| s.parse().ok()).unwrap_or(2);
    let cs = rr / reach as f32;
    let (nx, ny) = (260usize, 95usize);
    let mut pts = vec![];
    let mut seed = 1u64;
    let mut rnd = || { seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); ((seed >> 33) as f32) / (1u64 << 31) as f32 };
    for j in 0..ny { for i in 0..nx {
        pts.push([(i as f32 + 0.5 + 0.2 * (rnd() - 0.5)) * dr, (j as f32 + 0.5 + 0.2 * (rnd() - 0.5)) * dr, rnd(), rnd()]);
    }}
    let ncx = ((nx as f32 * dr) / cs).ceil() as usize + 1;
    let ncy = ((ny as f32 * dr) / cs).ceil() as usize + 1;
    let cell = |p: &[f32; 4]| ((p[1] / cs) as usize) * ncx + (p[0] / cs) as usize;
    pts.sort_by_key(|p| cell(p));
    let n = pts.len();
    let mut start = vec![0u32; ncx * ncy + 1];
    for p in &pts { start[cell(p) + 1] += 1; }
    for c in 0..ncx * ncy { start[c + 1] += start[c]; }
    let w = 4096u32;
    let hgt = (n as u32 + w - 1) / w;
    let mut pvd = vec![[0f32; 4]; (w * hgt) as usize];
    let mut rpd = vec![[0f32; 4]; (w * hgt) as usize];
    for (k, p) in pts.iter().enumerate() { pvd[k] = *p; rpd[k] = [1000.0 + rnd(), rnd(), 1.0, 0.0]; }
    let prm: [u32; 8] = [n as u32, ncx as u32, ncy as u32, w, cs.to_bits(), (rr * rr).to_bits(), 0, 0];
    let ub = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents: bytemuck::cast_slice(&prm), usage: wgpu::BufferUsages::UNIFORM });
    let st = |d: &[u8]| dev.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents: d, usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC });
    let sb = st(bytemuck::cast_slice(&start));
    let ob = st(&vec![0u8; n * 16]);
    let pvb = st(bytemuck::cast_slice(&pvd));
    let rpb = st(bytemuck::cast_slice(&rpd));
    let tex = |d: &[[f32; 4]]| {
        let t = dev.create_texture(&wgpu::TextureDescriptor { label: None, size: wgpu::Extent3d { width: w, height: hgt, depth_or_array_layers: 1 }, mip_level_count: 1, sample_count: 1, dimension: wgpu::TextureDimension::D2, format: wgpu::TextureFormat::Rgba32Float, usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST, view_formats: &[] });
        q.write_texture(wgpu::TexelCopyTextureInfo { texture: &t, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect: wgpu::TextureAspect::All }, bytemuck::cast_slice(d), wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(w * 16), rows_per_image: Some(hgt) }, wgpu::Extent3d { width: w, height: hgt, depth_or_array_layers: 1 });
        t.create_view(&Default::default())
    };
    let tpv = tex(&pvd);
    let trp = tex(&rpd);
    let reps = std::env::var("REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(50u32);
    let only = std::env::var("ONLY").unwrap_or_default();
    let mut results = vec![];
    for (name, body) in [("buffer", SRC_BUF), ("texture", SRC_TEX), ("noload", SRC_NOLOAD), ("subgroup", ""), ("block", "")] {
        if !only.is_empty() && only != name { continue; }
        let src = if name == "block" { format!("{SRC_COMMON}{}", SRC_BLK.replace("RR", &reach.to_string())) } else if name == "subgroup" { format!("{SRC_COMMON}{}", SRC_SG.replace("RR", &reach.to_string())) } else { format!("{SRC_COMMON}{body}{}", SRC_MAIN.replace("RR", &reach.to_string())) };
        let m = dev.create_shader_module(wgpu::ShaderModuleDescriptor { label: None, source: wgpu::ShaderSource::Wgsl(src.into()) });
        let pl = dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor { label: None, layout: None, module: &m, entry_point: Some("main"), compilation_options: Default::default(), cache: None });
        let bgl = pl.get_bind_group_layout(0);
        let e3 = if name != "texture" { pvb.as_entire_binding() } else { wgpu::BindingResource::TextureView(&tpv) };
        let e4 = if name != "texture" { rpb.as_entire_binding() } else { wgpu::BindingResource::TextureView(&trp) };
        let bg = dev.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout: &bgl, entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: ub.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: sb.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: ob.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 3, resource: e3 },
            wgpu::BindGroupEntry { binding: 4, resource: e4 },
        ]});
        let run = |k: u32| {
            let mut enc = dev.create_command_encoder(&Default::default());
            { let mut cp = enc.begin_compute_pass(&Default::default());
              cp.set_pipeline(&pl); cp.set_bind_group(0, &bg, &[]);
              let wgs = if name == "block" { (n as u32 + 7) / 8 } else { (n as u32 + 127) / 128 }; for _ in 0..k { cp.dispatch_workgroups(wgs, 1, 1); } }
            q.submit([enc.finish()]);
            dev.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        };
        run(2);
        let t0 = std::time::Instant::now();
        run(reps);
        let ms = t0.elapsed().as_secs_f64() * 1e3 / reps as f64;
        results.push((name, ms));
        {
            let rb = dev.create_buffer(&wgpu::BufferDescriptor { label: None, size: (n * 16) as u64, usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST, mapped_at_creation: false });
            let mut enc = dev.create_command_encoder(&Default::default());
            enc.copy_buffer_to_buffer(&ob, 0, &rb, 0, (n * 16) as u64);
            q.submit([enc.finish()]);
            rb.slice(..).map_async(wgpu::MapMode::Read, |_| {});
            dev.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            let v: Vec<f32> = bytemuck::cast_slice(&rb.slice(..).get_mapped_range().unwrap()).to_vec();
            let sum: f64 = v.iter().map(|x| *x as f64).sum();
            println!("  checksum {sum:.9e}, first {:?}", &v[..4]);
        }
        println!("{name}: {n} particles, {ms:.3} ms per pass, {:.3e} particle-passes/s", n as f64 / (ms * 1e-3));
    }
}
