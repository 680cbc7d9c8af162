//! The grid of cells and its queries: the rows a support sphere reaches,
//! the particle runs in them, and the scans over those runs.

use super::lanes::{BLOCK, HIT_LANES, PAST_END, block_hits, chunk_distances};
use crate::Real;
use crate::particles::Vec3s;
use wide::f64x4;

/// Cells per h along x.
const X_SPLIT: usize = 4;

#[derive(Debug, Clone)]
pub struct Grid {
    origin: [Real; 3],
    inv_cell: [Real; 3],
    cell_size: [Real; 3],
    dims: [usize; 3],
    periodic: [bool; 3],
    period: [Real; 3],
}

impl Grid {
    /// Non-periodic axes get a spare h on each side for wall particles;
    /// periodic axes are split into whole cells (of at least h in y and z,
    /// of at least h / X_SPLIT in x).
    pub fn new(min: [Real; 3], max: [Real; 3], h: Real, periodic: [bool; 3]) -> Self {
        let mut origin = [0.0; 3];
        let mut inv_cell = [0.0; 3];
        let mut dims = [0; 3];
        let mut period = [0.0; 3];
        for a in 0..3 {
            let len = max[a] - min[a];
            let split = if a == 0 { X_SPLIT } else { 1 };
            if periodic[a] {
                let n = ((len / h).floor() as usize).max(1) * split;
                origin[a] = min[a];
                inv_cell[a] = n as Real / len;
                dims[a] = n;
                period[a] = len;
            } else {
                origin[a] = min[a] - h;
                inv_cell[a] = split as Real / h;
                dims[a] = (((len / h).ceil() as usize).max(1) + 2) * split;
            }
        }
        Self {
            origin,
            inv_cell,
            cell_size: inv_cell.map(|v| 1.0 / v),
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
            c[a] = self.clamped(a, self.cell_of(a, p[a]));
        }
        c
    }

    /// Unclamped cell coordinate of `x` along `axis`.
    #[inline(always)]
    fn cell_of(&self, axis: usize, x: Real) -> i64 {
        // floor() without SSE4.1 is a libm call: truncate, then step down
        // for negative non-integers.
        let v = (x - self.origin[axis]) * self.inv_cell[axis];
        let t = v as i64;
        t - (v < t as Real) as i64
    }

