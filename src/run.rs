//! A whole run: output folder, snapshots at the output interval, diagnostics,
//! progress, and the stop on instability.

use crate::config::Case;
use crate::io;
use crate::simulation::{Instability, Simulation};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug)]
pub enum RunError {
    /// The output folder cannot be used (exit 2).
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
        for dir in ["csv", "vtk"] {
            let _ = std::fs::remove_dir_all(out.join(dir));
        }
        for file in ["settings.toml", "diagnostics.csv", "diagnosis.txt"] {
            let _ = std::fs::remove_file(out.join(file));
        }
    }
    for sub in ["", "csv", "vtk"] {
        std::fs::create_dir_all(out.join(sub)).map_err(|e| {
            RunError::Output(format!(
                "{}: cannot create the output folder: {e}",
                out.join(sub).display()
            ))
        })?;
    }
    Ok(())
}

struct Diagnostics {
    text: String,
}

impl Diagnostics {
    fn new(case: &Case) -> Self {
        let mut text = String::from("step,time,dt");
        for p in &case.phases {
            write!(text, ",n_{}", p.name).unwrap();
        }
        text.push_str(",n_deleted");
        for p in &case.phases {
            write!(text, ",n_deleted_{}", p.name).unwrap();
        }
        for p in &case.phases {
            write!(text, ",kinetic_energy_{}", p.name).unwrap();
        }
        text.push_str(",kinetic_energy,max_speed\n");
        Self { text }
    }

    fn record(&mut self, sim: &Simulation) {
        let t = &mut self.text;
        write!(t, "{},{},{}", sim.step, sim.time, sim.dt).unwrap();
        for f in &sim.fluid {
            write!(t, ",{}", f.len()).unwrap();
        }
        write!(t, ",{}", sim.deleted.iter().sum::<u64>()).unwrap();
        for d in &sim.deleted {
            write!(t, ",{d}").unwrap();
        }
        let ke = sim.kinetic_energy();
        for e in &ke {
            write!(t, ",{e}").unwrap();
        }
        writeln!(t, ",{},{}", ke.iter().sum::<f64>(), sim.max_speed()).unwrap();
    }
}

fn snapshot(sim: &Simulation, out: &Path, diag: &mut Diagnostics) -> std::io::Result<()> {
    let case = &sim.case;
    for (p, f) in case.phases.iter().zip(&sim.fluid) {
        if case.output.csv {
            io::write_phase_csv(
                &out.join("csv")
                    .join(format!("{}_{:06}.csv", p.name, sim.step)),
                f,
            )?;
        }
        if case.output.vtk {
            let title = format!("sphdem {} step {} time {}", p.name, sim.step, sim.time);
            io::write_phase_vtk(
                &out.join("vtk")
                    .join(format!("{}_{:06}.vtk", p.name, sim.step)),
                &title,
                f,
            )?;
        }
    }
    diag.record(sim);
    io::write_atomic(&out.join("diagnostics.csv"), |w| {
        w.write_all(diag.text.as_bytes())
    })
}

/// The resolved case, every default filled in: the thesis' settings file.
pub fn resolved_settings(case: &Case) -> String {
    let mut c = case.clone();
    for p in &mut c.phases {
        p.mass = Some(p.mass());
    }
    toml::to_string(&c).expect("a validated case serialises")
}

pub fn run(case: Case, opts: &RunOptions) -> Result<Summary, RunError> {
    prepare_output(&opts.out, opts.force)?;
    let out = &opts.out;
    io::write_atomic(&out.join("settings.toml"), |w| {
        w.write_all(resolved_settings(&case).as_bytes())
    })?;
    let end = case.simulation.end_time;
    let interval = case.simulation.output_interval;
    let mut sim = Simulation::new(case);
    if sim.case.output.csv {
        io::write_boundary_csv(&out.join("csv").join("boundary.csv"), &sim.boundary)?;
    }
    let mut diag = Diagnostics::new(&sim.case);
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
            snapshot(&sim, out, &mut diag)?;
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
        snapshot(&sim, out, &mut diag)?;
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
