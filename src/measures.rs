//! Measures of a converter blow: the still bath level, the cavity the jet
//! digs under the lance, and the splash.

use crate::Real;
use crate::particles::PhaseParticles;

/// The still bath level of a liquid: the 99.5th percentile of its particle
/// heights (inside the top layer of any settled bath, below stray splashes)
/// plus half a spacing, the surface of that layer.
pub fn still_level(f: &PhaseParticles, spacing: Real) -> Option<Real> {
    if f.is_empty() {
        return None;
    }
    let mut z = f.pos.z.clone();
    let k = ((z.len() - 1) as Real * 0.995).round() as usize;
    let (_, v, _) = z.select_nth_unstable_by(k, Real::total_cmp);
    Some(*v + 0.5 * spacing)
}

/// The cavity under a lance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cavity {
    /// Still level minus the liquid surface height on the axis (m).
    pub depth: Real,
    /// Distance from the axis at which the surface is back within a quarter
    /// of the depth (and one spacing) of the still level (m); 0 without a cavity.
    pub radius: Real,
    /// Liquid particles over two spacings above the still level, farther
    /// than the cavity radius plus h from the axis.
    pub splash: u64,
}

/// Height of the liquid surface among the particles whose distance from the
/// axis lies in [r0, r1): the top of the continuous column, climbing from the
/// lowest particle until a vertical gap of over two spacings (so droplets
/// above a cavity are not mistaken for its bottom). None when empty.
fn surface_in_ring(
    f: &PhaseParticles,
    axis: [Real; 2],
    r0: Real,
    r1: Real,
    spacing: Real,
    scratch: &mut Vec<Real>,
) -> Option<Real> {
    scratch.clear();
    for i in 0..f.len() {
        let (dx, dy) = (f.pos.x[i] - axis[0], f.pos.y[i] - axis[1]);
        let r2 = dx * dx + dy * dy;
        if r2 >= r0 * r0 && r2 < r1 * r1 {
            scratch.push(f.pos.z[i]);
        }
    }
    scratch.sort_unstable_by(Real::total_cmp);
    let first = *scratch.first()?;
    let mut top = first;
    for &z in &scratch[1..] {
        if z - top > 2.0 * spacing {
            break;
        }
        top = z;
    }
    Some(top + 0.5 * spacing)
}

/// Radius of the column whose surface gives a cavity's depth, in spacings.
const AXIS_COLUMN: Real = 1.5;

/// The cavity depth alone at `point` (x, y): the still `level` minus the
/// liquid surface in the column of [`cavity`]; 0 where there is no liquid.
pub fn depth_at(f: &PhaseParticles, point: [Real; 2], level: Real, spacing: Real) -> Real {
    surface_in_ring(
        f,
        point,
        0.0,
        AXIS_COLUMN * spacing,
        spacing,
        &mut Vec::new(),
    )
    .map_or(0.0, |s| level - s)
}

/// The cavity's profile about `point` (x, y): for rings `width` wide out to
/// `reach`, (the ring's mid radius, the still `level` minus its liquid
/// surface, `None` where the ring holds no liquid).
pub fn profile(
    f: &PhaseParticles,
    point: [Real; 2],
    level: Real,
    spacing: Real,
    width: Real,
    reach: Real,
) -> Vec<(Real, Option<Real>)> {
    let mut scratch = Vec::new();
    let rings = (reach / width).ceil() as usize;
    (0..rings)
        .map(|k| {
            let (r0, r1) = (k as Real * width, (k + 1) as Real * width);
            let depth = surface_in_ring(f, point, r0, r1, spacing, &mut scratch).map(|s| level - s);
            (0.5 * (r0 + r1), depth)
        })
        .collect()
}

/// The volume below the still level of a cavity whose [`profile`] rings
/// are `width` wide, out to `radius`: each ring's depth (when positive)
/// times its area.
pub fn cavity_volume(profile: &[(Real, Option<Real>)], width: Real, radius: Real) -> Real {
    profile
        .iter()
        .filter(|(r, _)| r + 0.5 * width <= radius + 1e-12)
        .map(|&(r, d)| {
            let (r0, r1) = (r - 0.5 * width, r + 0.5 * width);
            d.unwrap_or(0.0).max(0.0) * std::f64::consts::PI * (r1 * r1 - r0 * r0)
        })
        .sum()
}

