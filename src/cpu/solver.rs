//! The CPU reference solver: runs the passes of one step in the order the GPU schedule will.

use super::bin::{bin_cells, bin_reorder, bin_reorder_particles, bin_reordered};
use super::closure::{closure, ClosureParams, Inputs};
use super::density_rate::density_rate_phases;
use super::dt_final::dt_step;
use super::flag_out::flag_out;
use super::forces::{forces, Also, Continuity, Diffusion, Fields, Turbulence, TwoPhase};
use super::gate_motion::gate_motion;
use super::integrate::{integrate_corrector, integrate_euler_position, integrate_euler_velocity, integrate_predictor};
use super::periodic_wrap::periodic_wrap;
use super::phase::{phase_eos, phase_walls, PhaseWalls};
use super::turbulence_update::{turbulence_update, Sources};
use super::velocity_gradient::velocity_gradient_phases;
use super::wall_distance::wall_distance;
use super::wall_extrapolation::{wall_extrapolation, WallValues};
use super::wall_turbulence::wall_turbulence;
use super::work;
use super::Grid;
use crate::case::Case;
use crate::geometry::{self, Particles, FLUID, WALL};
use crate::layout::GpuMotion;
use crate::layout::SimParams;
use crate::phase::Phases;
use crate::step::{self, Pass};

/// Steps between reorders of the CPU path's particle arrays (the GPU path reorders at the first
/// step of every submission, every 8 to 200 steps).
pub const REORDER_EVERY: u64 = 32;

/// Runs `$e` as pass `$name`, timing it when the solver's pass clock is on (the profiled steps
/// of `remous bench`); the names are the GPU passes' (bin: bin_count to bin_scatter;
/// closure: closure_<model>).
macro_rules! pass {
    ($clock:expr, $name:expr, $e:expr) => {{
        let t0 = $clock.as_ref().map(|_| std::time::Instant::now());
        let r = $e;
        if let (Some(c), Some(t0)) = ($clock.as_mut(), t0) {
            c.push(($name, t0.elapsed().as_secs_f64() * 1e3));
        }
        r
    }};
}

