//! The liquid-gas interface by DEM contact (thesis chapter 3 and 4.3), and the
//! buoyancy a gas particle feels among liquid (thesis 5.2.5).
//!
//! Each particle is a sphere of radius `radius_factor * h`. Two particles of
//! phases that meet by DEM overlap by delta = 2 r - d when closer than 2 r;
//! the force on i is
//!   F_n = (K delta^1.5 - eta v_n delta^0.25) n, never attractive,
//!   F_t = -min(mu |F_n|, m* |v_t| / dt) v_t / |v_t|,
//! with n = (x_i - x_j) / d and v = v_i - v_j split into v_n = v . n and
//! v_t = v - v_n n. j feels exactly the opposite: its own evaluation sees
//! d and v negated, which IEEE arithmetic reproduces bit for bit, so momentum
//! is conserved to round-off while every particle only gathers.
//!
//! The contact is far stiffer than the SPH forces: it is integrated with its
//! own sub-step inside the SPH step, over the particles that have a partner
//! close enough at the start of the step to touch during it (2 r plus what
//! two particles at the top speed close in one step; the step limit
//! `dem_reach` keeps that within h, the reach of the cell list).

use crate::Real;
use crate::case::DemCfg;
use crate::particles::PhaseParticles;
use crate::sph::{Model, Sources};
use rayon::prelude::*;

/// Hertz contact constants.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    /// Centre distance below which two particles touch: 2 r.
    pub reach: Real,
    pub stiffness: Real,
    pub damping: Real,
    pub friction: Real,
}

impl Contact {
    pub fn new(cfg: &DemCfg, h: Real) -> Self {
        Self {
            reach: 2.0 * cfg.radius_factor * h,
            stiffness: cfg.stiffness,
            damping: cfg.damping,
            friction: cfg.friction,
        }
    }

    /// Force on i from j: `d` = x_i - x_j, `u` = v_i - v_j, `m_eff` the
    /// reduced mass, `dt` the contact step (friction never reverses sliding
    /// within one step).
    #[inline]
    pub fn force(&self, d: [Real; 3], u: [Real; 3], m_eff: Real, dt: Real) -> [Real; 3] {
        let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if r2 >= self.reach * self.reach || r2 == 0.0 {
            return [0.0; 3];
        }
        let r = r2.sqrt();
        let n = [d[0] / r, d[1] / r, d[2] / r];
        let delta = self.reach - r;
        let vn = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
        let fn_ = (self.stiffness * delta * delta.sqrt() - self.damping * vn * delta.sqrt().sqrt())
            .max(0.0);
        let ut = [u[0] - vn * n[0], u[1] - vn * n[1], u[2] - vn * n[2]];
        let ut_mag = (ut[0] * ut[0] + ut[1] * ut[1] + ut[2] * ut[2]).sqrt();
        let ft = if ut_mag > 0.0 {
            (self.friction * fn_).min(m_eff * ut_mag / dt) / ut_mag
        } else {
            0.0
        };
        [
            fn_ * n[0] - ft * ut[0],
            fn_ * n[1] - ft * ut[1],
            fn_ * n[2] - ft * ut[2],
        ]
    }

    /// Hertz contact duration of a head-on impact at relative speed `v`:
    /// 2.94 delta_max / v with (2/5) K delta_max^2.5 = m* v^2 / 2.
    pub fn duration(&self, m_eff: Real, v: Real) -> Real {
        3.21 * (m_eff / self.stiffness).powf(0.4) * v.max(1e-9).powf(-0.2)
    }

    /// Oscillation period of a contact held at overlap `delta` (the
    /// linearised Hertz spring 1.5 K delta^0.5).
    pub fn period(&self, m_eff: Real, delta: Real) -> Real {
        if delta <= 0.0 {
            return Real::INFINITY;
        }
        2.0 * std::f64::consts::PI * (m_eff / (1.5 * self.stiffness * delta.sqrt())).sqrt()
    }
}

