//! The thesis scheme, as written (Young 2016, sections 2 and 5.2): Mueller's
//! kernels, density by summation (eq. 2.11), p = k (rho - rho0) or Tait,
//! pressure (eq. 2.13) and viscosity (eq. 2.14) forces, CSF surface tension
//! by its eq. 2.20, and its integrator x += (v + 0.75 a dt) dt, v += a dt
//! (eqs. 5.1-5.2), which the DEM sub-steps use too.

use super::TimeScheme;
use crate::Real;
use crate::case::{Case, Slip};
use crate::neighbors::{CellList, HitStore};
use crate::passes::density::{Clamps, DensityOut, density_layer};
use crate::passes::forces::{ForceParams, force_layer};
use crate::physics::kernels::Poly6;
use crate::physics::numerics::Numerics;
use crate::physics::pair::ThesisPairs;
use crate::world::{Discretisation, Instability, World};
use std::time::{Duration, Instant};

pub struct Thesis {
    pairs: ThesisPairs,
    force: ForceParams,
    surface_threshold: Real,
    clamps: Clamps,
}

/// Thesis eqs. 5.1-5.2 over a step `dt` under acceleration `a`.
#[inline(always)]
pub fn advance(x: &mut [Real; 3], v: &mut [Real; 3], a: [Real; 3], dt: Real) {
    for k in 0..3 {
        x[k] += (v[k] + 0.75 * a[k] * dt) * dt;
        v[k] += a[k] * dt;
    }
}

impl Thesis {
    pub fn new(case: &Case, numerics: &Numerics) -> Self {
        let h = case.kernel.h;
        Self {
            pairs: ThesisPairs::new(h, case.simulation.alpha(), numerics.viscous_guard),
            force: ForceParams {
                gravity: case.simulation.gravity,
                colour: Poly6::new(h),
                need_colour: true,
                curvature_csf: false,
                free_slip: case.boundary.slip == Slip::FreeSlip,
                no_slip_cap: numerics.no_slip_ratio_cap,
            },
            surface_threshold: numerics.surface_threshold_thesis,
            clamps: Clamps {
                pressure: case.simulation.clamp_negative_pressure,
                density: case.simulation.clamp_density,
            },
        }
    }
}

