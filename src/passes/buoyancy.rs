//! The buoyancy pass: each gas particle of a phase fits the pressure of the
//! liquids it meets (`crate::physics::buoyancy`), is lifted by the part of
//! it under their surface, and drags that part's added mass.

use super::ParticleSets;
use crate::Real;
use crate::physics::buoyancy::{Immersion, PressureFit};
use crate::physics::pair::PairTerms;
use rayon::prelude::*;

/// What lifts a gas phase: the immersion table of the density kernel, the
/// phase's spacing (its particles' cell height) and C_a rho_l.
pub struct Lift<'a> {
    pub immersion: &'a Immersion,
    pub spacing: Real,
    pub added_mass_density: Real,
}

/// Adds the buoyancy -f V_i G of gas phase `a` among `liquids` to `acc`
/// (per unit own mass), sets `added` to C_a f rho_l / rho_i and `coverage`
/// to the liquids' sum of rest volumes (m_j / rho0_j) W_ij, the liquid's
/// volume about the particle (a lone droplet particle, whose summed
/// density falls far below rest, does not read as a bath), f the immersed
/// part it gives; the pressure fit weighs by V_j W_ij. The scheme's
/// density kernel throughout.
#[allow(clippy::too_many_arguments)]
pub fn buoyancy_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    liquids: &[usize],
    lift: &Lift,
    acc: &mut [[Real; 3]],
    added: &mut [Real],
    coverage: &mut [Real],
) {
    let me = &src.fluid[a];
    acc.par_iter_mut()
        .zip(added.par_iter_mut().zip(coverage.par_iter_mut()))
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (out, (added, coverage)))| {
            if src.is_copy(a, i) {
                *coverage = 0.0;
                return;
            }
            let q = me.pos.get(i);
            let cell = src.cells[a].coords(src.grid, i);
            let mut fit = PressureFit::default();
            *coverage = 0.0;
            for &b in liquids {
                let other = &src.fluid[b];
                let mass = src.phases[b].mass;
                let rest_volume = mass / src.phases[b].rest_density;
                src.gather(cell, q, &other.pos, &src.cells[b], |j, d, r2| {
                    let w = model.density_w(r2);
                    fit.add(mass * other.inv_density[j] * w, d, other.pressure[j]);
                    *coverage += rest_volume * w;
                });
            }
            let f = lift.immersion.fraction(*coverage, lift.spacing);
            *added = lift.added_mass_density * f * me.inv_density[i];
            if f > 0.0
                && let Some(g) = fit.gradient()
            {
                let k = -f * me.inv_density[i];
                for c in 0..3 {
                    out[c] += k * g[c];
                }
            }
        });
}

/// Momentum a gas particle's added mass left behind, to hand to the liquid
/// about it: where the particle is (its cell at the search), its
/// liquids' coverage there, and the momentum (kg m/s).
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct Release {
    pub cell: u32,
    pub pos: [Real; 3],
    pub coverage: Real,
    pub momentum: [Real; 3],
}

/// Adds to `dv` (per particle of liquid `b`) the velocity change of the
/// momenta `released` (gas particles' in their storage order; over several
/// ranks every rank's, in one process's order) that the gas's added mass
/// leaves behind, shared among each gas particle's liquid neighbours by
/// (m_j / rho0_j) W_ij / coverage_i, which sum to 1 over the liquids (each
/// liquid's pass hands over its share): the momentum is handed over
/// exactly. Sequential over the few gas particles that release anything,
/// in their order, so the sums do not depend on the thread count.
pub fn release_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    b: usize,
    released: &[Release],
    dv: &mut [[Real; 3]],
) {
    let liquid = &src.fluid[b];
    let inv_rest_density = 1.0 / src.phases[b].rest_density;
    for r in released {
        let cell = src.grid.unindex(r.cell as usize);
        src.gather(cell, r.pos, &liquid.pos, &src.cells[b], |j, _, r2| {
            // (m_j / rho0_j) W_ij / coverage_i of p, over m_j.
            let k = model.density_w(r2) * inv_rest_density / r.coverage;
            for (d, p) in dv[j].iter_mut().zip(r.momentum) {
                *d += k * p;
            }
        });
    }
}
