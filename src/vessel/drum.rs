//! The drum's geometry: its profile and its rigid rotation.

use super::profile::{FILL_CLEARANCE, Piece, Revolved, lattice, layer_count};
use crate::Real;
use crate::case::{DrumAxis, DrumCfg};
use crate::math::{cross, dot, sub};
use crate::particles::Vec3s;

impl DrumAxis {
    /// Right-handed frame (e1, e2, axis) with the axis last.
    fn frame(self) -> [[Real; 3]; 3] {
        let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        match self {
            DrumAxis::X => [y, z, x],
            DrumAxis::Y => [z, x, y],
        }
    }
}

impl DrumCfg {
    /// The drum as a profile in (r, a), a along the axis: cap, mantle, cap.
    fn revolved(&self) -> Revolved {
        let (r, h) = (self.radius, 0.5 * self.length);
        let mantle = Piece::Line([r, -h], [r, h]);
        let profile = if self.end_caps {
            vec![
                Piece::Line([0.0, -h], [r, -h]),
                mantle,
                Piece::Line([r, h], [0.0, h]),
            ]
        } else {
            vec![mantle]
        };
        Revolved {
            origin: self.centre,
            frame: self.axis.frame(),
            profile,
        }
    }

    /// Whether p lies inside the drum at least `clearance` from its walls
    /// (from the mantle only, at open ends).
    pub fn contains(&self, p: [Real; 3], clearance: Real) -> bool {
        self.contains_in(&self.revolved(), p, clearance)
    }

    /// `contains(p, 0.0)` with the profile built once, for many points.
    pub fn inside_test(self) -> impl Fn([Real; 3]) -> bool + Sync {
        let v = self.revolved();
        move |p| self.contains_in(&v, p, 0.0)
    }

    fn contains_in(&self, v: &Revolved, p: [Real; 3], clearance: Real) -> bool {
        let [r, a] = v.local(p);
        r <= self.radius && a.abs() <= 0.5 * self.length && v.distance([r, a]) >= clearance
    }

    /// Wall particles: layer k at (k + 1/2) spacing behind the inner surface.
    pub fn walls(&self, spacing: Real, layers: u32) -> Vec<[Real; 3]> {
        self.revolved().walls(spacing, layers)
    }

    /// Cubic lattice of the points at least half a spacing inside, up to
    /// z <= height: half a spacing in from the ends along the axis, at
    /// centre ± (i + 1/2) spacing across, from the drum's lowest point +
    /// half a spacing up.
    pub fn fill(&self, spacing: Real, height: Real) -> Vec<[Real; 3]> {
        let v = self.revolved();
        let along = match self.axis {
            DrumAxis::X => 0,
            DrumAxis::Y => 1,
        };
        let across = 1 - along;
        let n = (self.radius / spacing).ceil();
        let lo = self.centre[2] - self.radius;
        let mut start = [0.0; 3];
        let mut counts = [0; 3];
        start[along] = self.centre[along] - 0.5 * self.length + 0.5 * spacing;
        counts[along] = (self.length / spacing + 1e-9).floor() as usize;
        start[across] = self.centre[across] - (n - 0.5) * spacing;
        counts[across] = 2 * n as usize;
        start[2] = lo + 0.5 * spacing;
        counts[2] = layer_count(height.min(self.centre[2] + self.radius) - lo, spacing);
        lattice(start, counts, spacing, |p| {
            self.contains_in(&v, p, FILL_CLEARANCE * spacing)
        })
    }

    /// Box holding the wall layers out to their outer face, `layers` spacings
    /// behind the inner surface.
    pub fn bounds(&self, spacing: Real, layers: u32) -> ([Real; 3], [Real; 3]) {
        self.revolved().bounds(layers as Real * spacing)
    }

    /// Rigid rotation of the wall particles: each is set to its `reference`
    /// position turned by angular_velocity * t about the axis through
    /// `centre`, its velocity to omega x (p - centre). Taken from the
    /// reference every time, so round-off never accumulates into distortion.
    /// `pos` and `vel` hold exactly the drum's particles, in reference order.
    pub fn rotate(&self, reference: &[[Real; 3]], t: Real, pos: &mut Vec3s, vel: &mut Vec3s) {
        assert!(pos.len() == reference.len() && vel.len() == reference.len());
        let k = self.axis.frame()[2];
        let w = self.angular_velocity;
        let (s, c) = (w * t).sin_cos();
        for (i, p) in reference.iter().enumerate() {
            let d = sub(*p, self.centre);
            let (kxd, kd) = (cross(k, d), dot(k, d));
            // Rodrigues' formula.
            let r: [Real; 3] =
                std::array::from_fn(|a| d[a] * c + kxd[a] * s + k[a] * kd * (1.0 - c));
            pos.set(i, std::array::from_fn(|a| self.centre[a] + r[a]));
            vel.set(i, cross(k, r).map(|v| w * v));
        }
    }
}
