//! `checkpoint.bin`: the whole state of a run, so that `sphdem resume`
//! continues it bit for bit. A run over several ranks writes one file per
//! rank ([`file`]), each that rank's part, resumed over as many ranks.
//!
//! Layout (little-endian): the magic `SPHDEMCK` (8 bytes), the format
//! version (u32), the payload length (u64), the payload's CRC-32 (u32), then
//! the payload: a [`Checkpoint`] in postcard's encoding.

use super::RunProgress;
use crate::world::{SavedPartition, SavedState};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// The file's name in the run folder.
pub const FILE: &str = "checkpoint.bin";
const MAGIC: &[u8; 8] = b"SPHDEMCK";
/// Raised whenever the layout of [`Checkpoint`] changes; older versions
/// that [`decode`] still reads are converted (`v1`, `v2`, `v3`).
pub const VERSION: u32 = 4;
const HEADER: usize = 8 + 4 + 8 + 4;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The sphdem that wrote it (informative).
    pub sphdem_version: String,
    /// The run's `settings.toml`, byte for byte: the case to rebuild, and
    /// what the folder's copy must still say.
    pub settings: String,
    pub state: SavedState,
    pub run: RunProgress,
    /// Over several ranks: which part of the run this file holds.
    pub part: Option<SavedPartition>,
}

/// The checkpoint file of `rank` (of a run over several ranks; rank 0's is
/// the one file of a single process).
pub fn file(rank: usize) -> String {
    if rank == 0 {
        FILE.to_string()
    } else {
        format!("checkpoint.rank{rank}.bin")
    }
}

/// An encoded checkpoint, ready to write.
pub struct Encoded {
    payload: Vec<u8>,
    crc: u32,
    pub step: u64,
    pub time: f64,
}

impl Encoded {
    pub fn len(&self) -> usize {
        HEADER + self.payload.len()
    }
    pub fn is_empty(&self) -> bool {
        false
    }
}

pub fn encode(c: &Checkpoint) -> Encoded {
    let payload = postcard::to_stdvec(c).expect("a checkpoint serialises");
    let crc = crc32fast::hash(&payload);
    Encoded {
        payload,
        crc,
        step: c.state.step,
        time: c.state.time,
    }
}

/// Writes `path` atomically (temporary file and rename).
pub fn write(path: &Path, e: &Encoded) -> std::io::Result<()> {
    crate::io::write_atomic(path, |w| {
        w.write_all(MAGIC)?;
        w.write_all(&VERSION.to_le_bytes())?;
        w.write_all(&(e.payload.len() as u64).to_le_bytes())?;
        w.write_all(&e.crc.to_le_bytes())?;
        w.write_all(&e.payload)
    })
}

/// Reads and checks a checkpoint; the error says what is wrong with the file.
pub fn read(path: &Path) -> Result<Checkpoint, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    decode(&bytes).map_err(|e| format!("{}: {e}", path.display()))
}

