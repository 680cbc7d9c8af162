//! Equations of state: pressure from density, the Tait equation and the
//! thesis' p = k (rho - rho0) (its eq. 2.12).

use crate::Real;
use crate::case::{EosKind, PhaseCfg};

#[derive(Clone, Copy, Debug)]
pub enum Eos {
    Tait {
        b: Real,
        rho0: Real,
        gamma: Real,
        c0: Real,
    },
    Linear {
        k: Real,
        rho0: Real,
    },
}

impl Eos {
    pub fn from_cfg(p: &PhaseCfg) -> Self {
        match p.eos {
            EosKind::Tait => {
                let c0 = p.sound_speed.unwrap_or(0.0);
                Eos::Tait {
                    b: c0 * c0 * p.rest_density / p.gamma,
                    rho0: p.rest_density,
                    gamma: p.gamma,
                    c0,
                }
            }
            EosKind::IdealGas => Eos::Linear {
                k: p.stiffness.unwrap_or(0.0),
                rho0: p.rest_density,
            },
        }
    }
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        match *self {
            Eos::Tait { b, rho0, gamma, .. } => {
                let x = rho / rho0;
                // gamma = 7 is the common case: three multiplies instead of powf.
                let xg = if gamma == 7.0 {
                    let x2 = x * x;
                    x2 * x2 * x2 * x
                } else {
                    x.powf(gamma)
                };
                b * (xg - 1.0)
            }
            Eos::Linear { k, rho0 } => k * (rho - rho0),
        }
    }
    #[inline]
    pub fn clamped(&self, rho: Real, clamp: bool) -> Real {
        let v = self.pressure(rho);
        if clamp { v.max(0.0) } else { v }
    }
    pub fn rest_density(&self) -> Real {
        match *self {
            Eos::Tait { rho0, .. } | Eos::Linear { rho0, .. } => rho0,
        }
    }
    /// Pressure at density `rho`, 1 / rho and p / rho^2 (the pair loops'
    /// per-particle terms).
    #[inline]
    pub fn state(&self, rho: Real, clamp: bool) -> (Real, Real, Real) {
        let p = self.clamped(rho, clamp);
        (p, 1.0 / rho, p / (rho * rho))
    }
    /// The density at which the EOS gives pressure `p`.
    pub fn density(&self, p: Real) -> Real {
        match *self {
            Eos::Tait { b, rho0, gamma, .. } => rho0 * (1.0 + p / b).powf(1.0 / gamma),
            Eos::Linear { k, rho0 } => rho0 + p / k,
        }
    }
    pub fn sound_speed(&self) -> Real {
        match *self {
            Eos::Tait { c0, .. } => c0,
            Eos::Linear { k, .. } => k.sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tait() -> Eos {
        let c0: Real = 20.0;
        Eos::Tait {
            b: c0 * c0 * 1000.0 / 7.0,
            rho0: 1000.0,
            gamma: 7.0,
            c0,
        }
    }

    #[test]
    fn rest_density_is_pressure_free_and_density_inverts_pressure() {
        for eos in [
            tait(),
            Eos::Linear {
                k: 12.0,
                rho0: 7050.0,
            },
        ] {
            let rho0 = match eos {
                Eos::Tait { rho0, .. } | Eos::Linear { rho0, .. } => rho0,
            };
            assert_eq!(eos.pressure(rho0), 0.0);
            for f in [0.97, 1.0, 1.01, 1.2] {
                let rho = f * rho0;
                assert!((eos.density(eos.pressure(rho)) / rho - 1.0).abs() < 1e-12);
            }
            // Negative pressures are clamped on request only.
            assert!(eos.pressure(0.9 * rho0) < 0.0);
            assert_eq!(eos.clamped(0.9 * rho0, true), 0.0);
        }
    }

    #[test]
    fn sound_speed_is_the_slope_at_rest() {
        for eos in [
            tait(),
            Eos::Linear {
                k: 12.0,
                rho0: 7050.0,
            },
        ] {
            let rho0 = match eos {
                Eos::Tait { rho0, .. } | Eos::Linear { rho0, .. } => rho0,
            };
            let d = 1e-6 * rho0;
            let slope = (eos.pressure(rho0 + d) - eos.pressure(rho0 - d)) / (2.0 * d);
            let c = eos.sound_speed();
            assert!(
                (slope / (c * c) - 1.0).abs() < 1e-6,
                "{slope} against {}",
                c * c
            );
        }
    }

    #[test]
    fn the_gamma_7_shortcut_is_the_power_law() {
        let eos = tait();
        let Eos::Tait { b, .. } = eos else {
            unreachable!()
        };
        let rho = 1013.7;
        let exact = b * ((rho / 1000.0f64).powf(7.0) - 1.0);
        assert!((eos.pressure(rho) / exact - 1.0).abs() < 1e-12);
    }
}
