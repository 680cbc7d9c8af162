//! Output files: CSV snapshots, VTU and its .pvd series, legacy VTK. Every file is
//! written to a temporary name and renamed, so a reader never sees half a file.

use crate::Real;
use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use rayon::prelude::*;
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
}

impl Field {
    pub const ALL: [Field; 5] = [
        Field::Velocity,
        Field::Acceleration,
        Field::Density,
        Field::Pressure,
        Field::Surface,
    ];
    /// The array name in VTU and VTK files.
    pub fn name(self) -> &'static str {
        match self {
            Field::Velocity => "velocity",
            Field::Acceleration => "acceleration",
            Field::Density => "density",
            Field::Pressure => "pressure",
            Field::Surface => "surface",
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

/// The CSV header: x,y,z and the selected among velocity, density and
/// pressure (the columns a restart reads, and the pressure).
pub fn csv_header(fields: &[Field]) -> String {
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
        writeln!(w, "{}", csv_header(fields))?;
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
/// float32 fields, the selected among velocity, acceleration, density,
/// pressure, surface.
pub fn write_phase_vtk(
    path: &Path,
    title: &str,
    p: &PhaseParticles,
    fields: &[Field],
) -> io::Result<()> {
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
        write!(w, "\nPOINT_DATA {n}\n")?;
        for f in Field::ALL.into_iter().filter(|f| fields.contains(f)) {
            match f {
                Field::Velocity => {
                    writeln!(w, "VECTORS velocity float")?;
                    f32s(w, &mut (0..n).flat_map(|i| p.vel.get(i)))?;
                }
                Field::Acceleration => {
                    writeln!(w, "VECTORS acceleration float")?;
                    f32s(w, &mut (0..n).flat_map(|i| p.acc[i]))?;
                }
                Field::Density | Field::Pressure | Field::Surface => {
                    writeln!(w, "SCALARS {} float 1\nLOOKUP_TABLE default", f.name())?;
                    match f {
                        Field::Density => f32s(w, &mut p.density.iter().copied())?,
                        Field::Pressure => f32s(w, &mut p.pressure.iter().copied())?,
                        _ => f32s(w, &mut p.surface.iter().map(|&s| s as Real))?,
                    }
                }
            }
        }
        Ok(())
    })
}

/// The source of one array of a VTU file.
enum Data<'a> {
    Vec3s(&'a Vec3s),
    Rows(&'a [[Real; 3]]),
    Reals(&'a [Real]),
    Bytes(&'a [u8]),
    /// Vertex cells of n points: connectivity 0..n, offsets 1..=n, types 1.
    Connectivity(usize),
    Offsets(usize),
    VertexTypes(usize),
}

impl Data<'_> {
    fn vtk_type(&self) -> &'static str {
        match self {
            Data::Vec3s(_) | Data::Rows(_) | Data::Reals(_) => "Float64",
            Data::Connectivity(_) | Data::Offsets(_) => "Int64",
            Data::Bytes(_) | Data::VertexTypes(_) => "UInt8",
        }
    }
    fn components(&self) -> usize {
        match self {
            Data::Vec3s(_) | Data::Rows(_) => 3,
            _ => 1,
        }
    }
    fn byte_len(&self) -> usize {
        match self {
            Data::Vec3s(v) => 24 * v.len(),
            Data::Rows(r) => 24 * r.len(),
            Data::Reals(r) => 8 * r.len(),
            Data::Bytes(b) => b.len(),
            Data::Connectivity(n) | Data::Offsets(n) => 8 * n,
            Data::VertexTypes(n) => *n,
        }
    }
    fn write(&self, w: &mut impl Write) -> io::Result<()> {
        match self {
            Data::Vec3s(v) => (0..v.len())
                .flat_map(|i| v.get(i))
                .try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::Rows(r) => r
                .iter()
                .flatten()
                .try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::Reals(r) => r.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Data::Bytes(b) => w.write_all(b),
            Data::Connectivity(n) => (0..*n as i64).try_for_each(|i| w.write_all(&i.to_le_bytes())),
            Data::Offsets(n) => (1..=*n as i64).try_for_each(|i| w.write_all(&i.to_le_bytes())),
            Data::VertexTypes(n) => (0..*n).try_for_each(|_| w.write_all(&[1])),
        }
    }
}

/// XML VTK unstructured grid of vertex cells, every array raw little-endian
/// in the appended block, each behind its UInt64 byte count. Reals are
/// Float64: the file holds the state bit for bit.
fn write_vtu(path: &Path, points: &Vec3s, point_data: &[(&str, Data)]) -> io::Result<()> {
    let n = points.len();
    let cells = [
        ("connectivity", Data::Connectivity(n)),
        ("offsets", Data::Offsets(n)),
        ("types", Data::VertexTypes(n)),
    ];
    let points = [("Points", Data::Vec3s(points))];
    let mut offset = 0;
    let mut header = String::new();
    let mut section = |tag: &str, arrays: &[(&str, Data)]| {
        header.push_str(&format!("      <{tag}>\n"));
        for (name, data) in arrays {
            let comps = match data.components() {
                1 => String::new(),
                c => format!(" NumberOfComponents=\"{c}\""),
            };
            header.push_str(&format!(
                "        <DataArray type=\"{}\" Name=\"{name}\"{comps} format=\"appended\" offset=\"{offset}\"/>\n",
                data.vtk_type()
            ));
            offset += 8 + data.byte_len();
        }
        header.push_str(&format!("      </{tag}>\n"));
    };
    section("PointData", point_data);
    section("Points", &points);
    section("Cells", &cells);
    write_atomic(path, |w| {
        write!(
            w,
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n\
             \x20 <UnstructuredGrid>\n\
             \x20   <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n\
             {header}\
             \x20   </Piece>\n\
             \x20 </UnstructuredGrid>\n\
             \x20 <AppendedData encoding=\"raw\">\n_"
        )?;
        for (_, data) in point_data.iter().chain(&points).chain(&cells) {
            w.write_all(&(data.byte_len() as u64).to_le_bytes())?;
            data.write(w)?;
        }
        w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    })
}

/// One phase as VTU: the selected fields as point data.
pub fn write_phase_vtu(path: &Path, p: &PhaseParticles, fields: &[Field]) -> io::Result<()> {
    let arrays: Vec<(&str, Data)> = Field::ALL
        .into_iter()
        .filter(|f| fields.contains(f))
        .map(|f| {
            let data = match f {
                Field::Velocity => Data::Vec3s(&p.vel),
                Field::Acceleration => Data::Rows(&p.acc),
                Field::Density => Data::Reals(&p.density),
                Field::Pressure => Data::Reals(&p.pressure),
                Field::Surface => Data::Bytes(&p.surface),
            };
            (f.name(), data)
        })
        .collect();
    write_vtu(path, &p.pos, &arrays)
}

/// The wall particles as VTU: positions only.
pub fn write_boundary_vtu(path: &Path, b: &BoundaryParticles) -> io::Result<()> {
    write_vtu(path, &b.pos, &[])
}

/// A ParaView collection: one `DataSet` per (time, file), files relative
/// to the collection's folder.
pub fn write_pvd(path: &Path, datasets: &[(Real, String)]) -> io::Result<()> {
    write_atomic(path, |w| {
        w.write_all(
            b"<?xml version=\"1.0\"?>\n\
              <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
              \x20 <Collection>\n",
        )?;
        for (time, file) in datasets {
            writeln!(
                w,
                "    <DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{file}\"/>"
            )?;
        }
        w.write_all(b"  </Collection>\n</VTKFile>\n")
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
