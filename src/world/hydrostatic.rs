//! The liquids' hydrostatic pressure, taken out of their pressure before
//! the force pass and applied as its exact gradient after it
//! (`physics::hydrostatic`).

use super::World;
use crate::Real;
use crate::particles::Vec3s;
use crate::physics::hydrostatic::SurfaceMap;
use rayon::prelude::*;

/// Per phase: its surface map, the pressure the split took the background
/// out of, and the background's gradient at each particle.
#[derive(Default)]
pub(super) struct HydrostaticScratch {
    map: SurfaceMap,
    pressure: Vec<Real>,
    pressure_term: Vec<Real>,
    gradient: Vec<[Real; 3]>,
}

impl World {
    /// Each split liquid's pressure less its background b, so that the
    /// pair terms see the dynamic pressure p' = p - b alone.
    pub fn split_hydrostatic(&mut self) {
        // Over several ranks every rank maps the whole bath's top from
        // every rank's particles, in one process's order.
        let whole: Vec<Option<Vec3s>> = (0..self.state.fluid.len())
            .map(|a| match self.setup.props[a].hydrostatic {
                Some(_) => self.positions_over_ranks(a),
                None => None,
            })
            .collect();
        let d = &self.case.domain;
        let (lo, hi, h) = (d.min, d.max, self.case.kernel.h);
        let periodic = [d.is_periodic(0), d.is_periodic(1)];
        // The vessel's inside, where no wall stands: built only when a map
        // first needs it.
        let vessel = &self.setup.vessel;
        let inside = || -> Box<dyn Fn([Real; 3]) -> bool + Sync + '_> {
            let walls = vessel.leak_test(0.0);
            Box::new(move |p| !walls(p))
        };
        let scratch = &mut self.work.hydrostatic;
        scratch.resize_with(self.state.fluid.len(), Default::default);
        let phases = self.state.fluid.iter_mut().zip(&self.setup.props);
        let each = phases
            .zip(scratch.iter_mut())
            .zip(&self.case.phases)
            .zip(&whole);
        for ((((f, props), s), cfg), whole) in each {
            let Some(rho_g) = props.hydrostatic else {
                continue;
            };
            let all = whole.as_ref().unwrap_or(&f.pos);
            s.map
                .build(all, cfg.spacing, [lo, hi], h, periodic, &inside);
            s.pressure.clone_from(&f.pressure);
            s.pressure_term.clone_from(&f.pressure_term);
            s.gradient.resize(f.len(), [0.0; 3]);
            let (map, pos, inv) = (&s.map, &f.pos, &f.inv_density);
            (f.pressure.par_iter_mut())
                .zip(f.pressure_term.par_iter_mut())
                .zip(s.gradient.par_iter_mut())
                .enumerate()
                .with_min_len(1024)
                .for_each(|(i, ((p, term), gradient))| {
                    let b;
                    (b, *gradient) = map.background(pos.get(i), rho_g);
                    *p -= b;
                    *term = *p * inv[i] * inv[i];
                });
        }
    }

    /// Adds -grad b / rho to each split liquid's acceleration and gives it
    /// back its whole pressure. After the force pass.
    pub fn restore_hydrostatic(&mut self) {
        let phases = self.state.fluid.iter_mut().zip(&self.setup.props);
        for ((f, props), s) in phases.zip(self.work.hydrostatic.iter_mut()) {
            if props.hydrostatic.is_none() {
                continue;
            }
            for ((a, g), inv) in f.acc.iter_mut().zip(&s.gradient).zip(&f.inv_density) {
                for (a, g) in a.iter_mut().zip(g) {
                    *a -= g * inv;
                }
            }
            std::mem::swap(&mut f.pressure, &mut s.pressure);
            std::mem::swap(&mut f.pressure_term, &mut s.pressure_term);
        }
    }
}
