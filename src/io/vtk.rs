//! Legacy VTK (3.0) binary polydata, for older readers.

use super::{Field, write_atomic};
use crate::Real;
use crate::particles::PhaseParticles;
use std::fs::File;
use std::io::BufWriter;
use std::io::{self, Write};
use std::path::Path;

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
                Field::Tracer if p.tracer.is_none() => {}
                Field::Density | Field::Pressure | Field::Surface | Field::Tracer => {
                    writeln!(w, "SCALARS {} float 1\nLOOKUP_TABLE default", f.name())?;
                    match (f, &p.tracer) {
                        (Field::Density, _) => f32s(w, &mut p.density.iter().copied())?,
                        (Field::Pressure, _) => f32s(w, &mut p.pressure.iter().copied())?,
                        (Field::Tracer, Some(t)) => f32s(w, &mut t.iter().copied())?,
                        _ => f32s(w, &mut p.surface.iter().map(|&s| s as Real))?,
                    }
                }
            }
        }
        Ok(())
    })
}
