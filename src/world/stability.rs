//! The stability check at the end of every step, and the diagnosis of a
//! run it stops.

use super::{StepLimits, World};
use crate::Real;
use crate::case::{PhaseKind, TimeStep};
use rayon::prelude::*;
use std::fmt;

/// Why a run was stopped.
#[derive(Debug, Clone)]
pub struct Instability {
    pub step: u64,
    pub time: f64,
    pub phase: String,
    pub position: [Real; 3],
    pub reason: String,
    pub dt: Real,
    pub stable_dt: Real,
    pub binding: &'static str,
    /// The limits at the last good state (the start of the failing step).
    pub limits: StepLimits,
    /// Whether dt is fixed by the case (or "auto").
    pub fixed_dt: bool,
}

impl fmt::Display for Instability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "the simulation became unstable at step {} (t = {:.6} s)",
            self.step, self.time
        )?;
        writeln!(
            f,
            "  phase `{}`, particle at ({:.4}, {:.4}, {:.4}): {}",
            self.phase, self.position[0], self.position[1], self.position[2], self.reason
        )?;
        write!(
            f,
            "  dt = {:.3e} s; the {} limit at the last good state allows {:.3e} s",
            self.dt, self.binding, self.stable_dt
        )?;
        for (name, limit, factor) in self.limits.exceeded(self.dt) {
            write!(
                f,
                "\n  violated: the {name} limit {limit:.3e} s, exceeded {factor:.1}x"
            )?;
        }
        if self.dt > self.stable_dt {
            write!(
                f,
                "\n  suggestion: set simulation.dt to {:.2e} or \"auto\"",
                0.5 * self.stable_dt
            )?;
        } else if !self.fixed_dt {
            write!(
                f,
                "\n  suggestion: dt kept every limit; lower simulation.cfl (now {}) to {}, or check sound speeds, stiffness and simulation.max_speed",
                self.limits.cfl_factor,
                0.5 * self.limits.cfl_factor
            )?;
        } else {
            write!(
                f,
                "\n  suggestion: dt kept every limit at the last good state; try simulation.dt = {:.2e} or \"auto\"",
                0.5 * self.dt
            )?;
        }
        Ok(())
    }
}

impl World {
    /// Closes a step of `dt` taken under `limits`: the clock, the settling
    /// stage's drag, the bath's still level for a lance that starts now,
    /// the stability check. On instability the state is left as found at
    /// detection.
    pub fn end_step(&mut self, dt: Real, limits: &StepLimits) -> Result<(), Box<Instability>> {
        let s = &mut self.state;
        s.time += dt;
        s.step += 1;
        if let Some(settling) = &self.case.settling {
            let factor = settling.factor(s.time, dt);
            if factor < 1.0 {
                for f in &mut s.fluid {
                    f.vel.scale(factor);
                }
            }
        }
        // A lance that starts late (after a bath filled in place has
        // settled) takes the still level again when it starts.
        if let (Some(t), Some(a)) = (s.level_time, s.bath_phase)
            && s.time >= t
        {
            s.level_time = None;
            self.state.bath_level = self.still_level_over_ranks(a);
        }
        self.check(dt, limits)
    }

    /// The first particle, in storage order, with a non-finite value or a
    /// speed above the limit, or a phase that lost too much in the step
    /// (over several ranks: the first rank's finding, on every rank).
    fn check(&self, dt: Real, limits: &StepLimits) -> Result<(), Box<Instability>> {
        let lens = self.sum_over_ranks(self.state.fluid.iter().map(|f| f.len() as u64).collect());
        let Some((a, position, reason)) = self.first_over_ranks(self.offender(&lens)) else {
            return Ok(());
        };
        let (stable_dt, binding) = limits.stable_dt();
        Err(Box::new(Instability {
            step: self.state.step,
            time: self.state.time,
            phase: self.setup.props[a].name.clone(),
            position,
            reason,
            dt,
            stable_dt,
            binding,
            limits: *limits,
            fixed_dt: matches!(self.case.simulation.dt, TimeStep::Fixed(_)),
        }))
    }

    /// The phase, position and reason of [`Self::check`]'s finding on this
    /// rank, with `lens` the particles of each phase on every rank.
    fn offender(&self, lens: &[u64]) -> Option<(usize, [Real; 3], String)> {
        let n = &self.setup.numerics;
        let max2 = self.setup.max_speed * self.setup.max_speed;
        for (a, f) in self.state.fluid.iter().enumerate() {
            let reason = |i: usize| {
                let p = f.pos.get(i);
                let v = f.vel.get(i);
                let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                let finite = p.iter().chain(&v).chain(&f.acc[i]).all(|x| x.is_finite())
                    && f.density[i].is_finite();
                if !finite {
                    Some("non-finite position, velocity, acceleration or density".to_string())
                } else if v2 > max2 {
                    Some(format!(
                        "speed {:.3e} m/s exceeds simulation.max_speed = {:.3e} m/s",
                        v2.sqrt(),
                        self.setup.max_speed
                    ))
                } else {
                    None
                }
            };
            // The first offender in storage order, whatever the thread count.
            let found = (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .find_map_first(|i| reason(i).map(|r| (i, r)));
            // A sudden loss: particles flung out of the domain (or through a
            // wall) between two checks, before their speed could be seen.
            let (gone, first) = self.work.lost[a];
            let found = found.map(|(i, r)| (f.pos.get(i), r)).or_else(|| {
                (gone > n.loss_min && gone as f64 > n.loss_fraction * (lens[a] + gone) as f64)
                    .then(|| {
                        (
                            first,
                            format!(
                                "{gone} of its {} particles ({:.0} %) left the domain or leaked through a wall in one step (the first from here)",
                                lens[a] + gone,
                                100.0 * gone as f64 / (lens[a] + gone) as f64
                            ),
                        )
                    })
            });
            // A liquid lost gradually, other than over an open top: a drop
            // that atomises, a bath draining out of a domain without walls.
            let (unexpected, last) = (self.state.unexpected[a], self.work.last_unexpected[a]);
            let total = self.state.initial[a] + self.state.seeded[a];
            let limit = self.case.simulation.liquid_loss_limit();
            let found = found.or_else(|| {
                (self.case.phases[a].kind == PhaseKind::Liquid
                    && limit < 1.0
                    && unexpected as f64 > limit * total as f64)
                    .then(|| {
                        (
                            last,
                            format!(
                                "{unexpected} of its {total} particles ({:.1} %) have left other than over an open top (out of the domain or through the walls; the last from here), more than simulation.max_liquid_loss = {:.1} % allows",
                                100.0 * unexpected as f64 / total as f64,
                                100.0 * limit
                            ),
                        )
                    })
            });
            if let Some((position, reason)) = found {
                return Some((a, position, reason));
            }
        }
        None
    }
}
