//! The buoyancy pass: each gas particle of a phase fits the pressure of the
//! liquids it meets (`crate::physics::buoyancy`) and is lifted by it.

use super::ParticleSets;
use crate::Real;
use crate::physics::buoyancy::PressureFit;
use crate::physics::numerics::Numerics;
use crate::physics::pair::PairTerms;
use rayon::prelude::*;

/// Adds the buoyancy of gas phase `a` among `liquids` to `acc`: weights
/// V_j W_ij with the scheme's density kernel, the fitted gradient capped at
/// `max_gradient` (Pa/m).
pub fn buoyancy_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    liquids: &[usize],
    max_gradient: Real,
    numerics: &Numerics,
    acc: &mut [[Real; 3]],
) {
    let me = &src.fluid[a];
    let fade = (numerics.buoyancy_fade_start, numerics.buoyancy_fade_width);
    acc.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, out)| {
            let q = me.pos.get(i);
            let cell = src.cells[a].coords(src.grid, i);
            let mut fit = PressureFit::default();
            for &b in liquids {
                let other = &src.fluid[b];
                let mass = src.phases[b].mass;
                src.gather(cell, q, &other.pos, &src.cells[b], |j, d, r2| {
                    let w = mass * other.inv_density[j] * model.density_w(r2);
                    fit.add(w, d, other.pressure[j]);
                });
            }
            if let Some(lift) = fit.acceleration(me.inv_density[i], fade, max_gradient) {
                for k in 0..3 {
                    out[k] += lift[k];
                }
            }
        });
}
