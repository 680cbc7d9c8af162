//! Hit lists: the particles within the support of one query, gathered in
//! whole lanes for the pair loops, and kept from one pass for a later one.

use super::grid::{Grid, Run, Runs};
use super::lanes::{BLOCK, HIT_LANES, PAST_END, VALID, block_hits};
use crate::Real;
use crate::particles::Vec3s;
use wide::f64x4;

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
