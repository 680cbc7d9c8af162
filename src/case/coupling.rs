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
    /// A gas dispersed in a liquid as bubbles smaller than the liquid's
    /// resolution (a tuyere's plume): no contact, the gas moves through the
    /// liquid under its buoyancy and added mass and the drag of a bubble of
    /// its particle's volume, whose reaction the liquid feels
    /// (`physics::drag`).
    Dispersed,
}

/// One `[[interaction]]`: the model of a phase pair and, for a DEM pair,
/// the `[dem]` contact constants this pair sets for itself (a bubble in
/// water slides without friction where a jet's gas on the bath does not).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionCfg {
    pub phases: [String; 2],
    pub model: PairModel,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
}

impl InteractionCfg {
    /// The keys this entry sets of `[dem]`'s contact constants.
    fn overrides(&self) -> [(&'static str, Option<f64>); 3] {
        [
            ("stiffness", self.stiffness),
            ("damping", self.damping),
            ("friction", self.friction),
        ]
    }

    /// Whether this entry is about phases `a` and `b`, in either order.
    pub fn pairs(&self, a: &str, b: &str) -> bool {
        (self.phases[0] == a && self.phases[1] == b) || (self.phases[0] == b && self.phases[1] == a)
    }

    /// `dem` with this entry's overrides applied.
    pub fn contact(&self, dem: &DemCfg) -> DemCfg {
        DemCfg {
            stiffness: self.stiffness.unwrap_or(dem.stiffness),
            damping: self.damping.unwrap_or(dem.damping),
            friction: self.friction.unwrap_or(dem.friction),
            ..dem.clone()
        }
    }

    /// Contact constants only on a DEM pair, each in `[dem]`'s range; `i`
    /// is the entry's index for the key.
    pub(super) fn check(&self, i: usize, dem: &DemCfg) -> Result<(), Invalid> {
        let index = i.to_string();
        for (field, v) in self.overrides() {
            if v.is_some() && self.model != PairModel::Dem {
                return Err((
                    key(&["interaction", &index, field]),
                    format!(
                        "a contact constant applies only to model = \"dem\", not {:?}",
                        self.model
                    ),
                ));
            }
        }
        self.contact(dem).check_at(&["interaction", &index])
    }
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
    /// The thesis scheme's density sum of a phase also counts its heavier
    /// DEM partners, as it counts the walls (`physics::interface`). Off:
    /// the thesis as written.
    #[serde(default)]
    pub density_completion: bool,
}

impl DemCfg {
    pub(super) fn check(&self) -> Result<(), Invalid> {
        self.check_at(&["dem"])
    }

    /// Each constant in its range, an error naming the key under `table`.
    fn check_at(&self, table: &[&str]) -> Result<(), Invalid> {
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
                let path: Vec<&str> = table.iter().copied().chain([field]).collect();
                return Err((key(&path), format!("must be {range}, got {v}")));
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
            density_completion: false,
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
