//! Buoyancy of a gas particle among liquid (thesis 5.2.5), bounded by the
//! liquid it displaces.
//!
//! The liquid's pressure gradient G at the particle is fitted by weighted
//! least squares, p_j ~ p0 + G . (x_j - x_i) with weights V_j W_ij, to its
//! liquid neighbours: exact for a linear pressure field however one-sided
//! the neighbourhood, and no liquid density or mass ever enters a gas sum.
//!
//! Only the part f of the particle's own cell that lies under the liquid
//! surface displaces liquid ([`Immersion`]): it feels -f V_i G, and it
//! drags the added mass of that liquid, C_a f rho_l V_i (Lamb 1932: half
//! the displaced liquid for a sphere), so that a bubble released from
//! rest rises at (rho_l - rho_g) g / (rho_g + C_a rho_l), about 2 g,
//! however light the gas. The added mass is the particle's inertia for
//! every force on it (`world::divide_by_inertia`, the DEM contact).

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

    /// The fitted pressure gradient G; None when the fit is singular
    /// (neighbours on a plane or a line).
    #[inline(always)]
    pub fn gradient(&self) -> Option<[Real; 3]> {
        let x = solve4(self.m, self.rhs)?;
        Some([x[1], x[2], x[3]])
    }
}

/// How far a gas particle lies under the liquid surface, from the liquid's
/// kernel coverage S: a flat liquid surface a height z below the particle
/// covers its kernel by S(z) = int_z^h W1(u) du, W1 the kernel's marginal
/// across the surface (W1(u) = 2 pi int_u^h W(r) r dr), so S falls from 1
/// (z = -h, deep inside) through 1/2 (on the surface) to 0 (z = h).
pub struct Immersion {
    h: Real,
    /// S at z_k = -h + 2 h k / (len - 1), falling.
    table: Vec<Real>,
}

impl Immersion {
    const POINTS: usize = 201;

    /// The table for the kernel `w` of r^2 with support `h`, normalised so
    /// that a full neighbourhood covers 1.
    pub fn new(h: Real, w: impl Fn(Real) -> Real) -> Self {
        let n = Self::POINTS;
        let du = 2.0 * h / (n - 1) as Real;
        let z = |k: usize| -h + du * k as Real;
        // W1 at each |z|, by the midpoint rule over r in [|z|, h].
        let marginal = |u: Real| {
            let steps = 200;
            let dr = (h - u) / steps as Real;
            (0..steps)
                .map(|k| {
                    let r = u + (k as Real + 0.5) * dr;
                    w(r * r) * r * dr
                })
                .sum::<Real>()
                * std::f64::consts::TAU
        };
        let w1: Vec<Real> = (0..n).map(|k| marginal(z(k).abs())).collect();
        // S(z_k) = int_{z_k}^{h} W1 by the trapezoid rule, from the top.
        let mut table = vec![0.0; n];
        for k in (0..n - 1).rev() {
            table[k] = table[k + 1] + 0.5 * du * (w1[k] + w1[k + 1]);
        }
        let total = table[0];
        for s in &mut table {
            *s /= total;
        }
        Self { h, table }
    }

    /// The liquid surface's height below the particle (negative: the
    /// particle lies under it) for a coverage S, by the table's inverse.
    pub fn depth_below(&self, coverage: Real) -> Real {
        let n = self.table.len();
        let du = 2.0 * self.h / (n - 1) as Real;
        if coverage >= self.table[0] {
            return -self.h;
        }
        if coverage <= 0.0 {
            return self.h;
        }
        // The first k with S(z_k) <= coverage: S falls with k.
        let k = self.table.partition_point(|&s| s > coverage).max(1);
        let (s0, s1) = (self.table[k - 1], self.table[k]);
        let t = if s0 > s1 {
            (s0 - coverage) / (s0 - s1)
        } else {
            0.0
        };
        -self.h + du * ((k - 1) as Real + t)
    }

    /// The part of the particle's own cell, `spacing` tall and centred on
    /// it, that lies under the liquid surface.
    pub fn fraction(&self, coverage: Real, spacing: Real) -> Real {
        (0.5 - self.depth_below(coverage) / spacing).clamp(0.0, 1.0)
    }
}

