//! The part of a [`Simulation`] that a step changes, for checkpoints: what
//! `Simulation::try_new` cannot rebuild from the case alone.

use super::Simulation;
use crate::Real;
use crate::particles::{BoundaryParticles, PhaseParticles};
use crate::sources::Emitter;
use crate::vessel::Vessel;
use serde::{Deserialize, Serialize};

/// Everything a step reads that an earlier step wrote. Every per-particle
/// array is kept, derived ones too (pressure, 1/rho, normals, the surface
/// flag): some are read before the next step recomputes them (the continuity
/// pass reads the neighbours' 1/rho), and keeping all of them makes the
/// resumed run bit-identical whatever the passes read.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct State {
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
    pub initial: Vec<u64>,
    /// Lances and tuyeres with their random generators and batch counters.
    pub emitters: Vec<(u64, Emitter)>,
    pub bath_phase: Option<u64>,
    pub bath_level: Option<Real>,
    pub level_time: Option<f64>,
    pub dem_substeps: u64,
    pub pair_count: u64,
}

impl Simulation {
    /// A copy of the evolving state.
    pub fn state(&self) -> State {
        let moving = matches!(&self.vessel, Vessel::Drum(d) if d.angular_velocity != 0.0);
        State {
            time: self.time,
            step: self.step,
            dt: self.dt,
            fluid: self.fluid.clone(),
            moving_walls: moving.then(|| (self.boundary.clone(), self.wall_reference.clone())),
            n_boundary: self.boundary.len() as u64,
            deleted: self.deleted.clone(),
            leaked: self.leaked.clone(),
            seeded: self.seeded.clone(),
            initial: self.initial.clone(),
            emitters: self
                .emitters
                .iter()
                .map(|(a, e)| (*a as u64, e.clone()))
                .collect(),
            bath_phase: self.bath_phase.map(|a| a as u64),
            bath_level: self.bath_level,
            level_time: self.level_time,
            dem_substeps: self.dem_substeps as u64,
            pair_count: self.pair_count,
        }
    }

    /// Replaces the evolving state of a simulation built from the same case
    /// by `state`, and rebuilds the cell lists from it.
    pub fn restore(&mut self, state: State) -> Result<(), String> {
        let n = self.fluid.len();
        if state.fluid.len() != n
            || [&state.deleted, &state.leaked, &state.seeded, &state.initial]
                .iter()
                .any(|c| c.len() != n)
        {
            return Err(format!(
                "the checkpoint holds {} phases, the case {n}",
                state.fluid.len()
            ));
        }
        for (f, p) in state.fluid.iter().zip(&self.props) {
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
            ];
            // The continuity arrays are empty in the thesis scheme.
            let continuity = [f.drho.len(), f.normal.len()];
            if lens.iter().any(|&l| l != m) || continuity.iter().any(|&l| l != m && l != 0) {
                return Err(format!(
                    "phase {}: the checkpoint's particle arrays differ in length",
                    p.name
                ));
            }
        }
        if state.emitters.len() != self.emitters.len()
            || state
                .emitters
                .iter()
                .zip(&self.emitters)
                .any(|((a, e), (b, _))| *a as usize != *b || e.phase() != self.props[*b].name)
        {
            return Err("the checkpoint's lances and tuyeres differ from the case's".into());
        }
        let moving = matches!(&self.vessel, Vessel::Drum(d) if d.angular_velocity != 0.0);
        match state.moving_walls {
            Some((walls, reference)) if moving => {
                if walls.len() != self.boundary.len()
                    || walls.vel.len() != walls.len()
                    || reference.len() != walls.len()
                {
                    return Err(format!(
                        "the checkpoint holds {} wall particles, the case {}",
                        walls.len(),
                        self.boundary.len()
                    ));
                }
                self.boundary = walls;
                self.wall_reference = reference;
            }
            None if !moving && state.n_boundary == self.boundary.len() as u64 => {}
            _ => {
                return Err(format!(
                    "the checkpoint holds {} wall particles{}, the case {}",
                    state.n_boundary,
                    if moving { " (not moving)" } else { "" },
                    self.boundary.len()
                ));
            }
        }
        self.time = state.time;
        self.step = state.step;
        self.dt = state.dt;
        self.fluid = state.fluid;
        self.deleted = state.deleted;
        self.leaked = state.leaked;
        self.seeded = state.seeded;
        self.initial = state.initial;
        self.emitters = state
            .emitters
            .into_iter()
            .map(|(a, e)| (a as usize, e))
            .collect();
        self.source_speed = self
            .emitters
            .iter()
            .map(|(_, e)| e.speed_limit())
            .fold(0.0, Real::max);
        self.bath_phase = state.bath_phase.map(|a| a as usize);
        self.bath_level = state.bath_level;
        self.level_time = state.level_time;
        self.dem_substeps = state.dem_substeps as usize;
        self.pair_count = state.pair_count;
        // The arrays were saved in the order of their cell lists: building
        // those again must not move a particle.
        let identity = |order: &[u32]| order.iter().enumerate().all(|(k, &o)| o as usize == k);
        for (a, f) in self.fluid.iter().enumerate() {
            self.cells[a].build(&self.grid, &f.pos, &mut self.order);
            if !identity(&self.order) {
                return Err(format!(
                    "phase {}: the checkpoint's particles are not in cell order",
                    self.props[a].name
                ));
            }
        }
        self.boundary_cells
            .build(&self.grid, &self.boundary.pos, &mut self.order);
        if !identity(&self.order) {
            return Err("the checkpoint's walls are not in cell order".into());
        }
        Ok(())
    }
}
