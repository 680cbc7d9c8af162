//! SPH physics: density summation, equations of state, pair forces, surface
//! tension. Each scheme is a `Model`; the passes are generic over it so the
//! hot loops are monomorphised, and gather (never scatter) so results do not
//! depend on the thread count.

use crate::Real;
use crate::case::{EosKind, PhaseCfg};
use crate::kernels::{Poly6, Spiky, ViscosityKernel, WendlandC2};
use crate::neighbors::{CellList, Grid, HIT_LANES, HitLanes, HitStore, Hits, scan};
use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use rayon::prelude::*;
use std::cell::RefCell;
use std::ops::Range;
use wide::f64x4;

/// Width of the pair lanes.
const LANES: usize = HIT_LANES;

/// What a pair term needs to know about particle i.
#[derive(Clone, Copy, Debug)]
pub struct Side {
    pub density: Real,
    /// 1 / density and pressure / density^2, precomputed per particle so
    /// the pair loops do not divide.
    pub inv_density: Real,
    pub pressure_term: Real,
    pub pressure: Real,
    pub viscosity: Real,
    pub vel: [Real; 3],
}

impl Side {
    #[inline(always)]
    pub fn of(p: &PhaseParticles, props: &PhaseProps, i: usize) -> Self {
        Side {
            density: p.density[i],
            inv_density: p.inv_density[i],
            pressure_term: p.pressure_term[i],
            pressure: p.pressure[i],
            viscosity: props.viscosity,
            vel: p.vel.get(i),
        }
    }
}

/// The same for one lane chunk of neighbours j, all of one set (a phase,
/// or the walls).
pub struct Neighbours {
    pub mass: Real,
    pub viscosity: Real,
    pub inv_density: f64x4,
    pub pressure_term: f64x4,
    pub pressure: f64x4,
    pub vel: [f64x4; 3],
}

impl Neighbours {
    #[inline(always)]
    fn of(p: &PhaseParticles, props: &PhaseProps, j: [usize; LANES]) -> Self {
        let lanes = |v: &[Real]| f64x4::new(j.map(|j| v[j]));
        Neighbours {
            mass: props.mass,
            viscosity: props.viscosity,
            inv_density: lanes(&p.inv_density),
            pressure_term: lanes(&p.pressure_term),
            pressure: lanes(&p.pressure),
            vel: [lanes(&p.vel.x), lanes(&p.vel.y), lanes(&p.vel.z)],
        }
    }
}

pub trait Model: Sync {
    /// Kernel of the density summation, of r^2.
    fn density_w(&self, r2: Real) -> Real;
    /// `density_w` of four r^2 at once.
    fn density_w4(&self, r2: f64x4) -> f64x4;
    /// Its gradient as a factor of r_vec.
    fn density_grad_factor(&self, r2: Real) -> Real;
    /// Accelerations of i due to a lane chunk of neighbours j within the
    /// support: `d` = x_i - x_j, `r2` = |d|^2 and `r` = |d| kept above
    /// zero, so every lane is finite (the caller masks r = 0). No branches:
    /// the lanes are vectors.
    fn pair(
        &self,
        i: &Side,
        j: &Neighbours,
        sound_speed: Real,
        d: [f64x4; 3],
        r2: f64x4,
        r: f64x4,
    ) -> [f64x4; 3];
}

/// The thesis as written: poly6 density, spiky pressure gradient with the
/// (p_i + p_j) / 2 rho_j average (eq. 2.13), viscosity Laplacian (eq. 2.14),
/// each force per unit volume divided by rho_i.
#[derive(Clone)]
pub struct ThesisModel {
    pub poly6: Poly6,
    pub spiky: Spiky,
    pub visc: ViscosityKernel,
}