/// A partner as found: phase, index, periodic shift.
type Found = (usize, usize, [Real; 3]);

/// A contact partner: a local index into the participant arrays and the
/// periodic image shift to subtract from the participant's position.
#[derive(Debug, Clone, Copy)]
struct Partner {
    local: u32,
    shift: [Real; 3],
}

/// Particles with a DEM partner within h, their partners, and the state
/// integrated by the contact sub-steps.
#[derive(Debug, Default)]
pub struct Contacts {
    /// (phase, index) of each participant.
    members: Vec<(u32, u32)>,
    start: Vec<u32>,
    partners: Vec<Partner>,
    /// local[a][i]: the participant index of particle i of phase a, or MAX.
    local: Vec<Vec<u32>>,
    pos: Vec<[Real; 3]>,
    vel: Vec<[Real; 3]>,
    mass: Vec<Real>,
    force: Vec<[Real; 3]>,
    /// Largest relative speed and overlap among the listed pairs.
    pub max_rel_speed: Real,
    pub max_overlap: Real,
}

impl Contacts {
    pub fn len(&self) -> usize {
        self.members.len()
    }
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Lists every particle with a DEM partner that can touch it within the
    /// next `dt`: closer than 2 r plus the distance two particles at the top
    /// speed close in `dt` (at most h, which the `DEM reach` limit keeps
    /// above that), from the current (sorted) arrays and cell lists.
    pub fn build(&mut self, src: &Sources, contact: &Contact, dt: Real) {
        let n_phases = src.fluid.len();
        self.members.clear();
        // Before the lance starts, no pair exists: nothing to look for.
        let meet = |a: usize| {
            !src.fluid[a].is_empty() && src.dem[a].iter().any(|&b| !src.fluid[b].is_empty())
        };
        if !(0..n_phases).any(meet) {
            self.local.clear();
            self.force.clear();
            self.max_rel_speed = 0.0;
            self.max_overlap = 0.0;
            return;
        }
        let mut vmax: Real = 0.0;
        for (a, f) in src.fluid.iter().enumerate() {
            if src.dem[a].is_empty() {
                continue;
            }
            // The speed a particle can reach within the step under its SPH
            // acceleration (buoyancy lifts gas by up to 2 rho_l g / rho_g).
            let top = (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .map(|i| {
                    let (v, a) = (f.vel.get(i), f.acc[i]);
                    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
                        + (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt() * dt
                })
                .reduce(|| 0.0, Real::max);
            vmax = vmax.max(top);
        }
        let list_reach = (contact.reach + 2.0 * vmax * dt).min(src.h2.sqrt());
        self.local.resize(n_phases, Vec::new());
        // Per phase, (particle, partner) in a fixed order: particle, then
        // partner phase, then cell order; and each member's run of it.
        let mut lists: Vec<Vec<(u32, Found)>> = Vec::with_capacity(n_phases);
        let mut runs_of: Vec<std::ops::Range<usize>> = Vec::new();
        for a in 0..n_phases {
            let me = &src.fluid[a];
            let local = &mut self.local[a];
            local.clear();
            local.resize(me.len(), u32::MAX);
            if src.dem[a].is_empty() {
                lists.push(Vec::new());
                continue;
            }
            // Most particles have no partner: only the members allocate.
            let found: Vec<(u32, Found)> = (0..me.len())
                .into_par_iter()
                .with_min_len(512)
                .flat_map_iter(|i| {
                    let q = me.pos.get(i);
                    let cell = src.cells[a].coords(src.grid, i);
                    let mut out = Vec::new();
                    for &b in &src.dem[a] {
                        let (pos, start) = (&src.fluid[b].pos, &src.cells[b].cell_start);
                        src.grid
                            .for_each_within(cell, q, list_reach, start, pos, |j, _, _, sh| {
                                out.push((i as u32, (b, j, sh)));
                            });
                    }
                    out
                })
                .collect();
            for (k, &(i, _)) in found.iter().enumerate() {
                if k == 0 || found[k - 1].0 != i {
                    local[i as usize] = self.members.len() as u32;
                    self.members.push((a as u32, i));
                    runs_of.push(k..k);
                }
                runs_of.last_mut().expect("pushed above").end = k + 1;
            }
            lists.push(found);
        }
        self.start.clear();
        self.partners.clear();
        self.pos.clear();
        self.vel.clear();
        self.mass.clear();
        let (mut vrel2, mut overlap) = (0.0 as Real, 0.0 as Real);
        for (&(a, i), run) in self.members.iter().zip(&runs_of) {
            let (a, i) = (a as usize, i as usize);
            self.start.push(self.partners.len() as u32);
            let me = &src.fluid[a];
            let (p, v) = (me.pos.get(i), me.vel.get(i));
            self.pos.push(p);
            self.vel.push(v);
            self.mass.push(src.phases[a].mass);
            for &(_, (b, j, shift)) in &lists[a][run.clone()] {
                let q = src.fluid[b].pos.get(j);
                let w = src.fluid[b].vel.get(j);
                let u = [v[0] - w[0], v[1] - w[1], v[2] - w[2]];
                vrel2 = vrel2.max(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
                let d = [
                    p[0] - shift[0] - q[0],
                    p[1] - shift[1] - q[1],
                    p[2] - shift[2] - q[2],
                ];
                let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                overlap = overlap.max(contact.reach - r);
                self.partners.push(Partner {
                    local: self.local[b][j],
                    shift,
                });
            }
        }
        self.start.push(self.partners.len() as u32);
        self.force.resize(self.members.len(), [0.0; 3]);
        self.max_rel_speed = vrel2.sqrt();
        self.max_overlap = overlap;
    }

    /// The contact step: a fraction `1 / steps_per_contact` of the shortest of
    /// the Hertz impact duration and the period of the deepest held contact.
    pub fn sub_dt(&self, contact: &Contact, m_eff: Real, steps_per_contact: Real) -> Real {
        let t = contact
            .duration(m_eff, self.max_rel_speed)
            .min(contact.period(m_eff, self.max_overlap));
        t / steps_per_contact
    }

    fn compute_forces(&mut self, contact: &Contact, dt: Real) {
        let (pos, vel, mass, start, partners) = (
            &self.pos,
            &self.vel,
            &self.mass,
            &self.start,
            &self.partners,
        );
        self.force
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(k, out)| {
                let (p, v, m) = (pos[k], vel[k], mass[k]);
                let mut f = [0.0; 3];
                for pt in &partners[start[k] as usize..start[k + 1] as usize] {
                    let l = pt.local as usize;
                    let (q, w) = (pos[l], vel[l]);
                    let d = [
                        p[0] - pt.shift[0] - q[0],
                        p[1] - pt.shift[1] - q[1],
                        p[2] - pt.shift[2] - q[2],
                    ];
                    let u = [v[0] - w[0], v[1] - w[1], v[2] - w[2]];
                    let m_eff = m * mass[l] / (m + mass[l]);
                    let c = contact.force(d, u, m_eff, dt);
                    f = [f[0] + c[0], f[1] + c[1], f[2] + c[2]];
                }
                *out = f;
            });
    }

    /// Advances the participants over `dt` in `n` contact sub-steps; `slow`
    /// gives each one's constant acceleration from everything else during the
    /// sub-steps, and `thesis` picks the thesis' integrator (eqs. 5.1-5.2)
    /// over symplectic Euler. Returns nothing: write back with `store`.
    pub fn integrate(
        &mut self,
        contact: &Contact,
        dt: Real,
        n: usize,
        thesis: bool,
        slow: impl Fn(usize, usize) -> [Real; 3] + Sync,
    ) {
        let h = dt / n as Real;
        let slow_acc: Vec<[Real; 3]> = self
            .members
            .iter()
            .map(|&(a, i)| slow(a as usize, i as usize))
            .collect();
        for _ in 0..n {
            self.compute_forces(contact, h);
            let (pos, vel) = (&mut self.pos, &mut self.vel);
            pos.par_iter_mut()
                .zip(vel.par_iter_mut())
                .zip(self.force.par_iter().zip(&self.mass))
                .zip(&slow_acc)
                .with_min_len(512)
                .for_each(|(((p, v), (f, m)), s)| {
                    for k in 0..3 {
                        let a = s[k] + f[k] / m;
                        if thesis {
                            p[k] += (v[k] + 0.75 * a * h) * h;
                            v[k] += a * h;
                        } else {
                            v[k] += a * h;
                            p[k] += v[k] * h;
                        }
                    }
                });
        }
    }

    /// Writes the participants' positions and velocities back.
    pub fn store(&self, fluid: &mut [PhaseParticles]) {
        for (k, &(a, i)) in self.members.iter().enumerate() {
            let f = &mut fluid[a as usize];
            f.pos.set(i as usize, self.pos[k]);
            f.vel.set(i as usize, self.vel[k]);
        }
    }

    /// Whether particle i of phase a is integrated by the contact sub-steps.
    #[inline]
    pub fn is_member(&self, a: usize, i: usize) -> bool {
        self.local
            .get(a)
            .and_then(|l| l.get(i))
            .is_some_and(|&k| k != u32::MAX)
    }
}

/// Buoyancy of the gas phase `a` (thesis 5.2.5): each gas particle among
/// liquid feels -grad p of the liquid at its position, fitted by weighted
/// least squares (p ~ p0 + G . (x_j - x_i), weights V_j W_ij) to its liquid
/// neighbours: exact for a linear pressure field however one-sided the
/// neighbourhood, and no liquid density or mass ever enters a gas sum.
/// The force -V_i G is faded in with the liquid's kernel coverage S_i =
/// sum V_j W_ij from 0 at S = 0.25 to full at S = 0.5 (half immersed), so a
/// gas particle merely touching the bath is not lifted. Adds the acceleration
/// -G / rho_i to `acc`.
pub fn buoyancy_pass<M: Model>(
    model: &M,
    src: &Sources,
    a: usize,
    liquids: &[usize],
    max_gradient: Real,
    acc: &mut [[Real; 3]],
) {
    let me = &src.fluid[a];
    acc.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, out)| {
            let q = me.pos.get(i);
            let cell = src.cells[a].coords(src.grid, i);
            // Normal equations of the fit, unknowns (p0, Gx, Gy, Gz).
            let mut m = [[0.0 as Real; 4]; 4];
            let mut rhs = [0.0 as Real; 4];
            for &b in liquids {
                let other = &src.fluid[b];
                let mass = src.phases[b].mass;
                let start = &src.cells[b].cell_start;
                src.grid
                    .for_each_within(cell, q, src.h, start, &other.pos, |j, d, r2, _| {
                        let w = mass * other.inv_density[j] * model.density_w(r2);
                        // Offsets from the particle to its neighbour: x_j - x_i = -d.
                        let basis = [1.0, -d[0], -d[1], -d[2]];
                        for (row, bi) in m.iter_mut().zip(basis) {
                            for (c, bj) in row.iter_mut().zip(basis) {
                                *c += w * bi * bj;
                            }
                        }
                        for (c, bi) in rhs.iter_mut().zip(basis) {
                            *c += w * other.pressure[j] * bi;
                        }
                    });
            }
            let coverage = m[0][0];
            let fade = ((coverage - FADE_START) / FADE_WIDTH).clamp(0.0, 1.0);
            if fade == 0.0 {
                return;
            }
            if let Some(x) = solve4(m, rhs) {
                let g = (x[1] * x[1] + x[2] * x[2] + x[3] * x[3]).sqrt();
                let cap = if g > max_gradient {
                    max_gradient / g
                } else {
                    1.0
                };
                let k = -fade * cap * me.inv_density[i];
                out[0] += k * x[1];
                out[1] += k * x[2];
                out[2] += k * x[3];
            }
        });
}

