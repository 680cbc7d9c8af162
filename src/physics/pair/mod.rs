//! The SPH pair terms of each scheme: what particle i feels from a lane
//! chunk of four neighbours j of one set (a phase, or the walls), and the
//! kernel each scheme sums its density with. [`thesis`] is the thesis as
//! written, [`wcsph`] the weakly compressible scheme. The passes are generic
//! over [`PairTerms`], so the hot loops are monomorphised per scheme.

pub mod thesis;
pub mod wcsph;

use crate::Real;
use wide::f64x4;

pub use thesis::ThesisPairs;
pub use wcsph::WcsphPairs;

/// What a pair term needs to know about particle i.
#[derive(Clone, Copy, Debug)]
pub struct Side {
    pub density: Real,
    /// 1 / density and pressure / density^2, precomputed per particle so
    /// the pair loops do not divide.
    pub inv_density: Real,
    pub pressure_term: Real,
    pub pressure: Real,
    pub viscosity: Real,
    pub vel: [Real; 3],
}

/// The same for one lane chunk of neighbours j, all of one set.
pub struct Neighbours {
    /// Of another phase than i: the weakly compressible pressure term
    /// takes the multiphase form (`WcsphPairs::pair`).
    pub across: bool,
    pub mass: Real,
    pub viscosity: Real,
    pub inv_density: f64x4,
    pub pressure_term: f64x4,
    pub pressure: f64x4,
    pub vel: [f64x4; 3],
}

pub trait PairTerms: Sync {
    /// Kernel of the density summation, of r^2.
    fn density_w(&self, r2: Real) -> Real;
    /// `density_w` of four r^2 at once.
    fn density_w4(&self, r2: f64x4) -> f64x4;
    /// Its gradient as a factor of r_vec.
    fn density_grad_factor(&self, r2: Real) -> Real;
    /// Accelerations of i due to a lane chunk of neighbours j within the
    /// support: `d` = x_i - x_j, `r2` = |d|^2 and `r` = |d| kept above
    /// zero, so every lane is finite (the caller masks r = 0). No branches:
    /// the lanes are vectors.
    fn pair(
        &self,
        i: &Side,
        j: &Neighbours,
        sound_speed: Real,
        d: [f64x4; 3],
        r2: f64x4,
        r: f64x4,
    ) -> [f64x4; 3];
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    pub fn side(pressure: Real, vel: [Real; 3]) -> Side {
        Side {
            density: 1000.0,
            inv_density: 1e-3,
            pressure_term: pressure * 1e-6,
            pressure,
            viscosity: 1e-3,
            vel,
        }
    }

    pub fn neighbours(pressure: Real, vel: [Real; 3]) -> Neighbours {
        Neighbours {
            across: false,
            mass: 1e-3,
            viscosity: 1e-3,
            inv_density: f64x4::splat(1e-3),
            pressure_term: f64x4::splat(pressure * 1e-6),
            pressure: f64x4::splat(pressure),
            vel: vel.map(f64x4::splat),
        }
    }

    /// The acceleration of i from j at offset x_i - x_j = (dx, 0, 0), j
    /// in every lane (all lanes must agree).
    pub fn force(terms: &impl PairTerms, i: &Side, j: &Neighbours, dx: Real) -> [Real; 3] {
        let d = [f64x4::splat(dx), f64x4::ZERO, f64x4::ZERO];
        let r2 = d[0] * d[0];
        let f = terms.pair(i, j, 1.0, d, r2, r2.sqrt());
        let lanes = f.map(|v| v.to_array());
        for l in &lanes {
            assert!(l.iter().all(|x| *x == l[0]), "lanes agree: {l:?}");
        }
        lanes.map(|l| l[0])
    }

    /// `damped` (with an artificial viscosity) resists i's approach to j
    /// more than `plain` (without) and their separation not at all.
    pub fn resists_approach_only(plain: &impl PairTerms, damped: &impl PairTerms, h: Real) {
        let j = neighbours(0.0, [0.0; 3]);
        for (vx, approaching) in [(-1.0, true), (1.0, false)] {
            let i = side(0.0, [vx, 0.0, 0.0]);
            let (a, b) = (
                force(plain, &i, &j, 0.6 * h),
                force(damped, &i, &j, 0.6 * h),
            );
            if approaching {
                assert!(
                    b[0] > a[0],
                    "approach (i at +x moving -x) is resisted: {a:?} {b:?}"
                );
            } else {
                assert_eq!(a, b, "separation is not damped");
            }
        }
    }

    /// Pressure pushes i away from j, viscosity pulls their velocities
    /// together, and the pair's two evaluations are exactly opposite (equal
    /// masses and densities): momentum is conserved pair by pair.
    pub fn pushes_drags_and_conserves_momentum(terms: &impl PairTerms, h: Real) {
        let dx = 0.6 * h;
        let still = force(
            terms,
            &side(100.0, [0.0; 3]),
            &neighbours(100.0, [0.0; 3]),
            dx,
        );
        assert!(still[0] > 0.0, "pressure pushes i along +x: {still:?}");
        assert_eq!((still[1], still[2]), (0.0, 0.0));
        let dragged = force(
            terms,
            &side(0.0, [0.0; 3]),
            &neighbours(0.0, [0.0, 1.0, 0.0]),
            dx,
        );
        assert!(dragged[1] > 0.0, "j moving along +y drags i: {dragged:?}");
        let braked = force(
            terms,
            &side(0.0, [0.0, 1.0, 0.0]),
            &neighbours(0.0, [0.0; 3]),
            dx,
        );
        assert!(braked[1] < 0.0, "i moving along +y is braked: {braked:?}");
        let (vi, vj) = ([0.3, -0.2, 0.1], [-0.1, 0.4, 0.0]);
        let on_i = force(terms, &side(50.0, vi), &neighbours(80.0, vj), dx);
        let on_j = force(terms, &side(80.0, vj), &neighbours(50.0, vi), -dx);
        assert_eq!(on_i, on_j.map(|x| -x));
    }
}
