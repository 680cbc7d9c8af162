//! Sampling shapes into particles: fluid lattices and wall layers.

use crate::Real;

/// Cell-centred lattice filling [min, max]: per axis round(extent/spacing)
/// particles, the spacing stretched a hair so the block is filled exactly.
pub fn lattice_block(min: [Real; 3], max: [Real; 3], spacing: Real) -> Vec<[Real; 3]> {
    let axis = |a: usize| interior_coords(min[a], max[a], spacing);
    let (xs, ys, zs) = (axis(0), axis(1), axis(2));
    let mut out = Vec::with_capacity(xs.len() * ys.len() * zs.len());
    for &z in &zs {
        for &y in &ys {
            for &x in &xs {
                out.push([x, y, z]);
            }
        }
    }
    out
}

/// How many particles `lattice_block` would place.
pub fn lattice_count(min: [Real; 3], max: [Real; 3], spacing: Real) -> usize {
    (0..3)
        .map(|a| interior_coords_len(min[a], max[a], spacing))
        .product()
}

fn interior_coords_len(lo: Real, hi: Real, spacing: Real) -> usize {
    (((hi - lo) / spacing).round() as usize).max(1)
}

fn interior_coords(lo: Real, hi: Real, spacing: Real) -> Vec<Real> {
    let n = interior_coords_len(lo, hi, spacing);
    let s = (hi - lo) / n as Real;
    (0..n).map(|i| lo + (i as Real + 0.5) * s).collect()
}

/// Walls of a box whose inner faces are [min, max]: `layers` layers of
/// particles behind each face, the first half a spacing behind it, the next
/// offset by one more spacing, corners and edges filled. No walls across
/// periodic axes; none on top when `open_top`.
pub fn box_walls(
    min: [Real; 3],
    max: [Real; 3],
    spacing: Real,
    layers: u32,
    open_top: bool,
    periodic: [bool; 3],
) -> Vec<[Real; 3]> {
    // Per axis: coordinates, each tagged as wall or interior.
    let axis = |a: usize| {
        let mut c: Vec<(Real, bool)> = interior_coords(min[a], max[a], spacing)
            .into_iter()
            .map(|x| (x, false))
            .collect();
        if !periodic[a] {
            for k in 0..layers {
                let off = (k as Real + 0.5) * spacing;
                c.insert(0, (min[a] - off, true));
                if !(a == 2 && open_top) {
                    c.push((max[a] + off, true));
                }
            }
        }
        c
    };
    let (xs, ys, zs) = (axis(0), axis(1), axis(2));
    let mut out = Vec::new();
    for &(z, wz) in &zs {
        for &(y, wy) in &ys {
            for &(x, wx) in &xs {
                if wx || wy || wz {
                    out.push([x, y, z]);
                }
            }
        }
    }
    out
}

/// Lattice sums used to calibrate walls, for a density kernel `w(r^2)`:
/// (bulk, half): the sum over a full cubic lattice of spacing `dx` around a
/// particle, and over the half of it at or above the particle (the particle
/// sits dx/2 from a flat wall face).
pub fn lattice_sums(dx: Real, h: Real, w: impl Fn(Real) -> Real) -> (Real, Real) {
    let n = (h / dx).ceil() as i64 + 1;
    let (mut full, mut half) = (0.0, 0.0);
    for k in -n..=n {
        for j in -n..=n {
            for i in -n..=n {
                let r2 = dx * dx * (i * i + j * j + k * k) as Real;
                let v = w(r2);
                full += v;
                if k >= 0 {
                    half += v;
                }
            }
        }
    }
    (full, half)
}

/// Visits the wall particles a particle dx/2 above a flat wall sees, for
/// each of 4 x 4 in-plane offsets between the wall and fluid lattices:
/// `f(offset, [x, y, z])`, offsets in order, z the height below the particle.
fn flat_wall_points(
    dx: Real,
    h: Real,
    spacing: Real,
    layers: u32,
    mut f: impl FnMut(usize, [Real; 3]),
) -> usize {
    let n = (h / spacing).ceil() as i64 + 1;
    let offsets = 4;
    for oy in 0..offsets {
        for ox in 0..offsets {
            let (fx, fy) = (
                ox as Real / offsets as Real * spacing,
                oy as Real / offsets as Real * spacing,
            );
            for k in 0..layers {
                let z = 0.5 * dx + (k as Real + 0.5) * spacing;
                for j in -n..=n {
                    for i in -n..=n {
                        let x = i as Real * spacing + fx;
                        let y = j as Real * spacing + fy;
                        f(oy * offsets + ox, [x, y, z]);
                    }
                }
            }
        }
    }
    offsets * offsets
}

/// Sum of `w` over the wall layers seen by a particle dx/2 above a flat wall,
/// averaged over in-plane offsets between the wall and fluid lattices.
pub fn wall_sum(dx: Real, h: Real, spacing: Real, layers: u32, w: impl Fn(Real) -> Real) -> Real {
    let mut total = 0.0;
    let n = flat_wall_points(dx, h, spacing, layers, |_, [x, y, z]| {
        total += w(x * x + y * y + z * z);
    });
    total / n as Real
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_is_filled_at_the_given_spacing() {
        let p = lattice_block([0.0; 3], [0.1, 0.05, 0.2], 0.01);
        assert_eq!(p.len(), 10 * 5 * 20);
        assert!((p[0][0] - 0.005).abs() < 1e-12);
        let top = p.iter().map(|q| q[2]).fold(0.0, Real::max);
        assert!((top - 0.195).abs() < 1e-12);
    }

    #[test]
    fn box_walls_are_a_closed_shell_of_the_requested_layers() {
        let s = 0.01;
        let w = box_walls([0.0; 3], [0.1, 0.1, 0.1], s, 2, false, [false; 3]);
        // (10 + 4)^3 lattice points minus the 10^3 interior.
        assert_eq!(w.len(), 14 * 14 * 14 - 1000);
        // Nothing inside the inner box; the nearest layer half a spacing away.
        assert!(
            w.iter()
                .all(|p| p.iter().any(|&c| !(0.0..=0.1).contains(&c)))
        );
        let nearest_floor = w
            .iter()
            .filter(|p| p[2] < 0.0)
            .map(|p| p[2])
            .fold(-1.0, Real::max);
        assert!((nearest_floor + 0.005).abs() < 1e-12);
        let open = box_walls([0.0; 3], [0.1, 0.1, 0.1], s, 2, true, [false, true, false]);
        assert!(open.iter().all(|p| p[2] < 0.1 && p[1] > 0.0 && p[1] < 0.1));
    }
}
