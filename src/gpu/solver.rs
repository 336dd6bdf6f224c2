//! The GPU host: buffers, pipelines and the fixed list of passes of one step. Many steps go into
//! one submission; dt is reduced and used on the GPU; the host maps the small status block once
//! per batch and reads particles back only at output times.

use super::context::{GpuContext, GpuError};
use super::pipe::{Pipe, Size};
use super::shaders;
use crate::case::{Case, Integrator};
use crate::cpu::bin::SCAN_BLOCK;
use crate::cpu::closure::ClosureParams;
use crate::geometry::{self, Particles, NO_BODY};
use crate::layout::Count4;
use crate::layout::GpuMotion;
use crate::layout::{GpuState, SimParams};
use crate::step::{self, Pass as StepPass};
use bytemuck::Pod;
use std::collections::HashMap;
use wgpu::util::DeviceExt;

/// Binding numbers shared by every shader (see shaders/*.wgsl).
pub mod bind {
    pub const PARAMS: u32 = 0;
    pub const STATE: u32 = 1;
    pub const MOTIONS: u32 = 2;
    /// (x, y, u, v)
    pub const PV: u32 = 3;
    /// (rho, p, mass, flags)
    pub const RPM: u32 = 4;
    /// 2n entries: at `[a]` (u_w, v_w, 0, 0), the viscous-term velocity of a wall particle, or
    /// (-, -, rho_h, -), the hydrostatic density of a fluid particle (whose u_w is its velocity,
    /// in pv); at [n + a] the right side (p, rho, u_w, v_w) of a two-sided wall particle a. The
    /// reorder's scratch between steps: wall_extrapolation writes what the step reads
    pub const UW: u32 = 5;
    /// (a_x, a_y, d rho/dt, stress ratio) per particle, then the partials of the time step, one
    /// per workgroup of the forces pass
    pub const AD: u32 = 7;
    /// state n of the predictor: (u, v, rho, 0)
    pub const SN: u32 = 8;
    /// initial positions (x0, y0, 0, 0)
    pub const P0: u32 = 9;
    pub const CELL: u32 = 10;
    pub const START: u32 = 11;
    pub const CURSOR: u32 = 12;
    pub const SORTED: u32 = 13;
    pub const SCAN_DATA: u32 = 15;
    pub const SCAN_SUMS: u32 = 16;
    pub const SCAN_PARAMS: u32 = 17;
    pub const REDUCE_PARAMS: u32 = 18;
    /// velocity gradient (G11, G12, G21, G22)
    pub const GRAD: u32 = 19;
    /// (nu_iso, nu_anti, k, eps)
    pub const NU_K: u32 = 20;
    /// (production, D_k, D_eps, 0)
    pub const PROD: u32 = 21;
    /// closure constants (uniform)
    pub const CLOSURE: u32 = 22;
    /// bin_reorder's field (rebound per field), its scratch destination and the offset there
    pub const REORDER_SRC: u32 = 23;
    pub const REORDER_DST: u32 = 24;
    pub const REORDER_PARAMS: u32 = 25;
    /// (y, u*) of each fluid particle: its distance to the wall and the wall's friction velocity
    /// (wall_distance, with the eddy viscosity damped towards walls; one entry otherwise)
    pub const WALL_Y: u32 = 26;
}

/// Slots for the partials of the time step per workgroup of the forces pass: one, or where its
/// subgroup form serves (a partial per subgroup, shaders/common/dt_partial_subgroup.wgsl), the
/// most subgroups a workgroup of 128 holds on the adapter.
fn dt_partials_per_group(ctx: &GpuContext) -> u32 {
    if ctx.shared_neighbour_loads() {
        WG / ctx.info.subgroup_min_size.clamp(1, WG)
    } else {
        1
    }
}

/// Particles whose original index p0.z (a float, exact up to 2^24) can carry.
pub const MAX_PARTICLES: u64 = 1 << 24;

const WG: u32 = 128;
/// Particles per invocation of the simple per-particle passes (= PER_INVOCATION of
/// shaders/common/params.wgsl, which says why).
pub const PER_INVOCATION: u32 = 4;

/// Particle flags as the shaders read them from rpm.w: kind + 4 two_sided + 8 (body + 1) +
/// 2^22 phase (crate::phase: 0 water, 1 air), an integer-valued float below 2^23 (so up to
/// [`MAX_BODIES`] moving walls).
pub fn flags(kind: u32, two_sided: u32, body: u32, phase: u32) -> f32 {
    let b = if body == NO_BODY { 0 } else { body + 1 };
    (kind | (two_sided << 2) | (b << 3) | (phase << 22)) as f32
}

/// The most moving walls the flags carry: body + 1 below 2^19, under the phase's bit (bodies 0 to 2^19 - 2).
pub const MAX_BODIES: usize = (1 << 19) - 1;

/// The kind back from rpm.w.
pub fn kind_of_flags(f: f32) -> u32 {
    (f as u32) & 3
}

/// The workgroups (x, y) of a dispatch of `size` over n particles: a second dimension past the
/// adapter's limit per dimension.
fn groups_for(size: Size, n: usize, limits: &wgpu::Limits) -> (u32, u32) {
    let g = match size {
        Size::Particles => (n as u32).div_ceil(WG),
        Size::Simple => (n as u32).div_ceil(WG * PER_INVOCATION),
        Size::Groups(g) => g,
        Size::One => 1,
    }
    .max(1);
    let max = limits.max_compute_workgroups_per_dimension.min(65535);
    if g <= max {
        (g, 1)
    } else {
        (max, g.div_ceil(max))
    }
}

/// Timestamp profiler of one step (adapters with timestamp queries inside passes).
struct Prof {
    qs: wgpu::QuerySet,
    labels: Vec<&'static str>,
    cap: u32,
}

/// A piece of the step for the encoder: the preparation (at the step's start, with the reorder
/// where asked, or mid-step), or dispatches in one compute pass.
enum Segment {
    Prepare { start: bool },
    Dispatch(Vec<Pipe>),
}

struct Pass {
    pipe: Pipe,
    bind_group: wgpu::BindGroup,
    size: Size,
}

/// A snapshot copied on the GPU into staging buffers and being mapped, so that the solver can
/// go on stepping while the host waits for it (see [`GpuSolver::stage`]).
pub struct Staged {
    t: f64,
    set: usize,
    bindings: Vec<u32>,
    /// Whether every state binding was copied too (a checkpoint with the snapshot).
    checkpoint: bool,
    mapped: std::sync::Arc<std::sync::atomic::AtomicUsize>,
    submission: wgpu::SubmissionIndex,
}

