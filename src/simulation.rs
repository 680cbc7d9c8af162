//! The state of a run and one time step: integrate, wrap and delete,
//! neighbour search, density, forces. The time-step scheme is kept apart
//! from the force models in `sph`.

use crate::Real;
use crate::case::{Case, Coupling, PairModel, PhaseKind, Scheme, Slip, TimeStep};
use crate::dem::{self, Contact, Contacts};
use crate::diagnostics;
use crate::geometry;
use crate::kernels::{Poly6, Spiky, ViscosityKernel, WendlandC2};
use crate::neighbors::{CellList, Grid, HitStore};
use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use crate::sources::Emitter;
use crate::sph::{self, Eos, ForceParams, PhaseProps, Sources, ThesisModel, WcsphModel};
use crate::vessel::Vessel;
use rayon::prelude::*;
use std::fmt;
use std::time::{Duration, Instant};

mod state;
pub use state::State;

/// Lowest continuity density, as a fraction of the rest density.
const DENSITY_FLOOR: Real = 0.5;

/// Largest liquid pressure gradient a gas particle feels, in rho_l |g|.
const BUOYANCY_CAP: Real = 2.0;

/// A step that deletes more than this fraction of a phase, and more than
/// `LOSS_MIN` particles, stops the run as unstable: a flow leaves the domain
/// gradually, an explosion throws particles out between two checks.
const LOSS_FRACTION: f64 = 0.1;
const LOSS_MIN: u64 = 100;

enum AnyModel {
    Thesis(ThesisModel),
    Wcsph(WcsphModel),
}

/// Wall-clock time spent per stage, for `bench` and the run summary.
#[derive(Debug, Default, Clone)]
pub struct StageTimes {
    pub neighbours: Duration,
    pub density: Duration,
    pub forces: Duration,
    /// Contact list and sub-steps of the DEM interface.
    pub dem: Duration,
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
    /// (h - 2 r) / (2 |v|max): no DEM pair can close in from beyond h within
    /// one step, so the contact list built at its start is complete.
    pub dem_reach: Real,
    /// Hertz duration of a liquid-gas contact at the largest relative speed
    /// (the lance speed included); sub-stepped, it does not limit dt.
    pub dem_contact: Real,
    pub cfl_factor: Real,
    /// The largest sound speed and the largest flow speed (particles and
    /// the sources' exit speeds) that enter the CFL limit.
    pub sound_speed: Real,
    pub flow_speed: Real,
    /// h_s, the half support the CFL limit is taken over.
    pub hs: Real,
}

