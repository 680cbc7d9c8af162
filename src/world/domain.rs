//! Particles entering and leaving: the sources' new particles, the turning
//! drum's walls, periodic wrapping, and deletion of what left the domain or
//! leaked through a wall (thesis 5.4).

use super::World;
use super::room::Room;
use crate::Real;
use crate::math::dot;
use crate::physics::entrainment::FreeJet;
use crate::vessel::Vessel;
use rayon::prelude::*;

impl World {
    /// Everything between moving the particles and the next evaluation: the
    /// sources' particles of the step just integrated, the walls at the end
    /// of the step, periodic wrapping, deletion and the tracer pulses that
    /// enter in the step.
    pub fn after_move(&mut self, dt: Real) {
        self.emit_sources(self.state.time, dt);
        self.entrain();
        self.move_walls(self.state.time + dt);
        self.wrap_periodic();
        self.work.lost.fill((0, [0.0; 3]));
        let before = self.loss_counts();
        self.delete_outside();
        self.share_losses(&before);
        self.add_tracer_pulses(self.state.time, self.state.time + dt);
    }

    /// Adds the particles the sources seed during the step just integrated,
    /// making room for them in a liquid (`room`); they start at the phase's
    /// rest density. Over several ranks every rank seeds the same particles
    /// among the particles near the exits, gathered
    /// ([`World::emit_over_ranks`]).
    fn emit_sources(&mut self, time: f64, dt: Real) {
        if self.partition.is_some() {
            self.emit_over_ranks(time, dt);
            return;
        }
        let mut batch = std::mem::take(&mut self.work.emitted);
        let starts: Vec<usize> = self.state.fluid.iter().map(|f| f.len()).collect();
        let (setup, case) = (&self.setup, &self.case);
        let (s, work) = (&mut self.state, &self.work);
        seed(
            setup,
            case,
            &mut s.emitters,
            &mut s.fluid,
            &work.cells,
            (time, dt),
            &mut batch,
        );
        self.work.emitted = batch;
        for (a, start) in starts.into_iter().enumerate() {
            self.state.seeded[a] += (self.state.fluid[a].len() - start) as u64;
            self.fit_seeded(a, start);
        }
    }

    /// Phase `a`'s particles from `start` on, just seeded: their derived
    /// arrays, at the phase's rest density.
    pub(super) fn fit_seeded(&mut self, a: usize, start: usize) {
        let f = &mut self.state.fluid[a];
        f.fit_derived(self.setup.continuity);
        for rho in &mut f.density[start..] {
            *rho = self.setup.props[a].rest_density;
        }
    }