/// The GPU solver. Public fields are read by the tests and the bench.
pub struct GpuSolver {
    pub ctx: GpuContext,
    pub prm: SimParams,
    pub n: usize,
    pub integrator: Integrator,
    pub cp: ClosureParams,
    buffers: HashMap<u32, wgpu::Buffer>,
    scan_levels: Vec<(wgpu::Buffer, wgpu::Buffer, wgpu::Buffer, u32)>,
    pipelines: HashMap<Pipe, wgpu::ComputePipeline>,
    passes: HashMap<Pipe, Pass>,
    scan_passes: Vec<Pass>,
    /// bin_reorder once per field, and the copies of its scratch back: (pass, scratch
    /// binding, byte offset there, field binding)
    reorder_passes: Vec<(Pass, u32, u64, u32)>,
    /// The step as encode_step walks it: step::passes with each pass's pipelines, made once
    /// (the integrator, the closure and the adapter's forms are fixed).
    step_plan: Vec<Segment>,
    /// Host copy of what does not change on the GPU: masses are read back, bodies and initial
    /// positions kept here.
    template: Particles,
    pub bytes: u64,
    prof: std::cell::RefCell<Option<Prof>>,
    /// whether the binning takes its subgroup forms (set_subgroup_binning)
    subgroup_binning: bool,
    /// Two sets of staging buffers for snapshots (binding -> buffer), used in turn.
    staging: [HashMap<u32, wgpu::Buffer>; 2],
    next_set: usize,
}

fn storage(device: &wgpu::Device, label: &str, data: &[u8], min: u64) -> wgpu::Buffer {
    let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
    let size = (data.len() as u64).max(min).max(16).div_ceil(16) * 16;
    if data.is_empty() {
        device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false })
    } else {
        let mut bytes = data.to_vec();
        bytes.resize(size as usize, 0);
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: &bytes, usage })
    }
}

/// A uniform buffer holding `bytes`.
fn uniform(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytes,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    })
}

/// Whether n particles on the case's grid fit the adapter: refused before any allocation.
fn fits(ctx: &GpuContext, prm: &SimParams, n: usize) -> Result<(), GpuError> {
    let ncell = prm.n_cells as usize;
    // fit check before any allocation: the largest binding is uw, 2n vec4 entries
    let max_bind = ctx.limits.max_storage_buffer_binding_size.min(ctx.limits.max_buffer_size);
    let need = 32 * n as u64;
    if n as u64 > MAX_PARTICLES {
        return Err(GpuError::TooLarge {
            adapter: ctx.adapter_name(),
            what: format!("{n} particles: the index carried through the reorder is exact below 2^24"),
            fits: MAX_PARTICLES,
        });
    }
    if need > max_bind {
        return Err(GpuError::TooLarge {
            adapter: ctx.adapter_name(),
            what: format!("{n} particles need a {need}-byte storage binding, the adapter allows {max_bind}"),
            fits: max_bind / 32,
        });
    }
    if 4 * (ncell as u64 + 1) > max_bind {
        return Err(GpuError::TooLarge {
            adapter: ctx.adapter_name(),
            what: format!("{ncell} cells exceed the largest storage binding"),
            fits: n as u64 * max_bind / (4 * (ncell as u64 + 1)),
        });
    }
    // the shaders' cell_of takes a column or row below 2^23 (params.wgsl small_u32)
    if prm.ncell.iter().any(|&c| c >= 1 << 23) {
        return Err(GpuError::GridTooWide { ncx: prm.ncell[0], ncy: prm.ncell[1] });
    }
    let groups = (n as u64).div_ceil(WG as u64);
    let max_dim = ctx.limits.max_compute_workgroups_per_dimension as u64;
    if groups > max_dim * max_dim {
        return Err(GpuError::TooLarge {
            adapter: ctx.adapter_name(),
            what: "the dispatch is larger than the adapter's workgroup grid".into(),
            fits: max_dim * max_dim * WG as u64,
        });
    }
    Ok(())
}

/// The solver's buffers by binding, their sizes from n particles and the case's grid.
fn make_buffers(
    ctx: &GpuContext,
    prm: &SimParams,
    motions: &[GpuMotion],
    cp: &ClosureParams,
) -> HashMap<u32, wgpu::Buffer> {
    let dev = &ctx.device;
    let n = prm.n_particles as usize;
    let ncell = prm.n_cells as usize;
    let mut buffers = HashMap::new();
    buffers.insert(bind::PARAMS, uniform(dev, "params", bytemuck::bytes_of(prm)));
    let st = GpuState::initial();
    buffers.insert(bind::STATE, storage(dev, "state", bytemuck::bytes_of(&st), 0));
    let mut mot = motions.to_vec();
    if mot.is_empty() {
        mot.push(GpuMotion::default()); // zero-size bindings are errors
    }
    buffers.insert(bind::MOTIONS, storage(dev, "motions", bytemuck::cast_slice(&mot), 0));
    let v4 = 16 * n as u64;
    // the forces pass writes one partial of the time step per workgroup after the n
    // particles' ad (shaders/common/dt_partial.wgsl), its subgroup form one per subgroup,
    // DT_PARTIALS_PER_GROUP slots a workgroup; dt_final reduces them
    let per_group = dt_partials_per_group(ctx);
    let n_partial = {
        let (x, y) = groups_for(Size::Particles, n, &ctx.limits);
        x * y * per_group
    };
    buffers.insert(bind::AD, storage(dev, "ad", &[], v4 + 16 * n_partial as u64));
    for (b, label) in [
        (bind::PV, "pv"),
        (bind::RPM, "rpm"),
        (bind::SN, "sn"),
        (bind::P0, "p0"),
        (bind::GRAD, "grad"),
        (bind::PROD, "prod"),
    ] {
        buffers.insert(b, storage(dev, label, &[], v4));
    }
    buffers.insert(bind::UW, storage(dev, "uw", &[], 2 * v4));
    let wall_y = if cp.damped() { 8 * n.max(1) as u64 } else { 8 };
    buffers.insert(bind::WALL_Y, storage(dev, "wall_y", &[], wall_y));
    let (k0, eps0) = if cp.kind.has_k() { (cp.k0, cp.eps0) } else { (0.0, 0.0) };
    let nu_k: Vec<[f32; 4]> = vec![[0.0, 0.0, k0, eps0]; n.max(1)];
    buffers.insert(bind::NU_K, storage(dev, "nu_k", bytemuck::cast_slice(&nu_k), v4));
    buffers.insert(bind::CLOSURE, uniform(dev, "closure", bytemuck::bytes_of(&cp.gpu())));
    buffers.insert(bind::CELL, storage(dev, "cell", &[], 4 * n as u64));
    buffers.insert(bind::SORTED, storage(dev, "sorted", &[], 4 * n as u64));
    buffers.insert(bind::START, storage(dev, "start", &[], 4 * (ncell as u64 + 1)));
    buffers.insert(bind::CURSOR, storage(dev, "cursor", &[], 4 * (ncell as u64 + 1)));
    buffers.insert(
        bind::REDUCE_PARAMS,
        uniform(dev, "reduce params", bytemuck::bytes_of(&Count4 { n: n_partial, _p: [0; 3] })),
    );
    buffers
}

