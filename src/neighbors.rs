//! Cell list after the thesis' (cells of edge h, 27 around a query), with
//! the x-rows split finer: cells are h (at least) across in y and z and
//! h / X_SPLIT along x. Particles of each set are sorted by cell index (x
//! fastest), so a row of x-adjacent cells is one contiguous range, and a
//! query visits 9 rows, each cut to the chord the support sphere leaves in
//! it: about half the candidates of whole 3-cell rows, with no search.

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
        let mut out = Rows::default();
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

    pub fn periodic(&self, axis: usize) -> bool {
        self.periodic[axis]
    }
}

/// The most runs of one query: 9 rows, in up to 3 periodic images.
const MAX_RUNS: usize = 27;

/// Particles `start..end` of a set, and the periodic image offset to
/// subtract from the query point for them (`image` codes it: 13 for none).
#[derive(Debug, Clone, Copy, Default)]
pub struct Run {
    pub start: usize,
    pub end: usize,
    pub shift: [Real; 3],
    pub image: u8,
}

#[derive(Debug, Clone, Copy, Default)]
pub struct Runs {
    len: usize,
    runs: [Run; MAX_RUNS],
}

impl Runs {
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
#[derive(Debug, Clone, Copy, Default)]
pub struct Rows {
    len: usize,
    cells: [(usize, usize); MAX_RUNS],
    shift: [[Real; 3]; MAX_RUNS],
    image: [u8; MAX_RUNS],
}

impl Rows {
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
        let mut out = Runs::default();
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

/// Width of the lanes hits are read in.
pub const HIT_LANES: usize = 4;

/// table[n]: `inside` in the first n lanes, `outside` in the rest.
const fn lane_table(inside: Real, outside: Real) -> [[Real; HIT_LANES]; HIT_LANES + 1] {
    let mut t = [[outside; HIT_LANES]; HIT_LANES + 1];
    let mut n = 0;
    while n <= HIT_LANES {
        let mut l = 0;
        while l < n {
            t[n][l] = inside;
            l += 1;
        }
        n += 1;
    }
    t
}

/// PAST_END[n]: 0 for the first n lanes, infinity for the rest (added to
/// r^2, it masks the lanes past the end of a run without a branch).
pub(crate) const PAST_END: [[Real; HIT_LANES]; HIT_LANES + 1] = lane_table(0.0, Real::INFINITY);

/// VALID[n]: 1 for the first n lanes, 0 for the rest.
const VALID: [[Real; HIT_LANES]; HIT_LANES + 1] = lane_table(1.0, 0.0);

/// Candidates whose hits one bit mask marks.
const BLOCK: usize = 64;

/// r^2 of the candidates `first..first + len` (len <= BLOCK) of a set,
/// four at a time, into `r2[..len]` (which needs room for len rounded up to
/// whole lanes), and the bit mask of those closer than sqrt(r2max).
#[inline(always)]
fn block_hits(
    q: [f64x4; 3],
    pos: &Vec3s,
    first: usize,
    len: usize,
    r2max: f64x4,
    r2: &mut [Real],
) -> u64 {
    let mut mask = 0u64;
    for o in (0..len).step_by(HIT_LANES) {
        let (_, v) = chunk_distances(q, pos, first + o);
        r2[o..o + HIT_LANES].copy_from_slice(&v.to_array());
        mask |= (v.simd_lt(r2max).to_bitmask() as u64) << o;
    }
    if len < BLOCK {
        mask &= (1u64 << len) - 1;
    }
    mask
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

/// d = q - x_j and r^2 of the particles j0..j0 + 4 of a set. Lanes past
/// the end of a run read the particles after it (for the caller to
/// mask); only at the very end of the array are they copies of j0.
#[inline(always)]
pub(crate) fn chunk_distances(q: [f64x4; 3], pos: &Vec3s, j0: usize) -> ([f64x4; 3], f64x4) {
    let lanes = |v: &[Real]| {
        f64x4::new(match v[j0..].first_chunk::<HIT_LANES>() {
            Some(&chunk) => chunk,
            None => std::array::from_fn(|l| v.get(j0 + l).copied().unwrap_or(v[j0])),
        })
    };
    let d = [
        q[0] - lanes(&pos.x),
        q[1] - lanes(&pos.y),
        q[2] - lanes(&pos.z),
    ];
    (d, d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
}

/// The particles of one set within the support of a query: index,
/// d = x_i - x_j and r^2, stored by component so lanes load contiguously. Entries past `len`, up to the next multiple of HIT_LANES,
/// repeat the first hit; `chunks` masks them. The buffers grow to the most
/// hits seen and are reused, so a worker allocates only while they grow.
#[derive(Default)]
pub struct Hits {
    len: usize,
    j: Vec<usize>,
    d: [Vec<Real>; 3],
    r2: Vec<Real>,
}

/// One lane chunk of hits.
pub struct HitLanes {
    pub j: [usize; HIT_LANES],
    pub d: [f64x4; 3],
    pub r2: f64x4,
    /// 1 for a hit, 0 for a padding lane.
    pub valid: f64x4,
    /// r^2, infinite in the padding lanes.
    pub masked_r2: f64x4,
}

impl Hits {
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Replaces the hits by those of `runs` (over positions `pos`) within
    /// `radius` of `q`, in storage order. Distances are computed four
    /// candidates at a time into the free slots, the hits of up to 64
    /// candidates marked in one bit mask (one loop exit to mispredict per
    /// block, not per chunk), and the hits moved down over the slots.
    #[inline(always)]
    pub fn collect(&mut self, runs: &Runs, q: [Real; 3], radius: Real, pos: &Vec3s) {
        let r2max = f64x4::splat(radius * radius);
        let (px, py, pz) = (&pos.x[..], &pos.y[..], &pos.z[..]);
        let mut n = 0;
        for &Run {
            start, end, shift, ..
        } in runs.iter()
        {
            let qs = [0, 1, 2].map(|k| f64x4::splat(q[k] - shift[k]));
            let (qx, qy, qz) = (q[0] - shift[0], q[1] - shift[1], q[2] - shift[2]);
            let mut first = start;
            while first < end {
                let len = (end - first).min(BLOCK);
                self.reserve(n + len + HIT_LANES);
                let mut mask = block_hits(qs, pos, first, len, r2max, &mut self.r2[n..]);
                // A hit never overtakes its read: n <= n0 + k.
                let n0 = n;
                while mask != 0 {
                    let k = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let j = first + k;
                    self.j[n] = j;
                    self.d[0][n] = qx - px[j];
                    self.d[1][n] = qy - py[j];
                    self.d[2][n] = qz - pz[j];
                    self.r2[n] = self.r2[n0 + k];
                    n += 1;
                }
                first += len;
            }
        }
        self.len = n;
        self.pad();
    }

    /// Replaces the hits by a kept list (`HitStore::list`) of a query at
    /// `q` over positions `pos`: d and r^2 recomputed as `collect` computes
    /// them, so the result is the same to the bit.
    #[inline(always)]
    pub fn load(&mut self, list: KeptList, q: [Real; 3], pos: &Vec3s, grid: &Grid) {
        let n: usize = list.mask.iter().map(|m| m.count_ones() as usize).sum();
        self.reserve(n);
        let (px, py, pz) = (&pos.x[..], &pos.y[..], &pos.z[..]);
        let mut n = 0;
        for ((&first, &mask), &image) in list.first.iter().zip(list.mask).zip(list.image) {
            let shift = grid.image_shift(image);
            let qs = [0, 1, 2].map(|a| q[a] - shift[a]);
            let mut mask = mask;
            while mask != 0 {
                let j = first as usize + mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let d = [qs[0] - px[j], qs[1] - py[j], qs[2] - pz[j]];
                self.j[n] = j;
                self.d[0][n] = d[0];
                self.d[1][n] = d[1];
                self.d[2][n] = d[2];
                self.r2[n] = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                n += 1;
            }
        }
        self.len = n;
        self.pad();
    }

    /// Fills the slots up to whole lanes with copies of the first hit.
    #[inline(always)]
    fn pad(&mut self) {
        let n = self.len;
        if n > 0 {
            let padded = n.div_ceil(HIT_LANES) * HIT_LANES;
            for k in n..padded {
                self.j[k] = self.j[0];
                self.r2[k] = self.r2[0];
                for a in 0..3 {
                    self.d[a][k] = self.d[a][0];
                }
            }
        }
    }

    /// Room for `n` entries and padding to whole lanes.
    #[inline(always)]
    fn reserve(&mut self, n: usize) {
        if self.j.len() < n + HIT_LANES {
            let size = (2 * self.j.len()).max(n + HIT_LANES).max(512);
            self.j.resize(size, 0);
            self.r2.resize(size, 0.0);
            for d in &mut self.d {
                d.resize(size, 0.0);
            }
        }
    }

    /// The hits as lane chunks, in storage order.
    #[inline(always)]
    pub fn chunks(&self) -> HitChunks<'_> {
        HitChunks { hits: self, at: 0 }
    }
}

/// Hit lists kept from one pass for a later one over the same positions
/// (the thesis scheme's density and forces), one list per `close`, read
/// back in the same order by `list`. A list is kept as the bit masks of
/// its blocks of up to 64 candidates (with the first candidate and the
/// periodic image of each): about 13 bytes per 20 hits.
#[derive(Default)]
pub struct HitStore {
    ends: Vec<u32>,
    first: Vec<u32>,
    mask: Vec<u64>,
    image: Vec<u8>,
}

/// `v.push(x)`, growing the buffer by a quarter, not doubling it: the
/// stores keep their size from step to step, and doubling would leave a
/// quarter of them unused on average.
#[inline(always)]
fn push_tight<T>(v: &mut Vec<T>, x: T) {
    if v.len() == v.capacity() {
        v.reserve_exact(v.capacity() / 4 + 64);
    }
    v.push(x);
}

/// One kept list: its blocks.
#[derive(Clone, Copy)]
pub struct KeptList<'a> {
    first: &'a [u32],
    mask: &'a [u64],
    image: &'a [u8],
}

impl HitStore {
    pub fn clear(&mut self) {
        self.ends.clear();
        self.first.clear();
        self.mask.clear();
        self.image.clear();
    }

