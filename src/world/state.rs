//! The evolving state of a run ([`State`]) and the form a checkpoint saves
//! it in ([`SavedState`]), which leaves out what the case rebuilds.

use super::World;
use crate::Real;
use crate::particles::{BoundaryParticles, PhaseParticles};
use crate::sources::Emitter;
use crate::vessel::Vessel;
use serde::{Deserialize, Serialize};

/// What a step changes.
pub struct State {
    pub time: f64,
    pub step: u64,
    /// The step size last taken.
    pub dt: Real,
    /// Per phase, in the cell order of the last neighbour search.
    pub fluid: Vec<PhaseParticles>,
    pub boundary: BoundaryParticles,
    /// Wall positions at t = 0, in the walls' current order: a moving
    /// vessel is placed from them every step, so it never distorts.
    pub wall_reference: Vec<[Real; 3]>,
    /// Per phase: particles deleted (left the domain or leaked), the subset
    /// that leaked through a wall, and particles seeded by sources.
    pub deleted: Vec<u64>,
    pub leaked: Vec<u64>,
    pub seeded: Vec<u64>,
    /// Per phase, the particles lost other than over an open top since t = 0
    /// (what `simulation.max_liquid_loss` bounds).
    pub unexpected: Vec<u64>,
    /// Particles of each phase at the start: present = initial + seeded - deleted.
    pub initial: Vec<u64>,
    /// Lances and tuyeres, each with the phase it seeds.
    pub emitters: Vec<(usize, Emitter)>,
    /// The first liquid phase holding particles at the start, and its still level.
    pub bath_phase: Option<usize>,
    pub bath_level: Option<Real>,
    /// When a lance that starts late takes the still level again.
    pub level_time: Option<f64>,
    /// Contact sub-steps taken in the last step.
    pub dem_substeps: usize,
    /// Pairs within the support evaluated so far, counted once per pass
    /// and gathering particle.
    pub pair_count: u64,
}

/// Everything a step reads that an earlier step wrote. Every per-particle
/// array is kept, derived ones too (pressure, 1/rho, normals, the surface
/// flag): some are read before the next step recomputes them (the continuity
/// pass reads the neighbours' 1/rho), and keeping all of them makes the
/// resumed run bit-identical whatever the passes read.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedState {
    pub time: f64,
    pub step: u64,
    pub dt: Real,
    /// Per phase, in the cell order of the last neighbour search.
    pub fluid: Vec<PhaseParticles>,
    /// The walls of a turning drum with their reference positions (in the
    /// walls' current order); fixed walls are rebuilt from the case.
    pub moving_walls: Option<(BoundaryParticles, Vec<[Real; 3]>)>,
    pub n_boundary: u64,
    pub deleted: Vec<u64>,
    pub leaked: Vec<u64>,
    pub seeded: Vec<u64>,
    pub unexpected: Vec<u64>,
    pub initial: Vec<u64>,
    /// Lances and tuyeres with their random generators and batch counters.
    pub emitters: Vec<(u64, Emitter)>,
    pub bath_phase: Option<u64>,
    pub bath_level: Option<Real>,
    pub level_time: Option<f64>,
    pub dem_substeps: u64,
    pub pair_count: u64,
}

impl World {
    /// The evolving state as a checkpoint saves it.
    pub fn save(&self) -> SavedState {
        let s = &self.state;
        SavedState {
            time: s.time,
            step: s.step,
            dt: s.dt,
            fluid: s.fluid.clone(),
            moving_walls: self
                .walls_move()
                .then(|| (s.boundary.clone(), s.wall_reference.clone())),
            n_boundary: s.boundary.len() as u64,
            deleted: s.deleted.clone(),
            leaked: s.leaked.clone(),
            unexpected: s.unexpected.clone(),
            seeded: s.seeded.clone(),
            initial: s.initial.clone(),
            emitters: s
                .emitters
                .iter()
                .map(|(a, e)| (*a as u64, e.clone()))
                .collect(),
            bath_phase: s.bath_phase.map(|a| a as u64),
            bath_level: s.bath_level,
            level_time: s.level_time,
            dem_substeps: s.dem_substeps as u64,
            pair_count: s.pair_count,
        }
    }

    /// Whether the walls turn (a drum): a checkpoint then saves them.
    fn walls_move(&self) -> bool {
        matches!(&self.setup.vessel, Vessel::Drum(d) if d.angular_velocity != 0.0)
    }

