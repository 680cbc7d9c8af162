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
//! z_s is read per column of cells (edge about h, the kernel support) from
//! the liquid's volume in the column, not from its top particles: the
//! rest volume of each particle of the column's contiguous stack of
//! occupied cells from the lowest (a drop above an empty cell is not part
//! of the bath: its b is 0), its square footprint shared among the nearest
//! column centres by the mean of their bilinear tents over it, and z_s the
//! height below which the vessel's inside, shared alike, holds that volume. So z_s moves exactly as the
//! liquid flowing in and out of the column makes it (the kinematic
//! condition), and the horizontal part of -grad b, -rho g grad z_s, does no
//! work that the potential energy of the map's surface does not give back.
//! A map from the top layer's heights did: between side walls a sloshing
//! tank under the split gained energy (13 times its start in 4 s, stop
//! 33), all of it the work of that horizontal force in the bulk (stop 36:
//! +53 J in the bulk against +2 J next to the walls and +6 J in the
//! surface layer). Under a bubble plume the column's liquid, not its
//! swollen surface, sets b: the weight of the liquid above, which is what
//! the pressure below is. z_s is interpolated bilinearly between column
//! centres, so b is continuous in space. Where z_s is off (a cavity
//! narrower than a few columns, a wave), p' carries the difference, as it
//! carries every dynamic pressure. Particles count at their rest volume:
//! the bath's compression (rho g H / (rho c^2), 1-3 %) lowers z_s by a
//! fraction of a spacing everywhere alike.

use crate::Real;
use crate::particles::Vec3s;
use rayon::prelude::*;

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
    /// Per column, the liquid volume its stack holds (tent-weighted), and
    /// the height z_s of that volume (NaN where the column holds no liquid).
    volume: Vec<Real>,
    height: Vec<Real>,
    /// What the vessel's inside holds below each level, per column; built
    /// once for the map's grid.
    capacity: Capacity,
}

type CapacityKey = ([Real; 3], [Real; 3], [Real; 2], Real, [bool; 2]);

/// Makes the test of the vessel's inside (where liquid can be), called only
/// when the map's capacity is built.
pub type InsideTest<'a> = &'a dyn Fn() -> Box<dyn Fn([Real; 3]) -> bool + Sync + 'a>;

/// Per column, the vessel's inside below each of `levels + 1` heights
/// `z0 + k dz`, weighted by the columns' tent weights as the particles are.
#[derive(Debug, Default, Clone)]
struct Capacity {
    /// The domain, columns, spacing and periodic axes it was built for.
    key: Option<CapacityKey>,
    z0: Real,
    dz: Real,
    levels: usize,
    /// Column-major: column c's volumes at `c * (levels + 1)..`.
    below: Vec<Real>,
}

const NONE: usize = usize::MAX;

impl SurfaceMap {
    /// The map of the particles `pos` of spacing `dx` in the domain
    /// `lo`..`hi` (z up), cells at least `h` across; `periodic` along x and
    /// y; `inside` makes the test of the vessel's inside.
    pub fn build(
        &mut self,
        pos: &Vec3s,
        dx: Real,
        [lo, hi]: [[Real; 3]; 2],
        h: Real,
        periodic: [bool; 2],
        inside: InsideTest,
    ) {
        let n = [0, 1, 2].map(|a| (((hi[a] - lo[a]) / h).floor() as usize).max(1));
        self.lo = lo;
        self.n = n;
        self.cell = [0, 1, 2].map(|a| (hi[a] - lo[a]) / n[a] as Real);
        self.periodic = periodic;
        self.capacity.fit(self.grid(), [lo, hi], dx, inside);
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
        self.volume.clear();
        self.volume.resize(columns, 0.0);
        let (v, grid) = (dx * dx * dx, self.grid());
        for i in 0..pos.len() {
            let x = pos.get(i);
            let (c, iz) = self.locate(x);
            if iz <= self.top_cell[c] {
                for (cc, w) in grid.shares(x, [dx, dx]) {
                    self.volume[cc] += w * v;
                }
            }
        }
        self.height.clear();
        self.height
            .extend((0..columns).map(|c| match self.top_cell[c] {
                NONE => Real::NAN,
                _ => self.capacity.height(c, self.volume[c]),
            }));
    }

    fn grid(&self) -> Columns {
        Columns {
            lo: self.lo,
            n: [self.n[0], self.n[1]],
            cell: [self.cell[0], self.cell[1]],
            periodic: self.periodic,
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
            Some(c) if !self.height[c].is_nan() => self.height[c],
            _ => self.height[own],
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
        self.grid().column(ix, iy)
    }
}

/// The map's columns in x and y.
#[derive(Clone, Copy)]
struct Columns {
    lo: [Real; 3],
    n: [usize; 2],
    cell: [Real; 2],
    periodic: [bool; 2],
}

impl Columns {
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

