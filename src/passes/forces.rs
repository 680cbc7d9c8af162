//! The force pass: the acceleration of every particle of a phase from its
//! SPH sets (each scheme's pair terms), the walls (the wall model of
//! `crate::physics::wall`), gravity and surface tension
//! (`crate::physics::surface`). To add a force term: its formulas in a file
//! of `crate::physics`, one call in [`particle_force`] at the neighbour
//! relation it sums over (own phase, SPH partner phases, walls), or a pass
//! of its own called from each scheme's `evaluate` (as buoyancy is).

use super::{LAYER_BLOCK, ParticleSets, SCRATCH, Scratch, lane_sum, neighbours, side};
use crate::Real;
use crate::neighbors::{HitLanes, HitStore, Hits};
use crate::physics::kernels::Poly6;
use crate::physics::pair::{PairTerms, Side};
use crate::physics::surface::{ColourField, csf_acceleration, unit_normal};
use crate::physics::wall::{self, mirrored_pressure, no_slip_velocity};
use rayon::prelude::*;
use std::ops::Range;
use wide::f64x4;

/// What the force pass takes besides the particles: gravity, surface
/// tension's form, the wall's slip.
#[derive(Clone, Copy)]
pub struct ForceParams {
    pub gravity: [Real; 3],
    pub colour: Poly6,
    /// Compute the colour field (surface flag) even without surface tension.
    pub need_colour: bool,
    /// CSF with the curvature of the surface through the outermost
    /// particles (the surface pass, `super::surface`) and the normals of
    /// the rate pass (wcsph), instead of the thesis' -lap(c)/|n|.
    pub curvature_csf: bool,
    pub free_slip: bool,
    /// `Numerics::no_slip_ratio_cap`.
    pub no_slip_cap: Real,
}

/// Adds the pair accelerations `f` of the hits in `lanes` to `acc`; padding
/// lanes and r = 0 (the particle itself) add nothing.
#[inline(always)]
fn add_pairs(acc: &mut [f64x4; 3], f: [f64x4; 3], lanes: &HitLanes) {
    let w = lanes.valid & lanes.r2.simd_gt(f64x4::ZERO);
    for k in 0..3 {
        acc[k] += w * f[k];
    }
}

/// Accelerations of phase `a` (all of its particles, each searching its
/// own hit lists): SPH pair terms with its sources and the walls, gravity,
/// and CSF surface tension from its own colour field. The wcsph scheme's
/// pass: its continuity rates are taken at other positions, so there are no
/// hit lists to reuse.
pub fn force_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    fp: &ForceParams,
    acc: &mut [[Real; 3]],
    surface: &mut [u8],
) -> u64 {
    acc.par_iter_mut()
        .zip(surface.par_iter_mut())
        .enumerate()
        .with_min_len(128)
        .map(|(i, (out, surf))| {
            if src.is_copy(a, i) {
                return 0;
            }
            SCRATCH.with_borrow_mut(|scratch| {
                let q = src.fluid[a].pos.get(i);
                let rows = src.grid.rows(src.cells[a].coords(src.grid, i), q, src.h);
                let (f, flag, pairs) = particle_force(model, src, a, fp, i, scratch, |k, hits| {
                    let (pos, cells) = src.set(a, k);
                    hits.collect(&rows.runs(&cells.cell_start), q, src.h, pos);
                });
                (*out, *surf) = (f, flag);
                pairs
            })
        })
        .sum()
}

/// `force_pass` for phase `a`'s particles `range` (their slices `acc` and
/// `surface`), over the hit lists `density_layer` kept for them (the seed
/// scheme: density and forces at the same positions).
#[allow(clippy::too_many_arguments)]
pub fn force_layer<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    fp: &ForceParams,
    range: Range<usize>,
    acc: &mut [[Real; 3]],
    surface: &mut [u8],
    kept: &[HitStore],
) -> u64 {
    let sets = src.sph(a).len() + 1;
    acc.par_chunks_mut(LAYER_BLOCK)
        .zip(surface.par_chunks_mut(LAYER_BLOCK))
        .zip(kept.par_iter())
        .enumerate()
        .map(|(block, ((acc, surf), store))| {
            SCRATCH.with_borrow_mut(|scratch| {
                let mut pairs = 0;
                for l in 0..acc.len() {
                    let i = range.start + block * LAYER_BLOCK + l;
                    let q = src.fluid[a].pos.get(i);
                    let (f, flag, n) = particle_force(model, src, a, fp, i, scratch, |k, hits| {
                        hits.load(store.list(l * sets + k), q, src.set(a, k).0, src.grid);
                    });
                    (acc[l], surf[l]) = (f, flag);
                    pairs += n;
                }
                pairs
            })
        })
        .sum()
}

