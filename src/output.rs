//! A simulation's particles on disk: one snapshot in every configured
//! format under `vtu/`, `csv/` and `vtk/` of a run folder, the `.pvd`
//! series, and the walls once.

use crate::case::Case;
use crate::io::{self, Format};
use crate::simulation::Simulation;
use std::path::Path;

/// Each snapshot format's folder under the output folder.
pub const FORMAT_DIRS: [(Format, &str); 3] = [
    (Format::Vtu, "vtu"),
    (Format::Csv, "csv"),
    (Format::Vtk, "vtk"),
];

/// Creates the folders of the configured formats.
pub fn create_format_dirs(case: &Case, out: &Path) -> std::io::Result<()> {
    for (f, dir) in FORMAT_DIRS {
        if case.output.has(f) {
            std::fs::create_dir_all(out.join(dir))?;
        }
    }
    Ok(())
}

/// The particle files of one snapshot, in every configured format, under
/// `out/vtu`, `out/csv` and `out/vtk` (created when missing).
pub fn write_particles(sim: &Simulation, out: &Path) -> std::io::Result<()> {
    write_particles_as(sim, out, &sim.case.output.format)
}

/// `write_particles` in the given formats only (the bench times each).
pub fn write_particles_as(sim: &Simulation, out: &Path, formats: &[Format]) -> std::io::Result<()> {
    let case = &sim.case;
    let o = &case.output;
    create_format_dirs(case, out)?;
    for (p, f) in case.phases.iter().zip(&sim.state.fluid) {
        if !o.writes(&p.name) {
            continue;
        }
        let stem = format!("{}_{:06}", p.name, sim.state.step);
        if formats.contains(&Format::Vtu) {
            io::write_phase_vtu(&out.join("vtu").join(format!("{stem}.vtu")), f, &o.fields)?;
        }
        if formats.contains(&Format::Csv) {
            io::write_phase_csv(&out.join("csv").join(format!("{stem}.csv")), f, &o.fields)?;
        }
        if formats.contains(&Format::Vtk) {
            let title = format!(
                "sphdem {} step {} time {}",
                p.name, sim.state.step, sim.state.time
            );
            io::write_phase_vtk(
                &out.join("vtk").join(format!("{stem}.vtk")),
                &title,
                f,
                &o.fields,
            )?;
        }
    }
    Ok(())
}

/// Over several ranks: this rank's piece of each phase's VTU snapshot,
/// `vtu/<phase>_<step>/piece_<rank>.vtu`, its own particles; rank 0 also
/// writes `vtu/<phase>_<step>.pvtu`, which names every rank's.
pub fn write_vtu_piece(
    sim: &Simulation,
    out: &Path,
    (rank, ranks): (usize, usize),
) -> std::io::Result<()> {
    let (case, o) = (&sim.case, &sim.case.output);
    if !o.has(Format::Vtu) {
        return Ok(());
    }
    for (p, f) in case.phases.iter().zip(&sim.state.fluid) {
        if !o.writes(&p.name) {
            continue;
        }
        let stem = format!("{}_{:06}", p.name, sim.state.step);
        let dir = out.join("vtu").join(&stem);
        std::fs::create_dir_all(&dir)?;
        io::write_phase_vtu(&dir.join(format!("piece_{rank}.vtu")), f, &o.fields)?;
        if rank == 0 {
            let pieces: Vec<String> = (0..ranks)
                .map(|r| format!("{stem}/piece_{r}.vtu"))
                .collect();
            let path = out.join("vtu").join(format!("{stem}.pvtu"));
            io::write_phase_pvtu(&path, f, &o.fields, &pieces)?;
        }
    }
    Ok(())
}

/// Adds the snapshot just written to `series` (time, step) and rewrites each
/// phase's `vtu/<phase>.pvd`: it only ever lists files already complete,
/// `.vtu` or, over several ranks, `.pvtu` (`extension`).
pub fn write_series(
    sim: &Simulation,
    out: &Path,
    series: &mut Vec<(f64, u64)>,
    extension: &str,
) -> std::io::Result<()> {
    let o = &sim.case.output;
    if !o.has(Format::Vtu) {
        return Ok(());
    }
    series.push((sim.state.time, sim.state.step));
    for p in sim.case.phases.iter().filter(|p| o.writes(&p.name)) {
        let datasets: Vec<(f64, String)> = series
            .iter()
            .map(|&(t, step)| (t, format!("{}_{step:06}.{extension}", p.name)))
            .collect();
        io::write_pvd(&out.join("vtu").join(format!("{}.pvd", p.name)), &datasets)?;
    }
    Ok(())
}

/// The wall particles, once, in the configured formats that carry them.
pub fn write_boundary(sim: &Simulation, out: &Path) -> std::io::Result<()> {
    let o = &sim.case.output;
    if !o.writes("boundary") {
        return Ok(());
    }
    create_format_dirs(&sim.case, out)?;
    if o.has(Format::Vtu) {
        io::write_boundary_vtu(&out.join("vtu").join("boundary.vtu"), &sim.state.boundary)?;
    }
    if o.has(Format::Csv) {
        io::write_boundary_csv(&out.join("csv").join("boundary.csv"), &sim.state.boundary)?;
    }
    Ok(())
}
