//! A whole run: output folder, snapshots at the output interval, diagnostics,
//! progress, and the stop on instability.

use crate::config::{Case, Format};
use crate::simulation::{Instability, Simulation};
use crate::{diagnostics, io, sources};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug)]
pub enum RunError {
    /// The output folder cannot be used, or the case cannot be set up (exit 2).
    Output(String),
    Io(std::io::Error),
    Unstable(Instability),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Output(m) => write!(f, "{m}"),
            RunError::Io(e) => write!(f, "{e}"),
            RunError::Unstable(i) => write!(f, "{i}"),
        }
    }
}

impl From<std::io::Error> for RunError {
    fn from(e: std::io::Error) -> Self {
        RunError::Io(e)
    }
}

pub struct RunOptions {
    pub out: PathBuf,
    pub force: bool,
    pub progress: bool,
}

pub struct Summary {
    pub steps: u64,
    pub snapshots: usize,
    pub wall_seconds: f64,
    pub fluid_particle_steps: f64,
}

/// Refuses a non-empty existing folder unless `force`; creates the layout.
pub fn prepare_output(out: &Path, force: bool) -> Result<(), RunError> {
    if out.exists() {
        let non_empty = std::fs::read_dir(out)
            .map(|mut d| d.next().is_some())
            .unwrap_or(true);
        if non_empty && !force {
            return Err(RunError::Output(format!(
                "{}: the output folder exists and is not empty; pass --force to overwrite it or --out to choose another",
                out.display()
            )));
        }
        // Old snapshots would mix with the new run's: remove what sphdem
        // writes, nothing else.
        for dir in FORMAT_DIRS.map(|(_, d)| d) {
            let _ = std::fs::remove_dir_all(out.join(dir));
        }
        for file in ["settings.toml", "diagnostics.csv", "diagnosis.txt"] {
            let _ = std::fs::remove_file(out.join(file));
        }
    }
    std::fs::create_dir_all(out).map_err(|e| {
        RunError::Output(format!(
            "{}: cannot create the output folder: {e}",
            out.display()
        ))
    })
}

/// Each snapshot format's folder under the output folder.
const FORMAT_DIRS: [(Format, &str); 3] = [
    (Format::Vtu, "vtu"),
    (Format::Csv, "csv"),
    (Format::Vtk, "vtk"),
];

/// Creates the folders of the configured formats.
fn create_format_dirs(case: &Case, out: &Path) -> std::io::Result<()> {
    for (f, dir) in FORMAT_DIRS {
        if case.output.has(f) {
            std::fs::create_dir_all(out.join(dir))?;
        }
    }
    Ok(())
}

struct Diagnostics {
    text: String,
    /// The cavity columns: under the first lance, in the bath phase.
    cavity: Option<(usize, [f64; 2])>,
}

impl Diagnostics {
    fn new(sim: &Simulation) -> Self {
        let case = &sim.case;
        let mut text = String::from("step,time,dt");
        let per_phase = |text: &mut String, what: &str| {
            for p in &case.phases {
                write!(text, ",{what}_{}", p.name).unwrap();
            }
        };
        per_phase(&mut text, "n");
        text.push_str(",n_deleted");
        per_phase(&mut text, "n_deleted");
        per_phase(&mut text, "n_seeded");
        per_phase(&mut text, "n_leaked");
        per_phase(&mut text, "kinetic_energy");
        text.push_str(",kinetic_energy,max_speed,dem_substeps");
        let cavity = match (case.lances.first(), sim.bath_phase, sim.bath_level) {
            (Some(l), Some(a), Some(_)) => Some((a, l.axis)),
            _ => None,
        };
        if cavity.is_some() {
            text.push_str(",still_level,cavity_depth,cavity_radius,splash");
        }
        text.push('\n');
        Self { text, cavity }
    }

