//! The world split over the ranks of a run (issue 18): each rank owns the
//! particles in its slab of layers of cells across x
//! (`crate::decomposition`), and before a pass that reads neighbours it
//! holds copies of the particles within h of its faces (the halo).
//!
//! Results are the same bits as one process's because every per-particle
//! sum runs over the same neighbours in the same order. One process keeps
//! its particles sorted by cell, stably from their previous order; a cell
//! belongs to one rank, and each rank keeps its owned particles in that
//! same relative order. After a step moves them, each goes to the owner of
//! its new layer with the cell it was in, and the owner merges its own and
//! the arrivals by that previous cell (stably): exactly one process's order
//! before its sort. The halo, sent in the owner's order, sorts into the
//! same places within its cells. Reductions gather every rank's value and
//! fold them in rank order (`crate::ranks`).
//!
//! Supported so far: both schemes (the thesis scheme's density and forces
//! then in two passes, the halo refreshed between), fixed walls and a
//! turning drum (every rank holds and turns every wall), any number of
//! liquid and gas phases meeting by SPH or DEM contacts, buoyancy, drag,
//! the tracer, the hydrostatic split, lances and tuyeres, a settling stage. The contact list is built with the halo
//! brought back; at every contact sub-step each rank moves its own
//! participants and its copies take their owners' new states. Buoyancy
//! runs before the halo goes; the momentum shed added mass leaves is
//! gathered from every rank in one process's order. Every rank holds every
//! emitter and seeds among the particles near the exits gathered from
//! every rank, so all take the same decisions. A dispersed bubble's drag
//! and the tracer's diffusivity reach the copies that the liquid's
//! reaction and the tracer's diffusion read. The hydrostatic split maps
//! the bath's top on every rank from every rank's positions, gathered in
//! one process's order (the whole phase's positions each step: fine for
//! the small bottom-stirred models it serves, not at scale).

use super::World;
use crate::Real;
use crate::decomposition::{Slabs, halo_depth, layer_counts};
use crate::neighbors::CellList;
use crate::particles::{self, Carry, PhaseParticles};
use crate::passes::buoyancy::Release;
use crate::ranks::Ranks;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Slabs across x: a bath is wider than deep, and cuts across x balance the
/// converters far better than across z (docs/performance.md).
const AXIS: usize = 0;

/// The imbalance (largest load over the mean) above which the slabs are
/// cut again: a tenth of the run lost to waiting on the busiest rank, at
/// the cost of one gather of the layer counts a step.
pub const REBALANCE_ABOVE: f64 = 1.1;

/// One rank's part of the world: which layers it owns and reads, and the
/// cell each owned particle was in at the last search (migration's merge
/// key).
pub struct Partition {
    ranks: Box<dyn Ranks>,
    slabs: Slabs,
    /// Per layer across [`AXIS`], its owner.
    owner: Vec<usize>,
    /// Per rank, per layer: whether that rank reads the layer as halo.
    halo_of: Vec<Vec<bool>>,
    /// Per phase, per owned particle, its cell at the last search.
    prev_cell: Vec<Vec<u32>>,
    contact_halo: ContactHalo,
    traffic: Traffic,
}

/// Which DEM participants' states cross between the ranks at every
/// contact sub-step: per other rank, the participants this rank sends (its
/// own that rank holds as halo and lists), and the participants it
/// receives (its copies of that rank's), in the same order on both sides.
#[derive(Default)]
struct ContactHalo {
    send: Vec<Vec<u32>>,
    receive: Vec<Vec<u32>>,
}

/// What this rank's exchanges carried since the start (atomics: the
/// reductions run behind a shared borrow of the world).
#[derive(Default)]
struct Traffic {
    /// Non-empty messages to other ranks, and their bytes.
    messages: AtomicU64,
    bytes: AtomicU64,
    /// Particles received: arriving to stay, and as halo copies.
    migrated: AtomicU64,
    halo: AtomicU64,
    /// Wall time inside the collectives (waiting for the slowest rank too).
    nanos: AtomicU64,
    /// Times the slabs were cut again.
    rebalanced: AtomicU64,
}

/// What a checkpoint keeps of a rank's part: its place and the cut (the
/// cells of its particles are those of their positions, saved in cell
/// order).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SavedPartition {
    pub ranks: u64,
    pub rank: u64,
    pub bounds: Vec<u64>,
}

/// [`Partition::traffic`]: a rank's exchanges since the start.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrafficReport {
    pub messages: u64,
    pub bytes: u64,
    pub migrated: u64,
    pub halo: u64,
    pub seconds: f64,
    pub rebalanced: u64,
}

impl Partition {
    pub fn rank(&self) -> usize {
        self.ranks.rank()
    }

