//! How large a case's world will be, estimated from the case alone before
//! anything is allocated: a tiny spacing, `layers = 100000` or a huge
//! nozzle otherwise allocate until the process aborts (issue 17).

use crate::Real;
use crate::case::{Case, ConverterCfg, DrumCfg, Shape};

/// Bytes a particle costs, fluid and walls with their workspace: 228 at
/// 1 M particles, 304 at 50 k (docs/performance.md), before a fluid
/// particle's inertia, added mass and tracer added 8 each; the larger, for
/// a bound.
pub const BYTES_PER_PARTICLE: Real = 328.0;

/// Bytes per cell of the neighbour grid per phase (a count and a start).
const BYTES_PER_CELL: Real = 16.0;

/// Bytes per point of a nozzle's exit pattern (two offsets).
const BYTES_PER_EXIT_POINT: Real = 16.0;

/// An upper estimate of a case's particles and memory at t = 0.
#[derive(Clone, Copy, Debug)]
pub struct Size {
    pub fluid: Real,
    pub walls: Real,
    pub cells: Real,
    /// Points of the sources' exit patterns, one per spacing^2 of disc.
    pub exit_points: Real,
    pub bytes: Real,
}

/// The particles a case starts with (blocks and `[[initial]]` rows
/// exactly, fills as the converter's or drum's cross-sections, or a box,
/// up to their height), its wall particles (the vessel's inner surface
/// grown by the layers, times the layers), its
/// grid cells, and the bytes they take. In floating point: nothing
/// overflows, whatever the spacing.
pub fn estimate(case: &Case) -> Size {
    let spacing = |phase: &str| {
        case.phases
            .iter()
            .find(|p| p.name == phase)
            .map_or(Real::INFINITY, |p| p.spacing)
    };
    let count = |min: [Real; 3], max: [Real; 3], dx: Real| -> Real {
        (0..3)
            .map(|a| ((max[a] - min[a]) / dx).max(0.0).floor())
            .product()
    };
    let (lo, hi) = vessel_box(case);
    let blocks: Real = case
        .blocks
        .iter()
        .map(|b| count(b.min, b.max, spacing(&b.phase)))
        .sum();
    let fills: Real = case
        .fills
        .iter()
        .map(|f| {
            let top = f.height.min(hi[2]);
            let bottom = f.from.unwrap_or(lo[2]).max(lo[2]);
            let dx = spacing(&f.phase);
            let b = &case.boundary;
            match (&b.shape, &b.converter, &b.drum) {
                (Shape::Converter, Some(c), _) => converter_fill(c, bottom, top, dx),
                (Shape::Drum, _, Some(d)) => drum_fill(d, bottom, top, dx),
                _ => count([lo[0], lo[1], bottom], [hi[0], hi[1], top], dx),
            }
        })
        .sum();
    let rows: usize = case.initial.iter().map(|i| i.rows.len()).sum();
    let fluid = blocks + fills + rows as Real;
    let min_spacing = case
        .phases
        .iter()
        .map(|p| p.spacing)
        .fold(Real::INFINITY, Real::min);
    let ws = case.boundary.spacing.unwrap_or(min_spacing);
    let layers = case.boundary.layers as Real;
    let b = &case.boundary;
    let walls = match (&b.shape, &b.converter, &b.drum) {
        (Shape::None, ..) => 0.0,
        (Shape::Converter, Some(c), _) => converter_area(c, layers * ws) * layers / (ws * ws),
        (Shape::Drum, _, Some(d)) => drum_area(d, layers * ws) * layers / (ws * ws),
        // A box: its wall lattice counted as `geometry::box_walls` lays it,
        // interior points per axis and the layers beyond each walled face.
        _ => {
            let points = |a: usize, walled: bool| {
                let n = ((hi[a] - lo[a]) / ws).round().max(1.0);
                let faces = match a {
                    _ if case.domain.is_periodic(a) => 0.0,
                    2 if b.open_top => 1.0,
                    _ => 2.0,
                };
                if walled { n + faces * layers } else { n }
            };
            let all: Real = (0..3).map(|a| points(a, true)).product();
            all - (0..3).map(|a| points(a, false)).product::<Real>()
        }
    };
    let d = &case.domain;
    let cells: Real = (0..3)
        .map(|a| ((d.max[a] - d.min[a]) / case.kernel.h).ceil().max(1.0))
        .product();
    let disc = |d: Real, dx: Real| 0.25 * std::f64::consts::PI * (d / dx).powi(2) + 1.0;
    let exit_points: Real = case
        .lances
        .iter()
        .map(|l| l.nozzles as Real * disc(l.nozzle_diameter, spacing(&l.phase)))
        .chain(
            case.tuyeres
                .iter()
                .map(|t| disc(t.diameter, spacing(&t.phase))),
        )
        // A fold from +0: an empty sum of floats is -0, printed "-0".
        .fold(0.0, |a, b| a + b);
    let bytes = (fluid + walls) * BYTES_PER_PARTICLE
        + cells * BYTES_PER_CELL * case.phases.len().max(1) as Real
        + exit_points * BYTES_PER_EXIT_POINT;
    Size {
        fluid,
        walls,
        cells,
        exit_points,
        bytes,
    }
}

