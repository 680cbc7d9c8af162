//! The subcommands of the `sphdem` binary, one file each: their arguments
//! and what they print. The work is the library's.

pub mod bench;
pub mod check;
pub mod init;
pub mod render;
pub mod run;
pub mod validate;

use sphdem::case::{self, ConfigError, Override};
use sphdem::ranks::{self, Ranks, Solo};
use std::path::Path;

/// How a command failed, and so its exit code.
pub enum Failure {
    /// Bad input: case file, `--set`, command line, output folder (exit 2).
    BadInput(String),
    /// `validate --strict`: the report is written, a check failed (exit 4).
    ChecksFailed(String),
    /// The simulation became unstable (exit 3).
    Unstable(String),
    /// Anything else, e.g. I/O (exit 1).
    Other(String),
    /// Stopped by SIGINT or SIGTERM with a checkpoint (exit 130).
    Interrupted(String),
}

impl From<ConfigError> for Failure {
    fn from(e: ConfigError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

/// The most worker threads a core may get.
const THREADS_PER_CORE: usize = 16;

/// `--threads N`: the global worker pool (default: all cores).
pub fn set_threads(threads: Option<usize>) -> Result<(), Failure> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(Failure::BadInput("--threads must be at least 1".into()));
        }
        // Far more threads than cores only stalls while they are spawned.
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        if n > THREADS_PER_CORE * cores {
            return Err(Failure::BadInput(format!(
                "--threads {n}: this machine has {cores} cores; more than {THREADS_PER_CORE} threads a core ({}) is refused",
                THREADS_PER_CORE * cores
            )));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| Failure::Other(e.to_string()))?;
    }
    Ok(())
}

/// `--set KEY=VALUE` arguments as overrides.
pub fn overrides(set: &[String]) -> Result<Vec<Override>, Failure> {
    Ok(set
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?)
}

/// Refuses a case that will not fit in this machine's free memory, before
/// anything is allocated, unless `unchecked` (`--no-memory-check`).
pub fn check_size(path: &Path, case: &case::Case, unchecked: bool) -> Result<(), Failure> {
    use sphdem::world::size;
    if unchecked {
        return Ok(());
    }
    match size::available_memory() {
        Some(free) => size::check_fits(&size::estimate(case), free)
            .map_err(|m| Failure::BadInput(format!("{}: {m}", path.display()))),
        None => Ok(()),
    }
}

/// A case file with its overrides.
pub fn load(path: &Path, set: &[String]) -> Result<case::Case, Failure> {
    Ok(case::load(path, &overrides(set)?)?)
}

/// Rank 0 warns when the ranks' threads exceed the machine's cores.
pub fn warn_oversubscribed(ranks: &dyn Ranks) {
    // The machine's cores: a launcher that binds each rank to a core
    // narrows what the process itself may use.
    let cores = unsafe { libc::sysconf(libc::_SC_NPROCESSORS_ONLN) }.max(1) as usize;
    let threads = rayon::current_num_threads();
    if ranks.size() > 1 && threads * ranks.size() > cores && ranks.rank() == 0 {
        let fit = cores / ranks.size();
        let advice = if fit >= 1 && fit < threads {
            format!("give --threads {fit}")
        } else {
            "start fewer ranks".to_string()
        };
        eprintln!(
            "warning: {} ranks x {threads} threads exceed this machine's {cores} cores: {advice}",
            ranks.size()
        );
    }
}

/// The ranks this process is one of: MPI's under an MPI launcher (with the
/// `mpi` feature), else one process. A build without the feature refuses
/// to run the case once per rank.
pub fn launched() -> Result<Box<dyn Ranks>, Failure> {
    let Some(n) = ranks::launched_ranks() else {
        return Ok(Box::new(Solo));
    };
    #[cfg(feature = "mpi")]
    {
        match ranks::mpi::MpiRanks::init() {
            Some(r) => Ok(Box::new(r)),
            None => Err(Failure::Other(format!(
                "started as one of {n} MPI ranks, but MPI did not initialise"
            ))),
        }
    }
    #[cfg(not(feature = "mpi"))]
    Err(Failure::BadInput(format!(
        "started as one of {n} MPI ranks, but this sphdem was built without MPI: build it with `cargo build --release --features mpi` (README, \"Over several processes\")"
    )))
}