    pub fn size(&self) -> usize {
        self.ranks.size()
    }

    /// What this rank's exchanges carried since the start.
    pub fn traffic(&self) -> TrafficReport {
        let t = &self.traffic;
        let get = |a: &AtomicU64| a.load(Ordering::Relaxed);
        TrafficReport {
            messages: get(&t.messages),
            bytes: get(&t.bytes),
            migrated: get(&t.migrated),
            halo: get(&t.halo),
            seconds: get(&t.nanos) as f64 * 1e-9,
            rebalanced: get(&t.rebalanced),
        }
    }

    /// `ranks`' part of a world of `phases` phases under the cut `slabs`.
    fn new(ranks: Box<dyn Ranks>, slabs: Slabs, phases: usize) -> Self {
        let mut part = Partition {
            ranks,
            slabs: slabs.clone(),
            owner: Vec::new(),
            halo_of: Vec::new(),
            prev_cell: vec![Vec::new(); phases],
            contact_halo: ContactHalo::default(),
            traffic: Traffic::default(),
        };
        part.cut(slabs);
        part
    }

    /// Takes `slabs` as the cut: each layer's owner and the layers each
    /// rank reads.
    fn cut(&mut self, slabs: Slabs) {
        let layers = slabs.layer_count();
        self.owner = (0..layers).map(|l| slabs.owner(l)).collect();
        self.halo_of = (0..self.size())
            .map(|r| {
                let mut reads = vec![false; layers];
                for l in slabs.halo_layers(r) {
                    reads[l] = true;
                }
                reads
            })
            .collect();
        self.slabs = slabs;
    }

    /// [`Ranks::exchange`], counted.
    fn exchange(&self, send: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let me = self.rank();
        let others = send
            .iter()
            .enumerate()
            .filter(|&(r, m)| r != me && !m.is_empty());
        let (messages, bytes) = others.fold((0, 0), |(n, b), (_, m)| (n + 1, b + m.len() as u64));
        self.traffic.messages.fetch_add(messages, Ordering::Relaxed);
        self.traffic.bytes.fetch_add(bytes, Ordering::Relaxed);
        self.timed(|| self.ranks.exchange(send))
    }

    /// `collective`, its wall time counted.
    fn timed<T>(&self, collective: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let got = collective();
        let nanos = start.elapsed().as_nanos() as u64;
        self.traffic.nanos.fetch_add(nanos, Ordering::Relaxed);
        got
    }

    /// [`Ranks::all_gather`], counted (as a message to each other rank).
    fn all_gather(&self, bytes: Vec<u8>) -> Vec<Vec<u8>> {
        let others = self.size() as u64 - 1;
        self.traffic.messages.fetch_add(others, Ordering::Relaxed);
        (self.traffic.bytes).fetch_add(others * bytes.len() as u64, Ordering::Relaxed);
        self.timed(|| self.ranks.all_gather(bytes))
    }

    fn received(&self, counter: &AtomicU64, particles: usize) {
        counter.fetch_add(particles as u64, Ordering::Relaxed);
    }

    pub fn slabs(&self) -> &Slabs {
        &self.slabs
    }

    /// Phase `a`'s particles that a deletion kept: their cells follow.
    pub(super) fn retain(&mut self, a: usize, keep: &[bool]) {
        particles::retain(&mut self.prev_cell[a], keep);
    }
}

fn encode<T: serde::Serialize>(value: &T) -> Vec<u8> {
    postcard::to_allocvec(value).expect("particles encode")
}

fn decode<'a, T: serde::Deserialize<'a>>(bytes: &'a [u8]) -> T {
    postcard::from_bytes(bytes).expect("a rank's message decodes")
}

fn indices(keep: impl Iterator<Item = bool>) -> Vec<u32> {
    keep.enumerate()
        .filter_map(|(i, k)| k.then_some(i as u32))
        .collect()
}

impl World {
    /// This rank's part, for its checkpoint (None on one process).
    pub fn save_partition(&self) -> Option<SavedPartition> {
        let p = self.partition.as_ref()?;
        Some(SavedPartition {
            ranks: p.size() as u64,
            rank: p.rank() as u64,
            bounds: p.slabs.bounds().iter().map(|&b| b as u64).collect(),
        })
    }

