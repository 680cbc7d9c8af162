//! Vessels sampled into wall particles and fluid lattices: the converter (a
//! vertical body of revolution: bottom, lower cone, barrel, optional upper
//! cone) and the rotating drum (a horizontal cylinder). Both are swept from a
//! meridian profile, so one offset-and-sample routine serves both. Their
//! dimensions are the case's `[boundary.converter]` and `[boundary.drum]`
//! tables (`crate::case`).

use crate::Real;
use crate::case::{Bottom, Case, ConverterCfg, DrumAxis, DrumCfg, Shape};
use crate::geometry;
use crate::math::{cross, dot, sub};
use crate::particles::Vec3s;
use std::f64::consts::{FRAC_PI_2, TAU};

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
}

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

/// A hair under half a spacing, so that lattice points exactly half a
/// spacing from a face aligned with the lattice are kept despite round-off.
const FILL_CLEARANCE: Real = 0.5 * (1.0 - 1e-9);

/// How many lattice layers at (k + 1/2) spacing fit in `extent`.
fn layer_count(extent: Real, spacing: Real) -> usize {
    (extent / spacing + 0.5 + 1e-9).floor().max(0.0) as usize
}

/// The points start + (i, j, k) spacing, i < counts[0] etc., that `keep`.
fn lattice(
    start: [Real; 3],
    counts: [usize; 3],
    spacing: Real,
    keep: impl Fn([Real; 3]) -> bool,
) -> Vec<[Real; 3]> {
    let at = |a: usize, i: usize| start[a] + i as Real * spacing;
    let mut out = Vec::new();
    for k in 0..counts[2] {
        for j in 0..counts[1] {
            for i in 0..counts[0] {
                let p = [at(0, i), at(1, j), at(2, k)];
                if keep(p) {
                    out.push(p);
                }
            }
        }
    }
    out
}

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

type P2 = [Real; 2];

fn dist2(p: P2, q: P2) -> Real {
    (p[0] - q[0]).hypot(p[1] - q[1])
}

/// Outward (wall-side) normal of a profile traversed with the fluid on its
/// left: the tangent turned clockwise.
fn wall_normal(t: P2) -> P2 {
    [t[1], -t[0]]
}

/// A piece of a meridian profile, parametrised by arc length.
#[derive(Debug, Clone, Copy)]
enum Piece {
    Line(P2, P2),
    /// Counter-clockwise about `centre` from angle `from` to `to`.
    Arc {
        centre: P2,
        radius: Real,
        from: Real,
        to: Real,
    },
}

impl Piece {
    fn len(&self) -> Real {
        match *self {
            Piece::Line(a, b) => dist2(a, b),
            Piece::Arc {
                radius, from, to, ..
            } => radius * (to - from),
        }
    }

