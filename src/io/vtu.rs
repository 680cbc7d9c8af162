//! XML VTK unstructured grids (`.vtu`) and the ParaView collection
//! (`.pvd`) that makes a time series of them.

use super::{Field, write_atomic};
use crate::Real;
use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use std::io::{self, Write};
use std::path::Path;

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
    write_vtu(path, &p.pos, &point_data(p, fields))
}

/// The point data arrays of `fields` that `p` carries, in [`Field::ALL`]'s
/// order.
fn point_data<'a>(p: &'a PhaseParticles, fields: &[Field]) -> Vec<(&'static str, Data<'a>)> {
    Field::ALL
        .into_iter()
        .filter(|f| fields.contains(f))
        .filter_map(|f| {
            let data = match f {
                Field::Velocity => Data::Vec3s(&p.vel),
                Field::Acceleration => Data::Rows(&p.acc),
                Field::Density => Data::Reals(&p.density),
                Field::Pressure => Data::Reals(&p.pressure),
                Field::Surface => Data::Bytes(&p.surface),
                Field::Tracer => Data::Reals(p.tracer.as_ref()?),
            };
            Some((f.name(), data))
        })
        .collect()
}

/// The parallel VTU of one phase's snapshot written as pieces, one a rank
/// (`pieces`, file names relative to its folder), each of the point data
/// `like` carries (any rank's particles: the arrays do not depend on how
/// many).
pub fn write_phase_pvtu(
    path: &Path,
    like: &PhaseParticles,
    fields: &[Field],
    pieces: &[String],
) -> io::Result<()> {
    write_atomic(path, |w| {
        w.write_all(
            b"<?xml version=\"1.0\"?>\n\
              <VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n\
              \x20 <PUnstructuredGrid GhostLevel=\"0\">\n\
              \x20   <PPointData>\n",
        )?;
        for (name, data) in point_data(like, fields) {
            let comps = match data.components() {
                1 => String::new(),
                c => format!(" NumberOfComponents=\"{c}\""),
            };
            writeln!(
                w,
                "      <PDataArray type=\"{}\" Name=\"{name}\"{comps}/>",
                data.vtk_type()
            )?;
        }
        w.write_all(
            b"    </PPointData>\n\
              \x20   <PPoints>\n\
              \x20     <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n\
              \x20   </PPoints>\n",
        )?;
        for piece in pieces {
            writeln!(w, "    <Piece Source=\"{piece}\"/>")?;
        }
        w.write_all(b"  </PUnstructuredGrid>\n</VTKFile>\n")
    })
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