    /// Raises the inertia of every lance particle on the last stretch before
    /// the bath to its free jet's entrainment there, its momentum kept
    /// (`crate::physics::entrainment`). Only while it moves away from the
    /// exit (gas coming back up from the bath is no longer the jet); the
    /// inertia never falls, so nothing is sped up.
    fn entrain(&mut self) {
        let stretch = self.setup.numerics.entrainment_stretch * self.case.kernel.h;
        for a in 0..self.state.fluid.len() {
            let rho = self.setup.props[a].rest_density;
            let jets: Vec<FreeJet> = (self.state.emitters.iter())
                .filter(|(b, _)| *b == a)
                .flat_map(|(_, e)| e.free_jets(rho, self.state.bath_level, stretch))
                .collect();
            if jets.is_empty() {
                continue;
            }
            let f = &mut self.state.fluid[a];
            let (pos, vel) = (&f.pos, &f.vel);
            let raised: Vec<Real> = (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .map(|i| {
                    let (p, v) = (pos.get(i), vel.get(i));
                    // The jet whose axis the particle lies closest to in angle.
                    jets.iter()
                        .filter(|j| dot(v, j.axis) > 0.0)
                        .map(|j| (j, j.coordinates(p)))
                        .filter(|&(_, (x, _))| x > 0.0)
                        .min_by(|(_, a), (_, b)| a.1.total_cmp(&b.1))
                        .and_then(|(j, (x, _))| j.inertia(x))
                        .unwrap_or(0.0)
                })
                .collect();
            for (i, &target) in raised.iter().enumerate() {
                let old = f.inertia[i];
                if target > old {
                    let v = f.vel.get(i);
                    f.vel.set(i, v.map(|c| c * old / target));
                    f.inertia[i] = target;
                }
            }
        }
    }

    /// Places a rotating drum at time `t` and re-sorts its particles.
    fn move_walls(&mut self, t: f64) {
        let Vessel::Drum(d) = &self.setup.vessel else {
            return;
        };
        if d.angular_velocity == 0.0 {
            return;
        }
        let (s, work) = (&mut self.state, &mut self.work);
        let b = &mut s.boundary;
        d.rotate(&s.wall_reference, t, &mut b.pos, &mut b.vel);
        work.wall_cells
            .build(&self.setup.grid, &b.pos, &mut work.order);
        b.pos.permute(&work.order, &mut work.scratch);
        b.vel.permute(&work.order, &mut work.scratch);
        let reference = std::mem::take(&mut s.wall_reference);
        s.wall_reference = work.order.iter().map(|&o| reference[o as usize]).collect();
    }

    fn wrap_periodic(&mut self) {
        let d = &self.case.domain;
        for a in 0..3 {
            if !d.is_periodic(a) {
                continue;
            }
            let (lo, len) = (d.min[a], d.max[a] - d.min[a]);
            for f in &mut self.state.fluid {
                let coord = match a {
                    0 => &mut f.pos.x,
                    1 => &mut f.pos.y,
                    _ => &mut f.pos.z,
                };
                for c in coord.iter_mut() {
                    if *c < lo || *c >= lo + len {
                        *c = lo + (*c - lo).rem_euclid(len);
                    }
                }
            }
        }
    }

    /// Deletes particles that left the domain box (thesis 5.4) or leaked
    /// through a wall, counted per phase.
    pub(super) fn delete_outside(&mut self) {
        let d = &self.case.domain;
        let periodic = [0, 1, 2].map(|a| d.is_periodic(a));
        let leaks = self.setup.vessel.leak_test(self.setup.leak_depth);
        let open_top = self.setup.vessel.open_top();
        let s = &mut self.state;
        for (a, f) in s.fluid.iter_mut().enumerate() {
            // Above the still level, with no liquid over it (no added mass).
            let degas_level = (self.case.phases[a].degas)
                .then_some(s.bath_level)
                .flatten();
            let degassed =
                |i: usize| degas_level.is_some_and(|l| f.pos.z[i] > l && f.added_mass[i] == 0.0);
            // NaN positions are kept so that the stability check reports them.
            let inside = |i: usize| {
                let p = f.pos.get(i);
                (0..3).all(|k| periodic[k] || !(p[k] < d.min[k] || p[k] > d.max[k])) && !degassed(i)
            };
            let leaked = |i: usize| leaks(f.pos.get(i));
            // Most steps delete nothing: look before allocating the mask.
            if (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .all(|i| inside(i) && !leaked(i))
            {
                continue;
            }
            let keep: Vec<bool> = (0..f.len()).map(|i| inside(i) && !leaked(i)).collect();
            let through_wall = (0..f.len()).filter(|&i| leaked(i)).count();
            let gone = keep.iter().filter(|k| !**k).count();
            // A degassing gas may leave by the hundred in one step: not a
            // sudden loss for the stability check.
            let flung = |i: usize| !keep[i] && !degassed(i);
            let first = (0..f.len())
                .find(|&i| flung(i))
                .map_or([0.0; 3], |i| f.pos.get(i));
            self.work.lost[a] = ((0..f.len()).filter(|&i| flung(i)).count() as u64, first);
            let expected =
                |i: usize| (open_top && f.pos.z[i] > d.max[2] || degassed(i)) && !leaked(i);
            for i in (0..f.len()).filter(|&i| !keep[i] && !expected(i)) {
                s.unexpected[a] += 1;
                self.work.last_unexpected[a] = f.pos.get(i);
            }
            f.retain(&keep);
            if let Some(p) = &mut self.partition {
                p.retain(a, &keep);
            }
            s.deleted[a] += gone as u64;
            s.leaked[a] += through_wall as u64;
        }
    }
}

/// Runs every emitter of `emitters` over the step `(time, dt)` among the
/// particles `fluid` with their cell lists of the step's start `cells`,
/// appending what it seeds to its phase; `batch` is scratch.
pub(super) fn seed(
    setup: &super::Setup,
    case: &crate::case::Case,
    emitters: &mut [(usize, crate::sources::Emitter)],
    fluid: &mut [crate::particles::PhaseParticles],
    cells: &[crate::neighbors::CellList],
    (time, dt): (f64, Real),
    batch: &mut Vec<([Real; 3], [Real; 3])>,
) {
    let leaks = setup.vessel.leak_test(setup.leak_depth);
    for (a, e) in emitters {
        let mut room = Room {
            grid: &setup.grid,
            cells,
            fluid,
            gas: *a,
            partners: &setup.interactions.dem[*a],
            reach: setup.contact.as_ref().map_or(0.0, |c| c.reach),
            search: case.kernel.h,
            clear: 0.5 * case.phases[*a].spacing,
            leaks: &leaks,
        };
        batch.clear();
        e.emit(time, dt, batch, |seeds, nozzles| room.place(seeds, nozzles));
    }
}