/// The acceleration of particle `i` of phase `a`, its surface flag and its
/// pair count; `fill(k, hits)` puts its hits in set k
/// (`ParticleSets::set`) into `hits`. The SPH sets' and the walls' pair
/// terms sum into the same lanes; gravity, the wall-normal push and surface
/// tension are added per particle.
#[inline(always)]
fn particle_force<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    fp: &ForceParams,
    i: usize,
    scratch: &mut Scratch,
    mut fill: impl FnMut(usize, &mut Hits),
) -> ([Real; 3], u8, u64) {
    let me = &src.fluid[a];
    let props = &src.phases[a];
    let sigma = props.surface_tension;
    let colour = fp.need_colour || sigma > 0.0;
    let si = side(me, props, i);
    let thr = props.surface_threshold;
    // Curvature CSF: normals from the rate pass, unit where reliable.
    let unit_i = if fp.curvature_csf {
        unit_normal(me.normal[i], thr)
    } else {
        None
    };
    let mut acc = [f64x4::ZERO; 3];
    let (colour_field, sph_pairs) =
        sph_terms(model, src, a, fp, &si, colour, scratch, &mut fill, &mut acc);
    let (push, wall_pairs) = wall_terms(model, src, a, fp, &si, scratch, &mut fill, &mut acc);
    let mut acc_i = fp.gravity;
    if let Some(push) = push {
        // The wall stops a gas particle and the liquid it drags together,
        // as it stops the bare particle: the liquid's load on an immersed
        // gas particle would otherwise press it through the floor.
        let with_liquid = 1.0 + me.added_mass[i] / me.inertia[i];
        for k in 0..3 {
            acc_i[k] += with_liquid * push[k];
        }
    }
    for k in 0..3 {
        acc_i[k] += lane_sum(acc[k]);
    }
    let rho_i = si.density;
    let mut surf = 0;
    let mut add = |f: [Real; 3]| {
        for k in 0..3 {
            acc_i[k] += f[k];
        }
    };
    if fp.curvature_csf {
        if let Some(inward) = unit_i {
            surf = 1;
            // Only an outermost particle has kappa a, and feels the CSF.
            if sigma > 0.0
                && let Some(&kappa_area) = me.curvature_area.get(i)
                && kappa_area.is_finite()
            {
                add(csf_acceleration(sigma, kappa_area, inward, props.mass));
            }
        }
    } else if colour {
        let (n, lap) = colour_field.sums(lane_sum);
        let n2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if n2 > thr * thr {
            surf = 1;
            if sigma > 0.0 {
                // Thesis eq. 2.20.
                add(ColourField::thesis_force(sigma, n, n2, lap, rho_i));
            }
        }
    }
    (acc_i, surf, sph_pairs + wall_pairs)
}

/// The pair terms of particle `si` with its SPH sets, added to the lanes
/// `acc`; the thesis' colour field of its own phase (when `colour` asks for
/// it); the pair count.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn sph_terms<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    fp: &ForceParams,
    si: &Side,
    colour: bool,
    scratch: &mut Scratch,
    fill: &mut impl FnMut(usize, &mut Hits),
    acc: &mut [f64x4; 3],
) -> (ColourField, u64) {
    let c_a = src.phases[a].eos.sound_speed();
    let mut pairs = 0u64;
    let mut colour_field = ColourField::default();
    // Keeps r above zero in the lanes: the r = 0 terms are masked.
    let tiny = f64x4::splat(1e-24 * src.h2);
    for (k, &b) in src.sph(a).iter().enumerate() {
        let other = &src.fluid[b];
        let pb = &src.phases[b];
        let c = 0.5 * (c_a + pb.eos.sound_speed());
        let own = b == a;
        // The thesis' colour field: the particle itself belongs in
        // the Laplacian sum (without it the bulk value is not zero).
        let colour_sums = own && colour && !fp.curvature_csf;
        let hits = &mut scratch.fluid;
        fill(k, hits);
        pairs += hits.len() as u64;
        for lanes in hits.chunks() {
            let nb = neighbours(other, pb, lanes.j, !own);
            if colour_sums {
                let vol = lanes.valid * f64x4::splat(pb.mass) * nb.inv_density;
                colour_field.add(&fp.colour, vol, lanes.d, lanes.r2);
            }
            let r = lanes.r2.fast_max(tiny).sqrt();
            let f = model.pair(si, &nb, c, lanes.d, lanes.r2, r);
            add_pairs(acc, f, &lanes);
        }
    }
    (colour_field, pairs)
}

