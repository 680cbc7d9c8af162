//! The tracer's eddy diffusion (`crate::physics::tracer`): each particle
//! of a phase carrying a tracer gathers its velocity gradient from its own
//! phase and takes its eddy diffusivity, then gathers the tracer's rate of
//! change. Both only gather, so the sums do not depend on the thread count.

use super::ParticleSets;
use crate::Real;
use crate::physics::pair::PairTerms;
use crate::physics::tracer::{EddyDiffusion, corrected_gradient, exchange};
use rayon::prelude::*;

/// Sets `out` to each particle of phase `a`'s eddy diffusivity, from its
/// SPH velocity gradient over its own phase, sum_j (m_j / rho_j)
/// (v_j - v_i) (x) grad_i W_ij, corrected by the kernel's moment there.
pub fn diffusivity_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    law: &EddyDiffusion,
    out: &mut [Real],
) {
    let f = &src.fluid[a];
    let mass = src.phases[a].mass;
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, out)| {
            // A copy's comes from its owner.
            if src.is_copy(a, i) {
                return;
            }
            let cell = src.cells[a].coords(src.grid, i);
            let v = f.vel.get(i);
            let (mut raw, mut moment) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
            src.gather(cell, f.pos.get(i), &f.pos, &src.cells[a], |j, d, r2| {
                if r2 > 0.0 {
                    let k = mass / f.density[j] * model.density_grad_factor(r2);
                    let vj = f.vel.get(j);
                    for r in 0..3 {
                        for c in 0..3 {
                            raw[r][c] += k * (vj[r] - v[r]) * d[c];
                            moment[r][c] -= k * d[r] * d[c];
                        }
                    }
                }
            });
            *out = law.diffusivity(&corrected_gradient(&raw, &moment));
        });
}

/// Sets `rate` to d c / dt of each particle of phase `a` whose tracer is
/// `tracer` and eddy diffusivity `diffusivity`.
pub fn diffusion_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    (tracer, diffusivity): (&[Real], &[Real]),
    rate: &mut [Real],
) {
    let f = &src.fluid[a];
    let mass = src.phases[a].mass;
    rate.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, out)| {
            if src.is_copy(a, i) {
                return;
            }
            let cell = src.cells[a].coords(src.grid, i);
            let me = (f.density[i], diffusivity[i], tracer[i]);
            let mut sum = 0.0;
            src.gather(cell, f.pos.get(i), &f.pos, &src.cells[a], |j, _, r2| {
                if r2 > 0.0 {
                    let other = (f.density[j], diffusivity[j], tracer[j]);
                    sum += exchange(mass, me, other, model.density_grad_factor(r2));
                }
            });
            *out = sum;
        });
}
