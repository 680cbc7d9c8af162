use super::profile::P2;
use crate::Real;
use crate::case::{Bottom, ConverterCfg, DrumAxis, DrumCfg};
use crate::math::{dot, sub};
use crate::particles::Vec3s;
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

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
        let behind = |q: P2| q[1] < c.top() - 2.0 * s && !c.contains(world(q[0], 0.0, q[1]), 0.0);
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

/// The sloshing modes are those of the tank the bath fills: a box's from
/// its sides and the depth over its floor; the default converter's (a cone
/// from r = 0.4125 m at 0.03 m to 0.725 m at 0.53 m) from the cylinder of
/// its free surface, r = 0.7094 m at 0.505 m, 0.475 m deep, whose lowest
/// mode (1, 1) lies at 0.74 Hz by hand.
#[test]
fn sloshing_modes_come_from_the_free_surface_and_the_depth_of_the_bath() {
    use super::Vessel;
    use crate::physics::sloshing;
    let g = 9.81;
    let tank = Vessel::Box {
        min: [-0.18, -0.18, 0.0],
        max: [0.18, 0.18, 0.45],
        open_top: true,
        periodic: [false; 3],
    };
    let (_, modes) = tank.sloshing_modes(0.12, g, 20.0).unwrap();
    assert_eq!(modes, sloshing::rectangular(0.36, 0.36, 0.12, g, 20.0));
    let converter = Vessel::Converter(ConverterCfg::default());
    let (what, modes) = converter.sloshing_modes(0.505, g, 20.0).unwrap();
    let r = 0.4125 + 0.3125 * 0.475 / 0.5;
    assert!(what.contains("0.709") && what.contains("0.475"), "{what}");
    let k = 1.84118 / r;
    let f11 = (g * k * (k * 0.475).tanh()).sqrt() / TAU;
    assert_eq!(modes[0].0, (1, 1));
    assert!(
        (modes[0].1 - f11).abs() < 1e-9 && (f11 - 0.74).abs() < 0.01,
        "{f11}"
    );
    assert!(converter.sloshing_modes(2.0, g, 20.0).is_none());
    assert!(tank.sloshing_modes(-0.1, g, 20.0).is_none());
}
