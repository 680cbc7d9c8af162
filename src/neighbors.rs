//! Uniform cell list: cell edge >= h, particles of each set sorted by cell
//! index (x fastest) so the three x-adjacent cells of a row are one contiguous
//! range. A query visits 9 rows (27 cells) and never allocates.

use crate::Real;
use crate::particles::Vec3s;

#[derive(Debug, Clone)]
pub struct Grid {
    origin: [Real; 3],
    inv_cell: [Real; 3],
    dims: [usize; 3],
    periodic: [bool; 3],
    period: [Real; 3],
}

impl Grid {
    /// Non-periodic axes get one spare cell on each side for wall particles;
    /// periodic axes are split into whole cells of at least `h`.
    pub fn new(min: [Real; 3], max: [Real; 3], h: Real, periodic: [bool; 3]) -> Self {
        let mut origin = [0.0; 3];
        let mut inv_cell = [0.0; 3];
        let mut dims = [0; 3];
        let mut period = [0.0; 3];
        for a in 0..3 {
            let len = max[a] - min[a];
            if periodic[a] {
                let n = ((len / h).floor() as usize).max(1);
                origin[a] = min[a];
                inv_cell[a] = n as Real / len;
                dims[a] = n;
                period[a] = len;
            } else {
                origin[a] = min[a] - h;
                inv_cell[a] = 1.0 / h;
                dims[a] = ((len / h).ceil() as usize).max(1) + 2;
            }
        }
        Self {
            origin,
            inv_cell,
            dims,
            periodic,
            period,
        }
    }

