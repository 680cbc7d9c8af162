//! How phases meet: `simulation.coupling`, the `[[interaction]]` overrides
//! and the `[dem]` contact between a liquid and a gas.

use super::check::{Invalid, key};
use serde::{Deserialize, Serialize};

/// How phases of different kinds (liquid, gas) interact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Coupling {
    /// The thesis: each fluid sums SPH over itself (and fluids of its kind)
    /// and the walls; liquid-gas pairs meet by DEM contact.
    SphDem,
    /// Every phase in one SPH sum: the failing baseline of thesis chapter 4.
    PureSph,
}

/// The model of one phase pair in the interaction table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PairModel {
    Sph,
    Dem,
    None,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionCfg {
    pub phases: [String; 2],
    pub model: PairModel,
}

/// The interface contact of thesis section 3.1 in its physically consistent
/// form (see the README): Hertz normal force, damping, Coulomb friction.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemCfg {
    /// Contact radius of every particle as a fraction of h (thesis: 1/4).
    #[serde(default = "default_radius_factor")]
    pub radius_factor: f64,
    /// Hertz stiffness K of F_n = K delta^1.5 (N / m^1.5).
    #[serde(default = "default_dem_stiffness")]
    pub stiffness: f64,
    /// eta of the normal damping force eta v_n delta^0.25 (N s / m^1.25).
    #[serde(default = "default_dem_damping")]
    pub damping: f64,
    /// Coulomb friction coefficient mu: |F_t| = mu |F_n| while sliding.
    #[serde(default = "default_dem_friction")]
    pub friction: f64,
    /// Sub-steps per Hertz contact duration: the contact is integrated
    /// with its own step when that is shorter than the SPH step.
    #[serde(default = "default_steps_per_contact")]
    pub steps_per_contact: f64,
    /// Gas particles among liquid feel the liquid's pressure gradient (thesis 5.2.5).
    #[serde(default = "default_true")]
    pub buoyancy: bool,
}

impl DemCfg {
    pub(super) fn check(&self) -> Result<(), Invalid> {
        for (field, v, ok, range) in [
            (
                "radius_factor",
                self.radius_factor,
                self.radius_factor > 0.0 && self.radius_factor <= 0.5,
                "in (0, 0.5] (contact within the support h)",
            ),
            (
                "stiffness",
                self.stiffness,
                self.stiffness > 0.0 && self.stiffness.is_finite(),
                "positive",
            ),
            (
                "damping",
                self.damping,
                self.damping >= 0.0 && self.damping.is_finite(),
                ">= 0",
            ),
            (
                "friction",
                self.friction,
                self.friction >= 0.0 && self.friction.is_finite(),
                ">= 0",
            ),
            (
                "steps_per_contact",
                self.steps_per_contact,
                self.steps_per_contact >= 1.0 && self.steps_per_contact.is_finite(),
                ">= 1",
            ),
        ] {
            if !ok {
                return Err((key(&["dem", field]), format!("must be {range}, got {v}")));
            }
        }
        Ok(())
    }
}

impl Default for DemCfg {
    fn default() -> Self {
        Self {
            radius_factor: default_radius_factor(),
            stiffness: default_dem_stiffness(),
            damping: default_dem_damping(),
            friction: default_dem_friction(),
            steps_per_contact: default_steps_per_contact(),
            buoyancy: true,
        }
    }
}

fn default_radius_factor() -> f64 {
    0.25
}
fn default_dem_stiffness() -> f64 {
    5.0e5
}
fn default_dem_damping() -> f64 {
    5.0
}
fn default_dem_friction() -> f64 {
    0.5
}
fn default_steps_per_contact() -> f64 {
    30.0
}
fn default_true() -> bool {
    true
}