pub struct CpuSolver {
    pub prm: SimParams,
    pub ps: Particles,
    pub grid: Grid,
    /// Viscous-term velocity (no-slip extrapolation on walls).
    pub uw: Vec<[f32; 2]>,
    /// Right-side (p, rho, uw) of two-sided (gate) wall particles.
    pub right: Vec<[f32; 4]>,
    /// Hydrostatic density of fluid particles (fourtakas diffusion).
    pub rho_h: Vec<f32>,
    pub acc: Vec<[f32; 2]>,
    pub drho: Vec<f32>,
    pub t: f64,
    pub step: u64,
    pub escaped: usize,
    pub dt_min: f64,
    pub dt_max: f64,
    /// The passes of a step (step::passes of the integrator and closure, which do not change).
    passes: Vec<Pass>,
    pub motions: Vec<GpuMotion>,
    vel_n: Vec<[f32; 2]>,
    rho_n: Vec<f32>,
    /// The closure and its per-particle state: velocity gradient, (nu_iso, nu_anti, k, eps),
    /// production, (D_k, D_eps), and the Reynolds-stress to pressure force ratio.
    pub cp: ClosureParams,
    pub grad: Vec<[f32; 4]>,
    /// With the eddy viscosity damped towards walls: (y, u*) of each particle (wall_distance).
    pub wall_y: Vec<[f32; 2]>,
    pub nu_k: Vec<[f32; 4]>,
    pub production: Vec<f32>,
    pub dturb: Vec<[f32; 2]>,
    /// Fluid particles that take the wall function's k and eps (then in `dturb`) at the step's end.
    pub first_layer: Vec<bool>,
    pub ratio: Vec<f32>,
    /// The input index of the particle in each slot: the arrays are reordered into cell order
    /// every REORDER_EVERY steps (bin_reorder); outputs go back to the input order.
    pub id: Vec<u32>,
    /// The inverse: the slot of each input index.
    pub slot: Vec<u32>,
    /// Pass timings (name, ms) of the steps taken while it is Some.
    pub clock: Option<Vec<(&'static str, f64)>>,
    /// The arithmetic (flop, cpu::work) of each neighbour pass taken while `clock` is Some.
    pub flops: Vec<(&'static str, f64)>,
    /// Two phases (src/phase.rs); None for one. With them g - a_w of each wall particle.
    pub phases: Option<Phases>,
    pub wall_g: Vec<[f32; 2]>,
}

impl CpuSolver {
    pub fn new(case: &Case) -> CpuSolver {
        let ps = geometry::build(case);
        let prm = SimParams::new(case, ps.len(), case.water_top());
        CpuSolver::from_particles(case, ps, prm)
    }

    pub fn from_particles(case: &Case, ps: Particles, prm: SimParams) -> CpuSolver {
        let n = ps.len();
        let mut s = CpuSolver {
            prm,
            uw: ps.vel.clone(),
            right: vec![[0.0; 4]; n],
            rho_h: vec![0.0; n],
            ps,
            grid: Grid::default(),
            acc: vec![[0.0; 2]; n],
            drho: vec![0.0; n],
            t: 0.0,
            step: 0,
            escaped: 0,
            dt_min: 0.0,
            dt_max: 0.0,
            passes: step::passes(
                case.numerics.integrator,
                case.closure.kind,
                case.closure.wall.damps(case.closure.kind),
            ),
            motions: geometry::moving_walls(case).iter().map(GpuMotion::from_case).collect(),
            vel_n: vec![],
            rho_n: vec![],
            cp: ClosureParams::new(case),
            grad: vec![[0.0; 4]; n],
            wall_y: vec![],
            nu_k: vec![[0.0; 4]; n],
            production: vec![0.0; n],
            dturb: vec![[0.0; 2]; n],
            first_layer: vec![false; n],
            ratio: vec![0.0; n],
            id: (0..n as u32).collect(),
            slot: (0..n as u32).collect(),
            clock: None,
            flops: vec![],
            phases: Phases::of(case),
            wall_g: vec![],
        };
        let (k0, eps0) = if s.cp.kind.has_k() { (s.cp.k0, s.cp.eps0) } else { (0.0, 0.0) };
        s.nu_k.iter_mut().for_each(|t| *t = [0.0, 0.0, k0, eps0]);
        s.move_walls(0.0);
        s.prepare_step(0.0);
        s
    }

    fn move_walls(&mut self, t: f64) {
        let ps = &mut self.ps;
        pass!(self.clock, "gate_motion", gate_motion(&self.prm, &self.motions, t as f32, ps));
    }

    /// periodic_wrap, flag_out, bin, wall_extrapolation at time t.
    pub fn prepare(&mut self, t: f64) {
        self.prepare_with(t, false)
    }

    /// The preparation of a step's start (the GPU's first of a step): as [`Self::prepare`], and
    /// every `REORDER_EVERY` steps the reorder of the particle arrays into cell order after the
    /// binning (sums take neighbours by input index: results do not depend on when it happens).
    pub fn prepare_step(&mut self, t: f64) {
        self.prepare_with(t, self.step.is_multiple_of(REORDER_EVERY))
    }

    /// The reorder of every per-particle array that lives from step to step (and of the output
    /// fields of the step just taken) into the cell order of the last binning, and the identity
    /// cell list after it: bin_reorder and bin_cells.
    pub fn reorder(&mut self) {
        let sorted = std::mem::take(&mut self.grid.sorted);
        bin_reorder_particles(&sorted, &mut self.ps);
        let (mut f1, mut u1, mut f4) = (vec![], vec![], vec![]);
        for v in [&mut self.production, &mut self.ratio] {
            bin_reorder(&sorted, v, &mut f1);
        }
        bin_reorder(&sorted, &mut self.id, &mut u1);
        bin_reorder(&sorted, &mut self.nu_k, &mut f4);
        self.id.iter().enumerate().for_each(|(i, &j)| self.slot[j as usize] = i as u32);
        self.grid.sorted = sorted;
        bin_cells(&self.prm, &self.ps.pos, &self.ps.kind, &mut self.grid);
    }

    fn prepare_with(&mut self, t: f64, reorder: bool) {
        {
            let prm = &self.prm;
            let ps = &mut self.ps;
            pass!(self.clock, "periodic_wrap", periodic_wrap(prm, &mut ps.pos));
            self.escaped += pass!(self.clock, "flag_out", flag_out(prm, &ps.pos, &mut ps.kind));
            pass!(self.clock, "bin", bin_reordered(prm, &ps.pos, &ps.kind, &self.slot, &mut self.grid));
        }

        if reorder {
            pass!(self.clock, "bin_reorder", self.reorder());
        }
        let prm = &self.prm;
        let ps = &mut self.ps;
        pass!(
            self.clock,
            "wall_extrapolation",
            wall_extrapolation(
                prm,
                &self.grid,
                &self.motions,
                t as f32,
                ps,
                WallValues { uw: &mut self.uw, right: &mut self.right, rho_h: &mut self.rho_h },
            )
        );
        self.count("wall_extrapolation", |s| work::wall_extrapolation_flops(&s.prm, s.visits(WALL)));
        if let Some(ph) = &self.phases {
            let ps = &mut self.ps;
            self.wall_g.resize(ps.len(), [0.0; 2]);
            let out = PhaseWalls { rho_h: &mut self.rho_h, wall_g: &mut self.wall_g };
            pass!(self.clock, "phase_walls", phase_walls(ph, &self.prm, (&self.motions, t as f32), ps, out));
        }
    }

    /// Two phases: each fluid particle's pressure on its own phase's equation of state.
    fn phase_eos(&mut self) {
        if let Some(ph) = &self.phases {
            let ps = &mut self.ps;
            pass!(self.clock, "phase_eos", phase_eos(ph, ps));
        }
    }

    /// With the pass clock on: the arithmetic of the neighbour pass `name` just run, from the
    /// visits of the particles it gathers for (cpu::work); the count's own walk is not timed.
    fn count(&mut self, name: &'static str, flops: impl FnOnce(&Self) -> f64) {
        if self.clock.is_some() {
            let f = flops(self);
            self.flops.push((name, f));
        }
    }

    fn visits(&self, of: u32) -> work::Visits {
        work::visits(&self.prm, &self.grid, &self.ps.pos, &self.ps.kind, of)
    }

    /// velocity_gradient at the current state (for the closures whose eddy viscosity needs it and
    /// that do not sum it in the forces loop); with a wall law, walls enter with the fluid's
    /// extrapolated velocity.
    fn velocity_gradient_pass(&mut self) {
        let ps = &self.ps;
        let wall = self.cp.wall_law().map(|_| ps.vel.as_slice());
        pass!(
            self.clock,
            "velocity_gradient",
            velocity_gradient_phases(&self.prm, &self.grid, ps, &self.uw, wall, self.phases.is_some(), &mut self.grad)
        );
        self.count("velocity_gradient", |s| work::velocity_gradient_flops(&s.prm, s.visits(FLUID)));
    }

    /// k and eps over the step just taken (rates of its start; the positivity-preserving update).
    pub fn closure_update(&mut self, dt: f32) {
        if self.cp.kind.has_k() {
            pass!(
                self.clock,
                "turbulence_update",
                turbulence_update(
                    &self.cp,
                    dt,
                    &self.ps.kind,
                    Sources {
                        production: &self.production,
                        grad: &self.grad,
                        d: &self.dturb,
                        first_layer: &self.first_layer
                    },
                    &mut self.nu_k
                )
            );
        }
    }

    /// Accelerations, and in the same loop over neighbours d rho/dt (`with_density`) and the
    /// diffusion of k and eps (`with_diffusion`, k-models; with it the wall function, and the
    /// gradient and production of one-equation and k-epsilon); the GPU's forces pipelines.
    pub fn rates(&mut self, with_density: bool, with_diffusion: bool) {
        let ps = &self.ps;
        let turb = (self.cp.kind.turbulent()).then_some(Turbulence {
            nu_k: &self.nu_k,
            k_term: self.cp.kind.k_term(),
            nonlinear: self.cp.kind.tensor(),
            wall_law: self.cp.wall_law(),
            vel: &ps.vel,
        });
        let also = Also {
            continuity: with_density.then_some(Continuity { vel: &ps.vel, rho_h: &self.rho_h, drho: &mut self.drho }),
            diffusion: (with_diffusion && self.cp.kind.has_k()).then_some(Diffusion {
                cp: &self.cp,
                d: &mut self.dturb,
                first_layer: &mut self.first_layer,
                production: &mut self.production,
            }),
        };
        pass!(
            self.clock,
            "forces",
            forces(
                &Fields::of(&self.prm, &self.grid, ps, &self.uw, &self.right)
                    .with_phases(self.phases.map(|ph| { TwoPhase { phase: &ps.phase, ph, wall_g: &self.wall_g } })),
                turb,
                also,
                &mut self.acc,
                &mut self.ratio,
            )
        );
        // the arithmetic's shape, only in the profiled steps
        self.count("forces", |s| {
            let kind = s.cp.kind;
            let diffusion = with_diffusion && kind.has_k();
            let shape = work::ForcesShape {
                continuity: with_density,
                turbulence: kind.turbulent(),
                k_term: kind.k_term(),
                nonlinear: kind.tensor(),
                diffusion,
                gradient: diffusion && kind.production_in_forces(),
                surface_zero: diffusion && s.cp.surface_zero(),
            };
            work::forces_flops(&s.prm, shape, s.visits(FLUID))
        });
    }

    /// One time step, dt capped at `dt_cap` (to land on output times): the passes of
    /// [`step::passes`], listed once at the solver's start. Assumes `prepare` was called for the current state (the constructor
    /// and every step leave it so).
    pub fn advance(&mut self, dt_cap: f64) -> f64 {
        let t = self.t;
        let mut dt = 0f32;
        for k in 0..self.passes.len() {
            match self.passes[k] {
                // done at the end of the step before
                Pass::Prepare => {}
                Pass::VelocityGradient => self.velocity_gradient_pass(),
                Pass::WallDistance => {
                    let ps = &self.ps;
                    self.wall_y.resize(ps.len(), [0.0; 2]);
                    pass!(
                        self.clock,
                        "wall_distance",
                        wall_distance(&self.prm, &self.grid, ps, &self.cp, &mut self.wall_y)
                    );
                }
                Pass::Closure => {
                    let ps = &self.ps;
                    let wall_y = self.cp.damped().then_some((self.wall_y.as_slice(), self.prm.nu0));
                    let inp = Inputs { grad: &self.grad, kind: &ps.kind, wall_y };
                    pass!(self.clock, "closure", closure(&self.cp, inp, &mut self.nu_k, &mut self.production));
                }
                Pass::WallTurbulence => {
                    let ps = &self.ps;
                    pass!(
                        self.clock,
                        "wall_turbulence",
                        wall_turbulence(&self.prm, &self.grid, &ps.pos, &ps.kind, &mut self.nu_k)
                    );
                }
                Pass::Forces { density, diffusion } => self.rates(density, diffusion),
                Pass::Dt => {
                    let ps = &self.ps;
                    let step = pass!(
                        self.clock,
                        "dt_reduce",
                        dt_step(&self.prm, &ps.vel, &self.acc, &ps.kind, &self.nu_k, self.cp.sigma_min())
                    );
                    dt = (step as f64).min(dt_cap) as f32;
                }
                Pass::TurbulenceUpdate => self.closure_update(dt),
                Pass::EulerVelocity => {
                    let ps = &mut self.ps;
                    pass!(
                        self.clock,
                        "integrate_euler_velocity",
                        integrate_euler_velocity(dt, &ps.kind, &self.acc, &mut ps.vel)
                    );
                }
                Pass::DensityRate => {
                    let ps = &self.ps;
                    pass!(
                        self.clock,
                        "density_rate",
                        density_rate_phases(
                            &self.prm,
                            &self.grid,
                            ps,
                            self.phases.as_ref(),
                            &self.rho_h,
                            &mut self.drho
                        )
                    );
                    self.count("density_rate", |s| work::density_rate_flops(&s.prm, s.visits(FLUID)));
                }
                Pass::EulerPosition => {
                    let ps = &mut self.ps;
                    pass!(
                        self.clock,
                        "integrate_euler_position",
                        integrate_euler_position(&self.prm, dt, &self.drho, ps)
                    );
                    self.phase_eos();
                }
                Pass::Predictor => {
                    self.vel_n.clone_from(&self.ps.vel);
                    self.rho_n.clone_from(&self.ps.rho);
                    let ps = &mut self.ps;
                    pass!(
                        self.clock,
                        "integrate_predictor",
                        integrate_predictor(&self.prm, dt, &self.acc, &self.drho, ps)
                    );
                    self.phase_eos();
                }
                Pass::Midpoint => {
                    let th = t + 0.5 * dt as f64;
                    self.move_walls(th);
                    self.prepare(th);
                }
                Pass::Corrector => {
                    let ps = &mut self.ps;
                    pass!(
                        self.clock,
                        "integrate_corrector",
                        integrate_corrector(&self.prm, dt, &self.acc, &self.drho, (&self.vel_n, &self.rho_n), ps)
                    );
                    self.phase_eos();
                }
            }
        }
        self.finish(t + dt as f64)
    }

    fn finish(&mut self, t: f64) -> f64 {
        let dt = t - self.t;
        self.dt_min = if self.step == 0 { dt } else { self.dt_min.min(dt) };
        self.dt_max = self.dt_max.max(dt);
        self.t = t;
        self.step += 1;
        self.move_walls(t);
        self.prepare_step(t);
        dt
    }

    /// The particles and closure fields in the input order (outputs): the gather of bin_reorder
    /// through `slot`, the inverse of the reorder's permutation.
    pub fn snapshot(&self) -> (Particles, Vec<(&'static str, Vec<f32>)>) {
        let mut ps = self.ps.clone();
        bin_reorder_particles(&self.slot, &mut ps);
        let mut f1 = vec![];
        let mut fields = self.closure_fields();
        for (_, v) in &mut fields {
            bin_reorder(&self.slot, v, &mut f1);
        }
        if ps.has_air() {
            fields.push(("phase", ps.phase.iter().map(|&p| p as f32).collect()));
        }
        (ps, fields)
    }

    /// What lives from step to step, in the input order (checkpoints): the particles, the
    /// closure's (nu_iso, nu_anti, k, eps), production and stress ratio. Everything else is
    /// recomputed from them at a step's start (wall values, cell list) or within the step.
    pub fn checkpoint_fields(&self) -> Vec<(String, Vec<u8>)> {
        let (ps, _) = self.snapshot();
        let gather = |v: &[[f32; 4]]| -> Vec<[f32; 4]> { self.slot.iter().map(|&s| v[s as usize]).collect() };
        let gather1 = |v: &[f32]| -> Vec<f32> { self.slot.iter().map(|&s| v[s as usize]).collect() };
        let b = |x: &[u8]| x.to_vec();
        let mut fields: Vec<(String, Vec<u8>)> = vec![
            ("pos".into(), b(bytemuck::cast_slice(&ps.pos))),
            ("vel".into(), b(bytemuck::cast_slice(&ps.vel))),
            ("rho".into(), b(bytemuck::cast_slice(&ps.rho))),
            ("p".into(), b(bytemuck::cast_slice(&ps.p))),
            ("mass".into(), b(bytemuck::cast_slice(&ps.mass))),
            ("kind".into(), b(bytemuck::cast_slice(&ps.kind))),
            ("body".into(), b(bytemuck::cast_slice(&ps.body))),
            ("pos0".into(), b(bytemuck::cast_slice(&ps.pos0))),
            ("two_sided".into(), b(bytemuck::cast_slice(&ps.two_sided))),
            ("nu_k".into(), b(bytemuck::cast_slice(&gather(&self.nu_k)))),
            ("production".into(), b(bytemuck::cast_slice(&gather1(&self.production)))),
            ("stress_ratio".into(), b(bytemuck::cast_slice(&gather1(&self.ratio)))),
        ];
        // the phase only where there is air (a single-phase checkpoint stays as it was)
        if ps.has_air() {
            fields.push(("phase".into(), b(bytemuck::cast_slice(&ps.phase))));
        }
        fields
    }

    /// The solver of a case at a checkpoint's state ([`Self::checkpoint_fields`] and the
    /// header's time, step and counters), prepared for its next step.
    pub fn restore(case: &Case, ck: &crate::checkpoint::Checkpoint) -> Result<CpuSolver, String> {
        let mut s = CpuSolver::new(case);
        let n = s.ps.len();
        if ck.header.particles != n {
            return Err(format!("the checkpoint holds {} particles, the case builds {n}", ck.header.particles));
        }
        let ps = &mut s.ps;
        ps.pos = ck.values("pos", n)?;
        ps.vel = ck.values("vel", n)?;
        ps.rho = ck.values("rho", n)?;
        ps.p = ck.values("p", n)?;
        ps.mass = ck.values("mass", n)?;
        ps.kind = ck.values("kind", n)?;
        ps.body = ck.values("body", n)?;
        ps.pos0 = ck.values("pos0", n)?;
        ps.two_sided = ck.values("two_sided", n)?;
        // a checkpoint written before phases were kept holds water alone
        if ck.field("phase").is_some() {
            ps.phase = ck.values("phase", n)?;
        }
        s.nu_k = ck.values("nu_k", n)?;
        s.production = ck.values("production", n)?;
        s.ratio = ck.values("stress_ratio", n)?;
        s.id = (0..n as u32).collect();
        s.slot = (0..n as u32).collect();
        let h = &ck.header;
        (s.t, s.step, s.dt_min, s.dt_max) = (h.t, h.step, h.dt_min, h.dt_max);
        s.move_walls(h.t);
        s.prepare_step(h.t);
        s.escaped = h.escaped;
        Ok(s)
    }

    /// Per-particle closure fields for the outputs (empty for laminar).
    pub fn closure_fields(&self) -> Vec<(&'static str, Vec<f32>)> {
        if !self.cp.kind.turbulent() {
            return vec![];
        }
        let col = |c: usize| self.nu_k.iter().map(|t| t[c]).collect::<Vec<f32>>();
        let mut v = vec![("nu_t", col(0))];
        if self.cp.kind.tensor() {
            v.push(("nu_t_anti", col(1)));
        }
        if self.cp.kind.has_k() {
            v.push(("k", col(2)));
            v.push(("eps", col(3)));
        } else if self.cp.kind.k_term() {
            v.push(("k", col(2)));
        }
        v.push(("production", self.production.clone()));
        v.push(("stress_ratio", self.ratio.clone()));
        v
    }

    /// Host memory held by the solver's arrays (bytes).
    pub fn bytes(&self) -> usize {
        let ps = &self.ps;
        let per = ps.len() * (8 + 8 + 4 + 4 + 4 + 4 + 4 + 8 + 4) + self.uw.len() * 8 + self.right.len() * 16;
        let more = self.acc.len() * 8 + self.drho.len() * 4 + self.vel_n.len() * 8 + self.rho_n.len() * 4;
        let closure = self.grad.len() * 16
            + self.nu_k.len() * 16
            + self.production.len() * 4
            + self.dturb.len() * 8
            + self.first_layer.len()
            + self.ratio.len() * 4;
        per + more
            + closure
            + 4 * (self.id.len() + self.slot.len())
            + 4 * (self.grid.cell.len() + self.grid.start.len() + self.grid.sorted.len())
    }

    /// Advance to time t exactly (the last step is shortened to land on it).
    pub fn run_to(&mut self, t: f64) {
        let eps = 1e-9 * t.max(1.0);
        while self.t < t - eps {
            self.advance(t - self.t);
        }
    }

    /// First non-finite fluid field: (field name, particle index in the input order).
    pub fn find_nan(&self) -> Option<(&'static str, usize)> {
        self.find_nan_slot().map(|(f, i)| (f, self.id[i] as usize))
    }

    fn find_nan_slot(&self) -> Option<(&'static str, usize)> {
        let ps = &self.ps;
        for i in 0..ps.len() {
            if ps.kind[i] != FLUID {
                continue;
            }
            if !(ps.pos[i][0].is_finite() && ps.pos[i][1].is_finite()) {
                return Some(("position", i));
            }
            if !(ps.vel[i][0].is_finite() && ps.vel[i][1].is_finite()) {
                return Some(("velocity", i));
            }
            if !ps.rho[i].is_finite() {
                return Some(("density", i));
            }
            if !ps.p[i].is_finite() {
                return Some(("pressure", i));
            }
        }
        None
    }
}
