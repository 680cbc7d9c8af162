//! The `[settling]` table: a damped stage that brings a fill to rest.
//!
//! A lattice poured into a vessel is not in hydrostatic balance: a
//! compressible liquid (the thesis' steel, p = k (rho - rho0) with k = 12,
//! is squeezed by about 40 % under its own weight) collapses and then
//! sloshes for seconds. Dynamic relaxation (Otter 1966; used to settle SPH
//! fills as DualSPHysics and SPHinXsys do before a run) adds a drag -v / tau
//! to every fluid particle until the stage ends, so the bath sinks to its
//! balanced state without overshooting and every wave decays.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::check::{Invalid, bad};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettlingCfg {
    /// The stage ends at this simulated time (s); the run goes on undamped.
    pub until: f64,
    /// The drag's time constant tau (s): each step multiplies every fluid
    /// velocity by exp(-dt / tau). Waves of angular frequency well above
    /// 1 / (2 tau) decay at the rate 1 / (2 tau), slower ones at
    /// omega^2 tau: about a quarter of the bath's lowest sloshing period
    /// over 2 pi damps every mode within a few tau.
    pub damping_time: f64,
}

impl SettlingCfg {
    /// The factor a step of `dt` ending at `time` multiplies velocities by
    /// (1 once the stage is over).
    pub fn factor(&self, time: f64, dt: f64) -> f64 {
        if time <= self.until {
            (-dt / self.damping_time).exp()
        } else {
            1.0
        }
    }

    pub(super) fn check(&self, end_time: f64) -> Result<(), Invalid> {
        if !(self.until > 0.0 && self.until.is_finite()) {
            return bad(
                &["settling", "until"],
                format!("must be a positive time (s), got {}", self.until),
            );
        }
        if self.until > end_time {
            return bad(
                &["settling", "until"],
                format!(
                    "ends after simulation.end_time ({end_time} s), got {}: the run would end damped",
                    self.until
                ),
            );
        }
        if !(self.damping_time > 0.0 && self.damping_time.is_finite()) {
            return bad(
                &["settling", "damping_time"],
                format!("must be a positive time (s), got {}", self.damping_time),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drag_acts_until_the_stage_ends_and_bad_times_are_refused() {
        let s = SettlingCfg {
            until: 0.5,
            damping_time: 0.05,
        };
        assert!((s.factor(0.5, 1e-3) - (-0.02f64).exp()).abs() < 1e-15);
        assert_eq!(s.factor(0.501, 1e-3), 1.0);
        assert!(s.check(1.0).is_ok());
        assert!(s.check(0.4).is_err(), "ends after the run");
        let bad_tau = SettlingCfg {
            damping_time: f64::NAN,
            ..s
        };
        assert!(bad_tau.check(1.0).is_err());
        let bad_until = SettlingCfg { until: 0.0, ..s };
        assert!(bad_until.check(1.0).is_err());
    }
}
