//! Room for a source's new gas particles among the particles already there.
//! A seed point inside a liquid (a tuyere under a bath, a splash over a lance)
//! lies within the DEM reach of some liquid particle almost everywhere, and
//! the Hertz energy of that overlap would fire the new particle off at
//! hundreds of m/s. So the liquid inside the reach is moved straight out to it
//! (mass and momentum kept: the gas displaces its own volume, as a bubble
//! does); where that cannot be done safely the batch waits for a later step
//! (`crate::sources::Emitter::emit`).

use crate::Real;
use crate::math::{add, dot, norm, scale, sub};
use crate::neighbors::{CellList, Grid};
use crate::particles::PhaseParticles;

/// Moved this much beyond the reach, so that round-off cannot leave a
/// moved particle in contact.
const MARGIN: Real = 1e-6;

pub(super) struct Room<'a> {
    pub grid: &'a Grid,
    /// Per phase, the cell lists of the step's start.
    pub cells: &'a [CellList],
    pub fluid: &'a mut [PhaseParticles],
    /// The seeding gas phase and its DEM partners (the liquids it meets).
    pub gas: usize,
    pub partners: &'a [usize],
    /// The DEM contact's reach.
    pub reach: Real,
    /// The cell lists are from the step's start and particles have moved
    /// since: searches go this far (h) and filter.
    pub search: Real,
    /// No seed within this of another particle of its phase: two gas
    /// particles in one place would move together forever.
    pub clear: Real,
    pub leaks: &'a (dyn Fn([Real; 3]) -> bool + Sync),
}

impl Room<'_> {
    /// Places the batch `seeds` (position, velocity; `nozzles` the nozzle
    /// of each) and appends it to the gas phase: true when done. False,
    /// with nothing moved, when a seed lies within `clear` of gas of its
    /// phase already there or of its own nozzle's batch, or a liquid
    /// particle moved out of a seed's reach would land in a wall or deepen
    /// its contact with other gas. Seeds of two nozzles whose exit discs
    /// touch (the thesis' star: 0.1 m discs 0.1 m apart) may lie closer:
    /// every batch would wait forever; they part under the gas pressure.
    pub fn place(&mut self, seeds: &[([Real; 3], [Real; 3])], nozzles: &[usize]) -> bool {
        let mut undo = Vec::new();
        if self.make(seeds, nozzles, &mut undo) {
            for &(p, v) in seeds {
                self.fluid[self.gas].push(p, v);
            }
            return true;
        }
        for (b, j, x) in undo.into_iter().rev() {
            self.fluid[b].pos.set(j, x);
        }
        false
    }

    fn make(
        &mut self,
        seeds: &[([Real; 3], [Real; 3])],
        nozzles: &[usize],
        undo: &mut Vec<(usize, usize, [Real; 3])>,
    ) -> bool {
        let (grid, reach) = (self.grid, self.reach);
        for (k, &(p, v)) in seeds.iter().enumerate() {
            let own: Vec<_> = (seeds[..k].iter().zip(nozzles))
                .filter(|&(_, &n)| n == nozzles[k])
                .map(|(s, _)| *s)
                .collect();
            if self.gas_within(p, self.clear, &own).next().is_some() {
                return false;
            }
            for &b in self.partners {
                let mut inside = Vec::new();
                let f = &self.fluid[b];
                grid.for_each_within(
                    grid.coords(p),
                    p,
                    self.search,
                    &self.cells[b].cell_start,
                    &f.pos,
                    |j, d, r2, _| {
                        if r2 < reach * reach {
                            inside.push((j, d, r2.sqrt()));
                        }
                    },
                );
                for (j, d, r) in inside {
                    // d runs from the particle to the seed: out is -d, and
                    // along the jet for a particle right on the seed.
                    let out = if r > 0.0 {
                        scale(d, -1.0 / r)
                    } else {
                        scale(v, 1.0 / norm(v))
                    };
                    let x = self.fluid[b].pos.get(j);
                    let to = add(x, scale(out, reach * (1.0 + MARGIN) - r));
                    if (self.leaks)(to) || self.deepens(x, to, &seeds[..=k]) {
                        return false;
                    }
                    undo.push((b, j, x));
                    self.fluid[b].pos.set(j, to);
                }
            }
        }
        true
    }

    /// Whether moving a liquid particle from `from` to `to` brings it closer
    /// to a gas particle it would then touch.
    fn deepens(&self, from: [Real; 3], to: [Real; 3], seeds: &[([Real; 3], [Real; 3])]) -> bool {
        let r2 = |a, b| dot(sub(a, b), sub(a, b));
        self.gas_within(to, self.reach, seeds)
            .any(|g| r2(to, g) < r2(from, g))
    }

    /// The gas particles of the seeding phase within `radius` of `q`: those
    /// of the cell lists, those seeded since (this step), and `seeds`. The
    /// last two are searched without periodic images (a seed within a
    /// spacing of a periodic face may miss one).
    fn gas_within<'s>(
        &'s self,
        q: [Real; 3],
        radius: Real,
        seeds: &'s [([Real; 3], [Real; 3])],
    ) -> impl Iterator<Item = [Real; 3]> + 's {
        let f = &self.fluid[self.gas];
        let listed = self.cells[self.gas].cell_of.len();
        let mut near = Vec::new();
        self.grid.for_each_within(
            self.grid.coords(q),
            q,
            self.search,
            &self.cells[self.gas].cell_start,
            &f.pos,
            |_, d, r2, _| {
                if r2 < radius * radius {
                    near.push(sub(q, d));
                }
            },
        );
        let close = move |x: &[Real; 3]| dot(sub(*x, q), sub(*x, q)) < radius * radius;
        let recent = (listed..f.len()).map(|j| f.pos.get(j)).filter(close);
        near.into_iter()
            .chain(recent)
            .chain(seeds.iter().map(|s| s.0).filter(close))
    }
}