/// At most the lattice points of spacing `dx` inside a converter between
/// `bottom` and `top`: per layer, pi (r / dx + 1)^2 bounds the points of a
/// disc of radius r (its cross-section at the layer's top, the widest in
/// the lower cone). Sampled at no more than 1,000 layers, so a tiny spacing
/// costs no time (its case is refused by its size anyway).
fn converter_fill(c: &ConverterCfg, bottom: Real, top: Real, dx: Real) -> Real {
    let layers = ((top - bottom) / dx).max(0.0).floor();
    if !layers.is_finite() || layers == 0.0 {
        return 0.0;
    }
    let samples = layers.min(1000.0);
    let step = (top - bottom) / samples;
    let per_sample: Real = (0..samples as usize)
        .map(|k| {
            let z = (bottom + (k + 1) as Real * step).min(c.top());
            let r = c.radius_at(z).unwrap_or(0.0);
            std::f64::consts::PI * (r / dx + 1.0).powi(2)
        })
        .sum();
    per_sample * layers / samples
}

/// At least the area of a converter's inner surface grown by `grow` (the
/// wall layers lie outside it): its profile revolved, sampled at 1,000
/// heights, and the flat floor.
fn converter_area(c: &ConverterCfg, grow: Real) -> Real {
    let (z0, z1) = (c.lowest_z(), c.top());
    let n = 1000;
    let at = |k: usize| {
        let z = z0 + (z1 - z0) * k as Real / n as Real;
        (z, c.radius_at(z.min(z1)).unwrap_or(0.0) + grow)
    };
    let floor = std::f64::consts::PI * at(0).1.powi(2);
    floor
        + (0..n)
            .map(|k| {
                let ((za, ra), (zb, rb)) = (at(k), at(k + 1));
                // The frustum's lateral area, the larger radius for a bound.
                2.0 * std::f64::consts::PI * ra.max(rb) * (zb - za).hypot(rb - ra)
            })
            .sum::<Real>()
}

/// At most the lattice points of spacing `dx` inside a drum between
/// `bottom` and `top`: per layer, the widest chord of the drum's circle
/// over the layer's height, plus one, times the points along its length.
/// Sampled at no more than 1,000 layers, as `converter_fill`.
fn drum_fill(d: &DrumCfg, bottom: Real, top: Real, dx: Real) -> Real {
    let (lo, hi) = (d.centre[2] - d.radius, d.centre[2] + d.radius);
    let (bottom, top) = (bottom.max(lo), top.min(hi));
    let layers = ((top - bottom) / dx).max(0.0).floor();
    if !layers.is_finite() || layers == 0.0 {
        return 0.0;
    }
    let samples = layers.min(1000.0);
    let step = (top - bottom) / samples;
    let along = (d.length / dx).floor();
    let per_sample: Real = (0..samples as usize)
        .map(|k| {
            let (za, zb) = (bottom + k as Real * step, bottom + (k + 1) as Real * step);
            // The chord is widest at the level nearest the centre.
            let z = d.centre[2].clamp(za, zb) - d.centre[2];
            let chord = 2.0 * (d.radius * d.radius - z * z).max(0.0).sqrt();
            (chord / dx + 1.0) * along
        })
        .sum();
    per_sample * layers / samples
}

/// The area of a drum's inner surface grown by `grow` (the wall layers lie
/// outside it): the mantle, and both end caps where it has them.
fn drum_area(d: &DrumCfg, grow: Real) -> Real {
    let r = d.radius + grow;
    let caps = if d.end_caps { 2.0 } else { 0.0 };
    2.0 * std::f64::consts::PI * r * (d.length + caps * grow) + caps * std::f64::consts::PI * r * r
}