/// The scan's levels: (data, block sums, params, length); level 0 scans START in place.
fn make_scan_levels(
    ctx: &GpuContext,
    buffers: &HashMap<u32, wgpu::Buffer>,
    ncell: usize,
) -> Vec<(wgpu::Buffer, wgpu::Buffer, wgpu::Buffer, u32)> {
    let dev = &ctx.device;
    // scan levels: level 0 scans START in place (ncell + 1 values), each level's block totals
    // the next
    let mut scan_levels = vec![];
    let mut len = ncell as u32 + 1;
    loop {
        let nb = len.div_ceil(SCAN_BLOCK as u32);
        let sums = storage(dev, "scan sums", &[], 4 * nb as u64);
        let sp = uniform(dev, "scan params", bytemuck::bytes_of(&Count4 { n: len, _p: [0; 3] }));
        let data = if scan_levels.is_empty() {
            buffers[&bind::START].clone()
        } else {
            let prev: &(wgpu::Buffer, wgpu::Buffer, wgpu::Buffer, u32) = scan_levels.last().unwrap();
            prev.1.clone()
        };
        scan_levels.push((data, sums, sp, len));
        // the subgroup scan (ctx.subgroup_scan) takes level 0 only: each block sums the totals
        // before it
        if nb <= 1 || ctx.subgroup_scan() {
            break;
        }
        len = nb;
    }
    scan_levels
}

/// Every pipeline the adapter takes (subgroup forms where it has subgroups), with the case's
/// switches as pipeline constants.
fn make_pipelines(ctx: &GpuContext, prm: &SimParams) -> HashMap<Pipe, wgpu::ComputePipeline> {
    let dev = &ctx.device;
    let mut pipelines = HashMap::new();
    let subgroups = ctx.shared_neighbour_loads();
    let runtime_checks = wgpu::ShaderRuntimeChecks {
        force_loop_bounding: std::env::var_os("REMOUS_LOOP_BOUNDING").is_some_and(|v| v == "1"),
        ..wgpu::ShaderRuntimeChecks::checked()
    };
    for pipe in Pipe::every() {
        if pipe.needs_subgroups() && !subgroups {
            continue;
        }
        let name = pipe.name();
        let shader = shaders::shader_of(name);
        let constants = shaders::VARIANTS.iter().find(|v| v.0 == name).map_or(&[][..], |v| v.2);
        let src = shaders::source_for(shader, ctx.subgroup_ids()).expect("listed shader");
        // the case's switches as pipeline constants where the shader has them
        // (common/params.wgsl, common/kernel.wgsl)
        let mut constants = constants.to_vec();
        for (name, value) in [
            ("KERNEL", prm.kernel),
            ("PERIODIC", prm.periodic),
            ("DIFFUSION", prm.diffusion),
            ("CLOSURE", prm.closure),
            ("TWO_PHASE", prm.two_phase),
            ("DT_PARTIALS_PER_GROUP", dt_partials_per_group(ctx)),
        ] {
            if src.contains(&format!("override {name}:")) {
                constants.push((name, value as f64));
            }
        }
        let desc = wgpu::ShaderModuleDescriptor { label: Some(name), source: wgpu::ShaderSource::Wgsl(src.into()) };
        // SAFETY: naga's loop guard (a counter in every loop) is left out: every loop in
        // shaders/ ends (counted loops over cell runs, scan levels and cells, whose bounds
        // come from the binning). Bounds checks stay. REMOUS_LOOP_BOUNDING=1 puts the guard
        // back (a hang to debug). Through lavapipe a step then takes 3.7 % fewer
        // instructions (callgrind); in wall time the gain is within a shared machine's noise.
        let module = unsafe { dev.create_shader_module_trusted(desc, runtime_checks) };
        let pipeline = dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(name),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            cache: None,
        });
        pipelines.insert(pipe, pipeline);
    }
    pipelines
}

impl GpuSolver {
    /// Build the solver for a case on the best adapter.
    pub fn new(case: &Case) -> Result<GpuSolver, GpuError> {
        let ps = geometry::build(case);
        let y_ref = case.water_top();
        let prm = SimParams::new(case, ps.len(), y_ref);
        let motions: Vec<GpuMotion> = geometry::moving_walls(case).iter().map(GpuMotion::from_case).collect();
        let ctx = GpuContext::new()?;
        let cp = ClosureParams::new(case);
        let mut s = GpuSolver::with_context(ctx, prm, &ps, &motions, case.numerics.integrator, cp)?;
        s.run_pipe(Pipe::GateMotion);
        Ok(s)
    }

    /// Build on a given context from a particle state (the tests use random states).
    pub fn with_context(
        ctx: GpuContext,
        prm: SimParams,
        ps: &Particles,
        motions: &[GpuMotion],
        integrator: Integrator,
        cp: ClosureParams,
    ) -> Result<GpuSolver, GpuError> {
        let n = ps.len();
        fits(&ctx, &prm, n)?;
        if motions.len() > MAX_BODIES {
            return Err(GpuError::TooLarge {
                adapter: ctx.adapter_name(),
                what: format!("{} moving walls: the particle flags carry a body below 2^19 - 1", motions.len()),
                fits: MAX_BODIES as u64,
            });
        }
        let mut prm = prm;
        prm.n_particles = n as u32;
        prm.n_bodies = motions.len() as u32;
        let buffers = make_buffers(&ctx, &prm, motions, &cp);
        let scan_levels = make_scan_levels(&ctx, &buffers, prm.n_cells as usize);
        let pipelines = make_pipelines(&ctx, &prm);
        let bytes =
            buffers.values().map(|b| b.size()).sum::<u64>() + scan_levels.iter().map(|l| l.1.size()).sum::<u64>();
        let mut s = GpuSolver {
            ctx,
            prm,
            n,
            integrator,
            cp,
            buffers,
            scan_levels,
            pipelines,
            passes: HashMap::new(),
            scan_passes: vec![],
            reorder_passes: vec![],
            step_plan: vec![],
            template: ps.clone(),
            staging: [HashMap::new(), HashMap::new()],
            next_set: 0,
            bytes,
            prof: std::cell::RefCell::new(None),
            subgroup_binning: false,
        };
        s.subgroup_binning = s.ctx.shared_neighbour_loads();
        s.build_passes();
        s.step_plan = s.build_step_plan();
        s.upload(ps);
        Ok(s)
    }

