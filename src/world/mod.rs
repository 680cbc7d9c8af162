//! The world a time-step scheme advances: the case, what the set-up derived
//! from it ([`Setup`]), the evolving state a checkpoint saves ([`State`]),
//! the scratch buffers ([`Workspace`]), and the operations every scheme's
//! step is made of (moving particles, the DEM sub-steps, sources, walls,
//! deletion, the time-step limits, the stability check). The order of a
//! step is the scheme's (`crate::scheme`).

mod domain;
mod hydrostatic;
mod limits;
mod motion;
mod partition;
mod room;
mod setup;
pub mod size;
mod stability;
mod state;

pub use limits::StepLimits;
pub use partition::{Partition, SavedPartition, TrafficReport};
pub use setup::Discretisation;
pub use stability::Instability;
pub use state::{SavedState, State};

use crate::Real;
use crate::case::Case;
use crate::interaction::Interactions;
use crate::neighbors::{CellList, Grid, HitStore};
use crate::passes::ParticleSets;
use crate::passes::contacts::Contacts;
use crate::physics::buoyancy::Immersion;
use crate::physics::contact::ContactLaws;
use crate::physics::numerics::Numerics;
use crate::physics::phase::PhaseProps;
use crate::vessel::Vessel;
use std::time::Duration;

/// What the set-up derives from the case, constant over the run.
pub struct Setup {
    pub props: Vec<PhaseProps>,
    pub interactions: Interactions,
    pub grid: Grid,
    /// The DEM contact law of each pair of phases that meets by DEM.
    pub contact: Option<ContactLaws>,
    pub numerics: Numerics,
    /// h_s = h / 2, the smoothing length of the time-step limits.
    pub hs: Real,
    /// A particle faster than this (m/s) stops the run.
    pub max_speed: Real,
    /// Behind the first wall layer, this far behind the inner face, a
    /// particle has leaked.
    pub leak_depth: Real,
    pub vessel: Vessel,
    /// Whether particles carry the continuity arrays (wcsph).
    pub continuity: bool,
}

/// Scratch of the passes, rebuilt from the state: nothing to save.
#[derive(Default)]
pub struct Workspace {
    /// Per phase, and of the walls: the cell lists of the last search.
    pub cells: Vec<CellList>,
    pub wall_cells: CellList,
    order: Vec<u32>,
    scratch: Vec<Real>,
    /// The thesis scheme's hit lists, per phase, of the two z-layers of
    /// cells between their density and their forces.
    pub kept: [Vec<Vec<HitStore>>; 2],
    emitted: Vec<([Real; 3], [Real; 3])>,
    contacts: Contacts,
    /// Per phase, the particles the last deletion removed and where the
    /// first was.
    lost: Vec<(u64, [Real; 3])>,
    /// Per phase, where the last particle lost other than over an open
    /// top went.
    last_unexpected: Vec<[Real; 3]>,
    /// Compute the colour field (surface flag) without surface tension:
    /// off outside output steps saves time.
    pub need_colour: bool,
    /// The longest step the caller allows next (the run's end time less
    /// the time): the last step lands on the end instead of passing it.
    pub dt_cap: Option<Real>,
    /// The buoyancy's immersion table of the scheme's density kernel,
    /// built at the first buoyancy pass (the kernel is the scheme's).
    immersion: Option<Immersion>,
    /// The buoyancy's per-gas-particle scratch: the added mass before the
    /// pass, the liquid's coverage, the momentum released to the liquid;
    /// and the liquid's velocity change.
    buoyancy: BuoyancyScratch,
    /// The drag's per-bubble force and liquid coverage.
    drag: DragScratch,
    /// The tracer's eddy diffusivity and rate, per particle of one phase.
    tracer: TracerScratch,
    /// Per phase, the hydrostatic split's map and what it took out.
    hydrostatic: Vec<hydrostatic::HydrostaticScratch>,
    /// The curvature CSF's outermost flags, per particle of one phase.
    outermost: Vec<bool>,
    /// Over several ranks, per phase and particle of the last search:
    /// whether it is a halo copy (`ParticleSets::halo`).
    pub halo: Vec<Vec<bool>>,
}

