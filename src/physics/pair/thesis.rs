//! The thesis' pair terms (its eqs. 2.11-2.14): poly6 density summation,
//! the spiky pressure gradient, the viscosity kernel's Laplacian.

use super::{Neighbours, PairTerms, Side};
use crate::Real;
use crate::physics::kernels::{Poly6, Spiky, ViscosityKernel};
use wide::f64x4;

/// The thesis as written: poly6 density, spiky pressure gradient with the
/// (p_i + p_j) / 2 rho_j average (eq. 2.13), viscosity Laplacian (eq. 2.14),
/// each force per unit volume divided by rho_i. Optionally Monaghan's
/// artificial viscosity, which the thesis does not have: its only
/// dissipation is the liquid's own viscosity, and its dam-break front runs
/// ahead as wcsph's does without alpha (docs/validation.md).
#[derive(Clone, Copy)]
pub struct ThesisPairs {
    pub poly6: Poly6,
    pub spiky: Spiky,
    pub visc: ViscosityKernel,
    /// Monaghan's alpha; 0 is the thesis as written.
    pub alpha: Real,
    /// h / 2 and the r^2 guard of Monaghan's term, as in wcsph.
    pub hs: Real,
    pub eta2: Real,
}

impl PairTerms for ThesisPairs {
    #[inline(always)]
    fn density_w(&self, r2: Real) -> Real {
        self.poly6.w(r2)
    }
    #[inline(always)]
    fn density_w4(&self, r2: f64x4) -> f64x4 {
        self.poly6.w4(r2)
    }
    #[inline(always)]
    fn density_grad_factor(&self, r2: Real) -> Real {
        self.poly6.grad_factor(r2)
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
        let gf = self.spiky.grad_factor_inside4(r);
        // The thesis prints eq. 2.13 without the minus of -grad p; pressure must push apart.
        let fp =
            splat(-j.mass) * (splat(i.pressure) + j.pressure) * splat(0.5) * j.inv_density * gf;
        let fv = splat(j.mass * 0.5 * (i.viscosity + j.viscosity))
            * j.inv_density
            * self.visc.laplacian_inside4(r);
        let dv = [0, 1, 2].map(|k| j.vel[k] - splat(i.vel[k]));
        let mut acc = [0, 1, 2].map(|k| (fp * d[k] + fv * dv[k]) * splat(i.inv_density));
        if self.alpha > 0.0 {
            // Monaghan's -m_j Pi_ij grad W on approach, as in wcsph.
            let vr = -(dv[0] * d[0] + dv[1] * d[1] + dv[2] * d[2]);
            let mu = splat(self.hs) * vr.fast_min(f64x4::ZERO) / (r2 + splat(self.eta2));
            let fa = splat(j.mass * self.alpha * c)
                * mu
                * splat(0.5)
                * (splat(i.inv_density) + j.inv_density)
                * gf;
            for k in 0..3 {
                acc[k] += fa * d[k];
            }
        }
        acc
    }
}

impl ThesisPairs {
    /// `alpha` is Monaghan's (0: as written), `viscous_guard` eta^2 / h_s^2
    /// (`Numerics::viscous_guard`).
    pub fn new(h: Real, alpha: Real, viscous_guard: Real) -> Self {
        let hs = 0.5 * h;
        Self {
            poly6: Poly6::new(h),
            spiky: Spiky::new(h),
            visc: ViscosityKernel::new(h),
            alpha,
            hs,
            eta2: viscous_guard * hs * hs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{
        force, neighbours, pushes_drags_and_conserves_momentum, resists_approach_only, side,
    };
    use super::*;

    #[test]
    fn pressure_repels_viscosity_drags_and_momentum_is_conserved() {
        pushes_drags_and_conserves_momentum(&ThesisPairs::new(0.05, 0.0, 0.01), 0.05);
        pushes_drags_and_conserves_momentum(&ThesisPairs::new(0.05, 0.05, 0.01), 0.05);
    }

    /// Eq. 2.13 with its sign restored and eq. 2.14 with the neighbour
    /// mass, each over rho_i: the values by hand at r = 0.6 h.
    #[test]
    fn the_terms_are_the_thesis_equations() {
        let h: Real = 0.05;
        let r = 0.6 * h;
        let terms = ThesisPairs::new(h, 0.0, 0.01);
        let (i, j) = (side(100.0, [0.0; 3]), neighbours(60.0, [0.0, 2.0, 0.0]));
        let f = force(&terms, &i, &j, r);
        let spiky_grad = -45.0 / (std::f64::consts::PI * h.powi(6)) * (h - r).powi(2);
        let visc_lap = 45.0 / (std::f64::consts::PI * h.powi(6)) * (h - r);
        let expect_x = -1e-3 * (100.0 + 60.0) / 2.0 * 1e-3 * spiky_grad * 1e-3;
        let expect_y = 1e-3 * 1e-3 * 1e-3 * visc_lap * 2.0 * 1e-3;
        assert!(
            (f[0] / expect_x - 1.0).abs() < 1e-12,
            "{} against {expect_x}",
            f[0]
        );
        assert!(
            (f[1] / expect_y - 1.0).abs() < 1e-12,
            "{} against {expect_y}",
            f[1]
        );
    }

    /// The optional artificial viscosity resists approach only.
    #[test]
    fn artificial_viscosity_resists_approach_only() {
        let h = 0.05;
        resists_approach_only(
            &ThesisPairs::new(h, 0.0, 0.01),
            &ThesisPairs::new(h, 0.5, 0.01),
            h,
        );
    }
}