impl Model for ThesisModel {
    #[inline(always)]
    fn density_w(&self, r2: Real) -> Real {
        self.poly6.w(r2)
    }
    #[inline(always)]
    fn density_w4(&self, r2: f64x4) -> f64x4 {
        self.poly6.w4(r2)
    }
    #[inline(always)]
    fn density_grad_factor(&self, r2: Real) -> Real {
        self.poly6.grad_factor(r2)
    }
    #[inline(always)]
    fn pair(
        &self,
        i: &Side,
        j: &Neighbours,
        _c: Real,
        d: [f64x4; 3],
        _r2: f64x4,
        r: f64x4,
    ) -> [f64x4; 3] {
        let splat = f64x4::splat;
        // The thesis prints eq. 2.13 without the minus of -grad p; pressure must push apart.
        let fp = splat(-j.mass)
            * (splat(i.pressure) + j.pressure)
            * splat(0.5)
            * j.inv_density
            * self.spiky.grad_factor_inside4(r);
        let fv = splat(j.mass * 0.5 * (i.viscosity + j.viscosity))
            * j.inv_density
            * self.visc.laplacian_inside4(r);
        [0, 1, 2].map(|k| (fp * d[k] + fv * (j.vel[k] - splat(i.vel[k]))) * splat(i.inv_density))
    }
}

/// Weakly compressible SPH: Wendland C2, symmetric pressure gradient
/// (momentum-conserving), Morris laminar viscosity, Monaghan artificial viscosity.
pub struct WcsphModel {
    pub wendland: WendlandC2,
    /// Smoothing length h/2 (the scale in the viscous terms and dt limits).
    pub hs: Real,
    pub eta2: Real,
    pub alpha: Real,
    /// delta of delta-SPH (0.1 is usual).
    pub delta: Real,
}

impl Model for WcsphModel {
    #[inline(always)]
    fn density_w(&self, r2: Real) -> Real {
        self.wendland.w_r(r2.sqrt())
    }
    #[inline(always)]
    fn density_w4(&self, r2: f64x4) -> f64x4 {
        self.wendland.w_r4(r2.sqrt())
    }
    #[inline(always)]
    fn density_grad_factor(&self, r2: Real) -> Real {
        self.wendland.grad_factor_r(r2.sqrt())
    }
    #[inline(always)]
    fn pair(
        &self,
        i: &Side,
        j: &Neighbours,
        c: Real,
        d: [f64x4; 3],
        r2: f64x4,
        r: f64x4,
    ) -> [f64x4; 3] {
        let splat = f64x4::splat;
        let gf = self.wendland.grad_factor_inside4(r);
        let vij = [0, 1, 2].map(|k| splat(i.vel[k]) - j.vel[k]);
        let vr = vij[0] * d[0] + vij[1] * d[1] + vij[2] * d[2];
        let denom = f64x4::ONE / (r2 + splat(self.eta2));
        // Pi_ij = -alpha c mu / rho_mean on approach only, the term
        // -m_j Pi_ij grad W; the mean of 1/rho stands in for
        // 1/mean(rho) (equal to 1e-4 here).
        let mu = splat(self.hs) * vr.fast_min(f64x4::ZERO) * denom;
        let fp = splat(-j.mass) * (splat(i.pressure_term) + j.pressure_term)
            + splat(j.mass * self.alpha * c)
                * mu
                * splat(0.5)
                * (splat(i.inv_density) + j.inv_density);
        let fv = splat(j.mass * (i.viscosity + j.viscosity) * i.inv_density)
            * j.inv_density
            * r2
            * gf
            * denom;
        [0, 1, 2].map(|k| fp * gf * d[k] + fv * vij[k])
    }
}

