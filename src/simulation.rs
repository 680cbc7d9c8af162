//! The state of a run and one time step: integrate, wrap and delete,
//! neighbour search, density, forces. The time-step scheme is kept apart
//! from the force models in `sph`.

use crate::Real;
use crate::config::{Case, Scheme, Shape, Slip, TimeStep};
use crate::geometry;
use crate::kernels::{Poly6, Spiky, ViscosityKernel, WendlandC2};
use crate::neighbors::{CellList, Grid};
use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use crate::sph::{self, Eos, ForceParams, PhaseProps, SeedModel, Sources, WcsphModel};
use std::fmt;
use std::time::{Duration, Instant};

enum AnyModel {
    Seed(SeedModel),
    Wcsph(WcsphModel),
}

/// Wall-clock time spent per stage, for `bench` and the run summary.
#[derive(Debug, Default, Clone)]
pub struct StageTimes {
    pub neighbours: Duration,
    pub density: Duration,
    pub forces: Duration,
    pub integration: Duration,
}

/// The time-step limits at the current state (seconds).
#[derive(Debug, Clone, Copy)]
pub struct StepLimits {
    /// h_s / (c + |v|max), before the CFL factor.
    pub cfl: Real,
    /// sqrt(h_s / |a|max), before the CFL factor.
    pub force: Real,
    /// 0.125 h_s^2 / nu.
    pub viscous: Real,
    /// sqrt(rho h_s^3 / (2 pi sigma)).
    pub surface_tension: Real,
    pub cfl_factor: Real,
}

impl StepLimits {
    /// The largest stable step and the name of the limit that binds.
    pub fn stable_dt(&self) -> (Real, &'static str) {
        [
            (self.cfl_factor * self.cfl, "CFL (sound and flow speed)"),
            (self.cfl_factor * self.force, "force"),
            (self.viscous, "viscous"),
            (self.surface_tension, "surface tension"),
        ]
        .into_iter()
        .fold((Real::INFINITY, "none"), |best, l| {
            if l.0 < best.0 { l } else { best }
        })
    }
}

/// Why a run was stopped.
#[derive(Debug, Clone)]
pub struct Instability {
    pub step: u64,
    pub time: f64,
    pub phase: String,
    pub position: [Real; 3],
    pub reason: String,
    pub dt: Real,
    pub stable_dt: Real,
    pub binding: &'static str,
}

impl fmt::Display for Instability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "the simulation became unstable at step {} (t = {:.6} s)",
            self.step, self.time
        )?;
        writeln!(
            f,
            "  phase `{}`, particle at ({:.4}, {:.4}, {:.4}): {}",
            self.phase, self.position[0], self.position[1], self.position[2], self.reason
        )?;
        write!(
            f,
            "  dt = {:.3e} s; the {} limit at the last good state allows {:.3e} s",
            self.dt, self.binding, self.stable_dt
        )?;
        if self.dt > self.stable_dt {
            write!(
                f,
                "\n  suggestion: set simulation.dt to {:.2e} or \"auto\"",
                0.5 * self.stable_dt
            )?;
        }
        Ok(())
    }
}

pub struct Simulation {
    pub case: Case,
    pub props: Vec<PhaseProps>,
    pub fluid: Vec<PhaseParticles>,
    pub boundary: BoundaryParticles,
    cells: Vec<CellList>,
    boundary_cells: CellList,
    grid: Grid,
    sph_sources: Vec<Vec<usize>>,
    model: AnyModel,
    force: ForceParams,
    hs: Real,
    pub time: f64,
    pub step: u64,
    /// The step size last taken.
    pub dt: Real,
    pub deleted: Vec<u64>,
    pub timers: StageTimes,
    /// Pairs within the support evaluated so far, counted once per pass and gathering particle.
    pub pair_count: u64,
    max_speed: Real,
    order: Vec<u32>,
    scratch: Vec<Real>,
}

