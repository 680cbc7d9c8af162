//! Moving particles: the integrator's loops over every particle, the DEM
//! contact list and its sub-steps, the neighbour search that sorts the
//! particles into their cells, the buoyancy and drag passes, and the
//! tracer's mixing.

use super::World;
use crate::Real;
use crate::particles::{self, PhaseParticles};
use crate::passes::buoyancy::{Lift, Release, buoyancy_pass, release_pass};
use crate::passes::contacts::top_speed;
use crate::passes::drag::{drag_pass, reaction_pass};
use crate::passes::forces::{ForceParams, force_pass};
use crate::passes::surface::{curvature_pass, outermost_pass};
use crate::passes::tracer::{diffusion_pass, diffusivity_pass};
use crate::physics::buoyancy::{Immersion, hand_over};
use crate::physics::drag::BubbleDrag;
use crate::physics::pair::PairTerms;
use crate::physics::tracer::EddyDiffusion;

impl World {
    /// v += h a, every fluid particle (a leapfrog kick).
    pub fn kick(&mut self, h: Real, kick: impl Fn(&mut [Real; 3], [Real; 3], Real) + Sync) {
        for f in &mut self.state.fluid {
            f.for_each_state(|_, _, v, a| kick(v, a, h));
        }
    }

    /// `advance(x, v, a)` for every fluid particle the DEM sub-steps do not
    /// move.
    pub fn advance_free(
        &mut self,
        advance: impl Fn(&mut [Real; 3], &mut [Real; 3], [Real; 3]) + Sync,
    ) {
        let contacts = &self.work.contacts;
        for (a, f) in self.state.fluid.iter_mut().enumerate() {
            f.for_each_state(|i, x, v, acc| {
                if !contacts.is_member(a, i) {
                    advance(x, v, acc);
                }
            });
        }
    }

    /// Lists the particles with a DEM partner in reach this step, from the
    /// arrays and cell lists the last evaluation sorted (over several
    /// ranks, with the halo again: the partners across a cut).
    pub fn list_contacts(&mut self, dt: Real) {
        if self.setup.contact.is_none() {
            return;
        }
        self.bring_halo();
        let top = self.max_over_ranks(top_speed(&self.sets(), dt));
        let mut contacts = std::mem::take(&mut self.work.contacts);
        let contact = self.setup.contact.as_ref().expect("checked above");
        contacts.build(&self.sets(), contact, top, dt);
        self.work.contacts = contacts;
        self.link_contacts();
    }

    /// Moves the contact list's particles over `dt` in contact sub-steps of
    /// the scheme's integrator `advance(x, v, a, h)`, each under its
    /// constant acceleration `slow(phase, particle)` from everything else
    /// and the contact forces; then the halo the list needed goes.
    pub fn substep_contacts(
        &mut self,
        dt: Real,
        slow: impl Fn(&[PhaseParticles], usize, usize) -> [Real; 3] + Sync,
        advance: impl Fn(&mut [Real; 3], &mut [Real; 3], [Real; 3], Real) + Sync,
    ) {
        self.state.dem_substeps = 0;
        let Some(contact) = &self.setup.contact else {
            return;
        };
        let mut contacts = std::mem::take(&mut self.work.contacts);
        // Every rank takes as many sub-steps, exchanging at each.
        if self.any_over_ranks(!contacts.is_empty()) {
            [contacts.max_rel_speed, contacts.max_overlap] =
                self.maxima_over_ranks([contacts.max_rel_speed, contacts.max_overlap]);
            let sub = contacts.sub_dt(contact, self.case.dem.steps_per_contact);
            let n = ((dt / sub).ceil() as usize).max(1);
            let fluid = &self.state.fluid;
            contacts.integrate(
                contact,
                dt,
                n,
                |a, i| slow(fluid, a, i),
                advance,
                |pos, vel| self.sync_contacts(pos, vel),
            );
            contacts.store(&mut self.state.fluid);
            self.state.dem_substeps = n;
        }
        self.work.contacts = contacts;
        self.drop_halo();
    }

