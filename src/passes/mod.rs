//! The particle loops: each pass visits every particle of a phase in
//! parallel and gathers (never scatters) over its neighbours in a fixed
//! order, so results do not depend on the thread count. The formulas they
//! apply are in `crate::physics`; which sets a phase gathers from is the
//! interaction table's (`crate::interaction`).

pub mod buoyancy;
pub mod contacts;
pub mod density;
pub mod drag;
pub mod forces;
pub mod rates;
pub mod surface;
pub mod tracer;

use crate::Real;
use crate::interaction::Interactions;
use crate::neighbors::{CellList, Grid, HIT_LANES, Hits};
use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use crate::physics::pair::{Neighbours, Side};
use crate::physics::phase::PhaseProps;
use std::cell::RefCell;
use wide::f64x4;

/// Width of the pair lanes.
const LANES: usize = HIT_LANES;

/// Particles per block of the layer passes: each block keeps its own hit
/// lists, so the blocks of a layer run in parallel and need no merging.
pub const LAYER_BLOCK: usize = 64;

/// Every particle set the passes gather from (each phase and the walls,
/// with its cell list) and the interaction table that says which a phase
/// sums.
pub struct ParticleSets<'a> {
    pub grid: &'a Grid,
    pub h: Real,
    pub h2: Real,
    pub phases: &'a [PhaseProps],
    pub fluid: &'a [PhaseParticles],
    pub cells: &'a [CellList],
    pub walls: &'a BoundaryParticles,
    pub wall_cells: &'a CellList,
    pub interactions: &'a Interactions,
    /// Per phase, per particle: a halo copy of another rank's particle,
    /// whose sums its owner computes (empty on one process).
    pub halo: &'a [Vec<bool>],
}

impl<'a> ParticleSets<'a> {
    /// Whether particle `i` of phase `a` is a halo copy: a pass leaves it.
    #[inline(always)]
    pub fn is_copy(&self, a: usize, i: usize) -> bool {
        self.halo.get(a).and_then(|h| h.get(i)).is_some_and(|&c| c)
    }

    /// The phases phase `a` sums by SPH, itself first.
    #[inline(always)]
    pub fn sph(&self, a: usize) -> &'a [usize] {
        &self.interactions.sph[a]
    }

    /// Set `k` that phase `a` gathers from: its SPH sources in order, then
    /// the walls.
    #[inline(always)]
    fn set(&self, a: usize, k: usize) -> (&'a Vec3s, &'a CellList) {
        match self.sph(a).get(k) {
            Some(&b) => (&self.fluid[b].pos, &self.cells[b]),
            None => (&self.walls.pos, self.wall_cells),
        }
    }

    /// Visits every particle of a set within the support of `q`, whose
    /// cell is `cell`: `f(j, d, r2)`.
    #[inline(always)]
    fn gather(
        &self,
        cell: [usize; 3],
        q: [Real; 3],
        pos: &Vec3s,
        cells: &CellList,
        mut f: impl FnMut(usize, [Real; 3], Real),
    ) {
        self.grid
            .for_each_within(cell, q, self.h, &cells.cell_start, pos, |j, d, r2, _| {
                f(j, d, r2)
            });
    }

    /// `gather` over the wall particles.
    #[inline(always)]
    fn gather_walls(&self, cell: [usize; 3], q: [Real; 3], f: impl FnMut(usize, [Real; 3], Real)) {
        self.gather(cell, q, &self.walls.pos, self.wall_cells, f);
    }
}

/// Particle i of phase `p` as the pair terms see it.
#[inline(always)]
pub fn side(p: &PhaseParticles, props: &PhaseProps, i: usize) -> Side {
    Side {
        density: p.density[i],
        inv_density: p.inv_density[i],
        pressure_term: p.pressure_term[i],
        pressure: p.pressure[i],
        viscosity: props.viscosity,
        vel: p.vel.get(i),
    }
}

/// Four neighbours j of phase `p` as the pair terms see them; `across`:
/// of another phase than the particle they act on.
#[inline(always)]
fn neighbours(
    p: &PhaseParticles,
    props: &PhaseProps,
    j: [usize; LANES],
    across: bool,
) -> Neighbours {
    let lanes = |v: &[Real]| f64x4::new(j.map(|j| v[j]));
    Neighbours {
        across,
        mass: props.mass,
        viscosity: props.viscosity,
        inv_density: lanes(&p.inv_density),
        pressure_term: lanes(&p.pressure_term),
        pressure: lanes(&p.pressure),
        vel: [lanes(&p.vel.x), lanes(&p.vel.y), lanes(&p.vel.z)],
    }
}

/// A worker's hit buffers, reused for every particle.
#[derive(Default)]
struct Scratch {
    fluid: Hits,
    walls: Hits,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// The lanes summed in a fixed order.
#[inline(always)]
fn lane_sum(v: f64x4) -> Real {
    let v = v.to_array();
    (v[0] + v[1]) + (v[2] + v[3])
}