impl Simulation {
    pub fn new(case: Case) -> Self {
        let h = case.kernel.h;
        let hs = 0.5 * h;
        let periodic = [0, 1, 2].map(|a| case.domain.is_periodic(a));
        let grid = Grid::new(case.domain.min, case.domain.max, h, periodic);
        let min_spacing = case
            .phases
            .iter()
            .map(|p| p.spacing)
            .fold(Real::INFINITY, Real::min);
        let wall_spacing = case.boundary.spacing.unwrap_or(min_spacing);
        let seed = case.simulation.scheme == Scheme::Seed;
        let poly6 = Poly6::new(h);
        let wendland = WendlandC2::new(h);
        let density_w = |r2: Real| {
            if seed {
                poly6.w(r2)
            } else {
                wendland.w_r(r2.sqrt())
            }
        };

        let props: Vec<PhaseProps> = case
            .phases
            .iter()
            .map(|p| {
                let mass = p.mass();
                let dx = p.spacing;
                let (full, half) = geometry::lattice_sums(dx, h, density_w);
                let walls =
                    geometry::wall_sum(dx, h, wall_spacing, case.boundary.layers, density_w);
                // A wall particle stands in for the fluid missing beyond the
                // face, so a particle at the nominal distance dx/2 from a flat
                // wall sums the same density as one in the bulk.
                let wall_mass = if walls > 0.0 {
                    mass * (full - half) / walls
                } else {
                    0.0
                };
                // The thesis sums the raw kernel; wcsph corrects the
                // lattice sum's bias so a uniform lattice is at rest.
                let density_norm = if seed { 1.0 } else { 1.0 / (dx.powi(3) * full) };
                PhaseProps {
                    name: p.name.clone(),
                    mass,
                    rest_density: p.rest_density,
                    eos: Eos::from_cfg(p),
                    viscosity: p.viscosity,
                    surface_tension: p.surface_tension,
                    // The curvature CSF needs the normals of the whole surface
                    // band; the thesis flagged only the outer layer (10 at h = 0.05).
                    surface_threshold: p.surface_threshold.unwrap_or(if seed {
                        0.5 / h
                    } else {
                        0.25 / h
                    }),
                    wall_mass,
                    wall_contact_distance: 0.5 * (dx + wall_spacing),
                    wall_contact_stiffness: p.rest_density * p.sound_speed().powi(2) / dx,
                    density_norm,
                }
            })
            .collect();

        let mut fluid: Vec<PhaseParticles> = case
            .phases
            .iter()
            .map(|_| PhaseParticles::default())
            .collect();
        for b in &case.blocks {
            let a = case.phase_index(&b.phase).expect("validated phase name");
            let f = &mut fluid[a];
            let start = f.len();
            for p in geometry::lattice_block(b.min, b.max, case.phases[a].spacing) {
                f.push(p, b.velocity);
            }
            f.fit_derived();
            // Start at rest in hydrostatic balance below the block's top.
            let (eos, rho0, g) = (
                props[a].eos,
                props[a].rest_density,
                -case.simulation.gravity[2],
            );
            for i in start..f.len() {
                f.density[i] = eos.density(rho0 * g * (b.max[2] - f.pos.z[i]).max(0.0));
            }
        }

        let mut boundary = BoundaryParticles::default();
        if case.boundary.shape == Shape::Box {
            for p in geometry::box_walls(
                case.boundary.min,
                case.boundary.max,
                wall_spacing,
                case.boundary.layers,
                case.boundary.open_top,
                periodic,
            ) {
                boundary.pos.push(p);
            }
        }
        boundary.vel = Vec3s::zeros(boundary.len());
        let mut boundary_cells = CellList::default();
        let mut order = Vec::new();
        let mut scratch = Vec::new();
        boundary_cells.build(&grid, &boundary.pos, &mut order);
        boundary.pos.permute(&order, &mut scratch);

        let model = if seed {
            AnyModel::Seed(SeedModel {
                poly6,
                spiky: Spiky::new(h),
                visc: ViscosityKernel::new(h),
            })
        } else {
            AnyModel::Wcsph(WcsphModel {
                wendland,
                hs,
                eta2: 0.01 * hs * hs,
                alpha: case.simulation.artificial_viscosity,
                delta: case.simulation.density_diffusion,
            })
        };
        let n = case.phases.len();
        // Single-fluid cases sum every phase by SPH; the DEM interface
        // coupling will take cross-phase pairs out of this table.
        let sph_sources = (0..n)
            .map(|a| {
                std::iter::once(a)
                    .chain((0..n).filter(|&b| b != a))
                    .collect()
            })
            .collect();
        let c_max = props
            .iter()
            .map(|p| p.eos.sound_speed())
            .fold(0.0, Real::max);
        let g = case.simulation.gravity;
        let gmag = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        let height = case.domain.max[2] - case.domain.min[2];
        let max_speed = case
            .simulation
            .max_speed
            .unwrap_or(10.0 * c_max.max((2.0 * gmag * height).sqrt()));
        let force = ForceParams {
            gravity: g,
            colour: poly6,
            need_colour: true,
            curvature_csf: !seed,
            free_slip: case.boundary.slip == Slip::FreeSlip,
        };

        let mut sim = Self {
            deleted: vec![0; n],
            cells: vec![CellList::default(); n],
            case,
            props,
            fluid,
            boundary,
            boundary_cells,
            grid,
            sph_sources,
            model,
            force,
            hs,
            time: 0.0,
            step: 0,
            dt: 0.0,
            timers: StageTimes::default(),
            pair_count: 0,
            max_speed,
            order,
            scratch,
        };
        sim.delete_outside();
        sim.evaluate(0.0);
        sim
    }

