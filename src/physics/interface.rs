//! A DEM interface in the thesis scheme's density sum. Across SPH-DEM
//! each phase sums only itself and the walls (thesis eq. 2.11), so the
//! lighter phase's layers next to the interface sum short of their bulk
//! (a gas over liquid: 0.75 of it at h = 2.5 dx), their pressure clamps
//! to zero, and the gas column stands on layers that have no lateral
//! stiffness: a cubic start tips over (docs/validation.md, "Known gaps of
//! the ladder"). With `dem.density_completion` the heavier partner counts
//! in the lighter phase's sum as the walls do, each of its particles for
//! the mass that makes a flat interface sum the bulk's value.
//! The heavier phase's own sum stays as written: to it the lighter phase
//! is nearly empty space, and the force balance of its top layer, to the
//! precision of its own pressure, would otherwise press on a partner
//! hundreds of times lighter.

use crate::Real;
use crate::geometry;

/// In-plane offsets (per axis) between the two lattices averaged over.
const OFFSETS: u32 = 4;

/// The mass each particle of a heavier DEM partner of spacing `dx_b`
/// counts for in the density sum of a phase of particle mass `mass` and
/// spacing `dx_a`, kernel `w(r^2)` of support `h`: a particle of the
/// phase's flat lattice whose partner's flat lattice lies below at the
/// contact distance `gap` (twice the contact radius) then sums its bulk
/// value, averaged over the lattices' in-plane offsets. Zero when the
/// partner lies beyond the support.
pub fn completion_mass(
    mass: Real,
    dx_a: Real,
    dx_b: Real,
    gap: Real,
    h: Real,
    w: impl Fn(Real) -> Real,
) -> Real {
    let (full, half) = geometry::lattice_sums(dx_a, h, &w);
    let missing = full - half;
    let n = (h / dx_b).ceil() as i64 + 1;
    let mut partner = 0.0;
    for oy in 0..OFFSETS {
        for ox in 0..OFFSETS {
            let (sx, sy) = (ox as Real / OFFSETS as Real, oy as Real / OFFSETS as Real);
            for k in 0..=n {
                let z = gap + k as Real * dx_b;
                for j in -n..=n {
                    for i in -n..=n {
                        let (x, y) = ((i as Real + sx) * dx_b, (j as Real + sy) * dx_b);
                        partner += w(x * x + y * y + z * z);
                    }
                }
            }
        }
    }
    partner /= (OFFSETS * OFFSETS) as Real;
    if partner > 0.0 {
        mass * missing / partner
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::kernels::Poly6;

    /// A partner lattice of the same spacing one spacing below stands in
    /// for the phase's own missing half exactly (at zero offset; the
    /// offsets' average differs by under 1 %); at the thesis' contact
    /// distance, h / 2 = 1.25 dx, it is further and each of its particles
    /// counts for more (1.62 of the phase's mass at h = 2.5 dx); a finer
    /// partner's particles for less; beyond h, for nothing.
    #[test]
    fn the_partner_makes_up_the_missing_half_at_the_contact_distance() {
        let (dx, h) = (0.01, 0.025);
        let poly6 = Poly6::new(h);
        let w = |r2| poly6.w(r2);
        let touching = completion_mass(1.0, dx, dx, dx, h, w);
        assert!((touching - 1.0).abs() < 0.01, "{touching}");
        let thesis = completion_mass(1.0, dx, dx, 0.5 * h, h, w);
        assert!((thesis - 1.619).abs() < 0.001, "{thesis}");
        // A partner of half the spacing whose volume starts where the
        // coarser one's does (half a spacing before its first layer) has
        // 8 times the particles there, each counting for about an eighth
        // (0.93 of it: lattice sums, not a volume integral).
        let finer = completion_mass(1.0, dx, 0.5 * dx, 0.5 * h - 0.25 * dx, h, w);
        assert!(
            (finer / thesis * 8.0 - 1.0).abs() < 0.1,
            "{finer} against {thesis} / 8"
        );
        assert_eq!(completion_mass(1.0, dx, dx, 1.1 * h, h, w), 0.0);
    }
}