/// Per-phase constants of the passes.
#[derive(Clone, Debug)]
pub struct PhaseProps {
    pub name: String,
    pub mass: Real,
    pub rest_density: Real,
    pub eos: Eos,
    pub viscosity: Real,
    pub surface_tension: Real,
    pub surface_threshold: Real,
    /// Mass a wall particle stands in for, in this phase's sums.
    pub wall_mass: Real,
    /// Distance to the nearest wall particle at rest against a flat wall,
    /// and the contact pressure per metre closer (rho0 c^2 / spacing).
    pub wall_contact_distance: Real,
    pub wall_contact_stiffness: Real,
    /// Nominal distance to the weighted centroid of the walls in view, and
    /// the phase spacing: closer than that, a particle is pushed back along
    /// the wall normal with the contact pressure over one spacing.
    pub wall_normal_distance: Real,
    pub spacing: Real,
    /// How much closer than nominal a particle comes before the normal
    /// force acts: a quarter spacing for gas; half a spacing for liquids,
    /// whose own pressure holds a resting column (a smaller slack disturbs
    /// it) but not a column a jet drives onto the floor.
    pub wall_normal_slack: Real,
    /// Factor making the density sum of a perfect lattice equal mass/spacing^3.
    pub density_norm: Real,
}

#[derive(Clone, Copy, Debug)]
pub enum Eos {
    Tait {
        b: Real,
        rho0: Real,
        gamma: Real,
        c0: Real,
    },
    Linear {
        k: Real,
        rho0: Real,
    },
}

impl Eos {
    pub fn from_cfg(p: &PhaseCfg) -> Self {
        match p.eos {
            EosKind::Tait => {
                let c0 = p.sound_speed.unwrap_or(0.0);
                Eos::Tait {
                    b: c0 * c0 * p.rest_density / p.gamma,
                    rho0: p.rest_density,
                    gamma: p.gamma,
                    c0,
                }
            }
            EosKind::IdealGas => Eos::Linear {
                k: p.stiffness.unwrap_or(0.0),
                rho0: p.rest_density,
            },
        }
    }
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        match *self {
            Eos::Tait { b, rho0, gamma, .. } => {
                let x = rho / rho0;
                // gamma = 7 is the common case: three multiplies instead of powf.
                let xg = if gamma == 7.0 {
                    let x2 = x * x;
                    x2 * x2 * x2 * x
                } else {
                    x.powf(gamma)
                };
                b * (xg - 1.0)
            }
            Eos::Linear { k, rho0 } => k * (rho - rho0),
        }
    }
    #[inline]
    pub fn clamped(&self, rho: Real, clamp: bool) -> Real {
        let v = self.pressure(rho);
        if clamp { v.max(0.0) } else { v }
    }
    /// Pressure at density `rho`, 1 / rho and p / rho^2 (the pair loops'
    /// per-particle terms).
    #[inline]
    pub fn state(&self, rho: Real, clamp: bool) -> (Real, Real, Real) {
        let p = self.clamped(rho, clamp);
        (p, 1.0 / rho, p / (rho * rho))
    }
    /// The density at which the EOS gives pressure `p`.
    pub fn density(&self, p: Real) -> Real {
        match *self {
            Eos::Tait { b, rho0, gamma, .. } => rho0 * (1.0 + p / b).powf(1.0 / gamma),
            Eos::Linear { k, rho0 } => rho0 + p / k,
        }
    }
    pub fn sound_speed(&self) -> Real {
        match *self {
            Eos::Tait { c0, .. } => c0,
            Eos::Linear { k, .. } => k.sqrt(),
        }
    }
}

/// Read-only view of everything the passes gather from.
pub struct Sources<'a> {
    pub grid: &'a Grid,
    pub h: Real,
    pub h2: Real,
    pub phases: &'a [PhaseProps],
    pub fluid: &'a [PhaseParticles],
    pub cells: &'a [CellList],
    pub boundary: &'a BoundaryParticles,
    pub boundary_cells: &'a CellList,
    /// sph[a]: the phases whose particles phase a sums by SPH (itself included).
    pub sph: &'a [Vec<usize>],
    /// dem[a]: the phases phase a meets by DEM contact.
    pub dem: &'a [Vec<usize>],
}