    fn at(&self, t: Real) -> P2 {
        match *self {
            Piece::Line(a, b) => {
                let f = if self.len() > 0.0 {
                    t / self.len()
                } else {
                    0.0
                };
                [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
            }
            Piece::Arc {
                centre,
                radius,
                from,
                ..
            } => {
                let (s, c) = (from + t / radius).sin_cos();
                [centre[0] + radius * c, centre[1] + radius * s]
            }
        }
    }

    /// Unit tangent at arc length t.
    fn tangent(&self, t: Real) -> P2 {
        match *self {
            Piece::Line(a, b) => {
                let l = self.len();
                [(b[0] - a[0]) / l, (b[1] - a[1]) / l]
            }
            Piece::Arc { radius, from, .. } => {
                let (s, c) = (from + t / radius).sin_cos();
                [-s, c]
            }
        }
    }

    /// The parallel piece `d` further out on the wall side.
    fn offset(&self, d: Real) -> Piece {
        match *self {
            Piece::Line(a, b) => {
                let n = wall_normal(self.tangent(0.0));
                Piece::Line(
                    [a[0] + d * n[0], a[1] + d * n[1]],
                    [b[0] + d * n[0], b[1] + d * n[1]],
                )
            }
            // The wall lies outside a counter-clockwise arc.
            Piece::Arc {
                centre,
                radius,
                from,
                to,
            } => Piece::Arc {
                centre,
                radius: radius + d,
                from,
                to,
            },
        }
    }

    /// The part between arc lengths t0 and t1.
    fn part(&self, t0: Real, t1: Real) -> Piece {
        match *self {
            Piece::Line(..) => Piece::Line(self.at(t0), self.at(t1)),
            Piece::Arc {
                centre,
                radius,
                from,
                ..
            } => Piece::Arc {
                centre,
                radius,
                from: from + t0 / radius,
                to: from + t1 / radius,
            },
        }
    }

    /// Whether the direction at angle theta from an arc's centre falls in its sweep.
    fn in_sweep(theta: Real, from: Real, to: Real) -> bool {
        (theta - from).rem_euclid(TAU) <= to - from
    }

    fn distance(&self, p: P2) -> Real {
        match *self {
            Piece::Line(a, b) => {
                let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
                let f = ((ab[0] * ap[0] + ab[1] * ap[1]) / (ab[0] * ab[0] + ab[1] * ab[1]))
                    .clamp(0.0, 1.0);
                dist2(p, [a[0] + f * ab[0], a[1] + f * ab[1]])
            }
            Piece::Arc {
                centre,
                radius,
                from,
                to,
            } => {
                let theta = (p[1] - centre[1]).atan2(p[0] - centre[0]);
                if Self::in_sweep(theta, from, to) {
                    (dist2(p, centre) - radius).abs()
                } else {
                    dist2(p, self.at(0.0)).min(dist2(p, self.at(self.len())))
                }
            }
        }
    }

    /// [largest r, smallest a, largest a] over the piece.
    fn extent(&self) -> [Real; 3] {
        let ends = [self.at(0.0), self.at(self.len())];
        let mut e = [
            ends[0][0].max(ends[1][0]),
            ends[0][1].min(ends[1][1]),
            ends[0][1].max(ends[1][1]),
        ];
        if let Piece::Arc {
            centre,
            radius,
            from,
            to,
        } = *self
        {
            if Self::in_sweep(0.0, from, to) {
                e[0] = e[0].max(centre[0] + radius);
            }
            if Self::in_sweep(-FRAC_PI_2, from, to) {
                e[1] = e[1].min(centre[1] - radius);
            }
            if Self::in_sweep(FRAC_PI_2, from, to) {
                e[2] = e[2].max(centre[1] + radius);
            }
        }
        e
    }

    /// This offset piece cut where it comes within `d` of `next`, the
    /// profile piece after a concave joint.
    fn cut_end(&self, next: &Piece, d: Real) -> Piece {
        let l = self.len();
        let clear = |t: Real| next.distance(self.at(t)) >= d;
        if clear(l) {
            return *self;
        }
        if !clear(0.0) {
            return self.part(0.0, 0.0);
        }
        let (mut lo, mut hi) = (0.0, l);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if clear(mid) { lo = mid } else { hi = mid }
        }
        self.part(0.0, lo)
    }

    /// This offset piece cut from where it leaves `d` of `prev`, the profile
    /// piece before a concave joint.
    fn cut_start(&self, prev: &Piece, d: Real) -> Piece {
        let l = self.len();
        let clear = |t: Real| prev.distance(self.at(t)) >= d;
        if clear(0.0) {
            return *self;
        }
        if !clear(l) {
            return self.part(l, l);
        }
        let (mut lo, mut hi) = (0.0, l);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if clear(mid) { hi = mid } else { lo = mid }
        }
        self.part(hi, l)
    }
}

/// A body of revolution: a meridian profile in (r, a) traversed with the
/// fluid on its left, swept about the axis frame[2] through `origin`.
struct Revolved {
    origin: [Real; 3],
    /// Right-handed (e1, e2, axis).
    frame: [[Real; 3]; 3],
    profile: Vec<Piece>,
}

impl Revolved {
    /// [r, a] of a point.
    fn local(&self, p: [Real; 3]) -> P2 {
        let d = sub(p, self.origin);
        let [x, y, a] = self.frame.map(|e| dot(e, d));
        [x.hypot(y), a]
    }

    fn world(&self, r: Real, phi: Real, a: Real) -> [Real; 3] {
        let (s, c) = phi.sin_cos();
        let [e1, e2, e3] = self.frame;
        std::array::from_fn(|i| self.origin[i] + r * (c * e1[i] + s * e2[i]) + a * e3[i])
    }

    /// Distance of [r, a] from the inner surface: in a meridian plane the
    /// nearest surface point is in the same half plane.
    fn distance(&self, q: P2) -> Real {
        self.profile
            .iter()
            .map(|p| p.distance(q))
            .fold(Real::INFINITY, Real::min)
    }

    /// The curve at distance d behind the inner surface: the pieces moved
    /// out, bridged by arcs about joints that are convex on the wall side
    /// and cut where they cross at concave ones.
    fn offset(&self, d: Real) -> Vec<Piece> {
        let base = &self.profile;
        let mut moved: Vec<Piece> = base.iter().map(|p| p.offset(d)).collect();
        let mut bridges = vec![None; base.len()];
        for i in 0..base.len() - 1 {
            let t1 = base[i].tangent(base[i].len());
            let t2 = base[i + 1].tangent(0.0);
            let turn = t1[0] * t2[1] - t1[1] * t2[0];
            if turn > 1e-12 && d > 0.0 {
                let (n1, n2) = (wall_normal(t1), wall_normal(t2));
                let from = n1[1].atan2(n1[0]);
                let sweep = (n2[1].atan2(n2[0]) - from).rem_euclid(TAU);
                bridges[i] = Some(Piece::Arc {
                    centre: base[i].at(base[i].len()),
                    radius: d,
                    from,
                    to: from + sweep,
                });
            } else if turn < -1e-12 {
                moved[i] = moved[i].cut_end(&base[i + 1], d);
                moved[i + 1] = moved[i + 1].cut_start(&base[i], d);
            }
        }
        moved
            .into_iter()
            .zip(bridges)
            .flat_map(|(p, b)| std::iter::once(p).chain(b))
            .collect()
    }