    fn record(&mut self, sim: &Simulation) {
        let t = &mut self.text;
        write!(t, "{},{},{}", sim.step, sim.time, sim.dt).unwrap();
        for f in &sim.fluid {
            write!(t, ",{}", f.len()).unwrap();
        }
        write!(t, ",{}", sim.deleted.iter().sum::<u64>()).unwrap();
        for counts in [&sim.deleted, &sim.seeded, &sim.leaked] {
            for d in counts {
                write!(t, ",{d}").unwrap();
            }
        }
        let ke = sim.kinetic_energy();
        for e in &ke {
            write!(t, ",{e}").unwrap();
        }
        write!(
            t,
            ",{},{},{}",
            ke.iter().sum::<f64>(),
            sim.max_speed(),
            sim.dem_substeps
        )
        .unwrap();
        if let (Some((a, axis)), Some(level)) = (self.cavity, sim.bath_level) {
            let c = diagnostics::cavity(
                &sim.fluid[a],
                axis,
                level,
                sim.case.phases[a].spacing,
                sim.case.kernel.h,
            );
            write!(t, ",{level},{},{},{}", c.depth, c.radius, c.splash).unwrap();
        }
        t.push('\n');
    }
}

fn snapshot(
    sim: &Simulation,
    out: &Path,
    diag: &mut Diagnostics,
    series: &mut Vec<(f64, u64)>,
) -> std::io::Result<()> {
    write_particles(sim, out)?;
    write_series(sim, out, series)?;
    diag.record(sim);
    io::write_atomic(&out.join("diagnostics.csv"), |w| {
        w.write_all(diag.text.as_bytes())
    })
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
    for (p, f) in case.phases.iter().zip(&sim.fluid) {
        if !o.writes(&p.name) {
            continue;
        }
        let stem = format!("{}_{:06}", p.name, sim.step);
        if formats.contains(&Format::Vtu) {
            io::write_phase_vtu(&out.join("vtu").join(format!("{stem}.vtu")), f, &o.fields)?;
        }
        if formats.contains(&Format::Csv) {
            io::write_phase_csv(&out.join("csv").join(format!("{stem}.csv")), f, &o.fields)?;
        }
        if formats.contains(&Format::Vtk) {
            let title = format!("sphdem {} step {} time {}", p.name, sim.step, sim.time);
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

/// Adds the snapshot just written to `series` (time, step) and rewrites each
/// phase's `vtu/<phase>.pvd`: it only ever lists files already complete.
fn write_series(sim: &Simulation, out: &Path, series: &mut Vec<(f64, u64)>) -> std::io::Result<()> {
    let o = &sim.case.output;
    if !o.has(Format::Vtu) {
        return Ok(());
    }
    series.push((sim.time, sim.step));
    for p in sim.case.phases.iter().filter(|p| o.writes(&p.name)) {
        let datasets: Vec<(f64, String)> = series
            .iter()
            .map(|&(t, step)| (t, format!("{}_{step:06}.vtu", p.name)))
            .collect();
        io::write_pvd(&out.join("vtu").join(format!("{}.pvd", p.name)), &datasets)?;
    }
    Ok(())
}

/// The wall particles, once, in the configured formats that carry them.
fn write_boundary(sim: &Simulation, out: &Path) -> std::io::Result<()> {
    let o = &sim.case.output;
    if !o.writes("boundary") {
        return Ok(());
    }
    create_format_dirs(&sim.case, out)?;
    if o.has(Format::Vtu) {
        io::write_boundary_vtu(&out.join("vtu").join("boundary.vtu"), &sim.boundary)?;
    }
    if o.has(Format::Csv) {
        io::write_boundary_csv(&out.join("csv").join("boundary.csv"), &sim.boundary)?;
    }
    Ok(())
}

/// The resolved case, every default filled in: the thesis' settings file.
/// Derived figures (the lances' momentum flow and number) head it as comments.
pub fn resolved_settings(sim: &Simulation) -> String {
    let mut c = sim.case.clone();
    for p in &mut c.phases {
        p.mass = Some(p.mass());
    }
    let mut head = String::new();
    for line in source_report(sim) {
        writeln!(head, "# {line}").unwrap();
    }
    head + &toml::to_string(&c).expect("a validated case serialises")
}

/// One line per source: rate, momentum flow M and, for a lance over a bath,
/// the momentum number J = M / (rho_l g h^3) and the Banks-Chandrasekhara
/// cavity depth band (K = 6.4 to 7.8).
pub fn source_report(sim: &Simulation) -> Vec<String> {
    let g = sim.case.simulation.gravity;
    let gmag = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    let n_lances = sim.case.lances.len();
    sim.emitters
        .iter()
        .enumerate()
        .map(|(k, (a, e))| {
            let name = if k < n_lances {
                format!("lance.{k}")
            } else {
                format!("tuyere.{}", k - n_lances)
            };
            let mut line = format!(
                "{name}: {} {:.1} particles/s at {:.3} m/s, momentum flow M = {:.4e} N",
                sim.case.phases[*a].name,
                e.particle_rate(),
                e.exit_speed(),
                e.momentum_flow()
            );
            if k < n_lances
                && let (Some(b), Some(level)) = (sim.bath_phase, sim.bath_level)
            {
                let h = e.tip_z() - level;
                let rho = sim.props[b].rest_density;
                if h > 0.0 && gmag > 0.0 {
                    let j = sources::momentum_number(e.momentum_flow(), rho, gmag, h);
                    let lo = sources::banks_chandrasekhara_depth(j, 7.8, h);
                    let hi = sources::banks_chandrasekhara_depth(j, 6.4, h);
                    write!(
                        line,
                        ", height {h:.4} m over the still bath at {level:.4} m, J = {j:.4e}, Banks-Chandrasekhara depth {lo:.4}-{hi:.4} m"
                    )
                    .unwrap();
                }
            }
            line
        })
        .collect()
}

pub fn run(case: Case, opts: &RunOptions) -> Result<Summary, RunError> {
    let end = case.simulation.end_time;
    let interval = case.simulation.output_interval;
    let mut sim = Simulation::try_new(case).map_err(RunError::Output)?;
    prepare_output(&opts.out, opts.force)?;
    let out = &opts.out;
    io::write_atomic(&out.join("settings.toml"), |w| {
        w.write_all(resolved_settings(&sim).as_bytes())
    })?;
    write_boundary(&sim, out)?;
    let mut diag = Diagnostics::new(&sim);
    let mut series = Vec::new();
    let bar = if opts.progress {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template("{bar:30} t={msg} [{elapsed_precise} < {eta_precise}]")
                .expect("valid template"),
        );
        Some(b)
    } else {
        None
    };
    let start = Instant::now();
    let mut fluid_steps = 0.0;
    let mut snapshots = 0;
    let mut next_output = 0.0;
    let mut last_written = None;
    // Half a step of slack so a snapshot is not skipped by rounding.
    let due = |sim: &Simulation, next: f64| sim.time >= next - 1e-9 * interval;
    loop {
        if due(&sim, next_output) {
            snapshot(&sim, out, &mut diag, &mut series)?;
            snapshots += 1;
            last_written = Some(sim.step);
            next_output = (sim.time / interval).floor() * interval + interval;
        }
        if sim.time >= end - 1e-12 * end {
            break;
        }
        let before = sim.n_fluid() as f64;
        // The surface flag is only written out, so only snapshot steps compute it.
        let next_time = sim.time + sim.next_dt();
        sim.set_need_colour(next_time >= next_output - 1e-9 * interval || next_time >= end);
        if let Err(e) = sim.step() {
            let report = format!(
                "{e}\n  last snapshot: see {}/diagnostics.csv\n",
                out.display()
            );
            io::write_atomic(&out.join("diagnosis.txt"), |w| {
                w.write_all(report.as_bytes())
            })?;
            if let Some(b) = &bar {
                b.abandon();
            }
            return Err(RunError::Unstable(e));
        }
        fluid_steps += before;
        if let Some(b) = &bar {
            let rate = fluid_steps / start.elapsed().as_secs_f64().max(1e-9);
            b.set_position((1000.0 * sim.time / end).min(1000.0) as u64);
            b.set_message(format!(
                "{:.4}/{:.4} s  step {}  particles {}  {:.0} steps/s  {:.2} M particle-steps/s",
                sim.time,
                end,
                sim.step,
                sim.n_fluid(),
                sim.step as f64 / start.elapsed().as_secs_f64().max(1e-9),
                rate * 1e-6
            ));
        }
    }
    if last_written != Some(sim.step) {
        snapshot(&sim, out, &mut diag, &mut series)?;
        snapshots += 1;
    }
    if let Some(b) = &bar {
        b.finish();
    }
    Ok(Summary {
        steps: sim.step,
        snapshots,
        wall_seconds: start.elapsed().as_secs_f64(),
        fluid_particle_steps: fluid_steps,
    })
}