    /// Every phase's accelerations (and surface flags) by its own search
    /// (`passes::forces::force_pass`); the pairs evaluated.
    pub fn forces(&mut self, model: &impl PairTerms, fp: &ForceParams) -> u64 {
        let mut pairs = 0;
        for a in 0..self.state.fluid.len() {
            let mut acc = std::mem::take(&mut self.state.fluid[a].acc);
            let mut surface = std::mem::take(&mut self.state.fluid[a].surface);
            pairs += force_pass(model, &self.sets(), a, fp, &mut acc, &mut surface);
            self.state.fluid[a].acc = acc;
            self.state.fluid[a].surface = surface;
        }
        pairs
    }

    /// The curvature CSF's surface pass (`crate::passes::surface`): each
    /// phase with surface tension marks its outermost particles, then fits
    /// the surface's curvature through them and the area each stands for;
    /// the halo copies take their owners' flags before the fit and their
    /// kappa a after it.
    pub fn surface_curvature(&mut self, model: &impl PairTerms) {
        for a in 0..self.state.fluid.len() {
            if self.setup.props[a].surface_tension <= 0.0 {
                continue;
            }
            let n = self.state.fluid[a].len();
            let mut outermost = std::mem::take(&mut self.work.outermost);
            outermost.clear();
            outermost.resize(n, false);
            let nu = &self.setup.numerics;
            let (depth, width) = (nu.outermost_depth, nu.outermost_width);
            let bound = nu.curvature_bound / self.case.kernel.h;
            outermost_pass(&self.sets(), a, depth, width, &mut outermost);
            self.refresh_copies(a, &mut outermost);
            let mut kappa_area = std::mem::take(&mut self.state.fluid[a].curvature_area);
            kappa_area.resize(n, Real::NAN);
            curvature_pass(model, &self.sets(), a, &outermost, bound, &mut kappa_area);
            self.refresh_copies(a, &mut kappa_area);
            self.state.fluid[a].curvature_area = kappa_area;
            self.work.outermost = outermost;
        }
    }

    /// The neighbour search: each phase's cell list, its particle arrays
    /// sorted into it.
    pub fn sort_by_cells(&mut self) {
        let (grid, work) = (&self.setup.grid, &mut self.work);
        for (a, f) in self.state.fluid.iter_mut().enumerate() {
            work.cells[a].build(grid, &f.pos, &mut work.order);
            f.pos.permute(&work.order, &mut work.scratch);
            f.vel.permute(&work.order, &mut work.scratch);
            particles::permute(&mut f.density, &work.order, &mut work.scratch);
            // The continuity pass reads the neighbours' 1/rho before the
            // pressure update refreshes it: it must follow the new order.
            particles::permute(&mut f.inv_density, &work.order, &mut work.scratch);
            particles::permute(&mut f.inertia, &work.order, &mut work.scratch);
            particles::permute(&mut f.added_mass, &work.order, &mut work.scratch);
            if let Some(t) = &mut f.tracer {
                particles::permute(t, &work.order, &mut work.scratch);
            }
            f.fit_derived(self.setup.continuity);
        }
        self.mark_halo();
    }

    /// The immersion table of the scheme's density kernel, built the first
    /// time; put back in `work.immersion` after use.
    fn take_immersion(&mut self, model: &impl PairTerms) -> Immersion {
        let h = self.case.kernel.h;
        self.work
            .immersion
            .take()
            .unwrap_or_else(|| Immersion::new(h, |r2| model.density_w(r2)))
    }