/// The vessel's bounding box (the domain without one).
fn vessel_box(case: &Case) -> ([Real; 3], [Real; 3]) {
    let b = &case.boundary;
    match (&b.shape, &b.converter, &b.drum) {
        (Shape::Converter, Some(c), _) => {
            let r = c.barrel_radius.max(c.bottom_radius);
            let top = c.top_z.unwrap_or(c.barrel_top_z).max(c.barrel_top_z);
            let lo = [c.axis[0] - r, c.axis[1] - r, c.floor_z - c.dish_depth];
            let hi = [c.axis[0] + r, c.axis[1] + r, top];
            (lo, hi)
        }
        (Shape::Drum, _, Some(dr)) => {
            let r = dr.radius;
            let l = 0.5 * dr.length;
            let lo = [0, 1, 2].map(|a| dr.centre[a] - r.max(l));
            let hi = [0, 1, 2].map(|a| dr.centre[a] + r.max(l));
            (lo, hi)
        }
        (Shape::Box, _, _) => (b.min, b.max),
        _ => (case.domain.min, case.domain.max),
    }
}

/// The memory this machine has free (Linux: MemAvailable), if known.
pub fn available_memory() -> Option<Real> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: Real = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuses a case whose estimate exceeds the free memory, saying how much
/// it needs and what to change.
pub fn check_fits(size: &Size, available: Real) -> Result<(), String> {
    if size.bytes.is_nan() || size.bytes > available {
        return Err(format!(
            "the case needs about {:.3} GB ({:.3e} fluid and {:.3e} wall particles, {:.3e} grid cells, {:.3e} nozzle exit points) and this machine has {:.3} GB free: coarsen a spacing, raise kernel.h, fewer boundary.layers, a smaller domain or nozzle; or pass --no-memory-check",
            size.bytes / 1e9,
            size.fluid,
            size.walls,
            size.cells,
            size.exit_points,
            available / 1e9
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const DRUM: &str = r#"
[simulation]
end_time = 1.0
output_interval = 0.1
[kernel]
h = 0.01
[domain]
min = [-0.07, -0.03, -0.07]
max = [0.07, 0.03, 0.07]
[[phase]]
name = "glycerol"
rest_density = 1260.0
spacing = 0.004
sound_speed = 5.0
[[fill]]
phase = "glycerol"
height = 0.01
[boundary]
shape = "drum"
layers = 2
spacing = 0.002
[boundary.drum]
centre = [0.0, 0.0, 0.0]
radius = 0.05
length = 0.04
"#;

    #[test]
    fn a_case_that_cannot_fit_is_refused_and_an_example_fits() {
        let text = crate::examples::find("converter-water").unwrap();
        let case = crate::case::parse("converter-water.toml", text, &[]).unwrap();
        let size = estimate(&case);
        // 29,164 water and 63,509 wall particles built: the estimate bounds
        // them within 30 % (the bounding box gave 2.2x and 2.0x).
        assert!(
            size.fluid >= 29_164.0 && size.fluid < 1.3 * 29_164.0,
            "{size:?}"
        );
        assert!(
            size.walls >= 63_509.0 && size.walls < 1.3 * 63_509.0,
            "{size:?}"
        );
        assert!(check_fits(&size, 1e9).is_ok());
        // A drum (the drum test's, with end caps and 5 mm walls) and a box
        // (the dam break): each bounds what is built within 30 %.
        let drum = crate::case::parse("drum.toml", DRUM, &[]).unwrap();
        let dam = crate::examples::find("dam-break").unwrap();
        let dam = crate::case::parse("dam-break.toml", dam, &[]).unwrap();
        for case in [drum, dam] {
            let size = estimate(&case);
            let sim = crate::simulation::Simulation::new(case);
            let fluid = sim.state.fluid.iter().map(|f| f.len()).sum::<usize>() as Real;
            let walls = sim.state.boundary.len() as Real;
            println!("{size:?}: built {fluid} fluid, {walls} walls");
            assert!(
                size.fluid >= fluid && size.fluid < 1.3 * fluid,
                "{size:?} {fluid}"
            );
            assert!(
                size.walls >= walls && size.walls < 1.3 * walls,
                "{size:?} {walls}"
            );
        }
        let sets = [crate::case::Override::parse("phase.0.spacing=1e-5").unwrap()];
        let tiny = crate::case::parse("converter-water.toml", text, &sets).unwrap();
        let e = check_fits(&estimate(&tiny), 24e9).unwrap_err();
        assert!(e.contains("--no-memory-check"), "{e}");
    }
}
