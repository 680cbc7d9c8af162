//! The weakly compressible scheme's continuity pass: d rho / dt of every
//! particle of a phase, and the colour-field normals the curvature CSF
//! needs from every neighbour before the force pass.

use super::ParticleSets;
use crate::Real;
use crate::physics::pair::wcsph::{WcsphPairs, density_diffusion};
use rayon::prelude::*;

/// Continuity equation of phase `a` (wcsph): d rho_i/dt = rho_i sum_j V_j
/// v_ij . grad W_ij over its SPH sources (the multiphase-safe form), walls
/// compressing with their own velocity, plus Molteni-Colagrossi density
/// diffusion (delta-SPH) within the phase, less its hydrostatic part so a
/// resting column keeps its density gradient.
///
/// Pairs are taken at the mid-step positions x - dt/2 v (the drift is
/// exact), with the half-step velocities: a rate evaluated on the drifted
/// positions over-compresses on approach and under-expands on separation,
/// which pumps energy into acoustic modes.
///
/// It also gathers the colour-field normal n_i = sum_j V_j grad W_ij of the
/// phase (at the mid-step positions), which the curvature CSF needs from
/// every neighbour before the force pass.
pub fn rate_pass(
    model: &WcsphPairs,
    src: &ParticleSets,
    a: usize,
    gravity: [Real; 3],
    dt: Real,
    drho: &mut [Real],
    normal: &mut [[Real; 3]],
) -> u64 {
    let me = &src.fluid[a];
    let props = &src.phases[a];
    let c = props.eos.sound_speed();
    let diffusion = 2.0 * model.delta * model.hs * c;
    let hydro = props.rest_density / (c * c);
    let g = gravity;
    let h2 = src.h2;
    let back = 0.5 * dt;
    drho.par_iter_mut()
        .zip(normal.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .map(|(i, (out, normal_i))| {
            if src.is_copy(a, i) {
                return 0;
            }
            let q = me.pos.get(i);
            let vi = me.vel.get(i);
            let mut n = [0.0; 3];
            let rho_i = me.density[i];
            let cell = src.cells[a].coords(src.grid, i);
            let mut pairs = 0u64;
            let mut rate = 0.0;
            for &b in src.sph(a) {
                let other = &src.fluid[b];
                let mass = src.phases[b].mass;
                let own = b == a;
                src.gather(cell, q, &other.pos, &src.cells[b], |j, d, _| {
                    pairs += 1;
                    let vj = other.vel.get(j);
                    let u = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
                    let d = [d[0] - back * u[0], d[1] - back * u[1], d[2] - back * u[2]];
                    let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    if r2 >= h2 {
                        return;
                    }
                    let vgf = mass * other.inv_density[j] * model.wendland.grad_factor_r(r2.sqrt());
                    let vr = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
                    let mut term = rho_i * vr;
                    if own {
                        // The normal at mid-step positions serves the CSF as well.
                        n = [n[0] + vgf * d[0], n[1] + vgf * d[1], n[2] + vgf * d[2]];
                        term -= density_diffusion(diffusion, hydro, g, d, rho_i, other.density[j]);
                    }
                    rate += vgf * term;
                });
            }
            src.gather_walls(cell, q, |j, d, _| {
                pairs += 1;
                let vw = src.walls.vel.get(j);
                let u = [vi[0] - vw[0], vi[1] - vw[1], vi[2] - vw[2]];
                let d = [d[0] - back * u[0], d[1] - back * u[1], d[2] - back * u[2]];
                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if r2 < h2 {
                    let gf = model.wendland.grad_factor_r(r2.sqrt());
                    rate += props.wall.mass * gf * (u[0] * d[0] + u[1] * d[1] + u[2] * d[2]);
                }
            });
            *out = rate;
            *normal_i = n;
            pairs
        })
        .sum()
}
