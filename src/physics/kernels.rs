//! Smoothing kernels. `h` is always the support radius: every kernel is zero
//! for r >= h, as in the thesis (eqs. 2.1-2.3). All functions take r^2 where
//! they can so the hot loops avoid a square root.

use crate::Real;
use std::f64::consts::PI;
use wide::f64x4;

/// Mueller et al. (2003) poly6, used by the thesis scheme for density and by both
/// schemes for the colour field (surface tension).
#[derive(Clone, Copy, Debug)]
pub struct Poly6 {
    h2: Real,
    w_coef: Real,
    grad_coef: Real,
}

impl Poly6 {
    pub fn new(h: Real) -> Self {
        Self {
            h2: h * h,
            w_coef: 315.0 / (64.0 * PI * h.powi(9)),
            grad_coef: -945.0 / (32.0 * PI * h.powi(9)),
        }
    }
    #[inline(always)]
    pub fn w(&self, r2: Real) -> Real {
        let d = self.h2 - r2;
        if d > 0.0 {
            self.w_coef * d * d * d
        } else {
            0.0
        }
    }
    /// `grad_factor` and `laplacian` of four r^2 < h^2, without the branch
    /// (pair lanes).
    #[inline(always)]
    pub fn grad_and_laplacian_inside4(&self, r2: f64x4) -> (f64x4, f64x4) {
        let d = f64x4::splat(self.h2) - r2;
        let gd = f64x4::splat(self.grad_coef) * d;
        (
            gd * d,
            gd * (f64x4::splat(3.0 * self.h2) - f64x4::splat(7.0) * r2),
        )
    }
    /// `w` of four r^2 at once.
    #[inline(always)]
    pub fn w4(&self, r2: f64x4) -> f64x4 {
        let d = f64x4::splat(self.h2) - r2;
        let w = f64x4::splat(self.w_coef) * d * d * d;
        w & d.simd_gt(f64x4::ZERO)
    }
    /// grad W = factor * r_vec.
    #[inline(always)]
    pub fn grad_factor(&self, r2: Real) -> Real {
        let d = self.h2 - r2;
        if d > 0.0 { self.grad_coef * d * d } else { 0.0 }
    }
    #[inline(always)]
    pub fn laplacian(&self, r2: Real) -> Real {
        let d = self.h2 - r2;
        if d > 0.0 {
            self.grad_coef * d * (3.0 * self.h2 - 7.0 * r2)
        } else {
            0.0
        }
    }
}

/// Mueller's spiky kernel (thesis eq. 2.2); only its gradient is used, for pressure.
#[derive(Clone, Copy, Debug)]
pub struct Spiky {
    h: Real,
    w_coef: Real,
    grad_coef: Real,
}

impl Spiky {
    pub fn new(h: Real) -> Self {
        Self {
            h,
            w_coef: 15.0 / (PI * h.powi(6)),
            grad_coef: -45.0 / (PI * h.powi(6)),
        }
    }
    pub fn w(&self, r: Real) -> Real {
        if r < self.h {
            self.w_coef * (self.h - r).powi(3)
        } else {
            0.0
        }
    }
    /// grad W = factor * r_vec (the 1/r of r_hat folded in; zero at r = 0).
    #[inline(always)]
    pub fn grad_factor(&self, r: Real) -> Real {
        if r < self.h && r > 0.0 {
            let d = self.h - r;
            self.grad_coef * d * d / r
        } else {
            0.0
        }
    }
    /// `grad_factor` of four 0 < r <= h, without the branch (pair lanes).
    #[inline(always)]
    pub fn grad_factor_inside4(&self, r: f64x4) -> f64x4 {
        let d = f64x4::splat(self.h) - r;
        f64x4::splat(self.grad_coef) * d * d / r
    }
}

/// Mueller's viscosity kernel (thesis eq. 2.3), used through its Laplacian.
#[derive(Clone, Copy, Debug)]
pub struct ViscosityKernel {
    h: Real,
    w_coef: Real,
    lap_coef: Real,
}

impl ViscosityKernel {
    pub fn new(h: Real) -> Self {
        Self {
            h,
            w_coef: 15.0 / (2.0 * PI * h.powi(3)),
            lap_coef: 45.0 / (PI * h.powi(6)),
        }
    }
    pub fn w(&self, r: Real) -> Real {
        if r < self.h && r > 0.0 {
            let h = self.h;
            self.w_coef * (-r.powi(3) / (2.0 * h.powi(3)) + r * r / (h * h) + h / (2.0 * r) - 1.0)
        } else {
            0.0
        }
    }
    #[inline(always)]
    pub fn laplacian(&self, r: Real) -> Real {
        if r < self.h {
            self.lap_coef * (self.h - r)
        } else {
            0.0
        }
    }
    /// `laplacian` of four r <= h, without the branch (pair lanes).
    #[inline(always)]
    pub fn laplacian_inside4(&self, r: f64x4) -> f64x4 {
        f64x4::splat(self.lap_coef) * (f64x4::splat(self.h) - r)
    }
}

/// Wendland C2 in 3D with support radius h: W = 21/(2 pi h^3) (1-q)^4 (1+4q), q = r/h.
/// Smooth, positive Fourier transform (no pairing instability): the wcsph kernel.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC2 {
    inv_h: Real,
    w_coef: Real,
    grad_coef: Real,
}

