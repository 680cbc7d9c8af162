//! Domain decomposition for a run over several processes (issue 18): the
//! cell grid cut into slabs of whole layers of cells across one axis, one
//! slab per rank, balanced by particle count, and the halo each rank needs
//! from its neighbours.
//!
//! Why slabs of whole layers: the thesis scheme sweeps the z-layers in
//! order (a layer's density, then the forces of the layer below), and
//! every pass reaches h at most (the DEM contact list too), so the layers
//! within h each side are a whole halo for one pass ([`halo_depth`]).
//! Slabs across z keep the sweep in one rank; across x (cells h / 4 wide)
//! they balance a shallow bath far better (`sphdem check --ranks` on the
//! converter examples). Recursive bisection would shrink the halo at high
//! rank counts.
//!
//! This module only plans: which rank owns which layers, what each would
//! receive. `sphdem check --ranks` reports it for a case's particles.

use crate::Real;
use crate::neighbors::Grid;
use crate::particles::PhaseParticles;
use std::ops::Range;

/// The particles of every phase in each layer of `grid`'s cells across
/// `axis` (the walls left out: each rank builds its own from the vessel).
pub fn layer_counts(grid: &Grid, phases: &[PhaseParticles], axis: usize) -> Vec<u64> {
    let mut counts = vec![0u64; grid.cells_along(axis)];
    for f in phases {
        for i in 0..f.len() {
            counts[grid.coords(f.pos.get(i))[axis]] += 1;
        }
    }
    counts
}

/// The layers across `axis` within the support h of a slab's face: the
/// halo each side.
pub fn halo_depth(grid: &Grid, h: Real, axis: usize) -> usize {
    // A hair under h / size so a cell of exactly h needs one layer.
    ((h / grid.cell_size(axis)) * (1.0 - 1e-12)).ceil().max(1.0) as usize
}

/// Contiguous ranges of layers across one axis, one per rank, in rank
/// order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Slabs {
    /// Rank r owns layers bounds[r] .. bounds[r + 1].
    bounds: Vec<usize>,
    /// Layers of halo each side.
    halo: usize,
    /// The axis wraps: the first and last slabs are neighbours.
    periodic: bool,
}

impl Slabs {
    /// Cuts `counts.len()` layers (particles per layer in `counts`) into
    /// `ranks` slabs at the layers where the running count first reaches
    /// r N / ranks: every slab's load is within one layer's count of the
    /// mean. The cut depends on the counts alone, so every rank computes
    /// the same one. With more ranks than occupied layers some slabs are
    /// empty (a rank with nothing to own still takes part in each step).
    pub fn balance(counts: &[u64], ranks: usize, halo: usize, periodic: bool) -> Self {
        assert!(ranks > 0, "at least one rank");
        let total: u64 = counts.iter().sum();
        let mut bounds = Vec::with_capacity(ranks + 1);
        bounds.push(0);
        let (mut layer, mut running) = (0, 0u64);
        for r in 1..ranks {
            // The smallest prefix holding at least r / ranks of the total
            // (exact in integers).
            let target = (total as u128 * r as u128).div_ceil(ranks as u128) as u64;
            while layer < counts.len() && running < target {
                running += counts[layer];
                layer += 1;
            }
            bounds.push(layer);
        }
        bounds.push(counts.len());
        Self {
            bounds,
            halo,
            periodic,
        }
    }

    /// The cut a checkpoint saved (`bounds()`), if it cuts `layers` layers
    /// into slabs in order.
    pub fn from_bounds(
        bounds: Vec<usize>,
        layers: usize,
        halo: usize,
        periodic: bool,
    ) -> Option<Self> {
        let ordered = bounds.windows(2).all(|w| w[0] <= w[1]);
        (bounds.len() >= 2 && bounds[0] == 0 && bounds.last() == Some(&layers) && ordered)
            .then_some(Self {
                bounds,
                halo,
                periodic,
            })
    }

    /// Rank r owns layers `bounds()[r] .. bounds()[r + 1]`.
    pub fn bounds(&self) -> &[usize] {
        &self.bounds
    }

    pub fn ranks(&self) -> usize {
        self.bounds.len() - 1
    }

    /// The layers cut.
    pub fn layer_count(&self) -> usize {
        self.bounds[self.ranks()]
    }

    /// Layers of halo each side.
    pub fn halo(&self) -> usize {
        self.halo
    }

    pub fn periodic(&self) -> bool {
        self.periodic
    }

    /// The layers rank `r` owns.
    pub fn owned(&self, r: usize) -> Range<usize> {
        self.bounds[r]..self.bounds[r + 1]
    }

    /// The rank that owns `layer`: the last whose slab starts at or before
    /// it (empty slabs own nothing).
    pub fn owner(&self, layer: usize) -> usize {
        assert!(layer < self.layer_count(), "layer {layer} beyond the grid");
        self.bounds.partition_point(|&b| b <= layer) - 1
    }