    /// How the columns share a rectangle of edges `width` (a particle's
    /// footprint) centred on `x`: for each, the mean over the square of its
    /// bilinear tent (1 at its centre, 0 at its neighbours'), at most 3 x 3
    /// columns for a width under a column's. Beyond the last centre of a
    /// walled axis the weight folds back into the edge column, so the
    /// shares sum to 1, and squares that tile a region share out exactly
    /// its area, whatever the lattice's offset from the columns.
    fn shares(&self, x: [Real; 3], width: [Real; 2]) -> impl Iterator<Item = (usize, Real)> {
        let axis = |a: usize| {
            // The tent's integral from -inf to u (u in columns from a centre).
            let integral = |u: Real| match u {
                u if u <= -1.0 => 0.0,
                u if u <= 0.0 => 0.5 * (u + 1.0) * (u + 1.0),
                u if u <= 1.0 => 1.0 - 0.5 * (1.0 - u) * (1.0 - u),
                _ => 1.0,
            };
            let f = (x[a] - self.lo[a]) / self.cell[a] - 0.5;
            let half = 0.5 * width[a] / self.cell[a];
            let first = (f - half).floor() as i64;
            let mut out = [(0i64, 0.0); 3];
            for (slot, j) in out.iter_mut().zip(first..) {
                let u = f - j as Real;
                let w = (integral(u + half) - integral(u - half)) / (2.0 * half);
                let j = if self.periodic[a] {
                    j
                } else {
                    j.clamp(0, self.n[a] as i64 - 1)
                };
                *slot = (j, w);
            }
            out
        };
        let (ax, ay) = (axis(0), axis(1));
        ax.into_iter().flat_map(move |(i, wx)| {
            ay.into_iter().filter_map(move |(j, wy)| {
                let c = self
                    .column(i, j)
                    .expect("an index clamped into the domain or wrapped");
                (wx * wy > 0.0).then_some((c, wx * wy))
            })
        })
    }
}

impl Capacity {
    /// Samples per column edge, levels per particle spacing.
    const SAMPLES: usize = 8;
    const LEVELS_PER_SPACING: Real = 4.0;

    /// Builds the table for `grid` over `lo`..`hi` unless it has it already.
    fn fit(&mut self, grid: Columns, [lo, hi]: [[Real; 3]; 2], dx: Real, inside: InsideTest) {
        let key = Some((lo, hi, grid.cell, dx, grid.periodic));
        if self.key == key {
            return;
        }
        let inside = inside();
        let levels = (((hi[2] - lo[2]) / dx * Self::LEVELS_PER_SPACING).ceil() as usize).max(1);
        let dz = (hi[2] - lo[2]) / levels as Real;
        let columns = grid.n[0] * grid.n[1];
        let (sx, sy) = (grid.n[0] * Self::SAMPLES, grid.n[1] * Self::SAMPLES);
        let (ax, ay) = (
            grid.cell[0] / Self::SAMPLES as Real,
            grid.cell[1] / Self::SAMPLES as Real,
        );
        // Each level's area per column, from sample points at cell centres
        // of a finer grid, shared out as a particle there would be.
        let slabs: Vec<Vec<Real>> = (0..levels)
            .into_par_iter()
            .map(|k| {
                let z = lo[2] + (k as Real + 0.5) * dz;
                let mut area = vec![0.0; columns];
                for i in 0..sx {
                    for j in 0..sy {
                        let x = lo[0] + (i as Real + 0.5) * ax;
                        let y = lo[1] + (j as Real + 0.5) * ay;
                        if inside([x, y, z]) {
                            for (c, w) in grid.shares([x, y, z], [ax, ay]) {
                                area[c] += w * ax * ay;
                            }
                        }
                    }
                }
                area
            })
            .collect();
        self.below = vec![0.0; columns * (levels + 1)];
        for (c, column) in self.below.chunks_mut(levels + 1).enumerate() {
            for (k, slab) in slabs.iter().enumerate() {
                column[k + 1] = column[k] + slab[c] * dz;
            }
        }
        (self.key, self.z0, self.dz, self.levels) = (key, lo[2], dz, levels);
    }

    /// The height below which column `c`'s inside holds `volume`.
    fn height(&self, c: usize, volume: Real) -> Real {
        let column = &self.below[c * (self.levels + 1)..(c + 1) * (self.levels + 1)];
        // The first level holding more than the volume.
        let k = column.partition_point(|&v| v <= volume);
        if k == 0 {
            return self.z0;
        }
        if k > self.levels {
            return self.z0 + self.levels as Real * self.dz;
        }
        let (v0, v1) = (column[k - 1], column[k]);
        self.z0 + ((k - 1) as Real + (volume - v0) / (v1 - v0)) * self.dz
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

    /// Under a flat surface b is rho g (z_s - z), z_s the lattice's upper
    /// face (its top layer plus half a spacing: the volume it holds), and
    /// its gradient points straight down, at every point of a periodic box
    /// and of a closed one, though 8 particles lie across 3 columns.
    #[test]
    fn a_flat_bath_has_the_hydrostatic_background() {
        let dx = 0.02;
        let pos = bath(dx, 0.16, 0.16, |_, _| 0.3);
        let top = 0.30;
        for periodic in [[true, true], [false, false]] {
            let mut map = SurfaceMap::default();
            map.build(
                &pos,
                dx,
                [[0.0; 3], [0.16, 0.16, 0.4]],
                0.05,
                periodic,
                &|| Box::new(|_| true),
            );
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
        map.build(
            &pos,
            dx,
            [[0.0; 3], [0.4, 0.1, 0.5]],
            0.025,
            [false, true],
            &|| Box::new(|_| true),
        );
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