impl WendlandC2 {
    pub fn new(h: Real) -> Self {
        Self {
            inv_h: 1.0 / h,
            w_coef: 21.0 / (2.0 * PI * h.powi(3)),
            grad_coef: -210.0 / (PI * h.powi(5)),
        }
    }
    #[inline(always)]
    pub fn w_r(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q < 1.0 {
            let t = 1.0 - q;
            let t2 = t * t;
            self.w_coef * t2 * t2 * (1.0 + 4.0 * q)
        } else {
            0.0
        }
    }
    /// `w_r` of four r at once.
    #[inline(always)]
    pub fn w_r4(&self, r: f64x4) -> f64x4 {
        let q = r * f64x4::splat(self.inv_h);
        let t = f64x4::ONE - q;
        let t2 = t * t;
        let w = f64x4::splat(self.w_coef) * t2 * t2 * (f64x4::ONE + f64x4::splat(4.0) * q);
        w & q.simd_lt(f64x4::ONE)
    }
    /// grad W = factor * r_vec.
    #[inline(always)]
    pub fn grad_factor_r(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q < 1.0 {
            let t = 1.0 - q;
            self.grad_coef * t * t * t
        } else {
            0.0
        }
    }
    /// `grad_factor_r` of four r <= h, without the branch (pair lanes).
    #[inline(always)]
    pub fn grad_factor_inside4(&self, r: f64x4) -> f64x4 {
        let t = f64x4::ONE - r * f64x4::splat(self.inv_h);
        f64x4::splat(self.grad_coef) * t * t * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 4 pi \int_0^h f(r) r^2 dr by composite Simpson.
    fn radial_integral(h: Real, f: impl Fn(Real) -> Real) -> Real {
        let n = 20_000;
        let dr = h / n as Real;
        let mut s = 0.0;
        for k in 0..=n {
            let r = k as Real * dr;
            let wgt = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += wgt * f(r) * r * r;
        }
        4.0 * PI * s * dr / 3.0
    }

    #[test]
    fn kernels_are_normalised() {
        for h in [0.02, 0.05, 1.0] {
            let p = Poly6::new(h);
            let s = Spiky::new(h);
            let v = ViscosityKernel::new(h);
            let wc = WendlandC2::new(h);
            assert!((radial_integral(h, |r| p.w(r * r)) - 1.0).abs() < 1e-6);
            assert!((radial_integral(h, |r| s.w(r)) - 1.0).abs() < 1e-6);
            assert!((radial_integral(h, |r| wc.w_r(r)) - 1.0).abs() < 1e-6);
            // The viscosity kernel is singular at r = 0 but integrable.
            assert!((radial_integral(h, |r| v.w(r)) - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let h = 0.05;
        let p = Poly6::new(h);
        let s = Spiky::new(h);
        let wc = WendlandC2::new(h);
        let eps = 1e-7;
        for k in 1..20 {
            let r = h * k as Real / 20.0;
            let fd = |f: &dyn Fn(Real) -> Real| (f(r + eps) - f(r - eps)) / (2.0 * eps);
            let rel = |a: Real, b: Real| (a - b).abs() / b.abs().max(1e-30);
            // grad W . r_hat = factor * r = dW/dr.
            assert!(
                rel(p.grad_factor(r * r) * r, fd(&|x| p.w(x * x))) < 1e-5,
                "poly6 r={r}"
            );
            assert!(
                rel(s.grad_factor(r) * r, fd(&|x| s.w(x))) < 1e-5,
                "spiky r={r}"
            );
            assert!(
                rel(wc.grad_factor_r(r) * r, fd(&|x| wc.w_r(x))) < 1e-5,
                "wendland r={r}"
            );
            // Laplacian in 3D: W'' + 2 W'/r.
            let lap = |f: &dyn Fn(Real) -> Real| {
                let e = 1e-5;
                (f(r + e) - 2.0 * f(r) + f(r - e)) / (e * e) + (f(r + e) - f(r - e)) / (e * r)
            };
            assert!(
                rel(p.laplacian(r * r), lap(&|x| p.w(x * x))) < 1e-3,
                "poly6 lap r={r}"
            );
            let v = ViscosityKernel::new(h);
            assert!(
                rel(v.laplacian(r), lap(&|x| v.w(x))) < 1e-3,
                "visc lap r={r}"
            );
        }
    }

    #[test]
    fn kernels_have_compact_support() {
        let h = 0.05;
        for r in [h, 1.0001 * h, 2.0 * h] {
            assert_eq!(Poly6::new(h).w(r * r), 0.0);
            assert_eq!(Poly6::new(h).grad_factor(r * r), 0.0);
            assert_eq!(Spiky::new(h).grad_factor(r), 0.0);
            assert_eq!(ViscosityKernel::new(h).laplacian(r), 0.0);
            assert_eq!(WendlandC2::new(h).w_r(r), 0.0);
            assert_eq!(WendlandC2::new(h).grad_factor_r(r), 0.0);
        }
        // Positive inside the support.
        assert!(WendlandC2::new(h).w_r(0.999 * h) > 0.0);
        assert!(Poly6::new(h).w((0.999 * h) * (0.999 * h)) > 0.0);
    }
}
