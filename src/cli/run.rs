//! `sphdem run` and `sphdem resume`.

use super::{Failure, check_size, launched, load, overrides, set_threads, warn_oversubscribed};
use clap::Args;
use sphdem::render;
use sphdem::run::{self, Progress, RunError, RunOptions};
use sphdem::world::TrafficReport;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct RunArgs {
    /// The case file (TOML), e.g. one `sphdem init` wrote.
    case: PathBuf,
    /// Output folder (default runs/<case name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a key, e.g. simulation.end_time=0.2 or phase.0.viscosity=0.01.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar or summary.
    #[arg(long)]
    quiet: bool,
    /// Overwrite a non-empty output folder.
    #[arg(long)]
    force: bool,
    /// Do not draw OUT/preview.png (a cut through the vessel axis) of the
    /// last snapshot.
    #[arg(long)]
    no_preview: bool,
    /// Stop after N steps with a final snapshot, as if the end time were
    /// reached then.
    #[arg(long, value_name = "N")]
    max_steps: Option<u64>,
    /// Run even if the case's estimated memory exceeds what is free.
    #[arg(long)]
    no_memory_check: bool,
}

#[derive(Args)]
pub struct ResumeArgs {
    /// The run folder.
    dir: PathBuf,
    /// Change simulation.end_time, simulation.dt, simulation.cfl,
    /// simulation.max_speed or output.checkpoint_interval.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar or summary.
    #[arg(long)]
    quiet: bool,
    /// Do not draw DIR/preview.png of the last snapshot.
    #[arg(long)]
    no_preview: bool,
}

pub fn run(a: RunArgs) -> Result<(), Failure> {
    let ranks = launched()?;
    set_threads(a.threads)?;
    let root = ranks.rank() == 0;
    warn_oversubscribed(ranks.as_ref());
    let c = load(&a.case, &a.set)?;
    check_size(&a.case, &c, a.no_memory_check)?;
    let stem = a
        .case
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into());
    let out = a.out.unwrap_or_else(|| PathBuf::from("runs").join(stem));
    let progress = progress(a.quiet || !root);
    catch_signals()?;
    let options = RunOptions {
        out: out.clone(),
        force: a.force,
        progress,
        max_steps: a.max_steps,
    };
    let size = ranks.size();
    let summary = run::run_over(c, &options, ranks).map_err(|e| match e {
        RunError::Case(m) => Failure::BadInput(format!("{}: {m}", a.case.display())),
        e => run_failure(e, &out, size),
    })?;
    if !a.quiet && root {
        print_summary(&summary, &out);
    }
    if !a.no_preview && root {
        draw_preview(&out);
    }
    Ok(())
}

pub fn resume(a: ResumeArgs) -> Result<(), Failure> {
    let ranks = launched()?;
    set_threads(a.threads)?;
    let root = ranks.rank() == 0;
    warn_oversubscribed(ranks.as_ref());
    let overrides = overrides(&a.set)?;
    let progress = progress(a.quiet || !root);
    catch_signals()?;
    let size = ranks.size();
    let summary = run::resume_over(&a.dir, &overrides, progress, ranks)
        .map_err(|e| run_failure(e, &a.dir, size))?;
    if !a.quiet && root {
        print_summary(&summary, &a.dir);
    }
    if !a.no_preview && root {
        draw_preview(&a.dir);
    }
    Ok(())
}

/// A bar on a terminal, a line a minute into a log, nothing when quiet.
fn progress(quiet: bool) -> Progress {
    if quiet {
        Progress::Quiet
    } else if std::io::stderr().is_terminal() {
        Progress::Bar
    } else {
        Progress::Lines
    }
}

/// A picture is a convenience: failing to draw one does not fail the run.
fn draw_preview(out: &Path) {
    if let Err(m) = preview(out) {
        eprintln!("warning: no preview: {m}");
    }
}

/// OUT/preview.png: the last snapshot, cut through the vessel axis, by phase.
fn preview(out: &Path) -> Result<(), String> {
    let files = render::scan(out)?;
    let last = files.snapshots.last().ok_or("no snapshots")?;
    render::render_png(
        &files,
        last,
        &render::Options::default(),
        &out.join("preview.png"),
    )
}

/// SIGINT and SIGTERM stop a run at the end of the current step with a
/// checkpoint; a second one exits at once (130).
fn catch_signals() -> Result<(), Failure> {
    use signal_hook::consts::{SIGINT, SIGTERM, SIGUSR1};
    let failed = |e: std::io::Error| Failure::Other(format!("cannot handle signals: {e}"));
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(sig, 130, &run::STOP)
            .and_then(|_| signal_hook::flag::register(sig, &run::STOP))
            .map_err(failed)?;
    }
    // mpirun kills its ranks on Ctrl-C but forwards SIGUSR1 to every one:
    // the stop with a checkpoint over MPI.
    signal_hook::flag::register(SIGUSR1, &run::STOP).map_err(failed)?;
    Ok(())
}

/// What a failed run or resume over `ranks` ranks says.
fn run_failure(e: RunError, out: &Path, ranks: usize) -> Failure {
    match e {
        RunError::Output(m) | RunError::Case(m) => Failure::BadInput(m),
        RunError::Io(e) => Failure::Other(e.to_string()),
        RunError::Unstable(i, note) => Failure::Unstable(format!(
            "{i}\n{note}\n  diagnosis written to {}",
            out.join("diagnosis.txt").display()
        )),
        e @ RunError::Interrupted { .. } => Failure::Interrupted(format!(
            "{e}\n  continue with: {}sphdem resume {}",
            if ranks > 1 {
                format!("mpirun -np {ranks} ")
            } else {
                String::new()
            },
            out.display()
        )),
    }
}

fn print_summary(summary: &run::Summary, out: &Path) {
    if let Some((step, time)) = summary.resumed_from {
        eprintln!("resumed at step {step} (t = {time:.6} s)");
    }
    eprintln!(
        "done: {} steps, {} snapshots in {} ({:.1} s, {:.3} M fluid-particle-steps/s)",
        summary.steps_taken,
        summary.snapshots,
        out.display(),
        summary.wall_seconds,
        summary.fluid_particle_steps / summary.wall_seconds.max(1e-9) * 1e-6
    );
    if let Some(m) = &summary.mixing {
        eprintln!("{m}");
    }
    if let Some(ranks) = &summary.traffic {
        let steps = summary.steps_taken.max(1) as f64;
        let per_step =
            |f: fn(&TrafficReport) -> u64| ranks.iter().map(f).sum::<u64>() as f64 / steps;
        let seconds: Vec<f64> = ranks.iter().map(|r| r.seconds).collect();
        let mean = seconds.iter().sum::<f64>() / seconds.len() as f64;
        eprintln!(
            "over {} ranks (the slabs cut again {} times), per step in all: {:.0} halo particles, {:.1} migrating, {:.0} messages, {:.1} kB; in the exchanges (waiting included) {mean:.2} s a rank on average ({:.0} % of the run), {:.2} s at most",
            ranks.len(),
            ranks[0].rebalanced,
            per_step(|r| r.halo),
            per_step(|r| r.migrated),
            per_step(|r| r.messages),
            per_step(|r| r.bytes) * 1e-3,
            100.0 * mean / summary.wall_seconds.max(1e-9),
            seconds.iter().fold(0.0, |a: f64, &b| a.max(b)),
        );
    }
}
