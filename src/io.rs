//! Output files: CSV snapshots, legacy VTK, diagnostics. Every file is
//! written to a temporary name and renamed, so a reader never sees half a file.

use crate::Real;
use crate::particles::{BoundaryParticles, PhaseParticles};
use rayon::prelude::*;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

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

pub const CSV_HEADER: &str = "x,y,z,vx,vy,vz,density,pressure";

/// One phase as CSV; numbers in the shortest form that reads back to the
/// same f64 (ryu). Rows are formatted in parallel, a bounded batch at a
/// time, and written in order.
pub fn write_phase_csv(path: &Path, p: &PhaseParticles) -> io::Result<()> {
    // A batch of about 5 MB of text: enough chunks for the threads, little
    // memory next to the particles'.
    const ROWS: usize = 4096;
    const BATCH: usize = 8 * ROWS;
    let format_rows = |start: usize, end: usize| {
        let mut s = String::with_capacity((end - start) * 160);
        let mut buf = ryu::Buffer::new();
        for i in start..end {
            let (x, v) = (p.pos.get(i), p.vel.get(i));
            let row = [
                x[0],
                x[1],
                x[2],
                v[0],
                v[1],
                v[2],
                p.density[i],
                p.pressure[i],
            ];
            for (k, value) in row.into_iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                s.push_str(buf.format(value));
            }
            s.push('\n');
        }
        s
    };
    write_atomic(path, |w| {
        writeln!(w, "{CSV_HEADER}")?;
        let n = p.len();
        for batch in (0..n).step_by(BATCH) {
            let end = (batch + BATCH).min(n);
            let parts: Vec<String> = (batch..end)
                .step_by(ROWS)
                .collect::<Vec<_>>()
                .into_par_iter()
                .map(|s| format_rows(s, (s + ROWS).min(end)))
                .collect();
            for part in parts {
                w.write_all(part.as_bytes())?;
            }
        }
        Ok(())
    })
}

pub fn write_boundary_csv(path: &Path, b: &BoundaryParticles) -> io::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "x,y,z")?;
        for i in 0..b.len() {
            let x = b.pos.get(i);
            writeln!(w, "{},{},{}", x[0], x[1], x[2])?;
        }
        Ok(())
    })
}

/// Legacy VTK (3.0) binary polydata: one vertex per particle, big-endian
/// float32 fields velocity, acceleration, density, pressure, surface.
pub fn write_phase_vtk(path: &Path, title: &str, p: &PhaseParticles) -> io::Result<()> {
    let n = p.len();
    write_atomic(path, |w| {
        write!(
            w,
            "# vtk DataFile Version 3.0\n{title}\nBINARY\nDATASET POLYDATA\nPOINTS {n} float\n"
        )?;
        let f32s =
            |w: &mut BufWriter<File>, vals: &mut dyn Iterator<Item = Real>| -> io::Result<()> {
                for v in vals {
                    w.write_all(&(v as f32).to_be_bytes())?;
                }
                w.write_all(b"\n")
            };
        f32s(w, &mut (0..n).flat_map(|i| p.pos.get(i)))?;
        writeln!(w, "VERTICES {n} {}", 2 * n)?;
        for i in 0..n {
            w.write_all(&1i32.to_be_bytes())?;
            w.write_all(&(i as i32).to_be_bytes())?;
        }
        write!(w, "\nPOINT_DATA {n}\nVECTORS velocity float\n")?;
        f32s(w, &mut (0..n).flat_map(|i| p.vel.get(i)))?;
        writeln!(w, "VECTORS acceleration float")?;
        f32s(w, &mut (0..n).flat_map(|i| p.acc[i]))?;
        writeln!(w, "SCALARS density float 1\nLOOKUP_TABLE default")?;
        f32s(w, &mut p.density.iter().copied())?;
        writeln!(w, "SCALARS pressure float 1\nLOOKUP_TABLE default")?;
        f32s(w, &mut p.pressure.iter().copied())?;
        writeln!(w, "SCALARS surface float 1\nLOOKUP_TABLE default")?;
        f32s(w, &mut p.surface.iter().map(|&s| s as Real))
    })
}

/// One particle read from a CSV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleRow {
    pub pos: [Real; 3],
    /// Zero when the file has no vx, vy, vz columns.
    pub vel: [Real; 3],
    pub density: Option<Real>,
}

/// Reads a particle CSV written by sphdem: positions, and velocities and
/// density when the columns are present. Errors name the file and line.
/// The file is streamed: a bath of a million particles is never held as text.
pub fn read_particle_csv(path: &Path) -> Result<Vec<ParticleRow>, String> {
    use std::io::BufRead;
    let file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = io::BufReader::with_capacity(1 << 20, file)
        .lines()
        .enumerate()
        .map(|(ln, line)| {
            line.map(|l| (ln, l))
                .map_err(|e| format!("{}:{}: {e}", path.display(), ln + 1))
        });
    let (_, header) = lines.next().transpose()?.ok_or_else(|| {
        format!(
            "{}:1: empty file, expected a header x,y,z,...",
            path.display()
        )
    })?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| cols.iter().position(|c| *c == name);
    let (Some(ix), Some(iy), Some(iz)) = (col("x"), col("y"), col("z")) else {
        return Err(format!(
            "{}:1: the header must name the columns x, y and z",
            path.display()
        ));
    };
    let vel = match (col("vx"), col("vy"), col("vz")) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    let rho = col("density");
    let mut out = Vec::new();
    for item in lines {
        let (ln, line) = item?;
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != cols.len() {
            return Err(format!(
                "{}:{}: {} fields, the header has {}",
                path.display(),
                ln + 1,
                fields.len(),
                cols.len()
            ));
        }
        let num = |k: usize| -> Result<Real, String> {
            fields[k]
                .parse::<Real>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{}:{}: column `{}`: `{}` is not a finite number",
                        path.display(),
                        ln + 1,
                        cols[k],
                        fields[k]
                    )
                })
        };
        let p = [num(ix)?, num(iy)?, num(iz)?];
        let v = match vel {
            Some([a, b, c]) => [num(a)?, num(b)?, num(c)?],
            None => [0.0; 3],
        };
        let density = rho.map(num).transpose()?;
        if density.is_some_and(|d| d <= 0.0) {
            return Err(format!(
                "{}:{}: column `density`: must be positive",
                path.display(),
                ln + 1
            ));
        }
        out.push(ParticleRow {
            pos: p,
            vel: v,
            density,
        });
    }
    Ok(out)
}
