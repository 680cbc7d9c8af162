//! The weakly compressible scheme's pair terms: Wendland C2, the symmetric
//! (momentum-conserving) pressure gradient, Morris' laminar viscosity and
//! Monaghan's artificial viscosity; and the continuity equation's pair term
//! with delta-SPH density diffusion.

use super::{Neighbours, PairTerms, Side};
use crate::Real;
use crate::physics::kernels::WendlandC2;
use wide::f64x4;

/// Weakly compressible SPH: Wendland C2, symmetric pressure gradient
/// (momentum-conserving), Morris laminar viscosity, Monaghan artificial viscosity.
pub struct WcsphPairs {
    pub wendland: WendlandC2,
    /// Smoothing length h/2 (the scale in the viscous terms and dt limits).
    pub hs: Real,
    pub eta2: Real,
    pub alpha: Real,
    /// delta of delta-SPH (0.1 is usual).
    pub delta: Real,
}

impl PairTerms for WcsphPairs {
    #[inline(always)]
    fn density_w(&self, r2: Real) -> Real {
        self.wendland.w_r(r2.sqrt())
    }
    #[inline(always)]
    fn density_w4(&self, r2: f64x4) -> f64x4 {
        self.wendland.w_r4(r2.sqrt())
    }
    #[inline(always)]
    fn density_grad_factor(&self, r2: Real) -> Real {
        self.wendland.grad_factor_r(r2.sqrt())
    }
    #[inline(always)]
    fn pair(
        &self,
        i: &Side,
        j: &Neighbours,
        c: Real,
        d: [f64x4; 3],
        r2: f64x4,
        r: f64x4,
    ) -> [f64x4; 3] {
        let splat = f64x4::splat;
        let gf = self.wendland.grad_factor_inside4(r);
        let vij = [0, 1, 2].map(|k| splat(i.vel[k]) - j.vel[k]);
        let vr = vij[0] * d[0] + vij[1] * d[1] + vij[2] * d[2];
        let denom = f64x4::ONE / (r2 + splat(self.eta2));
        // Pi_ij = -alpha c mu / rho_mean on approach only, the term
        // -m_j Pi_ij grad W; the mean of 1/rho stands in for
        // 1/mean(rho) (equal to 1e-4 here).
        let mu = splat(self.hs) * vr.fast_min(f64x4::ZERO) * denom;
        // Across phases, (p_i + p_j) / (rho_i rho_j) (Colagrossi & Landrini
        // 2003): p_i / rho_i^2 + p_j / rho_j^2 weighs the lighter side's
        // pressure by its density ratio, and a slag layer at rest on steel
        // (3000 on 7000) was set moving at 1 m/s within 0.6 s.
        let pressure = if j.across {
            (splat(i.pressure) + j.pressure) * splat(i.inv_density) * j.inv_density
        } else {
            splat(i.pressure_term) + j.pressure_term
        };
        let fp = splat(-j.mass) * pressure
            + splat(j.mass * self.alpha * c)
                * mu
                * splat(0.5)
                * (splat(i.inv_density) + j.inv_density);
        let fv = splat(j.mass * (i.viscosity + j.viscosity) * i.inv_density)
            * j.inv_density
            * r2
            * gf
            * denom;
        [0, 1, 2].map(|k| fp * gf * d[k] + fv * vij[k])
    }
}

impl WcsphPairs {
    /// `viscous_guard` is eta^2 / h_s^2 (`Numerics::viscous_guard`),
    /// `alpha` the artificial viscosity, `delta` the density diffusion.
    pub fn new(h: Real, viscous_guard: Real, alpha: Real, delta: Real) -> Self {
        let hs = 0.5 * h;
        Self {
            wendland: WendlandC2::new(h),
            hs,
            eta2: viscous_guard * hs * hs,
            alpha,
            delta,
        }
    }
}

/// Molteni & Colagrossi's density diffusion between two particles of one
/// phase, less its hydrostatic part so a resting column keeps its density
/// gradient: `coefficient` = 2 delta h_s c, `hydro` = rho0 / c^2, `d` =
/// x_i - x_j. Subtracted from rho_i v_ij . d in the continuity sum.
/// Molteni's r^2 / (r^2 + eta^2) guard is not needed: the Wendland gradient
/// factor the sum multiplies by is finite at r = 0.
#[inline(always)]
pub fn density_diffusion(
    coefficient: Real,
    hydro: Real,
    g: [Real; 3],
    d: [Real; 3],
    rho_i: Real,
    rho_j: Real,
) -> Real {
    let hydrostatic = -hydro * (g[0] * d[0] + g[1] * d[1] + g[2] * d[2]);
    coefficient * (rho_j - rho_i - hydrostatic)
}

#[cfg(test)]
mod tests {
    use super::super::tests::{pushes_drags_and_conserves_momentum, resists_approach_only};
    use super::*;

    #[test]
    fn pressure_repels_viscosity_drags_and_momentum_is_conserved() {
        let h = 0.05;
        pushes_drags_and_conserves_momentum(&WcsphPairs::new(h, 0.01, 0.0, 0.1), h);
        pushes_drags_and_conserves_momentum(&WcsphPairs::new(h, 0.01, 0.05, 0.1), h);
    }

    /// A resting column in hydrostatic balance diffuses nothing.
    #[test]
    fn density_diffusion_spares_the_hydrostatic_gradient() {
        let (rho0, c, g) = (1000.0, 20.0, [0.0, 0.0, -9.81]);
        let hydro = rho0 / (c * c);
        // j 0.01 m below i: denser by rho0 g 0.01 / c^2.
        let d = [0.0, 0.0, 0.01];
        let rho_j = rho0 + hydro * 9.81 * 0.01;
        assert!(density_diffusion(1.0, hydro, g, d, rho0, rho_j).abs() < 1e-12);
        assert!(density_diffusion(1.0, hydro, g, d, rho0, rho_j + 1.0) > 0.0);
    }

    /// Monaghan's artificial viscosity acts only on approach.
    #[test]
    fn artificial_viscosity_resists_approach_only() {
        let h = 0.05;
        resists_approach_only(
            &WcsphPairs::new(h, 0.01, 0.0, 0.1),
            &WcsphPairs::new(h, 0.01, 0.5, 0.1),
            h,
        );
    }
}
