//! Weakly compressible SPH: Wendland C2 kernel; density from the continuity
//! equation with delta-SPH diffusion, advanced at mid-step positions and
//! half-step velocities; Tait (or linear) equation of state; the symmetric
//! pressure gradient, Morris viscosity, Monaghan artificial viscosity;
//! curvature CSF; kick-drift-kick leapfrog, whose kick and drift the DEM
//! sub-steps use too.

use super::TimeScheme;
use crate::Real;
use crate::case::{Case, Slip};
use crate::particles::PhaseParticles;
use crate::passes::forces::ForceParams;
use crate::passes::rates::rate_pass;
use crate::physics::eos::Eos;
use crate::physics::kernels::Poly6;
use crate::physics::numerics::Numerics;
use crate::physics::pair::WcsphPairs;
use crate::world::{Discretisation, Instability, World};
use std::time::Instant;

pub struct Wcsph {
    pairs: WcsphPairs,
    force: ForceParams,
    surface_threshold: Real,
    density_floor: Real,
    clamp: bool,
    hydrostatic_split: bool,
}

/// The leapfrog's kick: v += h a.
#[inline(always)]
pub fn kick(v: &mut [Real; 3], a: [Real; 3], h: Real) {
    for k in 0..3 {
        v[k] += h * a[k];
    }
}

/// The leapfrog's drift: x += h v.
#[inline(always)]
pub fn drift(x: &mut [Real; 3], v: &[Real; 3], h: Real) {
    for k in 0..3 {
        x[k] += v[k] * h;
    }
}

/// A DEM sub-step of `h`: kick, then drift (symplectic Euler).
#[inline(always)]
fn kick_drift(x: &mut [Real; 3], v: &mut [Real; 3], a: [Real; 3], h: Real) {
    kick(v, a, h);
    drift(x, v, h);
}

impl Wcsph {
    pub fn new(case: &Case, numerics: &Numerics) -> Self {
        let h = case.kernel.h;
        let s = &case.simulation;
        Self {
            pairs: WcsphPairs::new(h, numerics.viscous_guard, s.alpha(), s.density_diffusion),
            force: ForceParams {
                gravity: s.gravity,
                colour: Poly6::new(h),
                need_colour: true,
                curvature_csf: true,
                free_slip: case.boundary.slip == Slip::FreeSlip,
                no_slip_cap: numerics.no_slip_ratio_cap,
            },
            surface_threshold: numerics.surface_threshold_wcsph,
            density_floor: numerics.density_floor,
            clamp: s.clamp_negative_pressure,
            hydrostatic_split: s.hydrostatic_split,
        }
    }
}

/// Pressure from density by `eos`, and the pair loops' per-particle terms.
fn update_pressure(f: &mut PhaseParticles, eos: &Eos, clamp: bool) {
    for i in 0..f.len() {
        (f.pressure[i], f.inv_density[i], f.pressure_term[i]) = eos.state(f.density[i], clamp);
    }
}

impl TimeScheme for Wcsph {
    fn discretisation(&self) -> Discretisation<'_> {
        Discretisation {
            pairs: &self.pairs,
            normalise_density: true,
            surface_threshold: self.surface_threshold,
            continuity: true,
            hydrostatic_split: self.hydrostatic_split,
        }
    }

    fn step(&self, w: &mut World) -> Result<(), Box<Instability>> {
        // The limits at the last good state, once: the diagnosis reuses them.
        let limits = w.limits();
        let dt = w.dt_within(&limits);
        w.state.dt = dt;
        let t0 = Instant::now();
        // Opening half kick; the closing one follows the force evaluation.
        w.kick(0.5 * dt, kick);
        // Particles a DEM partner can touch within the step take contact
        // sub-steps under the contact forces alone (the kicks apply the SPH
        // acceleration); everything else drifts.
        let t_dem = Instant::now();
        w.list_contacts(dt);
        let dem = t_dem.elapsed();
        w.advance_free(|x, v, _| drift(x, v, dt));
        let t_dem = Instant::now();
        w.substep_contacts(dt, |_, _, _| [0.0; 3], kick_drift);
        let dem = dem + t_dem.elapsed();
        w.timers.dem += dem;
        w.after_move(dt);
        w.timers.integration += t0.elapsed() - dem;
        self.evaluate(w, dt);
        let t1 = Instant::now();
        w.kick(0.5 * dt, kick);
        w.timers.integration += t1.elapsed();
        w.end_step(dt, &limits)
    }

    /// Every rate from the same densities, then every update (at dt = 0,
    /// the start, the pass only gathers the normals), then the forces and
    /// buoyancy.
    fn evaluate(&self, w: &mut World, dt: Real) {
        let t0 = Instant::now();
        // Over several ranks: the particles that moved to another's slab go
        // there, and each rank receives its halo, before the search.
        w.exchange_particles();
        w.sort_by_cells();
        let t1 = Instant::now();
        let mut pairs = 0;
        for a in 0..w.state.fluid.len() {
            let mut drho = std::mem::take(&mut w.state.fluid[a].drho);
            let mut normal = std::mem::take(&mut w.state.fluid[a].normal);
            pairs += rate_pass(
                &self.pairs,
                &w.sets(),
                a,
                w.case.simulation.gravity,
                dt,
                &mut drho,
                &mut normal,
            );
            w.state.fluid[a].drho = drho;
            w.state.fluid[a].normal = normal;
        }
        for (f, props) in w.state.fluid.iter_mut().zip(&w.setup.props) {
            let floor = self.density_floor * props.rest_density;
            for (rho, dr) in f.density.iter_mut().zip(&f.drho) {
                *rho = (*rho + dt * dr).max(floor);
            }
            update_pressure(f, &props.eos, self.clamp);
        }
        // The halo's new densities and pressures from their owners.
        w.refresh_halo();
        w.split_hydrostatic();
        let t2 = Instant::now();
        if self.force.curvature_csf {
            w.surface_curvature(&self.pairs);
        }
        let fp = ForceParams {
            need_colour: w.work.need_colour,
            ..self.force
        };
        pairs += w.forces(&self.pairs, &fp);
        w.restore_hydrostatic();
        // Buoyancy reads the liquids' halo too.
        w.buoyancy(&self.pairs);
        w.drag(&self.pairs, dt);
        w.mix_tracers(&self.pairs, dt);
        w.drop_halo();
        w.divide_by_inertia();
        w.state.pair_count += pairs;
        w.timers.neighbours += t1 - t0;
        w.timers.density += t2 - t1;
        w.timers.forces += t2.elapsed();
    }
}