    /// Adds the hits `mask` marks among candidates `first..first + 64`
    /// (all in periodic image `image`) to the open list.
    #[inline(always)]
    pub fn push_block(&mut self, first: usize, mask: u64, image: u8) {
        if mask != 0 {
            push_tight(&mut self.first, first as u32);
            push_tight(&mut self.mask, mask);
            push_tight(&mut self.image, image);
        }
    }

    /// Closes the open list.
    #[inline(always)]
    pub fn close(&mut self) {
        push_tight(&mut self.ends, self.first.len() as u32);
    }

    /// The k-th list closed.
    #[inline(always)]
    pub fn list(&self, k: usize) -> KeptList<'_> {
        let start = if k == 0 { 0 } else { self.ends[k - 1] as usize };
        let end = self.ends[k] as usize;
        KeptList {
            first: &self.first[start..end],
            mask: &self.mask[start..end],
            image: &self.image[start..end],
        }
    }
}

/// Iterator over the lane chunks of `Hits` (a struct, so its `next` is
/// inlined into the pair loops).
pub struct HitChunks<'a> {
    hits: &'a Hits,
    at: usize,
}

impl Iterator for HitChunks<'_> {
    type Item = HitLanes;

    #[inline(always)]
    fn next(&mut self) -> Option<HitLanes> {
        let (h, o) = (self.hits, self.at);
        if o >= h.len {
            return None;
        }
        self.at += HIT_LANES;
        let lane = |v: &[Real]| f64x4::new(*v[o..].first_chunk().expect("padded to whole lanes"));
        let n = (h.len - o).min(HIT_LANES);
        let r2 = lane(&h.r2);
        Some(HitLanes {
            j: *h.j[o..].first_chunk().expect("padded to whole lanes"),
            d: [lane(&h.d[0]), lane(&h.d[1]), lane(&h.d[2])],
            r2,
            valid: f64x4::new(VALID[n]),
            masked_r2: r2 + f64x4::new(PAST_END[n]),
        })
    }
}

