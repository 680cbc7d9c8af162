//! The processes of a run over several ranks (issue 18), behind one small
//! trait so that the world's decomposition code does not know the
//! transport: [`Solo`] (one process), [`threads`] (ranks as threads of one
//! process, for the tests and for runs without MPI), and MPI itself behind
//! the `mpi` cargo feature (`mpi.rs`).
//!
//! Everything is built on one collective, [`Ranks::exchange`] (every rank
//! sends a message to every rank), so a transport needs one operation.
//! Reductions gather every rank's value and fold them in rank order
//! (`crate::world`'s partition): the same bits on every rank, whatever the
//! transport.

#[cfg(feature = "mpi")]
pub mod mpi;
pub mod threads;

/// One rank's view of the ranks of a run.
pub trait Ranks: Send + Sync {
    fn rank(&self) -> usize;
    fn size(&self) -> usize;
    /// Sends `send[r]` to rank r (one message per rank, itself included,
    /// possibly empty) and returns the message each rank sent to this one,
    /// in rank order. Every rank calls it, in the same sequence.
    fn exchange(&self, send: Vec<Vec<u8>>) -> Vec<Vec<u8>>;
    /// Every rank's `bytes`, in rank order, on every rank: the reductions'
    /// collective (a transport may do better than an exchange of copies,
    /// MPI's Allgatherv).
    fn all_gather(&self, bytes: Vec<u8>) -> Vec<Vec<u8>> {
        self.exchange(vec![bytes; self.size()])
    }
}

/// A run on one process: every collective returns what it was given.
pub struct Solo;

impl Ranks for Solo {
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
    fn exchange(&self, send: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        send
    }
}

/// Whether this process was started by an MPI launcher with more than one
/// rank (Open MPI, MPICH and Slurm's variables): a build without the `mpi`
/// feature must not run the same case N times over.
pub fn launched_ranks() -> Option<usize> {
    [
        "OMPI_COMM_WORLD_SIZE",
        "PMI_SIZE",
        "PMIX_SIZE",
        "SLURM_NTASKS",
    ]
    .iter()
    .find_map(|v| std::env::var(v).ok()?.parse::<usize>().ok())
    .filter(|&n| n > 1)
}