/// Visits every particle of a set within the support of `q`.
#[inline(always)]
fn gather(
    src: &Sources,
    cell: [usize; 3],
    q: [Real; 3],
    pos: &crate::particles::Vec3s,
    cells: &CellList,
    mut f: impl FnMut(usize, [Real; 3], Real),
) {
    src.grid
        .for_each_within(cell, q, src.h, &cells.cell_start, pos, |j, d, r2, _| {
            f(j, d, r2)
        });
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

/// `gather` over the wall particles.
#[inline(always)]
fn gather_walls(
    src: &Sources,
    cell: [usize; 3],
    q: [Real; 3],
    f: impl FnMut(usize, [Real; 3], Real),
) {
    gather(src, cell, q, &src.boundary.pos, src.boundary_cells, f);
}

/// The lanes summed in a fixed order.
#[inline(always)]
fn lane_sum(v: [Real; LANES]) -> Real {
    (v[0] + v[1]) + (v[2] + v[3])
}

/// Particles per block of the layer passes: each block keeps its own hit
/// lists, so the blocks of a layer run in parallel and need no merging.
pub const LAYER_BLOCK: usize = 64;

/// Set `k` that phase `a` gathers from: its SPH sources in order, then the
/// walls.
#[inline(always)]
fn set_of<'a>(src: &Sources<'a>, a: usize, k: usize) -> (&'a Vec3s, &'a CellList) {
    match src.sph[a].get(k) {
        Some(&b) => (&src.fluid[b].pos, &src.cells[b]),
        None => (&src.boundary.pos, src.boundary_cells),
    }
}

/// What the density summation sets, for a range of particles.
pub struct DensityOut<'a> {
    pub density: &'a mut [Real],
    pub pressure: &'a mut [Real],
    pub inv_density: &'a mut [Real],
    pub pressure_term: &'a mut [Real],
}

/// Density summation (the thesis scheme) of phase `a`'s particles `range`
/// over its SPH sources and the walls, and their pressure. Each particle's
/// hit lists are kept in `kept` (one store per LAYER_BLOCK particles) for
/// `force_layer`, which then needs no search of its own. Returns the
/// number of pairs within the support.
pub fn density_layer<M: Model>(
    model: &M,
    src: &Sources,
    a: usize,
    range: Range<usize>,
    clamp: bool,
    out: DensityOut,
    kept: &mut Vec<HitStore>,
) -> u64 {
    let me = &src.fluid[a];
    let props = &src.phases[a];
    let sets = src.sph[a].len() + 1;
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
                let q = me.pos.get(i);
                let rows = src.grid.rows(src.cells[a].coords(src.grid, i), q, src.h);
                let mut sum = 0.0;
                for k in 0..sets {
                    let (pos, cells) = set_of(src, a, k);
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
                    let mass = src.sph[a]
                        .get(k)
                        .map_or(props.wall_mass, |&b| src.phases[b].mass);
                    sum += mass * lane_sum(w.to_array());
                    pairs += lane_sum(n.to_array()) as u64;
                }
                rho[l] = sum * props.density_norm;
                (p[l], inv[l], pt[l]) = props.eos.state(rho[l], clamp);
            }
            pairs
        })
        .sum()
}

