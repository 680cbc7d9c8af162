//! Measures of a converter blow: the still bath level, the cavity the jet
//! digs under the lance, and the splash.

use crate::Real;
use crate::particles::PhaseParticles;

/// The still bath level of a liquid: the 99.5th percentile of its particle
/// heights (inside the top layer of any settled bath, below stray splashes)
/// plus half a spacing, the surface of that layer.
pub fn still_level(f: &PhaseParticles, spacing: Real) -> Option<Real> {
    still_level_of(f.pos.z.clone(), spacing)
}

/// [`still_level`] from the particles' heights `z`, in any order.
pub fn still_level_of(mut z: Vec<Real>, spacing: Real) -> Option<Real> {
    if z.is_empty() {
        return None;
    }
    let k = ((z.len() - 1) as Real * 0.995).round() as usize;
    let (_, v, _) = z.select_nth_unstable_by(k, Real::total_cmp);
    Some(*v + 0.5 * spacing)
}

/// The cavity under a lance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cavity {
    /// Still level minus the deepest point of the liquid surface within one
    /// spacing of the axis (m).
    pub depth: Real,
    /// Distance from the axis at which the surface is back within a quarter
    /// of the depth (and one spacing) of the still level (m); 0 without a cavity.
    pub radius: Real,
    /// Liquid particles over two spacings above the still level, farther
    /// than the cavity radius plus h from the axis.
    pub splash: u64,
}

/// A liquid particle lies under the surface when another lies above it by
/// `COVER_FROM` to `COVER_TO` spacings, less than `COVER_RADIUS` spacings
/// to its side and within a cone of half-angle atan(`COVER_CONE`) = 37
/// degrees from the vertical. A neighbour of the same layer, or one higher
/// up a cavity's wall, does not cover it (the cone is narrower than the
/// steepest wall of a Gaussian cavity two spacings deep and 1.5 wide);
/// two layers of reach find a particle over every buried one, whatever the
/// packing (one layer, 0.75 spacing wide, left particles of a settled bath
/// uncovered up to 7 spacings deep).
const COVER_RADIUS: Real = 1.0;
const COVER_FROM: Real = 0.25;
const COVER_TO: Real = 2.5;
const COVER_CONE: Real = 0.75;

/// The liquid surface among the particles whose distance from `point` lies
/// in [r0, r1): the height (centre plus half a spacing) of each particle of
/// the continuous body there (climbing from the lowest particle until a
/// vertical gap of over two spacings, so droplets above a cavity are left
/// out) that no particle covers. The surface is where liquid particles end,
/// not the highest of them: a ring's or a column's highest particle lies on
/// the cavity's wall, which made a narrow cavity read as a fraction of its
/// depth (a third at a width of 1.5 spacings).
fn surface_heights(
    f: &PhaseParticles,
    point: [Real; 2],
    (r0, r1): (Real, Real),
    spacing: Real,
    near: &mut Vec<[Real; 3]>,
) -> Vec<Real> {
    let cover = COVER_RADIUS * spacing;
    let (lo, hi) = ((r0 - cover).max(0.0), r1 + cover);
    near.clear();
    for i in 0..f.len() {
        let (dx, dy) = (f.pos.x[i] - point[0], f.pos.y[i] - point[1]);
        let r2 = dx * dx + dy * dy;
        if r2 >= lo * lo && r2 < hi * hi {
            near.push([dx, dy, f.pos.z[i]]);
        }
    }
    near.sort_unstable_by(|a, b| a[2].total_cmp(&b[2]));
    let inside = |p: &[Real; 3]| {
        let r2 = p[0] * p[0] + p[1] * p[1];
        r2 >= r0 * r0 && r2 < r1 * r1
    };
    let mut body_top = None;
    for p in near.iter().filter(|p| inside(p)) {
        match body_top {
            Some(top) if p[2] - top > 2.0 * spacing => break,
            _ => body_top = Some(p[2]),
        }
    }
    let Some(top) = body_top else {
        return Vec::new();
    };
    let (from, to) = (COVER_FROM * spacing, COVER_TO * spacing);
    near.iter()
        .enumerate()
        .filter(|(_, p)| inside(p) && p[2] <= top)
        .filter(|&(k, p)| {
            !near[k + 1..]
                .iter()
                .take_while(|q| q[2] - p[2] <= to)
                .any(|q| {
                    let dz = q[2] - p[2];
                    dz > from && (q[0] - p[0]).hypot(q[1] - p[1]) < cover.min(COVER_CONE * dz)
                })
        })
        .map(|(_, p)| p[2] + 0.5 * spacing)
        .collect()
}

