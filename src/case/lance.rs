//! The gas sources: `[[lance]]` tables (a star of nozzles above the bath,
//! thesis section 5.6) and `[[tuyere]]` tables (bottom stirring).

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::check::Invalid;
use crate::Real;
use crate::math::dot;
use serde::{Deserialize, Serialize};

/// A top-blown lance: `nozzles` exits on a circle around the lance axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LanceCfg {
    /// The gas phase seeded (e.g. "oxygen").
    pub phase: String,
    /// x, y of the lance axis.
    #[serde(default)]
    pub axis: [Real; 2],
    /// Absolute height of the nozzle exits (give this or `height`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_z: Option<Real>,
    /// Height of the nozzle exits above the still bath level.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<Real>,
    /// The thesis uses a star of six.
    #[serde(default = "default_nozzles")]
    pub nozzles: u32,
    /// Angle of each nozzle axis from the vertical, tilted outwards. The thesis
    /// blows straight down; industrial lances use 12 to 17.5 degrees.
    #[serde(default)]
    pub inclination_deg: Real,
    #[serde(default = "default_circle_radius")]
    pub nozzle_circle_radius: Real,
    /// Exit diameter of each nozzle (the thesis' throat, 7 mm).
    #[serde(default = "default_nozzle_diameter")]
    pub nozzle_diameter: Real,
    /// Exit speed of the seeded particles (m/s, thesis about 7); default: the
    /// real exit speed from `flow_rate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<Real>,
    /// The thesis' jet: a uniform random velocity of this half-width (m/s)
    /// added on each axis transverse to the nozzle. Give this or
    /// `spreading_rate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_spread: Option<Real>,
    /// The free round jet's spreading rate d r_half / dx, r_half the radius
    /// where the mean velocity is half the centre-line one: each particle
    /// leaves at a Gaussian angle to the axis, so that the jet's momentum
    /// flux spreads as a free turbulent jet's does. Default (when neither
    /// this nor `speed_spread` is given): 0.094, Hussein, Capp & George
    /// (1994), J. Fluid Mech. 258: 31.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spreading_rate: Option<Real>,
    /// Seeded particles per second, all nozzles together.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<Real>,
    /// Seeded gas mass per second (kg/s), all nozzles together.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_rate: Option<Real>,
    /// Real gas volume flow of all nozzles (m^3/s at `gas_density`): the
    /// simulation then matches the real momentum flow.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow_rate: Option<Real>,
    /// Density of the real gas at the exit (kg/m^3), with `flow_rate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gas_density: Option<Real>,
    #[serde(default)]
    pub start_time: Real,
    /// Default: the lance never stops.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_time: Option<Real>,
}

/// Bottom stirring: a single nozzle in the floor, blowing upward by default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuyereCfg {
    pub phase: String,
    /// Centre of the exit disc.
    pub position: [Real; 3],
    #[serde(default = "default_up")]
    pub direction: [Real; 3],
    pub diameter: Real,
    pub speed: Real,
    #[serde(default = "default_spread")]
    pub speed_spread: Real,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<Real>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_rate: Option<Real>,
    #[serde(default)]
    pub start_time: Real,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_time: Option<Real>,
}

fn default_nozzles() -> u32 {
    6
}
fn default_circle_radius() -> Real {
    0.035
}
fn default_nozzle_diameter() -> Real {
    0.007
}
fn default_spread() -> Real {
    0.08
}
fn default_up() -> [Real; 3] {
    [0.0, 0.0, 1.0]
}

fn bad(key: &str, message: String) -> Result<(), Invalid> {
    Err((vec![key.to_string()], message))
}

fn positive(key: &str, v: Real) -> Result<(), Invalid> {
    if !(v > 0.0 && v.is_finite()) {
        return bad(key, format!("must be a positive number, got {v}"));
    }
    Ok(())
}

fn positive_opt(key: &str, v: Option<Real>) -> Result<(), Invalid> {
    v.map_or(Ok(()), |v| positive(key, v))
}

/// Checks shared by lances and tuyeres.
fn check_common(spread: Real, start: Real, end: Option<Real>) -> Result<(), Invalid> {
    if !(spread >= 0.0 && spread.is_finite()) {
        return bad("speed_spread", format!("must be >= 0, got {spread}"));
    }
    if !(start >= 0.0 && start.is_finite()) {
        return bad("start_time", format!("must be >= 0, got {start}"));
    }
    if let Some(e) = end
        && !(e > start && e.is_finite())
    {
        return bad(
            "end_time",
            format!("must be after start_time ({start}), got {e}"),
        );
    }
    Ok(())
}

/// The key of the second rate given, if more than one is.
fn second_rate(given: &[(&str, bool)]) -> Option<String> {
    let mut keys = given.iter().filter(|(_, g)| *g).map(|(k, _)| *k);
    keys.next()?;
    keys.next().map(str::to_string)
}

/// The free round jet's spreading rate that a lance takes by default:
/// Hussein, Capp & George (1994), from hot-wire and laser-Doppler profiles
/// of a round air jet (Panchapakesan & Lumley 1993: 0.096).
pub const FREE_JET_SPREADING_RATE: Real = 0.094;