    /// Layer k: rings equally spaced by arc length along the offset curve at
    /// (k + 1/2) spacing, round(2 pi r / spacing) particles on each.
    fn walls(&self, spacing: Real, layers: u32) -> Vec<[Real; 3]> {
        let mut out = Vec::new();
        for k in 0..layers as usize {
            let curve = self.offset((k as Real + 0.5) * spacing);
            let total: Real = curve.iter().map(Piece::len).sum();
            let rings = ((total / spacing).round() as usize).max(1);
            for j in 0..=rings {
                let [r, a] = point_at(&curve, j as Real * total / rings as Real);
                let n = ((TAU * r / spacing).round() as usize).max(1);
                // Every other ring and layer turned half a step: staggered
                // particles leave no straight gaps.
                let phase = 0.5 * ((j + k) % 2) as Real;
                for i in 0..n {
                    out.push(self.world(r, (i as Real + phase) * TAU / n as Real, a));
                }
            }
        }
        out
    }

    /// Box holding the solid of revolution of the offset curve at d.
    fn bounds(&self, d: Real) -> ([Real; 3], [Real; 3]) {
        let [rmax, amin, amax] = self
            .offset(d)
            .iter()
            .map(Piece::extent)
            .fold([0.0, Real::INFINITY, Real::NEG_INFINITY], |e, x| {
                [e[0].max(x[0]), e[1].min(x[1]), e[2].max(x[2])]
            });
        let [e1, e2, e3] = self.frame;
        let side = |i: usize| rmax * (e1[i].abs() + e2[i].abs());
        let lo =
            std::array::from_fn(|i| self.origin[i] + (e3[i] * amin).min(e3[i] * amax) - side(i));
        let hi =
            std::array::from_fn(|i| self.origin[i] + (e3[i] * amin).max(e3[i] * amax) + side(i));
        (lo, hi)
    }
}