    /// Resumes this rank's part from its checkpoint: the world, built whole
    /// from the case, takes the saved cut and this rank's saved state.
    pub fn restore_partition(
        &mut self,
        ranks: Box<dyn Ranks>,
        part: &SavedPartition,
        state: super::SavedState,
    ) -> Result<(), String> {
        if (part.ranks, part.rank) != (ranks.size() as u64, ranks.rank() as u64) {
            return Err(format!(
                "the checkpoint is rank {} of {}, this process rank {} of {}: resume over as many ranks as the run had",
                part.rank,
                part.ranks,
                ranks.rank(),
                ranks.size()
            ));
        }
        let grid = &self.setup.grid;
        let bounds = part.bounds.iter().map(|&b| b as usize).collect();
        let slabs = Slabs::from_bounds(
            bounds,
            grid.cells_along(AXIS),
            halo_depth(grid, self.case.kernel.h, AXIS),
            self.case.domain.is_periodic(AXIS),
        )
        .filter(|s| s.ranks() == ranks.size())
        .ok_or("the checkpoint's cut does not fit the case's grid")?;
        self.partition = Some(Partition::new(ranks, slabs, self.state.fluid.len()));
        // Every saved particle is this rank's: marking them records their
        // cells. Every rank learns whether any failed, so none waits alone.
        let restored = self.restore(state).and_then(|()| {
            self.mark_halo();
            match self.work.halo.iter().flatten().any(|&copy| copy) {
                true => Err("the checkpoint holds particles outside its rank's slab".to_string()),
                false => Ok(()),
            }
        });
        let failed =
            self.first_over_ranks(restored.as_ref().err().map(|e| (self.rank_of(), e.clone())));
        match (restored, failed) {
            (Err(e), _) => Err(e),
            (Ok(()), Some((r, e))) => Err(format!("rank {r}: {e}")),
            (Ok(()), None) => {
                self.drop_halo();
                Ok(())
            }
        }
    }

    fn rank_of(&self) -> usize {
        self.partition.as_ref().map_or(0, |p| p.rank())
    }

    /// Splits the world, built whole on every rank, over `ranks`: each keeps
    /// the particles of its slab. Every rank keeps every wall particle
    /// (fixed, a surface's worth): a slab cut again finds its walls there.
    /// One rank leaves the world as it is.
    pub fn distribute(&mut self, ranks: Box<dyn Ranks>) {
        if ranks.size() == 1 {
            return;
        }
        let grid = &self.setup.grid;
        let counts = layer_counts(grid, &self.state.fluid, AXIS);
        let halo = halo_depth(grid, self.case.kernel.h, AXIS);
        let periodic = self.case.domain.is_periodic(AXIS);
        let slabs = Slabs::balance(&counts, ranks.size(), halo, periodic);
        self.partition = Some(Partition::new(ranks, slabs, self.state.fluid.len()));
        // The whole world, sorted, is this rank's slab and everyone else's.
        self.mark_halo();
        self.drop_halo();
        // The other slabs' room goes back (the set-up's peak stays).
        self.state
            .fluid
            .iter_mut()
            .for_each(PhaseParticles::shrink_to_fit);
    }

    /// The layer across the cut of cell `c`.
    fn layer_of_cell(&self, c: u32) -> usize {
        self.setup.grid.unindex(c as usize)[AXIS]
    }

