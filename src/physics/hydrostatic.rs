//! The hydrostatic part of a liquid's pressure, applied exactly instead of
//! through the SPH pressure gradient (wcsph, `simulation.hydrostatic_split`).
//!
//! The symmetric pressure gradient, sum m_j (p_i / rho_i^2 + p_j / rho_j^2)
//! grad W_ij, pushes a particle displaced among its neighbours back by its
//! own pressure times the change of sum grad W. Under a column of liquid,
//! p is about rho g (depth): thousands of pascals in a water model, a
//! hundred thousand in a steel bath, and the settled particles behave as a
//! jammed packing whose yield stress is a fraction of it. Weak flows (a
//! bubble plume's 1-10 Pa, a slow recirculation) then barely move the bath
//! (`tests/weak_flow.rs`; docs/validation.md, "Mixing time"). Splitting p =
//! b + p', with b = rho0 |g| (z_s(x, y) - z) the hydrostatic pressure under
//! the liquid's local surface height z_s, the pair terms see only p' and
//! the force -grad b / rho is applied as the formula it is: the same
//! momentum equation in the continuum (any smooth b would do), with the
//! arrangement's stiffness set by the dynamic pressure p' alone. Ocean
//! models split their pressure the same way (hydrostatic and
//! non-hydrostatic parts). The walls mirror p' without the hydrostatic
//! head, which b carries.
//!
//! z_s is read per column of cells (edge about h, the kernel support): the
//! top of the liquid's contiguous stack of occupied cells from the lowest
//! (a drop above an empty cell is not part of the bath: its b is 0), the
//! mean height of the stack's particles within a spacing of its highest
//! (the highest alone steps with the lattice under a sloping surface),
//! averaged over the 3 x 3 columns around, and
//! interpolated bilinearly between column centres, so b is continuous in
//! space. Where z_s is off (a cavity narrower than three columns, a wave),
//! p' carries the difference, as it carries every dynamic pressure.

use crate::Real;
use crate::particles::Vec3s;

/// The surface height map of one liquid phase, rebuilt each evaluation
/// (workspace, no state).
#[derive(Debug, Default, Clone)]
pub struct SurfaceMap {
    lo: [Real; 3],
    /// Columns along x and y, cells along z.
    n: [usize; 3],
    cell: [Real; 3],
    periodic: [bool; 2],
    /// Occupied cells, a bit per cell, `words` u64 per column.
    occupied: Vec<u64>,
    words: usize,
    /// Per column, the top cell of the contiguous stack (`NONE` if empty).
    top_cell: Vec<usize>,
    /// Per column, the highest particle in the stack, then the mean height
    /// of its top layer; and that height's 3 x 3 mean (NaN where the column
    /// holds no liquid).
    top: Vec<Real>,
    layer: Vec<(Real, Real)>,
    smooth: Vec<Real>,
}

const NONE: usize = usize::MAX;

