//! Vessels sampled into wall particles and fluid lattices: the converter (a
//! vertical body of revolution: bottom, lower cone, barrel, optional upper
//! cone) and the rotating drum (a horizontal cylinder). Both are swept from a
//! meridian profile, so one offset-and-sample routine serves both. Their
//! dimensions are the case's `[boundary.converter]` and `[boundary.drum]`
//! tables (`crate::case`).

mod converter;
mod drum;
mod profile;

use crate::Real;
use crate::case::{Case, ConverterCfg, DrumAxis, DrumCfg, Shape};
use crate::geometry;
use crate::physics::sloshing::{self, Mode};

/// The vessel the walls sample: where fills go and what counts as leakage.
pub enum Vessel {
    None,
    Converter(ConverterCfg),
    Drum(DrumCfg),
    Box {
        min: [Real; 3],
        max: [Real; 3],
        open_top: bool,
        periodic: [bool; 3],
    },
}

impl Vessel {
    pub fn of(case: &Case) -> Self {
        let b = &case.boundary;
        match b.shape {
            Shape::None => Vessel::None,
            Shape::Box => Vessel::Box {
                min: b.min,
                max: b.max,
                open_top: b.open_top,
                periodic: [0, 1, 2].map(|a| case.domain.is_periodic(a)),
            },
            Shape::Converter => Vessel::Converter(b.converter.clone().unwrap_or_default()),
            Shape::Drum => Vessel::Drum(b.drum.clone().expect("validated drum table")),
        }
    }

    pub fn walls(&self, spacing: Real, layers: u32, periodic: [bool; 3]) -> Vec<[Real; 3]> {
        match self {
            Vessel::None => Vec::new(),
            Vessel::Box {
                min, max, open_top, ..
            } => geometry::box_walls(*min, *max, spacing, layers, *open_top, periodic),
            Vessel::Converter(c) => c.walls(spacing, layers),
            Vessel::Drum(d) => d.walls(spacing, layers),
        }
    }

    /// A lattice of spacing `dx` filling the vessel up to `height`.
    pub fn fill(&self, dx: Real, height: Real) -> Vec<[Real; 3]> {
        match self {
            Vessel::None => Vec::new(),
            Vessel::Box { min, max, .. } => {
                if height <= min[2] {
                    return Vec::new();
                }
                geometry::lattice_block(*min, [max[0], max[1], height.min(max[2])], dx)
            }
            Vessel::Converter(c) => c.fill(dx, height),
            Vessel::Drum(d) => d.fill(dx, height),
        }
    }

    /// Whether a point lies behind the wall, beyond `depth` from its inner
    /// face: a particle there has leaked through (an open top is no wall).
    /// The grown vessel is built once, for a test of every particle.
    /// Whether fluid leaving the domain through its top has left the
    /// vessel the way it is meant to (an open box, the converter's mouth).
    pub fn open_top(&self) -> bool {
        match self {
            Vessel::Box { open_top, .. } => *open_top,
            Vessel::Converter(_) => true,
            Vessel::Drum(_) | Vessel::None => false,
        }
    }

    pub fn leak_test(&self, depth: Real) -> Box<dyn Fn([Real; 3]) -> bool + Sync + '_> {
        match self {
            Vessel::None => Box::new(|_| false),
            Vessel::Box {
                min,
                max,
                open_top,
                periodic,
            } => Box::new(move |p| {
                (0..3).any(|a| {
                    !periodic[a]
                        && (p[a] < min[a] - depth
                            || (p[a] > max[a] + depth && !(a == 2 && *open_top)))
                })
            }),
            // The vessel grown by `depth` all round (radii out, floor down):
            // outside it and below the open top, a particle is in or behind the wall.
            Vessel::Converter(c) => {
                let inside = ConverterCfg {
                    floor_z: c.floor_z - depth,
                    bottom_radius: c.bottom_radius + depth,
                    barrel_radius: c.barrel_radius + depth,
                    mouth_radius: c.mouth_radius.map(|r| r + depth),
                    ..c.clone()
                }
                .inside_test();
                let top = c.top();
                Box::new(move |p| p[2] < top && !inside(p))
            }
            Vessel::Drum(d) => {
                let inside = DrumCfg {
                    radius: d.radius + depth,
                    length: d.length + if d.end_caps { 2.0 * depth } else { 0.0 },
                    ..d.clone()
                }
                .inside_test();
                let along = match d.axis {
                    DrumAxis::X => 0,
                    DrumAxis::Y => 1,
                };
                Box::new(move |p| {
                    let open_end =
                        !d.end_caps && (p[along] - d.centre[along]).abs() > 0.5 * d.length;
                    !open_end && !inside(p)
                })
            }
        }
    }

    /// The sloshing modes of a bath whose still surface lies at `level`
    /// (`crate::physics::sloshing`), up to `f_max`, with the tank they were
    /// computed for: a box as itself (the even modes a central jet
    /// excites); a converter as the upright cylinder of its free surface's
    /// radius and the bath's depth, an approximation that leaves out the
    /// lower cone. `None` without a vessel, for the drum, or with the level
    /// outside the vessel.
    pub fn sloshing_modes(&self, level: Real, g: Real, f_max: Real) -> Option<(String, Vec<Mode>)> {
        match self {
            Vessel::Box { min, max, .. } if level > min[2] => {
                let (lx, ly, depth) = (max[0] - min[0], max[1] - min[1], level - min[2]);
                Some((
                    format!("a {lx:.3} x {ly:.3} m box {depth:.3} m deep (m, n even)"),
                    sloshing::rectangular(lx, ly, depth, g, f_max),
                ))
            }
            Vessel::Converter(c) => {
                let radius = c.radius_at(level)?;
                let depth = level - c.lowest_z();
                (depth > 0.0).then(|| {
                    (
                        format!("a cylinder r = {radius:.3} m, {depth:.3} m deep (cone left out)"),
                        sloshing::cylindrical(radius, depth, g, f_max),
                    )
                })
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests;
