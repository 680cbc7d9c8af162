//! The drag passes of a gas dispersed in liquids (`crate::physics::drag`):
//! each bubble gathers its liquid neighbours' velocity and takes the drag,
//! then each liquid particle gathers its share of the bubbles' reaction.
//! Both only gather, so the sums do not depend on the thread count.

use super::ParticleSets;
use crate::Real;
use crate::physics::buoyancy::Immersion;
use crate::physics::drag::BubbleDrag;
use crate::physics::pair::PairTerms;
use rayon::prelude::*;

/// Adds the drag on each particle of gas phase `a` among `liquids` to
/// `acc` (per unit own mass), and sets `force` to it (N) and `coverage` to
/// the liquids' sum of rest volumes (m_j / rho0_j) W_ij, the weights of
/// the liquid's velocity at the bubble (Shepard) and of its reaction;
/// `dt` the step the drag caps its change of the slip by.
#[allow(clippy::too_many_arguments)]
pub fn drag_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    liquids: &[usize],
    (law, immersion, spacing): (&BubbleDrag, &Immersion, Real),
    dt: Real,
    acc: &mut [[Real; 3]],
    force: &mut [[Real; 3]],
    coverage: &mut [Real],
) {
    let me = &src.fluid[a];
    let mass = src.phases[a].mass;
    acc.par_iter_mut()
        .zip(force.par_iter_mut().zip(coverage.par_iter_mut()))
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (out, (force, coverage)))| {
            // A copy's force and coverage come from its owner.
            if src.is_copy(a, i) {
                return;
            }
            let q = me.pos.get(i);
            let cell = src.cells[a].coords(src.grid, i);
            let (mut cover, mut flow) = (0.0, [0.0; 3]);
            for &b in liquids {
                let other = &src.fluid[b];
                let rest_volume = src.phases[b].mass / src.phases[b].rest_density;
                src.gather(cell, q, &other.pos, &src.cells[b], |j, _, r2| {
                    let w = rest_volume * model.density_w(r2);
                    cover += w;
                    let v = other.vel.get(j);
                    flow = [0, 1, 2].map(|c| flow[c] + w * v[c]);
                });
            }
            *coverage = cover;
            *force = [0.0; 3];
            if cover > 0.0 {
                let v = me.vel.get(i);
                let u = [0, 1, 2].map(|c| flow[c] / cover - v[c]);
                let inertia = mass * (me.inertia[i] + me.added_mass[i]);
                *force = law.force(immersion.fraction(cover, spacing), u, inertia, dt);
                for c in 0..3 {
                    out[c] += force[c] / mass;
                }
            }
        });
}

/// Adds to `acc` (per particle of liquid `b`, per unit mass) its share of
/// the reaction to the drag `force` on each particle of gas phase `a`:
/// (m_j / rho0_j) W_ij / coverage_i of it, which sums to the whole over
/// the liquids.
pub fn reaction_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    b: usize,
    a: usize,
    force: &[[Real; 3]],
    coverage: &[Real],
    acc: &mut [[Real; 3]],
) {
    let (liquid, gas) = (&src.fluid[b], &src.fluid[a]);
    // (m_j / rho0_j) / m_j: the share per unit mass.
    let k = 1.0 / src.phases[b].rest_density;
    acc.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(j, out)| {
            if src.is_copy(b, j) {
                return;
            }
            let cell = src.cells[b].coords(src.grid, j);
            src.gather(
                cell,
                liquid.pos.get(j),
                &gas.pos,
                &src.cells[a],
                |i, _, r2| {
                    if coverage[i] > 0.0 {
                        let share = k * model.density_w(r2) / coverage[i];
                        for c in 0..3 {
                            out[c] -= share * force[i][c];
                        }
                    }
                },
            );
        });
}