impl SurfaceMap {
    /// The map of the particles `pos` of spacing `dx` in the domain
    /// `lo`..`hi` (z up), cells at least `h` across; `periodic` along x and y.
    pub fn build(
        &mut self,
        pos: &Vec3s,
        dx: Real,
        [lo, hi]: [[Real; 3]; 2],
        h: Real,
        periodic: [bool; 2],
    ) {
        let n = [0, 1, 2].map(|a| (((hi[a] - lo[a]) / h).floor() as usize).max(1));
        self.lo = lo;
        self.n = n;
        self.cell = [0, 1, 2].map(|a| (hi[a] - lo[a]) / n[a] as Real);
        self.periodic = periodic;
        let columns = n[0] * n[1];
        self.words = n[2].div_ceil(64);
        self.occupied.clear();
        self.occupied.resize(columns * self.words, 0);
        for i in 0..pos.len() {
            let (c, iz) = self.locate(pos.get(i));
            self.occupied[c * self.words + iz / 64] |= 1 << (iz % 64);
        }
        self.top_cell.clear();
        self.top_cell.resize(columns, NONE);
        for c in 0..columns {
            let bits = &self.occupied[c * self.words..(c + 1) * self.words];
            let set = |iz: usize| bits[iz / 64] >> (iz % 64) & 1 == 1;
            if let Some(first) = (0..n[2]).find(|&iz| set(iz)) {
                let mut t = first;
                while t + 1 < n[2] && set(t + 1) {
                    t += 1;
                }
                self.top_cell[c] = t;
            }
        }
        self.top.clear();
        self.top.resize(columns, Real::NAN);
        for i in 0..pos.len() {
            let (c, iz) = self.locate(pos.get(i));
            if iz <= self.top_cell[c] {
                let z = &mut self.top[c];
                if z.is_nan() || pos.z[i] > *z {
                    *z = pos.z[i];
                }
            }
        }
        self.layer.clear();
        self.layer.resize(columns, (0.0, 0.0));
        for i in 0..pos.len() {
            let (c, iz) = self.locate(pos.get(i));
            if iz <= self.top_cell[c] && pos.z[i] > self.top[c] - dx {
                self.layer[c].0 += pos.z[i];
                self.layer[c].1 += 1.0;
            }
        }
        for (t, &(sum, count)) in self.top.iter_mut().zip(&self.layer) {
            if count > 0.0 {
                *t = sum / count;
            }
        }
        self.smooth.clear();
        self.smooth.resize(columns, Real::NAN);
        for ix in 0..n[0] {
            for iy in 0..n[1] {
                if self.top[ix * n[1] + iy].is_nan() {
                    continue;
                }
                let (mut sum, mut count) = (0.0, 0.0);
                for dx in -1..=1 {
                    for dy in -1..=1 {
                        if let Some(c) = self.column(ix as i64 + dx, iy as i64 + dy)
                            && !self.top[c].is_nan()
                        {
                            sum += self.top[c];
                            count += 1.0;
                        }
                    }
                }
                self.smooth[ix * n[1] + iy] = sum / count;
            }
        }
    }