/// A gas particle's velocity after its added mass went from `before` to
/// `now` (each with its other inertia, in own masses), and the momentum
/// per unit own mass it leaves with the liquid: the gas with the liquid it
/// drags keeps its momentum m (inertia + added) v, so a rising added mass
/// slows it (the liquid it starts to drag was at rest, as in von Karman's
/// water entry) and a falling one leaves the momentum of the liquid it no
/// longer drags in that liquid, the gas keeping its speed.
pub fn hand_over(before: Real, now: Real, v: [Real; 3]) -> ([Real; 3], [Real; 3]) {
    if now > before {
        (v.map(|c| c * before / now), [0.0; 3])
    } else {
        (v, v.map(|c| (before - now) * c))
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
    /// neighbourhood): the fit recovers grad p = -rho g exactly.
    #[test]
    fn a_one_sided_hydrostatic_fit_recovers_the_gradient() {
        let (rho_l, g) = (1000.0, 9.81);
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
        let grad = fit.gradient().unwrap();
        assert!(grad[0].abs() < 1e-9 && grad[1].abs() < 1e-9);
        assert!((grad[2] / (-rho_l * g) - 1.0).abs() < 1e-9, "{grad:?}");
    }

    /// The momentum m (inertia + added) v of the gas with its liquid, plus
    /// what it leaves in the liquid, is what it had.
    #[test]
    fn the_hand_over_keeps_the_momentum() {
        let v = [1.0, -2.0, 0.5];
        for (before, now) in [(1.0, 26.0), (26.0, 3.0), (4.0, 4.0)] {
            let (w, left) = hand_over(before, now, v);
            for c in 0..3 {
                let kept = now * w[c] + left[c];
                assert!((kept - before * v[c]).abs() < 1e-12, "{before} -> {now}");
            }
        }
        assert_eq!(hand_over(1.0, 26.0, v).0, v.map(|c| c / 26.0));
        assert_eq!(hand_over(26.0, 3.0, v).0, v, "the gas keeps its speed");
    }

    /// The immersion of a particle over a lattice of liquid: the coverage
    /// of a half-space lattice read back as the surface's height, within a
    /// tenth of a spacing wherever the fraction depends on it (within half
    /// a spacing of the surface; 1.2 spacings up the lattice's tail reads
    /// 1.3, where the fraction is 0 either way), and the cell fraction 0
    /// above, 1/2 at and 1 under the surface.
    #[test]
    fn the_immersion_reads_the_surface_height_from_the_coverage() {
        let (dx, h) = (0.01, 0.025);
        let kernel = crate::physics::kernels::Poly6::new(h);
        let imm = Immersion::new(h, |r2| kernel.w(r2));
        assert!((imm.depth_below(0.5)).abs() < 1e-9);
        assert_eq!(imm.depth_below(1.2), -h);
        assert_eq!(imm.depth_below(0.0), h);
        // A lattice below z = 0 (its top layer at -dx/2): the surface sits
        // at 0, the particle at height z0 above it.
        for z0 in [0.005, 0.002, 0.0, -0.003, -0.006] {
            let mut coverage = 0.0;
            for i in -4..=4 {
                for j in -4..=4 {
                    for k in 0..6 {
                        let p = [i as Real * dx, j as Real * dx, -(k as Real + 0.5) * dx];
                        let r2 = p[0] * p[0] + p[1] * p[1] + (z0 - p[2]).powi(2);
                        coverage += dx * dx * dx * kernel.w(r2);
                    }
                }
            }
            let z = imm.depth_below(coverage);
            assert!(
                (z - z0).abs() < 0.1 * dx,
                "{z0}: read {z}, coverage {coverage}"
            );
        }
        assert_eq!(imm.fraction(0.0, dx), 0.0);
        assert!((imm.fraction(0.5, dx) - 0.5).abs() < 1e-9);
        assert_eq!(imm.fraction(1.0, dx), 1.0);
    }
}
