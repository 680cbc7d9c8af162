//! The converter's geometry: its cross-sections and its profile.

use super::profile::{FILL_CLEARANCE, Piece, Revolved, lattice, layer_count};
use crate::Real;
use crate::case::{Bottom, ConverterCfg};
use std::f64::consts::FRAC_PI_2;

impl ConverterCfg {
    /// (mouth_radius, top_z) when the vessel has an upper cone.
    fn mouth(&self) -> Option<(Real, Real)> {
        self.mouth_radius.zip(self.top_z)
    }

    /// (height of the centre, radius) of the sphere of a dished bottom.
    fn dish(&self) -> Option<(Real, Real)> {
        (self.bottom == Bottom::Dished).then(|| {
            let (b, d) = (self.bottom_radius, self.dish_depth);
            let radius = (b * b + d * d) / (2.0 * d);
            (self.floor_z - d + radius, radius)
        })
    }

    /// Height of the lowest point of the inner surface.
    pub fn lowest_z(&self) -> Real {
        match self.bottom {
            Bottom::Flat => self.floor_z,
            Bottom::Dished => self.floor_z - self.dish_depth,
        }
    }

    /// Height of the open top: the mouth, or the barrel's top edge.
    pub fn top(&self) -> Real {
        self.mouth().map_or(self.barrel_top_z, |(_, t)| t)
    }

    /// Radius of the horizontal cross-section of the inside at height z (for
    /// a dished bottom below `floor_z`, that of the cap); None outside
    /// [lowest_z, top].
    pub fn radius_at(&self, z: Real) -> Option<Real> {
        if !(z >= self.lowest_z() && z <= self.top()) {
            return None;
        }
        let lerp = |z0: Real, r0: Real, z1: Real, r1: Real| r0 + (r1 - r0) * (z - z0) / (z1 - z0);
        Some(
            if let Some((zc, rs)) = self.dish()
                && z < self.floor_z
            {
                (rs * rs - (z - zc).powi(2)).max(0.0).sqrt()
            } else if z <= self.cone_top_z {
                lerp(
                    self.floor_z,
                    self.bottom_radius,
                    self.cone_top_z,
                    self.barrel_radius,
                )
            } else if z <= self.barrel_top_z {
                self.barrel_radius
            } else {
                // Above the barrel only when there is an upper cone.
                self.mouth().map_or(self.barrel_radius, |(m, t)| {
                    lerp(self.barrel_top_z, self.barrel_radius, t, m)
                })
            },
        )
    }

    /// The vessel as a profile in (r, z), from the bottom centre up.
    fn revolved(&self) -> Revolved {
        let (f, b) = (self.floor_z, self.bottom_radius);
        let (br, ct, bt) = (self.barrel_radius, self.cone_top_z, self.barrel_top_z);
        let mut profile = vec![match self.dish() {
            None => Piece::Line([0.0, f], [b, f]),
            Some((zc, radius)) => Piece::Arc {
                centre: [0.0, zc],
                radius,
                from: -FRAC_PI_2,
                to: (f - zc).atan2(b),
            },
        }];
        profile.push(Piece::Line([b, f], [br, ct]));
        profile.push(Piece::Line([br, ct], [br, bt]));
        if let Some((m, t)) = self.mouth() {
            profile.push(Piece::Line([br, bt], [m, t]));
        }
        Revolved {
            origin: [self.axis[0], self.axis[1], 0.0],
            frame: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            profile,
        }
    }

    /// Whether p lies inside the vessel (below its open top) at least
    /// `clearance` from the inner surface.
    pub fn contains(&self, p: [Real; 3], clearance: Real) -> bool {
        self.contains_in(&self.revolved(), p, clearance)
    }

    /// `contains(p, 0.0)` with the profile built once, for many points.
    pub fn inside_test(self) -> impl Fn([Real; 3]) -> bool + Sync {
        let v = self.revolved();
        move |p| self.contains_in(&v, p, 0.0)
    }

    fn contains_in(&self, v: &Revolved, p: [Real; 3], clearance: Real) -> bool {
        let [r, z] = v.local(p);
        self.radius_at(z).is_some_and(|rad| r <= rad) && v.distance([r, z]) >= clearance
    }

    /// Wall particles: layer k at (k + 1/2) spacing behind the inner surface,
    /// in rings about `spacing` apart, the top left open.
    pub fn walls(&self, spacing: Real, layers: u32) -> Vec<[Real; 3]> {
        self.revolved().walls(spacing, layers)
    }

    /// Cubic lattice of the points at least half a spacing inside, up to
    /// z <= height: at axis ± (i + 1/2) spacing across, lowest_z + (k + 1/2)
    /// spacing up, so a flat bottom is met like a box face.
    pub fn fill(&self, spacing: Real, height: Real) -> Vec<[Real; 3]> {
        let v = self.revolved();
        let n = (self.bottom_radius.max(self.barrel_radius) / spacing).ceil();
        let lo = self.lowest_z();
        let start = [
            self.axis[0] - (n - 0.5) * spacing,
            self.axis[1] - (n - 0.5) * spacing,
            lo + 0.5 * spacing,
        ];
        let across = 2 * n as usize;
        let counts = [
            across,
            across,
            layer_count(height.min(self.top()) - lo, spacing),
        ];
        lattice(start, counts, spacing, |p| {
            self.contains_in(&v, p, FILL_CLEARANCE * spacing)
        })
    }

    /// Box holding the wall layers out to their outer face, `layers` spacings
    /// behind the inner surface.
    pub fn bounds(&self, spacing: Real, layers: u32) -> ([Real; 3], [Real; 3]) {
        self.revolved().bounds(layers as Real * spacing)
    }
}