    /// Fluid particles the blocks of a case create.
    pub fn count_block_particles(case: &Case) -> usize {
        case.blocks
            .iter()
            .map(|b| {
                let a = case.phase_index(&b.phase).expect("validated phase name");
                geometry::lattice_count(b.min, b.max, case.phases[a].spacing)
            })
            .sum()
    }

    pub fn n_fluid(&self) -> usize {
        self.fluid.iter().map(|f| f.len()).sum()
    }

    /// Whether the next evaluation computes the colour field (surface flag)
    /// for phases without surface tension; off outside output steps saves time.
    pub fn set_need_colour(&mut self, on: bool) {
        self.force.need_colour = on;
    }

    /// Neighbour search, density (summed, or for wcsph advanced by `dt` with
    /// the continuity equation at the drifted positions and half-step
    /// velocities) and pressure, then accelerations.
    fn evaluate(&mut self, dt: Real) {
        let t0 = Instant::now();
        for (a, f) in self.fluid.iter_mut().enumerate() {
            self.cells[a].build(&self.grid, &f.pos, &mut self.order);
            f.pos.permute(&self.order, &mut self.scratch);
            f.vel.permute(&self.order, &mut self.scratch);
            crate::particles::permute(&mut f.density, &self.order, &mut self.scratch);
            // The continuity pass reads the neighbours' 1/rho before the
            // pressure update refreshes it: it must follow the new order.
            crate::particles::permute(&mut f.inv_density, &self.order, &mut self.scratch);
            f.fit_derived();
        }
        let t1 = Instant::now();
        let clamp = self.case.simulation.clamp_negative_pressure;
        let mut pairs = 0;
        match &self.model {
            AnyModel::Seed(m) => {
                for a in 0..self.fluid.len() {
                    let mut density = std::mem::take(&mut self.fluid[a].density);
                    pairs += sph::density_pass(m, &self.sources(), a, &mut density);
                    self.fluid[a].density = density;
                }
                for (f, props) in self.fluid.iter_mut().zip(&self.props) {
                    f.update_pressure(&props.eos, clamp);
                }
            }
            AnyModel::Wcsph(m) => {
                // Every rate from the same densities, then every update (at
                // dt = 0, the start, the pass only gathers the normals).
                for a in 0..self.fluid.len() {
                    let mut drho = std::mem::take(&mut self.fluid[a].drho);
                    let mut normal = std::mem::take(&mut self.fluid[a].normal);
                    pairs += sph::rate_pass(
                        m,
                        &self.sources(),
                        a,
                        self.case.simulation.gravity,
                        dt,
                        &mut drho,
                        &mut normal,
                    );
                    self.fluid[a].drho = drho;
                    self.fluid[a].normal = normal;
                }
                for f in &mut self.fluid {
                    for (rho, dr) in f.density.iter_mut().zip(&f.drho) {
                        *rho += dt * dr;
                    }
                }
                for (f, props) in self.fluid.iter_mut().zip(&self.props) {
                    f.update_pressure(&props.eos, clamp);
                }
            }
        }
        let t2 = Instant::now();
        for a in 0..self.fluid.len() {
            let mut acc = std::mem::take(&mut self.fluid[a].acc);
            let mut surface = std::mem::take(&mut self.fluid[a].surface);
            let src = self.sources();
            pairs += match &self.model {
                AnyModel::Seed(m) => {
                    sph::force_pass(m, &src, a, &self.force, &mut acc, &mut surface)
                }
                AnyModel::Wcsph(m) => {
                    sph::force_pass(m, &src, a, &self.force, &mut acc, &mut surface)
                }
            };
            self.fluid[a].acc = acc;
            self.fluid[a].surface = surface;
        }
        let t3 = Instant::now();
        self.pair_count += pairs;
        self.timers.neighbours += t1 - t0;
        self.timers.density += t2 - t1;
        self.timers.forces += t3 - t2;
    }