    /// Replaces the evolving state of a simulation built from the same case
    /// by `state`, and rebuilds the cell lists from it.
    pub fn restore(&mut self, state: SavedState) -> Result<(), String> {
        self.check_saved(&state)?;
        let moving = self.walls_move();
        let live = &mut self.state;
        match state.moving_walls {
            Some((walls, reference)) if moving => {
                if walls.len() != live.boundary.len()
                    || walls.vel.len() != walls.len()
                    || reference.len() != walls.len()
                {
                    return Err(format!(
                        "the checkpoint holds {} wall particles, the case {}",
                        walls.len(),
                        live.boundary.len()
                    ));
                }
                live.boundary = walls;
                live.wall_reference = reference;
            }
            None if !moving && state.n_boundary == live.boundary.len() as u64 => {}
            _ => {
                return Err(format!(
                    "the checkpoint holds {} wall particles{}, the case {}",
                    state.n_boundary,
                    if moving { " (not moving)" } else { "" },
                    live.boundary.len()
                ));
            }
        }
        live.time = state.time;
        live.step = state.step;
        live.dt = state.dt;
        live.fluid = state.fluid;
        live.deleted = state.deleted;
        live.leaked = state.leaked;
        live.unexpected = state.unexpected;
        live.seeded = state.seeded;
        live.initial = state.initial;
        live.emitters = state
            .emitters
            .into_iter()
            .zip(&live.emitters)
            .map(|((a, saved), (_, built))| (a as usize, saved.with_spread_of(built)))
            .collect();
        live.bath_phase = state.bath_phase.map(|a| a as usize);
        live.bath_level = state.bath_level;
        live.level_time = state.level_time;
        live.dem_substeps = state.dem_substeps as usize;
        live.pair_count = state.pair_count;
        // The arrays were saved in the order of their cell lists: building
        // those again must not move a particle.
        let identity = |order: &[u32]| order.iter().enumerate().all(|(k, &o)| o as usize == k);
        let (grid, work) = (&self.setup.grid, &mut self.work);
        for (a, f) in self.state.fluid.iter().enumerate() {
            work.cells[a].build(grid, &f.pos, &mut work.order);
            if !identity(&work.order) {
                return Err(format!(
                    "phase {}: the checkpoint's particles are not in cell order",
                    self.setup.props[a].name
                ));
            }
        }
        work.wall_cells
            .build(grid, &self.state.boundary.pos, &mut work.order);
        if !identity(&work.order) {
            return Err("the checkpoint's walls are not in cell order".into());
        }
        Ok(())
    }

    /// Whether `state` fits this world's case: its phases, their particle
    /// arrays, its sources (the walls are checked as they are restored).
    fn check_saved(&self, state: &SavedState) -> Result<(), String> {
        let n = self.state.fluid.len();
        if state.fluid.len() != n
            || [
                &state.deleted,
                &state.leaked,
                &state.seeded,
                &state.unexpected,
                &state.initial,
            ]
            .iter()
            .any(|c| c.len() != n)
        {
            return Err(format!(
                "the checkpoint holds {} phases, the case {n}",
                state.fluid.len()
            ));
        }
        for (f, p) in state.fluid.iter().zip(&self.setup.props) {
            let m = f.len();
            let lens = [
                f.vel.len(),
                f.vel.y.len(),
                f.vel.z.len(),
                f.pos.y.len(),
                f.pos.z.len(),
                f.acc.len(),
                f.density.len(),
                f.pressure.len(),
                f.inv_density.len(),
                f.pressure_term.len(),
                f.surface.len(),
                f.inertia.len(),
                f.added_mass.len(),
            ];
            if f.tracer.as_ref().map(Vec::len) != self.case.carries_tracer(&p.name).then_some(m) {
                return Err(format!(
                    "phase {}: the checkpoint's tracer does not match the case's [[tracer]] tables",
                    p.name
                ));
            }
            // The continuity arrays are empty in the thesis scheme.
            let continuity = [f.drho.len(), f.normal.len()];
            if lens.iter().any(|&l| l != m) || continuity.iter().any(|&l| l != m && l != 0) {
                return Err(format!(
                    "phase {}: the checkpoint's particle arrays differ in length",
                    p.name
                ));
            }
        }
        if state.emitters.len() != self.state.emitters.len()
            || state
                .emitters
                .iter()
                .zip(&self.state.emitters)
                .any(|((a, e), (b, _))| *a as usize != *b || e.phase() != self.setup.props[*b].name)
        {
            return Err("the checkpoint's lances and tuyeres differ from the case's".into());
        }
        Ok(())
    }
}
