//! The meridian profile both vessels are swept from: its pieces, their
//! offsets behind the inner surface, the rings of wall particles sampled
//! on them, and the fluid lattice clipped to the inside.

use crate::Real;
use crate::math::{dot, sub};
use std::f64::consts::{FRAC_PI_2, TAU};

pub(super) type P2 = [Real; 2];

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
pub(super) enum Piece {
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
pub(super) struct Revolved {
    pub(super) origin: [Real; 3],
    /// Right-handed (e1, e2, axis).
    pub(super) frame: [[Real; 3]; 3],
    pub(super) profile: Vec<Piece>,
}

impl Revolved {
    /// [r, a] of a point.
    pub(super) fn local(&self, p: [Real; 3]) -> P2 {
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
    pub(super) fn distance(&self, q: P2) -> Real {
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
    pub(super) fn walls(&self, spacing: Real, layers: u32) -> Vec<[Real; 3]> {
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
    pub(super) fn bounds(&self, d: Real) -> ([Real; 3], [Real; 3]) {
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

/// A hair under half a spacing, so that lattice points exactly half a
/// spacing from a face aligned with the lattice are kept despite round-off.
pub(super) const FILL_CLEARANCE: Real = 0.5 * (1.0 - 1e-9);

/// How many lattice layers at (k + 1/2) spacing fit in `extent`.
pub(super) fn layer_count(extent: Real, spacing: Real) -> usize {
    (extent / spacing + 0.5 + 1e-9).floor().max(0.0) as usize
}

/// The points start + (i, j, k) spacing, i < counts[0] etc., that `keep`.
pub(super) fn lattice(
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