/// The wall model for particle `si` of phase `a` (`crate::physics::wall`):
/// the pair terms with the mirrored walls, added to the lanes `acc`; the
/// push along the wall normal, if any; the pair count.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn wall_terms<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    fp: &ForceParams,
    si: &Side,
    scratch: &mut Scratch,
    fill: &mut impl FnMut(usize, &mut Hits),
    acc: &mut [f64x4; 3],
) -> (Option<[Real; 3]>, u64) {
    let props = &src.phases[a];
    let wall = &props.wall;
    let (rho_i, c_a, g) = (si.density, props.eos.sound_speed(), fp.gravity);
    let walls = &src.walls;
    let tiny = f64x4::splat(1e-24 * src.h2);
    // The nearest wall particle and the kernel-weighted centroid of those
    // in view, for the contact pressure and the push along the wall normal.
    let (mut near, mut sw, mut swd) = (f64x4::splat(Real::INFINITY), f64x4::ZERO, [f64x4::ZERO; 3]);
    let wall_hits = &mut scratch.walls;
    fill(src.sph(a).len(), wall_hits);
    let pairs = wall_hits.len() as u64;
    for lanes in wall_hits.chunks() {
        near = near.fast_min(lanes.masked_r2);
        let w = model.density_w4(lanes.masked_r2);
        sw += w;
        for (s, d) in swd.iter_mut().zip(lanes.d) {
            *s += w * d;
        }
    }
    let nearest2 = near.to_array().into_iter().fold(Real::INFINITY, Real::min);
    let (sw, swd) = (lane_sum(sw), swd.map(lane_sum));
    let (push, wall_normal) = wall.normal_push(sw, swd, nearest2, rho_i);
    let p_own = wall.contact_pressure(si.pressure, nearest2);
    let p_i = p_own.max(0.0);
    let i_side = Side {
        pressure: p_i,
        pressure_term: p_i * si.inv_density * si.inv_density,
        ..*si
    };
    let wall_viscosity = if fp.free_slip { 0.0 } else { props.viscosity };
    let splat = f64x4::splat;
    // No slip at the wall face: the particle's distance to it along the
    // wall normal, from the first wall layer's (padding lanes repeat the
    // first hit and leave the minimum as it is); without a normal, none.
    let (n_hat, d_a) = match wall_normal {
        Some(n) if !fp.free_slip => {
            let mut first_layer = f64x4::splat(Real::INFINITY);
            for lanes in wall_hits.chunks() {
                let along =
                    lanes.d[0] * splat(n[0]) + lanes.d[1] * splat(n[1]) + lanes.d[2] * splat(n[2]);
                first_layer = first_layer.fast_min(along);
            }
            let first = first_layer
                .to_array()
                .into_iter()
                .fold(Real::INFINITY, Real::min);
            (n, first - wall.half_wall_spacing())
        }
        _ => ([0.0; 3], Real::INFINITY),
    };
    let cap = splat(fp.no_slip_cap);
    // A split liquid's walls mirror p' alone: its background carries the head.
    let head = if props.hydrostatic.is_some() {
        [0.0; 3]
    } else {
        g
    };
    for lanes in wall_hits.chunks() {
        let d = lanes.d;
        let wall_pressure = mirrored_pressure(p_own, rho_i, head, d);
        let vel = if fp.free_slip {
            si.vel.map(splat)
        } else {
            let lane = |v: &[Real]| f64x4::new(lanes.j.map(|j| v[j]));
            let v_w = [lane(&walls.vel.x), lane(&walls.vel.y), lane(&walls.vel.z)];
            no_slip_velocity(v_w, si.vel, d, n_hat, d_a, cap)
        };
        let nb = wall::mirror(si, wall.mass, wall_viscosity, wall_pressure, vel);
        let r = lanes.r2.fast_max(tiny).sqrt();
        let f = model.pair(&i_side, &nb, c_a, d, lanes.r2, r);
        add_pairs(acc, f, &lanes);
    }
    (push, pairs)
}