    fn pipeline(&self, pipe: Pipe) -> &wgpu::ComputePipeline {
        self.pipelines.get(&pipe).unwrap_or_else(|| panic!("pipeline {} not built", pipe.name()))
    }

    fn bind_group(&self, pipe: Pipe, over: &[(u32, &wgpu::Buffer)]) -> wgpu::BindGroup {
        let name = pipe.name();
        let src = shaders::source(shaders::shader_of(name)).unwrap();
        let entries: Vec<wgpu::BindGroupEntry> = shaders::bindings(&src)
            .into_iter()
            .map(|b| {
                let buf = over.iter().find(|o| o.0 == b).map(|o| o.1).unwrap_or_else(|| &self.buffers[&b]);
                wgpu::BindGroupEntry { binding: b, resource: buf.as_entire_binding() }
            })
            .collect();
        self.ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(name),
            layout: &self.pipeline(pipe).get_bind_group_layout(0),
            entries: &entries,
        })
    }

    fn build_passes(&mut self) {
        // every pipeline built but the scan's and the reorder's (below, one per level and field)
        let step_pipes = Pipe::every().into_iter().filter(|p| self.pipelines.contains_key(p) && *p != Pipe::BinReorder);
        for (pipe, size) in step_pipes.filter_map(|p| Some((p, p.size()?))).collect::<Vec<_>>() {
            // bin_count (and its bin_cells) sums the block totals into the scan's first level
            let bg = self.bind_group(pipe, &[(bind::SCAN_SUMS, &self.scan_levels[0].1)]);
            self.passes.insert(pipe, Pass { pipe, bind_group: bg, size });
        }
        // scan: on lavapipe the subgroup pass over level 0, from bin_count's block totals (writing
        // the cursors too);
        // elsewhere local passes up the levels, add passes back down
        let mut scan = vec![];
        if self.ctx.subgroup_scan() {
            let l = &self.scan_levels[0];
            let groups = l.3.div_ceil(SCAN_BLOCK as u32);
            let pipe = Pipe::BinScanSubgroup;
            let bg =
                self.bind_group(pipe, &[(bind::SCAN_DATA, &l.0), (bind::SCAN_SUMS, &l.1), (bind::SCAN_PARAMS, &l.2)]);
            scan.push(Pass { pipe, bind_group: bg, size: Size::Groups(groups) });
        } else {
            for l in &self.scan_levels {
                let pipe = Pipe::BinScanLocal;
                let bg = self
                    .bind_group(pipe, &[(bind::SCAN_DATA, &l.0), (bind::SCAN_SUMS, &l.1), (bind::SCAN_PARAMS, &l.2)]);
                let groups = l.3.div_ceil(SCAN_BLOCK as u32);
                scan.push(Pass { pipe, bind_group: bg, size: Size::Groups(groups) });
            }
            for l in self.scan_levels.iter().rev() {
                if l.3.div_ceil(SCAN_BLOCK as u32) <= 1 {
                    continue;
                }
                let groups = l.3.div_ceil(SCAN_BLOCK as u32);
                let pipe = Pipe::BinScanAdd;
                let bg = self
                    .bind_group(pipe, &[(bind::SCAN_DATA, &l.0), (bind::SCAN_SUMS, &l.1), (bind::SCAN_PARAMS, &l.2)]);
                scan.push(Pass { pipe, bind_group: bg, size: Size::Groups(groups) });
            }
        }
        self.scan_passes = scan;
        // the reorder: each persistent field into scratch that the step rewrites before it reads
        // it (uw's two halves, ad, sn: wall_extrapolation, forces and the predictor write them);
        // nu_k with a closure (k and eps live from step to step; nu_T is recomputed, but a
        // particle out of the domain keeps its last)
        let n16 = 16 * self.n as u64;
        let mut fields = vec![(bind::PV, bind::UW, 0), (bind::RPM, bind::UW, n16), (bind::P0, bind::AD, 0)];
        if self.cp.kind.turbulent() {
            fields.push((bind::NU_K, bind::SN, 0));
        }
        let mut reorder = vec![];
        for (field, scratch, offset) in fields {
            let rp = self.ctx.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("reorder params"),
                contents: bytemuck::bytes_of(&Count4 { n: (offset / 16) as u32, _p: [0; 3] }),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let (src, dst) = (&self.buffers[&field], &self.buffers[&scratch]);
            let pipe = Pipe::BinReorder;
            let bg = self
                .bind_group(pipe, &[(bind::REORDER_SRC, src), (bind::REORDER_DST, dst), (bind::REORDER_PARAMS, &rp)]);
            let p = Pass { pipe, bind_group: bg, size: Size::Simple };
            reorder.push((p, scratch, offset, field));
        }
        self.reorder_passes = reorder;
    }

    fn groups(&self, size: Size) -> (u32, u32) {
        groups_for(size, self.n, &self.ctx.limits)
    }

    fn dispatch(&self, cp: &mut wgpu::ComputePass, p: &Pass) {
        cp.set_pipeline(self.pipeline(p.pipe));
        cp.set_bind_group(0, &p.bind_group, &[]);
        let (x, y) = self.groups(p.size);
        let mut prof = self.prof.borrow_mut();
        match prof.as_mut() {
            Some(pr) if (pr.labels.len() as u32) < pr.cap => {
                let k = 2 * pr.labels.len() as u32;
                cp.write_timestamp(&pr.qs, k);
                cp.dispatch_workgroups(x, y, 1);
                cp.write_timestamp(&pr.qs, k + 1);
                pr.labels.push(p.pipe.name());
            }
            _ => cp.dispatch_workgroups(x, y, 1),
        }
    }

    /// Milliseconds per pass over one step (one that begins with the reorder, as the first step
    /// of a submission does), from timestamp queries; None where the adapter has no timestamps
    /// inside passes. Repeated passes (the two evaluations of the symplectic
    /// scheme, the scan levels) are summed under their name, in first-seen order.
    pub fn profile_step(&mut self) -> Option<Vec<(&'static str, f64)>> {
        if !self.ctx.device.features().contains(wgpu::Features::TIMESTAMP_QUERY_INSIDE_PASSES) {
            return None;
        }
        let cap = 256u32;
        let qs = self.ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("profile"),
            ty: wgpu::QueryType::Timestamp,
            count: 2 * cap,
        });
        *self.prof.borrow_mut() = Some(Prof { qs, labels: vec![], cap });
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.encode_step(&mut enc, true);
        let pr = self.prof.borrow_mut().take().expect("profiler set");
        let n = 2 * pr.labels.len() as u32;
        let resolve = self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps"),
            size: 8 * n.max(2) as u64,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        enc.resolve_query_set(&pr.qs, 0..n, &resolve, 0);
        self.ctx.queue.submit([enc.finish()]);
        let ticks: Vec<u64> = self.read_raw(&resolve);
        let period = self.ctx.queue.get_timestamp_period() as f64;
        let mut out: Vec<(&'static str, f64)> = vec![];
        for (k, name) in pr.labels.iter().enumerate() {
            let ms = ticks[2 * k + 1].saturating_sub(ticks[2 * k]) as f64 * period * 1e-6;
            match out.iter_mut().find(|o| o.0 == *name) {
                Some(o) => o.1 += ms,
                None => out.push((name, ms)),
            }
        }
        Some(out)
    }

    fn dispatch_all(&self, enc: &mut wgpu::CommandEncoder, pipes: &[Pipe]) {
        let mut cp = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: None, timestamp_writes: None });
        for p in pipes {
            let pass = self.passes.get(p).unwrap_or_else(|| panic!("pass {} not built", p.name()));
            self.dispatch(&mut cp, pass);
        }
    }

    /// Binning: clear, count, scan, copy to the cursors, scatter, sort inside cells.
    fn encode_bin(&self, enc: &mut wgpu::CommandEncoder) {
        enc.clear_buffer(&self.buffers[&bind::START], 0, None);
        // bin_count's block totals, for bin_scan_subgroup (bin_scan_local writes them itself)
        if self.ctx.subgroup_scan() {
            enc.clear_buffer(&self.scan_levels[0].1, 0, None);
        }
        {
            let mut cp =
                enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("bin"), timestamp_writes: None });
            self.dispatch(&mut cp, &self.passes[&Pipe::BinCount { shared: self.subgroup_binning }]);
            for p in &self.scan_passes {
                self.dispatch(&mut cp, p);
            }
        }
        // bin_scan_subgroup writes the cursors itself
        if !self.ctx.subgroup_scan() {
            let size = self.buffers[&bind::START].size();
            enc.copy_buffer_to_buffer(&self.buffers[&bind::START], 0, &self.buffers[&bind::CURSOR], 0, size);
        }
        self.dispatch_all(enc, &[Pipe::BinScatter { shared: self.subgroup_binning }, Pipe::BinSortCells]);
    }

    /// Whether the binning takes its subgroup forms (bin_count_subgroup, bin_scatter_subgroup:
    /// one atomic per run of lanes in one cell, the same counts and cell lists), where they are
    /// built (a CPU adapter with subgroups, as the other subgroup forms): on by default there;
    /// off for the plain passes, which tests and comparisons run on the same adapter. Returns
    /// whether they are on.
    pub fn set_subgroup_binning(&mut self, on: bool) -> bool {
        self.subgroup_binning = on && self.ctx.shared_neighbour_loads();
        self.subgroup_binning
    }

    /// The reorder of the particle arrays into the cell order of the last binning: bin_reorder
    /// per field into scratch, the copies back, and bin_cells (the identity cell list).
    fn encode_reorder(&self, enc: &mut wgpu::CommandEncoder) {
        {
            let mut cp =
                enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("reorder"), timestamp_writes: None });
            for (p, ..) in &self.reorder_passes {
                self.dispatch(&mut cp, p);
            }
        }
        let n16 = 16 * self.n as u64;
        for (_, scratch, offset, field) in &self.reorder_passes {
            enc.copy_buffer_to_buffer(&self.buffers[scratch], *offset, &self.buffers[field], 0, n16);
        }
        self.dispatch_all(enc, &[Pipe::BinCells]);
    }

    /// periodic_wrap, binning (its first pass flags the particles out of the domain box), (with `reorder`, the reorder of the particle arrays
    /// into cell order), wall_extrapolation (at st.t_eval). The reorder comes at a step's start
    /// only: the predictor-corrector's mid-step state keeps the order of the step.
    fn encode_prepare(&self, enc: &mut wgpu::CommandEncoder, reorder: bool) {
        // periodic_wrap leaves a case without a periodic seam as it is: not dispatched there
        // (a dispatch costs about 0.1 ms through lavapipe however little it does)
        if self.prm.periodic != 0 {
            self.dispatch_all(enc, &[Pipe::PeriodicWrap]);
        }
        self.encode_bin(enc);
        if reorder {
            self.encode_reorder(enc);
        }
        self.dispatch_all(enc, &[Pipe::WallExtrapolation { shared: self.shared() }]);
    }

    /// Whether the neighbour passes take their forms with shared neighbour loads (a CPU adapter
    /// with subgroups: the same sums in the same order; gpu::shaders::SUBGROUP_SHADERS).
    fn shared(&self) -> bool {
        self.ctx.shared_neighbour_loads()
    }

    /// The forces pipeline of an evaluation: with the continuity equation (the
    /// predictor-corrector step) and with the diffusion of k and eps (a k-model's first
    /// evaluation of the step).
    fn forces_pipeline(&self, density: bool, diffusion: bool) -> Pipe {
        Pipe::Forces { density, diffusion: diffusion && self.cp.kind.has_k(), shared: self.shared() }
    }

    /// One time step: the passes of [`step::passes`]; with `reorder`, the particle arrays are
    /// first reordered into cell order (the first step of every submission: sums take
    /// neighbours by input index, so results do not depend on when it happens). The step's
    /// times are set in dt_final (its variants) and the moving walls moved by the integrators,
    /// in the dispatches that were there anyway (through lavapipe a dispatch costs about 0.1 ms
    /// however little it does); time_half and gate_motion are not dispatched. Consecutive
    /// dispatches share a compute pass.
    pub fn encode_step(&self, enc: &mut wgpu::CommandEncoder, reorder: bool) {
        for seg in &self.step_plan {
            match seg {
                Segment::Prepare { start } => self.encode_prepare(enc, reorder && *start),
                Segment::Dispatch(pipes) => self.dispatch_all(enc, pipes),
            }
        }
    }

    /// [`step::passes`] as the encoder walks it: Prepare and Midpoint as preparations, the
    /// pipelines of the passes between them in one compute pass each.
    fn build_step_plan(&self) -> Vec<Segment> {
        let mut plan = vec![];
        let mut run: Vec<Pipe> = vec![];
        for p in step::passes(self.integrator, self.cp.kind, self.cp.damped()) {
            match p {
                StepPass::Prepare | StepPass::Midpoint => {
                    if !run.is_empty() {
                        plan.push(Segment::Dispatch(std::mem::take(&mut run)));
                    }
                    plan.push(Segment::Prepare { start: p == StepPass::Prepare });
                }
                p => run.extend(self.pipelines_of(p)),
            }
        }
        if !run.is_empty() {
            plan.push(Segment::Dispatch(run));
        }
        plan
    }

    /// The pipelines of a pass of the step other than Prepare and Midpoint, in order.
    fn pipelines_of(&self, p: StepPass) -> Vec<Pipe> {
        let euler = self.integrator == Integrator::SymplecticEuler;
        let shared = self.shared();
        match p {
            StepPass::Prepare | StepPass::Midpoint => unreachable!("encode_prepare"),
            StepPass::VelocityGradient => vec![Pipe::VelocityGradient { shared }],
            StepPass::WallDistance => vec![Pipe::WallDistance],
            StepPass::Closure => {
                crate::closure::registry(self.cp.kind).pass.map(|_| Pipe::Closure(self.cp.kind)).into_iter().collect()
            }
            StepPass::WallTurbulence => vec![Pipe::WallTurbulence],
            StepPass::Forces { density, diffusion } => vec![self.forces_pipeline(density, diffusion)],
            StepPass::Dt => vec![if euler { Pipe::DtFinalAdvance } else { Pipe::DtFinalHalf }],
            StepPass::TurbulenceUpdate => vec![Pipe::TurbulenceUpdate],
            StepPass::EulerVelocity => vec![Pipe::EulerVelocity],
            StepPass::DensityRate => vec![Pipe::DensityRate { shared }],
            StepPass::EulerPosition => vec![Pipe::EulerPosition],
            StepPass::Predictor => vec![Pipe::Predictor],
            StepPass::Corrector => vec![Pipe::Corrector, Pipe::TimeAdvance],
        }
    }

    /// Run one pipeline on the current buffers.
    pub fn run_pipe(&mut self, pipe: Pipe) {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        self.dispatch_all(&mut enc, &[pipe]);
        self.ctx.queue.submit([enc.finish()]);
    }

    /// Run one pass by its pipeline's name (tests), or one of the step's groups: "bin" (the
    /// whole binning), "bin_scan", "prepare", "reorder", "step".
    pub fn run_pass(&mut self, name: &str) {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        match name {
            "bin" => self.encode_bin(&mut enc),
            "bin_scan" => {
                let mut cp = enc.begin_compute_pass(&Default::default());
                for p in &self.scan_passes {
                    self.dispatch(&mut cp, p);
                }
            }
            "prepare" => self.encode_prepare(&mut enc, false),
            "reorder" => self.encode_reorder(&mut enc),
            "step" => self.encode_step(&mut enc, true),
            _ => {
                let pipe = Pipe::named(name).unwrap_or_else(|| panic!("no pipeline {name}"));
                self.dispatch_all(&mut enc, &[pipe]);
            }
        }
        self.ctx.queue.submit([enc.finish()]);
    }

    /// Submit `steps` steps in one submission, then a NaN check; returns the status block.
    pub fn advance_batch(&mut self, steps: u32) -> GpuState {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        for k in 0..steps {
            self.encode_step(&mut enc, k == 0);
        }
        self.dispatch_all(&mut enc, &[Pipe::NanCheck]);
        self.ctx.queue.submit([enc.finish()]);
        self.state()
    }

    /// Advance to the output time `t_out` in batches of steps; the host reads only the status
    /// block between batches. Err((field, particle)) when a field turns non-finite.
    pub fn run_to(
        &mut self,
        t_out: f64,
        progress: &mut dyn FnMut(&GpuState),
    ) -> Result<GpuState, (&'static str, usize)> {
        self.run_until(t_out, progress, &mut |_| false).map(|r| r.0)
    }

    /// [`Self::run_to`], asking `stop` after each batch (with the steps taken) whether to stop
    /// there: Ok((state, true)) when `t_out` was reached, Ok((state, false)) when stopped.
    pub fn run_until(
        &mut self,
        t_out: f64,
        progress: &mut dyn FnMut(&GpuState),
        stop: &mut dyn FnMut(u64) -> bool,
    ) -> Result<(GpuState, bool), (&'static str, usize)> {
        self.set_t_out(t_out);
        let mut st = self.state();
        if st.nan != u32::MAX {
            // from a batch submitted by start_towards
            return Err(self.non_finite(st.nan));
        }
        let eps = 1e-9 * t_out.max(1.0);
        let mut batch = 8u32;
        while st.t() < t_out - eps {
            let before = st.step;
            st = self.advance_batch(batch);
            if st.nan != u32::MAX {
                return Err(self.non_finite(st.nan));
            }
            progress(&st);
            if stop(st.step as u64) && st.t() < t_out - eps {
                return Ok((st, false));
            }
            let done = st.step - before;
            if done == batch && st.dt > 0.0 {
                // aim the next batch at the output time, so few idle steps follow it
                let left = ((t_out - st.t()) / st.dt as f64).ceil() as u32 + 1;
                batch = left.clamp(1, 200);
            } else if done == 0 {
                break; // dt collapsed to 0 before t_out: reported by the caller
            }
        }
        Ok((st, true))
    }

    /// Every buffer the step reads or writes, as it is on the device (name, bytes): with the
    /// parameters the solver was built with, the whole state of a run (checkpoints).
    pub fn checkpoint_fields(&self) -> Vec<(String, Vec<u8>)> {
        self.state_bindings()
            .iter()
            .map(|k| (format!("gpu.binding.{k}"), self.read_raw::<u8>(&self.buffers[k])))
            .collect()
    }

    /// The bindings of the buffers a checkpoint holds: every storage buffer (the uniforms are
    /// the case's, built again).
    fn state_bindings(&self) -> Vec<u32> {
        let mut keys: Vec<u32> = self
            .buffers
            .iter()
            .filter(|(_, b)| b.usage().contains(wgpu::BufferUsages::COPY_SRC))
            .map(|(k, _)| *k)
            .collect();
        keys.sort();
        keys
    }

    /// Put back the buffers of [`Self::checkpoint_fields`] (each must be there, of its size).
    pub fn restore_fields(&mut self, ck: &crate::checkpoint::Checkpoint) -> Result<(), String> {
        for k in self.state_bindings() {
            let name = format!("gpu.binding.{k}");
            let b = ck.field(&name).ok_or_else(|| format!("the checkpoint has no field `{name}`"))?;
            let buf = &self.buffers[&k];
            if b.len() as u64 != buf.size() {
                return Err(format!("the checkpoint's `{name}` holds {} bytes, the solver's {}", b.len(), buf.size()));
            }
            self.ctx.queue.write_buffer(buf, 0, b);
        }
        self.ctx.queue.submit([]);
        Ok(())
    }

    /// The field and the particle (by its input index) of a NaN flag of nan_check.
    fn non_finite(&self, flag: u32) -> (&'static str, usize) {
        let slot = (flag & 0x0fff_ffff) as usize;
        (crate::cpu::nan_check::field_name(flag), self.ids().get(slot).copied().unwrap_or(slot))
    }

    /// Aim at the next output time and submit a first batch of steps towards it without
    /// waiting (the host then reads a staged snapshot while they run); run_to goes on from there.
    pub fn start_towards(&mut self, t_out: f64, steps: u32) {
        self.set_t_out(t_out);
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        for k in 0..steps {
            self.encode_step(&mut enc, k == 0);
        }
        self.dispatch_all(&mut enc, &[Pipe::NanCheck]);
        self.ctx.queue.submit([enc.finish()]);
    }

    /// Set the next output time (dt is capped to land on it).
    pub fn set_t_out(&mut self, t_out: f64) {
        self.ctx.queue.write_buffer(&self.buffers[&bind::STATE], 12, bytemuck::bytes_of(&(t_out as f32)));
    }

    pub fn write_state(&mut self, st: &GpuState) {
        self.ctx.queue.write_buffer(&self.buffers[&bind::STATE], 0, bytemuck::bytes_of(st));
    }

    pub fn write_buffer<T: Pod>(&mut self, binding: u32, data: &[T]) {
        self.ctx.queue.write_buffer(&self.buffers[&binding], 0, bytemuck::cast_slice(data));
    }

    /// Copy a buffer back (blocking).
    pub fn read_buffer<T: Pod>(&self, binding: u32) -> Vec<T> {
        self.read_raw(&self.buffers[&binding])
    }

    /// The block totals of the scan's first level (for the tests of the scan passes).
    pub fn scan_sums(&self) -> Vec<u32> {
        self.read_raw(&self.scan_levels[0].1)
    }

    /// Set the scan's first-level block totals (bin_count's output on the subgroup scan), for a
    /// test of the scan on counts of its own.
    pub fn write_scan_sums(&mut self, sums: &[u32]) {
        self.ctx.queue.write_buffer(&self.scan_levels[0].1, 0, bytemuck::cast_slice(sums));
    }

    pub fn read_raw<T: Pod>(&self, buf: &wgpu::Buffer) -> Vec<T> {
        let dev = &self.ctx.device;
        let size = buf.size();
        let staging = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = dev.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(buf, 0, &staging, 0, size);
        self.ctx.queue.submit([enc.finish()]);
        let slice = staging.slice(..);
        slice.map_async(wgpu::MapMode::Read, |r| r.expect("map a readback buffer"));
        dev.poll(wgpu::PollType::wait_indefinitely()).expect("device poll");
        let data = slice.get_mapped_range().expect("mapped range");
        let v = bytemuck::cast_slice(&data).to_vec();
        drop(data);
        staging.unmap();
        v
    }

    pub fn state(&self) -> GpuState {
        self.read_buffer::<GpuState>(bind::STATE)[0]
    }

    /// Upload a particle state (all per-particle buffers).
    pub fn upload(&mut self, ps: &Particles) {
        assert_eq!(ps.len(), self.n);
        let pv: Vec<[f32; 4]> = (0..self.n).map(|i| [ps.pos[i][0], ps.pos[i][1], ps.vel[i][0], ps.vel[i][1]]).collect();
        let rpm: Vec<[f32; 4]> = (0..self.n)
            .map(|i| {
                let phase = ps.phase.get(i).copied().unwrap_or(crate::phase::WATER);
                [ps.rho[i], ps.p[i], ps.mass[i], flags(ps.kind[i], ps.two_sided[i], ps.body[i], phase)]
            })
            .collect();
        // p0.z: the original index, carried through every reorder (exact: n <= 2^24)
        let p0: Vec<[f32; 4]> = (0..self.n).map(|i| [ps.pos0[i][0], ps.pos0[i][1], i as f32, 0.0]).collect();
        let uw: Vec<[f32; 4]> = (0..self.n).map(|i| [ps.vel[i][0], ps.vel[i][1], 0.0, 0.0]).collect();
        self.write_buffer(bind::PV, &pv);
        self.write_buffer(bind::RPM, &rpm);
        self.write_buffer(bind::P0, &p0);
        self.write_buffer(bind::UW, &uw);
        self.template = ps.clone();
    }

    /// The buffers a snapshot needs: particles (p0 for their original indices), and the
    /// closure fields with a closure.
    fn snapshot_bindings(&self) -> Vec<u32> {
        let mut v = vec![bind::PV, bind::RPM, bind::P0];
        if self.cp.kind.turbulent() {
            v.extend([bind::NU_K, bind::PROD, bind::AD]);
        }
        v
    }

    /// Copy the current state into the next set of staging buffers and start mapping them;
    /// returns at once. Work submitted afterwards runs while the host waits in [`Self::finish`]
    /// (snapshots are double-buffered: two sets serve in turn).
    pub fn stage(&mut self) -> Staged {
        self.stage_with(false)
    }

    /// [`Self::stage`], with every buffer of a checkpoint ([`Self::checkpoint_fields`]) copied in
    /// the same submission where `checkpoint`: [`Self::finish_with`] hands them back, and the
    /// solver goes on meanwhile instead of waiting for a read of each.
    pub fn stage_with(&mut self, checkpoint: bool) -> Staged {
        let t = self.state().t();
        let set = self.next_set;
        self.next_set = 1 - set;
        let mut bindings = self.snapshot_bindings();
        if checkpoint {
            for k in self.state_bindings() {
                if !bindings.contains(&k) {
                    bindings.push(k);
                }
            }
        }
        let dev = &self.ctx.device;
        let mut enc = dev.create_command_encoder(&Default::default());
        for &b in &bindings {
            let src = &self.buffers[&b];
            let dst = self.staging[set].entry(b).or_insert_with(|| {
                dev.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("snapshot staging"),
                    size: src.size(),
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            });
            enc.copy_buffer_to_buffer(src, 0, dst, 0, src.size());
        }
        let submission = self.ctx.queue.submit([enc.finish()]);
        let mapped = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
        for b in &bindings {
            let m = mapped.clone();
            self.staging[set][b].slice(..).map_async(wgpu::MapMode::Read, move |r| {
                r.expect("map a snapshot buffer");
                m.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            });
        }
        Staged { t, set, bindings, checkpoint, mapped, submission }
    }

    /// Wait for a staged snapshot (only for its own copies, not for work submitted after it)
    /// and unpack it: particles and closure fields.
    pub fn finish(&self, s: Staged) -> (f64, Particles, Vec<(&'static str, Vec<f32>)>) {
        let (t, ps, fields, _) = self.finish_with(s);
        (t, ps, fields)
    }

    /// [`Self::finish`], with the checkpoint's fields where the snapshot was staged with them
    /// ([`Self::stage_with`]): the same bytes [`Self::checkpoint_fields`] reads at that point.
    #[allow(clippy::type_complexity)]
    pub fn finish_with(
        &self,
        s: Staged,
    ) -> (f64, Particles, Vec<(&'static str, Vec<f32>)>, Option<Vec<(String, Vec<u8>)>>) {
        let dev = &self.ctx.device;
        while s.mapped.load(std::sync::atomic::Ordering::SeqCst) < s.bindings.len() {
            dev.poll(wgpu::PollType::Wait { submission_index: Some(s.submission.clone()), timeout: None })
                .expect("device poll");
        }
        let mut raw: HashMap<u32, Vec<u8>> = HashMap::new();
        for &b in &s.bindings {
            let buf = &self.staging[s.set][&b];
            let v = buf.slice(..).get_mapped_range().expect("mapped range").to_vec();
            buf.unmap();
            raw.insert(b, v);
        }
        let read = |b: u32| -> Vec<[f32; 4]> { bytemuck::pod_collect_to_vec(&raw[&b]) };
        let ids = Self::ids_of(&read(bind::P0), self.n);
        let ps = self.unpack(&read(bind::PV), &read(bind::RPM), &ids);
        let mut fields = if !self.cp.kind.turbulent() {
            vec![]
        } else {
            self.fields_of(&read(bind::NU_K), &read(bind::PROD), &read(bind::AD), &ids)
        };
        // the phase where there is air, as the CPU path's snapshots carry it
        if ps.has_air() {
            fields.push(("phase", ps.phase.iter().map(|&p| p as f32).collect()));
        }
        let checkpoint = s.checkpoint.then(|| {
            self.state_bindings()
                .into_iter()
                .map(|k| (format!("gpu.binding.{k}"), raw.remove(&k).unwrap_or_default()))
                .collect()
        });
        (s.t, ps, fields, checkpoint)
    }

    /// The particles as uploaded, in the input order: what the GPU does not change (kind of a
    /// wall, body, phase, pos0) is read from it.
    pub fn template(&self) -> &Particles {
        &self.template
    }

    /// Read the particle state back, in the input order.
    pub fn download(&self) -> Particles {
        let pv: Vec<[f32; 4]> = self.read_buffer(bind::PV);
        let rpm: Vec<[f32; 4]> = self.read_buffer(bind::RPM);
        self.unpack(&pv, &rpm, &self.ids())
    }

    /// The original index of the particle in each slot (the reorder's permutation).
    pub fn ids(&self) -> Vec<usize> {
        Self::ids_of(&self.read_buffer(bind::P0), self.n)
    }

    fn ids_of(p0: &[[f32; 4]], n: usize) -> Vec<usize> {
        p0[..n].iter().map(|q| q[2] as usize).collect()
    }

    /// Particles in the input order from the slots' pv and rpm (the template holds what the GPU
    /// does not change, in the input order).
    fn unpack(&self, pv: &[[f32; 4]], rpm: &[[f32; 4]], ids: &[usize]) -> Particles {
        let mut ps = self.template.clone();
        for (i, &j) in ids.iter().enumerate() {
            ps.pos[j] = [pv[i][0], pv[i][1]];
            ps.vel[j] = [pv[i][2], pv[i][3]];
            ps.rho[j] = rpm[i][0];
            ps.p[j] = rpm[i][1];
            ps.mass[j] = rpm[i][2];
            ps.kind[j] = kind_of_flags(rpm[i][3]);
        }
        ps
    }

    /// The closure fields for the outputs, as the CPU solver names them (empty for laminar).
    pub fn closure_fields(&self) -> Vec<(&'static str, Vec<f32>)> {
        if !self.cp.kind.turbulent() {
            return vec![];
        }
        let nu_k: Vec<[f32; 4]> = self.read_buffer(bind::NU_K);
        let prod: Vec<[f32; 4]> = self.read_buffer(bind::PROD);
        let ad: Vec<[f32; 4]> = self.read_buffer(bind::AD);
        self.fields_of(&nu_k, &prod, &ad, &self.ids())
    }

    /// The closure fields in the input order.
    fn fields_of(
        &self,
        nu_k: &[[f32; 4]],
        prod: &[[f32; 4]],
        ad: &[[f32; 4]],
        ids: &[usize],
    ) -> Vec<(&'static str, Vec<f32>)> {
        let col = |v: &[[f32; 4]], c: usize| {
            let mut out = vec![0.0f32; self.n];
            ids.iter().enumerate().for_each(|(i, &j)| out[j] = v[i][c]);
            out
        };
        let mut v = vec![("nu_t", col(nu_k, 0))];
        if self.cp.kind.tensor() {
            v.push(("nu_t_anti", col(nu_k, 1)));
        }
        if self.cp.kind.has_k() {
            v.push(("k", col(nu_k, 2)));
            v.push(("eps", col(nu_k, 3)));
        } else if self.cp.kind.k_term() {
            v.push(("k", col(nu_k, 2)));
        }
        v.push(("production", col(prod, 0)));
        v.push(("stress_ratio", col(ad, 3)));
        v
    }

    /// GPU memory of the run, per particle.
    pub fn bytes_per_particle(&self) -> f64 {
        self.bytes as f64 / self.n.max(1) as f64
    }
}