    /// The background b = `rho_g` (z_s - z) at `x` and its gradient (zero
    /// above the surface and off the bath), `rho_g` = rho0 |g|.
    pub fn background(&self, x: [Real; 3], rho_g: Real) -> (Real, [Real; 3]) {
        let (own, iz) = self.locate(x);
        if self.top_cell[own] == NONE || iz > self.top_cell[own] {
            return (0.0, [0.0; 3]);
        }
        let fx = (x[0] - self.lo[0]) / self.cell[0] - 0.5;
        let fy = (x[1] - self.lo[1]) / self.cell[1] - 0.5;
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - x0, fy - y0);
        // A corner off the domain or without liquid takes the particle's
        // own column: the map stays flat there instead of sloping to nothing.
        let at = |ix: i64, iy: i64| match self.column(ix, iy) {
            Some(c) if !self.smooth[c].is_nan() => self.smooth[c],
            _ => self.smooth[own],
        };
        let (x0, y0) = (x0 as i64, y0 as i64);
        let (z00, z10, z01, z11) = (
            at(x0, y0),
            at(x0 + 1, y0),
            at(x0, y0 + 1),
            at(x0 + 1, y0 + 1),
        );
        let zs = (1.0 - ty) * ((1.0 - tx) * z00 + tx * z10) + ty * ((1.0 - tx) * z01 + tx * z11);
        if zs <= x[2] {
            return (0.0, [0.0; 3]);
        }
        let dzs_dx = ((1.0 - ty) * (z10 - z00) + ty * (z11 - z01)) / self.cell[0];
        let dzs_dy = ((1.0 - tx) * (z01 - z00) + tx * (z11 - z10)) / self.cell[1];
        (
            rho_g * (zs - x[2]),
            [rho_g * dzs_dx, rho_g * dzs_dy, -rho_g],
        )
    }

    /// The column and the cell along z holding `x` (clamped into the domain).
    fn locate(&self, x: [Real; 3]) -> (usize, usize) {
        let cell = |a: usize| {
            let k = ((x[a] - self.lo[a]) / self.cell[a]).floor().max(0.0) as usize;
            k.min(self.n[a] - 1)
        };
        (cell(0) * self.n[1] + cell(1), cell(2))
    }

    /// The column (ix, iy), wrapped along a periodic axis; None off the domain.
    fn column(&self, ix: i64, iy: i64) -> Option<usize> {
        let wrap = |k: i64, a: usize| {
            let m = self.n[a] as i64;
            if self.periodic[a] {
                Some(k.rem_euclid(m) as usize)
            } else {
                (0..m).contains(&k).then_some(k as usize)
            }
        };
        Some(wrap(ix, 0)? * self.n[1] + wrap(iy, 1)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lattice of `dx` filling lo..[x1, y1, depth(x, y)].
    fn bath(dx: Real, x1: Real, y1: Real, depth: impl Fn(Real, Real) -> Real) -> Vec3s {
        let mut pos = Vec3s::default();
        let (nx, ny) = ((x1 / dx).round() as usize, (y1 / dx).round() as usize);
        for i in 0..nx {
            for j in 0..ny {
                let (x, y) = ((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                let mut z = 0.5 * dx;
                while z < depth(x, y) {
                    pos.push([x, y, z]);
                    z += dx;
                }
            }
        }
        pos
    }

    /// Under a flat surface b is rho g (z_top - z) and its gradient points
    /// straight down, at every point of a periodic box and of a closed one.
    #[test]
    fn a_flat_bath_has_the_hydrostatic_background() {
        let dx = 0.02;
        let pos = bath(dx, 0.16, 0.16, |_, _| 0.3);
        let top = 0.29;
        for periodic in [[true, true], [false, false]] {
            let mut map = SurfaceMap::default();
            map.build(&pos, dx, [[0.0; 3], [0.16, 0.16, 0.4]], 0.05, periodic);
            for i in 0..pos.len() {
                let x = pos.get(i);
                let (b, g) = map.background(x, 1000.0);
                assert!((b - 1000.0 * (top - x[2])).abs() < 1e-9, "{b} at {x:?}");
                if x[2] < top - 1e-12 {
                    assert!(
                        g[0].abs() < 1e-9 && g[1].abs() < 1e-9 && g[2] == -1000.0,
                        "{g:?}"
                    );
                }
            }
        }
    }

    /// A sloping surface gives a background sloping with it (on average:
    /// a lattice's surface is a staircase), within a spacing of the depth
    /// everywhere inside, and a drop above an empty cell is not part of the
    /// bath.
    #[test]
    fn the_background_follows_the_surface_and_skips_a_detached_drop() {
        let dx = 0.01;
        let slope = 0.2;
        let surface = |x: Real| 0.1 + slope * x;
        let mut pos = bath(dx, 0.4, 0.1, |x, _| surface(x));
        let drop = [0.2, 0.05, 0.35];
        pos.push(drop);
        let mut map = SurfaceMap::default();
        map.build(&pos, dx, [[0.0; 3], [0.4, 0.1, 0.5]], 0.025, [false, true]);
        assert_eq!(map.background(drop, 1.0), (0.0, [0.0; 3]));
        let xs: Vec<Real> = (0..=200).map(|k| 0.1 + 0.001 * k as Real).collect();
        let mean_slope = xs
            .iter()
            .map(|&x| map.background([x, 0.05, 0.05], 1.0).1[0])
            .sum::<Real>()
            / xs.len() as Real;
        assert!((mean_slope / slope - 1.0).abs() < 0.1, "{mean_slope}");
        for &x in &xs {
            let (b, _) = map.background([x, 0.05, 0.05], 1.0);
            assert!((b - (surface(x) - 0.05)).abs() < dx, "{b} at x = {x}");
        }
    }
}