    #[inline(always)]
    fn clamped(&self, axis: usize, c: i64) -> usize {
        c.clamp(0, self.dims[axis] as i64 - 1) as usize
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

    /// The contiguous runs of particles that can lie within `radius` (at
    /// most h) of `q`, whose cell is `c`: `rows(c, q, radius).runs(cell_start)`.
    #[inline(always)]
    pub fn runs(&self, c: [usize; 3], q: [Real; 3], radius: Real, cell_start: &[u32]) -> Runs {
        self.rows(c, q, radius).runs(cell_start)
    }

    /// The cells that can hold particles within `radius` (at most h) of
    /// `q`, whose cell (y and z) is `c`: each of the 9 rows of y-z cells
    /// around `c`, cut to the cells along x that the sphere reaches through
    /// it. The same for every particle set, so a query computes it once and
    /// maps it onto each set's `cell_start`.
    #[inline(always)]
    pub fn rows(&self, c: [usize; 3], q: [Real; 3], radius: Real) -> Rows {
        let mut out = Rows::new();
        let [nx, ny, nz] = self.dims;
        // Rounding of the cell bounds: a tolerance that only widens the cut.
        let tol = 1e-9 * radius;
        let r2 = radius * radius;
        for dz in -1i64..=1 {
            let Some((cz, sz, iz)) = self.wrap(2, c[2] as i64 + dz, nz) else {
                continue;
            };
            let ez = self.gap(2, cz, q[2] - sz, tol);
            for dy in -1i64..=1 {
                let Some((cy, sy, iy)) = self.wrap(1, c[1] as i64 + dy, ny) else {
                    continue;
                };
                let image_yz = 3 * (iy + 1) + 9 * (iz + 1);
                let ey = self.gap(1, cy, q[1] - sy, tol);
                let rem = r2 - ey * ey - ez * ez;
                if rem <= 0.0 {
                    continue;
                }
                let chord = rem.sqrt() + tol;
                let row = nx * (cy + ny * cz);
                let lo = self.cell_of(0, q[0] - chord);
                let hi = self.cell_of(0, q[0] + chord);
                if self.periodic[0] {
                    // The cut may run over either end: one run per image.
                    let n = nx as i64;
                    for image in -1i64..=1 {
                        let (a, b) = (lo.max(image * n), hi.min(image * n + n - 1));
                        if a <= b {
                            out.push(
                                row + (a - image * n) as usize,
                                row + (b - image * n) as usize + 1,
                                [image as Real * self.period[0], sy, sz],
                                (image + 1 + image_yz) as u8,
                            );
                        }
                    }
                } else {
                    out.push(
                        row + self.clamped(0, lo),
                        row + self.clamped(0, hi) + 1,
                        [0.0, sy, sz],
                        (1 + image_yz) as u8,
                    );
                }
            }
        }
        out
    }

    /// Calls `f(j, d, r2, shift)` for every particle j of a set (positions
    /// `pos`, sorted into `cell_start`) closer than `radius` (at most h) to
    /// `q`, whose cell is `c`, in storage order: d = (q - shift) - x_j,
    /// r2 = |d|^2. Only about one candidate in three lies within the
    /// radius, too few for the branch predictor: distances are computed a
    /// block at a time, four lanes at once, the hits marked in a bit mask
    /// (`block_hits`, shared with `Hits::collect`), and only the hits visited.
    #[inline(always)]
    pub fn for_each_within(
        &self,
        c: [usize; 3],
        q: [Real; 3],
        radius: Real,
        cell_start: &[u32],
        pos: &Vec3s,
        mut f: impl FnMut(usize, [Real; 3], Real, [Real; 3]),
    ) {
        let (px, py, pz) = (&pos.x[..], &pos.y[..], &pos.z[..]);
        let r2max = f64x4::splat(radius * radius);
        let mut r2s = [0.0 as Real; BLOCK];
        for &Run {
            start, end, shift, ..
        } in self.runs(c, q, radius, cell_start).iter()
        {
            let qs = [0, 1, 2].map(|k| f64x4::splat(q[k] - shift[k]));
            let (qx, qy, qz) = (q[0] - shift[0], q[1] - shift[1], q[2] - shift[2]);
            let mut first = start;
            while first < end {
                let len = (end - first).min(BLOCK);
                let mut mask = block_hits(qs, pos, first, len, r2max, &mut r2s);
                while mask != 0 {
                    let k = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let j = first + k;
                    f(j, [qx - px[j], qy - py[j], qz - pz[j]], r2s[k], shift);
                }
                first += len;
            }
        }
    }

    /// Distance along `axis` from coordinate `p` to the slab of cell `c`, less
    /// `tol`. The end cells of a non-periodic axis also hold the particles
    /// clamped into them from beyond the grid: their slab is open outwards.
    #[inline(always)]
    fn gap(&self, axis: usize, c: usize, p: Real, tol: Real) -> Real {
        let size = self.cell_size[axis];
        let lo = self.origin[axis] + c as Real * size;
        let hi = lo + size;
        let open = !self.periodic[axis];
        let below = if open && c == 0 { 0.0 } else { lo - p };
        let above = if open && c + 1 == self.dims[axis] {
            0.0
        } else {
            p - hi
        };
        (below.max(above) - tol).max(0.0)
    }

    /// Cell `c` along `axis` wrapped into the grid: the cell, the shift of
    /// the query and the image (-1, 0 or 1).
    #[inline(always)]
    fn wrap(&self, axis: usize, c: i64, n: usize) -> Option<(usize, Real, i64)> {
        if c >= 0 && (c as usize) < n {
            Some((c as usize, 0.0, 0))
        } else if self.periodic[axis] {
            // A cell wrapped from below holds images one period down, so the
            // query is moved up by a period (the shift is subtracted).
            if c < 0 {
                Some(((c + n as i64) as usize, -self.period[axis], -1))
            } else {
                Some(((c - n as i64) as usize, self.period[axis], 1))
            }
        } else {
            None
        }
    }

    /// The query shift of periodic image `code` (a `Run::image`).
    #[inline(always)]
    pub fn image_shift(&self, code: u8) -> [Real; 3] {
        let c = code as i64;
        let offset = [c % 3, (c / 3) % 3, c / 9].map(|k| (k - 1) as Real);
        [0, 1, 2].map(|a| offset[a] * self.period[a])
    }

    /// Cells in one z-layer (cells of layer s are s * n .. (s + 1) * n).
    pub fn layer_cells(&self) -> usize {
        self.dims[0] * self.dims[1]
    }

    pub fn layers(&self) -> usize {
        self.dims[2]
    }

    /// Cells along `axis`.
    pub fn cells_along(&self, axis: usize) -> usize {
        self.dims[axis]
    }

    /// A cell's edge along `axis`.
    pub fn cell_size(&self, axis: usize) -> Real {
        self.cell_size[axis]
    }

    pub fn periodic(&self, axis: usize) -> bool {
        self.periodic[axis]
    }
}

/// The most runs of one query: 9 rows, in up to 3 periodic images.
const MAX_RUNS: usize = 27;

/// Particles `start..end` of a set, and the periodic image offset to
/// subtract from the query point for them (`image` codes it: 13 for none).
#[derive(Debug, Clone, Copy)]
pub struct Run {
    pub start: usize,
    pub end: usize,
    pub shift: [Real; 3],
    pub image: u8,
}

#[derive(Debug, Clone, Copy)]
pub struct Runs {
    len: usize,
    runs: [Run; MAX_RUNS],
}

impl Runs {
    /// No runs. The arrays are written out as constants, not by the
    /// generic array `Default`, which the compiler may leave as a call in
    /// the hot per-query path.
    #[inline(always)]
    fn new() -> Self {
        const NONE: Run = Run {
            start: 0,
            end: 0,
            shift: [0.0; 3],
            image: 0,
        };
        Self {
            len: 0,
            runs: [NONE; MAX_RUNS],
        }
    }