pub struct ForceParams {
    pub gravity: [Real; 3],
    pub colour: Poly6,
    /// Compute the colour field (surface flag) even without surface tension.
    pub need_colour: bool,
    /// CSF with the curvature -div(n/|n|) from the normals of the rate pass
    /// (wcsph), instead of the thesis' -lap(c)/|n| (seed).
    pub curvature_csf: bool,
    pub free_slip: bool,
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
pub fn force_pass<M: Model>(
    model: &M,
    src: &Sources,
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
            SCRATCH.with_borrow_mut(|scratch| {
                let q = src.fluid[a].pos.get(i);
                let rows = src.grid.rows(src.cells[a].coords(src.grid, i), q, src.h);
                let (f, flag, pairs) = particle_force(model, src, a, fp, i, scratch, |k, hits| {
                    let (pos, cells) = set_of(src, a, k);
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
pub fn force_layer<M: Model>(
    model: &M,
    src: &Sources,
    a: usize,
    fp: &ForceParams,
    range: Range<usize>,
    acc: &mut [[Real; 3]],
    surface: &mut [u8],
    kept: &[HitStore],
) -> u64 {
    let sets = src.sph[a].len() + 1;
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
                        hits.load(store.list(l * sets + k), q, set_of(src, a, k).0, src.grid);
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
/// pair count; `fill(k, hits)` puts its hits in set k (`set_of`) into `hits`.
#[inline(always)]
fn particle_force<M: Model>(
    model: &M,
    src: &Sources,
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
    let c_a = props.eos.sound_speed();
    let g = fp.gravity;
    let q = me.pos.get(i);
    let cell = src.cells[a].coords(src.grid, i);
    let si = Side::of(me, props, i);
    let thr = props.surface_threshold;
    // Curvature CSF: normals from the rate pass, unit where reliable.
    let unit = |n: [Real; 3]| {
        let m2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if m2 > thr * thr {
            let inv = 1.0 / m2.sqrt();
            Some([n[0] * inv, n[1] * inv, n[2] * inv])
        } else {
            None
        }
    };
    let unit_i = if fp.curvature_csf {
        unit(me.normal[i])
    } else {
        None
    };
    let mut pairs = 0u64;
    let mut acc = [f64x4::ZERO; 3];
    let mut normal = [f64x4::ZERO; 3];
    let mut lap = f64x4::ZERO;
    let (mut div, mut moment) = (0.0, 0.0);
    // Keeps r above zero in the lanes: the r = 0 terms are masked.
    let tiny = f64x4::splat(1e-24 * src.h2);
    for (k, &b) in src.sph[a].iter().enumerate() {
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
            let nb = Neighbours::of(other, pb, lanes.j);
            if colour_sums {
                let vol = lanes.valid * f64x4::splat(pb.mass) * nb.inv_density;
                let (gf, lp) = fp.colour.grad_and_laplacian_inside4(lanes.r2);
                let gfc = vol * gf;
                for k in 0..3 {
                    normal[k] += gfc * lanes.d[k];
                }
                lap += vol * lp;
            }
            let r = lanes.r2.fast_max(tiny).sqrt();
            let f = model.pair(&si, &nb, c, lanes.d, lanes.r2, r);
            add_pairs(&mut acc, f, &lanes);
        }
        if own && fp.curvature_csf && sigma > 0.0 {
            let Some(ni) = unit_i else { continue };
            gather(src, cell, q, &other.pos, &src.cells[b], |j, d, r2| {
                if let Some(nj) = unit(other.normal[j]) {
                    let gw = pb.mass * other.inv_density[j] * model.density_grad_factor(r2);
                    // div n = sum V_j (n_j - n_i) . grad W, normalised by
                    // the first moment so a truncated kernel is not under-counted.
                    div += gw
                        * ((nj[0] - ni[0]) * d[0]
                            + (nj[1] - ni[1]) * d[1]
                            + (nj[2] - ni[2]) * d[2]);
                    moment -= gw * r2 / 3.0;
                }
            });
        }
    }
    // Walls mirror the particle's density and pressure, the pressure
    // raised by the hydrostatic head between them, and never pull.
    // A particle closer to a wall particle than the nominal distance
    // (half its spacing plus half the wall's) also feels a contact
    // pressure rho0 c^2 depth / spacing: an under-dense splash, whose
    // own pressure is zero, cannot sink through the floor.
    let rho_i = si.density;
    let walls = &src.boundary;
    let (mut near, mut sw, mut swd) = (f64x4::splat(Real::INFINITY), f64x4::ZERO, [f64x4::ZERO; 3]);
    let wall_hits = &mut scratch.walls;
    fill(src.sph[a].len(), wall_hits);
    pairs += wall_hits.len() as u64;
    for lanes in wall_hits.chunks() {
        near = near.fast_min(lanes.masked_r2);
        let w = model.density_w4(lanes.masked_r2);
        sw += w;
        for k in 0..3 {
            swd[k] += w * lanes.d[k];
        }
    }
    let nearest2 = near.to_array().into_iter().fold(Real::INFINITY, Real::min);
    let (sw, swd) = (lane_sum(sw.to_array()), swd.map(|v| lane_sum(v.to_array())));
    let mut acc_i = g;
    // The kernel pressure of the wall layers fades as a fast
    // particle reaches them (the gradient vanishes at r = 0), and a
    // particle level with the first layer is pushed sideways by it:
    // a force along the wall normal, growing with the depth inside
    // the nominal distance to the walls' centroid (less the slack),
    // stops it before it crosses.
    // The wall normal, towards the particle, where walls are in view.
    let mut wall_normal = None;
    if sw > 0.0 {
        let c = [swd[0] / sw, swd[1] / sw, swd[2] / sw];
        let dn = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        // The slack: particles at rest against a wall (compressed,
        // or off the calibration lattice) feel nothing.
        let depth_n = props.wall_normal_distance - props.wall_normal_slack - dn;
        if depth_n > 0.0 && dn > 0.0 {
            let k = props.wall_contact_stiffness * depth_n / (rho_i * props.spacing * dn);
            acc_i[0] += k * c[0];
            acc_i[1] += k * c[1];
            acc_i[2] += k * c[2];
        }
        if dn > 0.0 {
            wall_normal = Some(c.map(|v| v / dn));
        }
    }
    let depth = props.wall_contact_distance - nearest2.sqrt();
    let p_own = if depth > 0.0 {
        si.pressure.max(props.wall_contact_stiffness * depth)
    } else {
        si.pressure
    };
    let p_i = p_own.max(0.0);
    let i_side = Side {
        pressure: p_i,
        pressure_term: p_i * si.inv_density * si.inv_density,
        ..si
    };
    let wall_viscosity = if fp.free_slip { 0.0 } else { props.viscosity };
    let wall_mass = props.wall_mass;
    let splat = f64x4::splat;
    // No slip at the wall face, not at the first wall layer half a wall
    // spacing behind it (Morris, Fox & Zhu 1997): a wall particle takes the
    // velocity that continues the particle's linearly through the wall's
    // at the face, v_B = v_w - (d_B / d_A) (v_A - v_w), with d_A and d_B the
    // distances of the particle and of the wall particle to the face along
    // the wall normal. d_B / d_A is capped at 1 (beta = 1 + d_B / d_A at 2;
    // Morris et al. cap it at 1.5, which leaves the Poiseuille case 6.7 %
    // fast), so a particle at the face is not held fast; without a normal
    // it is 0.
    let half_wall = props.wall_contact_distance - 0.5 * props.spacing;
    let (n_hat, d_a) = match wall_normal {
        Some(n) if !fp.free_slip => {
            let mut first_layer = f64x4::splat(Real::INFINITY);
            for lanes in wall_hits.chunks() {
                let along =
                    lanes.d[0] * splat(n[0]) + lanes.d[1] * splat(n[1]) + lanes.d[2] * splat(n[2]);
                // Padding lanes repeat the first hit: they leave the minimum as it is.
                first_layer = first_layer.fast_min(along);
            }
            let first = first_layer
                .to_array()
                .into_iter()
                .fold(Real::INFINITY, Real::min);
            (n, first - half_wall)
        }
        _ => ([0.0; 3], Real::INFINITY),
    };
    let extrapolation_cap = splat(1.0);
    for lanes in wall_hits.chunks() {
        let d = lanes.d;
        let head = splat(-rho_i) * (splat(g[0]) * d[0] + splat(g[1]) * d[1] + splat(g[2]) * d[2]);
        let wall_pressure = (splat(p_own) + head).fast_max(f64x4::ZERO);
        let vel = if fp.free_slip {
            si.vel.map(splat)
        } else {
            let lane = |v: &[Real]| f64x4::new(lanes.j.map(|j| v[j]));
            let v_w = [lane(&walls.vel.x), lane(&walls.vel.y), lane(&walls.vel.z)];
            let along = d[0] * splat(n_hat[0]) + d[1] * splat(n_hat[1]) + d[2] * splat(n_hat[2]);
            let d_b = (along - splat(d_a)).fast_max(f64x4::ZERO);
            let ratio = if d_a > 0.0 {
                (d_b / splat(d_a)).fast_min(extrapolation_cap)
            } else {
                extrapolation_cap
            };
            [0, 1, 2].map(|k| v_w[k] - ratio * (splat(si.vel[k]) - v_w[k]))
        };
        let wall = Neighbours {
            mass: wall_mass,
            viscosity: wall_viscosity,
            inv_density: splat(si.inv_density),
            pressure_term: wall_pressure * splat(si.inv_density * si.inv_density),
            pressure: wall_pressure,
            vel,
        };
        let r = lanes.r2.fast_max(tiny).sqrt();
        let f = model.pair(&i_side, &wall, c_a, d, lanes.r2, r);
        add_pairs(&mut acc, f, &lanes);
    }
    for k in 0..3 {
        acc_i[k] += lane_sum(acc[k].to_array());
    }
    let normal = normal.map(|v| lane_sum(v.to_array()));
    let lap = lane_sum(lap.to_array());
    let mut surf = 0;
    if fp.curvature_csf {
        if unit_i.is_some() {
            surf = 1;
            if sigma > 0.0 && moment > 0.0 {
                // Brackbill CSF per unit volume: sigma kappa n, kappa = -div n_hat.
                let kappa = -div / moment;
                let n = me.normal[i];
                let k = sigma * kappa / rho_i;
                acc_i[0] += k * n[0];
                acc_i[1] += k * n[1];
                acc_i[2] += k * n[2];
            }
        }
    } else if colour {
        let n2 = normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2];
        if n2 > thr * thr {
            surf = 1;
            if sigma > 0.0 {
                // Thesis eq. 2.20, a force per unit volume: -sigma lap(c) n / |n|.
                let k = -sigma * lap / (n2.sqrt() * rho_i);
                acc_i[0] += k * normal[0];
                acc_i[1] += k * normal[1];
                acc_i[2] += k * normal[2];
            }
        }
    }
    (acc_i, surf, pairs)
}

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
    model: &WcsphModel,
    src: &Sources,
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
            let q = me.pos.get(i);
            let vi = me.vel.get(i);
            let mut n = [0.0; 3];
            let rho_i = me.density[i];
            let cell = src.cells[a].coords(src.grid, i);
            let mut pairs = 0u64;
            let mut rate = 0.0;
            for &b in &src.sph[a] {
                let other = &src.fluid[b];
                let mass = src.phases[b].mass;
                let own = b == a;
                gather(src, cell, q, &other.pos, &src.cells[b], |j, d, _| {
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
                        // Molteni's r^2 / (r^2 + eta^2) guard is not needed:
                        // the Wendland gradient factor is finite at r = 0.
                        let hydrostatic = -hydro * (g[0] * d[0] + g[1] * d[1] + g[2] * d[2]);
                        term -= diffusion * (other.density[j] - rho_i - hydrostatic);
                    }
                    rate += vgf * term;
                });
            }
            gather_walls(src, cell, q, |j, d, _| {
                pairs += 1;
                let vw = src.boundary.vel.get(j);
                let u = [vi[0] - vw[0], vi[1] - vw[1], vi[2] - vw[2]];
                let d = [d[0] - back * u[0], d[1] - back * u[1], d[2] - back * u[2]];
                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if r2 < h2 {
                    let gf = model.wendland.grad_factor_r(r2.sqrt());
                    rate += props.wall_mass * gf * (u[0] * d[0] + u[1] * d[1] + u[2] * d[2]);
                }
            });
            *out = rate;
            *normal_i = n;
            pairs
        })
        .sum()
}