impl TimeScheme for Thesis {
    fn discretisation(&self) -> Discretisation<'_> {
        Discretisation {
            pairs: &self.pairs,
            normalise_density: false,
            surface_threshold: self.surface_threshold,
            continuity: false,
            hydrostatic_split: false,
        }
    }

    fn step(&self, w: &mut World) -> Result<(), Box<Instability>> {
        // The limits at the last good state, once: the diagnosis reuses them.
        let limits = w.limits();
        let dt = w.dt_within(&limits);
        w.state.dt = dt;
        let t0 = Instant::now();
        // Particles a DEM partner can touch within the step take contact
        // sub-steps, the SPH acceleration held constant in every one;
        // everything else takes one step.
        w.list_contacts(dt);
        let dem = t0.elapsed();
        w.advance_free(|x, v, a| advance(x, v, a, dt));
        let t_dem = Instant::now();
        w.substep_contacts(dt, |fluid, a, i| fluid[a].acc[i], advance);
        let dem = dem + t_dem.elapsed();
        w.timers.dem += dem;
        w.after_move(dt);
        w.timers.integration += t0.elapsed() - dem;
        self.evaluate(w, dt);
        w.end_step(dt, &limits)
    }

    /// Density and forces at the same positions, in one sweep over the
    /// z-layers of cells: layer s's density (its hit lists kept), then layer
    /// s - 1's forces, whose neighbours lie in layers s - 2 to s, all summed
    /// by then. The force pass searches nothing, and only two layers' lists
    /// are held. Then buoyancy.
    fn evaluate(&self, w: &mut World, dt: Real) {
        let t0 = Instant::now();
        // Over several ranks: migration and the halo, before the search.
        w.exchange_particles();
        w.sort_by_cells();
        w.timers.neighbours += t0.elapsed();
        let fp = ForceParams {
            need_colour: w.work.need_colour,
            ..self.force
        };
        let grid = &w.setup.grid;
        let (layers, per_layer, periodic_z) = (grid.layers(), grid.layer_cells(), grid.periodic(2));
        let mut kept = std::mem::take(&mut w.work.kept);
        for slot in &mut kept {
            slot.resize_with(w.state.fluid.len(), Vec::new);
        }
        let range = |cells: &CellList, s: usize| {
            cells.cell_start[s * per_layer] as usize..cells.cell_start[(s + 1) * per_layer] as usize
        };
        let (mut density_time, mut force_time) = (Duration::ZERO, Duration::ZERO);
        let mut density = |w: &mut World, s: usize, slot: &mut [Vec<HitStore>]| {
            let t = Instant::now();
            let mut pairs = 0;
            for (a, kept) in slot.iter_mut().enumerate() {
                let r = range(&w.work.cells[a], s);
                let f = &mut w.state.fluid[a];
                let mut v = [
                    std::mem::take(&mut f.density),
                    std::mem::take(&mut f.pressure),
                    std::mem::take(&mut f.inv_density),
                    std::mem::take(&mut f.pressure_term),
                ];
                let [rho, p, inv, pt] = &mut v;
                let out = DensityOut {
                    density: &mut rho[r.clone()],
                    pressure: &mut p[r.clone()],
                    inv_density: &mut inv[r.clone()],
                    pressure_term: &mut pt[r.clone()],
                };
                pairs += density_layer(&self.pairs, &w.sets(), a, r, self.clamps, out, kept);
                let f = &mut w.state.fluid[a];
                [f.density, f.pressure, f.inv_density, f.pressure_term] = v;
            }
            density_time += t.elapsed();
            pairs
        };
        let mut forces = |w: &mut World, s: usize, slot: &[Vec<HitStore>]| {
            let t = Instant::now();
            let mut pairs = 0;
            for (a, kept) in slot.iter().enumerate() {
                let r = range(&w.work.cells[a], s);
                let mut acc = std::mem::take(&mut w.state.fluid[a].acc);
                let mut surface = std::mem::take(&mut w.state.fluid[a].surface);
                pairs += force_layer(
                    &self.pairs,
                    &w.sets(),
                    a,
                    &fp,
                    r.clone(),
                    &mut acc[r.clone()],
                    &mut surface[r],
                    kept,
                );
                w.state.fluid[a].acc = acc;
                w.state.fluid[a].surface = surface;
            }
            force_time += t.elapsed();
            pairs
        };
        let mut pairs = 0;
        if w.partition.is_some() {
            // Over several ranks the halo's densities come from their
            // owners between the two passes, so they are not fused: every
            // layer's density, the halo refreshed, then the forces by a
            // search of their own (the same bits as the sweep's kept lists,
            // `the_layer_sweep_gives_the_searched_forces...` below).
            for s in 0..layers {
                pairs += density(w, s, &mut kept[0]);
            }
            w.refresh_halo();
            let t = Instant::now();
            pairs += w.forces(&self.pairs, &fp);
            force_time += t.elapsed();
        } else {
            // Periodic in z, layer 0's forces need the top layer's density
            // (its lists are kept when it comes round again).
            if periodic_z {
                pairs += density(w, layers - 1, &mut kept[1]);
            }
            for s in 0..=layers {
                if s < layers {
                    pairs += density(w, s, &mut kept[s % 2]);
                }
                if s > 0 {
                    pairs += forces(w, s - 1, &kept[(s - 1) % 2]);
                }
            }
        }
        w.work.kept = kept;
        let t = Instant::now();
        // Buoyancy reads the liquids' halo too.
        w.buoyancy(&self.pairs);
        w.drag(&self.pairs, dt);
        w.mix_tracers(&self.pairs, dt);
        w.drop_halo();
        w.divide_by_inertia();
        w.state.pair_count += pairs;
        w.timers.density += density_time;
        w.timers.forces += force_time + t.elapsed();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::particles::Vec3s;
    use crate::passes::forces::force_pass;
    use crate::physics::pair::PairTerms;
    use crate::simulation::Simulation;

    /// Steel under oxygen, pure SPH (each phase sums over both) in the
    /// thesis scheme, in a closed box or periodic on every axis.
    fn two_layers(periodic: bool) -> Case {
        let (domain, boundary) = if periodic {
            ("periodic = [\"x\", \"y\", \"z\"]", "")
        } else {
            (
                "",
                "[boundary]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.21, 0.175, 0.35]",
            )
        };
        let text = format!(
            r#"
[simulation]
scheme = "thesis"
coupling = "pure-sph"
end_time = 1.0
output_interval = 1.0
dt = 5.0e-4
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [0.21, 0.175, 0.35]
{domain}
[[phase]]
name = "steel"
kind = "liquid"
rest_density = 7050.0
spacing = 0.0175
mass = 0.038
eos = "ideal-gas"
stiffness = 12.0
viscosity = 28.0
[[phase]]
name = "oxygen"
kind = "gas"
rest_density = 10.0
spacing = 0.0336
mass = 0.00038
eos = "ideal-gas"
stiffness = 12.0
viscosity = 1.0
[[block]]
phase = "steel"
min = [0.0, 0.0, 0.0]
max = [0.21, 0.175, 0.14]
[[block]]
phase = "oxygen"
min = [0.0, 0.0, 0.16]
max = [0.21, 0.175, 0.35]
{boundary}
"#
        );
        crate::case::parse("two-layers", &text, &[]).unwrap()
    }

    /// The thesis scheme sums density and forces in one sweep over z-layers,
    /// the forces over the hit lists kept from the density pass. They must
    /// be the forces a full search gives, to the bit, and the densities the
    /// brute-force sum over every particle (and periodic image) in reach.
    #[test]
    fn the_layer_sweep_gives_the_searched_forces_and_brute_force_densities() {
        for periodic in [false, true] {
            let mut sim = Simulation::new(two_layers(periodic));
            for _ in 0..5 {
                sim.step().unwrap();
            }
            let scheme = Thesis::new(&sim.case, &sim.setup.numerics);
            let m = &scheme.pairs;
            let src = sim.sets();
            let period = [0, 1, 2].map(|a| sim.case.domain.max[a] - sim.case.domain.min[a]);
            for a in 0..sim.state.fluid.len() {
                let f = &sim.state.fluid[a];
                let mut acc = vec![[0.0; 3]; f.len()];
                let mut surface = vec![0; f.len()];
                force_pass(m, &src, a, &scheme.force, &mut acc, &mut surface);
                assert!(acc == f.acc, "periodic {periodic}, phase {a}: forces");
                assert!(
                    surface == f.surface,
                    "periodic {periodic}, phase {a}: surface"
                );
                let props = &sim.setup.props[a];
                for i in (0..f.len()).step_by(7) {
                    let q = f.pos.get(i);
                    let sum_over = |pos: &Vec3s| {
                        (0..pos.len())
                            .map(|j| {
                                let p = pos.get(j);
                                let r2: Real = (0..3)
                                    .map(|k| {
                                        let mut d = q[k] - p[k];
                                        if periodic {
                                            d -= period[k] * (d / period[k]).round();
                                        }
                                        d * d
                                    })
                                    .sum();
                                m.density_w(r2)
                            })
                            .sum::<Real>()
                    };
                    let mut rho = props.wall.mass * sum_over(&sim.state.boundary.pos);
                    for &b in src.sph(a) {
                        rho += sim.setup.props[b].mass * sum_over(&sim.state.fluid[b].pos);
                    }
                    rho *= props.density_norm;
                    assert!(
                        (f.density[i] - rho).abs() <= 1e-12 * rho,
                        "periodic {periodic}, phase {a}, particle {i}: density {} against {rho}",
                        f.density[i]
                    );
                }
            }
            assert_eq!(
                sim.setup.interactions.sph[0].len(),
                2,
                "pure SPH: steel sums both phases"
            );
        }
    }
}
