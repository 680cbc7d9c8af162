//! Particle CSV files: one phase's snapshot, the walls, and the rows an
//! `[[initial]]` table reads back. Numbers are written in the shortest form
//! that reads back to the same f64 (ryu).

use super::{Field, write_atomic};
use crate::Real;
use crate::particles::{BoundaryParticles, PhaseParticles};
use rayon::prelude::*;
use std::fs::File;
use std::io::{self, Write};
use std::path::Path;

/// The CSV header: x,y,z and the selected among velocity, density and
/// pressure (the columns a restart reads, and the pressure), and the
/// tracer where the phase carries one.
pub fn csv_header(fields: &[Field], tracer: bool) -> String {
    let mut h = String::from("x,y,z");
    for (f, cols) in [
        (Field::Velocity, ",vx,vy,vz"),
        (Field::Density, ",density"),
        (Field::Pressure, ",pressure"),
    ] {
        if fields.contains(&f) {
            h.push_str(cols);
        }
    }
    if tracer && fields.contains(&Field::Tracer) {
        h.push_str(",tracer");
    }
    h
}

/// One phase as CSV (columns: `csv_header`); numbers in the shortest form
/// that reads back to the same f64 (ryu). Rows are formatted in parallel,
/// a bounded batch at a time, and written in order.
pub fn write_phase_csv(path: &Path, p: &PhaseParticles, fields: &[Field]) -> io::Result<()> {
    // A batch of about 5 MB of text: enough chunks for the threads, little
    // memory next to the particles'.
    const ROWS: usize = 4096;
    const BATCH: usize = 8 * ROWS;
    let [vel, rho, pressure] =
        [Field::Velocity, Field::Density, Field::Pressure].map(|f| fields.contains(&f));
    let tracer = p
        .tracer
        .as_ref()
        .filter(|_| fields.contains(&Field::Tracer));
    let format_rows = |start: usize, end: usize| {
        let mut s = String::with_capacity((end - start) * 160);
        let mut buf = ryu::Buffer::new();
        let mut row = Vec::with_capacity(8);
        for i in start..end {
            row.clear();
            row.extend(p.pos.get(i));
            if vel {
                row.extend(p.vel.get(i));
            }
            if rho {
                row.push(p.density[i]);
            }
            if pressure {
                row.push(p.pressure[i]);
            }
            if let Some(t) = tracer {
                row.push(t[i]);
            }
            for (k, value) in row.iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                s.push_str(buf.format(*value));
            }
            s.push('\n');
        }
        s
    };
    write_atomic(path, |w| {
        writeln!(w, "{}", csv_header(fields, tracer.is_some()))?;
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

/// One particle read from a CSV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleRow {
    pub pos: [Real; 3],
    /// Zero when the file has no vx, vy, vz columns.
    pub vel: [Real; 3],
    pub density: Option<Real>,
    pub pressure: Option<Real>,
}

/// Writes `rows` as a particle CSV that `read_particle_csv` reads back to
/// the same rows: x, y, z, vx, vy, vz, and the density when every row has one.
pub fn write_rows_csv(path: &Path, rows: &[ParticleRow]) -> io::Result<()> {
    let density = rows.iter().all(|r| r.density.is_some());
    write_atomic(path, |w| {
        writeln!(w, "x,y,z,vx,vy,vz{}", if density { ",density" } else { "" })?;
        let mut buf = ryu::Buffer::new();
        for r in rows {
            let values = r
                .pos
                .iter()
                .chain(&r.vel)
                .chain(r.density.iter().take(density as usize));
            for (k, v) in values.enumerate() {
                if k > 0 {
                    w.write_all(b",")?;
                }
                w.write_all(buf.format(*v).as_bytes())?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    })
}

/// The longest CSV line read: a file without newlines (binary, or a device
/// such as /dev/zero) is refused, not read whole into memory.
const MAX_LINE: usize = 1 << 16;

/// `BufRead::lines` with lines of at most `MAX_LINE` bytes.
fn bounded_lines(mut r: impl io::BufRead) -> impl Iterator<Item = io::Result<String>> {
    let mut buf = Vec::new();
    std::iter::from_fn(move || {
        use std::io::{BufRead, Read};
        buf.clear();
        let invalid = |m: String| Some(Err(io::Error::new(io::ErrorKind::InvalidData, m)));
        match r
            .by_ref()
            .take(MAX_LINE as u64 + 1)
            .read_until(b'\n', &mut buf)
        {
            Ok(0) => return None,
            Err(e) => return Some(Err(e)),
            Ok(_) => {}
        }
        if buf.last() == Some(&b'\n') {
            buf.pop();
            if buf.last() == Some(&b'\r') {
                buf.pop();
            }
        } else if buf.len() > MAX_LINE {
            return invalid(format!(
                "a line longer than {MAX_LINE} bytes: not a particle CSV"
            ));
        }
        match String::from_utf8(std::mem::take(&mut buf)) {
            Ok(line) => Some(Ok(line)),
            Err(_) => invalid("not valid UTF-8".into()),
        }
    })
}

/// Reads a particle CSV written by sphdem: positions, and velocities and
/// density when the columns are present. Errors name the file and line.
/// The file is streamed: a bath of a million particles is never held as text.
pub fn read_particle_csv(path: &Path) -> Result<Vec<ParticleRow>, String> {
    let file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = bounded_lines(io::BufReader::with_capacity(1 << 20, file))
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
    // Spreadsheets may start the file with a byte-order mark.
    let header = header.strip_prefix('\u{feff}').unwrap_or(&header);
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
    let pressure = col("pressure");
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
            pressure: pressure.map(num).transpose()?,
        });
    }
    Ok(out)
}
