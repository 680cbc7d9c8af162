//! The time-step limits: CFL, force, viscous, surface tension, and the DEM
//! contact's reach and duration.

use super::World;
use crate::Real;
use crate::case::TimeStep;
use rayon::prelude::*;

/// The time-step limits at the current state (seconds).
#[derive(Debug, Clone, Copy)]
pub struct StepLimits {
    /// h_s / (c + |v|max), before the CFL factor.
    pub cfl: Real,
    /// sqrt(h_s / |a|max), before the CFL factor.
    pub force: Real,
    /// 0.125 h_s^2 / nu.
    pub viscous: Real,
    /// sqrt(rho h_s^3 / (2 pi sigma)).
    pub surface_tension: Real,
    /// (h - 2 r) / (2 |v|max): no DEM pair can close in from beyond h within
    /// one step, so the contact list built at its start is complete.
    pub dem_reach: Real,
    /// Hertz duration of a liquid-gas contact at the largest relative speed
    /// (the lance speed included); sub-stepped, it does not limit dt.
    pub dem_contact: Real,
    pub cfl_factor: Real,
    /// The largest sound speed and the largest flow speed (particles and
    /// the sources' exit speeds) that enter the CFL limit.
    pub sound_speed: Real,
    pub flow_speed: Real,
    /// h_s, the half support the CFL limit is taken over.
    pub hs: Real,
}

impl StepLimits {
    /// Every limit on dt with its name, the CFL factor applied: the step
    /// must not exceed any of them.
    pub fn all(&self) -> [(&'static str, Real); 5] {
        [
            ("CFL (sound and flow speed)", self.cfl_factor * self.cfl),
            ("force", self.cfl_factor * self.force),
            ("viscous", self.viscous),
            ("surface tension", self.surface_tension),
            ("DEM contact reach", self.dem_reach),
        ]
    }

    /// The largest stable step and the name of the limit that binds.
    pub fn stable_dt(&self) -> (Real, &'static str) {
        self.all().into_iter().map(|(name, t)| (t, name)).fold(
            (Real::INFINITY, "none"),
            |best, l| {
                if l.0 < best.0 { l } else { best }
            },
        )
    }

    /// The limits `dt` exceeds, with the factor by which it does.
    pub fn exceeded(&self, dt: Real) -> Vec<(&'static str, Real, Real)> {
        self.all()
            .into_iter()
            .filter(|&(_, t)| dt > t)
            .map(|(name, t)| (name, t, dt / t))
            .collect()
    }
}

impl World {
    pub fn limits(&self) -> StepLimits {
        // Maxima are exact in any order: a parallel reduction.
        let (mut vmax2, mut amax2) = (0.0 as Real, 0.0 as Real);
        for f in &self.state.fluid {
            let (v2, a2) = (0..f.len())
                .into_par_iter()
                .with_min_len(4096)
                .map(|i| {
                    let (v, a) = (f.vel.get(i), f.acc[i]);
                    (
                        v[0] * v[0] + v[1] * v[1] + v[2] * v[2],
                        a[0] * a[0] + a[1] * a[1] + a[2] * a[2],
                    )
                })
                .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)));
            vmax2 = vmax2.max(v2);
            amax2 = amax2.max(a2);
        }
        let (vmax2, amax2) = (self.max_over_ranks(vmax2), self.max_over_ranks(amax2));
        let hs = self.setup.hs;
        let c_max = self
            .setup
            .props
            .iter()
            .map(|p| p.eos.sound_speed())
            .fold(0.0, Real::max);
        let nu_max = self
            .setup
            .props
            .iter()
            .map(|p| p.viscosity / p.rest_density)
            .fold(0.0, Real::max);
        let st = self
            .setup
            .props
            .iter()
            .filter(|p| p.surface_tension > 0.0)
            .map(|p| {
                (p.rest_density * hs.powi(3) / (2.0 * std::f64::consts::PI * p.surface_tension))
                    .sqrt()
            })
            .fold(Real::INFINITY, Real::min);
        let vmax = vmax2.sqrt().max(self.source_speed());
        let (dem_reach, dem_contact) = match &self.setup.contact {
            Some(c) if vmax > 0.0 => (
                (self.case.kernel.h - c.reach) / (2.0 * vmax),
                c.shortest_duration(2.0 * vmax),
            ),
            _ => (Real::INFINITY, Real::INFINITY),
        };
        StepLimits {
            dem_reach,
            dem_contact,
            cfl: hs / (c_max + vmax),
            force: if amax2 > 0.0 {
                (hs / amax2.sqrt()).sqrt()
            } else {
                Real::INFINITY
            },
            viscous: if nu_max > 0.0 {
                0.125 * hs * hs / nu_max
            } else {
                Real::INFINITY
            },
            surface_tension: st,
            cfl_factor: self.case.simulation.cfl,
            sound_speed: c_max,
            flow_speed: vmax,
            hs,
        }
    }

    /// The step the scheme takes next: fixed, or the stable one.
    pub fn next_dt(&self) -> Real {
        self.dt_within(&self.limits())
    }

    /// The step the scheme takes under `limits`: fixed, or the stable one,
    /// within the caller's cap.
    pub fn dt_within(&self, limits: &StepLimits) -> Real {
        let dt = match self.case.simulation.dt {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Auto(_) => limits.stable_dt().0,
        };
        self.work.dt_cap.map_or(dt, |cap| dt.min(cap))
    }
}