/// The cell structure of one particle set, after sorting.
#[derive(Debug, Clone, Default)]
pub struct CellList {
    /// Particles of cell k are `cell_start[k]..cell_start[k+1]`.
    pub cell_start: Vec<u32>,
    /// Cell index of each (sorted) particle.
    pub cell_of: Vec<u32>,
    cursor: Vec<u32>,
}

impl CellList {
    /// Counting sort by cell index, stable in the previous order (so the result
    /// is deterministic). Fills `order`: new slot k holds old particle order[k].
    pub fn build(&mut self, grid: &Grid, pos: &Vec3s, order: &mut Vec<u32>) {
        let n = pos.len();
        let nc = grid.n_cells();
        // Cells in the old order first; rewritten in the new one below.
        self.cell_of.clear();
        self.cell_of
            .extend((0..n).map(|i| grid.index(grid.coords(pos.get(i))) as u32));
        self.cell_start.clear();
        self.cell_start.resize(nc + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for k in 0..nc {
            self.cell_start[k + 1] += self.cell_start[k];
        }
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.cell_start[..nc]);
        order.clear();
        order.resize(n, 0);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cursor[c as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        for (c, w) in self.cell_start.windows(2).enumerate() {
            self.cell_of[w[0] as usize..w[1] as usize].fill(c as u32);
        }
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
                for &Run { start: s, end: e, shift, .. } in grid.runs(cells.coords(&grid, i), q, h, &cells.cell_start).iter() {
                    for j in s..e {
                        let p = sorted.get(j);
                        let d = [q[0] - shift[0] - p[0], q[1] - shift[1] - p[1], q[2] - shift[2] - p[2]];
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < h * h { found.push(j); }
                    }
                }
                found.sort();
                let expect = brute(&sorted, q, h, period);
                prop_assert_eq!(&found, &expect);
                // The hit lists the force pass uses: the same particles,
                // with d and r^2 of the nearest image, in whole lanes.
                let mut hits = Hits::default();
                hits.collect(&grid.runs(cells.coords(&grid, i), q, h, &cells.cell_start), q, h, &sorted);
                let mut listed = Vec::new();
                let mut valid_lanes = 0.0;
                for lanes in hits.chunks() {
                    let (d, r2, valid) = (lanes.d.map(|v| v.to_array()), lanes.r2.to_array(), lanes.valid.to_array());
                    for l in 0..HIT_LANES {
                        valid_lanes += valid[l];
                        if valid[l] > 0.0 {
                            let j = lanes.j[l];
                            prop_assert!((d[0][l].powi(2) + d[1][l].powi(2) + d[2][l].powi(2) - r2[l]).abs() < 1e-12);
                            prop_assert!(r2[l] < h * h);
                            listed.push(j);
                        }
                    }
                }
                prop_assert_eq!(valid_lanes as usize, hits.len());
                listed.sort();
                prop_assert_eq!(listed, expect);
            }
        }
    }
}
