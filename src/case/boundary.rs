//! The `[boundary]` table: the vessel whose walls the wall particles
//! sample (a box, the converter of `[boundary.converter]` or the drum of
//! `[boundary.drum]`), their layers and slip. The shapes' geometry is in
//! `crate::vessel`.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::check::{Invalid, bad, within};
use crate::Real;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    None,
    Box,
    /// The parametric vessel of `[boundary.converter]`, axis vertical.
    Converter,
    /// The horizontal rotating cylinder of `[boundary.drum]`.
    Drum,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Slip {
    NoSlip,
    FreeSlip,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundaryCfg {
    #[serde(default = "default_shape")]
    pub shape: Shape,
    #[serde(default)]
    pub min: [f64; 3],
    #[serde(default)]
    pub max: [f64; 3],
    #[serde(default)]
    pub open_top: bool,
    /// Number of wall particle layers behind each face.
    #[serde(default = "default_layers")]
    pub layers: u32,
    /// Wall particle spacing; default: the smallest phase spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    #[serde(default = "default_slip")]
    pub slip: Slip,
    /// Dimensions of the converter (default: the thesis' 1:4 model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub converter: Option<ConverterCfg>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drum: Option<DrumCfg>,
}

impl BoundaryCfg {
    /// The shape's own table, the wall spacing (below the support `h`) and layers.
    pub(super) fn check(&self, h: Real) -> Result<(), Invalid> {
        match self.shape {
            Shape::Converter => within(
                &["boundary", "converter"],
                self.converter.clone().unwrap_or_default().check(),
            )?,
            Shape::Drum => match &self.drum {
                Some(d) => within(&["boundary", "drum"], d.check())?,
                None => {
                    return bad(
                        &["boundary", "drum"],
                        "shape = \"drum\" needs a [boundary.drum] table (centre, radius, length)"
                            .into(),
                    );
                }
            },
            Shape::Box | Shape::None => {}
        }
        if self.shape != Shape::None
            && let Some(sp) = self.spacing
            && (!(sp > 0.0) || sp >= h)
        {
            return bad(
                &["boundary", "spacing"],
                format!("must be positive and below h = {h}, got {sp}"),
            );
        }
        if self.shape != Shape::None && self.layers == 0 {
            return bad(&["boundary", "layers"], "must be at least 1".into());
        }
        if self.shape == Shape::Box {
            for a in 0..3 {
                if !(self.max[a] > self.min[a]) {
                    return bad(
                        &["boundary", "max"],
                        format!("must exceed boundary.min on every axis (axis {a})"),
                    );
                }
            }
        }
        Ok(())
    }
}

impl Default for BoundaryCfg {
    fn default() -> Self {
        Self {
            shape: Shape::None,
            min: [0.0; 3],
            max: [0.0; 3],
            open_top: false,
            layers: 2,
            spacing: None,
            slip: Slip::NoSlip,
            converter: None,
            drum: None,
        }
    }
}

fn default_shape() -> Shape {
    Shape::None
}
fn default_layers() -> u32 {
    2
}
fn default_slip() -> Slip {
    Slip::NoSlip
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Bottom {
    #[default]
    Flat,
    /// A spherical cap: rim at `floor_z`, centre `dish_depth` lower.
    Dished,
}

/// The converter: a vertical body of revolution, open at the top. Lengths in
/// m, all of the inner (fluid-side) surface. From the bottom up: the bottom
/// (flat at `floor_z`, or a spherical cap whose rim is the circle of radius
/// `bottom_radius` at `floor_z` and whose centre lies `dish_depth` lower),
/// the lower cone from (`bottom_radius`, `floor_z`) to (`barrel_radius`,
/// `cone_top_z`), the barrel up to `barrel_top_z` and, when `mouth_radius`
/// and `top_z` are set, an upper cone narrowing to the mouth at `top_z`.
/// An empty table is the thesis' 1:4 model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConverterCfg {
    /// x, y of the vertical axis.
    pub axis: [Real; 2],
    pub floor_z: Real,
    pub bottom: Bottom,
    pub dish_depth: Real,
    pub bottom_radius: Real,
    pub cone_top_z: Real,
    pub barrel_radius: Real,
    pub barrel_top_z: Real,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mouth_radius: Option<Real>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub top_z: Option<Real>,
}

impl Default for ConverterCfg {
    fn default() -> Self {
        Self {
            axis: [0.0, 0.0],
            floor_z: 0.03,
            bottom: Bottom::Flat,
            dish_depth: 0.05,
            bottom_radius: 0.4125,
            cone_top_z: 0.53,
            barrel_radius: 0.725,
            barrel_top_z: 1.0,
            mouth_radius: None,
            top_z: None,
        }
    }
}

impl ConverterCfg {
    /// Checks the types cannot express; the key is relative to this table.
    pub fn check(&self) -> Result<(), Invalid> {
        let bad = |k: &str, m: String| Err((vec![k.to_string()], m));
        if !self.axis.iter().all(|v| v.is_finite()) {
            return bad("axis", "must be finite".into());
        }
        if !self.floor_z.is_finite() {
            return bad("floor_z", "must be finite".into());
        }
        for (k, v) in [
            ("bottom_radius", self.bottom_radius),
            ("barrel_radius", self.barrel_radius),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(k, format!("must be a positive length, got {v}"));
            }
        }
        if !(self.cone_top_z > self.floor_z && self.cone_top_z.is_finite()) {
            return bad(
                "cone_top_z",
                format!(
                    "must lie above floor_z = {}, got {}",
                    self.floor_z, self.cone_top_z
                ),
            );
        }
        if !(self.barrel_top_z > self.cone_top_z && self.barrel_top_z.is_finite()) {
            return bad(
                "barrel_top_z",
                format!(
                    "must lie above cone_top_z = {}, got {}",
                    self.cone_top_z, self.barrel_top_z
                ),
            );
        }
        // Only a dished bottom uses the depth. A cap deeper than its radius
        // would be more than a hemisphere, overhanging the cone.
        if self.bottom == Bottom::Dished
            && !(self.dish_depth > 0.0 && self.dish_depth < self.bottom_radius)
        {
            return bad(
                "dish_depth",
                format!(
                    "a dished bottom needs a depth in (0, bottom_radius = {}), got {}",
                    self.bottom_radius, self.dish_depth
                ),
            );
        }
        match (self.mouth_radius, self.top_z) {
            (None, None) => {}
            (Some(_), None) => return bad("top_z", "must be given with mouth_radius".into()),
            (None, Some(_)) => return bad("mouth_radius", "must be given with top_z".into()),
            (Some(m), Some(t)) => {
                if !(m > 0.0 && m < self.barrel_radius) {
                    return bad(
                        "mouth_radius",
                        format!(
                            "must lie in (0, barrel_radius = {}), got {m}",
                            self.barrel_radius
                        ),
                    );
                }
                if !(t > self.barrel_top_z && t.is_finite()) {
                    return bad(
                        "top_z",
                        format!(
                            "must lie above barrel_top_z = {}, got {t}",
                            self.barrel_top_z
                        ),
                    );
                }
            }
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DrumAxis {
    X,
    #[default]
    Y,
}

/// The rotating drum (the original code's mill): a horizontal cylinder of
/// inner `radius` and `length` centred on `centre`, turning at
/// `angular_velocity` (rad/s, right-handed about `axis`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrumCfg {
    pub centre: [Real; 3],
    #[serde(default)]
    pub axis: DrumAxis,
    pub radius: Real,
    pub length: Real,
    #[serde(default)]
    pub angular_velocity: Real,
    /// Closed flat discs at both ends.
    #[serde(default = "default_true")]
    pub end_caps: bool,
}

fn default_true() -> bool {
    true
}

impl DrumCfg {
    /// Checks the types cannot express; the key is relative to this table.
    pub fn check(&self) -> Result<(), Invalid> {
        let bad = |k: &str, m: String| Err((vec![k.to_string()], m));
        if !self.centre.iter().all(|v| v.is_finite()) {
            return bad("centre", "must be finite".into());
        }
        for (k, v) in [("radius", self.radius), ("length", self.length)] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(k, format!("must be a positive length, got {v}"));
            }
        }
        if !self.angular_velocity.is_finite() {
            return bad("angular_velocity", "must be finite".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converter_and_drum_checks_name_the_bad_key() {
        for (table, key) in [
            ("barrel_radius = -1.0", "barrel_radius"),
            ("bottom_radius = nan", "bottom_radius"),
            ("axis = [0.0, inf]", "axis"),
            ("cone_top_z = 0.0", "cone_top_z"),
            ("barrel_top_z = 0.5", "barrel_top_z"),
            ("bottom = \"dished\"\ndish_depth = 0.5", "dish_depth"),
            ("bottom = \"dished\"\ndish_depth = -0.01", "dish_depth"),
            ("bottom = \"dished\"\ndish_depth = 0.0", "dish_depth"),
            ("mouth_radius = 0.3", "top_z"),
            ("top_z = 1.2", "mouth_radius"),
            ("mouth_radius = 0.8\ntop_z = 1.2", "mouth_radius"),
            ("mouth_radius = 0.3\ntop_z = 0.9", "top_z"),
        ] {
            let c: ConverterCfg = toml::from_str(table).unwrap();
            let (path, msg) = c.check().unwrap_err();
            assert_eq!(path, vec![key.to_string()], "{table}: {msg}");
        }
        // A flat bottom ignores the depth, so a narrow one is fine.
        let narrow: ConverterCfg = toml::from_str("bottom_radius = 0.04").unwrap();
        assert!(narrow.check().is_ok());
        let drum = DrumCfg {
            centre: [0.0; 3],
            axis: DrumAxis::Y,
            radius: 0.2,
            length: 0.1,
            angular_velocity: 1.0,
            end_caps: true,
        };
        assert!(drum.check().is_ok());
        for (c, key) in [
            (
                DrumCfg {
                    radius: 0.0,
                    ..drum.clone()
                },
                "radius",
            ),
            (
                DrumCfg {
                    length: Real::NAN,
                    ..drum.clone()
                },
                "length",
            ),
            (
                DrumCfg {
                    centre: [Real::NAN, 0.0, 0.0],
                    ..drum.clone()
                },
                "centre",
            ),
            (
                DrumCfg {
                    angular_velocity: Real::INFINITY,
                    ..drum
                },
                "angular_velocity",
            ),
        ] {
            assert_eq!(c.check().unwrap_err().0, vec![key.to_string()]);
        }
    }

    #[test]
    fn drum_table_defaults() {
        let d: DrumCfg =
            toml::from_str("centre = [0.0, 0.0, 0.3]\nradius = 0.2\nlength = 0.1").unwrap();
        assert_eq!(
            (d.axis, d.angular_velocity, d.end_caps),
            (DrumAxis::Y, 0.0, true)
        );
        let x: DrumCfg =
            toml::from_str("centre = [0.0, 0.0, 0.3]\nradius = 0.2\nlength = 0.1\naxis = \"x\"")
                .unwrap();
        assert_eq!(x.axis, DrumAxis::X);
        assert!(toml::from_str::<DrumCfg>("centre = [0.0, 0.0, 0.3]\nradius = 0.2").is_err());
    }
}