    #[inline(always)]
    fn push(&mut self, start: u32, end: u32, shift: [Real; 3], image: u8) {
        if end > start {
            self.runs[self.len] = Run {
                start: start as usize,
                end: end as usize,
                shift,
                image,
            };
            self.len += 1;
        }
    }
    #[inline(always)]
    pub fn iter(&self) -> std::slice::Iter<'_, Run> {
        self.runs[..self.len].iter()
    }
}

/// The row cuts of one query: cells `first..end` of each, and the
/// periodic image offset to subtract from the query point for them.
#[derive(Debug, Clone, Copy)]
pub struct Rows {
    len: usize,
    cells: [(usize, usize); MAX_RUNS],
    shift: [[Real; 3]; MAX_RUNS],
    image: [u8; MAX_RUNS],
}

impl Rows {
    /// No rows (constant arrays, as in `Runs::new`).
    #[inline(always)]
    fn new() -> Self {
        Self {
            len: 0,
            cells: [(0, 0); MAX_RUNS],
            shift: [[0.0; 3]; MAX_RUNS],
            image: [0; MAX_RUNS],
        }
    }

    #[inline(always)]
    fn push(&mut self, first: usize, end: usize, shift: [Real; 3], image: u8) {
        self.cells[self.len] = (first, end);
        self.shift[self.len] = shift;
        self.image[self.len] = image;
        self.len += 1;
    }

    /// The particle runs of one set (its `cell_start`) in these cells.
    #[inline(always)]
    pub fn runs(&self, cell_start: &[u32]) -> Runs {
        let mut out = Runs::new();
        for k in 0..self.len {
            let (first, end) = self.cells[k];
            out.push(
                cell_start[first],
                cell_start[end],
                self.shift[k],
                self.image[k],
            );
        }
        out
    }
}

/// Scans the candidates of `runs` (over positions `pos`) for a query at
/// `q`, in blocks of up to 64: `chunk(r2)` for every four consecutive
/// candidates (r^2 infinite in the lanes past the end of a run, so a
/// kernel of r^2 sums them without a branch), then `block(first, mask,
/// image)` with the bit mask of the candidates `first..` within `radius`.
/// For a pass that sums over the candidates and keeps the hits for a later
/// one: no hit is moved.
#[inline(always)]
pub fn scan(
    runs: &Runs,
    q: [Real; 3],
    radius: Real,
    pos: &Vec3s,
    mut chunk: impl FnMut(f64x4),
    mut block: impl FnMut(usize, u64, u8),
) {
    let r2max = f64x4::splat(radius * radius);
    for &Run {
        start,
        end,
        shift,
        image,
    } in runs.iter()
    {
        let qs = [0, 1, 2].map(|k| f64x4::splat(q[k] - shift[k]));
        let mut first = start;
        while first < end {
            let len = (end - first).min(BLOCK);
            let mut mask = 0u64;
            for o in (0..len).step_by(HIT_LANES) {
                let (_, r2) = chunk_distances(qs, pos, first + o);
                let r2 = r2 + f64x4::new(PAST_END[(len - o).min(HIT_LANES)]);
                chunk(r2);
                mask |= (r2.simd_lt(r2max).to_bitmask() as u64) << o;
            }
            block(first, mask, image);
            first += len;
        }
    }
}