    /// Adds the buoyancy of every gas phase among the liquids the
    /// interaction table lifts it by, with the scheme's density kernel, and
    /// sets each gas particle's added mass.
    pub fn buoyancy(&mut self, model: &impl PairTerms) {
        let immersion = self.take_immersion(model);
        let c_a = self.setup.numerics.added_mass_coefficient;
        for a in 0..self.state.fluid.len() {
            let liquids = &self.setup.interactions.buoyancy[a];
            if liquids.is_empty() {
                continue;
            }
            let rho_l = liquids
                .iter()
                .map(|&b| self.setup.props[b].rest_density)
                .fold(0.0, Real::max);
            let lift = Lift {
                immersion: &immersion,
                spacing: self.case.phases[a].spacing,
                added_mass_density: c_a * rho_l,
            };
            let n = self.state.fluid[a].len();
            let mut scratch = std::mem::take(&mut self.work.buoyancy);
            let f = &mut self.state.fluid[a];
            scratch.old.clone_from(&f.added_mass);
            let (mut acc, mut added) = (
                std::mem::take(&mut f.acc),
                std::mem::take(&mut f.added_mass),
            );
            let coverage = &mut scratch.coverage;
            coverage.clear();
            coverage.resize(n, 0.0);
            buoyancy_pass(
                model,
                &self.sets(),
                a,
                liquids,
                &lift,
                &mut acc,
                &mut added,
                coverage,
            );
            let mass = self.setup.props[a].mass;
            let f = &mut self.state.fluid[a];
            let released = &mut scratch.released;
            released.clear();
            let cell_of = &self.work.cells[a].cell_of;
            let copies = self.work.halo.get(a);
            for i in 0..n {
                // A copy's owner hands over its momentum.
                if copies.is_some_and(|c| c[i]) {
                    continue;
                }
                let (before, now) = (f.inertia[i] + scratch.old[i], f.inertia[i] + added[i]);
                if before != now {
                    let (v, left) = hand_over(before, now, f.vel.get(i));
                    f.vel.set(i, v);
                    let momentum = left.map(|c| mass * c);
                    if momentum != [0.0; 3] && scratch.coverage[i] > 0.0 {
                        released.push(Release {
                            cell: cell_of[i],
                            pos: f.pos.get(i),
                            coverage: scratch.coverage[i],
                            momentum,
                        });
                    }
                }
            }
            (f.acc, f.added_mass) = (acc, added);
            // Over several ranks every rank's, in one process's order; each
            // rank hands them to its liquid particles, copies too.
            let released = self.released_over_ranks(std::mem::take(&mut scratch.released));
            if !released.is_empty() {
                for b in self.setup.interactions.buoyancy[a].clone() {
                    let dv = &mut scratch.dv;
                    dv.clear();
                    dv.resize(self.state.fluid[b].len(), [0.0; 3]);
                    release_pass(model, &self.sets(), b, &released, dv);
                    let liquid = &mut self.state.fluid[b];
                    for (j, d) in dv.iter().enumerate() {
                        let v = liquid.vel.get(j);
                        liquid.vel.set(j, [0, 1, 2].map(|c| v[c] + d[c]));
                    }
                }
            }
            scratch.released = released;
            self.work.buoyancy = scratch;
        }
        self.work.immersion = Some(immersion);
    }

