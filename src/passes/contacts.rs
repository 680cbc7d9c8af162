//! The DEM interface's contact list and sub-steps. The contact is far
//! stiffer than the SPH forces: it is integrated with its own sub-step
//! inside the SPH step, over the particles that have a partner close enough
//! at the start of the step to touch during it (2 r plus what two
//! particles at the top speed close in one step; the step limit `dem_reach`
//! keeps that within h, the reach of the cell list). The law is
//! `crate::physics::contact`; the integrator is the scheme's.

use super::ParticleSets;
use crate::Real;
use crate::particles::PhaseParticles;
use crate::physics::contact::ContactLaws;
use rayon::prelude::*;

/// A partner as found: phase, index, periodic shift.
type Found = (usize, usize, [Real; 3]);

/// A contact partner: a local index into the participant arrays and the
/// periodic image shift to subtract from the participant's position.
#[derive(Debug, Clone, Copy)]
struct Partner {
    local: u32,
    shift: [Real; 3],
}

/// The fastest a particle of a phase with DEM partners can move within a
/// step `dt` under its SPH acceleration (a halo copy's is its owner's to
/// tell: the largest over the ranks is one process's).
pub fn top_speed(src: &ParticleSets, dt: Real) -> Real {
    let mut vmax: Real = 0.0;
    for (a, f) in src.fluid.iter().enumerate() {
        if src.interactions.dem[a].is_empty() {
            continue;
        }
        let top = (0..f.len())
            .into_par_iter()
            .with_min_len(4096)
            .map(|i| {
                if src.is_copy(a, i) {
                    return 0.0;
                }
                let (v, a) = (f.vel.get(i), f.acc[i]);
                (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
                    + (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt() * dt
            })
            .reduce(|| 0.0, Real::max);
        vmax = vmax.max(top);
    }
    vmax
}

/// Particles with a DEM partner within h, their partners, and the state
/// integrated by the contact sub-steps.
#[derive(Debug, Default)]
pub struct Contacts {
    /// (phase, index) of each participant.
    members: Vec<(u32, u32)>,
    /// Per participant: a halo copy, moved by its owner (over several
    /// ranks, `integrate`'s `sync`).
    copy: Vec<bool>,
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
    /// next `dt`: closer than 2 r plus the distance two particles at `top`
    /// speed ([`top_speed`]) close in `dt` (at most h, which the `DEM
    /// reach` limit keeps above that), from the current (sorted) arrays
    /// and cell lists.
    pub fn build(&mut self, src: &ParticleSets, contact: &ContactLaws, top: Real, dt: Real) {
        let n_phases = src.fluid.len();
        self.members.clear();
        self.copy.clear();
        // Before the lance starts, no pair exists: nothing to look for.
        let meet = |a: usize| {
            !src.fluid[a].is_empty()
                && src.interactions.dem[a]
                    .iter()
                    .any(|&b| !src.fluid[b].is_empty())
        };
        if !(0..n_phases).any(meet) {
            self.local.clear();
            self.force.clear();
            self.max_rel_speed = 0.0;
            self.max_overlap = 0.0;
            return;
        }
        let list_reach = (contact.reach + 2.0 * top * dt).min(src.h2.sqrt());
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
            if src.interactions.dem[a].is_empty() {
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
                    for &b in &src.interactions.dem[a] {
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
                    self.copy.push(src.is_copy(a, i as usize));
                    runs_of.push(k..k);
                }
                runs_of.last_mut().expect("pushed above").end = k + 1;
            }
            lists.push(found);
        }
        self.gather_partners(src, contact, &lists, &runs_of);
    }

    /// The participants' state and their partners, each member's run of
    /// `lists[phase]` in `runs_of`, and the largest relative speed and
    /// overlap among them.
    fn gather_partners(
        &mut self,
        src: &ParticleSets,
        contact: &ContactLaws,
        lists: &[Vec<(u32, Found)>],
        runs_of: &[std::ops::Range<usize>],
    ) {
        self.start.clear();
        self.partners.clear();
        self.pos.clear();
        self.vel.clear();
        self.mass.clear();
        let (mut vrel2, mut overlap) = (0.0 as Real, 0.0 as Real);
        for (&(a, i), run) in self.members.iter().zip(runs_of) {
            let (a, i) = (a as usize, i as usize);
            self.start.push(self.partners.len() as u32);
            let me = &src.fluid[a];
            let (p, v) = (me.pos.get(i), me.vel.get(i));
            self.pos.push(p);
            self.vel.push(v);
            self.mass
                .push(src.phases[a].mass * (me.inertia[i] + me.added_mass[i]));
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
    pub fn sub_dt(&self, contact: &ContactLaws, steps_per_contact: Real) -> Real {
        let t = contact
            .shortest_duration(self.max_rel_speed)
            .min(contact.shortest_period(self.max_overlap));
        t / steps_per_contact
    }

    fn compute_forces(&mut self, contact: &ContactLaws, dt: Real) {
        let (copy, members, pos, vel, mass, start, partners) = (
            &self.copy,
            &self.members,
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
                if copy[k] {
                    *out = [0.0; 3];
                    return;
                }
                let (p, v, m) = (pos[k], vel[k], mass[k]);
                let a = members[k].0 as usize;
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
                    let law = contact.between(a, members[l].0 as usize);
                    let c = law.force(d, u, m_eff, dt);
                    f = [f[0] + c[0], f[1] + c[1], f[2] + c[2]];
                }
                *out = f;
            });
    }

    /// Advances the participants over `dt` in `n` contact sub-steps of the
    /// scheme's own integrator `advance(x, v, a, h)`; `slow` gives each
    /// one's constant acceleration from everything else during the
    /// sub-steps; `sync` then gives the halo copies among the participants
    /// their owners' new positions and velocities. Returns nothing: write
    /// back with `store`.
    pub fn integrate(
        &mut self,
        contact: &ContactLaws,
        dt: Real,
        n: usize,
        slow: impl Fn(usize, usize) -> [Real; 3] + Sync,
        advance: impl Fn(&mut [Real; 3], &mut [Real; 3], [Real; 3], Real) + Sync,
        mut sync: impl FnMut(&mut [[Real; 3]], &mut [[Real; 3]]),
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
                    let a = [0, 1, 2].map(|k| s[k] + f[k] / m);
                    advance(p, v, a, h);
                });
            sync(&mut self.pos, &mut self.vel);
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
        self.participant(a, i).is_some()
    }

    /// The participant index of particle i of phase a, if it is one.
    #[inline]
    pub fn participant(&self, a: usize, i: usize) -> Option<u32> {
        self.local
            .get(a)
            .and_then(|l| l.get(i))
            .copied()
            .filter(|&k| k != u32::MAX)
    }
}
