//! The `[[phase]]` tables: one per fluid.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::check::{Invalid, key};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseKind {
    Liquid,
    Gas,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EosKind {
    /// p = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma.
    Tait,
    /// The thesis' eq. 2.12: p = k (rho - rho0).
    IdealGas,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseCfg {
    pub name: String,
    #[serde(default = "default_kind")]
    pub kind: PhaseKind,
    pub rest_density: f64,
    pub spacing: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    #[serde(default = "default_eos")]
    pub eos: EosKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_speed: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    #[serde(default)]
    pub viscosity: f64,
    #[serde(default)]
    pub surface_tension: f64,
    /// Colour-field normal magnitude (1/m) above which a particle is on the
    /// surface and feels surface tension. Default 0.25 / h (wcsph), 0.5 / h (seed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_threshold: Option<f64>,
    /// A gas that leaves at the bath's free surface (the degassing outlet of
    /// bubble-column models): a particle above the still level with no
    /// liquid over it is deleted, as a bubble bursts into the atmosphere
    /// the model leaves out. For bottom-stirring gas; a lance's gas would
    /// be deleted before it reaches the bath.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub degas: bool,
}

impl PhaseCfg {
    pub(super) fn check_name(&self, index: usize) -> Result<(), Invalid> {
        let usable = |ch: char| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-';
        if self.name.is_empty() || self.name == "boundary" || !self.name.chars().all(usable) {
            return Err((
                key(&["phase", &index.to_string(), "name"]),
                format!(
                    "`{}` is not a usable phase name (letters, digits, - and _; not \"boundary\")",
                    self.name
                ),
            ));
        }
        Ok(())
    }

    /// The checks of phase `index` but its name's, with the kernel support `h`.
    pub(super) fn check(&self, index: usize, h: f64) -> Result<(), Invalid> {
        let idx = index.to_string();
        let k = |f: &str| key(&["phase", &idx, f]);
        if !(self.rest_density > 0.0 && self.rest_density.is_finite()) {
            return Err((
                k("rest_density"),
                format!("must be a positive density, got {}", self.rest_density),
            ));
        }
        if !(self.spacing > 0.0 && self.spacing.is_finite()) {
            return Err((
                k("spacing"),
                format!("must be a positive length, got {}", self.spacing),
            ));
        }
        if h <= self.spacing {
            return Err((
                key(&["kernel", "h"]),
                format!(
                    "h = {h} must exceed the spacing {} of phase `{}` (about 2.5x is usual)",
                    self.spacing, self.name
                ),
            ));
        }
        if let Some(m) = self.mass
            && !(m > 0.0 && m.is_finite())
        {
            return Err((k("mass"), format!("must be positive, got {m}")));
        }
        match self.eos {
            EosKind::Tait => {
                if !self.sound_speed.is_some_and(|c0| c0 > 0.0) {
                    return Err((
                        k("sound_speed"),
                        "eos = \"tait\" needs a positive sound_speed (m/s)".into(),
                    ));
                }
                if !(self.gamma >= 1.0) {
                    return Err((k("gamma"), format!("must be >= 1, got {}", self.gamma)));
                }
            }
            EosKind::IdealGas => {
                if !self.stiffness.is_some_and(|k| k > 0.0) {
                    return Err((
                        k("stiffness"),
                        "eos = \"ideal-gas\" needs a positive stiffness k (p = k (rho - rho0))"
                            .into(),
                    ));
                }
            }
        }
        if !(self.viscosity >= 0.0) {
            return Err((
                k("viscosity"),
                format!("must be >= 0, got {}", self.viscosity),
            ));
        }
        if !(self.surface_tension >= 0.0) {
            return Err((
                k("surface_tension"),
                format!("must be >= 0, got {}", self.surface_tension),
            ));
        }
        if let Some(t) = self.surface_threshold
            && !(t >= 0.0)
        {
            return Err((k("surface_threshold"), "must be >= 0".into()));
        }
        if self.degas && self.kind != PhaseKind::Gas {
            return Err((
                k("degas"),
                format!(
                    "`{}` is a liquid: only a gas leaves at the bath's surface",
                    self.name
                ),
            ));
        }
        Ok(())
    }

    pub fn mass(&self) -> f64 {
        self.mass
            .unwrap_or(self.rest_density * self.spacing.powi(3))
    }
}

fn default_kind() -> PhaseKind {
    PhaseKind::Liquid
}
fn default_eos() -> EosKind {
    EosKind::Tait
}
fn default_gamma() -> f64 {
    7.0
}
