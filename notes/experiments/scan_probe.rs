// Session 9 (notes/2026-12-13-session-9.md). Not built with the crate: copy it to examples/ and
// run `cargo run --release --example scan_probe` (N values, REPS timed dispatches, ONLY=current|subgroup8).
// Probe: cost of one level of the block scan (exclusive scan of each 4096-value block in place,
// block totals to sums) through this adapter: the current bin_scan_local against a subgroup form.
// N values, REPS timed dispatches per variant, alternating.
use std::time::Instant;
use wgpu::util::DeviceExt;

const A: &str = include_str!("../shaders/bin_scan_local.wgsl");

const B: &str = r#"
struct ScanParams { n: u32, _p0: u32, _p1: u32, _p2: u32 }
@group(0) @binding(15) var<storage, read_write> data: array<u32>;
@group(0) @binding(16) var<storage, read_write> sums: array<u32>;
@group(0) @binding(17) var<uniform> sp: ScanParams;
const BLOCK: u32 = 4096u;
@compute @workgroup_size(8)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(subgroup_invocation_id) lane: u32) {
    let block = wg.y * nwg.x + wg.x;
    let first = block * BLOCK;
    var carry = 0u;
    for (var j = 0u; j < BLOCK; j = j + 8u) {
        let i = first + j + lane;
        var v = 0u;
        if (i < sp.n) {
            v = data[i];
        }
        let incl = subgroupInclusiveAdd(v);
        if (i < sp.n) {
            data[i] = carry + incl - v;
        }
        carry += subgroupBroadcast(incl, 7u);
    }
    if (lane == 0u) {
        sums[block] = carry;
    }
}
"#;

fn main() {
    let n: u32 = std::env::var("N").ok().and_then(|s| s.parse().ok()).unwrap_or(123_000);
    let reps: usize = std::env::var("REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(50);
    let only = std::env::var("ONLY").ok();
    let ctx = remous::gpu::context::GpuContext::new().unwrap();
    eprintln!("{}", ctx.adapter_name());
    let (dev, queue) = (&ctx.device, &ctx.queue);
    let vals: Vec<u32> = (0..n).map(|i| (i.wrapping_mul(2654435761) >> 29) & 3).collect();
    let nb = n.div_ceil(4096);
    let mk = |src: &str| {
        let m = dev.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: None,
            source: wgpu::ShaderSource::Wgsl(src.into()),
        });
        dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: None,
            layout: None,
            module: &m,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        })
    };
    let variants: Vec<(&str, &str)> = vec![("current", A), ("subgroup8", B)];
    let variants: Vec<_> = variants.into_iter().filter(|v| only.as_deref().is_none_or(|o| o == v.0)).collect();
    for (name, src) in &variants {
        let p = mk(src);
        let data = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytemuck::cast_slice(&vals),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
        });
        let sums = dev.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: 4 * nb as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let spb = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytemuck::cast_slice(&[n, 0, 0, 0]),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bg = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &p.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 15, resource: data.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 16, resource: sums.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 17, resource: spb.as_entire_binding() },
            ],
        });
        // correctness: one dispatch on the input, read back
        let run = |k: usize| {
            let mut enc = dev.create_command_encoder(&Default::default());
            for _ in 0..k {
                let mut cp = enc.begin_compute_pass(&Default::default());
                cp.set_pipeline(&p);
                cp.set_bind_group(0, &bg, &[]);
                cp.dispatch_workgroups(nb, 1, 1);
            }
            queue.submit([enc.finish()]);
            dev.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        };
        run(1);
        let rd = dev.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: 4 * n as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = dev.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(&data, 0, &rd, 0, 4 * n as u64);
        queue.submit([enc.finish()]);
        rd.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        dev.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        let got: Vec<u32> = bytemuck::cast_slice(&rd.slice(..).get_mapped_range().unwrap()).to_vec();
        let mut want = vals.clone();
        for b in want.chunks_mut(4096) {
            let mut acc = 0;
            for v in b.iter_mut() {
                let x = *v;
                *v = acc;
                acc += x;
            }
        }
        assert_eq!(got, want, "{name}");
        let t = Instant::now();
        run(reps);
        eprintln!("{name}: {:.3} ms per dispatch (N = {n})", t.elapsed().as_secs_f64() * 1e3 / reps as f64);
    }
}
