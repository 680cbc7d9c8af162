//! `checkpoint.bin`: the whole state of a run, so that `sphdem resume`
//! continues it bit for bit.
//!
//! Layout (little-endian): the magic `SPHDEMCK` (8 bytes), the format
//! version (u32), the payload length (u64), the payload's CRC-32 (u32), then
//! the payload: a [`Checkpoint`] in postcard's encoding.

use super::RunProgress;
use crate::world::SavedState;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// The file's name in the run folder.
pub const FILE: &str = "checkpoint.bin";
const MAGIC: &[u8; 8] = b"SPHDEMCK";
/// Raised whenever the layout of [`Checkpoint`] changes.
pub const VERSION: u32 = 1;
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
    if version != VERSION {
        return Err(format!(
            "checkpoint format version {version}, but this sphdem ({}) reads version {VERSION}: resume it with the sphdem that wrote it",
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
    postcard::from_bytes(payload).map_err(|e| format!("corrupt checkpoint: {e}"))
}