/// The point at arc length t along a chain of pieces.
fn point_at(curve: &[Piece], mut t: Real) -> P2 {
    let (last, init) = curve
        .split_last()
        .expect("a profile has at least one piece");
    for p in init {
        if t <= p.len() {
            return p.at(t);
        }
        t -= p.len();
    }
    last.at(t.min(last.len()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;
    use std::f64::consts::PI;

    fn dist3(a: [Real; 3], b: [Real; 3]) -> Real {
        dot(sub(a, b), sub(a, b)).sqrt()
    }

    /// Points binned in cubes of side `cell`, for nearest-neighbour queries.
    struct Grid<'a> {
        cell: Real,
        points: &'a [[Real; 3]],
        bins: HashMap<[i64; 3], Vec<usize>>,
    }

    impl<'a> Grid<'a> {
        fn new(points: &'a [[Real; 3]], cell: Real) -> Self {
            let mut g = Grid {
                cell,
                points,
                bins: HashMap::new(),
            };
            for (i, &p) in points.iter().enumerate() {
                g.bins.entry(g.key(p)).or_default().push(i);
            }
            g
        }
        fn key(&self, p: [Real; 3]) -> [i64; 3] {
            p.map(|c| (c / self.cell).floor() as i64)
        }
        /// Distance to the nearest point other than `skip`: exact when within
        /// one cell, else at least a cell (infinity when nothing is near).
        fn nearest(&self, p: [Real; 3], skip: Option<usize>) -> Real {
            let k = self.key(p);
            let mut best = Real::INFINITY;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let Some(bin) = self.bins.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) else {
                            continue;
                        };
                        for &j in bin.iter().filter(|&&j| Some(j) != skip) {
                            best = best.min(dist3(p, self.points[j]));
                        }
                    }
                }
            }
            best
        }
    }

    fn seg_distance(q: P2, a: P2, b: P2) -> Real {
        let (ab, aq) = ([b[0] - a[0], b[1] - a[1]], [q[0] - a[0], q[1] - a[1]]);
        let f = ((ab[0] * aq[0] + ab[1] * aq[1]) / (ab[0] * ab[0] + ab[1] * ab[1])).clamp(0.0, 1.0);
        (q[0] - a[0] - f * ab[0]).hypot(q[1] - a[1] - f * ab[1])
    }

    /// An inner surface written out again, independently of `Piece`:
    /// segments in (r, a) and, for a dished bottom, the cap as (centre height,
    /// radius, rim angle).
    struct Hand {
        segs: Vec<(P2, P2)>,
        cap: Option<(Real, Real, Real)>,
    }

    impl Hand {
        fn converter(c: &ConverterCfg) -> Self {
            let (f, b, br) = (c.floor_z, c.bottom_radius, c.barrel_radius);
            let mut segs = vec![];
            let cap = if c.bottom == Bottom::Dished {
                let d = c.dish_depth;
                let rs = (b * b + d * d) / (2.0 * d);
                let zc = f - d + rs;
                Some((zc, rs, (f - zc).atan2(b)))
            } else {
                segs.push(([0.0, f], [b, f]));
                None
            };
            segs.push(([b, f], [br, c.cone_top_z]));
            segs.push(([br, c.cone_top_z], [br, c.barrel_top_z]));
            if let (Some(m), Some(t)) = (c.mouth_radius, c.top_z) {
                segs.push(([br, c.barrel_top_z], [m, t]));
            }
            Hand { segs, cap }
        }
        fn drum(d: &DrumCfg) -> Self {
            let (r, h) = (d.radius, 0.5 * d.length);
            let mut segs = vec![([r, -h], [r, h])];
            if d.end_caps {
                segs.push(([0.0, -h], [r, -h]));
                segs.push(([0.0, h], [r, h]));
            }
            Hand { segs, cap: None }
        }
        fn distance(&self, q: P2) -> Real {
            let mut d = self
                .segs
                .iter()
                .map(|&(a, b)| seg_distance(q, a, b))
                .fold(Real::INFINITY, Real::min);
            if let Some((zc, rs, rim)) = self.cap {
                let theta = (q[1] - zc).atan2(q[0]);
                d = d.min(if (-FRAC_PI_2..=rim).contains(&theta) {
                    ((q[1] - zc).hypot(q[0]) - rs).abs()
                } else {
                    // For r >= 0 only the rim lies beyond the sweep.
                    (q[0] - rs * rim.cos()).hypot(q[1] - zc - rs * rim.sin())
                });
            }
            d
        }
        /// Points along the profile at most `step` apart, ends and joints included.
        fn samples(&self, step: Real) -> Vec<P2> {
            let mut out = vec![];
            for &(a, b) in &self.segs {
                let n = ((b[0] - a[0]).hypot(b[1] - a[1]) / step).ceil() as usize;
                for i in 0..=n {
                    let f = i as Real / n as Real;
                    out.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
                }
            }
            if let Some((zc, rs, rim)) = self.cap {
                let n = (rs * (rim + FRAC_PI_2) / step).ceil() as usize;
                for i in 0..=n {
                    let th = -FRAC_PI_2 + (rim + FRAC_PI_2) * i as Real / n as Real;
                    out.push([(rs * th.cos()).max(0.0), zc + rs * th.sin()]);
                }
            }
            out
        }
    }

    /// Sweeps profile samples about an axis at angles at most `step` apart
    /// along each circle; `world(r, phi, a)` places a point.
    fn sweep(
        samples: &[P2],
        step: Real,
        world: impl Fn(Real, Real, Real) -> [Real; 3],
    ) -> Vec<[Real; 3]> {
        let mut out = vec![];
        for &[r, a] in samples {
            let m = ((TAU * r / step).ceil() as usize).max(1);
            // Off the angles the wall rings use.
            out.extend((0..m).map(|i| world(r, (i as Real + 0.3) * TAU / m as Real, a)));
        }
        out
    }

    fn converter_world(c: &ConverterCfg) -> impl Fn(Real, Real, Real) -> [Real; 3] {
        let ax = c.axis;
        move |r, phi, z| [ax[0] + r * phi.cos(), ax[1] + r * phi.sin(), z]
    }

    fn converter_local(c: &ConverterCfg, p: [Real; 3]) -> P2 {
        [(p[0] - c.axis[0]).hypot(p[1] - c.axis[1]), p[2]]
    }

    /// Index of the drum axis and the other two.
    fn drum_axes(d: &DrumCfg) -> [usize; 3] {
        match d.axis {
            DrumAxis::X => [0, 1, 2],
            DrumAxis::Y => [1, 2, 0],
        }
    }

    fn drum_world(d: &DrumCfg) -> impl Fn(Real, Real, Real) -> [Real; 3] {
        let ([along, o1, o2], c) = (drum_axes(d), d.centre);
        move |r, phi, a| {
            let mut p = c;
            p[along] += a;
            p[o1] += r * phi.cos();
            p[o2] += r * phi.sin();
            p
        }
    }

    fn drum_local(d: &DrumCfg, p: [Real; 3]) -> P2 {
        let [along, o1, o2] = drum_axes(d);
        let q = sub(p, d.centre);
        [q[o1].hypot(q[o2]), q[along]]
    }

    /// Converters whose every joint is exercised: convex ones (the default,
    /// dished, with a mouth) and concave ones (a deep dish meeting a shallow
    /// cone; a cone narrowing up to the barrel).
    fn converters() -> Vec<(&'static str, ConverterCfg)> {
        let d = ConverterCfg::default();
        vec![
            ("flat", d.clone()),
            (
                "dished",
                ConverterCfg {
                    bottom: Bottom::Dished,
                    axis: [0.3, -0.2],
                    ..d.clone()
                },
            ),
            (
                "mouth",
                ConverterCfg {
                    mouth_radius: Some(0.35),
                    top_z: Some(1.4),
                    ..d.clone()
                },
            ),
            (
                "deep dish",
                ConverterCfg {
                    bottom: Bottom::Dished,
                    dish_depth: 0.3,
                    bottom_radius: 0.4,
                    mouth_radius: Some(0.35),
                    top_z: Some(1.4),
                    ..d.clone()
                },
            ),
            (
                "narrowing",
                ConverterCfg {
                    bottom_radius: 0.6,
                    barrel_radius: 0.4,
                    cone_top_z: 0.4,
                    barrel_top_z: 0.8,
                    ..d
                },
            ),
        ]
    }

    fn drums() -> Vec<DrumCfg> {
        let d = DrumCfg {
            centre: [0.5, 0.2, 0.4],
            axis: DrumAxis::Y,
            radius: 0.2,
            length: 0.1,
            angular_velocity: 2.5,
            end_caps: true,
        };
        vec![
            d.clone(),
            DrumCfg {
                axis: DrumAxis::X,
                angular_velocity: -1.0,
                ..d.clone()
            },
            DrumCfg {
                end_caps: false,
                ..d
            },
        ]
    }

    /// Every wall particle sits (k + 1/2) spacing outside the inner surface,
    /// k < 2, and the first layer comes first.
    fn check_layers(
        w: &[[Real; 3]],
        first: &[[Real; 3]],
        s: Real,
        hand: &Hand,
        local: impl Fn([Real; 3]) -> P2,
        inside: impl Fn([Real; 3]) -> bool,
    ) {
        assert_eq!(&w[..first.len()], first);
        for (i, &p) in w.iter().enumerate() {
            let d = hand.distance(local(p));
            let want = if i < first.len() { 0.5 * s } else { 1.5 * s };
            assert!(
                (d - want).abs() < 1e-9,
                "particle {p:?} is {d} out, not {want}"
            );
            assert!(!inside(p), "wall particle {p:?} inside");
        }
    }

    /// The bound for watertightness: a perfect square lattice half a spacing
    /// behind a face leaves no face point further than sqrt(3)/2 = 0.87
    /// spacing from a particle, while one missing ring or row puts the face
    /// points over it sqrt(1.25) = 1.12 spacings away, an opening a fluid
    /// particle of the same spacing is pushed into.
    const WATERTIGHT: Real = 1.0;

    /// The largest distance from a surface point to the nearest particle.
    fn worst_gap(first: &[[Real; 3]], surface: &[[Real; 3]], s: Real) -> Real {
        let g = Grid::new(first, s);
        surface
            .iter()
            .map(|&p| g.nearest(p, None))
            .fold(0.0, Real::max)
    }

    fn closest_pair(w: &[[Real; 3]], s: Real) -> Real {
        let g = Grid::new(w, s);
        (0..w.len())
            .map(|i| g.nearest(w[i], Some(i)))
            .fold(Real::INFINITY, Real::min)
    }

    /// The largest distance from a point of the wall shell, the two
    /// spacings behind the inner surface, to the nearest of the particles
    /// `w`: a point in the meridian plane is in the shell when `behind`.
    fn shell_gap(
        w: &[[Real; 3]],
        hand: &Hand,
        s: Real,
        behind: impl Fn(P2) -> bool,
        world: impl Fn(Real, Real, Real) -> [Real; 3],
    ) -> Real {
        let samples = hand.samples(s);
        let rmax = samples.iter().map(|q| q[0]).fold(0.0, Real::max) + 2.0 * s;
        let amin = samples.iter().map(|q| q[1]).fold(Real::INFINITY, Real::min) - 2.0 * s;
        let amax = samples
            .iter()
            .map(|q| q[1])
            .fold(Real::NEG_INFINITY, Real::max)
            + 2.0 * s;
        let step = 0.25 * s;
        let mut plane = vec![];
        for j in 0..=((amax - amin) / step) as usize {
            for i in 0..=(rmax / step) as usize {
                let q = [i as Real * step, amin + j as Real * step];
                if hand.distance(q) < 2.0 * s && behind(q) {
                    plane.push(q);
                }
            }
        }
        worst_gap(w, &sweep(&plane, 0.5 * s, world), s)
    }

    #[test]
    fn default_is_the_thesis_model() {
        let c: ConverterCfg = toml::from_str("").unwrap();
        assert_eq!(c, ConverterCfg::default());
        assert!(c.check().is_ok());
        let r = |z: Real| c.radius_at(z).unwrap();
        assert!((r(0.03) - 0.4125).abs() < 1e-12);
        assert!((r(0.28) - 0.5 * (0.4125 + 0.725)).abs() < 1e-12);
        assert!((r(0.53) - 0.725).abs() < 1e-12 && (r(1.0) - 0.725).abs() < 1e-12);
        assert_eq!((c.radius_at(0.029), c.radius_at(1.001)), (None, None));
        assert_eq!((c.lowest_z(), c.top()), (0.03, 1.0));
        let (s, slant) = (0.01, (0.3125 as Real).hypot(0.5));
        let area = PI * 0.4125 * 0.4125 + PI * (0.4125 + 0.725) * slant + TAU * 0.725 * 0.47;
        let n = c.walls(s, 2).len();
        println!("default converter, spacing 0.01, 2 layers: {n} wall particles");
        // Two layers of area / s^2, the outer one a little larger.
        let flat = 2.0 * area / (s * s);
        assert!(
            n as Real > flat && (n as Real) < 1.1 * flat,
            "{n} vs {flat}"
        );
        // Round trip and rejection of misspelt keys.
        let m: ConverterCfg =
            toml::from_str("bottom = \"dished\"\nmouth_radius = 0.35\ntop_z = 1.4").unwrap();
        assert_eq!(
            toml::from_str::<ConverterCfg>(&toml::to_string(&m).unwrap()).unwrap(),
            m
        );
        assert_eq!(m.bottom, Bottom::Dished);
        assert!(toml::from_str::<ConverterCfg>("barrel_radious = 0.7").is_err());
    }

    #[test]
    fn dished_bottom_is_a_cap_under_the_floor() {
        let c = ConverterCfg {
            bottom: Bottom::Dished,
            ..Default::default()
        };
        assert!((c.lowest_z() - (0.03 - 0.05)).abs() < 1e-15);
        assert!(c.radius_at(c.lowest_z()).unwrap() < 1e-6);
        assert!((c.radius_at(0.03).unwrap() - 0.4125).abs() < 1e-12);
        // The cap's cross-section widens continuously into the cone's.
        let below = c.radius_at(0.03 - 1e-9).unwrap();
        assert!((below - 0.4125).abs() < 1e-6 && below < 0.4125);
        assert!(c.contains([0.0, 0.0, -0.019], 0.0) && !c.contains([0.0, 0.0, -0.019], 0.002));
        assert!(!c.contains([0.4, 0.0, 0.02], 0.0));
    }

    #[test]
    fn wall_layers_lie_half_and_one_and_a_half_spacings_out() {
        let s = 0.02;
        for (name, c) in converters() {
            assert!(c.check().is_ok(), "{name}");
            let (w, first) = (c.walls(s, 2), c.walls(s, 1));
            let hand = Hand::converter(&c);
            check_layers(
                &w,
                &first,
                s,
                &hand,
                |p| converter_local(&c, p),
                |p| c.contains(p, 0.0),
            );
            // The bounds hold every particle and are tight to a spacing.
            let (lo, hi) = c.bounds(s, 2);
            for a in 0..3 {
                let min = w.iter().map(|p| p[a]).fold(Real::INFINITY, Real::min);
                let max = w.iter().map(|p| p[a]).fold(Real::NEG_INFINITY, Real::max);
                assert!(lo[a] <= min && min < lo[a] + s, "{name} axis {a}");
                assert!(hi[a] >= max && max > hi[a] - s, "{name} axis {a}");
            }
        }
        // The default at the production spacing too.
        let c = ConverterCfg::default();
        let (w, first) = (c.walls(0.01, 2), c.walls(0.01, 1));
        check_layers(
            &w,
            &first,
            0.01,
            &Hand::converter(&c),
            |p| converter_local(&c, p),
            |p| c.contains(p, 0.0),
        );
    }

    #[test]
    fn converter_walls_are_watertight() {
        let s = 0.02;
        for (name, c) in converters() {
            let surface = sweep(
                &Hand::converter(&c).samples(0.25 * s),
                0.25 * s,
                converter_world(&c),
            );
            let gap = worst_gap(&c.walls(s, 1), &surface, s);
            println!(
                "{name}: farthest surface point {:.3} spacings from the wall",
                gap / s
            );
            assert!(gap < WATERTIGHT * s, "{name}: gap {}", gap / s);
            // Both layers together leave no hole in the shell, around the
            // corners included; the open top is left out.
            let world = converter_world(&c);
            let behind =
                |q: P2| q[1] < c.top() - 2.0 * s && !c.contains(world(q[0], 0.0, q[1]), 0.0);
            let gap = shell_gap(
                &c.walls(s, 2),
                &Hand::converter(&c),
                s,
                behind,
                converter_world(&c),
            );
            println!(
                "{name}: farthest shell point {:.3} spacings from the wall",
                gap / s
            );
            assert!(gap < WATERTIGHT * s, "{name}: shell gap {}", gap / s);
        }
        // A missing ring is caught: drop the rings of the first layer at one height.
        let c = ConverterCfg::default();
        let holed: Vec<_> = c
            .walls(s, 1)
            .into_iter()
            .filter(|p| (p[2] - 0.8).abs() > 0.6 * s)
            .collect();
        let surface = sweep(
            &Hand::converter(&c).samples(0.25 * s),
            0.25 * s,
            converter_world(&c),
        );
        assert!(worst_gap(&holed, &surface, s) > WATERTIGHT * s);
    }

    #[test]
    fn wall_particles_keep_apart() {
        let s = 0.02;
        for (name, c) in converters() {
            let d = closest_pair(&c.walls(s, 2), s);
            println!("{name}: closest wall pair {:.3} spacings", d / s);
            assert!(d > 0.75 * s, "{name}: {}", d / s);
        }
        for d in drums() {
            let m = closest_pair(&d.walls(0.01, 2), 0.01);
            println!(
                "{:?} caps {}: closest wall pair {:.3} spacings",
                d.axis,
                d.end_caps,
                m / 0.01
            );
            assert!(m > 0.75 * 0.01, "{d:?}: {}", m / 0.01);
        }
    }

    /// Volume of the vessel from its lowest point up to z = h, and the area
    /// of its side and of a dished bottom below h (everything but a flat
    /// bottom, which meets the lattice face on).
    fn vessel_volume(c: &ConverterCfg, h: Real) -> (Real, Real) {
        let (mut v, mut area) = (0.0, 0.0);
        if c.bottom == Bottom::Dished {
            let (b, d) = (c.bottom_radius, c.dish_depth);
            let rs = (b * b + d * d) / (2.0 * d);
            v += PI * d * d * (3.0 * rs - d) / 3.0;
            area += TAU * rs * d;
        }
        let mut zs = vec![
            (c.floor_z, c.bottom_radius),
            (c.cone_top_z, c.barrel_radius),
        ];
        zs.push((c.barrel_top_z, c.barrel_radius));
        for w in zs.windows(2) {
            let ((z0, r0), (z1, r1)) = (w[0], w[1]);
            if h <= z0 {
                break;
            }
            let (top, r_top) = if h < z1 {
                (h, r0 + (r1 - r0) * (h - z0) / (z1 - z0))
            } else {
                (z1, r1)
            };
            v += PI * (top - z0) * (r0 * r0 + r0 * r_top + r_top * r_top) / 3.0;
            area += PI * (r0 + r_top) * (top - z0).hypot(r_top - r0);
        }
        (v, area)
    }

    #[test]
    fn fill_is_inside_and_has_the_vessel_volume() {
        let s = 0.0175;
        let d = ConverterCfg::default();
        let thesis = d.fill(s, 0.576).len();
        println!("default converter filled to 0.576 m at spacing 0.0175: {thesis} particles");
        for c in [
            d.clone(),
            ConverterCfg {
                bottom: Bottom::Dished,
                axis: [0.3, -0.2],
                ..d
            },
        ] {
            // A whole number of layers, so the lattice ends exactly at h.
            let h = c.lowest_z() + 40.0 * s;
            let p = c.fill(s, h);
            let hand = Hand::converter(&c);
            for &q in &p {
                let [r, z] = converter_local(&c, q);
                assert!(z <= h && r <= c.radius_at(z).unwrap());
                assert!(hand.distance([r, z]) >= 0.5 * s - 1e-9, "{q:?}");
            }
            // Lattice points half a spacing above a flat bottom are kept.
            if c.bottom == Bottom::Flat {
                let first = p.iter().map(|q| q[2]).fold(Real::INFINITY, Real::min);
                assert!((first - c.lowest_z() - 0.5 * s).abs() < 1e-12);
            }
            let (v, area) = vessel_volume(&c, h);
            let filled = p.len() as Real * s.powi(3);
            // The fluid keeps half a spacing off the slanted and curved wall.
            let expected = v - 0.5 * s * area;
            println!(
                "{:?} bottom: {} particles, {filled:.5} m^3 of {v:.5}, {:.5} expected",
                c.bottom,
                p.len(),
                filled / expected
            );
            assert!((filled / v - 1.0).abs() < 0.05, "{filled} vs {v}");
            assert!(
                (filled / expected - 1.0).abs() < 0.005,
                "{filled} vs {expected}"
            );
        }
    }

    #[test]
    fn drum_rotation_is_rigid() {
        for d in drums() {
            let reference = d.walls(0.01, 2);
            let n = reference.len();
            let (mut pos, mut vel) = (Vec3s::zeros(n), Vec3s::zeros(n));
            let sample: Vec<usize> = (0..n).step_by(n / 150).collect();
            let w = d.angular_velocity;
            let [along, ..] = drum_axes(&d);
            for t in [0.0, 0.37, 1.9, 10.0] {
                d.rotate(&reference, t, &mut pos, &mut vel);
                for &i in &sample {
                    for &j in &sample {
                        let (now, then) = (
                            dist3(pos.get(i), pos.get(j)),
                            dist3(reference[i], reference[j]),
                        );
                        assert!((now - then).abs() <= 1e-12 * then.max(1e-3));
                    }
                    let [r, a] = drum_local(&d, pos.get(i));
                    let [r0, a0] = drum_local(&d, reference[i]);
                    let v = vel.get(i);
                    assert!((r - r0).abs() < 1e-12 && (a - a0).abs() < 1e-12);
                    assert!((dot(v, v).sqrt() - w.abs() * r).abs() < 1e-12);
                    assert!(v[along].abs() < 1e-15);
                }
                // The velocity is the rate of change of the positions.
                let h = 1e-6;
                let (mut p1, mut p2) = (Vec3s::zeros(n), Vec3s::zeros(n));
                let mut scratch = Vec3s::zeros(n);
                d.rotate(&reference, t - h, &mut p1, &mut scratch);
                d.rotate(&reference, t + h, &mut p2, &mut scratch);
                for &i in &sample {
                    let rate = sub(p2.get(i), p1.get(i)).map(|c| c / (2.0 * h));
                    assert!(
                        dist3(rate, vel.get(i)) < 1e-6,
                        "{rate:?} vs {:?}",
                        vel.get(i)
                    );
                }
            }
            // Right-handed: about +y the top (+z) moves towards +x, about +x towards -y.
            d.rotate(&reference, 0.0, &mut pos, &mut vel);
            let top = (0..n)
                .max_by(|&i, &j| reference[i][2].total_cmp(&reference[j][2]))
                .unwrap();
            let v = vel.get(top);
            match d.axis {
                DrumAxis::Y => assert!(v[0] * w > 0.0),
                DrumAxis::X => assert!(v[1] * w < 0.0),
            }
            d.rotate(&reference, TAU / w.abs(), &mut pos, &mut vel);
            for (i, &p) in reference.iter().enumerate() {
                assert!(dist3(pos.get(i), p) < 1e-9);
            }
        }
    }

    #[test]
    fn drum_walls_are_layered_and_watertight() {
        let s = 0.01;
        for d in drums() {
            let (w, first) = (d.walls(s, 2), d.walls(s, 1));
            let hand = Hand::drum(&d);
            check_layers(
                &w,
                &first,
                s,
                &hand,
                |p| drum_local(&d, p),
                |p| d.contains(p, 0.0),
            );
            let surface = sweep(&hand.samples(0.25 * s), 0.25 * s, drum_world(&d));
            let gap = worst_gap(&first, &surface, s);
            println!(
                "{:?} caps {}: gap {:.3} spacings",
                d.axis,
                d.end_caps,
                gap / s
            );
            assert!(gap < WATERTIGHT * s);
            let world = drum_world(&d);
            let open = if d.end_caps {
                Real::INFINITY
            } else {
                0.5 * d.length - 2.0 * s
            };
            let behind = |q: P2| q[1].abs() < open && !d.contains(world(q[0], 0.0, q[1]), 0.0);
            let gap = shell_gap(&w, &hand, s, behind, drum_world(&d));
            println!("shell gap {:.3} spacings", gap / s);
            assert!(gap < WATERTIGHT * s);
            let (lo, hi) = d.bounds(s, 2);
            assert!(
                w.iter()
                    .all(|p| (0..3).all(|a| lo[a] <= p[a] && p[a] <= hi[a]))
            );
        }
    }

    #[test]
    fn drum_fill_is_inside_and_has_the_drum_volume() {
        let s = 0.005;
        let d = drums().remove(1);
        // Half full, the radius a whole number of spacings.
        let p = d.fill(s, d.centre[2]);
        let hand = Hand::drum(&d);
        for &q in &p {
            assert!(q[2] <= d.centre[2]);
            assert!(d.contains(q, 0.0) && hand.distance(drum_local(&d, q)) >= 0.5 * s - 1e-9);
        }
        let (r, l) = (d.radius, d.length);
        let v = 0.5 * PI * r * r * l;
        let filled = p.len() as Real * s.powi(3);
        // Half a spacing off the mantle; the caps meet the lattice face on.
        let expected = v - 0.5 * s * PI * r * l;
        println!(
            "drum: {} particles, {:.5} of expected",
            p.len(),
            filled / expected
        );
        assert!((filled / v - 1.0).abs() < 0.05);
        // Looser than for the converter: the lattice count of a disc centred
        // on a symmetry point of the lattice strays by ~ perimeter^(2/3).
        assert!(
            (filled / expected - 1.0).abs() < 0.01,
            "{filled} vs {expected}"
        );
    }
}
