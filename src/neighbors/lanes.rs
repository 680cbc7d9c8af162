//! The four-lane distance kernels and lane masks that the grid's scans and
//! the hit lists share.

use crate::Real;
use crate::particles::Vec3s;
use wide::f64x4;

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
pub(super) const PAST_END: [[Real; HIT_LANES]; HIT_LANES + 1] = lane_table(0.0, Real::INFINITY);

/// VALID[n]: 1 for the first n lanes, 0 for the rest.
pub(super) const VALID: [[Real; HIT_LANES]; HIT_LANES + 1] = lane_table(1.0, 0.0);

/// Candidates whose hits one bit mask marks.
pub(super) const BLOCK: usize = 64;

/// r^2 of the candidates `first..first + len` (len <= BLOCK) of a set,
/// four at a time, into `r2[..len]` (which needs room for len rounded up to
/// whole lanes), and the bit mask of those closer than sqrt(r2max).
#[inline(always)]
pub(super) fn block_hits(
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

/// d = q - x_j and r^2 of the particles j0..j0 + 4 of a set. Lanes past
/// the end of a run read the particles after it (for the caller to
/// mask); only at the very end of the array are they copies of j0.
#[inline(always)]
pub(super) fn chunk_distances(q: [f64x4; 3], pos: &Vec3s, j0: usize) -> ([f64x4; 3], f64x4) {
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
