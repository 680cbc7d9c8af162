//! The thesis scheme's density summation, rho_i = sum_j m_j W_ij over the
//! phase's SPH sets and the walls (and, with `dem.density_completion`, its
//! heavier DEM partners), with the pressure of its equation of state; it
//! keeps each particle's hit lists for the force pass.

use super::{LAYER_BLOCK, ParticleSets, lane_sum};
use crate::Real;
use crate::neighbors::{HitStore, scan};
use crate::physics::pair::PairTerms;
use rayon::prelude::*;
use std::ops::Range;
use wide::f64x4;

/// How a summed density becomes pressure and volume.
#[derive(Clone, Copy, Debug)]
pub struct Clamps {
    /// Negative pressures are set to zero (`simulation.clamp_negative_pressure`).
    pub pressure: bool,
    /// A sum short of the rest density counts as the rest density
    /// (`simulation.clamp_density`); the stored density stays the sum.
    pub density: bool,
}

/// What the density summation sets, for a range of particles.
pub struct DensityOut<'a> {
    pub density: &'a mut [Real],
    pub pressure: &'a mut [Real],
    pub inv_density: &'a mut [Real],
    pub pressure_term: &'a mut [Real],
}

/// Density summation (the thesis scheme, its eq. 2.11) of phase `a`'s particles `range`
/// over its SPH sources and the walls, and their pressure. Each particle's
/// hit lists are kept in `kept` (one store per LAYER_BLOCK particles) for
/// `force_layer`, which then needs no search of its own. Returns the
/// number of pairs within the support.
pub fn density_layer<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    range: Range<usize>,
    clamps: Clamps,
    out: DensityOut,
    kept: &mut Vec<HitStore>,
) -> u64 {
    let me = &src.fluid[a];
    let props = &src.phases[a];
    let sets = src.sph(a).len() + 1;
    let blocks = range.len().div_ceil(LAYER_BLOCK);
    if kept.len() < blocks {
        kept.resize_with(blocks, HitStore::default);
    }
    let DensityOut {
        density,
        pressure,
        inv_density,
        pressure_term,
    } = out;
    kept[..blocks]
        .par_iter_mut()
        .zip(density.par_chunks_mut(LAYER_BLOCK))
        .zip(pressure.par_chunks_mut(LAYER_BLOCK))
        .zip(inv_density.par_chunks_mut(LAYER_BLOCK))
        .zip(pressure_term.par_chunks_mut(LAYER_BLOCK))
        .enumerate()
        .map(|(block, ((((store, rho), p), inv), pt))| {
            store.clear();
            let h2 = f64x4::splat(src.h2);
            let mut pairs = 0;
            for l in 0..rho.len() {
                let i = range.start + block * LAYER_BLOCK + l;
                if src.is_copy(a, i) {
                    // Its owner sums it; its lists stay empty.
                    (0..sets).for_each(|_| store.close());
                    continue;
                }
                let q = me.pos.get(i);
                let rows = src.grid.rows(src.cells[a].coords(src.grid, i), q, src.h);
                let mut sum = 0.0;
                for k in 0..sets {
                    let (pos, cells) = src.set(a, k);
                    let mut w = f64x4::ZERO;
                    // Counted in floating point, which vectorises.
                    let mut n = f64x4::ZERO;
                    scan(
                        &rows.runs(&cells.cell_start),
                        q,
                        src.h,
                        pos,
                        |r2| {
                            w += model.density_w4(r2);
                            n += f64x4::ONE & r2.simd_lt(h2);
                        },
                        |first, mask, image| store.push_block(first, mask, image),
                    );
                    store.close();
                    let mass = src
                        .sph(a)
                        .get(k)
                        .map_or(props.wall.mass, |&b| src.phases[b].mass);
                    sum += mass * lane_sum(w);
                    pairs += lane_sum(n) as u64;
                }
                for &(b, mass) in &props.completion {
                    let mut w = f64x4::ZERO;
                    scan(
                        &rows.runs(&src.cells[b].cell_start),
                        q,
                        src.h,
                        &src.fluid[b].pos,
                        |r2| w += model.density_w4(r2),
                        |_, _, _| {},
                    );
                    sum += mass * lane_sum(w);
                }
                rho[l] = sum * props.density_norm;
                let counted = if clamps.density {
                    rho[l].max(props.eos.rest_density())
                } else {
                    rho[l]
                };
                (p[l], inv[l], pt[l]) = props.eos.state(counted, clamps.pressure);
            }
            pairs
        })
        .sum()
}
