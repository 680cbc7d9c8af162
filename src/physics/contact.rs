//! The DEM contact law between a liquid and a gas particle (thesis
//! chapter 3 and 4.3) in its physically consistent form.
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

use crate::Real;
use crate::case::DemCfg;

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

/// One phase pair that meets by DEM.
#[derive(Debug, Clone, Copy)]
pub struct ContactPair {
    pub phases: [usize; 2],
    pub law: Contact,
    pub reduced_mass: Real,
}

/// The contact law of every phase pair that meets by DEM: `[dem]` with a
/// pair's own `[[interaction]]` constants, and the pair's reduced mass for
/// the contact's time scales. One contact distance for all (the list's
/// reach).
#[derive(Debug, Clone)]
pub struct ContactLaws {
    pub reach: Real,
    /// law[a][b]: the law between phases a and b (symmetric); None where
    /// they do not meet by DEM.
    law: Vec<Vec<Option<Contact>>>,
    /// Per DEM pair: its phases, its law and the reduced mass of its
    /// particles.
    pairs: Vec<ContactPair>,
}

impl ContactLaws {
    /// `laws` gives (a, b, law, reduced mass) for every DEM pair a < b of
    /// `n` phases; all laws share `reach`.
    pub fn new(
        n: usize,
        reach: Real,
        laws: impl IntoIterator<Item = (usize, usize, Contact, Real)>,
    ) -> Self {
        let mut law = vec![vec![None; n]; n];
        let mut pairs = Vec::new();
        for (a, b, c, m_eff) in laws {
            law[a][b] = Some(c);
            law[b][a] = Some(c);
            pairs.push(ContactPair {
                phases: [a, b],
                law: c,
                reduced_mass: m_eff,
            });
        }
        Self { reach, law, pairs }
    }

    /// The law between phases `a` and `b`, which meet by DEM.
    #[inline]
    pub fn between(&self, a: usize, b: usize) -> &Contact {
        self.law[a][b]
            .as_ref()
            .expect("a DEM pair of the interaction table")
    }

    /// Every DEM pair.
    pub fn pairs(&self) -> &[ContactPair] {
        &self.pairs
    }

    /// The shortest Hertz impact duration over the pairs at relative speed `v`.
    pub fn shortest_duration(&self, v: Real) -> Real {
        self.pairs
            .iter()
            .map(|p| p.law.duration(p.reduced_mass, v))
            .fold(Real::INFINITY, Real::min)
    }

    /// The shortest period of a contact held at overlap `delta` over the pairs.
    pub fn shortest_period(&self, delta: Real) -> Real {
        self.pairs
            .iter()
            .map(|p| p.law.period(p.reduced_mass, delta))
            .fold(Real::INFINITY, Real::min)
    }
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
    fn each_pair_keeps_its_own_law_and_the_stiffest_sets_the_time_scale() {
        let slippery = Contact {
            friction: 0.0,
            ..contact()
        };
        let stiff = Contact {
            stiffness: 8e6,
            ..contact()
        };
        let laws = ContactLaws::new(3, 0.025, [(0, 1, slippery, 1e-3), (0, 2, stiff, 1e-3)]);
        assert_eq!(laws.between(1, 0).friction, 0.0);
        assert_eq!(laws.between(2, 0).stiffness, 8e6);
        assert_eq!(laws.shortest_duration(1.0), stiff.duration(1e-3, 1.0));
        assert!(laws.shortest_duration(1.0) < slippery.duration(1e-3, 1.0));
        assert_eq!(laws.shortest_period(1e-3), stiff.period(1e-3, 1e-3));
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
}
