//! File formats: CSV (particles, read and written), VTU with its `.pvd`
//! series, legacy VTK. Every file is written to a temporary name and
//! renamed, so a reader never sees half a file.

mod csv;
mod vtk;
mod vtu;

pub use csv::{
    ParticleRow, csv_header, read_particle_csv, write_boundary_csv, write_phase_csv, write_rows_csv,
};
pub use vtk::write_phase_vtk;
pub use vtu::{write_boundary_vtu, write_phase_pvtu, write_phase_vtu, write_pvd};

use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A snapshot file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// XML VTK unstructured grid with a `.pvd` time series per phase.
    Vtu,
    Csv,
    /// Legacy VTK 3.0 binary polydata.
    Vtk,
}

impl Format {
    /// The name in `output.format`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Vtu => "vtu",
            Format::Csv => "csv",
            Format::Vtk => "vtk",
        }
    }
}

/// A per-particle field of the snapshots (positions are always written).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Field {
    Velocity,
    Acceleration,
    Density,
    Pressure,
    Surface,
    /// The passive tracer, written for the phases that carry one.
    Tracer,
}

impl Field {
    pub const ALL: [Field; 6] = [
        Field::Velocity,
        Field::Acceleration,
        Field::Density,
        Field::Pressure,
        Field::Surface,
        Field::Tracer,
    ];
    /// The array name in VTU and VTK files.
    pub fn name(self) -> &'static str {
        match self {
            Field::Velocity => "velocity",
            Field::Acceleration => "acceleration",
            Field::Density => "density",
            Field::Pressure => "pressure",
            Field::Surface => "surface",
            Field::Tracer => "tracer",
        }
    }
}

/// Writes `path` through `path.tmp` + rename.
pub fn write_atomic(
    path: &Path,
    f: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> io::Result<()> {
    let tmp = tmp_name(path);
    let result = (|| {
        let mut w = BufWriter::with_capacity(1 << 20, File::create(&tmp)?);
        f(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_data()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| io::Error::new(e.kind(), format!("{}: {e}", path.display())))
}

fn tmp_name(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}