    /// The drag between each gas dispersed in liquids and those liquids
    /// (the interaction table's `drag`), with the scheme's density kernel:
    /// on the bubbles, then the reaction on the liquids; `dt` the step just
    /// taken (0 at the start). After `buoyancy`, whose immersion table and
    /// added mass it reads.
    pub fn drag(&mut self, model: &impl PairTerms, dt: Real) {
        let immersion = self.take_immersion(model);
        let cd = self.setup.numerics.bubble_drag_coefficient;
        for a in 0..self.state.fluid.len() {
            let liquids = self.setup.interactions.drag[a].clone();
            // Over several ranks, a rank without bubbles still exchanges.
            if liquids.is_empty() || !self.any_over_ranks(!self.state.fluid[a].is_empty()) {
                continue;
            }
            let rho_l = liquids
                .iter()
                .map(|&b| self.setup.props[b].rest_density)
                .fold(0.0, Real::max);
            let props = &self.setup.props[a];
            let law = BubbleDrag::new(props.mass / props.rest_density, rho_l, cd);
            let n = self.state.fluid[a].len();
            let mut scratch = std::mem::take(&mut self.work.drag);
            scratch.force.clear();
            scratch.force.resize(n, [0.0; 3]);
            scratch.coverage.clear();
            scratch.coverage.resize(n, 0.0);
            let mut acc = std::mem::take(&mut self.state.fluid[a].acc);
            let spacing = self.case.phases[a].spacing;
            drag_pass(
                model,
                &self.sets(),
                a,
                &liquids,
                (&law, &immersion, spacing),
                dt,
                &mut acc,
                &mut scratch.force,
                &mut scratch.coverage,
            );
            self.state.fluid[a].acc = acc;
            // The liquid's reaction reads the bubbles' copies too.
            self.refresh_copies(a, &mut scratch.force);
            self.refresh_copies(a, &mut scratch.coverage);
            for b in liquids {
                let mut acc = std::mem::take(&mut self.state.fluid[b].acc);
                reaction_pass(
                    model,
                    &self.sets(),
                    b,
                    a,
                    &scratch.force,
                    &scratch.coverage,
                    &mut acc,
                );
                self.state.fluid[b].acc = acc;
            }
            self.work.drag = scratch;
        }
        self.work.immersion = Some(immersion);
    }

    /// Sets the tracer of the particles inside each `[[tracer]]` box whose
    /// pulse enters after `from` and by `to` (s) to its value.
    pub fn add_tracer_pulses(&mut self, from: f64, to: f64) {
        for t in self
            .case
            .tracers
            .iter()
            .filter(|t| t.time > from && t.time <= to)
        {
            let a = self.case.phase_index(&t.phase).expect("checked phase name");
            let f = &mut self.state.fluid[a];
            let tracer = f
                .tracer
                .as_mut()
                .expect("a phase with a [[tracer]] carries one");
            for (i, c) in tracer.iter_mut().enumerate() {
                if t.contains(f.pos.get(i)) {
                    *c = t.value;
                }
            }
        }
    }

    /// Mixes each phase's tracer over the step `dt` by its eddy diffusion
    /// (`crate::physics::tracer`), from the velocities of this evaluation.
    pub fn mix_tracers(&mut self, model: &impl PairTerms, dt: Real) {
        if dt <= 0.0 {
            return;
        }
        for a in 0..self.state.fluid.len() {
            let Some(mut tracer) = self.state.fluid[a].tracer.take() else {
                continue;
            };
            let law = EddyDiffusion::new(
                self.setup.numerics.smagorinsky_constant,
                self.case.phases[a].spacing,
                self.setup.numerics.turbulent_schmidt,
            );
            let mut scratch = std::mem::take(&mut self.work.tracer);
            scratch.diffusivity.clear();
            scratch.diffusivity.resize(tracer.len(), 0.0);
            scratch.rate.clear();
            scratch.rate.resize(tracer.len(), 0.0);
            diffusivity_pass(model, &self.sets(), a, &law, &mut scratch.diffusivity);
            self.refresh_copies(a, &mut scratch.diffusivity);
            diffusion_pass(
                model,
                &self.sets(),
                a,
                (&tracer, &scratch.diffusivity),
                &mut scratch.rate,
            );
            for (c, r) in tracer.iter_mut().zip(&scratch.rate) {
                *c += dt * r;
            }
            self.state.fluid[a].tracer = Some(tracer);
            self.work.tracer = scratch;
        }
    }

    /// Turns every force per unit own mass into the acceleration of the
    /// particle's inertia (the gas a jet particle has entrained, the
    /// liquid a gas particle drags); the last thing an evaluation does.
    pub fn divide_by_inertia(&mut self) {
        for f in &mut self.state.fluid {
            for (a, (&inertia, &added)) in f.acc.iter_mut().zip(f.inertia.iter().zip(&f.added_mass))
            {
                let m = inertia + added;
                if m != 1.0 {
                    *a = a.map(|c| c / m);
                }
            }
        }
    }
}