    /// The layers rank `r` reads but does not own: `halo` layers below and
    /// above its slab, wrapped where the axis is periodic, clipped at the
    /// grid's ends where it is not; none for an empty slab. Ascending,
    /// without repeats.
    pub fn halo_layers(&self, r: usize) -> Vec<usize> {
        let own = self.owned(r);
        let n = self.layer_count();
        if own.is_empty() {
            return Vec::new();
        }
        let mut out: Vec<usize> = (1..=self.halo)
            .flat_map(|k| {
                let below = own.start as i64 - k as i64;
                let above = (own.end - 1 + k) as i64;
                [below, above]
            })
            .filter_map(|l| {
                if self.periodic {
                    Some(l.rem_euclid(n as i64) as usize)
                } else {
                    (0..n as i64).contains(&l).then_some(l as usize)
                }
            })
            .filter(|l| !own.contains(l))
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Each rank's particle count.
    pub fn loads(&self, counts: &[u64]) -> Vec<u64> {
        (0..self.ranks())
            .map(|r| counts[self.owned(r)].iter().sum())
            .collect()
    }

    /// The largest load over the mean (1 when balanced; the bound a run
    /// re-balances at is its own choice).
    pub fn imbalance(&self, counts: &[u64]) -> f64 {
        let loads = self.loads(counts);
        let total: u64 = loads.iter().sum();
        if total == 0 {
            return 1.0;
        }
        let mean = total as f64 / self.ranks() as f64;
        *loads.iter().max().expect("at least one rank") as f64 / mean
    }

    /// The particles each rank would receive as its halo.
    pub fn halo_particles(&self, counts: &[u64]) -> Vec<u64> {
        (0..self.ranks())
            .map(|r| self.halo_layers(r).iter().map(|&l| counts[l]).sum())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator for the property tests.
    fn counts(seed: u64, n: usize) -> Vec<u64> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..n)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                // Some empty layers, as above a bath.
                if s.is_multiple_of(4) { 0 } else { s % 1000 }
            })
            .collect()
    }

    /// Every layer belongs to exactly one rank, the slabs in order, and
    /// each slab's load is within one layer's count of the mean.
    #[test]
    fn slabs_cover_every_layer_once_and_balance_within_a_layer() {
        for seed in 0..200 {
            let n = 1 + (seed as usize * 7) % 60;
            let c = counts(seed, n);
            for ranks in 1..=9 {
                let s = Slabs::balance(&c, ranks, 1, seed % 2 == 0);
                assert_eq!(s.ranks(), ranks);
                let mut next = 0;
                for r in 0..ranks {
                    let own = s.owned(r);
                    assert_eq!(own.start, next);
                    next = own.end;
                    for l in own {
                        assert_eq!(s.owner(l), r);
                    }
                }
                assert_eq!(next, n);
                let loads = s.loads(&c);
                assert_eq!(loads.iter().sum::<u64>(), c.iter().sum::<u64>());
                let mean = c.iter().sum::<u64>() as f64 / ranks as f64;
                let widest = *c.iter().max().unwrap() as f64;
                for &load in &loads {
                    assert!(
                        (load as f64 - mean).abs() <= widest,
                        "seed {seed}, {ranks} ranks: load {load} against mean {mean}"
                    );
                }
            }
        }
    }

    /// The halo is the layers within `halo` of the slab and outside it:
    /// wrapped on a periodic axis, clipped on a closed one.
    #[test]
    fn the_halo_is_the_layers_next_to_the_slab() {
        let c = vec![10; 12];
        let s = Slabs::balance(&c, 3, 1, false);
        assert_eq!(s.owned(1), 4..8);
        assert_eq!(s.halo_layers(0), vec![4]);
        assert_eq!(s.halo_layers(1), vec![3, 8]);
        assert_eq!(s.halo_layers(2), vec![7]);
        let wrapped = Slabs::balance(&c, 3, 2, true);
        assert_eq!(wrapped.halo_layers(0), vec![4, 5, 10, 11]);
        assert_eq!(wrapped.halo_particles(&c), vec![40, 40, 40]);
        // One rank on a periodic axis reads its own layers: no halo.
        assert!(Slabs::balance(&c, 1, 1, true).halo_layers(0).is_empty());
    }

    /// More ranks than occupied layers: the extra slabs are empty and own
    /// nothing, and the loads still add up.
    #[test]
    fn extra_ranks_get_empty_slabs() {
        let c = vec![0, 0, 5, 0, 0];
        let s = Slabs::balance(&c, 4, 1, false);
        assert_eq!(s.loads(&c).iter().sum::<u64>(), 5);
        assert_eq!(s.loads(&c).iter().filter(|&&l| l == 5).count(), 1);
        assert_eq!((0..5).map(|l| s.owner(l)).max(), Some(3));
        for r in 0..4 {
            if s.owned(r).is_empty() {
                assert!(s.halo_layers(r).is_empty());
            }
        }
        assert!((s.imbalance(&c) - 4.0).abs() < 1e-12);
    }
}
