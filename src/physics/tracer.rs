//! The tracer's mixing below the particle scale. A particle carries one
//! value, so a tracer that only rides with its particles never mixes
//! finer than they are: a bath that is mixed at every resolved scale
//! still holds particles at the pulse's value beside particles at none,
//! and a probe's kernel average of some 30 of them scatters by tens of
//! per cent, far beyond the +-5 % band of a mixing time. The eddies too
//! small for the particles to resolve do that last mixing in a real bath;
//! sphdem takes them as an eddy diffusivity, Smagorinsky's viscosity over
//! a turbulent Schmidt number (the constants in `physics::numerics`):
//!
//!   D_t = (C_s dx)^2 |S| / Sc_t,   |S| = sqrt(2 S:S),
//!
//! S the strain rate of the SPH velocity gradient, dx the phase's spacing.
//! It vanishes in a liquid at rest or moving as a whole (or turning as a
//! solid body), so only a flow mixes the tracer, and it falls with the
//! spacing as the particles resolve more of the eddies.

use crate::Real;
use crate::math::inverse3;

/// One phase's eddy diffusivity law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EddyDiffusion {
    /// (C_s dx)^2 / Sc_t.
    scale: Real,
}

impl EddyDiffusion {
    pub fn new(smagorinsky: Real, spacing: Real, schmidt: Real) -> Self {
        Self {
            scale: (smagorinsky * spacing).powi(2) / schmidt,
        }
    }

    /// The eddy diffusivity D_t (m^2/s) where the velocity gradient is `g`
    /// (g[a][b] = d v_a / d x_b).
    pub fn diffusivity(&self, g: &[[Real; 3]; 3]) -> Real {
        self.scale * strain_rate(g)
    }
}

/// |S| = sqrt(2 S:S), S = (g + g^T) / 2: the shear rate of a simple shear.
pub fn strain_rate(g: &[[Real; 3]; 3]) -> Real {
    let mut ss = 0.0;
    for (a, row) in g.iter().enumerate() {
        for (b, &gab) in row.iter().enumerate() {
            ss += (0.5 * (gab + g[b][a])).powi(2);
        }
    }
    (2.0 * ss).sqrt()
}

/// The velocity gradient corrected to first order (Bonet & Lok 1999,
/// Comput. Methods Appl. Mech. Engrg. 180: 97): `raw` = sum_j V_j
/// (v_j - v_i) (x) grad_i W_ij and `moment` = sum_j V_j (x_j - x_i) (x)
/// grad_i W_ij, so that raw moment^-1 is exact for any linear velocity
/// field, at a free surface too (where the raw sum sees half the kernel)
/// and on a lattice (whose moment is 0.98 of the identity at h = 2.5 dx,
/// Wendland). A particle whose neighbours do not span the three axes
/// (det moment below 0.1) keeps the raw sum.
pub fn corrected_gradient(raw: &[[Real; 3]; 3], moment: &[[Real; 3]; 3]) -> [[Real; 3]; 3] {
    match inverse3(moment, 0.1) {
        Some(inv) => {
            [0, 1, 2].map(|a| [0, 1, 2].map(|b| (0..3).map(|c| raw[a][c] * inv[c][b]).sum()))
        }
        None => *raw,
    }
}

/// d c_i / dt from neighbour j of the same phase (Cleary & Monaghan 1999,
/// J. Comput. Phys. 148: 227, the heat conduction form):
///
///   m_j / (rho_i rho_j) (rho_i D_i + rho_j D_j) (c_i - c_j) F_ij,
///   F_ij = (x_ij . grad_i W_ij) / r^2,
///
/// F_ij the kernel's gradient factor (finite at r = 0 for the density
/// kernels, so it needs no guard). Pairwise antisymmetric once times m_i,
/// so the phase's sum of m c is kept exactly. `i` and `j` are each
/// particle's (rho, D, c).
pub fn exchange(
    mass_j: Real,
    i: (Real, Real, Real),
    j: (Real, Real, Real),
    grad_factor: Real,
) -> Real {
    let (rho_i, d_i, c_i) = i;
    let (rho_j, d_j, c_j) = j;
    mass_j / (rho_i * rho_j) * (rho_i * d_i + rho_j * d_j) * (c_i - c_j) * grad_factor
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_strain_rate_of_a_shear_is_its_shear_rate_and_a_rotation_has_none() {
        let shear = [[0.0, 0.0, 3.0], [0.0; 3], [0.0; 3]];
        assert!((strain_rate(&shear) - 3.0).abs() < 1e-12);
        let rotation = [[0.0, -2.0, 0.0], [2.0, 0.0, 0.0], [0.0; 3]];
        assert_eq!(strain_rate(&rotation), 0.0);
        let law = EddyDiffusion::new(0.12, 0.01, 0.7);
        let d = law.diffusivity(&shear);
        assert!((d - (0.0012f64).powi(2) * 3.0 / 0.7).abs() < 1e-18, "{d}");
    }

    /// A linear field's gradient comes back exact from a moment that is
    /// not the identity.
    #[test]
    fn the_corrected_gradient_undoes_the_moment() {
        let a = [[0.0, 0.0, 3.0], [1.0, 0.0, 0.0], [0.0, -2.0, 0.5]];
        let moment = [[0.98, 0.0, 0.01], [0.0, 0.97, 0.0], [0.02, 0.0, 0.5]];
        let raw =
            [0, 1, 2].map(|r| [0, 1, 2].map(|k| (0..3).map(|c| a[r][c] * moment[c][k]).sum()));
        let g = corrected_gradient(&raw, &moment);
        for r in 0..3 {
            for k in 0..3 {
                assert!((g[r][k] - a[r][k]).abs() < 1e-12);
            }
        }
        let flat = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0; 3]];
        assert_eq!(corrected_gradient(&raw, &flat), raw);
    }

    /// What i gains j loses, per unit mass times mass.
    #[test]
    fn the_exchange_keeps_the_tracer() {
        let (mi, mj) = (2.0e-3, 3.0e-3);
        let i = (1001.0, 2.0e-5, 0.8);
        let j = (998.0, 5.0e-5, 0.1);
        let g = -4.0e5;
        let gain_i = mi * exchange(mj, i, j, g);
        let gain_j = mj * exchange(mi, j, i, g);
        assert!(gain_i < 0.0, "the higher value loses: {gain_i}");
        assert!((gain_i + gain_j).abs() < 1e-15 * gain_i.abs());
    }
}