pub fn decode(bytes: &[u8]) -> Result<Checkpoint, String> {
    if bytes.len() < HEADER || &bytes[..8] != MAGIC {
        return Err("not a sphdem checkpoint (no SPHDEMCK header)".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if !(1..=VERSION).contains(&version) {
        return Err(format!(
            "checkpoint format version {version}, but this sphdem ({}) reads versions 1 to {VERSION}: resume it with the sphdem that wrote it",
            env!("CARGO_PKG_VERSION")
        ));
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    let crc = u32::from_le_bytes(bytes[20..24].try_into().expect("4 bytes"));
    let payload = &bytes[HEADER..];
    if payload.len() as u64 != len {
        return Err(format!(
            "truncated or padded checkpoint: the header announces {len} bytes of state, the file holds {}",
            payload.len()
        ));
    }
    if crc32fast::hash(payload) != crc {
        return Err("corrupt checkpoint: the checksum does not match".into());
    }
    let corrupt = |e: postcard::Error| format!("corrupt checkpoint: {e}");
    match version {
        1 => postcard::from_bytes::<v1::Checkpoint>(payload)
            .map(v1::Checkpoint::upgrade)
            .map_err(corrupt),
        2 => postcard::from_bytes::<v2::Checkpoint>(payload)
            .map(v2::Checkpoint::upgrade)
            .map_err(corrupt),
        3 => postcard::from_bytes::<v3::Checkpoint>(payload)
            .map(v3::Checkpoint::upgrade)
            .map_err(corrupt),
        _ => postcard::from_bytes(payload).map_err(corrupt),
    }
}

/// Format version 3, before runs over several ranks: one process's.
mod v3 {
    use crate::run::RunProgress;
    use crate::world::SavedState;
    use serde::Deserialize;

    #[derive(Deserialize)]
    pub struct Checkpoint {
        sphdem_version: String,
        settings: String,
        state: SavedState,
        run: RunProgress,
    }

    impl Checkpoint {
        pub fn upgrade(self) -> super::Checkpoint {
            super::Checkpoint {
                sphdem_version: self.sphdem_version,
                settings: self.settings,
                state: self.state,
                run: self.run,
                part: None,
            }
        }
    }
}

/// Format version 2, before the particles' tracer: read and converted, so
/// that its runs resume (a case of then has no `[[tracer]]`). Version 1
/// (before the entrainment's inertia) has its own conversion, `v1`.
mod v2 {
    use crate::Real;
    use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
    use crate::run::RunProgress;
    use crate::sources::Emitter;
    use crate::world::SavedState;
    use serde::Deserialize;

    #[derive(Deserialize)]
    pub struct Checkpoint {
        sphdem_version: String,
        settings: String,
        state: State,
        run: RunProgress,
    }

    #[derive(Deserialize)]
    struct State {
        time: f64,
        step: u64,
        dt: Real,
        fluid: Vec<Particles>,
        moving_walls: Option<(BoundaryParticles, Vec<[Real; 3]>)>,
        n_boundary: u64,
        deleted: Vec<u64>,
        leaked: Vec<u64>,
        seeded: Vec<u64>,
        unexpected: Vec<u64>,
        initial: Vec<u64>,
        emitters: Vec<(u64, Emitter)>,
        bath_phase: Option<u64>,
        bath_level: Option<Real>,
        level_time: Option<f64>,
        dem_substeps: u64,
        pair_count: u64,
    }

    #[derive(Deserialize)]
    struct Particles {
        pos: Vec3s,
        vel: Vec3s,
        acc: Vec<[Real; 3]>,
        density: Vec<Real>,
        drho: Vec<Real>,
        pressure: Vec<Real>,
        inv_density: Vec<Real>,
        pressure_term: Vec<Real>,
        normal: Vec<[Real; 3]>,
        surface: Vec<u8>,
        inertia: Vec<Real>,
    }

    impl Checkpoint {
        /// Every phase without a tracer, as every case of version 2 was.
        pub fn upgrade(self) -> super::Checkpoint {
            let s = self.state;
            let fluid = s
                .fluid
                .into_iter()
                .map(|p| PhaseParticles {
                    added_mass: vec![0.0; p.pos.len()],
                    pos: p.pos,
                    vel: p.vel,
                    acc: p.acc,
                    density: p.density,
                    drho: p.drho,
                    pressure: p.pressure,
                    inv_density: p.inv_density,
                    pressure_term: p.pressure_term,
                    normal: p.normal,
                    curvature_area: Vec::new(),
                    surface: p.surface,
                    inertia: p.inertia,
                    tracer: None,
                })
                .collect();
            super::Checkpoint {
                sphdem_version: self.sphdem_version,
                settings: self.settings,
                run: self.run,
                state: SavedState {
                    time: s.time,
                    step: s.step,
                    dt: s.dt,
                    fluid,
                    moving_walls: s.moving_walls,
                    n_boundary: s.n_boundary,
                    deleted: s.deleted,
                    leaked: s.leaked,
                    seeded: s.seeded,
                    unexpected: s.unexpected,
                    initial: s.initial,
                    emitters: s.emitters,
                    bath_phase: s.bath_phase,
                    bath_level: s.bath_level,
                    level_time: s.level_time,
                    dem_substeps: s.dem_substeps,
                    pair_count: s.pair_count,
                },
                part: None,
            }
        }
    }
}

/// Format version 1, before the particles' inertia (a free jet's entrained
/// gas) and the count of liquid lost other than over an open top joined
/// the state: read and converted, so that its runs resume (without a
/// tracer, which no case of then had).
mod v1 {
    use crate::Real;
    use crate::particles::{PhaseParticles, Vec3s};
    use crate::run::RunProgress;
    use crate::sources::Emitter;
    use crate::world::SavedState;
    use serde::Deserialize;

    #[derive(Deserialize)]
    pub struct Checkpoint {
        sphdem_version: String,
        settings: String,
        state: State,
        run: RunProgress,
    }

    #[derive(Deserialize)]
    struct State {
        time: f64,
        step: u64,
        dt: Real,
        fluid: Vec<Particles>,
        moving_walls: Option<(crate::particles::BoundaryParticles, Vec<[Real; 3]>)>,
        n_boundary: u64,
        deleted: Vec<u64>,
        leaked: Vec<u64>,
        seeded: Vec<u64>,
        initial: Vec<u64>,
        emitters: Vec<(u64, Emitter)>,
        bath_phase: Option<u64>,
        bath_level: Option<Real>,
        level_time: Option<f64>,
        dem_substeps: u64,
        pair_count: u64,
    }

    #[derive(Deserialize)]
    struct Particles {
        pos: Vec3s,
        vel: Vec3s,
        acc: Vec<[Real; 3]>,
        density: Vec<Real>,
        drho: Vec<Real>,
        pressure: Vec<Real>,
        inv_density: Vec<Real>,
        pressure_term: Vec<Real>,
        normal: Vec<[Real; 3]>,
        surface: Vec<u8>,
    }

    impl Checkpoint {
        /// Every particle at its own inertia (version 1 had no entrainment);
        /// the liquid lost before the checkpoint is not known, so the
        /// resumed run counts it from there, as version 1 did.
        pub fn upgrade(self) -> super::Checkpoint {
            let s = self.state;
            let phases = s.fluid.len();
            let fluid = s
                .fluid
                .into_iter()
                .map(|p| PhaseParticles {
                    inertia: vec![1.0; p.pos.len()],
                    added_mass: vec![0.0; p.pos.len()],
                    pos: p.pos,
                    vel: p.vel,
                    acc: p.acc,
                    density: p.density,
                    drho: p.drho,
                    pressure: p.pressure,
                    inv_density: p.inv_density,
                    pressure_term: p.pressure_term,
                    normal: p.normal,
                    curvature_area: Vec::new(),
                    surface: p.surface,
                    tracer: None,
                })
                .collect();
            super::Checkpoint {
                sphdem_version: self.sphdem_version,
                settings: self.settings,
                run: self.run,
                state: SavedState {
                    time: s.time,
                    step: s.step,
                    dt: s.dt,
                    fluid,
                    moving_walls: s.moving_walls,
                    n_boundary: s.n_boundary,
                    deleted: s.deleted,
                    leaked: s.leaked,
                    seeded: s.seeded,
                    unexpected: vec![0; phases],
                    initial: s.initial,
                    emitters: s.emitters,
                    bath_phase: s.bath_phase,
                    bath_level: s.bath_level,
                    level_time: s.level_time,
                    dem_substeps: s.dem_substeps,
                    pair_count: s.pair_count,
                },
                part: None,
            }
        }
    }
}
