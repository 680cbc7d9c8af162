//! A whole run: output folder, snapshots at the output interval, diagnostics,
//! progress, checkpoints and resume, and the stop on instability or on a signal.

use crate::case::Case;
use crate::case::{Override, TimeStep};
use crate::checkpoint::{self, Checkpoint};
use crate::io::Format;
use crate::simulation::Simulation;
use crate::world::Instability;
use crate::{io, measures, sources};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Set (by the binary's SIGINT/SIGTERM handler) to stop a run at the end of
/// the current step with a checkpoint.
pub static STOP: AtomicBool = AtomicBool::new(false);

#[derive(Debug)]
pub enum RunError {
    /// The output folder cannot be used, the case cannot be set up, or
    /// there is no usable checkpoint to resume (exit 2).
    Output(String),
    Io(std::io::Error),
    /// The instability, and where the last good state was kept.
    Unstable(Box<Instability>, String),
    /// Stopped by a signal after writing a checkpoint (exit 130).
    Interrupted {
        step: u64,
        time: f64,
        checkpoint: PathBuf,
    },
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Output(m) => write!(f, "{m}"),
            RunError::Io(e) => write!(f, "{e}"),
            RunError::Unstable(i, note) => write!(f, "{i}\n{note}"),
            RunError::Interrupted {
                step,
                time,
                checkpoint,
            } => write!(
                f,
                "interrupted at step {step} (t = {time:.6} s): checkpoint written to {}",
                checkpoint.display()
            ),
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
    /// Stop after this many steps, as if `simulation.end_time` were
    /// reached then (a final snapshot): for trials and scripts.
    pub max_steps: Option<u64>,
}

pub struct Summary {
    /// The step reached (counted from t = 0, across resumes).
    pub steps: u64,
    /// Steps and snapshots of this invocation.
    pub steps_taken: u64,
    pub snapshots: usize,
    pub wall_seconds: f64,
    pub fluid_particle_steps: f64,
    /// The step and time a resumed run started from.
    pub resumed_from: Option<(u64, f64)>,
}

/// Files sphdem writes at the top of a run folder.
const RUN_FILES: [&str; 4] = [
    "settings.toml",
    "diagnostics.csv",
    "diagnosis.txt",
    checkpoint::FILE,
];

/// Refuses a non-empty existing folder unless `force`, and a folder sphdem
/// cannot write to before anything in it is touched; creates the layout.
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
        if out.is_dir() {
            check_writable(out)?;
        }
        // Old snapshots would mix with the new run's: remove what sphdem
        // writes, nothing else.
        for dir in FORMAT_DIRS.map(|(_, d)| d) {
            let _ = std::fs::remove_dir_all(out.join(dir));
        }
        for file in RUN_FILES {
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

/// Fails, naming the folder, when a file cannot be created in `dir` (a
/// read-only folder or file system), before a run removes or writes anything.
pub fn check_writable(dir: &Path) -> Result<(), RunError> {
    let probe = dir.join(format!(".sphdem-write-test-{}", std::process::id()));
    match std::fs::File::create(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(RunError::Output(format!(
            "{}: cannot write to the output folder ({e}); nothing in it was changed",
            dir.display()
        ))),
    }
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

/// `diagnostics.csv` as written so far.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Diagnostics {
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
        let cavity = match (
            case.lances.first(),
            sim.state.bath_phase,
            sim.state.bath_level,
        ) {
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
        write!(t, "{},{},{}", sim.state.step, sim.state.time, sim.state.dt).unwrap();
        for f in &sim.state.fluid {
            write!(t, ",{}", f.len()).unwrap();
        }
        write!(t, ",{}", sim.state.deleted.iter().sum::<u64>()).unwrap();
        for counts in [&sim.state.deleted, &sim.state.seeded, &sim.state.leaked] {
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
            sim.state.dem_substeps
        )
        .unwrap();
        if let (Some((a, axis)), Some(level)) = (self.cavity, sim.state.bath_level) {
            let c = measures::cavity(
                &sim.state.fluid[a],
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

/// Where the run loop stands: what has been written and what is due next.
/// A checkpoint keeps it with the state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunProgress {
    pub diagnostics: Diagnostics,
    /// (time, step) of every snapshot, for the `.pvd` series.
    pub series: Vec<(f64, u64)>,
    pub next_output: f64,
    pub next_checkpoint: Option<f64>,
    pub last_written: Option<u64>,
    pub snapshots: u64,
}

fn snapshot(sim: &Simulation, out: &Path, p: &mut RunProgress) -> std::io::Result<()> {
    write_particles(sim, out)?;
    write_series(sim, out, &mut p.series)?;
    let diag = &mut p.diagnostics;
    diag.record(sim);
    io::write_atomic(&out.join("diagnostics.csv"), |w| {
        w.write_all(diag.text.as_bytes())
    })?;
    p.snapshots += 1;
    p.last_written = Some(sim.state.step);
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

/// Adds the snapshot just written to `series` (time, step) and rewrites each
/// phase's `vtu/<phase>.pvd`: it only ever lists files already complete.
fn write_series(sim: &Simulation, out: &Path, series: &mut Vec<(f64, u64)>) -> std::io::Result<()> {
    let o = &sim.case.output;
    if !o.has(Format::Vtu) {
        return Ok(());
    }
    series.push((sim.state.time, sim.state.step));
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
        io::write_boundary_vtu(&out.join("vtu").join("boundary.vtu"), &sim.state.boundary)?;
    }
    if o.has(Format::Csv) {
        io::write_boundary_csv(&out.join("csv").join("boundary.csv"), &sim.state.boundary)?;
    }
    Ok(())
}

/// The resolved case, every default filled in: the thesis' settings file.
/// Derived figures (the lances' momentum flow and number) head it as comments.
pub fn resolved_settings(sim: &Simulation) -> String {
    let mut head = String::new();
    for line in source_report(sim) {
        writeln!(head, "# {line}").unwrap();
    }
    head + &sim.case.resolved_toml()
}

/// One line per source: rate, momentum flow M and, for a lance over a bath,
/// the momentum number J = M / (rho_l g h^3) and the Banks-Chandrasekhara
/// cavity depth band (K = 6.4 to 7.8).
pub fn source_report(sim: &Simulation) -> Vec<String> {
    let gmag = sim.case.simulation.gravity_norm();
    let n_lances = sim.case.lances.len();
    sim.state.emitters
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
                && let (Some(b), Some(level)) = (sim.state.bath_phase, sim.state.bath_level)
            {
                let h = e.tip_z() - level;
                let rho = sim.setup.props[b].rest_density;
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

/// Warnings on a fixed dt above the stability limits at the current state,
/// one line each (empty with "auto" or a dt within every limit).
pub fn dt_warnings(sim: &Simulation) -> Vec<String> {
    let TimeStep::Fixed(dt) = sim.case.simulation.dt else {
        return Vec::new();
    };
    let limits = sim.limits();
    let exceeded = limits.exceeded(dt);
    let mut out: Vec<String> = exceeded
        .iter()
        .map(|(name, t, f)| {
            format!("the fixed dt = {dt:.3e} s exceeds the {name} limit {t:.3e} s ({f:.1}x)")
        })
        .collect();
    let worst = exceeded.iter().map(|e| e.2).fold(0.0, f64::max);
    let (stable, _) = limits.stable_dt();
    if worst >= 10.0 {
        out.push(format!(
            "dt is {worst:.0}x a stability limit: a dt an order of magnitude too large explodes the run (Young 2016); set simulation.dt to {:.2e} or \"auto\"",
            0.5 * stable
        ));
    } else if worst > 1.0 {
        out.push(format!(
            "expect the run to blow up: set simulation.dt to {:.2e} or \"auto\"",
            0.5 * stable
        ));
    }
    out
}

pub fn run(case: Case, opts: &RunOptions) -> Result<Summary, RunError> {
    let sim = Simulation::try_new(case).map_err(RunError::Output)?;
    prepare_output(&opts.out, opts.force)?;
    let out = &opts.out;
    let settings = resolved_settings(&sim);
    io::write_atomic(&out.join("settings.toml"), |w| {
        w.write_all(settings.as_bytes())
    })?;
    write_boundary(&sim, out)?;
    for w in dt_warnings(&sim) {
        eprintln!("warning: {w}");
    }
    let progress = RunProgress {
        diagnostics: Diagnostics::new(&sim),
        series: Vec::new(),
        next_output: 0.0,
        next_checkpoint: sim.case.checkpoint_interval().map(|_| 0.0),
        last_written: None,
        snapshots: 0,
    };
    drive(
        sim,
        settings,
        progress,
        out,
        opts.progress,
        None,
        opts.max_steps,
    )
}

/// The keys `resume --set` may change: none of them changes what the state
/// holds or what has been written.
pub const RESUME_KEYS: [&str; 5] = [
    "simulation.end_time",
    "simulation.dt",
    "simulation.cfl",
    "simulation.max_speed",
    "output.checkpoint_interval",
];

/// Continues the run in `dir` from its `checkpoint.bin`; the outputs are
/// those of an uninterrupted run. `overrides` may change the keys of
/// [`RESUME_KEYS`] (a smaller dt after an instability, a later end).
pub fn resume(dir: &Path, overrides: &[Override], show: bool) -> Result<Summary, RunError> {
    if let Some(o) = overrides
        .iter()
        .find(|o| !RESUME_KEYS.contains(&o.key.as_str()))
    {
        return Err(RunError::Output(format!(
            "--set {}: resume can only change {}; start a new run for other changes",
            o.key,
            RESUME_KEYS.join(", ")
        )));
    }
    let path = dir.join(checkpoint::FILE);
    if !path.exists() {
        return Err(RunError::Output(format!(
            "{}: no checkpoint to resume from (is {} a run folder? checkpoints follow output.checkpoint_interval, Ctrl-C and an instability)",
            path.display(),
            dir.display()
        )));
    }
    let c = checkpoint::read(&path).map_err(RunError::Output)?;
    let settings_path = dir.join("settings.toml");
    match std::fs::read_to_string(&settings_path) {
        Ok(text) if text == c.settings => {}
        Ok(_) => {
            return Err(RunError::Output(format!(
                "{}: differs from the case the checkpoint was taken with; a resumed run continues that case (resume --set changes {}); restore the file or start a new run",
                settings_path.display(),
                RESUME_KEYS.join(", ")
            )));
        }
        Err(e) => {
            return Err(RunError::Output(format!(
                "{}: {e}: a run folder holds the settings its checkpoint was taken with",
                settings_path.display()
            )));
        }
    }
    let name = settings_path.display().to_string();
    let case = crate::case::parse_settings(&name, &c.settings, overrides)
        .map_err(|e| RunError::Output(e.to_string()))?;
    check_writable(dir)?;
    let old_interval = {
        let old = crate::case::parse_settings(&name, &c.settings, &[])
            .map_err(|e| RunError::Output(e.to_string()))?;
        old.checkpoint_interval()
    };
    let mut sim = Simulation::try_new(case).map_err(RunError::Output)?;
    sim.restore(c.state)
        .map_err(|e| RunError::Output(format!("{}: {e}", path.display())))?;
    let mut progress = c.run;
    let every = sim.case.checkpoint_interval();
    if every != old_interval {
        progress.next_checkpoint = every.map(|e| (sim.state.time / e).floor() * e + e);
    }
    // Snapshots after the checkpoint are written again (the same, unless
    // --set changed the run); a diagnosis of a stop after it is stale.
    remove_snapshots_after(dir, sim.state.step)?;
    let _ = std::fs::remove_file(dir.join("diagnosis.txt"));
    let settings = if overrides.is_empty() {
        c.settings
    } else {
        // The checkpoint first, then the settings it now names: a resume
        // stopped between the two renames finds them differing and says so.
        let s = resolved_settings(&sim);
        checkpoint::write(&path, &encode(&sim, &s, &progress))?;
        io::write_atomic(&settings_path, |w| w.write_all(s.as_bytes()))?;
        s
    };
    for w in dt_warnings(&sim) {
        eprintln!("warning: {w}");
    }
    let from = (sim.state.step, sim.state.time);
    drive(sim, settings, progress, dir, show, Some(from), None)
}

/// Removes the particle files of steps after `step` (a run stopped later than
/// its checkpoint left them); the resumed run writes its own.
fn remove_snapshots_after(dir: &Path, step: u64) -> Result<(), RunError> {
    for (_, sub) in FORMAT_DIRS {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some((stem, _)) = name.rsplit_once('.') else {
                continue;
            };
            let later = stem
                .rsplit_once('_')
                .and_then(|(_, n)| n.parse::<u64>().ok())
                .is_some_and(|n| n > step);
            if later {
                std::fs::remove_file(e.path())
                    .map_err(|err| RunError::Output(format!("{}: {err}", e.path().display())))?;
            }
        }
    }
    Ok(())
}

fn encode(sim: &Simulation, settings: &str, p: &RunProgress) -> checkpoint::Encoded {
    checkpoint::encode(&Checkpoint {
        sphdem_version: env!("CARGO_PKG_VERSION").to_string(),
        settings: settings.to_string(),
        state: sim.save(),
        run: p.clone(),
    })
}

/// The run loop, from a fresh start or a checkpoint.
fn drive(
    mut sim: Simulation,
    settings: String,
    mut p: RunProgress,
    out: &Path,
    show: bool,
    resumed_from: Option<(u64, f64)>,
    max_steps: Option<u64>,
) -> Result<Summary, RunError> {
    let end = sim.case.simulation.end_time;
    let interval = sim.case.simulation.output_interval;
    let every = sim.case.checkpoint_interval();
    let ckpt_path = out.join(checkpoint::FILE);
    let bar = if show {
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
    let (step0, snapshots0) = (sim.state.step, p.snapshots);
    let mut fluid_steps = 0.0;
    // The state of the last snapshot, when no checkpoint was written with
    // it: on an instability it becomes the checkpoint (the last good state).
    let mut good: Option<checkpoint::Encoded> = None;
    // (step, time) of the last good state on disk or in `good`.
    let mut good_at = resumed_from;
    // Half a step of slack so a snapshot is not skipped by rounding.
    let due = |time: f64, next: f64, interval: f64| time >= next - 1e-9 * interval;
    loop {
        let mut wrote = false;
        if due(sim.state.time, p.next_output, interval) {
            snapshot(&sim, out, &mut p)?;
            wrote = true;
            p.next_output = (sim.state.time / interval).floor() * interval + interval;
        }
        let periodic = match (every, p.next_checkpoint) {
            (Some(e), Some(next)) if due(sim.state.time, next, e) => {
                p.next_checkpoint = Some((sim.state.time / e).floor() * e + e);
                true
            }
            _ => false,
        };
        let stop = STOP.load(Ordering::SeqCst);
        if periodic || stop {
            checkpoint::write(&ckpt_path, &encode(&sim, &settings, &p))?;
            good = None;
            good_at = Some((sim.state.step, sim.state.time));
        } else if wrote {
            good = Some(encode(&sim, &settings, &p));
            good_at = Some((sim.state.step, sim.state.time));
        }
        if stop {
            if let Some(b) = &bar {
                b.abandon();
            }
            return Err(RunError::Interrupted {
                step: sim.state.step,
                time: sim.state.time,
                checkpoint: ckpt_path,
            });
        }
        if sim.state.time >= end - 1e-12 * end
            || max_steps.is_some_and(|n| sim.state.step - step0 >= n)
        {
            break;
        }
        let before = sim.n_fluid() as f64;
        // The surface flag is only written out, so only snapshot steps compute it.
        let next_time = sim.state.time + sim.next_dt();
        sim.set_need_colour(next_time >= p.next_output - 1e-9 * interval || next_time >= end);
        if let Err(e) = sim.step() {
            if let Some(b) = &bar {
                b.abandon();
            }
            let mut note = String::new();
            if let Some(g) = good.take() {
                checkpoint::write(&ckpt_path, &g)?;
            }
            if let Some((step, time)) = good_at {
                let dt = if e.dt > e.stable_dt {
                    0.5 * e.stable_dt
                } else {
                    0.5 * e.dt
                };
                write!(
                    note,
                    "  the last good state (step {step}, t = {time:.6} s) is in {}: continue from it with\n    sphdem resume {} --set simulation.dt={dt:.2e}",
                    ckpt_path.display(),
                    out.display()
                )
                .unwrap();
            }
            let report = format!(
                "{e}\n{note}\n  last snapshot: see {}/diagnostics.csv\n",
                out.display()
            );
            io::write_atomic(&out.join("diagnosis.txt"), |w| {
                w.write_all(report.as_bytes())
            })?;
            return Err(RunError::Unstable(e, note));
        }
        fluid_steps += before;
        if let Some(b) = &bar {
            let secs = start.elapsed().as_secs_f64().max(1e-9);
            b.set_position((1000.0 * sim.state.time / end).min(1000.0) as u64);
            b.set_message(format!(
                "{:.4}/{:.4} s  step {}  particles {}  {:.0} steps/s  {:.2} M particle-steps/s",
                sim.state.time,
                end,
                sim.state.step,
                sim.n_fluid(),
                (sim.state.step - step0) as f64 / secs,
                fluid_steps / secs * 1e-6
            ));
        }
    }
    if p.last_written != Some(sim.state.step) {
        snapshot(&sim, out, &mut p)?;
    }
    if let Some(b) = &bar {
        b.finish();
    }
    Ok(Summary {
        steps: sim.state.step,
        steps_taken: sim.state.step - step0,
        snapshots: (p.snapshots - snapshots0) as usize,
        wall_seconds: start.elapsed().as_secs_f64(),
        fluid_particle_steps: fluid_steps,
        resumed_from,
    })
}
