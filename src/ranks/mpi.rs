//! MPI ranks (the `mpi` cargo feature): Open MPI through rsmpi. The
//! exchange is MPI_Alltoall of the message sizes, then MPI_Alltoallv of
//! the bytes.

use super::Ranks;
use mpi::Count;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Universe;
use mpi::traits::*;

/// This process's rank in MPI_COMM_WORLD; MPI is finalised when it drops.
pub struct MpiRanks {
    universe: Universe,
    rank: usize,
    size: usize,
}

impl MpiRanks {
    /// Starts MPI (once per process): only the main thread calls it, the
    /// threads of a rank (rayon) never do. None where it cannot start.
    pub fn init() -> Option<Self> {
        let (universe, _) = mpi::initialize_with_threading(mpi::Threading::Funneled)?;
        let world = universe.world();
        Some(Self {
            rank: world.rank() as usize,
            size: world.size() as usize,
            universe,
        })
    }
}

/// Where each message starts in the concatenated buffer.
fn offsets(counts: &[Count]) -> Vec<Count> {
    counts
        .iter()
        .scan(0, |at, &c| {
            let start = *at;
            *at += c;
            Some(start)
        })
        .collect()
}

impl Ranks for MpiRanks {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.size
    }
    fn exchange(&self, send: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let world = self.universe.world();
        let counts: Vec<Count> = (send.iter())
            .map(|m| Count::try_from(m.len()).expect("a message under 2 GiB"))
            .collect();
        let mut received = vec![0 as Count; self.size];
        world.all_to_all_into(&counts[..], &mut received[..]);
        // Buffers of a byte more than they carry: an empty Vec's pointer is
        // 1, which Open MPI takes for MPI_IN_PLACE.
        let mut flat = send.concat();
        let out_len = flat.len();
        flat.push(0);
        let in_len = received.iter().map(|&c| c as usize).sum::<usize>();
        let mut buffer = vec![0u8; in_len + 1];
        let (out_at, in_at) = (offsets(&counts), offsets(&received));
        {
            let outgoing = Partition::new(&flat[..out_len], &counts[..], &out_at[..]);
            let mut incoming = PartitionMut::new(&mut buffer[..in_len], &received[..], &in_at[..]);
            world.all_to_all_varcount_into(&outgoing, &mut incoming);
        }
        split(&buffer, &in_at, &received)
    }

    fn all_gather(&self, bytes: Vec<u8>) -> Vec<Vec<u8>> {
        let world = self.universe.world();
        let mine = Count::try_from(bytes.len()).expect("a message under 2 GiB");
        let mut counts = vec![0 as Count; self.size];
        world.all_gather_into(&mine, &mut counts[..]);
        let at = offsets(&counts);
        // As in `exchange`: no buffer at address 1 (MPI_IN_PLACE).
        let in_len = counts.iter().map(|&c| c as usize).sum::<usize>();
        let mut buffer = vec![0u8; in_len + 1];
        let mut bytes = bytes;
        bytes.push(0);
        {
            let mut incoming = PartitionMut::new(&mut buffer[..in_len], &counts[..], &at[..]);
            world.all_gather_varcount_into(&bytes[..mine as usize], &mut incoming);
        }
        split(&buffer, &at, &counts)
    }
}

/// The messages at `at`, `counts` bytes each, of a received buffer.
fn split(buffer: &[u8], at: &[Count], counts: &[Count]) -> Vec<Vec<u8>> {
    (at.iter().zip(counts))
        .map(|(&at, &n)| buffer[at as usize..(at + n) as usize].to_vec())
        .collect()
}