    fn sources(&self) -> Sources<'_> {
        Sources {
            grid: &self.grid,
            h2: self.case.kernel.h * self.case.kernel.h,
            phases: &self.props,
            fluid: &self.fluid,
            cells: &self.cells,
            boundary: &self.boundary,
            boundary_cells: &self.boundary_cells,
            sph: &self.sph_sources,
        }
    }

    pub fn limits(&self) -> StepLimits {
        let (mut vmax2, mut amax2) = (0.0 as Real, 0.0 as Real);
        for f in &self.fluid {
            for i in 0..f.len() {
                let v = f.vel.get(i);
                vmax2 = vmax2.max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                let a = f.acc[i];
                amax2 = amax2.max(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            }
        }
        let hs = self.hs;
        let c_max = self
            .props
            .iter()
            .map(|p| p.eos.sound_speed())
            .fold(0.0, Real::max);
        let nu_max = self
            .props
            .iter()
            .map(|p| p.viscosity / p.rest_density)
            .fold(0.0, Real::max);
        let st = self
            .props
            .iter()
            .filter(|p| p.surface_tension > 0.0)
            .map(|p| {
                (p.rest_density * hs.powi(3) / (2.0 * std::f64::consts::PI * p.surface_tension))
                    .sqrt()
            })
            .fold(Real::INFINITY, Real::min);
        StepLimits {
            cfl: hs / (c_max + vmax2.sqrt()),
            force: if amax2 > 0.0 {
                (hs / amax2.sqrt()).sqrt()
            } else {
                Real::INFINITY
            },
            viscous: if nu_max > 0.0 {
                0.125 * hs * hs / nu_max
            } else {
                Real::INFINITY
            },
            surface_tension: st,
            cfl_factor: self.case.simulation.cfl,
        }
    }

    /// The step the scheme takes next: fixed, or the stable one.
    pub fn next_dt(&self) -> Real {
        self.dt_within(&self.limits())
    }

    fn dt_within(&self, limits: &StepLimits) -> Real {
        match self.case.simulation.dt {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Auto(_) => limits.stable_dt().0,
        }
    }

    /// Advances one step, of the fixed dt or the stable one. On instability
    /// the state is left as found at detection.
    pub fn step(&mut self) -> Result<(), Instability> {
        // One pass over the particles for the limits, reused by the diagnosis.
        let limits = self.limits();
        let dt = self.dt_within(&limits);
        self.dt = dt;
        let t0 = Instant::now();
        let seed = self.case.simulation.scheme == Scheme::Seed;
        for f in &mut self.fluid {
            for i in 0..f.len() {
                let a = f.acc[i];
                let mut p = f.pos.get(i);
                let mut v = f.vel.get(i);
                for k in 0..3 {
                    if seed {
                        // Thesis eqs. 5.1-5.2.
                        p[k] += (v[k] + 0.75 * a[k] * dt) * dt;
                        v[k] += a[k] * dt;
                    } else {
                        // Kick-drift; the closing half kick follows the force evaluation.
                        v[k] += 0.5 * dt * a[k];
                        p[k] += v[k] * dt;
                    }
                }
                f.pos.set(i, p);
                f.vel.set(i, v);
            }
        }
        self.wrap_periodic();
        self.delete_outside();
        self.timers.integration += t0.elapsed();
        self.evaluate(dt);
        let t1 = Instant::now();
        if !seed {
            for f in &mut self.fluid {
                for i in 0..f.len() {
                    let a = f.acc[i];
                    let mut v = f.vel.get(i);
                    for k in 0..3 {
                        v[k] += 0.5 * dt * a[k];
                    }
                    f.vel.set(i, v);
                }
            }
        }
        self.timers.integration += t1.elapsed();
        self.time += dt;
        self.step += 1;
        self.check(dt, &limits)
    }

    fn check(&self, dt: Real, limits: &StepLimits) -> Result<(), Instability> {
        let max2 = self.max_speed * self.max_speed;
        for (a, f) in self.fluid.iter().enumerate() {
            for i in 0..f.len() {
                let p = f.pos.get(i);
                let v = f.vel.get(i);
                let acc = f.acc[i];
                let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                let finite = p.iter().chain(&v).chain(&acc).all(|x| x.is_finite())
                    && f.density[i].is_finite();
                let reason = if !finite {
                    Some("non-finite position, velocity, acceleration or density".to_string())
                } else if v2 > max2 {
                    Some(format!(
                        "speed {:.3e} m/s exceeds simulation.max_speed = {:.3e} m/s",
                        v2.sqrt(),
                        self.max_speed
                    ))
                } else {
                    None
                };
                if let Some(reason) = reason {
                    let (stable_dt, binding) = limits.stable_dt();
                    return Err(Instability {
                        step: self.step,
                        time: self.time,
                        phase: self.props[a].name.clone(),
                        position: p,
                        reason,
                        dt,
                        stable_dt,
                        binding,
                    });
                }
            }
        }
        Ok(())
    }

    fn wrap_periodic(&mut self) {
        let d = &self.case.domain;
        for a in 0..3 {
            if !d.is_periodic(a) {
                continue;
            }
            let (lo, len) = (d.min[a], d.max[a] - d.min[a]);
            for f in &mut self.fluid {
                let coord = match a {
                    0 => &mut f.pos.x,
                    1 => &mut f.pos.y,
                    _ => &mut f.pos.z,
                };
                for c in coord.iter_mut() {
                    if *c < lo || *c >= lo + len {
                        *c = lo + (*c - lo).rem_euclid(len);
                    }
                }
            }
        }
    }

    /// Deletes particles that left the domain box (thesis 5.4), counted per phase.
    fn delete_outside(&mut self) {
        let d = &self.case.domain;
        let periodic = [0, 1, 2].map(|a| d.is_periodic(a));
        for (a, f) in self.fluid.iter_mut().enumerate() {
            // NaN positions are kept so that the stability check reports them.
            let inside = |i: usize| {
                let p = f.pos.get(i);
                (0..3).all(|k| periodic[k] || !(p[k] < d.min[k] || p[k] > d.max[k]))
            };
            // Most steps delete nothing: look before allocating the mask.
            if (0..f.len()).all(inside) {
                continue;
            }
            let keep: Vec<bool> = (0..f.len()).map(inside).collect();
            let gone = keep.iter().filter(|k| !**k).count();
            f.retain(&keep);
            self.deleted[a] += gone as u64;
        }
    }

    /// Kinetic energy of each phase (J), summed in storage order.
    pub fn kinetic_energy(&self) -> Vec<f64> {
        self.fluid
            .iter()
            .zip(&self.props)
            .map(|(f, p)| {
                let mut s = 0.0;
                for i in 0..f.len() {
                    let v = f.vel.get(i);
                    s += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                }
                0.5 * p.mass * s
            })
            .collect()
    }

    pub fn max_speed(&self) -> Real {
        let mut m: Real = 0.0;
        for f in &self.fluid {
            for i in 0..f.len() {
                let v = f.vel.get(i);
                m = m.max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
        m.sqrt()
    }

    /// Mean number of neighbours within the support per fluid particle (all sets, self included).
    pub fn mean_neighbours(&self) -> f64 {
        let n = self.n_fluid();
        if n == 0 {
            return 0.0;
        }
        let src = self.sources();
        let mut total = 0u64;
        for (a, f) in self.fluid.iter().enumerate() {
            for i in 0..f.len() {
                let cell = self.cells[a].coords(&self.grid, i);
                let q = f.pos.get(i);
                let mut count = |pos: &Vec3s, cells: &CellList| {
                    self.grid
                        .for_each_range(cell, &cells.cell_start, |s, e, sh| {
                            for j in s..e {
                                let d = [
                                    q[0] - sh[0] - pos.x[j],
                                    q[1] - sh[1] - pos.y[j],
                                    q[2] - sh[2] - pos.z[j],
                                ];
                                if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < src.h2 {
                                    total += 1;
                                }
                            }
                        })
                };
                for &b in &self.sph_sources[a] {
                    count(&self.fluid[b].pos, &self.cells[b]);
                }
                count(&self.boundary.pos, &self.boundary_cells);
            }
        }
        total as f64 / n as f64
    }
}