/// The mean surface height of the ring [r0, r1) about `axis`; None when it
/// holds no liquid.
fn ring_surface(
    f: &PhaseParticles,
    axis: [Real; 2],
    ring: (Real, Real),
    spacing: Real,
    near: &mut Vec<[Real; 3]>,
) -> Option<Real> {
    let s = surface_heights(f, axis, ring, spacing, near);
    (!s.is_empty()).then(|| s.iter().sum::<Real>() / s.len() as Real)
}

/// Radii of the columns searched for a cavity's deepest point, in spacings:
/// the first that holds a surface particle.
const AXIS_COLUMNS: [Real; 2] = [1.0, 1.5];

/// The deepest point of the liquid surface within one spacing of `point`
/// (1.5 if none lies within one); None where there is no liquid.
fn deepest_surface(
    f: &PhaseParticles,
    point: [Real; 2],
    spacing: Real,
    near: &mut Vec<[Real; 3]>,
) -> Option<Real> {
    AXIS_COLUMNS.iter().find_map(|c| {
        surface_heights(f, point, (0.0, c * spacing), spacing, near)
            .into_iter()
            .reduce(Real::min)
    })
}

/// The cavity depth alone at `point` (x, y): the still `level` minus the
/// deepest point of the liquid surface within a spacing; 0 where there is
/// no liquid.
pub fn depth_at(f: &PhaseParticles, point: [Real; 2], level: Real, spacing: Real) -> Real {
    deepest_surface(f, point, spacing, &mut Vec::new()).map_or(0.0, |s| level - s)
}