    /// Cuts the slabs again where the particles have moved so that the most
    /// loaded rank carries more than [`REBALANCE_ABOVE`] times the mean and
    /// a new cut would carry less; the next exchange then moves the
    /// particles to their new owners (the merge by previous cell holds
    /// whoever owned it).
    fn rebalance(&mut self) {
        if self.partition.is_none() {
            return;
        }
        let grid = &self.setup.grid;
        let mut mine = vec![0u64; grid.cells_along(AXIS)];
        for f in &self.state.fluid {
            for i in 0..f.len() {
                mine[grid.coords(f.pos.get(i))[AXIS]] += 1;
            }
        }
        let counts = self.sum_over_ranks(mine);
        let p = self.partition.as_mut().expect("partitioned");
        let now = p.slabs.imbalance(&counts);
        if now <= REBALANCE_ABOVE {
            return;
        }
        let cut = Slabs::balance(&counts, p.size(), p.slabs.halo(), p.slabs.periodic());
        if cut.imbalance(&counts) < now {
            p.cut(cut);
            p.traffic.rebalanced.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// After the neighbour search: which particles are halo copies (the
    /// passes leave them to their owners).
    pub(super) fn mark_halo(&mut self) {
        let Some(p) = &self.partition else { return };
        let me = p.rank();
        let halo: Vec<Vec<bool>> = (self.work.cells.iter())
            .map(|c| {
                (c.cell_of.iter())
                    .map(|&c| p.owner[self.layer_of_cell(c)] != me)
                    .collect()
            })
            .collect();
        self.work.halo = halo;
    }

    /// Keeps the particles this rank owns (the halo of the last evaluation
    /// goes) and records the cell of each.
    pub fn drop_halo(&mut self) {
        let Some(p) = &mut self.partition else { return };
        for (a, copies) in self.work.halo.iter_mut().enumerate() {
            let keep: Vec<bool> = copies.iter().map(|&c| !c).collect();
            self.state.fluid[a].retain(&keep);
            self.work.cells[a].retain(&keep);
            p.prev_cell[a].clone_from(&self.work.cells[a].cell_of);
            copies.clear();
        }
    }

    /// Before the neighbour search: each particle goes to the owner of the
    /// layer it moved into, each rank merges its own and the arrivals into
    /// one process's order, then receives its halo (appended: the search
    /// sorts it into its cells).
    pub fn exchange_particles(&mut self) {
        self.rebalance();
        let Some(p) = &self.partition else { return };
        let (me, size) = (p.rank(), p.ranks.size());
        let grid = &self.setup.grid;
        for a in 0..self.state.fluid.len() {
            let f = &self.state.fluid[a];
            let prev = &p.prev_cell[a];
            let dest: Vec<usize> = (0..f.len())
                .map(|i| p.owner[grid.coords(f.pos.get(i))[AXIS]])
                .collect();
            let leaving = |r: usize| {
                let idx = indices(dest.iter().map(|&d| d == r));
                let cells: Vec<u32> = idx.iter().map(|&i| prev[i as usize]).collect();
                (f.select(&idx, Carry::State), cells)
            };
            let send = (0..size)
                .map(|r| {
                    if r == me {
                        Vec::new()
                    } else {
                        encode(&leaving(r))
                    }
                })
                .collect();
            let received = p.exchange(send);
            let (mut owned, mut cells) = leaving(me);
            for (r, bytes) in received.iter().enumerate() {
                if r != me {
                    let (arrived, from): (PhaseParticles, Vec<u32>) = decode(bytes);
                    p.received(&p.traffic.migrated, arrived.len());
                    owned.append(&arrived);
                    cells.extend(from);
                }
            }
            let mut order: Vec<u32> = (0..owned.len() as u32).collect();
            order.sort_by_key(|&i| cells[i as usize]);
            let mut owned = owned.select(&order, Carry::State);
            let layer: Vec<usize> = (0..owned.len())
                .map(|i| grid.coords(owned.pos.get(i))[AXIS])
                .collect();
            let send = (0..size)
                .map(|r| {
                    if r == me {
                        return Vec::new();
                    }
                    let idx = indices(layer.iter().map(|&l| p.halo_of[r][l]));
                    encode(&owned.select(&idx, Carry::State))
                })
                .collect();
            for (r, bytes) in p.exchange(send).iter().enumerate() {
                if r != me {
                    let copies: PhaseParticles = decode(bytes);
                    p.received(&p.traffic.halo, copies.len());
                    owned.append(&copies);
                }
            }
            self.state.fluid[a] = owned;
        }
    }

    /// After a pass that changed what the next one reads of its neighbours
    /// (the density and pressure): each halo copy takes its owner's values.
    /// The owner's and the copies' orders agree within each cell, so the
    /// values go in order.
    pub fn refresh_halo(&mut self) {
        if self.partition.is_none() {
            return;
        }
        for a in 0..self.state.fluid.len() {
            let f = &self.state.fluid[a];
            let received = self.halo_exchange(a, |idx| encode(&f.select(idx, Carry::Pressure)));
            let f = &mut self.state.fluid[a];
            for (slots, bytes) in received {
                f.overwrite(&slots, &decode(&bytes));
            }
        }
    }

    /// [`Self::refresh_halo`] for one per-particle array of phase `a` that
    /// a pass computed and the next reads of its neighbours.
    pub(super) fn refresh_copies<T>(&self, a: usize, values: &mut [T])
    where
        T: Copy + serde::Serialize + serde::de::DeserializeOwned,
    {
        if self.partition.is_none() {
            return;
        }
        let received = self.halo_exchange(a, |idx| {
            encode(&idx.iter().map(|&i| values[i as usize]).collect::<Vec<T>>())
        });
        for (slots, bytes) in received {
            for (&i, v) in slots.iter().zip(decode::<Vec<T>>(&bytes)) {
                values[i as usize] = v;
            }
        }
    }

    /// Phase `a`'s halo exchange after the search: to each other rank,
    /// `pack` of the indices of the particles it holds copies of; from
    /// each, the indices of its copies here and its message (the owner's
    /// and the copies' orders agree within each cell).
    fn halo_exchange(
        &self,
        a: usize,
        pack: impl Fn(&[u32]) -> Vec<u8>,
    ) -> Vec<(Vec<u32>, Vec<u8>)> {
        let p = self.partition.as_ref().expect("partitioned");
        let (me, size) = (p.rank(), p.ranks.size());
        let layers: Vec<usize> = (self.work.cells[a].cell_of.iter())
            .map(|&c| self.layer_of_cell(c))
            .collect();
        let send = (0..size)
            .map(|r| match r == me {
                true => Vec::new(),
                false => pack(&indices(
                    (layers.iter()).map(|&l| p.owner[l] == me && p.halo_of[r][l]),
                )),
            })
            .collect();
        let received = p.exchange(send);
        (received.into_iter().enumerate())
            .filter(|&(s, _)| s != me)
            .map(|(s, bytes)| (indices(layers.iter().map(|&l| p.owner[l] == s)), bytes))
            .collect()
    }

    /// Before the DEM contact list: the halo again, as the last search left
    /// it (the particles have not moved since; the opening kick changed
    /// their velocities), sorted into its cells. The owned particles keep
    /// their order and [`Self::drop_halo`] takes the copies away again.
    pub fn bring_halo(&mut self) {
        let Some(p) = &self.partition else { return };
        let (me, size) = (p.rank(), p.ranks.size());
        for a in 0..self.state.fluid.len() {
            let layers: Vec<usize> = (self.work.cells[a].cell_of.iter())
                .map(|&c| self.layer_of_cell(c))
                .collect();
            let f = &self.state.fluid[a];
            let send = (0..size)
                .map(|r| match r == me {
                    true => Vec::new(),
                    false => {
                        let idx = indices(layers.iter().map(|&l| p.halo_of[r][l]));
                        encode(&f.select(&idx, Carry::State))
                    }
                })
                .collect();
            let mut all = f.select(&indices(layers.iter().map(|_| true)), Carry::Whole);
            for (r, bytes) in p.exchange(send).iter().enumerate() {
                if r != me {
                    let copies: PhaseParticles = decode(bytes);
                    p.received(&p.traffic.halo, copies.len());
                    all.append(&copies);
                }
            }
            all.fit_derived(self.setup.continuity);
            let (cells, order) = (&mut self.work.cells[a], &mut self.work.order);
            cells.build(&self.setup.grid, &all.pos, order);
            self.state.fluid[a] = all.select(order, Carry::Whole);
        }
        self.mark_halo();
    }

    /// After the contact list: which of this rank's participants the other
    /// ranks list as copies, and where theirs go here ([`ContactHalo`]).
    /// A copy's position among its owner's copies here is its position
    /// among the owner's particles in this rank's halo: each cell keeps its
    /// owner's order.
    pub(super) fn link_contacts(&mut self) {
        let Some(p) = &self.partition else { return };
        let (me, size) = (p.rank(), p.ranks.size());
        let contacts = &self.work.contacts;
        let phases = self.state.fluid.len();
        let layers: Vec<Vec<usize>> = (self.work.cells.iter())
            .map(|c| c.cell_of.iter().map(|&c| self.layer_of_cell(c)).collect())
            .collect();
        // Per owner, per phase, which of its copies here are participants.
        let mut wanted = vec![vec![Vec::<u32>::new(); phases]; size];
        let mut receive = vec![Vec::new(); size];
        for (a, layers) in layers.iter().enumerate() {
            let mut seen = vec![0u32; size];
            for (i, &l) in layers.iter().enumerate() {
                let s = p.owner[l];
                if s == me {
                    continue;
                }
                if let Some(k) = contacts.participant(a, i) {
                    wanted[s][a].push(seen[s]);
                    receive[s].push(k);
                }
                seen[s] += 1;
            }
        }
        let ask = (0..size)
            .map(|r| match r == me {
                true => Vec::new(),
                false => encode(&wanted[r]),
            })
            .collect();
        let mut send = vec![Vec::new(); size];
        for (r, bytes) in p.exchange(ask).iter().enumerate() {
            if r == me {
                continue;
            }
            let wanted: Vec<Vec<u32>> = decode(bytes);
            for (a, (wanted, layers)) in wanted.iter().zip(&layers).enumerate() {
                let theirs = indices(layers.iter().map(|&l| p.owner[l] == me && p.halo_of[r][l]));
                for &k in wanted {
                    let i = theirs[k as usize] as usize;
                    let own = contacts.participant(a, i);
                    send[r].push(own.expect("a copy's partner across the cut is its owner's too"));
                }
            }
        }
        let p = self.partition.as_mut().expect("partitioned");
        p.contact_halo = ContactHalo { send, receive };
    }

    /// After each contact sub-step: the participants that are copies take
    /// their owners' positions and velocities.
    pub(super) fn sync_contacts(&self, pos: &mut [[Real; 3]], vel: &mut [[Real; 3]]) {
        let Some(p) = &self.partition else { return };
        let (me, halo) = (p.rank(), &p.contact_halo);
        let send = (halo.send.iter().enumerate())
            .map(|(r, send)| match r == me || send.is_empty() {
                true => Vec::new(),
                false => {
                    let states: Vec<([Real; 3], [Real; 3])> = (send.iter())
                        .map(|&k| (pos[k as usize], vel[k as usize]))
                        .collect();
                    encode(&states)
                }
            })
            .collect();
        for (s, bytes) in p.exchange(send).iter().enumerate() {
            if s == me || halo.receive[s].is_empty() {
                continue;
            }
            let states: Vec<([Real; 3], [Real; 3])> = decode(bytes);
            for (&k, (x, v)) in halo.receive[s].iter().zip(states) {
                (pos[k as usize], vel[k as usize]) = (x, v);
            }
        }
    }

    /// The sources' particles of the step over several ranks. Every rank
    /// holds every emitter and seeds as one process would, among the
    /// particles near the exits gathered from every rank in one process's
    /// order, with their cells of the step's start: the same decisions, the
    /// same particles. Each rank then keeps the liquid moved out of the way
    /// that it owns, and the new particles in its own layers (after every
    /// particle it has, as in one process: their previous cell is past
    /// every cell).
    pub(super) fn emit_over_ranks(&mut self, time: f64, dt: Real) {
        let emitters = &self.state.emitters;
        if !emitters.iter().any(|(_, e)| e.due(time, dt)) {
            return;
        }
        let p = self.partition.as_ref().expect("partitioned");
        let me = p.rank();
        let (grid, domain) = (&self.setup.grid, &self.case.domain);
        let mut involved = vec![false; self.state.fluid.len()];
        for (a, _) in emitters {
            involved[*a] = true;
            for &b in &self.setup.interactions.dem[*a] {
                involved[b] = true;
            }
        }
        // Everything a seed's room can touch: within h of a seed, or of
        // the liquid it moves (within the DEM reach of the seed).
        let h = self.case.kernel.h;
        let exits: Vec<([Real; 3], Real)> = (emitters.iter())
            .flat_map(|(_, e)| {
                let r = e.seed_reach(dt) + 2.0 * h;
                e.nozzles().iter().map(move |nz| (nz.exit, r))
            })
            .collect();
        let near = |q: [Real; 3]| {
            exits.iter().any(|&(x, r)| {
                let d: Real = (0..3)
                    .map(|k| {
                        let mut d = q[k] - x[k];
                        if domain.is_periodic(k) {
                            let len = domain.max[k] - domain.min[k];
                            d -= len * (d / len).round();
                        }
                        d * d
                    })
                    .sum();
                d < r * r
            })
        };
        type Near = Vec<(u32, u32, [Real; 3])>;
        let mine: Vec<Near> = (self.state.fluid.iter().zip(&self.work.cells))
            .zip(&involved)
            .map(|((f, cells), &on)| match on {
                false => Vec::new(),
                true => (0..cells.cell_of.len())
                    .filter(|&i| near(f.pos.get(i)))
                    .map(|i| (i as u32, cells.cell_of[i], f.pos.get(i)))
                    .collect(),
            })
            .collect();
        let all: Vec<Vec<Near>> = (p.all_gather(encode(&mine)).iter())
            .map(|b| decode(b))
            .collect();
        // Per phase, the gathered particles in one process's order, and
        // whose each is.
        let phases = self.state.fluid.len();
        let mut held = vec![PhaseParticles::default(); phases];
        let mut cells = Vec::with_capacity(phases);
        let mut whose = Vec::with_capacity(phases);
        for (a, f) in held.iter_mut().enumerate() {
            let mut list: Vec<(usize, u32, u32, [Real; 3])> = (all.iter().enumerate())
                .flat_map(|(r, near)| near[a].iter().map(move |&(i, c, x)| (r, i, c, x)))
                .collect();
            list.sort_by_key(|e| e.2);
            for &(_, _, _, x) in &list {
                f.push(x, [0.0; 3]);
            }
            cells.push(CellList::of_sorted(
                grid,
                list.iter().map(|e| e.2).collect(),
            ));
            whose.push(list.iter().map(|e| (e.0, e.1)).collect::<Vec<_>>());
        }
        let mut batch = std::mem::take(&mut self.work.emitted);
        let (setup, case, s) = (&self.setup, &self.case, &mut self.state);
        super::domain::seed(
            setup,
            case,
            &mut s.emitters,
            &mut held,
            &cells,
            (time, dt),
            &mut batch,
        );
        self.work.emitted = batch;
        let owner = |x: [Real; 3]| p.owner[grid.coords(x)[AXIS]];
        let mut starts = Vec::with_capacity(phases);
        for (a, (f, whose)) in held.iter().zip(&whose).enumerate() {
            let own = &mut self.state.fluid[a];
            for (k, &(r, i)) in whose.iter().enumerate() {
                if r == me {
                    own.pos.set(i as usize, f.pos.get(k));
                }
            }
            starts.push(own.len());
            for k in whose.len()..f.len() {
                let x = f.pos.get(k);
                if owner(x) == me {
                    own.push(x, f.vel.get(k));
                }
            }
            self.state.seeded[a] += (f.len() - whose.len()) as u64;
        }
        for (a, start) in starts.into_iter().enumerate() {
            let added = self.state.fluid[a].len() - start;
            let p = self.partition.as_mut().expect("partitioned");
            p.prev_cell[a].extend(std::iter::repeat_n(u32::MAX, added));
            self.fit_seeded(a, start);
        }
    }

    /// Every rank's particles of phase `a` (not the copies), their
    /// positions in one process's order: by cell at the last search, each
    /// cell's from its one owner. None on one process.
    pub(super) fn positions_over_ranks(&self, a: usize) -> Option<crate::particles::Vec3s> {
        let p = self.partition.as_ref()?;
        let (f, cells) = (&self.state.fluid[a], &self.work.cells[a]);
        let copies = self.work.halo.get(a);
        let mine: Vec<(u32, [Real; 3])> = (0..f.len())
            .filter(|&i| !copies.is_some_and(|c| c[i]))
            .map(|i| (cells.cell_of[i], f.pos.get(i)))
            .collect();
        let mut all: Vec<(u32, [Real; 3])> = (p.all_gather(encode(&mine)).iter())
            .flat_map(|b| decode::<Vec<(u32, [Real; 3])>>(b))
            .collect();
        all.sort_by_key(|e| e.0);
        let mut pos = crate::particles::Vec3s::default();
        for (_, x) in all {
            pos.push(x);
        }
        Some(pos)
    }

    /// The still level of phase `a` (`crate::measures::still_level`) over
    /// every rank's particles.
    pub(super) fn still_level_over_ranks(&self, a: usize) -> Option<Real> {
        let z = &self.state.fluid[a].pos.z;
        let z = match &self.partition {
            None => z.clone(),
            Some(p) => (p.all_gather(encode(z)).iter())
                .flat_map(|b| decode::<Vec<Real>>(b))
                .collect(),
        };
        crate::measures::still_level_of(z, self.case.phases[a].spacing)
    }

    /// Every rank's `released` (its gas particles' in storage order), in
    /// one process's order: by cell, each cell's from its one owner.
    pub(super) fn released_over_ranks(&self, released: Vec<Release>) -> Vec<Release> {
        let Some(p) = &self.partition else {
            return released;
        };
        let mut all: Vec<Release> = (p.all_gather(encode(&released)).iter())
            .flat_map(|b| decode::<Vec<Release>>(b))
            .collect();
        all.sort_by_key(|r| r.cell);
        all
    }

    /// Every phase's particles on rank 0, in one process's order (by cell:
    /// each cell has one owner); None on the other ranks. Unpartitioned:
    /// the particles as they are.
    pub fn gather_fluid(&self) -> Option<Vec<PhaseParticles>> {
        let Some(p) = &self.partition else {
            return Some(self.state.fluid.clone());
        };
        let mine = encode(&(&self.state.fluid, &p.prev_cell));
        let all = p.all_gather(mine);
        if p.rank() != 0 {
            return None;
        }
        let pieces: Vec<(Vec<PhaseParticles>, Vec<Vec<u32>>)> =
            all.iter().map(|b| decode(b)).collect();
        let phases = (0..self.state.fluid.len()).map(|a| {
            let mut whole = self.state.fluid[a].select(&[], Carry::Whole);
            let mut cells = Vec::new();
            for (f, c) in &pieces {
                whole.append(&f[a]);
                cells.extend_from_slice(&c[a]);
            }
            let mut order: Vec<u32> = (0..whole.len() as u32).collect();
            order.sort_by_key(|&i| cells[i as usize]);
            whole.select(&order, Carry::Whole)
        });
        Some(phases.collect())
    }

    /// Puts the gathered `whole` (rank 0's [`Self::gather_fluid`]) in place
    /// of this rank's particles, their cell lists with them, for what reads
    /// the whole (snapshots, diagnostics); returns what it replaced.
    pub fn hold_whole(
        &mut self,
        whole: Vec<PhaseParticles>,
    ) -> (Vec<PhaseParticles>, Vec<CellList>) {
        let mut cells = vec![CellList::default(); whole.len()];
        for (c, f) in cells.iter_mut().zip(&whole) {
            // Already in cell order: the sort leaves it as it is.
            c.build(&self.setup.grid, &f.pos, &mut self.work.order);
        }
        (
            std::mem::replace(&mut self.state.fluid, whole),
            std::mem::replace(&mut self.work.cells, cells),
        )
    }

    /// Puts back what [`Self::hold_whole`] replaced.
    pub fn release_whole(&mut self, (fluid, cells): (Vec<PhaseParticles>, Vec<CellList>)) {
        self.state.fluid = fluid;
        self.work.cells = cells;
    }

    /// Every rank's traffic since the start, in rank order (None on one
    /// process).
    pub fn traffic_over_ranks(&self) -> Option<Vec<TrafficReport>> {
        let p = self.partition.as_ref()?;
        let all = p.all_gather(encode(&p.traffic()));
        Some(all.iter().map(|b| decode(b)).collect())
    }

    /// The fluid particles on every rank.
    pub fn fluid_over_ranks(&self) -> u64 {
        self.sum_over_ranks(vec![self.n_fluid() as u64])[0]
    }

    /// Whether any rank says so.
    pub fn any_over_ranks(&self, yes: bool) -> bool {
        self.max_over_ranks(yes as u8 as Real) > 0.0
    }

    /// The largest `x` over the ranks.
    pub(super) fn max_over_ranks(&self, x: Real) -> Real {
        let [m] = self.maxima_over_ranks([x]);
        m
    }

    /// Each of `xs`' largest over the ranks, in one gather.
    pub(super) fn maxima_over_ranks<const N: usize>(&self, xs: [Real; N]) -> [Real; N] {
        let Some(p) = &self.partition else { return xs };
        let bytes = xs.iter().flat_map(|x| x.to_le_bytes()).collect();
        let mut most = [Real::NEG_INFINITY; N];
        for b in p.all_gather(bytes) {
            for (m, x) in most.iter_mut().zip(b.chunks_exact(8)) {
                *m = m.max(Real::from_le_bytes(x.try_into().expect("eight bytes")));
            }
        }
        most
    }

    /// Each element summed over the ranks.
    pub fn sum_over_ranks(&self, counts: Vec<u64>) -> Vec<u64> {
        let Some(p) = &self.partition else {
            return counts;
        };
        let mut total = vec![0u64; counts.len()];
        for b in p.all_gather(encode(&counts)) {
            for (t, c) in total.iter_mut().zip(decode::<Vec<u64>>(&b)) {
                *t += c;
            }
        }
        total
    }

    /// The first rank's `Some`, on every rank.
    pub(super) fn first_over_ranks<T>(&self, found: Option<T>) -> Option<T>
    where
        T: serde::Serialize + serde::de::DeserializeOwned,
    {
        let Some(p) = &self.partition else {
            return found;
        };
        let all = p.all_gather(encode(&found));
        all.iter().find_map(|b| decode::<Option<T>>(b))
    }
}

/// One rank's losses in a step, per phase: deleted, leaked, unexpected,
/// flung (`Workspace::lost`), where the first flung and the last
/// unexpected particle were.
type StepLosses = Vec<([u64; 4], [Real; 3], [Real; 3])>;

impl World {
    /// Per phase: particles deleted, leaked, lost other than over an open
    /// top, so far.
    pub(super) fn loss_counts(&self) -> Vec<[u64; 3]> {
        let s = &self.state;
        (0..s.fluid.len())
            .map(|a| [s.deleted[a], s.leaked[a], s.unexpected[a]])
            .collect()
    }

    /// After every rank deleted its own: the step's losses summed over the
    /// ranks, so each holds the run's counts; the positions the diagnosis
    /// names from the first rank with any.
    pub(super) fn share_losses(&mut self, before: &[[u64; 3]]) {
        let Some(p) = &self.partition else { return };
        let now = self.loss_counts();
        let mine: StepLosses = (0..now.len())
            .map(|a| {
                let [d, l, u] = [0, 1, 2].map(|k| now[a][k] - before[a][k]);
                let (flung, first) = self.work.lost[a];
                ([d, l, u, flung], first, self.work.last_unexpected[a])
            })
            .collect();
        let all: Vec<StepLosses> = (p.all_gather(encode(&mine)).iter())
            .map(|b| decode(b))
            .collect();
        let s = &mut self.state;
        for a in 0..now.len() {
            let sum = |k: usize| all.iter().map(|r| r[a].0[k]).sum::<u64>();
            s.deleted[a] = before[a][0] + sum(0);
            s.leaked[a] = before[a][1] + sum(1);
            s.unexpected[a] = before[a][2] + sum(2);
            let first = all
                .iter()
                .find(|r| r[a].0[3] > 0)
                .map_or([0.0; 3], |r| r[a].1);
            self.work.lost[a] = (sum(3), first);
            if let Some(r) = all.iter().find(|r| r[a].0[2] > 0) {
                self.work.last_unexpected[a] = r[a].2;
            }
        }
    }
}