#[derive(Default)]
struct TracerScratch {
    diffusivity: Vec<Real>,
    rate: Vec<Real>,
}

#[derive(Default)]
struct DragScratch {
    force: Vec<[Real; 3]>,
    coverage: Vec<Real>,
}

#[derive(Default)]
struct BuoyancyScratch {
    old: Vec<Real>,
    coverage: Vec<Real>,
    released: Vec<crate::passes::buoyancy::Release>,
    dv: Vec<[Real; 3]>,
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

pub struct World {
    pub case: Case,
    pub setup: Setup,
    pub state: State,
    pub work: Workspace,
    pub timers: StageTimes,
    /// This rank's part of a run over several (None: one process).
    pub partition: Option<Partition>,
}

impl World {
    /// Every particle set the passes gather from.
    pub fn sets(&self) -> ParticleSets<'_> {
        ParticleSets {
            grid: &self.setup.grid,
            h: self.case.kernel.h,
            h2: self.case.kernel.h * self.case.kernel.h,
            phases: &self.setup.props,
            fluid: &self.state.fluid,
            cells: &self.work.cells,
            walls: &self.state.boundary,
            wall_cells: &self.work.wall_cells,
            interactions: &self.setup.interactions,
            halo: &self.work.halo,
        }
    }

    pub fn n_fluid(&self) -> usize {
        self.state.fluid.iter().map(|f| f.len()).sum()
    }

    /// Whether the next evaluation computes the colour field (surface flag)
    /// for phases without surface tension.
    pub fn set_need_colour(&mut self, on: bool) {
        self.work.need_colour = on;
    }

    /// The next step takes at most `cap` (None: no cap).
    pub fn cap_next_dt(&mut self, cap: Option<Real>) {
        self.work.dt_cap = cap;
    }

    /// Fastest particle the sources seed (m/s): the limits see the jet
    /// before its first particle.
    pub fn source_speed(&self) -> Real {
        self.state
            .emitters
            .iter()
            .map(|(_, e)| e.speed_limit())
            .fold(0.0, Real::max)
    }

    /// Kinetic energy of each phase (J), summed in storage order.
    pub fn kinetic_energy(&self) -> Vec<f64> {
        self.state
            .fluid
            .iter()
            .zip(&self.setup.props)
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

    /// How far liquid phase `a` is from rest (see [`crate::measures::rest`]).
    pub fn rest(&self, a: usize) -> Option<crate::measures::Rest> {
        let eos = self.setup.props[a].eos;
        crate::measures::rest(
            &self.state.fluid[a],
            self.case.phases[a].spacing,
            self.case.kernel.h,
            self.case.simulation.gravity_norm(),
            |p| eos.density(p),
        )
    }

    pub fn max_speed(&self) -> Real {
        let mut m: Real = 0.0;
        for f in &self.state.fluid {
            for i in 0..f.len() {
                let v = f.vel.get(i);
                m = m.max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
        m.sqrt()
    }

    /// Mean number of neighbours within the support per fluid particle (all
    /// sets, self included).
    pub fn mean_neighbours(&self) -> f64 {
        let n = self.n_fluid();
        if n == 0 {
            return 0.0;
        }
        let (src, grid) = (self.sets(), &self.setup.grid);
        let mut total = 0u64;
        for (a, f) in self.state.fluid.iter().enumerate() {
            for i in 0..f.len() {
                let cell = self.work.cells[a].coords(grid, i);
                let q = f.pos.get(i);
                let mut count = |pos: &crate::particles::Vec3s, cells: &CellList| {
                    let start = &cells.cell_start;
                    grid.for_each_within(cell, q, src.h, start, pos, |_, _, _, _| total += 1);
                };
                for &b in src.sph(a) {
                    count(&self.state.fluid[b].pos, &self.work.cells[b]);
                }
                count(&self.state.boundary.pos, &self.work.wall_cells);
            }
        }
        total as f64 / n as f64
    }
}