    pub fn n_cells(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Cell coordinates of a point, clamped into the grid (wall particles
    /// beyond the spare layer are too far from any fluid to matter).
    #[inline]
    pub fn coords(&self, p: [Real; 3]) -> [usize; 3] {
        let mut c = [0usize; 3];
        for a in 0..3 {
            let f = ((p[a] - self.origin[a]) * self.inv_cell[a]).floor();
            c[a] = if f <= 0.0 {
                0
            } else {
                (f as usize).min(self.dims[a] - 1)
            };
        }
        c
    }

    #[inline]
    pub fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    #[inline]
    pub fn unindex(&self, i: usize) -> [usize; 3] {
        let nx = self.dims[0];
        let ny = self.dims[1];
        [i % nx, (i / nx) % ny, i / (nx * ny)]
    }

    /// Calls `f(start, end, shift)` for each contiguous run of particles in the
    /// 27 cells around `c`; `shift` is the periodic image offset to subtract
    /// from the query point.
    #[inline(always)]
    pub fn for_each_range(
        &self,
        c: [usize; 3],
        cell_start: &[u32],
        mut f: impl FnMut(usize, usize, [Real; 3]),
    ) {
        let [nx, ny, nz] = self.dims;
        for dz in -1i64..=1 {
            let Some((cz, sz)) = self.wrap(2, c[2] as i64 + dz, nz) else {
                continue;
            };
            for dy in -1i64..=1 {
                let Some((cy, sy)) = self.wrap(1, c[1] as i64 + dy, ny) else {
                    continue;
                };
                let row = nx * (cy + ny * cz);
                let x = c[0] as i64;
                if self.periodic[0] {
                    for dx in -1i64..=1 {
                        let (cx, sx) = self.wrap(0, x + dx, nx).expect("periodic axes always wrap");
                        let s = cell_start[row + cx] as usize;
                        let e = cell_start[row + cx + 1] as usize;
                        if e > s {
                            f(s, e, [sx, sy, sz]);
                        }
                    }
                } else {
                    let lo = (x - 1).max(0) as usize;
                    let hi = ((x + 1) as usize).min(nx - 1);
                    let s = cell_start[row + lo] as usize;
                    let e = cell_start[row + hi + 1] as usize;
                    if e > s {
                        f(s, e, [0.0, sy, sz]);
                    }
                }
            }
        }
    }

    #[inline(always)]
    fn wrap(&self, axis: usize, c: i64, n: usize) -> Option<(usize, Real)> {
        if c >= 0 && (c as usize) < n {
            Some((c as usize, 0.0))
        } else if self.periodic[axis] {
            // A cell wrapped from below holds images one period down, so the
            // query is moved up by a period (the shift is subtracted).
            if c < 0 {
                Some(((c + n as i64) as usize, -self.period[axis]))
            } else {
                Some(((c - n as i64) as usize, self.period[axis]))
            }
        } else {
            None
        }
    }
}

/// The cell structure of one particle set, after sorting.
#[derive(Debug, Clone, Default)]
pub struct CellList {
    /// Particles of cell k are `cell_start[k]..cell_start[k+1]`.
    pub cell_start: Vec<u32>,
    /// Cell index of each (sorted) particle.
    pub cell_of: Vec<u32>,
    unsorted: Vec<u32>,
    cursor: Vec<u32>,
}

impl CellList {
    /// Counting sort by cell index, stable in the previous order (so the result
    /// is deterministic). Fills `order`: new slot k holds old particle order[k].
    pub fn build(&mut self, grid: &Grid, pos: &Vec3s, order: &mut Vec<u32>) {
        let n = pos.len();
        let nc = grid.n_cells();
        self.unsorted.clear();
        self.unsorted
            .extend((0..n).map(|i| grid.index(grid.coords(pos.get(i))) as u32));
        self.cell_start.clear();
        self.cell_start.resize(nc + 1, 0);
        for &c in &self.unsorted {
            self.cell_start[c as usize + 1] += 1;
        }
        for k in 0..nc {
            self.cell_start[k + 1] += self.cell_start[k];
        }
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.cell_start[..nc]);
        order.clear();
        order.resize(n, 0);
        for (i, &c) in self.unsorted.iter().enumerate() {
            let slot = &mut self.cursor[c as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        self.cell_of.clear();
        self.cell_of
            .extend(order.iter().map(|&o| self.unsorted[o as usize]));
    }

    pub fn coords(&self, grid: &Grid, i: usize) -> [usize; 3] {
        grid.unindex(self.cell_of[i] as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(pos: &Vec3s, q: [Real; 3], h: Real, period: [Option<Real>; 3]) -> Vec<usize> {
        let mut out = Vec::new();
        for j in 0..pos.len() {
            let p = pos.get(j);
            let mut r2 = 0.0;
            for a in 0..3 {
                let mut d = q[a] - p[a];
                if let Some(l) = period[a] {
                    d -= l * (d / l).round();
                }
                r2 += d * d;
            }
            if r2 < h * h {
                out.push(j);
            }
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn cell_list_matches_brute_force(
            pts in prop::collection::vec((0.0..1.0f64, 0.0..0.5f64, 0.0..0.7f64), 1..400),
            h in 0.08..0.2f64,
            px in any::<bool>(), py in any::<bool>(), pz in any::<bool>(),
        ) {
            let min = [0.0, 0.0, 0.0];
            let max = [1.0, 0.5, 0.7];
            let periodic = [px, py && 0.5 >= 3.0 * h, pz && 0.7 >= 3.0 * h];
            let grid = Grid::new(min, max, h, periodic);
            let mut pos = Vec3s::default();
            for &(x, y, z) in &pts { pos.push([x, y, z]); }
            let mut cells = CellList::default();
            let mut order = Vec::new();
            cells.build(&grid, &pos, &mut order);
            let mut sorted = pos.clone();
            sorted.permute(&order, &mut Vec::new());
            let period = [0, 1, 2].map(|a| periodic[a].then(|| max[a] - min[a]));
            for i in 0..sorted.len() {
                let q = sorted.get(i);
                let mut found = Vec::new();
                grid.for_each_range(cells.coords(&grid, i), &cells.cell_start, |s, e, shift| {
                    for j in s..e {
                        let p = sorted.get(j);
                        let d = [q[0] - shift[0] - p[0], q[1] - shift[1] - p[1], q[2] - shift[2] - p[2]];
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < h * h { found.push(j); }
                    }
                });
                found.sort();
                let expect = brute(&sorted, q, h, period);
                prop_assert_eq!(found, expect);
            }
        }
    }
}