const FADE_START: Real = 0.3;
const FADE_WIDTH: Real = 0.2;

/// Gaussian elimination with partial pivoting; None when the system is
/// singular relative to its scale (neighbours on a plane or a line).
fn solve4(mut m: [[Real; 4]; 4], mut b: [Real; 4]) -> Option<[Real; 4]> {
    let scale = (0..4).map(|i| m[i][i].abs()).fold(0.0, Real::max);
    if scale == 0.0 {
        return None;
    }
    for col in 0..4 {
        let piv = (col..4).max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))?;
        if m[piv][col].abs() < 1e-10 * scale {
            return None;
        }
        m.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..4 {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (x, p) in m[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let mut s = b[row];
        for k in row + 1..4 {
            s -= m[row][k] * x[k];
        }
        x[row] = s / m[row][row];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact() -> Contact {
        Contact {
            reach: 0.025,
            stiffness: 5e5,
            damping: 5.0,
            friction: 0.5,
        }
    }

    #[test]
    fn force_is_repulsive_hertzian_and_antisymmetric() {
        let c = Contact {
            damping: 0.0,
            ..contact()
        };
        let d = [0.02, 0.0, 0.0];
        let f = c.force(d, [0.0; 3], 1e-3, 1e-5);
        let delta: Real = 0.005;
        assert!((f[0] - 5e5 * delta.powf(1.5)).abs() < 1e-9 * f[0]);
        assert_eq!(f[1], 0.0);
        let g = c.force([-0.02, 0.0, 0.0], [0.0; 3], 1e-3, 1e-5);
        assert_eq!(g[0], -f[0]);
        assert_eq!(c.force([0.03, 0.0, 0.0], [0.0; 3], 1e-3, 1e-5), [0.0; 3]);
    }

    #[test]
    fn damping_opposes_approach_and_friction_is_capped_by_coulomb() {
        let c = contact();
        let d = [0.0, 0.0, 0.02];
        let still = c.force(d, [0.0; 3], 1.0, 1.0)[2];
        let approaching = c.force(d, [0.0, 0.0, -1.0], 1.0, 1.0)[2];
        let leaving = c.force(d, [0.0, 0.0, 1.0], 1.0, 1.0)[2];
        assert!(approaching > still && leaving < still);
        // Sliding along x: friction mu |F_n| against it (large reduced mass:
        // the no-reversal cap does not bind).
        let f = c.force(d, [2.0, 0.0, 0.0], 1e3, 1.0);
        assert!((f[0] + 0.5 * f[2]).abs() < 1e-12 * f[2]);
        // A light pair cannot be reversed within one step.
        let f = c.force(d, [2.0, 0.0, 0.0], 1e-6, 1e-3);
        assert!((f[0] + 1e-6 * 2.0 / 1e-3).abs() < 1e-15);
    }

    #[test]
    fn duration_matches_the_hertz_formula() {
        // validation.md: t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5), K = 4/3 E* sqrt(R*).
        let (k, m, v, r): (Real, Real, Real, Real) = (5e5, 3.76e-4, 7.0, 0.0125);
        let e = 3.0 * k / (4.0 * r.sqrt());
        let tc = 2.87 * (m * m / (r * e * e * v)).powf(0.2);
        let c = contact();
        assert!((c.duration(m, v) / tc - 1.0).abs() < 0.01);
    }

    #[test]
    fn least_squares_solve_recovers_a_linear_system() {
        let m = [
            [4.0, 1.0, 0.0, 0.5],
            [1.0, 3.0, 0.2, 0.0],
            [0.0, 0.2, 2.0, 0.1],
            [0.5, 0.0, 0.1, 1.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b = [0, 1, 2, 3].map(|r| (0..4).map(|c| m[r][c] * x[c]).sum::<Real>());
        let got = solve4(m, b).unwrap();
        for k in 0..4 {
            assert!((got[k] - x[k]).abs() < 1e-12);
        }
        assert!(solve4([[0.0; 4]; 4], [1.0; 4]).is_none());
    }
}
