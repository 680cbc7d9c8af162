//! Buoyancy of a gas particle among liquid (thesis 5.2.5): it feels
//! -V_i grad p of the liquid at its position. The gradient G is fitted by
//! weighted least squares, p_j ~ p0 + G . (x_j - x_i) with weights V_j W_ij,
//! to its liquid neighbours: exact for a linear pressure field however
//! one-sided the neighbourhood, and no liquid density or mass ever enters a
//! gas sum. The force is faded in with the liquid's kernel coverage
//! S_i = sum V_j W_ij, so a gas particle merely touching the bath is not
//! lifted, and capped (`Numerics::buoyancy_*`).

use crate::Real;

/// The normal equations of the fit, unknowns (p0, Gx, Gy, Gz).
#[derive(Clone, Copy, Default)]
pub struct PressureFit {
    m: [[Real; 4]; 4],
    rhs: [Real; 4],
}

impl PressureFit {
    /// Adds a liquid neighbour of weight `w` = V_j W_ij, pressure `p`, at
    /// offset `d` = x_i - x_j.
    #[inline(always)]
    pub fn add(&mut self, w: Real, d: [Real; 3], p: Real) {
        // Offsets from the particle to its neighbour: x_j - x_i = -d.
        let basis = [1.0, -d[0], -d[1], -d[2]];
        for (row, bi) in self.m.iter_mut().zip(basis) {
            for (c, bj) in row.iter_mut().zip(basis) {
                *c += w * bi * bj;
            }
        }
        for (c, bi) in self.rhs.iter_mut().zip(basis) {
            *c += w * p * bi;
        }
    }

    /// The acceleration -fade cap G / rho_i of a gas particle of inverse
    /// density `inv_density`: fade rises from 0 at the coverage
    /// `fade_start` to 1 at `fade_start + fade_width`; cap scales |G|
    /// down to `max_gradient`. None when the fade is zero or the fit is
    /// singular (neighbours on a plane or a line).
    #[inline(always)]
    pub fn acceleration(
        &self,
        inv_density: Real,
        (fade_start, fade_width): (Real, Real),
        max_gradient: Real,
    ) -> Option<[Real; 3]> {
        let coverage = self.m[0][0];
        let fade = ((coverage - fade_start) / fade_width).clamp(0.0, 1.0);
        if fade == 0.0 {
            return None;
        }
        let x = solve4(self.m, self.rhs)?;
        let g = (x[1] * x[1] + x[2] * x[2] + x[3] * x[3]).sqrt();
        let cap = if g > max_gradient {
            max_gradient / g
        } else {
            1.0
        };
        let k = -fade * cap * inv_density;
        Some([k * x[1], k * x[2], k * x[3]])
    }
}

/// Gaussian elimination with partial pivoting; None when the system is
/// singular relative to its scale.
fn solve4(mut m: [[Real; 4]; 4], mut b: [Real; 4]) -> Option<[Real; 4]> {
    let scale = (0..4).map(|i| m[i][i].abs()).fold(0.0, Real::max);
    if scale == 0.0 {
        return None;
    }
    for col in 0..4 {
        let piv = (col..4).max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))?;
        if m[piv][col].abs() < 1e-10 * scale {
            return None;
        }
        m.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..4 {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (x, p) in m[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let mut s = b[row];
        for k in row + 1..4 {
            s -= m[row][k] * x[k];
        }
        x[row] = s / m[row][row];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_solve_recovers_a_linear_system() {
        let m = [
            [4.0, 1.0, 0.0, 0.5],
            [1.0, 3.0, 0.2, 0.0],
            [0.0, 0.2, 2.0, 0.1],
            [0.5, 0.0, 0.1, 1.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b = [0, 1, 2, 3].map(|r| (0..4).map(|c| m[r][c] * x[c]).sum::<Real>());
        let got = solve4(m, b).unwrap();
        for k in 0..4 {
            assert!((got[k] - x[k]).abs() < 1e-12);
        }
        assert!(solve4([[0.0; 4]; 4], [1.0; 4]).is_none());
    }

    /// A hydrostatic liquid below a gas particle (a one-sided
    /// neighbourhood): the fit recovers grad p = -rho g exactly, and the
    /// gas is lifted by rho_l g / rho_g, unless capped or barely covered.
    #[test]
    fn a_one_sided_hydrostatic_fit_lifts_the_gas_by_the_displaced_liquid() {
        let (rho_l, g, rho_g) = (1000.0, 9.81, 1.0);
        let mut fit = PressureFit::default();
        for i in -2..=2 {
            for j in -2..=2 {
                for k in 1..=3 {
                    let d = [0.01 * i as Real, 0.01 * j as Real, 0.01 * k as Real];
                    // The neighbour lies d below: its pressure is higher.
                    let p = 5000.0 + rho_l * g * d[2];
                    fit.add(0.02, d, p);
                }
            }
        }
        let full = fit.acceleration(1.0 / rho_g, (0.3, 0.2), 1e9).unwrap();
        assert!(full[0].abs() < 1e-9 && full[1].abs() < 1e-9);
        assert!(
            (full[2] / (rho_l * g / rho_g) - 1.0).abs() < 1e-9,
            "{full:?}"
        );
        let capped = fit
            .acceleration(1.0 / rho_g, (0.3, 0.2), 2.0 * 1000.0)
            .unwrap();
        assert!((capped[2] - 2000.0).abs() < 1e-9);
        // Coverage 75 x 0.02 = 1.5: a fade starting above it lifts nothing.
        assert_eq!(fit.acceleration(1.0 / rho_g, (2.0, 0.2), 1e9), None);
    }
}
