//! The `[simulation]`, `[kernel]` and `[domain]` tables: the scheme and
//! its time step, the kernel support, the domain box.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::Coupling;
use super::check::{Invalid, bad};

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// The thesis as written: Mueller kernels, p = k (rho - rho0), its
    /// integrator. "seed", its first name, is read too.
    #[serde(alias = "seed")]
    Thesis,
    /// Weakly compressible SPH with Wendland C2, Tait, leapfrog, adaptive dt.
    Wcsph,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "must be a time step in seconds (a number, e.g. 5e-4) or \"auto\""
)]
pub enum TimeStep {
    Fixed(f64),
    Auto(AutoTag),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AutoTag {
    Auto,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationCfg {
    #[serde(default = "default_scheme")]
    pub scheme: Scheme,
    #[serde(default = "default_coupling")]
    pub coupling: Coupling,
    pub end_time: f64,
    #[serde(default = "default_dt")]
    pub dt: TimeStep,
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    pub output_interval: f64,
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Monaghan artificial viscosity alpha; unset, 0.02 in wcsph and none
    /// in the thesis scheme (as written). Read it through [`Self::alpha`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_viscosity: Option<f64>,
    /// delta of the delta-SPH density diffusion (wcsph only).
    #[serde(default = "default_delta")]
    pub density_diffusion: f64,
    /// Negative pressures are set to zero (free-surface flows with density summation).
    #[serde(default = "default_true")]
    pub clamp_negative_pressure: bool,
    /// The thesis scheme's summed density counts as at least the rest
    /// density in the pressure and the particle volume m / rho, as
    /// SPlisHSPlasH's WCSPH clamps it: at a free surface or a DEM interface
    /// the sum falls short by the kernel's missing half, not by a
    /// rarefaction. Off by default (the thesis as written).
    #[serde(default)]
    pub clamp_density: bool,
    /// Each liquid's hydrostatic pressure under its local surface is
    /// applied exactly, not through the SPH pressure gradient (wcsph, with
    /// gravity along -z; `physics::hydrostatic`). Off by default: right for
    /// a bath whose surface stays near its map (bottom stirring, slow
    /// flows), wrong under a jet cavity or a collapsing column.
    #[serde(default)]
    pub hydrostatic_split: bool,
    /// A particle faster than this (m/s) stops the run as unstable. Default:
    /// 10 x the largest of the sound speeds and sqrt(2 |g| domain height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
    /// A liquid that loses more than this fraction of its particles other
    /// than over an open top (out of the domain's other faces or through
    /// the walls) stops the run as unstable (exit 3). Default 0.05; 1
    /// allows any loss (a flow meant to leave the domain).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_liquid_loss: Option<f64>,
}

/// The default of `simulation.max_liquid_loss`.
pub const MAX_LIQUID_LOSS: f64 = 0.05;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelCfg {
    /// Support radius (m): every kernel vanishes beyond it; also the cell size.
    pub h: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        self as usize
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainCfg {
    pub min: [f64; 3],
    pub max: [f64; 3],
    #[serde(default)]
    pub periodic: Vec<Axis>,
}

impl DomainCfg {
    pub fn is_periodic(&self, axis: usize) -> bool {
        self.periodic.iter().any(|a| a.index() == axis)
    }

    pub(super) fn check(&self, h: f64) -> Result<(), Invalid> {
        for a in 0..3 {
            let (lo, hi) = (self.min[a], self.max[a]);
            if !(hi > lo) || !lo.is_finite() || !hi.is_finite() {
                return bad(
                    &["domain", "max"],
                    format!("must exceed domain.min on every axis (axis {a}: {hi} <= {lo})"),
                );
            }
            if self.is_periodic(a) && hi - lo < 3.0 * h {
                return bad(
                    &["domain", "periodic"],
                    format!(
                        "a periodic axis must span at least 3 h = {} m, axis {a} spans {}",
                        // Rounded to a nanometre: 3 x 0.025 printed 0.07500000000000001.
                        (3.0 * h * 1e9).round() / 1e9,
                        ((hi - lo) * 1e9).round() / 1e9
                    ),
                );
            }
        }
        Ok(())
    }
}

impl KernelCfg {
    pub(super) fn check(&self) -> Result<(), Invalid> {
        let h = self.h;
        if !(h > 0.0 && h.is_finite()) {
            return bad(
                &["kernel", "h"],
                format!("must be a positive length, got {h}"),
            );
        }
        Ok(())
    }
}

impl SimulationCfg {
    /// Monaghan's alpha in force: as set, else the scheme's default.
    pub fn alpha(&self) -> f64 {
        self.artificial_viscosity.unwrap_or(match self.scheme {
            Scheme::Wcsph => 0.02,
            Scheme::Thesis => 0.0,
        })
    }

    pub(super) fn check(&self) -> Result<(), Invalid> {
        let key = |k: &'static str| ["simulation", k];
        if !(self.end_time > 0.0 && self.end_time.is_finite()) {
            return bad(
                &key("end_time"),
                format!(
                    "must be a positive number of seconds, got {}",
                    self.end_time
                ),
            );
        }
        if !(self.output_interval > 0.0 && self.output_interval.is_finite()) {
            return bad(
                &key("output_interval"),
                format!("must be positive, got {}", self.output_interval),
            );
        }
        if !(self.cfl > 0.0 && self.cfl <= 1.0) {
            return bad(&key("cfl"), format!("must lie in (0, 1], got {}", self.cfl));
        }
        if let TimeStep::Fixed(dt) = self.dt
            && !(dt > 0.0 && dt.is_finite())
        {
            return bad(
                &key("dt"),
                format!("must be \"auto\" or a positive number of seconds, got {dt}"),
            );
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return bad(&key("gravity"), "must be finite".into());
        }
        if !(self.density_diffusion >= 0.0 && self.density_diffusion <= 1.0) {
            return bad(&key("density_diffusion"), "must lie in [0, 1]".into());
        }
        if let Some(alpha) = self.artificial_viscosity
            && !(alpha >= 0.0)
        {
            return bad(&key("artificial_viscosity"), "must be >= 0".into());
        }
        if let Some(v) = self.max_speed
            && !(v > 0.0)
        {
            return bad(&key("max_speed"), "must be positive".into());
        }
        if let Some(f) = self.max_liquid_loss
            && !(f > 0.0 && f <= 1.0)
        {
            return bad(
                &key("max_liquid_loss"),
                format!("must be a fraction in (0, 1], got {f}"),
            );
        }
        Ok(())
    }

    /// |g| (m/s^2).
    pub fn gravity_norm(&self) -> f64 {
        crate::math::norm(self.gravity)
    }

    /// `max_liquid_loss` or its default.
    pub fn liquid_loss_limit(&self) -> f64 {
        self.max_liquid_loss.unwrap_or(MAX_LIQUID_LOSS)
    }
}

fn default_scheme() -> Scheme {
    Scheme::Wcsph
}
fn default_coupling() -> Coupling {
    Coupling::SphDem
}
fn default_dt() -> TimeStep {
    TimeStep::Auto(AutoTag::Auto)
}
fn default_cfl() -> f64 {
    0.2
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}
fn default_seed() -> u64 {
    1
}
fn default_delta() -> f64 {
    0.1
}
fn default_true() -> bool {
    true
}