/// The cavity's profile about `point` (x, y): for rings `width` wide out to
/// `reach`, (the ring's mid radius, the still `level` minus the ring's mean
/// liquid surface, `None` where the ring holds no liquid).
pub fn profile(
    f: &PhaseParticles,
    point: [Real; 2],
    level: Real,
    spacing: Real,
    width: Real,
    reach: Real,
) -> Vec<(Real, Option<Real>)> {
    let mut near = Vec::new();
    let rings = (reach / width).ceil() as usize;
    (0..rings)
        .map(|k| {
            let ring = (k as Real * width, (k + 1) as Real * width);
            let depth = ring_surface(f, point, ring, spacing, &mut near).map(|s| level - s);
            (0.5 * (ring.0 + ring.1), depth)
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
/// splash count, of liquid `f` against its still `level`: the depth at the
/// surface's deepest point within a spacing of the axis; rings of width h
/// step outwards to the radius.
pub fn cavity(f: &PhaseParticles, axis: [Real; 2], level: Real, spacing: Real, h: Real) -> Cavity {
    let mut near = Vec::new();
    let depth = deepest_surface(f, axis, spacing, &mut near).map_or(0.0, |s| level - s);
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
        let mut r = AXIS_COLUMNS[1] * spacing;
        radius = r_max;
        while r < r_max {
            if let Some(s) = ring_surface(f, axis, (r, r + h), spacing, &mut near)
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

/// A liquid particle over the still level is splash once no chain of
/// particles, each within this many spacings of the next, links it to the
/// bath: a liquid's particles sit one spacing from their nearest
/// neighbours and 1.41 from the diagonal ones, so a sheet or ligament still
/// joined to the bath stays linked and a detached drop does not.
pub const SPLASH_LINK: Real = 1.5;

/// The particles of liquid `f` above its still `level` that are detached
/// from the bath: a flood fill from every particle at or under the level
/// over links shorter than `SPLASH_LINK` spacings leaves them unreached.
pub fn detached_above(f: &PhaseParticles, level: Real, spacing: Real) -> usize {
    use std::collections::HashMap;
    let link = SPLASH_LINK * spacing;
    let cell = |i: usize| [f.pos.x[i], f.pos.y[i], f.pos.z[i]].map(|c| (c / link).floor() as i64);
    let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for i in 0..f.len() {
        cells.entry(cell(i)).or_default().push(i);
    }
    let mut reached = vec![false; f.len()];
    let mut front: Vec<usize> = (0..f.len()).filter(|&i| f.pos.z[i] <= level).collect();
    for &i in &front {
        reached[i] = true;
    }
    while let Some(i) = front.pop() {
        let (p, c) = (f.pos.get(i), cell(i));
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(near) = cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for &j in near {
                        let q = f.pos.get(j);
                        let d2 = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<Real>();
                        if !reached[j] && d2 < link * link {
                            reached[j] = true;
                            front.push(j);
                        }
                    }
                }
            }
        }
    }
    reached.iter().filter(|r| !**r).count()
}

/// Default height of the ejection plane over the still level, in spacings
/// of the liquid: above the lip a cavity raises around itself.
pub const SPLASH_HEIGHT: Real = 4.0;

/// The upward mass flux (kg/s) of liquid `f`, particles of `mass`,
/// through the plane z = `height`: sum of m v_z over the rising particles
/// in the slab one `spacing` thick about it, over the slab's thickness.
pub fn upward_flux(f: &PhaseParticles, height: Real, spacing: Real, mass: Real) -> Real {
    (0..f.len())
        .filter(|&i| (f.pos.z[i] - height).abs() < 0.5 * spacing && f.vel.z[i] > 0.0)
        .map(|i| mass * f.vel.z[i])
        // A fold from +0: an empty sum of floats is -0.
        .fold(0.0, |sum, m| sum + m)
        / spacing
}

/// How far a liquid is from rest (a settled fill).
#[derive(Debug, Clone, Copy)]
pub struct Rest {
    /// Root-mean-square and largest particle speed (m/s).
    pub rms_speed: Real,
    pub max_speed: Real,
    /// Highest minus lowest surface, over columns two spacings wide whose
    /// centre lies within 80 % of the surface's radius from its centre (m):
    /// the top of each column's highest particle.
    pub surface_range: Real,
    /// The still level, as [`still_level`] (m).
    pub level: Real,
    /// The particles' pressure against the hydrostatic pressure of their
    /// depth, root-mean-square over those deeper than the kernel support
    /// (whose summed density the surface cuts), over the hydrostatic
    /// pressure at the deepest particle.
    pub pressure_error: Real,
    /// The same particles' pressure over the hydrostatic, fitted as one
    /// factor (least squares through zero): 1 in balance, 2 under the
    /// thesis' (p_i + p_j) / 2 average, which yields half the pressure
    /// gradient inside a liquid.
    pub pressure_ratio: Real,
}

/// How far liquid `f` of `spacing` is from rest under gravity `g` (m/s^2,
/// downwards), its equation of state giving the density at a pressure
/// (`density_at`), the kernel support `h`.
pub fn rest(
    f: &PhaseParticles,
    spacing: Real,
    h: Real,
    g: Real,
    density_at: impl Fn(Real) -> Real,
) -> Option<Rest> {
    let level = still_level(f, spacing)?;
    let n = f.len();
    let (mut sum2, mut max2): (Real, Real) = (0.0, 0.0);
    for i in 0..n {
        let v = f.vel.get(i);
        let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        sum2 += v2;
        max2 = max2.max(v2);
    }
    let surface_range = surface_range(f, spacing, level);
    // dp/dz = -rho(p) g from the level down, in steps of a tenth spacing.
    let dz = 0.1 * spacing;
    let z_min = f.pos.z.iter().copied().fold(Real::MAX, Real::min);
    let mut table = vec![0.0];
    let mut p: Real = 0.0;
    while level - dz * (table.len() - 1) as Real > z_min - dz {
        let half = p + 0.5 * dz * density_at(p) * g;
        p += dz * density_at(half) * g;
        table.push(p);
    }
    let hydrostatic = |z: Real| {
        let s = ((level - z) / dz).max(0.0);
        let k = (s as usize).min(table.len() - 2);
        let t = s - k as Real;
        table[k] + t * (table[k + 1] - table[k])
    };
    let (mut err2, mut count, mut ph, mut hh) = (0.0, 0usize, 0.0, 0.0);
    for i in (0..n).filter(|&i| f.pos.z[i] < level - h) {
        let expected = hydrostatic(f.pos.z[i]);
        let d = f.pressure[i] - expected;
        err2 += d * d;
        count += 1;
        ph += f.pressure[i] * expected;
        hh += expected * expected;
    }
    let bottom = hydrostatic(z_min);
    let pressure_error = if count > 0 && bottom > 0.0 {
        (err2 / count as Real).sqrt() / bottom
    } else {
        0.0
    };
    Some(Rest {
        rms_speed: (sum2 / n as Real).sqrt(),
        max_speed: max2.sqrt(),
        surface_range,
        level,
        pressure_error,
        pressure_ratio: if hh > 0.0 { ph / hh } else { 0.0 },
    })
}

/// Highest minus lowest column top (see [`Rest::surface_range`]).
fn surface_range(f: &PhaseParticles, spacing: Real, level: Real) -> Real {
    let top: Vec<usize> = (0..f.len())
        .filter(|&i| f.pos.z[i] > level - 2.0 * spacing)
        .collect();
    if top.is_empty() {
        return 0.0;
    }
    let centre = [0, 1].map(|k| {
        let c = if k == 0 { &f.pos.x } else { &f.pos.y };
        top.iter().map(|&i| c[i]).sum::<Real>() / top.len() as Real
    });
    let radius = |x: Real, y: Real| (x - centre[0]).hypot(y - centre[1]);
    let reach = 0.8
        * top
            .iter()
            .map(|&i| radius(f.pos.x[i], f.pos.y[i]))
            .fold(0.0, Real::max);
    let width = 2.0 * spacing;
    let mut columns = std::collections::HashMap::new();
    for i in 0..f.len() {
        let key = [f.pos.x[i], f.pos.y[i]].map(|c| (c / width).floor() as i64);
        let z = columns.entry(key).or_insert(Real::MIN);
        *z = Real::max(*z, f.pos.z[i]);
    }
    // Whole columns by their centre: one cut by the circle would hold only
    // the few particles of its inner corner, perhaps none of them on top.
    let inside = |k: &[i64; 2]| {
        let [x, y] = k.map(|c| (c as Real + 0.5) * width);
        radius(x, y) < reach
    };
    let (lo, hi) = columns
        .iter()
        .filter(|(k, _)| inside(k))
        .fold((Real::MAX, Real::MIN), |(lo, hi), (_, &z)| {
            (lo.min(z), hi.max(z))
        });
    if lo > hi { 0.0 } else { hi - lo }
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

    /// Drops over a bath are splash; a sheet still joined to it is not,
    /// however high it reaches.
    #[test]
    fn splash_is_what_is_detached_from_the_bath() {
        let dx = 0.01;
        let mut pts = lattice_block([-0.1, -0.1, 0.0], [0.1, 0.1, 0.1], dx);
        let n_bath = pts.len();
        // A sheet one particle thick rising from the surface to 0.2 m.
        pts.extend((0..10).map(|k| [0.0, 0.0, 0.105 + dx * k as Real]));
        assert_eq!(detached_above(&bath(pts.clone()), 0.1, dx), 0);
        // A drop of 8 particles 3 spacings over the sheet's top and one
        // lone particle over the surface, 1.6 spacings above the top layer.
        pts.extend(lattice_block([0.0, 0.0, 0.22], [0.02, 0.02, 0.24], dx));
        pts.push([0.05, 0.05, 0.095 + 1.6 * dx]);
        let f = bath(pts);
        assert_eq!(f.len(), n_bath + 10 + 9);
        assert_eq!(detached_above(&f, 0.1, dx), 9);
    }

    /// A column of particles one spacing apart rising at 2 m/s carries
    /// m v / dx through any plane; falling ones carry nothing up.
    #[test]
    fn upward_flux_is_the_rising_mass_per_second() {
        let dx = 0.01;
        let mut f = PhaseParticles::default();
        for k in 0..20 {
            f.push([0.0, 0.0, 0.003 + dx * k as Real], [0.0, 0.0, 2.0]);
            f.push([0.5, 0.0, 0.003 + dx * k as Real], [0.0, 0.0, -2.0]);
        }
        let flux = upward_flux(&f, 0.1, dx, 0.001);
        assert!((flux - 0.001 * 2.0 / dx).abs() < 1e-12, "{flux}");
    }

    /// Uniform offsets in [-amplitude, amplitude] from a seeded LCG, so the
    /// disordered lattices of the tests are the same on every machine.
    fn offsets(seed: u64, amplitude: Real) -> impl FnMut() -> Real {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            amplitude * (2.0 * (state >> 11) as Real / (1u64 << 53) as Real - 1.0)
        }
    }

    /// A smooth Gaussian cavity n0 exp(-r^2 / b^2) pressed into a jittered
    /// lattice (each column shifted down by the cavity's depth there, every
    /// particle then moved up to 0.15 spacing), at four offsets of the
    /// lattice from the axis: the measured depth is its n0 within 20 %
    /// (mean within 10 %) for widths b of 1.5 to 3 spacings. The highest
    /// particle of a column 1.5 spacings wide, the measure before, read
    /// 0.37-0.73 of n0 on average on such cavities.
    #[test]
    fn a_narrow_smooth_cavity_is_measured_at_its_deepest_point() {
        let (dx, level) = (0.01, 0.12);
        let mut jitter = offsets(0x9e37_79b9_7f4a_7c15_u64, 0.15 * dx);
        for b in [1.5 * dx, 2.0 * dx, 3.0 * dx] {
            let n0 = 2.0 * dx;
            let mut ratios = Vec::new();
            for off in [[0.0, 0.0], [0.5, 0.0], [0.5, 0.5], [0.3, 0.1]] {
                let pts = lattice_block([-0.1, -0.1, 0.0], [0.1, 0.1, level], dx)
                    .into_iter()
                    .map(|p| {
                        let (x, y) = (p[0] + off[0] * dx, p[1] + off[1] * dx);
                        let dent = n0 * (-(x * x + y * y) / (b * b)).exp();
                        [x + jitter(), y + jitter(), p[2] - dent + jitter()]
                    })
                    .filter(|p| p[2] > 0.0)
                    .collect();
                let c = cavity(&bath(pts), [0.0, 0.0], level, dx, 0.025);
                ratios.push(c.depth / n0);
            }
            let mean = ratios.iter().sum::<Real>() / ratios.len() as Real;
            assert!(
                ratios.iter().all(|r| (r - 1.0).abs() < 0.2) && (mean - 1.0).abs() < 0.1,
                "b = {b}: depth / n0 = {ratios:?}"
            );
        }
    }

    /// A flat bath whose particles lie up to 0.15 spacing off their lattice,
    /// and one packed face-centred (each layer shifted by half a spacing):
    /// no buried particle reads as the surface anywhere, so the depth is
    /// zero within half a spacing at every point.
    #[test]
    fn a_disordered_flat_bath_reads_flat_everywhere() {
        let (dx, level) = (0.01, 0.1);
        let mut jitter = offsets(7_u64, 0.15 * dx);
        let lattice = lattice_block([-0.1, -0.1, 0.0], [0.1, 0.1, level], dx);
        let jittered: Vec<_> = lattice
            .iter()
            .map(|p| [p[0] + jitter(), p[1] + jitter(), p[2] + jitter()])
            .collect();
        let staggered: Vec<_> = lattice
            .iter()
            .map(|p| {
                let odd = ((p[2] / dx) as i64 % 2) as Real;
                [p[0] + 0.5 * dx * odd, p[1] + 0.5 * dx * odd, p[2]]
            })
            .collect();
        for pts in [jittered, staggered] {
            let f = bath(pts);
            let level = still_level(&f, dx).unwrap();
            for i in -3..=3 {
                for j in -3..=3 {
                    let at = [0.021 * i as Real, 0.017 * j as Real];
                    let d = depth_at(&f, at, level, dx);
                    assert!(d.abs() < 0.5 * dx, "{at:?}: depth {d}");
                }
            }
        }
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