/// Cavity depth and radius around the vertical axis through `axis`, and the
/// splash count, of liquid `f` against its still `level`. The axis column
/// has radius 1.5 spacings (wider, the walls of a narrow cavity fill it);
/// rings of width h step outwards.
pub fn cavity(f: &PhaseParticles, axis: [Real; 2], level: Real, spacing: Real, h: Real) -> Cavity {
    let mut scratch = Vec::new();
    let r_axis = AXIS_COLUMN * spacing;
    let depth =
        surface_in_ring(f, axis, 0.0, r_axis, spacing, &mut scratch).map_or(0.0, |s| level - s);
    let r_max = (0..f.len())
        .map(|i| {
            let (dx, dy) = (f.pos.x[i] - axis[0], f.pos.y[i] - axis[1]);
            dx * dx + dy * dy
        })
        .fold(0.0, Real::max)
        .sqrt();
    let mut radius = 0.0;
    if depth > spacing {
        let back = (0.25 * depth).max(spacing);
        let mut r = r_axis;
        radius = r_max;
        while r < r_max {
            if let Some(s) = surface_in_ring(f, axis, r, r + h, spacing, &mut scratch)
                && level - s < back
            {
                radius = r;
                break;
            }
            r += h;
        }
    }
    let reach = radius + h;
    let splash = (0..f.len())
        .filter(|&i| {
            let (dx, dy) = (f.pos.x[i] - axis[0], f.pos.y[i] - axis[1]);
            f.pos.z[i] > level + 2.0 * spacing && dx * dx + dy * dy > reach * reach
        })
        .count() as u64;
    Cavity {
        depth,
        radius,
        splash,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::lattice_block;

    fn bath(points: Vec<[Real; 3]>) -> PhaseParticles {
        let mut f = PhaseParticles::default();
        for p in points {
            f.push(p, [0.0; 3]);
        }
        f
    }

    #[test]
    fn flat_bath_has_its_level_and_no_cavity() {
        let dx = 0.01;
        let f = bath(lattice_block([-0.3, -0.3, 0.0], [0.3, 0.3, 0.2], dx));
        let level = still_level(&f, dx).unwrap();
        assert!((level - 0.2).abs() < 1e-9);
        let c = cavity(&f, [0.0, 0.0], level, dx, 0.025);
        assert!(c.depth.abs() < 1e-9);
        assert_eq!((c.radius, c.splash), (0.0, 0));
    }

    #[test]
    fn dug_cavity_and_droplets_are_measured() {
        let dx = 0.01;
        // A conical dent 0.08 deep and 0.16 wide at the surface, and a
        // droplet over the cavity and two far away.
        let mut pts: Vec<_> = lattice_block([-0.3, -0.3, 0.0], [0.3, 0.3, 0.2], dx)
            .into_iter()
            .filter(|p| {
                let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
                p[2] < 0.2 - 0.08 * (1.0 - r / 0.16).max(0.0)
            })
            .collect();
        pts.push([0.0, 0.0, 0.3]);
        pts.push([0.25, 0.0, 0.3]);
        pts.push([-0.25, 0.0, 0.35]);
        let f = bath(pts);
        let c = cavity(&f, [0.0, 0.0], 0.2, dx, 0.025);
        assert!((c.depth - 0.08).abs() < 0.015, "depth {}", c.depth);
        assert!(c.radius > 0.08 && c.radius < 0.16, "radius {}", c.radius);
        assert_eq!(c.splash, 2);
    }

    /// A conical dent's profile falls linearly to the level at its rim, and
    /// its volume is the cone's, pi R^2 n / 3, to the lattice's resolution.
    #[test]
    fn a_conical_dents_profile_and_volume() {
        let (dx, n, rim) = (0.005, 0.06, 0.12);
        let f = bath(
            lattice_block([-0.2, -0.2, 0.0], [0.2, 0.2, 0.2], dx)
                .into_iter()
                .filter(|p| p[2] < 0.2 - n * (1.0 - p[0].hypot(p[1]) / rim).max(0.0))
                .collect(),
        );
        let p = profile(&f, [0.0, 0.0], 0.2, dx, dx, 0.18);
        for &(r, d) in &p {
            let want = n * (1.0 - r / rim).max(0.0);
            assert!(
                (d.unwrap() - want).abs() < 1.5 * dx,
                "r {r}: {d:?} against {want}"
            );
        }
        let v = cavity_volume(&p, dx, rim);
        let cone = std::f64::consts::PI * rim * rim * n / 3.0;
        assert!((v / cone - 1.0).abs() < 0.15, "volume {v} against {cone}");
    }
}