/// How a nozzle's particles spread about its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spread {
    /// The thesis' jet: a uniform transverse velocity of this half-width
    /// (m/s) per axis.
    Uniform(Real),
    /// A free round jet of this spreading rate d r_half / dx.
    FreeJet(Real),
}

impl LanceCfg {
    pub fn spread(&self) -> Spread {
        match (self.speed_spread, self.spreading_rate) {
            (Some(half), _) => Spread::Uniform(half),
            (None, rate) => Spread::FreeJet(rate.unwrap_or(FREE_JET_SPREADING_RATE)),
        }
    }

    /// The key path (relative to the lance table) and message of the first problem.
    pub fn check(&self) -> Result<(), Invalid> {
        if self.phase.trim().is_empty() {
            return bad("phase", "must name the gas phase to seed".into());
        }
        if self.axis.iter().any(|a| !a.is_finite()) {
            return bad("axis", "must be finite".into());
        }
        match (self.tip_z, self.height) {
            (Some(_), Some(_)) => {
                return bad(
                    "height",
                    "give either tip_z (absolute) or height (above the bath), not both".into(),
                );
            }
            (None, None) => {
                return bad(
                    "height",
                    "give the nozzle height: tip_z (absolute) or height (above the bath)".into(),
                );
            }
            (Some(z), None) if !z.is_finite() => {
                return bad("tip_z", format!("must be finite, got {z}"));
            }
            (None, Some(h)) => positive("height", h)?,
            _ => {}
        }
        if self.nozzles < 1 {
            return bad("nozzles", "a lance needs at least one nozzle".into());
        }
        let inc = self.inclination_deg;
        if !(0.0..90.0).contains(&inc) {
            return bad(
                "inclination_deg",
                format!("must lie in [0, 90) degrees from the vertical, got {inc}"),
            );
        }
        let r = self.nozzle_circle_radius;
        if !(r >= 0.0 && r.is_finite()) {
            return bad("nozzle_circle_radius", format!("must be >= 0, got {r}"));
        }
        if self.nozzles > 1 && r == 0.0 {
            return bad(
                "nozzle_circle_radius",
                "must be positive for more than one nozzle, or the exits coincide".into(),
            );
        }
        positive("nozzle_diameter", self.nozzle_diameter)?;
        positive_opt("speed", self.speed)?;
        positive_opt("rate", self.rate)?;
        positive_opt("mass_rate", self.mass_rate)?;
        positive_opt("flow_rate", self.flow_rate)?;
        positive_opt("gas_density", self.gas_density)?;
        let physical = self.flow_rate.is_some() || self.gas_density.is_some();
        if let Some(key) = second_rate(&[
            ("rate", self.rate.is_some()),
            ("mass_rate", self.mass_rate.is_some()),
            ("flow_rate", physical),
        ]) {
            return bad(
                &key,
                "give one rate only: rate, mass_rate, or flow_rate with gas_density".into(),
            );
        }
        match (self.flow_rate, self.gas_density) {
            (Some(_), None) => {
                return bad(
                    "gas_density",
                    "flow_rate needs gas_density, the real gas density at the exit".into(),
                );
            }
            (None, Some(_)) => {
                return bad(
                    "flow_rate",
                    "gas_density is only used with flow_rate, the real volume flow".into(),
                );
            }
            _ => {}
        }
        if self.speed.is_none() && self.flow_rate.is_none() {
            return bad(
                "speed",
                "give the jet exit speed, or flow_rate and gas_density to derive it".into(),
            );
        }
        if self.speed_spread.is_some() && self.spreading_rate.is_some() {
            return bad(
                "spreading_rate",
                "give speed_spread (the thesis' uniform spread) or spreading_rate (a free \
                 round jet's), not both"
                    .into(),
            );
        }
        if let Some(s) = self.spreading_rate
            && !(s > 0.0 && s < 1.0)
        {
            return bad(
                "spreading_rate",
                format!("must lie in (0, 1) (free round jets: about 0.094), got {s}"),
            );
        }
        check_common(
            self.speed_spread.unwrap_or(0.0),
            self.start_time,
            self.end_time,
        )
    }
}

impl TuyereCfg {
    /// Particles per second for gas particles of `particle_mass`: `rate`,
    /// or `mass_rate` in particles; None for one batch of the disc per step.
    pub fn particle_rate(&self, particle_mass: Real) -> Option<Real> {
        self.rate.or(self.mass_rate.map(|mr| mr / particle_mass))
    }

    /// The key path (relative to the tuyere table) and message of the first problem.
    pub fn check(&self) -> Result<(), Invalid> {
        if self.phase.trim().is_empty() {
            return bad("phase", "must name the gas phase to seed".into());
        }
        if self.position.iter().any(|a| !a.is_finite()) {
            return bad("position", "must be finite".into());
        }
        let d = self.direction;
        if !d.iter().all(|a| a.is_finite()) || dot(d, d) == 0.0 {
            return bad("direction", "must be a finite, non-zero vector".into());
        }
        positive("diameter", self.diameter)?;
        positive("speed", self.speed)?;
        positive_opt("rate", self.rate)?;
        positive_opt("mass_rate", self.mass_rate)?;
        if self.rate.is_some() && self.mass_rate.is_some() {
            return bad("mass_rate", "give one rate only: rate or mass_rate".into());
        }
        check_common(self.speed_spread, self.start_time, self.end_time)
    }
}