impl StepLimits {
    /// Every limit on dt with its name, the CFL factor applied: the step
    /// must not exceed any of them.
    pub fn all(&self) -> [(&'static str, Real); 5] {
        [
            ("CFL (sound and flow speed)", self.cfl_factor * self.cfl),
            ("force", self.cfl_factor * self.force),
            ("viscous", self.viscous),
            ("surface tension", self.surface_tension),
            ("DEM contact reach", self.dem_reach),
        ]
    }

    /// The largest stable step and the name of the limit that binds.
    pub fn stable_dt(&self) -> (Real, &'static str) {
        self.all().into_iter().map(|(name, t)| (t, name)).fold(
            (Real::INFINITY, "none"),
            |best, l| {
                if l.0 < best.0 { l } else { best }
            },
        )
    }

    /// The limits `dt` exceeds, with the factor by which it does.
    pub fn exceeded(&self, dt: Real) -> Vec<(&'static str, Real, Real)> {
        self.all()
            .into_iter()
            .filter(|&(_, t)| dt > t)
            .map(|(name, t)| (name, t, dt / t))
            .collect()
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
    /// The limits at the last good state (the start of the failing step).
    pub limits: StepLimits,
    /// Whether dt is fixed by the case (or "auto").
    pub fixed_dt: bool,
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
        for (name, limit, factor) in self.limits.exceeded(self.dt) {
            write!(
                f,
                "\n  violated: the {name} limit {limit:.3e} s, exceeded {factor:.1}x"
            )?;
        }
        if self.dt > self.stable_dt {
            write!(
                f,
                "\n  suggestion: set simulation.dt to {:.2e} or \"auto\"",
                0.5 * self.stable_dt
            )?;
        } else if !self.fixed_dt {
            write!(
                f,
                "\n  suggestion: dt kept every limit; lower simulation.cfl (now {}) to {}, or check sound speeds, stiffness and simulation.max_speed",
                self.limits.cfl_factor,
                0.5 * self.limits.cfl_factor
            )?;
        } else {
            write!(
                f,
                "\n  suggestion: dt kept every limit at the last good state; try simulation.dt = {:.2e} or \"auto\"",
                0.5 * self.dt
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
    /// The interaction table: table[a][b] is how phase a meets phase b.
    pub table: Vec<Vec<PairModel>>,
    sph_sources: Vec<Vec<usize>>,
    dem_partners: Vec<Vec<usize>>,
    /// buoyant[a]: the liquid phases whose pressure lifts gas phase a.
    buoyant: Vec<Vec<usize>>,
    pub contact: Option<Contact>,
    contacts: Contacts,
    /// Smallest reduced mass of a DEM phase pair: the shortest contact.
    m_eff: Real,
    /// Contact sub-steps taken in the last step.
    pub dem_substeps: usize,
    model: AnyModel,
    force: ForceParams,
    hs: Real,
    pub time: f64,
    pub step: u64,
    /// The step size last taken.
    pub dt: Real,
    /// Per phase: particles deleted (left the domain or leaked), the subset
    /// that leaked through a wall, and particles seeded by sources.
    pub deleted: Vec<u64>,
    pub leaked: Vec<u64>,
    pub seeded: Vec<u64>,
    /// Particles of each phase at the start: present = initial + seeded - deleted.
    pub initial: Vec<u64>,
    pub vessel: Vessel,
    /// Behind the first wall layer (this far behind the inner face) a particle has leaked.
    leak_depth: Real,
    pub timers: StageTimes,
    /// Pairs within the support evaluated so far, counted once per pass and gathering particle.
    pub pair_count: u64,
    max_speed: Real,
    /// Wall positions at t = 0, in the walls' current order: a moving
    /// vessel is placed from them every step, so it never distorts.
    wall_reference: Vec<[Real; 3]>,
    /// Lances and tuyeres, each with the phase it seeds.
    pub emitters: Vec<(usize, Emitter)>,
    seed_buffer: Vec<([Real; 3], [Real; 3])>,
    /// The first liquid phase holding particles at the start, and its still level.
    pub bath_phase: Option<usize>,
    pub bath_level: Option<Real>,
    /// A lance that starts late (after a bath filled in place has settled)
    /// takes the still level again when it starts.
    level_time: Option<f64>,
    /// Fastest particle the sources seed (m/s): the limits see the jet
    /// before its first particle.
    source_speed: Real,
    order: Vec<u32>,
    scratch: Vec<Real>,
    /// The thesis scheme's hit lists, per phase, of the two z-layers of cells
    /// between their density and their forces (`evaluate`).
    kept: [Vec<Vec<HitStore>>; 2],
    /// Per phase, the particles the last deletion removed and where the first was.
    lost: Vec<(u64, [Real; 3])>,
}

impl Simulation {
    /// Builds the initial state; panics on what `try_new` reports (tests).
    pub fn new(case: Case) -> Self {
        Self::try_new(case).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Builds the initial state, or says which source the case cannot realise.
    pub fn try_new(case: Case) -> Result<Self, String> {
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
        let thesis = case.simulation.scheme == Scheme::Thesis;
        let poly6 = Poly6::new(h);
        let wendland = WendlandC2::new(h);
        let density_w = |r2: Real| {
            if thesis {
                poly6.w(r2)
            } else {
                wendland.w_r(r2.sqrt())
            }
        };

        let gmag0 = case.simulation.gravity_norm();
        let height0 = case.domain.max[2] - case.domain.min[2];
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
                let density_norm = if thesis {
                    1.0
                } else {
                    1.0 / (dx.powi(3) * full)
                };
                PhaseProps {
                    name: p.name.clone(),
                    mass,
                    rest_density: p.rest_density,
                    eos: Eos::from_cfg(p),
                    viscosity: p.viscosity,
                    surface_tension: p.surface_tension,
                    // The curvature CSF needs the normals of the whole surface
                    // band; the thesis flagged only the outer layer (10 at h = 0.05).
                    surface_threshold: p.surface_threshold.unwrap_or(if thesis {
                        0.5 / h
                    } else {
                        0.25 / h
                    }),
                    wall_mass,
                    wall_contact_distance: 0.5 * (dx + wall_spacing),
                    wall_normal_distance: geometry::wall_centroid_distance(
                        dx,
                        h,
                        wall_spacing,
                        case.boundary.layers,
                        density_w,
                    ),
                    spacing: dx,
                    wall_normal_slack: if p.kind == PhaseKind::Gas {
                        0.25 * dx
                    } else {
                        0.5 * dx
                    },
                    // Stiff against impacts (rho0 c^2) and against the
                    // deepest hydrostatic load: a column the domain's height
                    // presses into the wall by under a tenth of a spacing.
                    wall_contact_stiffness: (p.rest_density * p.sound_speed().powi(2))
                        .max(10.0 * p.rest_density * gmag0 * height0)
                        / dx,
                    density_norm,
                }
            })
            .collect();

        let mut fluid: Vec<PhaseParticles> = case
            .phases
            .iter()
            .map(|_| PhaseParticles::default())
            .collect();
        // Lattices start at rest in hydrostatic balance below their top.
        let continuity = case.simulation.scheme == Scheme::Wcsph;
        let hydrostatic = |f: &mut PhaseParticles, a: usize, start: usize, top: Real| {
            f.fit_derived(continuity);
            let (eos, rho0, g) = (
                props[a].eos,
                props[a].rest_density,
                -case.simulation.gravity[2],
            );
            for i in start..f.len() {
                f.density[i] = eos.density(rho0 * g * (top - f.pos.z[i]).max(0.0));
            }
        };
        for b in &case.blocks {
            let a = case.phase_index(&b.phase).expect("validated phase name");
            let f = &mut fluid[a];
            let start = f.len();
            for p in geometry::lattice_block(b.min, b.max, case.phases[a].spacing) {
                f.push(p, b.velocity);
            }
            hydrostatic(f, a, start, b.max[2]);
        }
        let vessel = Vessel::of(&case);
        for fill in &case.fills {
            let a = case.phase_index(&fill.phase).expect("validated phase name");
            let f = &mut fluid[a];
            let start = f.len();
            let dx = case.phases[a].spacing;
            for p in vessel.fill(dx, fill.height) {
                f.push(p, [0.0; 3]);
            }
            hydrostatic(f, a, start, fill.height);
        }
        for init in &case.initial {
            let a = case.phase_index(&init.phase).expect("validated phase name");
            let f = &mut fluid[a];
            let start = f.len();
            for row in &init.rows {
                f.push(row.pos, row.vel);
            }
            // A saved state carries its density; a bare point set starts hydrostatic.
            let top = init
                .rows
                .iter()
                .map(|r| r.pos[2])
                .fold(Real::MIN, Real::max)
                + 0.5 * case.phases[a].spacing;
            hydrostatic(f, a, start, top);
            for (k, row) in init.rows.iter().enumerate() {
                if let Some(rho) = row.density {
                    f.density[start + k] = rho;
                }
            }
        }

        let mut boundary = BoundaryParticles::default();
        for p in vessel.walls(wall_spacing, case.boundary.layers, periodic) {
            boundary.pos.push(p);
        }
        boundary.vel = Vec3s::zeros(boundary.len());
        let mut boundary_cells = CellList::default();
        let mut order = Vec::new();
        let mut scratch = Vec::new();
        boundary_cells.build(&grid, &boundary.pos, &mut order);
        boundary.pos.permute(&order, &mut scratch);
        let wall_reference: Vec<[Real; 3]> =
            (0..boundary.len()).map(|i| boundary.pos.get(i)).collect();
        if let Vessel::Drum(d) = &vessel {
            d.rotate(&wall_reference, 0.0, &mut boundary.pos, &mut boundary.vel);
        }

        let model = if thesis {
            AnyModel::Thesis(ThesisModel {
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
        let table = interaction_table(&case);
        // Each phase sums itself first, then its other SPH partners.
        let sph_sources: Vec<Vec<usize>> = (0..n)
            .map(|a| {
                std::iter::once(a)
                    .chain((0..n).filter(|&b| b != a && table[a][b] == PairModel::Sph))
                    .collect()
            })
            .collect();
        let dem_partners: Vec<Vec<usize>> = (0..n)
            .map(|a| (0..n).filter(|&b| table[a][b] == PairModel::Dem).collect())
            .collect();
        let buoyant = (0..n)
            .map(|a| {
                if !case.dem.buoyancy || case.phases[a].kind != PhaseKind::Gas {
                    return Vec::new();
                }
                dem_partners[a]
                    .iter()
                    .copied()
                    .filter(|&b| case.phases[b].kind == PhaseKind::Liquid)
                    .collect()
            })
            .collect();
        let any_dem = dem_partners.iter().any(|d| !d.is_empty());
        let contact = any_dem.then(|| Contact::new(&case.dem, h));
        let m_eff = (0..n)
            .flat_map(|a| dem_partners[a].iter().map(move |&b| (a, b)))
            .map(|(a, b)| {
                let (ma, mb) = (props[a].mass, props[b].mass);
                ma * mb / (ma + mb)
            })
            .fold(Real::INFINITY, Real::min);
        let c_max = props
            .iter()
            .map(|p| p.eos.sound_speed())
            .fold(0.0, Real::max);
        let g = case.simulation.gravity;
        let gmag = case.simulation.gravity_norm();
        let height = case.domain.max[2] - case.domain.min[2];
        let max_speed = case
            .simulation
            .max_speed
            .unwrap_or(10.0 * c_max.max((2.0 * gmag * height).sqrt()));
        let force = ForceParams {
            gravity: g,
            colour: poly6,
            need_colour: true,
            curvature_csf: !thesis,
            free_slip: case.boundary.slip == Slip::FreeSlip,
        };

        let mut sim = Simulation {
            deleted: vec![0; n],
            leaked: vec![0; n],
            seeded: vec![0; n],
            initial: Vec::new(),
            vessel,
            leak_depth: 0.5 * wall_spacing,
            cells: vec![CellList::default(); n],
            case,
            props,
            fluid,
            boundary,
            boundary_cells,
            grid,
            table,
            sph_sources,
            dem_partners,
            buoyant,
            contact,
            contacts: Contacts::default(),
            m_eff,
            dem_substeps: 0,
            model,
            force,
            hs,
            time: 0.0,
            step: 0,
            dt: 0.0,
            timers: StageTimes::default(),
            pair_count: 0,
            max_speed,
            source_speed: 0.0,
            wall_reference,
            emitters: Vec::new(),
            seed_buffer: Vec::new(),
            bath_phase: None,
            bath_level: None,
            level_time: None,
            order,
            scratch,
            kept: Default::default(),
            lost: vec![(0, [0.0; 3]); n],
        };
        // The CSV rows now live in the particle arrays: a restarted bath is
        // not held twice.
        for init in &mut sim.case.initial {
            init.rows = Vec::new();
        }
        sim.delete_outside();
        sim.initial = sim
            .fluid
            .iter()
            .zip(&sim.deleted)
            .map(|(f, d)| f.len() as u64 + d)
            .collect();
        sim.bath_phase = (0..n)
            .find(|&a| sim.case.phases[a].kind == PhaseKind::Liquid && !sim.fluid[a].is_empty());
        sim.bath_level = sim
            .bath_phase
            .and_then(|a| diagnostics::still_level(&sim.fluid[a], sim.case.phases[a].spacing));
        sim.build_emitters()?;
        sim.level_time = sim
            .case
            .lances
            .first()
            .map(|l| l.start_time)
            .filter(|&t| t > 0.0);
        // Walls also stop the fastest seeded particle within a fraction of
        // a spacing: gas rebounding from the bath at jet speed otherwise
        // passes through them (its own rho0 c^2 is tiny).
        let v = sim.source_speed;
        for (p, cfg) in sim.props.iter_mut().zip(&sim.case.phases) {
            let impact = 20.0 * p.rest_density * v * v / cfg.spacing;
            p.wall_contact_stiffness = p.wall_contact_stiffness.max(impact);
        }
        sim.evaluate(0.0);
        Ok(sim)
    }

    fn build_emitters(&mut self) -> Result<(), String> {
        let case = &self.case;
        let seed = case.simulation.seed;
        let level = self.bath_level.unwrap_or(0.0);
        let mut index = 0;
        for (k, l) in case.lances.iter().enumerate() {
            let a = case.phase_index(&l.phase).expect("validated phase name");
            let (m, dx) = (self.props[a].mass, case.phases[a].spacing);
            let e = Emitter::lance(l, m, dx, level, seed, index)
                .map_err(|e| format!("lance.{k}: {e}"))?;
            self.emitters.push((a, e));
            index += 1;
        }
        for (k, t) in case.tuyeres.iter().enumerate() {
            let a = case.phase_index(&t.phase).expect("validated phase name");
            let (m, dx) = (self.props[a].mass, case.phases[a].spacing);
            let e =
                Emitter::tuyere(t, m, dx, seed, index).map_err(|e| format!("tuyere.{k}: {e}"))?;
            self.emitters.push((a, e));
            index += 1;
        }
        self.source_speed = self
            .emitters
            .iter()
            .map(|(_, e)| e.speed_limit())
            .fold(0.0, Real::max);
        Ok(())
    }

    /// Adds the particles the sources seed during the step just integrated
    /// (except inside a liquid); they start at the phase's rest density.
    fn seed_sources(&mut self, time: f64, dt: Real) {
        let continuity = self.case.simulation.scheme == Scheme::Wcsph;
        let mut batch = std::mem::take(&mut self.seed_buffer);
        let reach = self.contact.map_or(0.0, |c| c.reach);
        for (a, e) in &mut self.emitters {
            batch.clear();
            e.emit(time, dt, &mut batch);
            // A seed point inside a DEM partner's contact (a splash over the
            // nozzle) is skipped: the Hertz energy of the overlap would fire
            // the new particle off at hundreds of m/s.
            let (grid, cells, fluid) = (&self.grid, &self.cells, &self.fluid);
            batch.retain(|&(p, _)| {
                !self.dem_partners[*a].iter().any(|&b| {
                    let mut hit = false;
                    // Searched over h, not just the reach: the cell list is
                    // from the start of the step, and particles have moved.
                    let (h, start) = (self.case.kernel.h, &cells[b].cell_start);
                    grid.for_each_within(
                        grid.coords(p),
                        p,
                        h,
                        start,
                        &fluid[b].pos,
                        |_, _, r2, _| {
                            hit |= r2 < reach * reach;
                        },
                    );
                    hit
                })
            });
            let f = &mut self.fluid[*a];
            let start = f.len();
            for &(p, v) in &batch {
                f.push(p, v);
            }
            f.fit_derived(continuity);
            for rho in &mut f.density[start..] {
                *rho = self.props[*a].rest_density;
            }
            self.seeded[*a] += batch.len() as u64;
        }
        self.seed_buffer = batch;
    }

    /// Fluid particles the blocks of a case create.
    /// Fluid particles the case starts with: blocks, fills, CSV rows.
    pub fn count_initial_particles(case: &Case) -> usize {
        let spacing = |phase: &str| {
            let a = case.phase_index(phase).expect("validated phase name");
            case.phases[a].spacing
        };
        let blocks: usize = case
            .blocks
            .iter()
            .map(|b| geometry::lattice_count(b.min, b.max, spacing(&b.phase)))
            .sum();
        let vessel = Vessel::of(case);
        let fills: usize = case
            .fills
            .iter()
            .map(|f| vessel.fill(spacing(&f.phase), f.height).len())
            .sum();
        blocks + fills + case.initial.iter().map(|i| i.rows.len()).sum::<usize>()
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
        let continuity = self.case.simulation.scheme == Scheme::Wcsph;
        for (a, f) in self.fluid.iter_mut().enumerate() {
            self.cells[a].build(&self.grid, &f.pos, &mut self.order);
            f.pos.permute(&self.order, &mut self.scratch);
            f.vel.permute(&self.order, &mut self.scratch);
            crate::particles::permute(&mut f.density, &self.order, &mut self.scratch);
            // The continuity pass reads the neighbours' 1/rho before the
            // pressure update refreshes it: it must follow the new order.
            crate::particles::permute(&mut f.inv_density, &self.order, &mut self.scratch);
            f.fit_derived(continuity);
        }
        let t1 = Instant::now();
        let clamp = self.case.simulation.clamp_negative_pressure;
        let mut pairs = 0;
        let (mut density_time, mut force_time) = (Duration::ZERO, Duration::ZERO);
        match &self.model {
            AnyModel::Thesis(m) => {
                let m = m.clone();
                let m = &m;
                // Density and forces at the same positions, in one sweep
                // over the z-layers of cells: layer s's density (hit lists
                // kept), then layer s - 1's forces, whose neighbours lie in
                // layers s - 2 to s, all summed by then. The force pass
                // searches nothing, and only two layers' lists are held.
                let layers = self.grid.layers();
                let per_layer = self.grid.layer_cells();
                let mut kept = std::mem::take(&mut self.kept);
                for slot in &mut kept {
                    slot.resize_with(self.fluid.len(), Vec::new);
                }
                let range = |cells: &CellList, s: usize| {
                    cells.cell_start[s * per_layer] as usize
                        ..cells.cell_start[(s + 1) * per_layer] as usize
                };
                let mut density = |sim: &mut Self, s: usize, slot: &mut [Vec<HitStore>]| {
                    let t = Instant::now();
                    let mut pairs = 0;
                    for (a, kept) in slot.iter_mut().enumerate() {
                        let r = range(&sim.cells[a], s);
                        let f = &mut sim.fluid[a];
                        let mut v = [
                            std::mem::take(&mut f.density),
                            std::mem::take(&mut f.pressure),
                            std::mem::take(&mut f.inv_density),
                            std::mem::take(&mut f.pressure_term),
                        ];
                        let [rho, p, inv, pt] = &mut v;
                        let out = sph::DensityOut {
                            density: &mut rho[r.clone()],
                            pressure: &mut p[r.clone()],
                            inv_density: &mut inv[r.clone()],
                            pressure_term: &mut pt[r.clone()],
                        };
                        pairs += sph::density_layer(m, &sim.sources(), a, r, clamp, out, kept);
                        let f = &mut sim.fluid[a];
                        [f.density, f.pressure, f.inv_density, f.pressure_term] = v;
                    }
                    density_time += t.elapsed();
                    pairs
                };
                let mut forces = |sim: &mut Self, s: usize, slot: &[Vec<HitStore>]| {
                    let t = Instant::now();
                    let mut pairs = 0;
                    for (a, kept) in slot.iter().enumerate() {
                        let r = range(&sim.cells[a], s);
                        let mut acc = std::mem::take(&mut sim.fluid[a].acc);
                        let mut surface = std::mem::take(&mut sim.fluid[a].surface);
                        pairs += sph::force_layer(
                            m,
                            &sim.sources(),
                            a,
                            &sim.force,
                            r.clone(),
                            &mut acc[r.clone()],
                            &mut surface[r],
                            kept,
                        );
                        sim.fluid[a].acc = acc;
                        sim.fluid[a].surface = surface;
                    }
                    force_time += t.elapsed();
                    pairs
                };
                // Periodic in z, layer 0's forces need the top layer's
                // density (its lists are kept when it comes round again).
                if self.grid.periodic(2) {
                    pairs += density(self, layers - 1, &mut kept[1]);
                }
                for s in 0..=layers {
                    if s < layers {
                        pairs += density(self, s, &mut kept[s % 2]);
                    }
                    if s > 0 {
                        pairs += forces(self, s - 1, &kept[(s - 1) % 2]);
                    }
                }
                self.kept = kept;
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
                for (f, props) in self.fluid.iter_mut().zip(&self.props) {
                    // Streams crossing each other (a gas jet through its own
                    // rebound) can drive the continuity density to zero and
                    // below; the floor keeps 1/rho finite (DualSPHysics
                    // bounds the density likewise, RhopOutMin).
                    let floor = DENSITY_FLOOR * props.rest_density;
                    for (rho, dr) in f.density.iter_mut().zip(&f.drho) {
                        *rho = (*rho + dt * dr).max(floor);
                    }
                }
                for (f, props) in self.fluid.iter_mut().zip(&self.props) {
                    f.update_pressure(&props.eos, clamp);
                }
                density_time = t1.elapsed();
            }
        }
        let t2 = Instant::now();
        if let AnyModel::Wcsph(m) = &self.model {
            for a in 0..self.fluid.len() {
                let mut acc = std::mem::take(&mut self.fluid[a].acc);
                let mut surface = std::mem::take(&mut self.fluid[a].surface);
                let src = self.sources();
                pairs += sph::force_pass(m, &src, a, &self.force, &mut acc, &mut surface);
                self.fluid[a].acc = acc;
                self.fluid[a].surface = surface;
            }
        }
        for a in 0..self.fluid.len() {
            if self.buoyant[a].is_empty() {
                continue;
            }
            let mut acc = std::mem::take(&mut self.fluid[a].acc);
            let src = self.sources();
            // Liquid pressure gradients beyond twice the hydrostatic one
            // are taken for noise of the fit (see dem::buoyancy_pass).
            let gmag = self.case.simulation.gravity_norm();
            let rho_l = self.buoyant[a]
                .iter()
                .map(|&b| self.props[b].rest_density)
                .fold(0.0, Real::max);
            let cap = BUOYANCY_CAP * rho_l * gmag;
            let liquids = &self.buoyant[a];
            match &self.model {
                AnyModel::Thesis(m) => dem::buoyancy_pass(m, &src, a, liquids, cap, &mut acc),
                AnyModel::Wcsph(m) => dem::buoyancy_pass(m, &src, a, liquids, cap, &mut acc),
            }
            self.fluid[a].acc = acc;
        }
        let t3 = Instant::now();
        self.pair_count += pairs;
        self.timers.neighbours += t1 - t0;
        self.timers.density += density_time;
        self.timers.forces += force_time + (t3 - t2);
    }

    fn sources(&self) -> Sources<'_> {
        Sources {
            grid: &self.grid,
            h: self.case.kernel.h,
            h2: self.case.kernel.h * self.case.kernel.h,
            phases: &self.props,
            fluid: &self.fluid,
            cells: &self.cells,
            boundary: &self.boundary,
            boundary_cells: &self.boundary_cells,
            sph: &self.sph_sources,
            dem: &self.dem_partners,
        }
    }

    pub fn limits(&self) -> StepLimits {
        // Maxima are exact in any order: a parallel reduction.
        let (mut vmax2, mut amax2) = (0.0 as Real, 0.0 as Real);
        for f in &self.fluid {
            let (v2, a2) = (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .map(|i| {
                    let (v, a) = (f.vel.get(i), f.acc[i]);
                    (
                        v[0] * v[0] + v[1] * v[1] + v[2] * v[2],
                        a[0] * a[0] + a[1] * a[1] + a[2] * a[2],
                    )
                })
                .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)));
            vmax2 = vmax2.max(v2);
            amax2 = amax2.max(a2);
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
        let vmax = vmax2.sqrt().max(self.source_speed);
        let (dem_reach, dem_contact) = match &self.contact {
            Some(c) if vmax > 0.0 => (
                (self.case.kernel.h - c.reach) / (2.0 * vmax),
                c.duration(self.m_eff, 2.0 * vmax),
            ),
            _ => (Real::INFINITY, Real::INFINITY),
        };
        StepLimits {
            dem_reach,
            dem_contact,
            cfl: hs / (c_max + vmax),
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
            sound_speed: c_max,
            flow_speed: vmax,
            hs,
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
    pub fn step(&mut self) -> Result<(), Box<Instability>> {
        // One pass over the particles for the limits, reused by the diagnosis.
        let limits = self.limits();
        let dt = self.dt_within(&limits);
        self.dt = dt;
        let t0 = Instant::now();
        let thesis = self.case.simulation.scheme == Scheme::Thesis;
        if !thesis {
            // Opening half kick; the closing one follows the force evaluation.
            self.half_kick(dt);
        }
        let t_dem = Instant::now();
        self.build_contacts(dt);
        let dem_time = t_dem.elapsed();
        for (a, f) in self.fluid.iter_mut().enumerate() {
            let contacts = &self.contacts;
            f.for_each_state(|i, p, v, acc| {
                if contacts.is_member(a, i) {
                    return;
                }
                for k in 0..3 {
                    if thesis {
                        // Thesis eqs. 5.1-5.2.
                        p[k] += (v[k] + 0.75 * acc[k] * dt) * dt;
                        v[k] += acc[k] * dt;
                    } else {
                        p[k] += v[k] * dt;
                    }
                }
            });
        }
        let t_dem2 = Instant::now();
        self.integrate_contacts(dt, thesis);
        let dem_time = dem_time + t_dem2.elapsed();
        self.timers.dem += dem_time;
        self.seed_sources(self.time, dt);
        self.move_walls(self.time + dt);
        self.wrap_periodic();
        self.lost.fill((0, [0.0; 3]));
        self.delete_outside();
        self.timers.integration += t0.elapsed() - dem_time;
        self.evaluate(dt);
        let t1 = Instant::now();
        if !thesis {
            self.half_kick(dt);
        }
        self.timers.integration += t1.elapsed();
        self.time += dt;
        self.step += 1;
        if let (Some(t), Some(a)) = (self.level_time, self.bath_phase)
            && self.time >= t
        {
            self.bath_level = diagnostics::still_level(&self.fluid[a], self.case.phases[a].spacing);
            self.level_time = None;
        }
        self.check(dt, &limits)
    }

    /// v += dt/2 a, every fluid particle (the leapfrog's kicks).
    fn half_kick(&mut self, dt: Real) {
        for f in &mut self.fluid {
            f.for_each_state(|_, _, v, a| {
                for k in 0..3 {
                    v[k] += 0.5 * dt * a[k];
                }
            });
        }
    }

    /// Places a rotating drum at time `t` and re-sorts its particles.
    fn move_walls(&mut self, t: f64) {
        let Vessel::Drum(d) = &self.vessel else {
            return;
        };
        if d.angular_velocity == 0.0 {
            return;
        }
        let b = &mut self.boundary;
        d.rotate(&self.wall_reference, t, &mut b.pos, &mut b.vel);
        self.boundary_cells
            .build(&self.grid, &b.pos, &mut self.order);
        b.pos.permute(&self.order, &mut self.scratch);
        b.vel.permute(&self.order, &mut self.scratch);
        let reference = std::mem::take(&mut self.wall_reference);
        self.wall_reference = self.order.iter().map(|&o| reference[o as usize]).collect();
    }

    /// Lists the particles with a DEM partner in reach this step, from the arrays and
    /// cell lists the last evaluation sorted.
    fn build_contacts(&mut self, dt: Real) {
        let Some(contact) = self.contact else {
            return;
        };
        let mut contacts = std::mem::take(&mut self.contacts);
        contacts.build(&self.sources(), &contact, dt);
        self.contacts = contacts;
    }

    /// Moves the contact list's particles over `dt` in contact sub-steps.
    fn integrate_contacts(&mut self, dt: Real, thesis: bool) {
        self.dem_substeps = 0;
        let Some(contact) = self.contact else {
            return;
        };
        if self.contacts.is_empty() {
            return;
        }
        let sub = self
            .contacts
            .sub_dt(&contact, self.m_eff, self.case.dem.steps_per_contact);
        let n = ((dt / sub).ceil() as usize).max(1);
        let fluid = &self.fluid;
        // The SPH acceleration is constant over the step: the thesis'
        // integrator applies it in every sub-step, the leapfrog kicks apply it
        // around the drift.
        self.contacts.integrate(&contact, dt, n, thesis, |a, i| {
            if thesis { fluid[a].acc[i] } else { [0.0; 3] }
        });
        self.contacts.store(&mut self.fluid);
        self.dem_substeps = n;
    }

    fn check(&self, dt: Real, limits: &StepLimits) -> Result<(), Box<Instability>> {
        let max2 = self.max_speed * self.max_speed;
        for (a, f) in self.fluid.iter().enumerate() {
            let reason = |i: usize| {
                let p = f.pos.get(i);
                let v = f.vel.get(i);
                let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                let finite = p.iter().chain(&v).chain(&f.acc[i]).all(|x| x.is_finite())
                    && f.density[i].is_finite();
                if !finite {
                    Some("non-finite position, velocity, acceleration or density".to_string())
                } else if v2 > max2 {
                    Some(format!(
                        "speed {:.3e} m/s exceeds simulation.max_speed = {:.3e} m/s",
                        v2.sqrt(),
                        self.max_speed
                    ))
                } else {
                    None
                }
            };
            // The first offender in storage order, whatever the thread count.
            let found = (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .find_map_first(|i| reason(i).map(|r| (i, r)));
            // A sudden loss: particles flung out of the domain (or through a
            // wall) between two checks, before their speed could be seen.
            let (gone, first) = self.lost[a];
            let found = found.map(|(i, r)| (f.pos.get(i), r)).or_else(|| {
                (gone > LOSS_MIN && gone as f64 > LOSS_FRACTION * (f.len() as u64 + gone) as f64)
                    .then(|| {
                        (
                            first,
                            format!(
                                "{gone} of its {} particles ({:.0} %) left the domain or leaked through a wall in one step (the first from here)",
                                f.len() as u64 + gone,
                                100.0 * gone as f64 / (f.len() as u64 + gone) as f64
                            ),
                        )
                    })
            });
            if let Some((position, reason)) = found {
                let (stable_dt, binding) = limits.stable_dt();
                return Err(Box::new(Instability {
                    step: self.step,
                    time: self.time,
                    phase: self.props[a].name.clone(),
                    position,
                    reason,
                    dt,
                    stable_dt,
                    binding,
                    limits: *limits,
                    fixed_dt: matches!(self.case.simulation.dt, TimeStep::Fixed(_)),
                }));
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

    /// Deletes particles that left the domain box (thesis 5.4) or leaked
    /// through a wall, counted per phase.
    fn delete_outside(&mut self) {
        let d = &self.case.domain;
        let periodic = [0, 1, 2].map(|a| d.is_periodic(a));
        let leaks = self.vessel.leak_test(self.leak_depth);
        for (a, f) in self.fluid.iter_mut().enumerate() {
            // NaN positions are kept so that the stability check reports them.
            let inside = |i: usize| {
                let p = f.pos.get(i);
                (0..3).all(|k| periodic[k] || !(p[k] < d.min[k] || p[k] > d.max[k]))
            };
            let leaked = |i: usize| leaks(f.pos.get(i));
            // Most steps delete nothing: look before allocating the mask.
            if (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .all(|i| inside(i) && !leaked(i))
            {
                continue;
            }
            let keep: Vec<bool> = (0..f.len()).map(|i| inside(i) && !leaked(i)).collect();
            let through_wall = (0..f.len()).filter(|&i| leaked(i)).count();
            let gone = keep.iter().filter(|k| !**k).count();
            let first = keep
                .iter()
                .position(|k| !*k)
                .map_or([0.0; 3], |i| f.pos.get(i));
            self.lost[a] = (gone as u64, first);
            f.retain(&keep);
            self.deleted[a] += gone as u64;
            self.leaked[a] += through_wall as u64;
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
                    let start = &cells.cell_start;
                    self.grid
                        .for_each_within(cell, q, src.h, start, pos, |_, _, _, _| total += 1);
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

/// Which phase pairs meet by SPH and which by DEM: pure SPH puts every pair
/// in the SPH sums; SPH-DEM keeps SPH between phases of one kind (steel and
/// slag) and puts DEM between a liquid and a gas; `[[interaction]]` entries
/// override single pairs.
pub fn interaction_table(case: &Case) -> Vec<Vec<PairModel>> {
    let kinds: Vec<PhaseKind> = case.phases.iter().map(|p| p.kind).collect();
    let mut t: Vec<Vec<PairModel>> = kinds
        .iter()
        .map(|ka| {
            kinds
                .iter()
                .map(|kb| {
                    if case.simulation.coupling == Coupling::SphDem && ka != kb {
                        PairModel::Dem
                    } else {
                        PairModel::Sph
                    }
                })
                .collect()
        })
        .collect();
    for it in &case.interactions {
        let a = case
            .phase_index(&it.phases[0])
            .expect("validated phase name");
        let b = case
            .phase_index(&it.phases[1])
            .expect("validated phase name");
        t[a][b] = it.model;
        t[b][a] = it.model;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::Model;

    /// Steel under oxygen, pure SPH (each phase sums over both) in the
    /// thesis scheme, in a closed box or periodic on every axis.
    fn two_layers(periodic: bool) -> Case {
        let (domain, boundary) = if periodic {
            ("periodic = [\"x\", \"y\", \"z\"]", "")
        } else {
            (
                "",
                "[boundary]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.21, 0.175, 0.35]",
            )
        };
        let text = format!(
            r#"
[simulation]
scheme = "thesis"
coupling = "pure-sph"
end_time = 1.0
output_interval = 1.0
dt = 5.0e-4
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [0.21, 0.175, 0.35]
{domain}
[[phase]]
name = "steel"
kind = "liquid"
rest_density = 7050.0
spacing = 0.0175
mass = 0.038
eos = "ideal-gas"
stiffness = 12.0
viscosity = 28.0
[[phase]]
name = "oxygen"
kind = "gas"
rest_density = 10.0
spacing = 0.0336
mass = 0.00038
eos = "ideal-gas"
stiffness = 12.0
viscosity = 1.0
[[block]]
phase = "steel"
min = [0.0, 0.0, 0.0]
max = [0.21, 0.175, 0.14]
[[block]]
phase = "oxygen"
min = [0.0, 0.0, 0.16]
max = [0.21, 0.175, 0.35]
{boundary}
"#
        );
        crate::case::parse("two-layers", &text, &[]).unwrap()
    }

    /// The thesis scheme sums density and forces in one sweep over z-layers,
    /// the forces over the hit lists kept from the density pass. They must
    /// be the forces a full search gives, to the bit, and the densities the
    /// brute-force sum over every particle (and periodic image) in reach.
    #[test]
    fn the_layer_sweep_gives_the_searched_forces_and_brute_force_densities() {
        for periodic in [false, true] {
            let mut sim = Simulation::new(two_layers(periodic));
            for _ in 0..5 {
                sim.step().unwrap();
            }
            let AnyModel::Thesis(m) = &sim.model else {
                panic!("thesis scheme")
            };
            let src = sim.sources();
            let period = [0, 1, 2].map(|a| sim.case.domain.max[a] - sim.case.domain.min[a]);
            for a in 0..sim.fluid.len() {
                let f = &sim.fluid[a];
                let mut acc = vec![[0.0; 3]; f.len()];
                let mut surface = vec![0; f.len()];
                sph::force_pass(m, &src, a, &sim.force, &mut acc, &mut surface);
                assert!(acc == f.acc, "periodic {periodic}, phase {a}: forces");
                assert!(
                    surface == f.surface,
                    "periodic {periodic}, phase {a}: surface"
                );
                let props = &sim.props[a];
                for i in (0..f.len()).step_by(7) {
                    let q = f.pos.get(i);
                    let sum_over = |pos: &Vec3s| {
                        (0..pos.len())
                            .map(|j| {
                                let p = pos.get(j);
                                let r2: Real = (0..3)
                                    .map(|k| {
                                        let mut d = q[k] - p[k];
                                        if periodic {
                                            d -= period[k] * (d / period[k]).round();
                                        }
                                        d * d
                                    })
                                    .sum();
                                m.density_w(r2)
                            })
                            .sum::<Real>()
                    };
                    let mut rho = props.wall_mass * sum_over(&sim.boundary.pos);
                    for &b in &sim.sph_sources[a] {
                        rho += sim.props[b].mass * sum_over(&sim.fluid[b].pos);
                    }
                    rho *= props.density_norm;
                    assert!(
                        (f.density[i] - rho).abs() <= 1e-12 * rho,
                        "periodic {periodic}, phase {a}, particle {i}: density {} against {rho}",
                        f.density[i]
                    );
                }
            }
            assert_eq!(
                sim.sph_sources[0].len(),
                2,
                "pure SPH: steel sums both phases"
            );
        }
    }
}
